"""The completed wall of section 5 as geometry: a chain of discs that joins the two ends.

The paper's wall "grows from one end toward the other" and Figure 10 shows "completed
walls". Here (model choice) the wall is the set of *laid* discs (see `wall.py`) that are
linked, disc to disc, to an end marker, two discs being linked when their surfaces are
at most ``tolerance`` apart (default `JOIN_TOLERANCE`, a quarter of a disc diameter).
The wall is *complete* when such links join one end marker to the other. All functions
are pure numpy over positions and radii, so constructed scenes test them exactly.
"""

import collections

import numpy as np

#: Largest surface-to-surface gap (m) between two linked discs: a quarter of the default
#: disc's diameter (0.16 m).
JOIN_TOLERANCE = 0.04


def links(xy, radius, tolerance=JOIN_TOLERANCE):
  """(K, K) bool: which of K discs are linked (surface gap <= `tolerance`), no self-links."""
  xy = np.asarray(xy, dtype=float).reshape(-1, 2)
  radius = np.broadcast_to(np.asarray(radius, dtype=float), (len(xy),))
  gap = np.linalg.norm(xy[:, None] - xy[None], axis=-1) - radius[:, None] - radius[None]
  linked = gap <= tolerance
  np.fill_diagonal(linked, False)
  return linked


def hops_from(linked, start):
  """Hop count from node `start` to every node over `linked` (-1 where unreachable)."""
  hops = np.full(len(linked), -1)
  hops[start] = 0
  queue = collections.deque([start])
  while queue:
    node = queue.popleft()
    for nxt in np.flatnonzero(linked[node] & (hops < 0)):
      hops[nxt] = hops[node] + 1
      queue.append(nxt)
  return hops


def path(linked, start, goal):
  """A shortest (fewest-hop) list of nodes from `start` to `goal`, or None if none."""
  hops = hops_from(linked, start)
  if hops[goal] < 0:
    return None
  route = [goal]
  while route[-1] != start:
    here = route[-1]
    route.append(int(next(n for n in np.flatnonzero(linked[here])
                          if hops[n] == hops[here] - 1)))
  return route[::-1]


class Wall:
  """The wall among candidate discs: which join an end, whether the ends are joined."""

  def __init__(self, candidates, xy, radius, ends, tolerance=JOIN_TOLERANCE):
    """`candidates`: indices of laid discs; `ends`: the (start, far) end marker indices.

    `xy` (M, 2) and `radius` (M,) cover every disc index used. The wall is listed from
    `ends[0]`, the end it grows from (green in section 5).
    """
    candidates = [int(c) for c in candidates]
    nodes = [int(ends[0]), int(ends[1])] + candidates
    xy = np.asarray(xy, dtype=float)
    linked = links(xy[nodes], np.asarray(radius, dtype=float)[nodes], tolerance)
    from_start, from_far = hops_from(linked, 0), hops_from(linked, 1)
    joined = (from_start >= 0) | (from_far >= 0)
    route = path(linked, 0, 1)
    self.complete = route is not None
    #: The chain that joins the ends (complete walls), end markers excluded.
    self.chain = [nodes[k] for k in route[1:-1]] if route else []
    # Wall order: by hops from the start end, then (discs linked only to the far end)
    # by hops from the far end counted backwards.
    order = sorted((k for k in range(2, len(nodes)) if joined[k]),
                   key=lambda k: ((0, from_start[k]) if from_start[k] >= 0
                                  else (1, -from_far[k])))
    #: Disc indices of the wall (linked to an end), in chain order from the start end.
    self.discs = np.array([nodes[k] for k in order], dtype=int)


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
