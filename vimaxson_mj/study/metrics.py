"""Per-run metrics of a fidelity study, measured by watching a `experiment.Run`.

`Metrics(run)` is an ``on_step`` observer: it reads the run's public state after every
control step (the commands the brains gave from ``run.commands``) without taking part
in the run, so a measured run steps exactly as an unmeasured one.

* **wall damage** - discs that were in the wall (``task.wall``: linked to an end) after
  some step and later are not, counted once per disc; a link broken near an end takes
  every disc beyond it out of the wall.
* **grip failures** - grasps whose disc drifted more than ``GRIP_STRETCH`` (m) farther
  from its holder than at pick-up (the weld stretched), counted once per grasp.
* **command tracking** - per step and active agent, |achieved - commanded| net turn
  (degrees) and forward motion (paper units), averaged over the run; commanded is
  `motion.net_motion` of the clipped command the brain gave.
* **physics warnings** - the sum of MuJoCo's warning counters at the end of the run.
"""

import numpy as np

from vimaxson_mj import motion

GRIP_STRETCH = 0.02  # m beyond the pick-up distance that counts as a failed grip


class Metrics:
  """Watches one Run step by step; `summary()` gives the metrics so far."""

  def __init__(self, run):
    """Starts watching `run` (before its first step)."""
    self.run = run
    self._ever_laid = set()
    self._damaged = set()
    self._grasps = {}              # agent -> [disc, distance at pick-up, failed]
    self.grip_failures = 0
    self._turn_err, self._forward_err = [], []
    self._pose = self._agent_pose()

  def _agent_pose(self):
    """(positions (A, 2), headings (A,)) of the agents now."""
    world, physics = self.run.world, self.run.env.physics
    return (world.positions(physics)[world.n_discs:].copy(),
            world.headings(physics).copy())

  def __call__(self, run):
    """The on_step hook: updates every metric after one control step."""
    self._track_wall()
    self._track_grips()
    self._track_commands()

  def _track_wall(self):
    """Discs that left the wall after being laid."""
    now = {int(d) for d in self.run.task.wall}
    self._damaged |= self._ever_laid - now
    self._ever_laid |= now

  def _track_grips(self):
    """Starts, checks and ends grasps; counts a stretched grasp once."""
    world, physics = self.run.world, self.run.env.physics
    xy = world.positions(physics)
    for a, d in enumerate(world.held):
      d = int(d)
      if d < 0:
        self._grasps.pop(a, None)
        continue
      distance = float(np.linalg.norm(xy[d] - xy[world.n_discs + a]))
      grasp = self._grasps.get(a)
      if grasp is None or grasp[0] != d:
        self._grasps[a] = [d, distance, False]
      elif not grasp[2] and distance > grasp[1] + GRIP_STRETCH:
        grasp[2] = True
        self.grip_failures += 1

  def _track_commands(self):
    """|achieved - commanded| turn and forward motion of the agents that acted."""
    world = self.run.world
    old_xy, old_heading = self._pose
    self._pose = new_xy, new_heading = self._agent_pose()
    unit = motion.unit_length(self.run.task.layout.agent_radius)
    for a, command in enumerate(self.run.commands):
      if command is None or not world.active[a]:
        continue
      turn_cmd, forward_cmd = motion.net_motion(
          motion.clip_command(np.asarray(command, dtype=float)[:3]))
      turn = np.angle(np.exp(1j * (new_heading[a] - old_heading[a])))
      mid = old_heading[a] + turn / 2
      forward = (new_xy[a] - old_xy[a]) @ np.array([np.cos(mid), np.sin(mid)]) / unit
      self._turn_err.append(abs(np.degrees(turn) - turn_cmd))
      self._forward_err.append(abs(forward - forward_cmd))

  def summary(self):
    """The metrics as a dict of plain Python values."""
    warnings = int(np.sum(self.run.env.physics.data.warning.number))
    return {
        'wall_damage': len(self._damaged),
        'grip_failures': self.grip_failures,
        'tracking_turn_deg': float(np.mean(self._turn_err)) if self._turn_err else None,
        'tracking_forward_units': (float(np.mean(self._forward_err))
                                   if self._forward_err else None),
        'physics_warnings': warnings,
    }


def measure(run):
  """Runs `run` to the end under a Metrics observer; returns (RunResult, metrics)."""
  observer = Metrics(run)
  result = run.run(on_step=observer)
  return result, observer.summary()
