"""The completed wall of section 5 as geometry: a chain of discs that joins the two ends.

The paper's wall "grows from one end toward the other" and Figure 10 shows "completed
walls". Here (model choice) the wall is the set of *laid* discs (see `building.py`) that are
linked, disc to disc, to an end marker, two discs being linked when their surfaces are
at most ``tolerance`` apart (default `JOIN_TOLERANCE`, a quarter of a disc diameter).
The wall is *complete* when such links join one end marker to the other. All functions
are pure numpy over positions and radii, so constructed scenes test them exactly.
"""

import numpy as np

from vimaxson_mj import ufuncs

#: Largest surface-to-surface gap (m) between two linked discs: a quarter of the default
#: disc's diameter (0.16 m).
JOIN_TOLERANCE = 0.04


def links(xy, radius, tolerance=JOIN_TOLERANCE):
  """(K, K) bool: which of K discs are linked (surface gap <= `tolerance`), no self-links."""
  xy = np.asarray(xy, dtype=float).reshape(-1, 2)
  radius = np.asarray(radius, dtype=float)
  if radius.shape != (len(xy),):
    radius = np.broadcast_to(radius, (len(xy),))
  return _links(xy, radius, tolerance)


def _links(xy, radius, tolerance):
  """`links` of (K, 2) float `xy` and (K,) float `radius`, unchecked."""
  return _linked(_gaps(xy, radius), tolerance)


def _gaps(xy, radius):
  """(K, K) surface-to-surface gaps of (K, 2) float `xy` and (K,) float `radius`."""
  offset = xy[:, None] - xy[None]
  # np.linalg.norm(offset, axis=-1), as it computes it, without its checks.
  distance = np.sqrt(np.add.reduce(offset * offset, axis=-1))
  return distance - radius[:, None] - radius[None]


def _linked(gaps, tolerance):
  """(K, K) bool: the `gaps` at most `tolerance`, no self-links."""
  linked = gaps <= tolerance
  linked.reshape(-1)[::len(gaps) + 1] = False       # no self-links
  return linked


def hops_from(linked, start):
  """Hop count from node `start` to every node over `linked` (-1 where unreachable)."""
  neighbours = [[] for _ in range(len(linked))]
  for a, b in zip(*(axis.tolist() for axis in np.nonzero(linked))):
    neighbours[a].append(b)
  hops = [-1] * len(linked)
  hops[start] = 0
  frontier = [start]
  while frontier:                              # breadth first, one level at a time
    nxt = []
    for node in frontier:
      for other in neighbours[node]:
        if hops[other] < 0:
          hops[other] = hops[node] + 1
          nxt.append(other)
    frontier = nxt
  return np.array(hops)


def group_sizes(linked):
  """Sizes of the groups of nodes linked to each other, directly or through others."""
  sizes, seen = [], np.zeros(len(linked), dtype=bool)
  for k in range(len(linked)):
    if not seen[k]:
      group = hops_from(linked, k) >= 0
      seen |= group
      sizes.append(int(group.sum()))
  return sizes


def path(linked, start, goal, hops=None):
  """A shortest (fewest-hop) list of nodes from `start` to `goal`, or None if none.

  `hops` may give `hops_from(linked, start)` when it is already known.
  """
  hops = hops_from(linked, start) if hops is None else hops
  if hops[goal] < 0:
    return None
  route = [goal]
  while route[-1] != start:
    here = route[-1]
    route.append(int(np.flatnonzero(linked[here] & (hops == hops[here] - 1))[0]))
  return route[::-1]


class Wall:
  """The wall among candidate discs: which join an end, whether the ends are joined."""

  def __init__(self, candidates, xy, radius, ends, tolerance=JOIN_TOLERANCE):
    """`candidates`: indices of laid discs; `ends`: the (start, far) end marker indices.

    `xy` (M, 2) and `radius` (M,) cover every disc index used. The wall is listed from
    `ends[0]`, the end it grows from (green in section 5).
    """
    nodes = wall_nodes(candidates, ends)
    self._link(nodes, node_links(nodes, xy, radius, tolerance))

  @classmethod
  def of_links(cls, nodes, linked):
    """The wall of `wall_nodes` `nodes` linked as `linked` (`node_links`)."""
    wall = cls.__new__(cls)
    wall._link(nodes, linked)
    return wall

  def _link(self, nodes, linked):
    """Orders the wall's discs from the `linked` matrix of `nodes`."""
    from_start = hops_from(linked, 0)
    self.complete = bool(from_start[1] >= 0)
    self._nodes, self._linked, self._from_start = nodes, linked, from_start
    # Wall order: by hops from the start end, then (discs linked only to the far end,
    # which a complete wall has none of) by hops from the far end counted backwards.
    from_far = np.full(len(nodes), -1) if self.complete else hops_from(linked, 1)
    near = from_start >= 0
    k = np.flatnonzero(near | (from_far >= 0))
    k = k[k >= 2]
    order = k[np.lexsort((k, np.where(near[k], from_start[k], -from_far[k]), ~near[k]))]
    #: Disc indices of the wall (linked to an end), in chain order from the start end.
    self.discs = nodes[order].astype(int)

  @property
  def nodes(self):
    """The `wall_nodes` the wall is found among (the two ends first)."""
    return self._nodes

  @property
  def linked(self):
    """The (K, K) `node_links` matrix of `nodes`: which pairs touch."""
    return self._linked

  @property
  def chain(self):
    """The discs of a fewest-hop chain that joins the ends (end markers excluded); [] if
    the wall is not complete."""
    route = path(self._linked, 0, 1, self._from_start)
    return [int(self._nodes[k]) for k in route[1:-1]] if route else []


def wall_nodes(candidates, ends):
  """The nodes of a wall's graph: the (start, far) `ends`, then the `candidates`."""
  return np.concatenate(([int(ends[0]), int(ends[1])], np.asarray(candidates, dtype=int)))


def node_links(nodes, xy, radius, tolerance=JOIN_TOLERANCE):
  """`links` of the discs `nodes`, the discs being at (M, 2) `xy` with (M,) `radius`."""
  return _links(np.asarray(xy, dtype=float)[nodes], np.asarray(radius, dtype=float)[nodes],
                tolerance)


#: A bound (m) on the rounding of a gap `_gaps` computes among discs within
#: `SETTLED_EXTENT` of the origin: a few ulps of a distance of metres are below 1e-14.
GAP_ROUNDING = 1e-9
#: How far from the origin (m) the nodes lie for `GAP_ROUNDING` to bound the rounding.
SETTLED_EXTENT = 1e3


class Walls:
  """The `Wall` of each state in turn, the last one kept while its links do not change.

  Links are computed again only when they may have changed: not while the nodes are
  where they were at the last call (the same bytes), nor while no node has moved by a
  third of the slack since the links were last computed (the slack: the smallest
  distance from a computed gap to the tolerance, less rounding; a gap changes by at most
  the sum of its two discs' moves, each at most sqrt(2) times the largest coordinate
  change; `GAP_ROUNDING`), the nodes and radii being the same.
  """

  def __init__(self, tolerance=JOIN_TOLERANCE):
    self._tolerance = tolerance
    self._last = self._where = None    # the last wall, its nodes' bytes at the last call
    self._xy = self._radius = None     # the nodes' positions and radii at the last links
    self._slack = -np.inf

  def find(self, candidates, xy, radius, ends):
    """The `Wall` of `candidates` (as `Wall`), the last one if its nodes and links hold:
    its nodes near where they were (no links to compute), or linked as they were."""
    nodes = wall_nodes(candidates, ends)
    node_xy = np.asarray(xy, dtype=float)[nodes]
    node_radius = np.asarray(radius, dtype=float)[nodes]
    last, where = self._last, node_xy.tobytes() + node_radius.tobytes()
    same_nodes = last is not None and _same(last._nodes, nodes)
    if same_nodes and where == self._where:
      return last
    self._where = where
    if same_nodes and self._settled(node_xy, node_radius):
      return last
    gaps = _gaps(node_xy, node_radius)
    linked = _linked(gaps, self._tolerance)
    if not (same_nodes and _same(last._linked, linked)):
      self._last = Wall.of_links(nodes, linked)
    self._xy, self._radius = node_xy, node_radius.tobytes()
    self._slack = _slack(gaps, self._tolerance, node_xy)
    return self._last

  def _settled(self, node_xy, node_radius):
    """Whether the nodes (the last links' nodes) are linked as they were: their radii
    as they were and no move of a third of the slack (NaN: not settled)."""
    if node_radius.tobytes() != self._radius:
      return False
    moved = ufuncs.max_of(np.abs(node_xy - self._xy))
    return 3.0 * moved + 2.0 * GAP_ROUNDING < self._slack


def _slack(gaps, tolerance, xy):
  """The smallest distance of the computed `gaps` from `tolerance` (-inf when the nodes
  `xy` lie beyond `SETTLED_EXTENT`, where `GAP_ROUNDING` is no bound; NaN with a NaN)."""
  if not ufuncs.max_of(np.abs(xy)) < SETTLED_EXTENT:
    return -np.inf
  return ufuncs.min_of(np.abs(gaps - tolerance))


def _same(a, b):
  """Whether int or bool arrays `a` and `b` hold the same values in the same shape."""
  return a.shape == b.shape and a.tobytes() == b.tobytes()


def offsets(xy, ends_xy):
  """Signed distances (m) of points `xy` (K, 2) from the line through `ends_xy` (2, 2)."""
  xy, ends_xy = np.asarray(xy, dtype=float).reshape(-1, 2), np.asarray(ends_xy, dtype=float)
  axis = ends_xy[1] - ends_xy[0]
  rel = xy - ends_xy[0]
  return (rel[:, 0] * axis[1] - rel[:, 1] * axis[0]) / np.linalg.norm(axis)


def straightness(xy, ends_xy, agent_diameter):
  """RMS distance of `xy` from the end-to-end line, in agent diameters (None if empty)."""
  if not len(xy):
    return None
  return float(np.sqrt(np.mean(offsets(xy, ends_xy) ** 2)) / agent_diameter)


def min_discs(end_distance, end_radius, disc_radius, tolerance=JOIN_TOLERANCE):
  """The fewest discs of `disc_radius` that can join two ends `end_distance` apart."""
  span = end_distance - 2 * end_radius - tolerance   # what the discs and gaps must cover
  return max(0, int(np.ceil(span / (2 * disc_radius + tolerance) - 1e-9)))
