"""Exploration noise: which motion outputs get it, and how much (model choice).

The paper describes no exploration. Before the maximally responding output is chosen
(the output credited by Policy learning) and the outputs are clipped and scaled to the
action, ``noise`` x U(0, 1) is added to the motion outputs that ``Params.exploration``
names: ``'all'`` (the brain's default) Turn_Left, Turn_Right and Move_Forward alike, so
any of the three can win the credit and learning, not the noise, decides which rise
(docs/model.md); ``'turns'`` Turn_Left and Turn_Right only (the experiment's choice:
Move_Forward then wins the credit only if its own output beats both noisy turns, which
with small weights it almost never does, so its weights cannot rise and Figure 9's
finding is built in); ``'none'`` no noise. Amplitude: learner 1.0 (up to 4 degrees or 4
units), teacher 0.05.

``Params.noise_centred`` draws the noise from U(-0.5, 0.5) instead (the experiment's
choice). Shifting every output by the same 0.5 leaves the credited output, the argmax,
where it was: exploration chooses what learning credits exactly as before, but it no
longer pushes the body, which U(0, 1) did (on average half of each noisy output: with
noise on Move_Forward 2 units a step, five times the teacher's speed, so that the
learner could not turn in to the wall's tip). Outputs below 0 are cut to 0 by the
adapter, as any negative activation is.
"""

LEARNER_NOISE = 1.0
TEACHER_NOISE = 0.05
#: Exploration rules: which motion outputs (TL, TR, MF) get exploration noise.
EXPLORATION = {'all': (0, 1, 2), 'turns': (0, 1), 'none': ()}


def explored_outputs(exploration):
  """Motion output indices that `exploration` adds noise to; ValueError if unknown."""
  if not isinstance(exploration, str) or exploration not in EXPLORATION:
    raise ValueError(f'unknown exploration {exploration!r}: valid values are '
                     f'{list(EXPLORATION)}')
  return EXPLORATION[exploration]


def explore(rng, motion, params):
  """Adds params.noise x U(0, 1) (U(-0.5, 0.5) if params.noise_centred) to the motion
  outputs params.exploration names."""
  outputs = explored_outputs(params.exploration)
  if outputs:
    draw = rng.random(len(outputs))
    if params.noise_centred:
      draw -= 0.5
    if outputs == tuple(range(len(motion))):  # every output: the same sums, no gather
      motion += params.noise * draw
    else:
      motion[list(outputs)] += params.noise * draw
  return motion
