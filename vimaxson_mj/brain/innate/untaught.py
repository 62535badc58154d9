"""What an agent acts on in a conjunctive state that nothing was taught to (model choice).

Conjunctive detection (section 6.2, docs/model.md) replaces ``Carry_Bump_X`` by
``Carry_Bump_X_Holding_Y``. A conjunction the agent never saw used (the wall teaches
``Carry_Bump_Brown_Holding_Red`` and ``Carry_Bump_Green_Holding_Brown``) has no Sequence
and no Interaction weight, so in it no goal is active and nothing is done: the agent
wanders. The paper says nothing of such a state. Two readings (`UNTAUGHT`):

* ``'nothing'`` (default): the conjunction is the agent's state like any other; it wanders
  until the bump ends.
* ``'holding'``: a conjunction that drives nothing (no weight out of it in the Sequence or
  the Interaction Network) does not hide the simple ``Holding_Y`` node it replaced: the
  agent acts on ``Holding_Y``, its goal and its interaction. Holding red against a stray
  green disc it keeps approaching brown; holding a green disc that touches brown it drops
  it (``Holding_Green -> Drop``). A taught conjunction acts as before.

Only the agent's own weights decide; the Detection Network, and so what a learner
observes and learns (Algorithm 1 on the teacher's detection state), are unchanged.
"""

import numpy as np

from vimaxson_mj.brain import nodes as nodes_lib

UNTAUGHT = ('nothing', 'holding')


def check_untaught(choice):
  """ValueError unless `choice` is one of `UNTAUGHT`."""
  if choice not in UNTAUGHT:
    raise ValueError(f'unknown untaught_conjunction {choice!r}: valid are {list(UNTAUGHT)}')


def holding_of(nodes):
  """(detection nodes,) int: for each conjunction its ``Holding_Y`` node, -1 elsewhere."""
  out = np.full(len(nodes.detection), -1, dtype=int)
  for bumped, held in nodes.conjunction_pairs:
    conj = nodes.detection_index(nodes_lib.conjunction(bumped, held))
    out[conj] = nodes.detection_index(nodes_lib.detection_node('Holding', held))
  return out


class ActingState:
  """The detection state an agent acts on, from the one its Detection Network gives."""

  def __init__(self, nodes, choice='nothing'):
    """For the detection bank of `nodes` under reading `choice` (`UNTAUGHT`)."""
    check_untaught(choice)
    self._holding = holding_of(nodes) if choice == 'holding' else None

  def of(self, state, sequence_weights, interaction_weights):
    """`state`, or its ``Holding_Y`` node if it is a conjunction that drives nothing."""
    if self._holding is None or self._holding[state] < 0:
      return state
    if sequence_weights[state].any() or interaction_weights[state].any():
      return state
    return int(self._holding[state])
