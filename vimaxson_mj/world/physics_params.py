"""The physical rendition's parameters: what a fidelity study may vary.

Every field has a documented default and unit; `PhysicsParams` checks its values when
made, so a study fails before anything runs. The control step (0.05 s, one paper time
step) is fixed; the physics timestep must divide it.
"""

import dataclasses
import math

MODES = ('dynamic', 'ideal')
CONTROL_TIMESTEP = 0.05  # s: one paper time step
#: The largest value each field may take: far beyond what the studies sweep (friction to
#: 80 N, damping to 2400 N s/m, the drive 60 N), short of what MuJoCo cannot integrate in
#: a 0.005 s step (a drive of 1e300 N, say). A disc's radius is also checked against its
#: arena when the scene is built (`experiment.Settings`).
UPPER = {'floor_damping': 1e5, 'floor_friction': 1e4, 'laid_friction': 1e4,
         'disc_mass': 1e3, 'drive_force': 1e4, 'physics_timestep': CONTROL_TIMESTEP,
         'grip_time_constant': 10.0, 'sensor_noise': 10.0, 'actuator_noise': 10.0,
         'disc_radius': 1.0}


@dataclasses.dataclass(frozen=True)
class PhysicsParams:
  """Parameters of the physical world (units in the comments)."""

  #: 'dynamic': actuators, inertia, drag. 'ideal': every control step each agent's
  #: commanded turn and forward motion is imposed exactly (its velocity is set at every
  #: substep, as the paper's kinematic DiscoTech moves it) while it touches nothing;
  #: in contact its force-bounded drive takes over and MuJoCo resolves the collision.
  mode: str = 'dynamic'
  floor_damping: float = 600.0      # N s/m, viscous drag on a resting disc
  #: N, dry (Coulomb) floor friction on each slide axis of a resting disc; above the
  #: drive force an agent cannot shove a resting disc, only carry it.
  floor_friction: float = 0.0
  #: N, dry floor friction on each slide axis of a disc once an agent has laid it
  #: (dropped it; the larger of this and floor_friction), until it is picked up again:
  #: above the drive force a laid disc is set in place, so agents do not push a wall
  #: apart (model choice, measured both ways: docs/studies/laid-friction.md). 0 lays discs as
  #: loose as the rest.
  laid_friction: float = 80.0
  disc_mass: float = 0.5            # kg
  drive_force: float = 60.0         # N, bound of an agent's thrust and grip servos
  physics_timestep: float = 0.005   # s, must divide the 0.05 s control step
  grip_time_constant: float = 0.02  # s, weld solref time constant (stiffer when smaller)
  sensor_noise: float = 0.0         # std of Gaussian noise added to vision activations
  actuator_noise: float = 0.0       # relative std of noise on commanded speeds
  disc_radius: float = None         # m; None keeps the layout's (0.08; agents 0.12)

  def __post_init__(self):
    for field in dataclasses.fields(self):
      value = getattr(self, field.name)
      if field.name == 'mode':
        continue
      if value is not None and (isinstance(value, bool)
                                or not isinstance(value, (int, float))):
        raise ValueError(f'{field.name} must be a number, got {value!r}')
      if value is not None and not math.isfinite(value):
        raise ValueError(f'{field.name} must be finite, got {value}')
    if self.mode not in MODES:
      raise ValueError(f'unknown mode {self.mode!r}: modes are {list(MODES)}')
    positive = ('disc_mass', 'drive_force', 'physics_timestep', 'grip_time_constant')
    if self.disc_radius is not None and not self.disc_radius > 0:
      raise ValueError(f'disc_radius must be > 0, got {self.disc_radius}')
    for name in positive:
      if not getattr(self, name) > 0:
        raise ValueError(f'{name} must be > 0, got {getattr(self, name)}')
    for name in ('floor_damping', 'floor_friction', 'laid_friction', 'sensor_noise', 'actuator_noise'):
      if not getattr(self, name) >= 0:
        raise ValueError(f'{name} must be >= 0, got {getattr(self, name)}')
    for name, most in UPPER.items():
      value = getattr(self, name)
      if value is not None and value > most:
        raise ValueError(f'{name} must be at most {most:g}, got {value}')
    ratio = CONTROL_TIMESTEP / self.physics_timestep
    if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
      raise ValueError(f'physics_timestep {self.physics_timestep} s does not divide the '
                       f'{CONTROL_TIMESTEP} s control step')
    if self.grip_time_constant < 2 * self.physics_timestep:
      raise ValueError(f'grip_time_constant must be at least two physics timesteps '
                       f'({2 * self.physics_timestep} s), got {self.grip_time_constant}')

  @property
  def substeps(self):
    """Physics steps per control step."""
    return int(round(CONTROL_TIMESTEP / self.physics_timestep))
