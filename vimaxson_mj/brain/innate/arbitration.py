"""Which goal is in control: drives against the goal sequence (model choice).

The paper gives every goal node to the second-order Policy Network and credits the
maximally active one; it does not say how a need competes with a construction goal.
Here a drive's goal node is active in proportion to its level and saturates at
``DRIVE_URGENT``:

    G_drive = min(1, level / DRIVE_URGENT)   if level >= DRIVE_FELT, else 0

A sequence goal is active at 1, so a drive takes control from construction when it
reaches ``DRIVE_URGENT`` (0.6) and gives it back when relieved below it. Eating or
drinking relieves 0.5 (`vimaxson_mj.world.drives.DriveParams`), so one meal leaves a need well
below the threshold and the agent returns to building: it neither starves while food
is in reach nor keeps snacking. A need below ``DRIVE_FELT`` (0.3) is not felt: it is no
goal, and the eating and drinking reflexes (`reflexes`) wait for it too, so a sated agent
that bumps food or water neither eats nor lingers there. Ties go to a drive (an urgent need wins over a goal at
the same activation); among the other goals, to the later goal in the bank.
"""

import numpy as np

from vimaxson_mj import ufuncs

DRIVE_URGENT = 0.6
DRIVE_FELT = 0.3


def drive_goals(levels, urgent=DRIVE_URGENT, out=None):
  """Goal activations of the drives at `levels` in [0, 1]: min(1, level / urgent), 0
  below DRIVE_FELT."""
  if not urgent:                               # numpy's division by zero (inf, nan)
    out = np.divide(levels, urgent, out=out)
    np.minimum(out, 1.0, out=out)
    out[levels < DRIVE_FELT] = 0.0
    return out
  # A few levels: each min(level / urgent, 1) as np.divide and np.minimum compute it.
  goals = [0.0 if level < DRIVE_FELT else _minimum(level / urgent, 1.0)
           for level in levels.tolist()]
  if out is None:
    return np.array(goals)
  out[:] = goals
  return out


def _minimum(a, b):
  """`np.minimum` of two Python floats: the smaller, NaN if either is NaN."""
  if a != a or b != b:
    return a + b
  return b if b < a else a


def in_control(goals, n_drives):
  """Index of the goal in control: the most active; ties to a drive, then the later goal."""
  top = ufuncs.max_of(goals)
  if top != top:                          # a NaN (no drive wins): numpy's argmax finds it
    return len(goals) - 1 - int(goals[::-1].argmax())
  values = goals.tolist()                 # the same maxima and first indices, in Python
  if n_drives:
    drive_top = max(values[:n_drives])
    if drive_top >= top > 0:
      return values.index(drive_top)
  return len(values) - 1 - values[::-1].index(top)


def is_drive(goal, n_drives):
  """Whether goal index `goal` is one of the drives."""
  return goal is not None and goal < n_drives


def urgent_need(goals, goal, n_drives):
  """Whether goal `goal` is a drive at full activation (level >= DRIVE_URGENT): a need
  that has taken control. A weaker drive may still be the most active goal where the
  sequence gives none (it then steers, but does not make the agent drop what it holds)."""
  return is_drive(goal, n_drives) and goals[goal] >= 1.0
