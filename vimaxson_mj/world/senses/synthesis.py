"""The agents' senses, synthesised from the MuJoCo state with numpy, for all agents at once.

Vision (paper section 2; docs/model.md "Senses"). For an agent at heading h and an object
whose centre lies at bearing b (radians, counter-clockwise from the heading, wrapped to
(-pi, pi]) and surface-to-surface gap g (metres):

* the object is seen only when |b| <= pi/2 (the 180-degree field in front);
* it is on the *left* when b > 0 and on the *right* when b <= 0;
* ``distance = clip(1 - g / range, 0, 1)`` (1 at contact, 0 at ``range`` or beyond;
  `linear_distance`), or with ``Layout.distance_sense='apparent-size'`` the object's
  angular size over its angular size at contact (`apparent_size`);
* ``angle = 1 - |b| / (pi/2)`` (1 dead ahead, 0 at 90 degrees to the side);
* the four sensors of a sense type read the one *closest* object of that type in the
  whole field, on the pair of its side, the other pair reading 0 (the model,
  ``Layout.closest='whole-field'``; two exactly as close on either side are both read);
  or, with ``'each-half'`` (the earlier reading, `vision`'s `per_half`), each pair reads
  the closest object of that type in its own half (both 0 when the half holds none). Sensors are ordered type-major, ``DL, AL, DR, AR`` (``RDL, RAL,
  RDR, RAR`` for red), as ``Vocabulary.vision_sensors``;
* with occlusion on (`Layout.occlusion`), an object is not seen when the ray from the
  agent's centre to its centre passes through a nearer object (a disc or another agent;
  not the agent itself nor the disc it carries): the disc behind a wall's tip is hidden
  by the tip.

Touch comes from MuJoCo contacts, including those inside the agents' contact gap (a few
millimetres of "whisker" that report a touch without exerting force). The body also feels
the arena's wall: ``touching_wall`` is [left, right], 1 where a contact of the body with a
reach wall lies in the front-left or front-right quarter (bearing in (0, FRONT] or
[-FRONT, 0], FRONT = 85 degrees: an agent sliding along a wall it is parallel to does
not feel it in front). What counts as a wall is the caller's mask of geoms
(`Layout.felt_walls`: the reach walls, or also the discs an agent cannot push).
"""

import functools

import numpy as np

HALF_FIELD = np.pi / 2
#: A wall contact within this bearing of the heading is felt in front (`touching_wall`).
WALL_FRONT = np.radians(85.0)


def relative_geometry(agent_xy, heading_cos_sin, object_xy):
  """Centre distances (A, M) and bearings (A, M) of objects seen from each agent.

  `heading_cos_sin` is (A, 2): the cosine and sine of each agent's heading.
  """
  # (2, A, M): the offsets' x and y, each a contiguous (A, M) block, in one subtraction.
  offset = object_xy.T[:, None, :] - agent_xy.T[:, :, None]
  dx, dy = offset
  return np.hypot(dx, dy), _bearing(offset, heading_cos_sin)


def _bearing(offset, heading_cos_sin):
  """Bearing (radians CCW from each heading) of the (2, A, M) offsets (dx, dy):
  ``arctan2(dy * c - dx * s, dx * c + dy * s)``, its four products in two."""
  axes = heading_cos_sin.T[:, :, None]                 # (2, A, 1): cos, sin
  times_cos, times_sin = offset * axes[0], offset * axes[1]   # (dx, dy) * c, * s
  return np.arctan2(times_cos[1] - times_sin[0], times_cos[0] + times_sin[1])


def in_field_of_view(bearing):
  """Whether each bearing lies in the 180-degree field in front of the agent."""
  return np.abs(bearing) <= HALF_FIELD


def occluded(distance, bearing, radius, occluder):
  """(A, M) bool: objects whose centre ray from each agent passes through an occluder.

  Args:
    distance, bearing: (A, M) centre distances and bearings of the objects.
    radius: (M,) the objects' radii.
    occluder: (A, M) bool, what may hide things from each agent.
  """
  # For the ray from agent a to object j, where each other object k lies along it and
  # how far from it.
  delta = bearing[:, :, None] - bearing[:, None, :]                  # (A, j, k)
  along = distance[:, None, :] * np.cos(delta)
  across = distance[:, None, :] * np.abs(np.sin(delta))
  blocks = (along > 0) & (along < distance[:, :, None]) & (across < radius[None, None, :])
  blocks &= occluder[:, None, :]
  m = distance.shape[1]
  blocks[:, np.arange(m), np.arange(m)] = False
  return blocks.any(axis=2)


def linear_distance(gap, sensor_range):
  """Distance activations ``clip(1 - gap / range, 0, 1)`` of surface gaps (any shape)."""
  # np.minimum and np.maximum, not np.clip, whose wrapper costs more than both ufuncs.
  return np.minimum(np.maximum(1.0 - gap / sensor_range, 0.0), 1.0)


def apparent_size(distance, radius, contact, sensor_range):
  """Distance activations read from apparent size: each object's angular radius seen
  from the agent, over its angular radius at contact (1 at contact, about
  ``contact / distance`` far away), 0 beyond the range (a gap of `sensor_range`).

  Args:
    distance: (A, M) centre distances; radius: (M,) the objects' radii;
    contact: (A, M) the centre distance at contact (agent radius plus object radius);
    sensor_range: the gap beyond which nothing is seen.
  """
  size = np.arcsin(np.minimum(radius[None, :] / np.maximum(distance, 1e-9), 1.0))
  at_contact = np.arcsin(radius[None, :] / contact)
  activation = np.minimum(size / at_contact, 1.0)
  activation[distance - contact >= sensor_range] = 0.0
  return activation


def vision(gap, bearing, seen, types, n_types, distance_activation, per_half=False):
  """The bilateral vision sensors of every agent.

  Args:
    gap: (A, M) surface-to-surface distances from each agent to each object.
    bearing: (A, M) bearings of the objects.
    seen: (A, M) bool, objects each agent sees: in its field of view, not itself, not
      what it holds (nor, with occlusion, what a nearer object hides).
    types: (M,) sense-type index of each object.
    n_types: number of sense types T.
    distance_activation: (A, M) each object's distance activation (`linear_distance`
      or `apparent_size`); a sensor reads that of the closest object (smallest gap).
    per_half: the closest object of each type in the whole field, read on its own
      side's pair (False: the model, `Layout.closest` 'whole-field'), or the closest in
      each half (True: 'each-half', the earlier reading).

  Returns:
    (A, 4 * T) activations, type-major in DL, AL, DR, AR order.
  """
  n_bins = gap.shape[0] * n_types * 2
  b, g = bearing[seen], gap[seen]                 # row-major over (agent, object)
  # One bin per (agent, type, side); side 0 = left (bearing > 0), 1 = right.
  bins = _left_bins(gap.shape[0], types, n_types)[seen] + (b <= 0)
  closest = np.empty(n_bins)
  closest.fill(np.inf)
  np.minimum.at(closest, bins, g)
  if not per_half:
    # Each (agent, type)'s closest over both halves; only it keeps its bin.
    both = np.minimum(closest[0::2], closest[1::2])
    closest[0::2] = closest[1::2] = both
  winner = g == closest[bins]
  # The activations of each bin's closest (of equally close ones, the last); a bin of
  # none reads 0 and 0.
  at = bins[winner]
  out = np.zeros((n_bins, 2))
  out[at, 0] = distance_activation[seen][winner]
  out[at, 1] = np.maximum(1.0 - np.abs(b[winner]) / HALF_FIELD, 0.0)
  return out.reshape(gap.shape[0], 4 * n_types)


def _left_bins(n_agents, types, n_types):
  """(A, M) int: the left-side bin ``(agent * T + type) * 2`` of each agent and object
  (made once per distinct `types`; read only)."""
  return _bins_of(n_agents, types.tobytes(), types.dtype, n_types)


@functools.lru_cache(maxsize=64)
def _bins_of(n_agents, types, dtype, n_types):
  """`_left_bins` of the sense types given by their bytes and dtype."""
  types = np.frombuffer(types, dtype=dtype)
  bins = (np.arange(n_agents)[:, None] * n_types + types[None, :]) * 2
  bins.flags.writeable = False
  return bins


def contact_matrix(contact_object, n_objects):
  """(M, M) bool: which objects touch, from the (ncon, 2) objects of the contacts' geoms
  (-1 for a geom of no object; a list of pairs or an array)."""
  # One row and column more, for the geoms of no object: -1 indexes them.
  touching = np.zeros((n_objects + 1, n_objects + 1), dtype=bool)
  if len(contact_object):
    a, b = zip(*_as_list(contact_object))
    touching[a, b] = touching[b, a] = True
  return touching[:n_objects, :n_objects]


def touching_wall(contact_object, contact_wall, contact_xy, n_discs, agent_xy,
                  heading_cos_sin):
  """(A, 2) float: 1 where an agent's body touches a reach wall in front, [left, right].

  Args:
    contact_object: (ncon, 2) object of each contact's geoms (-1 for a geom of no
      object; a list of pairs or an array); objects are the discs, then the agents.
    contact_wall: (ncon, 2) bool, whether each contact's geom is felt as a wall (a reach
      wall, and with ``Layout.felt_walls='immovable'`` a disc an agent cannot push; a
      list of pairs or an array).
    contact_xy: (ncon, 2) the contacts' points.
    agent_xy, heading_cos_sin: (A, 2) each agent's position and heading cos, sin.
  """
  out = np.zeros((len(agent_xy), 2))
  # The contacts of an agent (one slot) with a wall (the other slot): few, found in Python.
  contacts, agents = [], []
  for k, ((first, second), (first_wall, second_wall)) in enumerate(
      zip(_as_list(contact_object), _as_list(contact_wall))):
    if second_wall and first >= n_discs:
      contacts.append(k)
      agents.append(first - n_discs)
    if first_wall and second >= n_discs:
      contacts.append(k)
      agents.append(second - n_discs)
  if not contacts:
    return out
  # `_bearing` of each contact's offset: the same products and sums in Python floats,
  # one np.arctan2 over them all.
  points, where, axes = contact_xy.tolist(), agent_xy.tolist(), heading_cos_sin.tolist()
  ys, xs = [], []
  for k, a in zip(contacts, agents):
    dx, dy = points[k][0] - where[a][0], points[k][1] - where[a][1]
    c, s = axes[a]
    ys.append(dy * c - dx * s)
    xs.append(dx * c + dy * s)
  for a, b in zip(agents, np.arctan2(np.array(ys), np.array(xs)).tolist()):
    if abs(b) <= WALL_FRONT:
      out[a, int(b <= 0)] = 1.0
  return out


def _as_list(pairs):
  """`pairs` as a list (an array's `tolist`)."""
  return pairs if isinstance(pairs, list) else pairs.tolist()


def tactile(contact_object, n_discs, held, types, n_types):
  """Touching, holding and carry-bump signals per agent: one (3, A, T) array (unpacked,
  three contiguous (A, T) blocks).

  Args:
    contact_object: the (ncon, 2) objects of the contacts' geoms (-1 for a geom of no
      object; a list of pairs or an array); objects are the discs then the agents.
    n_discs: how many of the objects are discs.
    held: (A,) index of the disc each agent holds, -1 for none.
    types: (M,) sense-type index of each object.
    n_types: the number of sense types T.

  An agent touches a type when its body touches an object of that type other than the
  disc it holds; it is carry-bumped by a type when the disc it holds touches an object of
  that type other than its holder: each 0 or 1, the contact matrix's rows times the types'
  one-hot capped at 1, counted in Python over the few contacts.
  """
  held, types = held.tolist(), types.tolist()
  touching = [[0.0] * n_types for _ in held]
  holding = [[0.0] * n_types for _ in held]
  carry_bump = [[0.0] * n_types for _ in held]
  holders = {}                                     # disc: the agents holding it
  for agent, disc in enumerate(held):
    if disc >= 0:
      holding[agent][types[disc]] = 1.0
      holders.setdefault(disc, []).append(agent)
  for pair in _as_list(contact_object):
    first, second = pair
    if first < 0 or second < 0:
      continue
    for one, other in (pair, (second, first)):
      if one >= n_discs and other != held[one - n_discs]:   # a held disc is not touched
        touching[one - n_discs][types[other]] = 1.0
      for agent in holders.get(one, ()):
        if other != n_discs + agent:                         # nor is its holder bumped
          carry_bump[agent][types[other]] = 1.0
  return np.array([touching, holding, carry_bump])


def others_tactile(in_view, tactile_senses):
  """(3, A, A, T): `tactile`'s (3, A, T) senses of each agent (actor) as each observer
  sees them, 0 where out of view; `in_view` (A, A) float, observer by actor."""
  return in_view[None, :, :, None] * tactile_senses[:, None]
