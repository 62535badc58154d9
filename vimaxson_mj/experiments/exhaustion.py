"""When a run can build no more: no agent holds a disc and none would work any disc left.

An agent changes the material only through its Interaction Network: holding nothing, it
picks up or colours a disc it touches when its ``Touching_X`` node drives ``Pick_Up`` or
a ``Colour_*`` output (``Null`` touches nothing, and ``Holding``/``Carry_Bump`` nodes,
conjunctive ones too, are active only while it holds a disc). Laid discs are set in
place, so an agent cannot push them either. So once no agent holds a disc, every agent
acting has finished observing (it learns no new interaction), and no movable disc has a
colour X that an acting agent works when touching it, the world's material can no longer
change and the run's outcome is decided. `experiment.Run` then stops, unless the drives
are on (survival still counts after the building is decided). In the wall's table every
unfinished run had coloured its last red disc green long before its step budget.
"""

import functools

import numpy as np

from vimaxson_mj.brain import nodes as nodes_lib

#: Interaction outputs that change a touched disc (eat and drink do not make material).
_WORKING = ('Pick_Up',)
_COLOURING = 'Colour_'


@functools.lru_cache(maxsize=None)
def _working_columns(interactions):
  """Indices of the interaction outputs in `interactions` that pick up or colour."""
  return np.array([i for i, name in enumerate(interactions)
                   if name in _WORKING or name.startswith(_COLOURING)], dtype=int)


def worked_types(agent):
  """Sense-type names of the discs `agent` picks up or colours when touching them."""
  n = agent.nodes
  types = n.tactile_types
  # The Touching_X nodes are one block of the detection bank, in tactile-type order.
  first = n.detection_index(nodes_lib.detection_node('Touching', types[0]))
  rows = agent.networks.interaction.weights[first:first + len(types)]
  # Checked every control step; the weights change at a few learning steps only.
  return _worked(rows.tobytes(), rows.dtype.str, rows.shape, types, n.interactions)


@functools.lru_cache(maxsize=256)
def _worked(rows, dtype, shape, types, interactions):
  """`worked_types` of the Touching_X rows (their bytes, dtype and shape) of an
  Interaction Network whose outputs are `interactions`."""
  rows = np.frombuffer(rows, dtype=dtype).reshape(shape)
  works = (rows[:, _working_columns(interactions)] > 0).any(axis=1)
  return frozenset(t for t, w in zip(types, works) if w)


def exhausted(world, agents):
  """Whether nothing is left that the acting `agents` (None: taken out) would work."""
  if max(world.held.tolist()) >= 0:
    return False
  acting = [a for a, active in zip(agents, world.active.tolist())
            if a is not None and active]
  if any(a.mode == 'observe' for a in acting):
    return False
  worked = set().union(*(worked_types(a) for a in acting))
  if not worked:
    return True
  names = world.vocabulary.sense_types
  return not any(names[t] in worked
                 for t, movable in zip(world.types.tolist(), world.movable.tolist())
                 if movable)
