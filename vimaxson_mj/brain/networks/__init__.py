"""The seven networks of Figure 1, held together by name."""

from vimaxson_mj.brain.networks import detection as detection_lib
from vimaxson_mj.brain.networks import interaction as interaction_lib
from vimaxson_mj.brain.networks import models as models_lib
from vimaxson_mj.brain.networks import policy as policy_lib
from vimaxson_mj.brain.networks import sequence as sequence_lib
from vimaxson_mj.brain.networks import value as value_lib


class Networks:
  """The seven networks of Figure 1 plus the follow-the-teacher network, by name."""

  NAMES = ('policy', 'value', 'detection', 'interaction', 'sequence', 'interaction_model',
           'detection_model')

  def __init__(self, nodes, policy=None):
    """Fresh networks over `nodes`: learned ones zero (or the given Policy weights)."""
    self.policy = policy_lib.Policy(nodes, policy)
    self.value = value_lib.Value(nodes)
    self.detection = detection_lib.Detection(nodes)
    self.interaction = interaction_lib.Interaction(nodes)
    self.sequence = sequence_lib.Sequence(nodes)
    self.interaction_model = models_lib.InteractionModel(nodes)
    self.detection_model = models_lib.DetectionModel(nodes)

  def __iter__(self):
    """Iterates over (name, network) pairs."""
    return ((n, getattr(self, n)) for n in self.NAMES)

  def describe(self):
    """Text listing of the learned networks' non-zero weights (Figure 7; Policy omitted)."""
    return '\n'.join(getattr(self, n).describe() for n in ('sequence', 'interaction', 'value'))
