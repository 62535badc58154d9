"""Chains of learners (beyond the paper): generation k's learner teaches generation k+1.

Generation 1 is case C of section 5: the hand-set teacher demonstrates one pass, the
learner learns it, the teacher leaves and the learner builds alone. Every later
generation is case C again in a fresh episode, with the previous generation's learner as
the teacher: a copy of its brain as it ended (Policy, Sequence, Interaction and Value
weights as it learned them, no hand-set weight) at the teacher's place, still learning
from its own acts as it did while it built (``imitate`` mode, the default) or frozen
(``perform`` mode, `TEACHER_MODES`). A generation's sequence *survives intact* when its
learner's networks after the pass equal the ones predicted for the original sequence
(`observed_pass.predicted`).

Model choices: the copied teacher keeps the exploration the learner had (its Policy was
learned with it); generation 1 of seed s is the case C run of seed s, generation k > 1
runs from the seed sequence (s, k - 1), so every episode is seeded and all differ.
"""

import dataclasses

from vimaxson_mj import brain
from vimaxson_mj.experiments import wall as experiment

NETWORKS = ('policy', 'sequence', 'interaction', 'value')
#: How a learned teacher acts: still learning from its own acts, or frozen.
TEACHER_MODES = {'learning': 'imitate', 'frozen': 'perform'}


def check_teacher_mode(teacher_mode):
  """ValueError unless `teacher_mode` is one of TEACHER_MODES."""
  if teacher_mode not in TEACHER_MODES:
    raise ValueError(f'unknown teacher mode {teacher_mode!r}: valid are '
                     f'{list(TEACHER_MODES)}')


def as_teacher(learner, rng, teacher_mode='learning'):
  """A copy of `learner`'s brain as a teacher (the teacher's index), learning or frozen."""
  teacher = brain.Agent(learner.nodes, experiment.TEACHER, rng,
                        mode=TEACHER_MODES[teacher_mode],
                        params=dataclasses.replace(learner.params))
  for name in NETWORKS:
    getattr(teacher.networks, name).weights[:] = getattr(learner.networks, name).weights
  return teacher


def generation_seed(seed, k):
  """The seed of generation `k` (1, 2, ...) of the chain of `seed`."""
  return seed if k == 1 else [seed, k - 1]


def chain(construction, seed, generations, settings, watch=None, teacher_mode='learning'):
  """The results of `generations` generations from `seed`; `watch(k, run)`, called before
  generation k runs, returns its on_step hook (a video recorder) or None; learned
  teachers act in `teacher_mode` (TEACHER_MODES)."""
  check_teacher_mode(teacher_mode)
  results, teacher = [], None
  for k in range(1, generations + 1):
    run = experiment.Run('C', generation_seed(seed, k), settings, construction,
                         teacher=teacher)
    results.append(run.run(on_step=None if watch is None else watch(k, run)))
    learner = run.learner
    teacher = lambda rng, learner=learner: as_teacher(learner, rng, teacher_mode)
  return results
