"""The agents' senses, synthesised from the MuJoCo state with numpy, for all agents at once.

Vision (paper section 2; design.md "Senses"). For an agent at heading h and an object
whose centre lies at bearing b (radians, counter-clockwise from the heading, wrapped to
(-pi, pi]) and surface-to-surface gap g (metres):

* the object is seen only when |b| <= pi/2 (the 180-degree field in front);
* it is on the *left* when b > 0 and on the *right* when b <= 0;
* ``distance = clip(1 - g / range, 0, 1)`` (1 at contact, 0 at ``range`` or beyond);
* ``angle = 1 - |b| / (pi/2)`` (1 dead ahead, 0 at 90 degrees to the side);
* each of the four sensors of a sense type reads the *closest* object of that type in its
  half (both 0 when the half holds none). Sensors are ordered type-major, ``DL, AL, DR,
  AR`` (``RDL, RAL, RDR, RAR`` for red), as ``Vocabulary.vision_sensors``.

Touch comes from MuJoCo contacts, including those inside the agents' contact gap (a few
millimetres of "whisker" that report a touch without exerting force).
"""

import numpy as np

HALF_FIELD = np.pi / 2


def relative_geometry(agent_xy, heading, object_xy):
  """Centre distances (A, M) and bearings (A, M) of objects seen from each agent."""
  rel = object_xy[None, :, :] - agent_xy[:, None, :]
  distance = np.hypot(rel[..., 0], rel[..., 1])
  bearing = np.arctan2(rel[..., 1], rel[..., 0]) - heading[:, None]
  bearing = (bearing + np.pi) % (2 * np.pi) - np.pi
  bearing[bearing == -np.pi] = np.pi
  return distance, bearing


def in_field_of_view(bearing):
  """Whether each bearing lies in the 180-degree field in front of the agent."""
  return np.abs(bearing) <= HALF_FIELD


def vision(gap, bearing, visible, type_onehot, sensor_range):
  """The bilateral vision sensors of every agent.

  Args:
    gap: (A, M) surface-to-surface distances from each agent to each object.
    bearing: (A, M) bearings of the objects.
    visible: (A, M) bool, objects each agent may see (not itself, not what it holds).
    type_onehot: (T, M) bool, the sense type of each object.
    sensor_range: the gap at which the distance activation reaches 0.

  Returns:
    (A, 4 * T) activations, type-major in DL, AL, DR, AR order.
  """
  n_agents, n_types = gap.shape[0], type_onehot.shape[0]
  seen = visible & in_field_of_view(bearing)
  left = bearing > 0
  sides = np.stack([seen & left, seen & ~left], axis=1)           # (A, 2, M)
  mask = sides[:, :, None, :] & type_onehot[None, None, :, :]      # (A, 2, T, M)
  masked_gap = np.where(mask, gap[:, None, None, :], np.inf)
  closest = np.argmin(masked_gap, axis=-1)                         # (A, 2, T)
  found = np.take_along_axis(mask, closest[..., None], -1)[..., 0]
  closest_gap = np.take_along_axis(masked_gap, closest[..., None], -1)[..., 0]
  closest_bearing = np.take_along_axis(
      np.broadcast_to(bearing[:, None, None, :], mask.shape), closest[..., None], -1)[..., 0]
  distance_act = np.where(found, np.clip(1.0 - closest_gap / sensor_range, 0.0, 1.0), 0.0)
  angle_act = np.where(found, 1.0 - np.abs(closest_bearing) / HALF_FIELD, 0.0)
  out = np.empty((n_agents, n_types, 4))
  out[:, :, 0] = distance_act[:, 0]
  out[:, :, 1] = angle_act[:, 0]
  out[:, :, 2] = distance_act[:, 1]
  out[:, :, 3] = angle_act[:, 1]
  return out.reshape(n_agents, 4 * n_types)


def contact_matrix(contact_geoms, geom_object, n_objects):
  """(M, M) bool: which objects touch, from the (ncon, 2) geom ids of the contacts."""
  touching = np.zeros((n_objects, n_objects), dtype=bool)
  if len(contact_geoms):
    objects = geom_object[contact_geoms]
    keep = (objects[:, 0] >= 0) & (objects[:, 1] >= 0)
    a, b = objects[keep, 0], objects[keep, 1]
    touching[a, b] = True
    touching[b, a] = True
  return touching


def tactile(touch, n_discs, held, type_onehot):
  """Touching, holding and carry-bump signals per agent, each (A, T).

  Args:
    touch: (M, M) object contact matrix; objects are the discs then the agents.
    n_discs: how many of the objects are discs.
    held: (A,) index of the disc each agent holds, -1 for none.
    type_onehot: (T, M) bool, the sense type of each object.
  """
  n_agents = len(held)
  agent_rows = touch[n_discs:n_discs + n_agents].copy()           # (A, M)
  holding = held >= 0
  agent_rows[np.flatnonzero(holding), held[holding]] = False      # a held disc is not touched
  onehot = type_onehot.T.astype(float)                            # (M, T)
  touching = (agent_rows @ onehot) > 0
  holding_types = np.zeros((n_agents, onehot.shape[1]))
  holding_types[holding] = onehot[held[holding]]
  bump_rows = np.zeros_like(agent_rows)
  bump_rows[holding] = touch[held[holding]]
  bump_rows[np.flatnonzero(holding), n_discs + np.flatnonzero(holding)] = False
  carry_bump = (bump_rows @ onehot) > 0
  return touching.astype(float), holding_types, carry_bump.astype(float)
