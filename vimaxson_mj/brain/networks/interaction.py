"""The Interaction Network (paper section 2.4): detection nodes -> interaction outputs, learned.

``WA[d, a]`` drives interaction output a while detection node d is active; an output fires
(its action-vector trigger) when its activation exceeds the vocabulary's trigger
threshold. Its weights are set by goal-sequence learning (``sequence.sequence_learning``).
"""

from vimaxson_mj.brain import weights as weights_lib


class Interaction(weights_lib.DetectionNetwork):
  """First-order Interaction Network: weights WA[detection node, interaction output]."""

  COLUMNS = 'interactions'
  NAME = 'Interaction'
