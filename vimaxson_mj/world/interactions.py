"""The interactions of DiscoTech: pick up, drop, colour, eat, drink, and the emotes.

Each handler acts for one agent on the senses at the start of the control step and
returns the disc it acted on, or None when it had nothing to act on; `Interactions.
perform` logs an `state.Event` for each that did something.
"""

import functools

import numpy as np

from vimaxson_mj.world import drives
from vimaxson_mj.world.senses import synthesis as senses_lib
from vimaxson_mj import vocabulary as vocabulary_lib
from vimaxson_mj.world import placement
from vimaxson_mj.world import state as state_lib


class Interactions:
  """Performs the agents' triggered interactions on the logical state and the physics."""

  def __init__(self, world_state, objects, binding, grasps, layout, drive_params,
               grasp_half_angle):
    """`grasp_half_angle`: radians either side of the heading a grasp reaches."""
    self._state, self._objects = world_state, objects
    self._binding, self._grasps = binding, grasps
    self._layout, self._vocabulary = layout, layout.vocabulary
    self._drive_params = drive_params
    self._grasp_half_angle = grasp_half_angle
    self._taken_away = {}   # disc -> who had it in view, for discs an act moved away
    self._handlers = {'pick_up': self._pick_up, 'drop': self._drop, 'eat': self._eat,
                      'drink': self._drink}
    for colour in self._vocabulary.palette:
      self._handlers[f'colour_{colour}'] = functools.partial(self._colour, colour)

  def perform(self, physics, a, triggers, current, random_state):
    """Performs agent `a`'s triggered interactions and emotes, in vocabulary order."""
    s = self._state
    names = self._vocabulary.interactions
    for i, name in enumerate(names):
      if not triggers[i]:
        continue
      done = self._handlers[name](physics, a, current, random_state)
      if done is not None:
        s.performed[a, i] = 1
        s.events.append(state_lib.Event(a, i, done, int(s.types[done]),
                                        self._taken_away.pop(done, None)))
    for e in range(len(vocabulary_lib.EMOTES)):
      if triggers[len(names) + e]:
        s.performed[a, len(names) + e] = 1
        s.emote_events.append((a, e))

  def release(self, physics, a):
    """Agent `a` lets go of what it holds; returns that disc."""
    d = self._state.held[a]
    self._grasps.release(physics, a, d)
    self._state.held[a] = -1
    return d

  def _touched_discs(self, agent, current, kind=None):
    """Discs `agent` touches (not the one it holds), optionally of `kind`, in the order
    of the Detection rule: by sense type (vocabulary order), then closest first."""
    row = current.touch[self._objects.agent(agent), :self._objects.n_discs]
    if kind is not None:
      row = row & self._objects.of_kind(kind)
    touched = [d for d in np.flatnonzero(row) if d != self._state.held[agent]]
    # The detection rule's order: the first sense type in vocabulary order, then the
    # closest; so "Touching_Red -> Pick_Up" takes the red disc, not a green beside it.
    types = self._state.types
    return sorted(touched, key=lambda d: (types[d], current.gap[agent, d]))

  def _pick_up(self, physics, a, current, random_state):
    """Welds the closest touched free movable disc in front of `a` to it, at its current pose.

    The grasp reaches discs within `grasp_half_angle` of the heading (the agent's
    "mouth"), so a carried disc leads the agent.
    """
    s = self._state
    if s.held[a] >= 0:
      return None
    for d in self._touched_discs(a, current):
      in_reach = abs(current.bearing[a, d]) <= self._grasp_half_angle
      if in_reach and self._objects.movable[d] and not s.holder_of(d).size:
        self._grasps.grasp(physics, a, d)
        s.held[a] = d
        if self._objects.kinds[d] == 'sharp':
          drives.hurt(s.drives, a, self._drive_params.pick_up_sharp_pain)
        return d
    return None

  def _drop(self, physics, a, current, random_state):
    """Sets the held disc down, unless it hangs beyond the reach walls (where no resting
    disc may lie)."""
    d = self._state.held[a]
    if d < 0:
      return None
    layout = self._layout
    limit = layout.arena_half_size - layout.reach_inset - self._objects.radius[d]
    if np.any(np.abs(self._binding.positions(physics)[d]) > limit):
      return None
    self.release(physics, a)
    self._grasps.lay(physics, d)
    return d

  def _colour(self, colour, physics, a, current, random_state):
    """Colours the held disc, else the closest touched material disc."""
    held = self._state.held[a]
    if held >= 0 and self._objects.kinds[held] == 'material':
      d = held
    else:
      touched = [t for t in self._touched_discs(a, current, 'material')
                 if self._objects.movable[t]]
      if not touched:
        return None
      d = touched[0]
    self._state.types[d] = self._vocabulary.sense_type_index(colour)
    rgba = vocabulary_lib.COLOUR_RGBA[colour]
    physics.model.geom_rgba[self._binding.visual_geoms[d]] = rgba
    return d

  def _eat(self, physics, a, current, random_state):
    """Eats the closest touched food: hunger falls, the food reappears elsewhere."""
    touched = self._touched_discs(a, current, 'food')
    if not touched:
      return None
    d = touched[0]
    for holder in self._state.holder_of(d):
      self.release(physics, holder)
    drives.relieve(self._state.drives, a, drives.HUNGER, self._drive_params.eat_relief)
    # The meal is seen where it happened: after the respawn the food's new place says
    # nothing about who watched it being eaten.
    self._taken_away[d] = tuple(senses_lib.in_field_of_view(current.bearing[:, d]).tolist())
    placement.respawn(physics, self._binding, self._objects, self._layout, d, random_state)
    return d

  def _drink(self, physics, a, current, random_state):
    """Drinks from the closest touched water: thirst falls."""
    touched = self._touched_discs(a, current, 'water')
    if not touched:
      return None
    drives.relieve(self._state.drives, a, drives.THIRST, self._drive_params.drink_relief)
    return touched[0]
