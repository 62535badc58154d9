"""The composer entities of the DiscoTech scene: the arena, agents and discs.

Each loads its MJCF from assets/xml and names its parts as cached properties.
"""

from dm_control import composer

from vimaxson_mj.world.mjcf import files as mjcf_files
from vimaxson_mj.world.mjcf import names
from vimaxson_mj.world import physics_params
from vimaxson_mj import vocabulary

_WALL_THICKNESS = 0.05
_WALL_HALF_HEIGHT = 0.06
_CAMERA_MARGIN = 1.08
_DEFAULTS = physics_params.PhysicsParams()
#: Thrust and grip bound of an agent's drive (N; `PhysicsParams.drive_force`): enough to
#: reach full speed in about three control steps, and to push a resting disc slowly.
DRIVE_FORCE = _DEFAULTS.drive_force
#: Time constant (s) of the agents' velocity servos.
SERVO_TIME_CONSTANT = 0.01
#: Viscous floor drag on a resting disc (N s/m; `PhysicsParams.floor_damping`); a held
#: disc is lifted clear of it.
FLOOR_DAMPING = _DEFAULTS.floor_damping
#: Contact margin of every agent and disc (metres): a pair touches, and pushes, once
#: its surfaces are closer than the sum of their margins.
TOUCH_MARGIN = 0.003  # the top-down camera frames the arena with this slack.


class Arena(composer.Arena):
  """A square floor with four boundary walls, sized from a layout."""

  def _build(self, half_size=2.0, name='discotech', xml_dir=None, reach_inset=0.16):
    """Loads arena.xml and sizes floor, walls and cameras for `half_size` metres.

    The reach walls, which agents and resting discs meet (carried discs do not), stand
    `reach_inset` metres inside the boundary (a carried disc's width), so a carried disc
    never crosses the boundary and no resting disc lies out of an agent's reach.
    """
    self._mjcf_root = mjcf_files.load(names.ARENA_XML, xml_dir)
    self._mjcf_root.model = name
    self._half_size = half_size
    floor = self._mjcf_root.find('geom', names.FLOOR)
    floor.size = (half_size, half_size, 0.1)
    offset = half_size + _WALL_THICKNESS
    span = half_size + 2 * _WALL_THICKNESS
    if not 0 <= reach_inset < half_size:
      raise ValueError(f'reach_inset must be in [0, {half_size}), got {reach_inset}')
    inner = offset - reach_inset
    for walls, at in ((names.BOUNDARY_WALLS, offset), (names.REACH_WALLS, inner)):
      for wall_name, pos, size in zip(walls, ((0, at), (0, -at), (at, 0), (-at, 0)),
                                      ((span, _WALL_THICKNESS), (span, _WALL_THICKNESS),
                                       (_WALL_THICKNESS, span), (_WALL_THICKNESS, span))):
        wall = self._mjcf_root.find('geom', wall_name)
        wall.pos = (pos[0], pos[1], _WALL_HALF_HEIGHT)
        wall.size = (size[0], size[1], _WALL_HALF_HEIGHT)
    top = self.top_down_camera
    # fovy 45 deg: the camera height that frames the arena with a small margin.
    top.pos = (0, 0, _CAMERA_MARGIN * (half_size + _WALL_THICKNESS) / 0.41421356)
    self.perspective_camera.pos = (0, -2.1 * half_size, 1.9 * half_size)

  @property
  def half_size(self):
    """Half the side of the square floor, in metres."""
    return self._half_size

  @composer.cached_property
  def top_down_camera(self):
    return self._mjcf_root.find('camera', names.TOP_DOWN_CAMERA)

  @composer.cached_property
  def perspective_camera(self):
    return self._mjcf_root.find('camera', names.PERSPECTIVE_CAMERA)


class _DiscShaped(composer.Entity):
  """What agents and discs share: a model from file, a body, a spherical collision proxy."""

  @property
  def mjcf_model(self):
    return self._mjcf_root

  @property
  def radius(self):
    return self._radius

  @composer.cached_property
  def body(self):
    return self._mjcf_root.find('body', names.BODY)

  @composer.cached_property
  def collision_geom(self):
    return self._mjcf_root.find('geom', names.COLLISION_GEOM)


class Agent(_DiscShaped):
  """An agent: a cylinder with planar joints and thrust, grip and yaw velocity servos."""

  def _build(self, name, radius=0.12, marker_rgba=(1, 1, 1, 1), max_speed=2.0,
             max_yaw_rate=3.0, drive_force=DRIVE_FORCE, xml_dir=None):
    """Loads agent.xml, scales it to `radius` and sets the servo ranges and strength.

    `drive_force` (N) bounds the thrust and grip servos; the yaw torque bound scales
    with it and the agent's radius.
    """
    if not drive_force > 0:
      raise ValueError(f'drive_force must be > 0, got {drive_force}')
    self._mjcf_root = mjcf_files.load(names.AGENT_XML, xml_dir)
    self._mjcf_root.model = name
    scale = radius / 0.12
    self.collision_geom.size = (radius,)
    self.collision_geom.margin = TOUCH_MARGIN
    self.collision_geom.mass = 4.5 * scale ** 2
    self._mjcf_root.find('geom', names.AGENT_SHELL).size = (radius, 0.05)
    self.marker_geom.size = (0.58 * radius, 0.052)
    self.marker_geom.rgba = marker_rgba
    heading = self._mjcf_root.find('geom', names.AGENT_HEADING)
    heading.pos = (0.71 * radius, 0, 0.055)
    heading.size = (0.29 * radius, 0.15 * radius, 0.004)
    self.thrust.ctrlrange = (-max_speed, max_speed)
    # Servo gains for a 10 ms time constant (two physics steps): stiff tracking that
    # stays stable when the force bound clips the servo.
    self.thrust.kv = self.collision_geom.mass / SERVO_TIME_CONSTANT
    self.grip.kv = self.thrust.kv
    self.thrust.forcerange = self.grip.forcerange = (-drive_force, drive_force)
    self.yaw.ctrlrange = (-max_yaw_rate, max_yaw_rate)
    self.yaw.kv = 0.5 * self.collision_geom.mass * radius ** 2 / SERVO_TIME_CONSTANT
    # Strong enough to turn against the agent's own thrust pressing a carried disc
    # (lever ~2.3 radii) into an obstacle, so no push can lock the agent's heading.
    torque = drive_force * 2.5 * radius
    self.yaw.forcerange = (-torque, torque)
    self._radius = radius

  @composer.cached_property
  def joints(self):
    return [self._mjcf_root.find('joint', n) for n in names.JOINTS]

  @composer.cached_property
  def marker_geom(self):
    return self._mjcf_root.find('geom', names.AGENT_MARKER)

  @composer.cached_property
  def thrust(self):
    return self._mjcf_root.find('actuator', names.THRUST)

  @composer.cached_property
  def grip(self):
    return self._mjcf_root.find('actuator', names.GRIP)

  @composer.cached_property
  def yaw(self):
    return self._mjcf_root.find('actuator', names.YAW)


class Disc(_DiscShaped):
  """A disc of some kind and colour; fixed discs have no joints."""

  def _build(self, name, kind, colour=None, radius=0.08, fixed=False,
             damping=FLOOR_DAMPING, mass=_DEFAULTS.disc_mass,
             friction=_DEFAULTS.floor_friction, xml_dir=None):
    """Loads disc.xml, scales it to `radius` and removes the joints of a fixed disc.

    `damping` (N s/m) and `friction` (N, dry friction) act on the slide joints: the floor.
    """
    self._mjcf_root = mjcf_files.load(names.DISC_XML, xml_dir)
    self._mjcf_root.model = name
    self.kind, self.colour, self.fixed = kind, colour, fixed
    self.collision_geom.size = (radius,)
    self.collision_geom.margin = TOUCH_MARGIN
    self.visual_geom.size = (radius, 0.04)
    self.visual_geom.rgba = rgba_of(kind, colour)
    if not damping >= 0 or not mass > 0 or not friction >= 0:
      raise ValueError(f'disc damping and friction must be >= 0 and mass > 0, got '
                       f'{damping}, {friction}, {mass}')
    if fixed:
      for joint_name in names.JOINTS:
        self._mjcf_root.find('joint', joint_name).remove()
      self.collision_geom.mass = None
    else:
      self.collision_geom.mass = mass
      for joint in self.joints[:2]:
        joint.damping = damping
        joint.frictionloss = friction
    self._radius = radius

  @property
  def sense_type(self):
    """What vision and touch call this disc: its colour, or its kind."""
    return self.colour if self.kind in vocabulary.COLOURED_KINDS else self.kind

  @composer.cached_property
  def joints(self):
    return [j for j in (self._mjcf_root.find('joint', n) for n in names.JOINTS) if j]

  @composer.cached_property
  def visual_geom(self):
    return self._mjcf_root.find('geom', names.DISC_VISUAL)


def rgba_of(kind, colour=None):
  """Rendered RGBA of a disc of `kind` (and palette `colour`)."""
  if kind in vocabulary.COLOURED_KINDS:
    return vocabulary.COLOUR_RGBA[colour]
  return vocabulary.KIND_RGBA[kind]
