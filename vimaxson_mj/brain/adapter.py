"""The one adapter between a world and a brain: observation dict -> percept, outputs -> action.

The contract (observation keys, shapes and meaning; the action layout) is
`vimaxson_mj.contract`'s.

Model choice (outputs -> action): the movement outputs Turn_Left, Turn_Right and
Move_Forward are activations in [0, 1] scaled to ``contract.MOTION_LIMITS`` (4 degrees,
4 degrees, 4 units); negative activations are 0. The paper caps each turn at 4 degrees
but does not say how larger activations map to it (``saturation``):

* ``'clip'``: each activation is clipped to 1 on its own, so two turns above 1 both give
  4 degrees and cancel (an agent seeing discs close on both sides stops steering);
* ``'scale'``: when a turn exceeds 1 both turns are divided by the larger, so the turn
  keeps its direction and the other its proportion (Move_Forward is clipped alone).

Exploration noise is added in ``agent`` before either. An interaction or emote output node writes 1.0 to its trigger when its activation
exceeds the vocabulary's ``TRIGGER_THRESHOLD``, else 0.
"""

import collections
import operator

import numpy as np

from vimaxson_mj import contract
from vimaxson_mj import vocabulary as vocab

Percept = collections.namedtuple('Percept', contract.PERCEPT_KEYS)
_SHAPE = operator.attrgetter('shape')
#: Mappings known without asking `collections.abc` (an observation is one of these).
_DICTS = (dict, collections.OrderedDict)
#: How turn activations above 1 meet the cap (module docstring).
SATURATIONS = ('clip', 'scale')


def check_saturation(saturation):
  """ValueError unless `saturation` is one of SATURATIONS."""
  if saturation not in SATURATIONS:
    raise ValueError(f'unknown turn saturation {saturation!r}: valid values are '
                     f'{list(SATURATIONS)}')


class Adapter:
  """Checks and reads one agent's observation dict; writes its action vector."""

  def __init__(self, vocabulary, index, saturation='clip'):
    """Precomputes expected shapes and the action layout for agent `index`; `saturation`
    is how turn activations above 1 map to the 4-degree cap (module docstring)."""
    check_saturation(saturation)
    if not 0 <= index < vocabulary.n_agents:
      raise ValueError(f'agent index {index} out of range for {vocabulary.n_agents} agents')
    self.vocabulary, self.index = vocabulary, index
    shapes = contract.observation_shapes(vocabulary)
    self.shapes = {k: shapes[k] for k in contract.PERCEPT_KEYS}
    self._items = tuple(self.shapes.items())
    self.n_actions = len(vocabulary.actions)
    self.n_interactions = len(vocabulary.interactions)
    self._scale = np.array(contract.MOTION_LIMITS)
    self._scale_turns = saturation == 'scale'
    # The observation row of each agent (a slice where there is one), or None where the
    # rows are in agent order.
    rows = contract.as_slice(np.argsort(contract.agent_order(vocabulary.n_agents, index)))
    self._rows = None if isinstance(rows, slice) and rows == slice(None) else rows
    self._keys = tuple(self.shapes)
    self._shapes = tuple(self.shapes.values())

  def check(self, observation):
    """Raises ValueError naming the first missing key or wrongly shaped array."""
    if (type(observation) not in _DICTS
        and not isinstance(observation, collections.abc.Mapping)):
      raise ValueError(f'agent {self.index}: the observation must be a dict, got '
                       f'{type(observation).__name__}')
    try:
      if tuple(map(_SHAPE, map(observation.__getitem__, self._keys))) == self._shapes:
        return                                  # every key there, every shape as expected
    except (KeyError, AttributeError):
      pass                                      # the loop below says which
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
    """The Percept after checking the observation: its arrays, the per-agent ones
    (`contract.AGENT_KEYS`, observer first) put back in agent order, as the brain
    addresses agents by index."""
    self.check(observation)
    if self._rows is None:
      return Percept._make(map(observation.__getitem__, self._keys))
    return Percept._make(observation[k][self._rows] if k in contract.AGENT_KEYS
                         else observation[k] for k in self._keys)

  def action(self, motion, interactions, grin, grimace):
    """Action vector from motion activations (3,), interaction activations (I,), emotes."""
    act = np.zeros(self.n_actions)
    m = act[:3]
    np.maximum(motion, 0.0, out=m)
    if self._scale_turns:
      larger = max(m[0], m[1])
      if larger > 1.0:
        m[:2] /= larger
    np.minimum(m, 1.0, out=m)
    m *= self._scale
    k = 3 + self.n_interactions
    act[3:k] = interactions > vocab.TRIGGER_THRESHOLD
    act[k] = float(grin)
    act[k + 1] = float(grimace)
    return act


def empty_observation(vocabulary, index):
  """An all-zero observation dict for agent `index` (own row, 0, visible), for tests and
  tools."""
  Adapter(vocabulary, index)            # checks the index
  obs = {k: np.zeros(s) for k, s in contract.observation_shapes(vocabulary).items()}
  obs['others_visible'][contract.agent_row(vocabulary.n_agents, index, index)] = 1.0
  return obs
