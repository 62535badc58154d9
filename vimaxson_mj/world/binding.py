"""Compile-time ids of one compiled physics: bodies, geoms, joints, actuators, welds.

Objects are numbered discs first (layout order), then agents. A fixed disc has no joints:
its rows of `disc_qpos` and `disc_dof` are -1.
"""

import numpy as np

from vimaxson_mj.world.mjcf import names


class Binding:
  """The MuJoCo ids and addresses of every disc and agent, cached after compilation.

  Attributes (all numpy int arrays):
    body_ids: (M,) body of each object.
    geom_object: (ngeom,) object owning each collision geom, -1 for other geoms.
    collision_geoms, visual_geoms: (N,) geoms of each disc.
    disc_qpos, disc_dof: (N, 3) x, y, yaw addresses of each movable disc.
    agent_qpos, agent_dof: (A, 3) x, y, yaw addresses of each agent.
    thrust, grip, yaw: (A,) actuators of each agent.
    weld_ids: (A, N) weld of each agent-disc pair, -1 where none (fixed discs).
    reach_geom: (ngeom,) bool, the arena's reach walls (`names.REACH_WALLS`).
    floor_damping, floor_friction: (N, 3) each movable disc's compiled floor drag
      (viscous and dry) on its joints; zeros for fixed discs.
  """

  def __init__(self, physics, agents, discs, welds):
    """`agents`, `discs`: the attached entities; `welds`: (A, N) weld elements or None."""
    bind = physics.bind
    objects = discs + agents
    n_discs = len(discs)
    self.body_ids = _ids(bind, [e.body for e in objects])
    self.agent_body_ids = self.body_ids[n_discs:]
    geom_ids = _ids(bind, [e.collision_geom for e in objects])
    self.geom_object = np.full(physics.model.ngeom, -1)
    self.geom_object[geom_ids] = np.arange(len(objects))
    self.collision_geoms = geom_ids[:n_discs]
    self.visual_geoms = _ids(bind, [d.visual_geom for d in discs])
    self.disc_qpos = np.full((n_discs, 3), -1)
    self.disc_dof = np.full((n_discs, 3), -1)
    for i, d in enumerate(discs):
      if not d.fixed:
        self.disc_qpos[i] = bind(d.joints).qposadr
        self.disc_dof[i] = bind(d.joints).dofadr
    self.agent_qpos = np.array([bind(a.joints).qposadr for a in agents])
    self.agent_dof = np.array([bind(a.joints).dofadr for a in agents])
    self.thrust = _ids(bind, [a.thrust for a in agents])
    self.grip = _ids(bind, [a.grip for a in agents])
    self.yaw = _ids(bind, [a.yaw for a in agents])
    self.weld_ids = np.full((len(agents), n_discs), -1)
    for a, row in enumerate(welds):
      for d, weld in enumerate(row):
        if weld is not None:
          self.weld_ids[a, d] = bind(weld).element_id
    model = physics.model
    self.reach_geom = np.zeros(model.ngeom, dtype=bool)
    self.reach_geom[[model.name2id(n, 'geom') for n in names.REACH_WALLS]] = True
    # The same two maps as lists, for the few contacts read in Python each step.
    self.geom_object_list = self.geom_object.tolist()
    self.reach_geom_list = self.reach_geom.tolist()
    self.floor_damping = np.zeros((n_discs, 3))
    self.floor_friction = np.zeros((n_discs, 3))
    movable = np.flatnonzero([not d.fixed for d in discs])
    self.floor_damping[movable] = physics.model.dof_damping[self.disc_dof[movable]]
    self.floor_friction[movable] = physics.model.dof_frictionloss[self.disc_dof[movable]]

  def positions(self, physics):
    """(M, 2) positions of every object, discs then agents."""
    return physics.data.xpos[:, :2].take(self.body_ids, axis=0)

  def agent_axes(self, physics):
    """(A, 9) orientation matrices of the agents (row-major; heading = columns 0, 3)."""
    return physics.data.xmat.take(self.agent_body_ids, axis=0)

  def heading_cos_sin(self, physics):
    """(A, 2) the cosine and sine of each agent's heading (its axes' columns 0 and 3)."""
    return physics.data.xmat[:, 0:4:3].take(self.agent_body_ids, axis=0)

  def headings(self, physics):
    """(A,) headings of the agents in radians."""
    xmat = self.agent_axes(physics)
    return np.arctan2(xmat[:, 3], xmat[:, 0])


def _ids(bind, elements):
  """Element ids of MJCF `elements` in the compiled physics."""
  return np.array([bind(e).element_id for e in elements])
