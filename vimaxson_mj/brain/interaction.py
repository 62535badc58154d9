"""The Interaction Network (paper section 2.4): detection nodes -> interaction outputs, learned.

``WA[d, a]`` drives interaction output a while detection node d is active; an output fires
(its action-vector trigger) when its activation exceeds the vocabulary's trigger
threshold. Its weights are set by goal-sequence learning (``sequence.sequence_learning``).
"""

from vimaxson_mj.brain import weights as weights_lib


class Interaction:
  """First-order Interaction Network: weights WA[detection node, interaction output]."""

  def __init__(self, nodes, weights=None):
    """Zero (or given) weights from the detection nodes to the interaction outputs."""
    self.nodes = nodes
    self.table = weights_lib.WeightTable(nodes.detection, nodes.interactions, weights,
                                         'Interaction')

  @property
  def weights(self):
    """The weight array WA[detection node, interaction output]."""
    return self.table.weights

  def forward(self, detection_index):
    """Interaction output activations for the (one-hot) detection state (a view)."""
    return self.table.weights[detection_index]

  def nonzero(self):
    """List of (detection node, interaction output, weight) for non-zero weights."""
    return self.table.nonzero()

  def describe(self):
    """Text listing of the non-zero weights."""
    return self.table.describe()
