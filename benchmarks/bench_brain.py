"""Cost of one brain step (forward pass and all learning rules) for one agent.

Full default palette (5 colours + food, water, sharp, agent: 36 vision sensors), two
agents. Measures ``Agent.act`` on a pre-built stream of observations in which several
sensor types are in view and change every step:

* imitate: learner with a learned wall sequence, Policy forward + Policy learning +
  drive/vicarious Value checks + Interaction Network, the goal active (the hot path of
  cases B and C);
* observe: learner following the teacher, Detection-Model and Algorithm 1 bookkeeping
  (an event every 50 steps);
* perform: the teacher.

Goal: under 50 us per agent step. Run: ``.venv/bin/python benchmarks/bench_brain.py``.
"""

import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

from vimaxson_mj import vocabulary  # noqa: E402
from vimaxson_mj import brain  # noqa: E402
from vimaxson_mj.brain import adapter  # noqa: E402

N_STEPS = 20000
N_FRAMES = 500
GOAL_US = 50.0


def observations(v, index, rng, events_every=0, teacher=0):
  """A list of observations with red, brown, green and the other agent in view."""
  frames = []
  phase = rng.random(len(v.vision_sensors))
  for k in range(N_FRAMES):
    obs = adapter.empty_observation(v, index)
    vis = 0.5 + 0.4 * np.sin(0.05 * k + 6 * phase)
    for t in ('red', 'brown', 'green', 'agent'):
      s = v.vision_slice(t)
      obs['vision'][s] = vis[s]
    obs['others_visible'][teacher] = 1.0
    obs['others_holding'][teacher, v.sense_type_index('red')] = 1.0
    obs['body'][:] = (0.2, 0.1, 0.0)
    if events_every and k % events_every == events_every - 1:
      obs['events'][teacher, v.interactions.index('colour_brown'),
                    v.sense_type_index('brown')] = 1.0
    frames.append(obs)
  return frames


def time_steps(agent, frames, n_steps=N_STEPS):
  """Mean microseconds per ``act`` over `n_steps` steps cycling through `frames`."""
  for obs in frames[:50]:
    agent.act(obs)
  n = len(frames)
  t0 = time.perf_counter()
  for k in range(n_steps):
    agent.act(frames[k % n])
  return (time.perf_counter() - t0) / n_steps * 1e6


def time_imitate(learner, frames, n_steps=N_STEPS):
  """(mean microseconds per ``act``, the fraction of steps the Policy moved the learner).

  Policy learning on these frames, which do not follow from the learner's moves, drifts
  its weights until the Policy idles and the learner wanders; so the weights are set back
  to their start (untimed) before each pass over the frames, and every timed step runs
  the Policy forward pass and its learning."""
  start = learner.networks.policy.weights.copy()
  seconds, by_policy, done = 0.0, 0, 0
  while done < n_steps:
    np.copyto(learner.networks.policy.weights, start)
    t0 = time.perf_counter()
    for obs in frames:
      learner.act(obs)
      by_policy += learner.motion_source == 'policy'
    seconds += time.perf_counter() - t0
    done += len(frames)
  return seconds / done * 1e6, by_policy / done


def main():
  """Builds the agents, times each mode, prints the figures."""
  v = vocabulary.Vocabulary()
  rng = np.random.default_rng(0)
  # enough un-used goals that Algorithm 1 never runs out during the observe timing
  watcher = brain.make_learner(v, np.random.default_rng(1), n_unused=N_STEPS // 50 + 60)
  observe = time_steps(watcher, observations(v, 1, rng, events_every=50))
  learner = brain.make_learner(v, np.random.default_rng(1), mode='imitate')
  learner.networks.sequence.table.set('Null', 'g1', 1.0)
  learner.networks.value.set_type('g1', 'red', 1.0)
  imitate_frames = observations(v, 1, rng)
  imitate, by_policy = time_imitate(learner, imitate_frames)
  # The timing is of the hot path only if the Policy moved the learner (not wander).
  assert by_policy >= 0.9, f'the Policy moved the learner on only {by_policy:.0%} of steps'
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, v, np.random.default_rng(2))
  perform = time_steps(teacher, observations(v, 0, rng, teacher=1))
  print(f'brain step, one agent, palette {list(v.palette)} '
        f'({len(v.vision_sensors)} sensors, {len(learner.nodes.goals)} learner goals):')
  print(f'  imitate (Policy forward + learning): {imitate:6.1f} us/step '
        f'(the Policy moved on {by_policy:.0%} of steps)')
  print(f'  observe (follow + Algorithm 1):      {observe:6.1f} us/step')
  print(f'  perform (teacher):                   {perform:6.1f} us/step')
  worst = max(imitate, observe, perform)
  print(f'  goal < {GOAL_US:.0f} us: {"met" if worst < GOAL_US else "NOT met"} '
        f'(worst {worst:.1f} us)')


if __name__ == '__main__':
  main()
