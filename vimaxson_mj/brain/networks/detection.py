"""The Detection Network (paper section 2.3): innate, tactile signals -> one detection node.

Inputs are the three tactile vectors of the observation contract (one entry per sense
type): ``touching`` (the body touches a disc of that type), ``holding`` (one-hot of the
held disc's type) and ``carry_bump`` (the held disc touches a disc of that type). Exactly
one detection node is active, by the rule of docs/model.md:

1. ``Carry_Bump_X`` if the agent holds a disc whose type is not X and that disc touches
   a disc of type X; else
2. ``Holding_X`` if the agent holds a disc of type X; else
3. ``Touching_X`` if the body touches a disc of type X; else
4. ``Null``.

With conjunctive detection (``Nodes(conjunctive=True)``, the paper's future work of
section 6.2) rule 1 names the held type too: ``Carry_Bump_X_Holding_Y`` (the held disc is
of type Y), so that "bumped green while holding brown" and "bumped green while holding
red" are two states the Sequence and Interaction Networks can tell apart.

Model choice (tie-break): when several types qualify at the same level (e.g. the held disc
bumps a brown and a green disc at once), the type that comes first in sense-type order
wins, i.e. palette order, then food, water, sharp. The rule is memoryless, as an innate
network should be. The ``agent`` sense type takes no part: agents are not discs one
interacts with, so touching another agent leaves the detection state unchanged.
"""

from vimaxson_mj.brain import nodes as nodes_lib

THRESHOLD = 0.5


class Detection:
  """The innate Detection Network of one agent."""

  def __init__(self, nodes):
    """Precomputes the priority order of the detection nodes for `nodes`."""
    self.nodes = nodes
    types = nodes.vocabulary.sense_types
    index = [types.index(t) for t in nodes.tactile_types]
    n = len(index)
    self._n = n
    # candidate k (carry-bump block, holding block, touching block) -> detection index
    kinds = (2, 1, 0)  # positions of Carry_Bump, Holding, Touching in DETECTION_KINDS
    self._index = index
    self._nodes = [1 + kind * n + t for kind in kinds for t in range(n)]
    self._conjunctive = nodes.conjunctive
    self._first_conjunction = 1 + 3 * n
    self.rows = tuple(f'{k}:{t}' for k in ('touching', 'holding', 'carry_bump')
                      for t in nodes.tactile_types)
    self.cols = nodes.detection

  def detect(self, touching, holding, carry_bump):
    """Index of the one active detection node for the given tactile vectors: the first
    candidate above THRESHOLD of carry-bump (not of the held type), holding, touching."""
    n, idx = self._n, self._index
    holding = holding.tolist()
    held = [holding[i] > THRESHOLD for i in idx]
    if True in held:
      first_held = held.index(True)
      carry_bump = carry_bump.tolist()
      for k, i in enumerate(idx):
        if carry_bump[i] > THRESHOLD and not held[k]:
          if self._conjunctive:
            return self._conjunction(k, first_held)
          return self._nodes[k]
      return self._nodes[n + first_held]
    touching = touching.tolist()
    for k, i in enumerate(idx):
      if touching[i] > THRESHOLD:
        return self._nodes[2 * n + k]
    return 0

  def _conjunction(self, bumped, held):
    """Index of ``Carry_Bump_<bumped>_Holding_<held>`` (tactile-type positions)."""
    return self._first_conjunction + bumped * (self._n - 1) + held - (held > bumped)

  def name(self, index):
    """Name of detection node `index` (``None`` for the unknown state -1)."""
    return None if index < 0 else self.nodes.detection[index]

  def nonzero(self):
    """The innate excitatory connections (tactile input, detection node, 1.0)."""
    n = self._n
    out = []
    for block, kind in enumerate(nodes_lib.DETECTION_KINDS):
      for t in range(n):
        out.append((self.rows[block * n + t], self.cols[1 + block * n + t], 1.0))
    return out

  def describe(self):
    """Text description of the innate wiring and its priority rule."""
    return ('Detection (innate): Carry_Bump_X > Holding_X > Touching_X > Null; ties by '
            f'sense-type order {list(self.nodes.tactile_types)}')
