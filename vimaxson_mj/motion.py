"""The paper's motion model: what one control step of movement commands means.

Per control step an agent may turn left and right by up to 4 degrees each and move
forward up to 4 units (1 unit = agent diameter / 12). Each degree turned also moves it
forward 0.1 unit. Commands combine: TL 1.8, TR 3.2, MF 1.6 give a net turn of -1.4
degrees (1.4 to the right) and a forward move of 1.6 + 0.1 * (1.8 + 3.2) = 2.1 units.
"""

import numpy as np

from vimaxson_mj import ufuncs

MAX_TURN_DEG = 4.0
MAX_FORWARD_UNITS = 4.0
FORWARD_PER_DEGREE = 0.1
UNITS_PER_DIAMETER = 12.0
_COMMAND_MAX = np.array([MAX_TURN_DEG, MAX_TURN_DEG, MAX_FORWARD_UNITS])


def unit_length(agent_radius):
  """Length of one paper unit in metres for an agent of `agent_radius`."""
  return 2.0 * agent_radius / UNITS_PER_DIAMETER


def clip_command(motion):
  """Clips [turn_left, turn_right, move_forward] to the model's ranges."""
  return ufuncs.clip(np.asarray(motion, dtype=float), 0.0, _COMMAND_MAX)


def net_motion(motion):
  """[TL, TR, MF] (deg, deg, units) -> (net turn in degrees CCW, forward in units).

  Works on a (3,) vector or an (n, 3) array of commands.
  """
  motion = np.asarray(motion, dtype=float)
  tl, tr, mf = motion[..., 0], motion[..., 1], motion[..., 2]
  return tl - tr, mf + FORWARD_PER_DEGREE * (tl + tr)


def net_motion_rows(rows):
  """`net_motion` of a list of [TL, TR, MF] rows, in Python floats: (turns, forwards),
  each a list (the same sums and products, in the same order, as the array version)."""
  turns = [tl - tr for tl, tr, _ in rows]
  forwards = [mf + FORWARD_PER_DEGREE * (tl + tr) for tl, tr, mf in rows]
  return turns, forwards


def max_speeds(agent_radius, control_timestep):
  """Largest forward speed (m/s) and yaw rate (rad/s) the model can command."""
  forward = (MAX_FORWARD_UNITS + 2 * FORWARD_PER_DEGREE * MAX_TURN_DEG)
  return (forward * unit_length(agent_radius) / control_timestep,
          np.radians(MAX_TURN_DEG) / control_timestep)
