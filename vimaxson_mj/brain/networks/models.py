"""The two innate Model Networks (paper section 4.2, Figures 5 and 6): one-to-one mappings
from what the learner senses of the teacher to the learner's own nodes.

* Interaction-Model: a seen interaction of the teacher (sensor node ``Seen_Pick_Up``, ...)
  -> the learner's own interaction output node (``Pick_Up``, ...). Its output is the
  vector A of Algorithm 1.
* Detection-Model: the learner's Teacher Detection Nodes (``Teacher_Null``,
  ``Teacher_Touching_Red``, ...) -> the learner's detection nodes (``Null``,
  ``Touching_Red``, ...). The Teacher Detection Nodes are the innate Detection rule applied
  to the teacher's tactile state (``others_touching/holding/carry_bump`` of the teacher's
  row of the observation).

Model choice: while observing, the learner's detection vector D *is* the Detection-Model's
output (the teacher's state), so Algorithm 1 runs on the teacher's states and events. When
the teacher is out of view (``others_visible`` 0, its rows all zero) its state is unknown
(``sequence.UNKNOWN``), not Null.
"""

import numpy as np

from vimaxson_mj.brain.networks import detection as detection_lib
from vimaxson_mj.brain.networks import sequence as sequence_lib
from vimaxson_mj.brain import weights as weights_lib


class InteractionModel:
  """Innate one-to-one map: teacher's seen interactions -> own interaction outputs."""

  def __init__(self, nodes):
    """Identity weights from ``Seen_<interaction>`` nodes to the interaction outputs."""
    self.nodes = nodes
    rows = tuple(f'Seen_{a}' for a in nodes.interactions)
    self.table = weights_lib.WeightTable(rows, nodes.interactions, np.eye(len(rows)),
                                         'Interaction-Model')

  def forward(self, actor_events):
    """Interaction output vector A from one actor's events array (I, T)."""
    seen = (actor_events > 0.5).any(axis=1).astype(float)
    return seen @ self.table.weights

  def nonzero(self):
    """List of (seen node, interaction output, weight) for the innate connections."""
    return self.table.nonzero()

  def describe(self):
    """Text listing of the innate connections."""
    return self.table.describe()


class DetectionModel:
  """Innate one-to-one map: Teacher Detection Nodes -> own detection nodes."""

  def __init__(self, nodes):
    """Identity weights from ``Teacher_<node>`` to every detection node."""
    self.nodes = nodes
    self.teacher_detection = detection_lib.Detection(nodes)
    rows = tuple(f'Teacher_{d}' for d in nodes.detection)
    self.table = weights_lib.WeightTable(rows, nodes.detection, np.eye(len(rows)),
                                         'Detection-Model')
    self._map = np.argmax(self.table.weights, axis=1)

  def forward(self, touching, holding, carry_bump, visible):
    """Learner detection index for the teacher's tactile rows (UNKNOWN when not visible)."""
    if not visible:
      return sequence_lib.UNKNOWN
    return int(self._map[self.teacher_detection.detect(touching, holding, carry_bump)])

  def nonzero(self):
    """List of (teacher detection node, detection node, weight) connections."""
    return self.table.nonzero()

  def describe(self):
    """Text listing of the innate connections."""
    return self.table.describe()
