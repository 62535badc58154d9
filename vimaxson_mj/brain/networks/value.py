"""The Value Network (paper sections 2.2 and 3): goal nodes -> reinforcement nodes, learned.

``V[g, i]`` is the agent's attitude, for goal g, toward the objects sensor i sees. The
Policy Network's learning uses only its sign (see ``policy.reinforcement``).

Event-based learning (section 3): when a goal node changes by a large amount on the same
step as a perceived event, the weights between that goal and all four vision sensors of
the event's object type (DL, AL, DR, AR) are *set*: +1 when the goal fell (the object
satisfies it), -1 when it rose (the object thwarts it).

Model choices: "large" is ``LARGE_CHANGE`` = 0.1 of activation in one control step
(goal activations live in [0, 1]; drives change slowly except when an interaction acts on
them, an un-used goal falls by 1, the Vicarious node by 0.5); the weight is set to +-1,
not to the size of the change, since only its sign is ever read.
"""

import numpy as np

from vimaxson_mj.brain import weights as weights_lib

LARGE_CHANGE = 0.1
#: Which Value rows reinforce the Policy (`Params.reinforcement`). 'in-control': the row
#: of the goal in control, the goal Policy learning credits (docs/model.md's reading of
#: section 3). 'all-goals': the Value Network read as the first-order network of
#: section 2.2 and Figure 3, "fully connected from the goal nodes to the reinforcement
#: nodes": R_i = sum_g G_g V[g, i], so an active goal that values an object (the
#: Vicarious node at rest) reinforces the goal in control for approaching it too. With
#: one active goal (the wall) both give the same signs.
REINFORCEMENT = ('in-control', 'all-goals')


class Value:
  """First-order Value Network: weights V[goal, reinforcement node]."""

  def __init__(self, nodes, weights=None):
    """Zero (or given) weights from the goal bank to the reinforcement nodes of `nodes`."""
    self.nodes = nodes
    self.table = weights_lib.WeightTable(nodes.goals, nodes.reinforcement, weights, 'Value')

  @property
  def weights(self):
    """The weight array V[goal, reinforcement node]."""
    return self.table.weights

  def nonzero(self):
    """List of (goal, reinforcement node, weight) for every non-zero weight."""
    return self.table.nonzero()

  def describe(self):
    """Text listing of the non-zero weights."""
    return self.table.describe()

  def set_type(self, goal, sense_type, value):
    """Sets the weights from goal node `goal` to the four sensors of `sense_type`."""
    self.weights[self.nodes.goal(goal), self.nodes.sensors_of(sense_type)] = value

  def valued_types(self, goal):
    """Sense types whose sensors have a non-zero weight from goal node `goal`."""
    row = self.weights[self.nodes.goal(goal)]
    types = self.nodes.vocabulary.sense_types
    return tuple(t for k, t in enumerate(types) if row[4 * k:4 * k + 4].any())


def sensor_mask(object_types):
  """Boolean mask over the sensor bank selecting the four sensors of each given type."""
  return np.repeat(np.asarray(object_types) > 0.5, 4)


def value_learning(weights, goal, delta, mask, threshold=LARGE_CHANGE):
  """Sets V[goal, mask] to +1 if the goal fell by >= threshold, -1 if it rose; else no-op.

  Returns True when weights were set.
  """
  if abs(delta) < threshold or not mask.any():
    return False
  weights[goal, mask] = 1.0 if delta < 0 else -1.0
  return True


def check_reinforcement(name):
  """Raises ValueError unless `name` is one of `REINFORCEMENT`."""
  if name not in REINFORCEMENT:
    raise ValueError(f'unknown reinforcement {name!r}: valid are {list(REINFORCEMENT)}')


def reinforcement_row(weights, goals, out):
  """The Value Network's first-order output R_i = sum_g G_g V[g, i] (into `out`)."""
  return np.dot(goals, weights, out=out)
