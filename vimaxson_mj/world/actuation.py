"""From actions to actuators: checking actions, the motion model, actuator noise, ideal mode.

An action is [turn left deg, turn right deg, forward units, interaction triggers...]
(`Vocabulary.actions`). Its motion part becomes the velocity commands of each agent's
thrust and yaw servos (`motion`), optionally with relative Gaussian actuator noise; in
'ideal' mode the commanded velocity is also imposed at every substep while the agent
touches nothing.
"""

import collections.abc
import math

import mujoco
import numpy as np

from vimaxson_mj import motion
from vimaxson_mj import vocabulary as vocabulary_lib

N_MOTION = len(vocabulary_lib.MOTION_ACTIONS)
#: Radians in a degree: ``np.radians(x)`` is ``x * (pi / 180)`` (numpy's ``deg2rad``).
DEGREE = math.pi / 180.0


class Actuation:
  """Checks actions and drives the agents' servos from them."""

  def __init__(self, vocabulary, n_agents, agent_radius, control_timestep,
               physics_params):
    self._vocabulary = vocabulary
    self._n_agents = n_agents
    self._n_actions = len(vocabulary.actions)
    self._unit = motion.unit_length(agent_radius)
    self._control_timestep = control_timestep
    self._actuator_noise = physics_params.actuator_noise
    self.ideal = physics_params.mode == 'ideal'

  def check(self, actions):
    """Returns the actions as an (A, n_actions) array; ValueError names what is wrong.

    `actions`: any iterable of per-agent actions in agent order (a list, a tuple, an
    array, a generator, a dict's values), not a dict itself.
    """
    if type(actions) is not list and isinstance(actions, collections.abc.Mapping):
      raise ValueError(f'expected the {self._n_agents} per-agent actions in agent order, '
                       f'got a {type(actions).__name__} (pass its values())')
    if type(actions) is not list and not isinstance(actions, np.ndarray) and isinstance(
        actions, collections.abc.Iterable):
      actions = list(actions)
    try:
      out = np.asarray(actions)
    except (TypeError, ValueError):
      out = None
    if out is not None and out.dtype.kind not in 'fiub':
      # Only real numbers act: numpy would read '1.5' or 1+2j as a float too.
      out = None
    if out is None or out.shape != (self._n_agents, self._n_actions):
      self._explain_bad_actions(actions)
    out = out.astype(float, copy=False)
    # One sum is finite when every entry is (an overflow to inf is checked entry by entry).
    if not math.isfinite(np.add.reduce(out, axis=None)) and not np.isfinite(out).all():
      a, i = np.argwhere(~np.isfinite(out))[0]
      bad = [self._vocabulary.actions[j] for j in np.flatnonzero(~np.isfinite(out[a]))]
      raise ValueError(f'agent {a}: action is not finite in {bad}')
    return out

  def _explain_bad_actions(self, actions):
    """Raises ValueError saying how `actions` fails to be one action per agent."""
    n = self._n_agents
    if not isinstance(actions, (list, np.ndarray)) or len(actions) != n:
      length = len(actions) if hasattr(actions, '__len__') else '?'
      raise ValueError(f'expected a list of {n} per-agent actions, got '
                       f'{type(actions).__name__} of length {length}')
    for a, action in enumerate(actions):
      shape = np.shape(action)
      if shape != (self._n_actions,):
        raise ValueError(f'agent {a}: action has shape {shape}, expected '
                         f'({self._n_actions},) = {list(self._vocabulary.actions)}')
    raise ValueError(f'actions must be real numbers (not strings, complex numbers or '
                     f'objects): {actions!r:.200}')

  @staticmethod
  def triggers(actions):
    """(A, I + 2) bool: which interactions and emotes each agent triggers."""
    return actions[:, N_MOTION:] > vocabulary_lib.TRIGGER_THRESHOLD

  def command(self, physics, binding, actions, noise):
    """Sets every agent's thrust and yaw servo from its motion actions (grip off).

    `noise`: a numpy Generator for the actuator noise (drawn only when it is on).
    """
    turn, forward = motion.net_motion_rows(
        motion.clip_command(actions[:, :N_MOTION]).tolist())
    unit, dt = self._unit, self._control_timestep
    speed = [f * unit / dt for f in forward]
    yaw_rate = [t * DEGREE / dt for t in turn]          # np.radians(turn) / dt
    if self._actuator_noise:
      speed, yaw_rate = np.array(speed), np.array(yaw_rate)
      speed = speed * (1 + self._actuator_noise * noise.standard_normal(self._n_agents))
      yaw_rate = yaw_rate * (1 + self._actuator_noise
                             * noise.standard_normal(self._n_agents))
    ctrl = physics.data.ctrl
    ctrl[binding.thrust] = speed
    ctrl[binding.yaw] = yaw_rate
    ctrl[binding.grip] = 0.0

  def impose(self, physics, binding, n_discs, held, active):
    """In 'ideal' mode, imposes each free agent's commanded velocity exactly.

    An agent in contact (its body, or the disc it holds, touches something) is left to
    its force-bounded drive for that substep, so that an ideal agent pushes no harder
    than a dynamic one: the paper's kinematic agents do not bulldoze discs either.
    """
    if not self.ideal:
      return
    data = physics.data
    in_contact = np.zeros(len(binding.body_ids), dtype=bool)
    objects = binding.geom_object[np.asarray(data.contact.geom).reshape(-1)]
    in_contact[objects[objects >= 0]] = True
    holding = held >= 0
    blocked = in_contact[n_discs:].copy()
    blocked[holding] |= in_contact[held[holding]]
    free = np.flatnonzero(active & ~blocked)
    if not free.size:
      return
    xmat = data.xmat[binding.body_ids[n_discs + free]]
    speed = data.ctrl[binding.thrust[free]]
    dof = binding.agent_dof[free]
    data.qvel[dof[:, 0]] = speed * xmat[:, 0]
    data.qvel[dof[:, 1]] = speed * xmat[:, 3]
    data.qvel[dof[:, 2]] = data.ctrl[binding.yaw[free]]
    # dm_control's split step integrates with forces from mj_step1: refresh the
    # velocity-dependent ones so the servos see the imposed velocity.
    mujoco.mj_fwdVelocity(physics.model.ptr, data.ptr)
