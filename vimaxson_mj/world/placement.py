"""Where discs and agents stand: spawning an episode, respawning food, teleporting.

Every function writes positions into the physics through a `binding.Binding`; none calls
``physics.forward()`` except `teleport_agent` and `teleport_disc`, the scene helpers.
Randomness comes in as a numpy RandomState.
"""

import numpy as np

from vimaxson_mj.world import layout as layout_lib


def spawn(physics, binding, objects, layout, discs, random_state):
  """Places every disc and agent of `layout`: the discs' poses, then the agents'."""
  spawner = layout_lib.Spawner(layout, random_state)
  positions = _disc_positions(spawner, layout, objects.radius)
  for i, disc in enumerate(discs):
    if disc.fixed:
      physics.bind(disc.body).pos[:2] = positions[i]
    else:
      physics.data.qpos[binding.disc_qpos[i]] = (positions[i][0], positions[i][1],
                                                 random_state.uniform(-np.pi, np.pi))
  radius = objects.radius[objects.n_discs:]
  for a, pose in enumerate(_agent_poses(spawner, layout, radius, random_state)):
    physics.data.qpos[binding.agent_qpos[a]] = pose


def _disc_positions(spawner, layout, radius):
  """(N, 2) disc positions: the fixed ones in layout order, then the scattered ones."""
  positions = np.zeros((len(layout.discs), 2))
  scatter = []
  for index, (group, i) in enumerate(layout.discs):
    if group.positions is not None:
      positions[index] = spawner.fixed(group.positions[i], radius[index])
    else:
      scatter.append((index, group))
  for index, group in scatter:
    positions[index] = spawner.scatter(radius[index], group.region,
                                       f'{group.kind} disc {index}')
  return positions


def _agent_poses(spawner, layout, radius, random_state):
  """(x, y, heading) of every agent: scattered, or in a file behind agent 0.

  With ``layout.follow_distance`` set, agent k stands k * follow_distance metres behind
  agent 0 and faces the same way (a learner that starts watching its teacher).
  """
  gap = layout.follow_distance
  if gap is None:
    return [(*spawner.scatter(r, layout.agent_region, f'agent {a}'),
             random_state.uniform(-np.pi, np.pi)) for a, r in enumerate(radius)]
  for _ in range(layout_lib.Spawner.MAX_TRIES):
    lead = spawner.sample(radius[0], layout.agent_region)
    heading = random_state.uniform(-np.pi, np.pi)
    back = -np.array([np.cos(heading), np.sin(heading)])
    poses = [lead + k * gap * back for k in range(len(radius))]
    if all(spawner.fits(p, radius[k]) for k, p in enumerate(poses)):
      for k, p in enumerate(poses):
        spawner.add(p, radius[k])
      return [(p[0], p[1], heading) for p in poses]
  raise ValueError('cannot place the agents in file without overlap: the layout is '
                   'too crowded for its arena')


def respawn(physics, binding, objects, layout, disc, random_state):
  """Moves movable `disc` to a random free place, at rest."""
  spawner = layout_lib.Spawner(layout, random_state)
  xy = binding.positions(physics)
  for i in range(objects.n_objects):
    if i != disc:
      spawner.add(xy[i], objects.radius[i])
  new = spawner.scatter(objects.radius[disc], what=f'respawned disc {disc}')
  physics.data.qpos[binding.disc_qpos[disc, :2]] = new
  physics.data.qvel[binding.disc_dof[disc]] = 0


def set_agent_pose(physics, binding, agent, pose):
  """Puts `agent` at `pose` (x, y, heading), at rest."""
  physics.data.qpos[binding.agent_qpos[agent]] = pose
  physics.data.qvel[binding.agent_dof[agent]] = 0


def teleport_agent(physics, binding, agent, x, y, heading=0.0):
  """Moves `agent` to (x, y) facing `heading`, at rest, and updates the kinematics."""
  set_agent_pose(physics, binding, agent, (x, y, heading))
  physics.forward()


def teleport_disc(physics, binding, objects, disc, x, y):
  """Moves a movable `disc` to (x, y) at rest (a fixed one: its body), then forwards."""
  if objects.movable[disc]:
    physics.data.qpos[binding.disc_qpos[disc]] = (x, y, 0.0)
    physics.data.qvel[binding.disc_dof[disc]] = 0
  else:
    physics.model.body_pos[binding.body_ids[disc], :2] = (x, y)
  physics.forward()
