"""The one adapter between a world and a brain: observation dict -> percept, outputs -> action.

Contract (copied from the world's observation contract; V = ``Vocabulary(palette,
n_agents)``, T = len(V.sense_types), I = len(V.interactions), N = V.n_agents). The
environment's observation is a list with one dict per agent (in the wall task agent 0 is
the teacher, agent 1 the learner). Each dict holds float64 arrays:

==================================================  ============  ==============================
key                                                 shape         meaning
==================================================  ============  ==============================
``vision``                                          (4*T,)        bilateral vision sensors in
                                                                  ``V.vision_sensors`` order
                                                                  (type-major; DL, AL, DR, AR).
                                                                  Distance = clip(1 - gap /
                                                                  range, 0, 1), gap = surface
                                                                  to surface (1 at contact);
                                                                  angle = 1 - abs(bearing)/90;
                                                                  both 0 when no object of the
                                                                  type is in that half (left =
                                                                  bearing > 0, right <= 0, only
                                                                  abs(bearing) <= 90 seen);
                                                                  closest object per half; type
                                                                  ``agent`` sees other agents.
``touching``                                        (T,)          1 per type the body touches
                                                                  (a held disc does not count)
``holding``                                         (T,)          one-hot of the held disc's
                                                                  type, 0 when holding nothing
``carry_bump``                                      (T,)          1 per type the held disc
                                                                  touches (not its holder)
``events``                                          (N, I, T)     events seen this step:
                                                                  [actor, interaction, type of
                                                                  the object after it] = 1; own
                                                                  always, others' only with the
                                                                  object in the field of view
``emotes``                                          (N, 2)        grin / grimace of agent n seen
                                                                  this step
``others_touching/holding/carry_bump``              (N, T) each   tactile state of every agent,
                                                                  zero rows for agents not in
                                                                  view; own row = own state
``others_visible``                                  (N,)          1 where agent n is in view
                                                                  (own row 1)
``body``                                            (3,)          hunger, thirst, pain in [0, 1]
``performed``                                       (I + 2,)      own interactions and emotes
                                                                  performed on the last step
==================================================  ============  ==============================

Action (per agent): float vector of length ``len(V.actions)``: [turn_left deg in 0..4,
turn_right deg in 0..4, move_forward units in 0..4], then one trigger per interaction and
emote (fires when > 0.5). Motion model: net turn = TL - TR (degrees, counter-clockwise
positive), forward = MF + 0.1 * (TL + TR) units.

Model choice (outputs -> action): the movement outputs Turn_Left, Turn_Right and
Move_Forward are activations; each is clipped to [0, 1] and scaled to ``MAX_TURN`` = 4
degrees / ``MAX_FORWARD`` = 4 units. Exploration noise is added in ``agent`` before the
clip. An interaction or emote output node writes 1.0 to its trigger when its activation
exceeds the vocabulary's ``TRIGGER_THRESHOLD``, else 0.
"""

import collections

import numpy as np

from vimaxson_mj import vocabulary as vocab

MAX_TURN = 4.0
MAX_FORWARD = 4.0

Percept = collections.namedtuple('Percept', (
    'vision', 'touching', 'holding', 'carry_bump', 'events', 'emotes', 'others_touching',
    'others_holding', 'others_carry_bump', 'others_visible', 'body'))


class Adapter:
  """Checks and reads one agent's observation dict; writes its action vector."""

  def __init__(self, vocabulary, index):
    """Precomputes expected shapes and the action layout for agent `index`."""
    if not 0 <= index < vocabulary.n_agents:
      raise ValueError(f'agent index {index} out of range for {vocabulary.n_agents} agents')
    self.vocabulary, self.index = vocabulary, index
    t, i, n = len(vocabulary.sense_types), len(vocabulary.interactions), vocabulary.n_agents
    self.shapes = {
        'vision': (4 * t,), 'touching': (t,), 'holding': (t,), 'carry_bump': (t,),
        'events': (n, i, t), 'emotes': (n, 2), 'others_touching': (n, t),
        'others_holding': (n, t), 'others_carry_bump': (n, t), 'others_visible': (n,),
        'body': (3,)}
    self._items = tuple(self.shapes.items())
    self.n_actions = len(vocabulary.actions)
    self.n_interactions = i
    self._scale = np.array([MAX_TURN, MAX_TURN, MAX_FORWARD])

  def check(self, observation):
    """Raises ValueError naming the first missing key or wrongly shaped array."""
    if not isinstance(observation, collections.abc.Mapping):
      raise ValueError(f'agent {self.index}: the observation must be a dict, got '
                       f'{type(observation).__name__}')
    for key, shape in self._items:
      if key not in observation:
        raise ValueError(f'agent {self.index}: observation has no {key!r} (keys: '
                         f'{sorted(observation)})')
      got = getattr(observation[key], 'shape', None)
      if got != shape:
        got = np.shape(observation[key])
        raise ValueError(f'agent {self.index}: observation[{key!r}] has shape {got}, '
                         f'expected {shape} for palette {list(self.vocabulary.palette)} '
                         f'and {self.vocabulary.n_agents} agents')

  def percept(self, observation):
    """The Percept (views of the observation's arrays) after checking the observation."""
    self.check(observation)
    return Percept(*(observation[k] for k, _ in self._items))

  def action(self, motion, interactions, grin, grimace):
    """Action vector from motion activations (3,), interaction activations (I,), emotes."""
    act = np.zeros(self.n_actions)
    m = act[:3]
    np.maximum(motion, 0.0, out=m)
    np.minimum(m, 1.0, out=m)
    m *= self._scale
    k = 3 + self.n_interactions
    act[3:k] = interactions > vocab.TRIGGER_THRESHOLD
    act[k] = float(grin)
    act[k + 1] = float(grimace)
    return act


def empty_observation(vocabulary, index):
  """An all-zero observation dict for agent `index` (own row visible), for tests and tools."""
  shapes = Adapter(vocabulary, index).shapes
  obs = {k: np.zeros(s) for k, s in shapes.items()}
  obs['others_visible'][index] = 1.0
  obs['performed'] = np.zeros(len(vocabulary.interactions) + 2)
  return obs
