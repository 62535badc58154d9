"""A grasp in MuJoCo: the agent-disc weld, the lifted disc, its swing to the mouth.

Picking a disc up switches on its weld at the current relative pose (no jump), lifts it
off the floor's drag and onto the carried-disc collision bits; each control step the
weld's target swings toward the agent's heading; dropping switches the weld off and
lays the disc back on the floor, with `PhysicsParams.laid_friction`.
"""

import mujoco
import numpy as np

#: Collision bits (contype, conaffinity): walls (2, 0); reach walls (0, 5), a disc's
#: width inside the walls, for agents and resting discs; agents (4, 7): resting discs,
#: walls, agents; resting discs (1, 15): discs, walls, agents, held discs; a held disc is
#: lifted to (8, 1): it meets resting discs only (its carry-bumps), and clears walls and
#: agents, so no carried disc can lock an agent against a wall or another agent; the
#: reach walls keep it inside the boundary and every resting disc within an agent's
#: reach.
RESTING_BITS, LIFTED_BITS = (1, 15), (8, 1)
#: Largest turn (degrees) of a held disc around its agent per control step.
GRASP_SWING_DEG = 12.0


class Grasps:
  """Switches the agent-disc welds and the floor contact of held and laid discs."""

  def __init__(self, binding, n_discs, laid_friction):
    """`laid_friction`: dry floor friction (N) of a disc once laid (dropped)."""
    self._binding = binding
    self._n_discs = n_discs
    self._laid_friction = laid_friction
    self._swing = np.radians(GRASP_SWING_DEG)
    self._weld_ids = binding.weld_ids.tolist()

  def reset(self, physics, movable):
    """All welds off; every disc resting on the floor with its compiled drag."""
    physics.data.eq_active[:] = 0
    self._set_bits(physics, np.arange(self._n_discs), RESTING_BITS)
    self._set_floor(physics, np.flatnonzero(movable))

  def grasp(self, physics, agent, disc):
    """Welds `disc` to `agent` at their current relative pose and lifts it."""
    self._set_weld(physics, agent, disc)
    # Lifted: off the floor's drag, clear of walls and agents.
    dof = self._binding.disc_dof[disc]
    physics.model.dof_damping[dof] = 0.0
    physics.model.dof_frictionloss[dof] = 0.0
    self._set_bits(physics, [disc], LIFTED_BITS)

  def release(self, physics, agent, disc):
    """Switches off the `agent`-`disc` weld; the disc rests on the floor again."""
    physics.data.eq_active[self._binding.weld_ids[agent, disc]] = 0
    self._set_floor(physics, disc)
    self._set_bits(physics, [disc], RESTING_BITS)

  def lay(self, physics, disc):
    """Sets a released `disc` in place: dry friction on its slide axes."""
    laid = max(self._binding.floor_friction[disc, 0], self._laid_friction)
    physics.model.dof_frictionloss[self._binding.disc_dof[disc, :2]] = laid

  def centre(self, physics, held):
    """Swings each held disc a little toward its agent's heading (its "mouth").

    A grasp starts at the disc's pose when picked up (no jump); the weld's target then
    turns by at most `GRASP_SWING_DEG` a control step until the disc sits dead ahead, so
    that a carried disc leads the agent into what it approaches.
    """
    for a, disc in enumerate(held.tolist()):
      if disc < 0:
        continue
      eq = self._weld_ids[a][disc]
      x, y = physics.model.eq_data[eq, 3:5].tolist()
      angle = np.arctan2(y, x)
      if angle == 0.0:
        continue
      step = min(max(-angle, -self._swing), self._swing)
      c, s = np.cos(step), np.sin(step)
      physics.model.eq_data[eq, 3:5] = (c * x - s * y, s * x + c * y)

  def _set_weld(self, physics, agent, disc):
    """Switches on the weld with the current relative pose, so the disc does not jump."""
    eq = self._binding.weld_ids[agent, disc]
    b1 = self._binding.body_ids[self._n_discs + agent]
    b2 = self._binding.body_ids[disc]
    data = physics.data
    relpos = data.xmat[b1].reshape(3, 3).T @ (data.xpos[b2] - data.xpos[b1])
    relquat = np.empty(4)
    mujoco.mju_negQuat(relquat, data.xquat[b1])
    mujoco.mju_mulQuat(relquat, relquat, data.xquat[b2])
    # eq_data of a weld: anchor (3, in body2's frame), relpose (pos 3 + quat 4), torquescale.
    physics.model.eq_data[eq, 0:3] = 0.0
    physics.model.eq_data[eq, 3:6] = relpos
    physics.model.eq_data[eq, 6:10] = relquat
    data.eq_active[eq] = 1

  def _set_floor(self, physics, discs):
    """Restores the compiled floor drag (viscous and dry) of `discs`."""
    dof = self._binding.disc_dof[discs]
    physics.model.dof_damping[dof] = self._binding.floor_damping[discs]
    physics.model.dof_frictionloss[dof] = self._binding.floor_friction[discs]

  def _set_bits(self, physics, discs, bits):
    """Sets the collision (contype, conaffinity) of `discs`."""
    geoms = self._binding.collision_geoms[discs]
    physics.model.geom_contype[geoms], physics.model.geom_conaffinity[geoms] = bits
