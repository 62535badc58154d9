"""Every agent's senses, synthesised once per control step from the MuJoCo state.

The formulas are in `vimaxson_mj.world.senses.synthesis`; this module gathers their inputs (positions,
headings, contacts, the logical state), applies who-sees-whom (field of view, no one
sees itself, the disc it holds or an agent taken out) and caches the result per state.
"""

import dataclasses
import functools

import numpy as np

from vimaxson_mj.world.senses import synthesis as senses_lib
from vimaxson_mj import vocabulary as vocabulary_lib


@dataclasses.dataclass
class Senses:
  """Every agent's senses at the end of one control step (leading axis: the agent)."""

  vision: np.ndarray            # (A, 4T)
  touching: np.ndarray          # (A, T)
  holding: np.ndarray           # (A, T)
  carry_bump: np.ndarray        # (A, T)
  touching_wall: np.ndarray     # (A, 2) the body touches a reach wall in front: left, right
  events: np.ndarray            # (A, A, I, T): observer, actor, interaction, type after
  emotes: np.ndarray            # (A, A, 2): observer, actor, grin/grimace
  others_visible: np.ndarray    # (A, A)
  others_touching: np.ndarray   # (A, A, T)
  others_holding: np.ndarray    # (A, A, T)
  others_carry_bump: np.ndarray  # (A, A, T)
  body: np.ndarray              # (A, 3) the drives: hunger, thirst, pain
  performed: np.ndarray         # (A, I + 2)
  gap: np.ndarray               # (A, M) surface gaps
  bearing: np.ndarray           # (A, M) bearings, radians CCW from each heading
  contact_object: list          # (ncon, 2) the objects of the contacts' geoms, -1 none
  n_objects: int                # M

  @functools.cached_property
  def touch(self):
    """(M, M) bool object contacts (made when first read: an interaction reads it)."""
    return senses_lib.contact_matrix(self.contact_object, self.n_objects)


class Sensing:
  """Synthesises and caches the senses of every agent."""

  def __init__(self, world_state, objects, binding, layout, sensor_noise, drive_force):
    """`sensor_noise`: std of the Gaussian noise added to the vision activations;
    `drive_force`: an agent's thrust bound (N), which a disc set in place resists."""
    self._state, self._objects, self._binding = world_state, objects, binding
    self._feel_immovable = layout.felt_walls == 'immovable'
    self._occlusion = layout.occlusion
    self._apparent_size = layout.distance_sense == 'apparent-size'
    self._per_half = layout.closest == 'each-half'
    self._drive_force = drive_force
    self._range = layout.range
    self._n_interactions = len(layout.vocabulary.interactions)
    self._n_types = len(layout.vocabulary.sense_types)
    self._sensor_noise = sensor_noise
    na, nd = objects.n_agents, objects.n_discs
    self._gap_offset = objects.radius[None, nd:].T + objects.radius[None, :]
    self._not_self = np.ones((na, objects.n_objects), dtype=bool)
    self._not_self[np.arange(na), nd + np.arange(na)] = False
    self.invalidate()

  def invalidate(self):
    """Forgets the cached senses: the state changed within a control step."""
    self._cache_step = self._cache_time = None
    self._cache = None

  def senses(self, physics, noise):
    """The senses of the current physics state (computed once per state).

    `noise`: a numpy Generator for the sensor noise (drawn only when it is on).
    """
    step, time = self._state.step_count, physics.data.time
    if self._cache_time != time or self._cache_step != step:
      self._cache = self._compute(physics, noise)
      self._cache_step, self._cache_time = step, time
    return self._cache

  def _compute(self, physics, noise):
    """Synthesises vision, touch, events and body signals from the MuJoCo state."""
    s, nd, b = self._state, self._objects.n_discs, self._binding
    xy = b.positions(physics)
    heading = b.heading_cos_sin(physics)                             # (A, 2) cos, sin
    distance, bearing = senses_lib.relative_geometry(xy[nd:], heading, xy)
    gap = distance - self._gap_offset
    seen, in_view = self._visibility(bearing, gap)
    if self._occlusion:
      seen &= ~senses_lib.occluded(distance, bearing, self._objects.radius, seen)
    if self._apparent_size:
      activation = senses_lib.apparent_size(distance, self._objects.radius,
                                            self._gap_offset, self._range)
    else:
      activation = senses_lib.linear_distance(gap, self._range)
    vision = senses_lib.vision(gap, bearing, seen, s.types, self._n_types, activation,
                               self._per_half)
    if self._sensor_noise:
      vision += self._sensor_noise * noise.standard_normal(vision.shape)
      np.clip(vision, 0.0, 1.0, out=vision)
    contact = physics.data.ptr.contact
    geoms = contact.geom.tolist()                                     # (ncon, 2)
    owner, felt = b.geom_object_list, self._wall_geoms(physics)
    contact_object = [[owner[g] for g in pair] for pair in geoms]
    contact_wall = [[felt[g] for g in pair] for pair in geoms]
    tactile = senses_lib.tactile(contact_object, nd, s.held, s.types, self._n_types)
    touching, holding, carry_bump = tactile
    wall = senses_lib.touching_wall(contact_object, contact_wall, contact.pos[:, :2], nd,
                                    xy[nd:], heading)
    agents_in_view = in_view[:, nd:].astype(float)                   # (A, A)
    others_touching, others_holding, others_carry_bump = senses_lib.others_tactile(
        agents_in_view, tactile)
    return Senses(
        vision=vision, touching=touching, holding=holding, carry_bump=carry_bump,
        touching_wall=wall,
        events=self._events(in_view), emotes=self._emotes(in_view),
        others_visible=agents_in_view, others_touching=others_touching,
        others_holding=others_holding, others_carry_bump=others_carry_bump,
        body=s.drives.copy(),
        performed=s.performed.copy(), gap=gap, bearing=bearing,
        contact_object=contact_object, n_objects=self._objects.n_objects)

  def _wall_geoms(self, physics):
    """(ngeom,) bool list: what the body feels as a wall, the reach walls and (with
    ``felt_walls='immovable'``) every disc it cannot push: fixed, or whose floor friction
    is above its drive."""
    if not self._feel_immovable:
      return self._binding.reach_geom_list
    b = self._binding
    movable = self._objects.movable
    stuck = ~movable
    stuck[movable] = (physics.model.dof_frictionloss[b.disc_dof[movable, 0]]
                      >= self._drive_force)
    walls = b.reach_geom.copy()
    walls[b.collision_geoms[stuck]] = True
    return walls.tolist()

  def _visibility(self, bearing, gap):
    """(A, M) bool each: what each agent's vision sees, and what is in its view.

    Vision sees what lies in the field of view, but not the agent itself, the disc it
    holds, an inactive agent, nor a disc another agent holds while it passes over the
    agent (a held disc is lifted clear of agents, `grasp`; overlapping the body, it is
    above the eyes); "in view" (for others' events and emotes) includes the agent itself
    and the disc it holds.
    """
    s, nd = self._state, self._objects.n_discs
    in_view = senses_lib.in_field_of_view(bearing)                  # (A, M)
    seen = in_view & self._not_self
    active = s.active.tolist()
    if not all(active):
      seen[:, nd:] &= s.active[None, :]
      in_view[:, nd:] &= s.active[None, :]
    for holder, disc in enumerate(s.held.tolist()):
      if disc >= 0:
        for observer in range(len(active)):        # nor over an agent, seen from it
          if not gap[observer, disc] >= 0.0:
            seen[observer, disc] = False
        seen[holder, disc] = False
    for agent in range(len(active)):
      in_view[agent, nd + agent] = True
    return seen, in_view

  def _events(self, in_view):
    """(A, A, I, T): the last step's events as each observer saw them."""
    na = self._objects.n_agents
    events = np.zeros((na, na, self._n_interactions, self._n_types))
    for ev in self._state.events:
      if ev.seen_from is None:
        seers = in_view[:, ev.disc].copy()
      else:                           # the disc was taken away: seen where it was acted on
        seers = np.array(ev.seen_from)
      seers[ev.actor] = True
      events[seers, ev.actor, ev.interaction, ev.sense_type] = 1.0
    return events

  def _emotes(self, in_view):
    """(A, A, 2): the last step's emotes as each observer saw them."""
    na, nd = self._objects.n_agents, self._objects.n_discs
    emotes = np.zeros((na, na, len(vocabulary_lib.EMOTES)))
    for actor, e in self._state.emote_events:
      emotes[in_view[:, nd + actor], actor, e] = 1.0
    return emotes
