"""The wall-building task of section 5 as a dm_control composer task.

Brown and green fixed discs mark the ends of the wall; red discs lie scattered. A disc is
*laid* when it rests, held by no agent, inside the corridor between the ends (its centre
projects between them and lies within ``corridor_half_width`` of their line; default
1.25 agent diameters) and has the wall colour (green by default: the sequence colours a
disc green before dropping it at the wall's tip). The *wall* is the laid discs linked,
disc to disc, to an end marker (`chain.Wall`: surfaces at most ``chain.JOIN_TOLERANCE``
apart); it is *complete* when the links join the green end to the brown one. Every agent
is rewarded 1 for each disc newly joining the wall; the episode ends when the wall is
complete (or, with ``wall_length`` set, holds that many discs: short runs), or at the
environment's time limit.
"""

import numpy as np

from vimaxson_mj.environments import base_task
from vimaxson_mj.world import chain as chain_lib
from vimaxson_mj.world import drives
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.world import physics_params as physics_params_lib
from vimaxson_mj import vocabulary

#: The wall scene holds no food or water, so the drives rest at 0 (section 5 is about
#: the construction sequence alone; other scenes use drives.DriveParams()).
WALL_DRIVES = drives.DriveParams(initial=(0.0, 0.0, 0.0), hunger_rate=0.0, thirst_rate=0.0)


class WallBuilding(base_task.DiscoTechTask):
  """Build a wall that joins the green marker to the brown one (or of `wall_length` discs)."""

  def __init__(self, layout=None, wall_length=None, wall_colour='green',
               corridor_half_width=None,
               physics_params=physics_params_lib.PhysicsParams(),
               drive_params=WALL_DRIVES, xml_dir=None, ends=layout_lib.WALL_ENDS):
    """Builds the scene; `layout` defaults to `layout.wall_layout()`.

    `ends`: the colours of the (far, start) end markers; the wall grows from the second
    (section 5: from green toward brown).

    `physics_params`: a `PhysicsParams` (every ``physics`` in a task is a dm_control
    Physics).
    """
    layout = layout or layout_lib.wall_layout()
    if wall_length is not None and wall_length < 1:
      raise ValueError(f'wall_length must be >= 1 (or None: a complete wall), got '
                       f'{wall_length}')
    colours = [g.colour for g in layout.groups if g.kind == 'marker']
    if any(c not in colours for c in ends) or ends[0] == ends[1]:
      raise ValueError(f'the wall layout needs a {ends[0]} and a {ends[1]} marker, has '
                       f'{colours}')
    if wall_colour is not None:
      vocabulary.check_colour(wall_colour, layout.palette)
    layout_lib.check_wall(layout, wall_length, ends)
    self.wall_length = wall_length
    self.wall_colour = wall_colour
    self._half_width = corridor_half_width or layout_lib.LAID_HALF_WIDTH * layout.agent_radius
    super().__init__(layout, physics_params, drive_params, xml_dir)
    v = layout.vocabulary
    self._wall_type = None if wall_colour is None else v.sense_type_index(wall_colour)
    self._material = self.world.objects.of_kind('material')
    self._material_discs = np.flatnonzero(self._material).tolist()
    self._ends = [self._marker_index(c) for c in ends]
    self._free_key = self._free = None       # `free_material` and what it was found of
    self._radius = self.world.radius[:self.world.n_discs]

  def _marker_index(self, colour):
    """Disc index of the marker of `colour`."""
    return next(i for i, d in enumerate(self.scene.discs)
                if d.kind == 'marker' and d.colour == colour)

  @property
  def ends(self):
    """Disc indices of the (far, start) end markers: brown and green in section 5."""
    return list(self._ends)

  @property
  def material_discs(self):
    """Disc indices of the material discs (a new list)."""
    return list(self._material_discs)

  @property
  def wall_type(self):
    """Sense-type index of the colour a laid disc must have, or None (any colour)."""
    return self._wall_type

  def initialize_episode(self, physics, random_state):
    super().initialize_episode(physics, random_state)
    ends = self.world.positions(physics)[self._ends]
    axis = ends[1] - ends[0]
    self._length = np.linalg.norm(axis)
    u = axis / self._length
    self._origin, self._frame = ends[0].copy(), np.array([[u[0], -u[1]], [u[1], u[0]]])
    self._ever_laid = np.zeros(self.world.n_discs, dtype=bool)
    self._new = 0
    self._walls = chain_lib.Walls()
    self._found = None
    self.wall = np.zeros(0, dtype=int)
    self.complete = False

  def after_step(self, physics, random_state):
    found = self.find_wall(physics)
    if found is self._found:                     # the wall of the last step: none new
      self._new = 0
      return
    self._found = found
    self.wall, self.complete = found.discs, found.complete
    fresh = self.wall[~self._ever_laid[self.wall]]
    self._ever_laid[fresh] = True
    self._new = len(fresh)

  def find_wall(self, physics):
    """The `chain.Wall` of the discs laid now, listed from the green end."""
    xy = self.world.positions(physics)[:self.world.n_discs]
    return self._walls.find(self._laid(xy), xy, self._radius, self._ends[::-1])

  def ends_xy(self, physics):
    """(2, 2) positions of the (far, start) end markers."""
    return self.world.positions(physics)[self._ends].copy()

  def laid_discs(self, physics):
    """Indices of the discs now laid in the wall."""
    return self._laid(self.world.positions(physics)[:self.world.n_discs])

  def _laid(self, xy):
    """Indices of the discs laid in the wall, the discs being at (N, 2) `xy`."""
    # Material of the wall's colour, not held, first: often none, and then no geometry.
    ok = self.free_material()
    if not ok:
      return np.zeros(0, dtype=np.intp)
    # The corridor's frame: unit axis from brown to green, and its normal.
    local = ((xy - self._origin) @ self._frame).tolist()       # (N, 2): along, across
    length, half_width = self._length, self._half_width
    return np.array([d for d in ok if 0 < local[d][0] < length
                     and abs(local[d][1]) <= half_width], dtype=np.intp)

  def free_material(self):
    """The material discs of the wall's colour that no agent holds (a list), found again
    only when a disc's colour or a grasp has changed."""
    world = self.world
    key = world.types.tobytes() + world.held.tobytes()
    if key != self._free_key:
      types, held = world.types.tolist(), world.held.tolist()
      self._free = [d for d in self._material_discs
                    if (self._wall_type is None or types[d] == self._wall_type)
                    and d not in held]
      self._free_key = key
    return self._free

  def agent_rewards(self, physics):
    return [np.float64(self._new) for _ in self.scene.agents]

  def reward_terms(self, physics):
    return [{'laid': float(self._new)} for _ in self.scene.agents]

  def agent_success(self, physics):
    """Every agent succeeds when the wall is finished (`done`)."""
    return [self.done() for _ in self.scene.agents]

  def done(self):
    """Whether the wall is finished: complete, or (`wall_length` set) that long."""
    if self.wall_length is None:
      return self.complete
    return len(self.wall) >= self.wall_length

  def should_terminate_episode(self, physics):
    return self.done()

  def get_discount(self, physics):
    return np.float64(0.0 if self.should_terminate_episode(physics) else 1.0)
