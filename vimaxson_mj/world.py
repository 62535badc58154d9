"""The DiscoTech world over a compiled MuJoCo model: colours, grasps, bodies and events.

The MJCF gives the physics; this module keeps what the physics does not know (each
disc's logical colour, who holds what, hunger, thirst and pain, the events of the last
control step), turns the agents' actions into actuator commands and interactions, and
synthesises every agent's senses once per control step.

Objects are numbered discs first (layout order), then agents; "M" below is their count.
"""

import dataclasses
import functools

import mujoco
import numpy as np

from vimaxson_mj import body
from vimaxson_mj import entities
from vimaxson_mj import layout as layout_lib
from vimaxson_mj import motion
from vimaxson_mj import physics_params
from vimaxson_mj import senses as senses_lib
from vimaxson_mj import vocabulary

_N_MOTION = len(vocabulary.MOTION_ACTIONS)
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


@dataclasses.dataclass
class Senses:
  """Every agent's senses at the end of one control step (leading axis: the agent)."""

  vision: np.ndarray            # (A, 4T)
  touching: np.ndarray          # (A, T)
  holding: np.ndarray           # (A, T)
  carry_bump: np.ndarray        # (A, T)
  events: np.ndarray            # (A, A, I, T): observer, actor, interaction, type after
  emotes: np.ndarray            # (A, A, 2): observer, actor, grin/grimace
  others_visible: np.ndarray    # (A, A)
  others_touching: np.ndarray   # (A, A, T)
  others_holding: np.ndarray    # (A, A, T)
  others_carry_bump: np.ndarray  # (A, A, T)
  body: np.ndarray              # (A, 3)
  performed: np.ndarray         # (A, I + 2)
  touch: np.ndarray             # (M, M) bool object contacts
  gap: np.ndarray               # (A, M) surface gaps
  bearing: np.ndarray           # (A, M) bearings, radians CCW from each heading


OBSERVATION_KEYS = ('vision', 'touching', 'holding', 'carry_bump', 'events', 'emotes',
                    'others_touching', 'others_holding', 'others_carry_bump',
                    'others_visible', 'body', 'performed')


@dataclasses.dataclass(frozen=True)
class Event:
  """An interaction performed by `actor` on disc `disc`; `sense_type` is the disc's after it."""

  actor: int
  interaction: int
  disc: int
  sense_type: int


class World:
  """Logical state and senses of DiscoTech, bound to one compiled physics."""

  def __init__(self, layout, agents, discs, welds, control_timestep,
               body_params=body.BodyParams(), grasp_half_angle_deg=180.0,
               physics=physics_params.PhysicsParams()):
    """`agents`, `discs`: the attached entities; `welds`: (A, N) weld elements or None."""
    if not 0 < grasp_half_angle_deg <= 180:
      raise ValueError(f'grasp_half_angle_deg must be in (0, 180], got {grasp_half_angle_deg}')
    self.grasp_half_angle = np.radians(grasp_half_angle_deg)
    self._swing = np.radians(GRASP_SWING_DEG)
    self.layout = layout
    self.vocabulary = layout.vocabulary
    self.agents, self.discs, self._welds = agents, discs, welds
    self.control_timestep = control_timestep
    self.body_params = body_params
    self.physics_params = physics
    self._ideal = physics.mode == 'ideal'
    self._noise = np.random.default_rng(0)
    v = self.vocabulary
    self.n_agents, self.n_discs = len(agents), len(discs)
    self.n_objects = self.n_agents + self.n_discs
    self.n_types = len(v.sense_types)
    self.n_actions = len(v.actions)
    self._unit = motion.unit_length(layout.agent_radius)
    self._handlers = {'pick_up': self._pick_up, 'drop': self._drop, 'eat': self._eat,
                      'drink': self._drink}
    for colour in v.palette:
      self._handlers[f'colour_{colour}'] = functools.partial(self._colour, colour)
    self._kinds = np.array([d.kind for d in discs] + ['agent'] * self.n_agents)
    self._kind_mask = {k: self._kinds[:self.n_discs] == k for k in vocabulary.OBJECT_KINDS}
    self.movable = np.array([not d.fixed for d in discs], dtype=bool)
    self.radius = np.array([d.radius for d in discs] + [a.radius for a in agents])
    self._initial_types = np.array(
        [v.sense_type_index(d.sense_type) for d in discs]
        + [v.sense_type_index('agent')] * self.n_agents)
    self._cache_key = None
    self._cache = None
    self._eye = np.eye(self.n_types)
    self._gap_offset = self.radius[None, self.n_discs:].T + self.radius[None, :]
    self._not_self = np.ones((self.n_agents, self.n_objects), dtype=bool)
    self._not_self[np.arange(self.n_agents), self.n_discs + np.arange(self.n_agents)] = False
    self._reset_state()

  def _reset_state(self):
    """Initial colours, no grasps, initial bodies, no events."""
    self.types = self._initial_types.copy()
    self.held = np.full(self.n_agents, -1)
    self.body = np.tile(np.asarray(self.body_params.initial, dtype=float),
                        (self.n_agents, 1))
    self.events = []
    self.emote_events = []
    self.performed = np.zeros((self.n_agents, len(self.vocabulary.interactions) + 2))
    self.step_count = 0
    self.active = np.ones(self.n_agents, dtype=bool)
    self._cache_key = None

  # ---- compile-time binding -------------------------------------------------------

  def after_compile(self, physics):
    """Caches the ids of every body, geom, joint, actuator and weld."""
    bind = physics.bind
    self._body_ids = np.array([bind(e.body).element_id for e in self.discs + self.agents])
    geom_ids = np.array([bind(e.collision_geom).element_id
                         for e in self.discs + self.agents])
    self._geom_object = np.full(physics.model.ngeom, -1)
    self._geom_object[geom_ids] = np.arange(self.n_objects)
    self._collision_geoms = geom_ids[:self.n_discs]
    self._visual_geoms = np.array([bind(d.visual_geom).element_id for d in self.discs])
    self._disc_qpos = np.full((self.n_discs, 3), -1)
    self._disc_dof = np.full((self.n_discs, 3), -1)
    for i, d in enumerate(self.discs):
      if not d.fixed:
        self._disc_qpos[i] = bind(d.joints).qposadr
        self._disc_dof[i] = bind(d.joints).dofadr
    self._agent_qpos = np.array([bind(a.joints).qposadr for a in self.agents])
    self._agent_dof = np.array([bind(a.joints).dofadr for a in self.agents])
    self._thrust = np.array([bind(a.thrust).element_id for a in self.agents])
    self._grip = np.array([bind(a.grip).element_id for a in self.agents])
    self._yaw = np.array([bind(a.yaw).element_id for a in self.agents])
    self._weld_ids = np.full((self.n_agents, self.n_discs), -1)
    for a in range(self.n_agents):
      for d in range(self.n_discs):
        if self._welds[a][d] is not None:
          self._weld_ids[a, d] = bind(self._welds[a][d]).element_id
    self._floor_damping = np.zeros((self.n_discs, 3))
    self._floor_friction = np.zeros((self.n_discs, 3))
    movable = np.flatnonzero(self.movable)
    self._floor_damping[movable] = physics.model.dof_damping[self._disc_dof[movable]]
    self._floor_friction[movable] = physics.model.dof_frictionloss[self._disc_dof[movable]]
    self._cache_key = None

  # ---- episodes -------------------------------------------------------------------

  def initialize_episode(self, physics, random_state):
    """Places discs and agents, resets colours, grasps and bodies."""
    spawner = layout_lib.Spawner(self.layout, random_state)
    self._noise = np.random.default_rng(random_state.randint(2 ** 31))
    disc_index = 0
    positions = np.zeros((self.n_discs, 2))
    scatter = []
    for group, i in self.layout.discs:
      radius = self.radius[disc_index]
      if group.positions is not None:
        positions[disc_index] = spawner.fixed(group.positions[i], radius)
      else:
        scatter.append((disc_index, group))
      disc_index += 1
    for index, group in scatter:
      positions[index] = spawner.scatter(self.radius[index], group.region,
                                         f'{group.kind} disc {index}')
    for i, disc in enumerate(self.discs):
      if disc.fixed:
        physics.bind(disc.body).pos[:2] = positions[i]
      else:
        physics.data.qpos[self._disc_qpos[i]] = (positions[i][0], positions[i][1],
                                                 random_state.uniform(-np.pi, np.pi))
    for a, pose in enumerate(self._agent_poses(spawner, random_state)):
      physics.data.qpos[self._agent_qpos[a]] = pose
    physics.data.qvel[:] = 0
    physics.data.ctrl[:] = 0
    physics.data.eq_active[:] = 0
    self._set_bits(physics, np.arange(self.n_discs), RESTING_BITS)
    movable = np.flatnonzero(self.movable)
    physics.model.dof_damping[self._disc_dof[movable]] = self._floor_damping[movable]
    physics.model.dof_frictionloss[self._disc_dof[movable]] = self._floor_friction[movable]
    self._reset_state()
    physics.model.geom_rgba[self._visual_geoms] = [
        entities.rgba_of(d.kind, d.colour) for d in self.discs]
    physics.forward()

  def _agent_poses(self, spawner, random_state):
    """(x, y, heading) of every agent: scattered, or in a file behind agent 0.

    With ``layout.follow_distance`` set, agent k stands k * follow_distance metres behind
    agent 0 and faces the same way (a learner that starts watching its teacher).
    """
    radius = self.radius[self.n_discs:]
    gap = self.layout.follow_distance
    if gap is None:
      return [(*spawner.scatter(radius[a], self.layout.agent_region, f'agent {a}'),
               random_state.uniform(-np.pi, np.pi)) for a in range(self.n_agents)]
    for _ in range(layout_lib.Spawner.MAX_TRIES):
      lead = spawner.sample(radius[0], self.layout.agent_region)
      heading = random_state.uniform(-np.pi, np.pi)
      back = -np.array([np.cos(heading), np.sin(heading)])
      poses = [lead + k * gap * back for k in range(self.n_agents)]
      if all(spawner.fits(p, radius[k]) for k, p in enumerate(poses)):
        for k, p in enumerate(poses):
          spawner.add(p, radius[k])
        return [(p[0], p[1], heading) for p in poses]
    raise ValueError('cannot place the agents in file without overlap: the layout is '
                     'too crowded for its arena')

  def deactivate(self, physics, agent):
    """Takes `agent` out of the world: it sets down what it holds, leaves the arena,
    is seen by no one and ignores its actions (the paper's "teacher is removed")."""
    if self.held[agent] >= 0:
      self._release(physics, agent)
    self.active[agent] = False
    park = self.layout.arena_half_size + 10.0 + 2.0 * agent
    physics.data.qpos[self._agent_qpos[agent]] = (park, park, 0.0)
    physics.data.qvel[self._agent_dof[agent]] = 0.0
    physics.forward()
    self._cache_key = None

  # ---- actions ----------------------------------------------------------------------

  def check_actions(self, actions):
    """Returns the actions as an (A, n_actions) array; ValueError names what is wrong."""
    try:
      out = np.asarray(actions, dtype=float)
    except (TypeError, ValueError):
      out = None
    if out is None or out.shape != (self.n_agents, self.n_actions):
      self._explain_bad_actions(actions)
    if not np.all(np.isfinite(out)):
      a, i = np.argwhere(~np.isfinite(out))[0]
      bad = [self.vocabulary.actions[j] for j in np.flatnonzero(~np.isfinite(out[a]))]
      raise ValueError(f'agent {a}: action is not finite in {bad}')
    return out

  def _explain_bad_actions(self, actions):
    """Raises ValueError saying how `actions` fails to be one action per agent."""
    if not isinstance(actions, (list, tuple, np.ndarray)) or len(actions) != self.n_agents:
      length = len(actions) if hasattr(actions, '__len__') else '?'
      raise ValueError(f'expected a list of {self.n_agents} per-agent actions, got '
                       f'{type(actions).__name__} of length {length}')
    for a, action in enumerate(actions):
      shape = np.shape(action)
      if shape != (self.n_actions,):
        raise ValueError(f'agent {a}: action has shape {shape}, expected '
                         f'({self.n_actions},) = {list(self.vocabulary.actions)}')
    raise ValueError(f'actions are not numeric: {actions!r}')

  def apply_actions(self, physics, actions, random_state):
    """Sets the drive commands, performs triggered interactions, advances the bodies."""
    actions = self.check_actions(actions)
    actions[~self.active] = 0.0
    current = self.senses(physics)
    self.events, self.emote_events = [], []
    self.performed[:] = 0
    turn, forward = motion.net_motion(motion.clip_command(actions[:, :_N_MOTION]))
    speed = forward * self._unit / self.control_timestep
    yaw_rate = np.radians(turn) / self.control_timestep
    noise = self.physics_params.actuator_noise
    if noise:
      speed = speed * (1 + noise * self._noise.standard_normal(self.n_agents))
      yaw_rate = yaw_rate * (1 + noise * self._noise.standard_normal(self.n_agents))
    physics.data.ctrl[self._thrust] = speed
    physics.data.ctrl[self._yaw] = yaw_rate
    physics.data.ctrl[self._grip] = 0.0
    triggers = actions[:, _N_MOTION:] > vocabulary.TRIGGER_THRESHOLD
    for a in range(self.n_agents):
      if triggers[a].any():
        self._interact(physics, a, triggers[a], current, random_state)
    self._centre_grasps(physics)
    sharp = self.vocabulary.sense_type_index('sharp')
    body.drift(self.body, self.body_params, current.touching[:, sharp])
    self.step_count += 1
    self._cache_key = None

  def before_substep(self, physics):
    """In 'ideal' mode, imposes each free agent's commanded velocity exactly.

    An agent in contact (its body, or the disc it holds, touches something) is left to
    its force-bounded drive for that substep, so that an ideal agent pushes no harder
    than a dynamic one: the paper's kinematic agents do not bulldoze discs either.
    """
    if not self._ideal:
      return
    data = physics.data
    in_contact = np.zeros(self.n_objects, dtype=bool)
    objects = self._geom_object[np.asarray(data.contact.geom).reshape(-1)]
    in_contact[objects[objects >= 0]] = True
    held = self.held >= 0
    blocked = in_contact[self.n_discs:].copy()
    blocked[held] |= in_contact[self.held[held]]
    active = np.flatnonzero(self.active & ~blocked)
    if not active.size:
      return
    xmat = data.xmat[self._body_ids[self.n_discs + active]]
    speed = data.ctrl[self._thrust[active]]
    dof = self._agent_dof[active]
    data.qvel[dof[:, 0]] = speed * xmat[:, 0]
    data.qvel[dof[:, 1]] = speed * xmat[:, 3]
    data.qvel[dof[:, 2]] = data.ctrl[self._yaw[active]]
    # dm_control's split step integrates with forces from mj_step1: refresh the
    # velocity-dependent ones so the servos see the imposed velocity.
    mujoco.mj_fwdVelocity(physics.model.ptr, data.ptr)

  def _touched_discs(self, agent, current, kind=None):
    """Discs `agent` touches (not the one it holds), optionally of `kind`, in the order
    of the Detection rule: by sense type (vocabulary order), then closest first."""
    row = current.touch[self.n_discs + agent, :self.n_discs]
    if kind is not None:
      row = row & self._kind_mask[kind]
    touched = [d for d in np.flatnonzero(row) if d != self.held[agent]]
    # The detection rule's order: the first sense type in vocabulary order, then the
    # closest; so "Touching_Red -> Pick_Up" takes the red disc, not a green beside it.
    return sorted(touched, key=lambda d: (self.types[d], current.gap[agent, d]))

  def _interact(self, physics, a, triggers, current, random_state):
    """Performs agent `a`'s triggered interactions and emotes, in vocabulary order."""
    names = self.vocabulary.interactions
    for i, name in enumerate(names):
      if not triggers[i]:
        continue
      done = self._handlers[name](physics, a, current, random_state)
      if done is not None:
        self.performed[a, i] = 1
        self.events.append(Event(a, i, done, int(self.types[done])))
    for e in range(len(vocabulary.EMOTES)):
      if triggers[len(names) + e]:
        self.performed[a, len(names) + e] = 1
        self.emote_events.append((a, e))

  def _pick_up(self, physics, a, current, random_state):
    """Welds the closest touched free movable disc in front of `a` to it, at its current pose.

    The grasp reaches discs within `grasp_half_angle` of the heading (the agent's
    "mouth"), so a carried disc leads the agent.
    """
    if self.held[a] >= 0:
      return None
    for d in self._touched_discs(a, current):
      in_reach = abs(current.bearing[a, d]) <= self.grasp_half_angle
      if in_reach and self.movable[d] and not np.any(self.held == d):
        self._set_weld(physics, a, d)
        # Lifted: off the floor's drag, clear of walls and agents.
        physics.model.dof_damping[self._disc_dof[d]] = 0.0
        physics.model.dof_frictionloss[self._disc_dof[d]] = 0.0
        self._set_bits(physics, [d], LIFTED_BITS)
        self.held[a] = d
        if self._kinds[d] == 'sharp':
          self.body[a, body.PAIN] = min(
              1.0, self.body[a, body.PAIN] + self.body_params.pick_up_sharp_pain)
        return d
    return None

  def _set_weld(self, physics, a, d):
    """Switches on the a-d weld with the current relative pose, so the disc does not jump."""
    eq = self._weld_ids[a, d]
    b1, b2 = self._body_ids[self.n_discs + a], self._body_ids[d]
    data = physics.data
    relpos = data.xmat[b1].reshape(3, 3).T @ (data.xpos[b2] - data.xpos[b1])
    relquat = np.empty(4)
    mujoco.mju_negQuat(relquat, data.xquat[b1])
    mujoco.mju_mulQuat(relquat, relquat, data.xquat[b2])
    # eq_data of a weld: anchor (3, in body2's frame), relpose (pos 3 + quat 4), torquescale.
    physics.model.eq_data[eq, 0:3] = 0.0
    physics.model.eq_data[eq, 3:6] = relpos
    physics.model.eq_data[eq, 6:10] = relquat
    physics.data.eq_active[eq] = 1

  def _centre_grasps(self, physics):
    """Swings each held disc a little toward the agent's heading (its "mouth").

    A grasp starts at the disc's pose when picked up (no jump); the weld's target then
    turns by at most `GRASP_SWING_DEG` a control step until the disc sits dead ahead, so
    that a carried disc leads the agent into what it approaches.
    """
    for a in np.flatnonzero(self.held >= 0):
      eq = self._weld_ids[a, self.held[a]]
      x, y = physics.model.eq_data[eq, 3:5]
      angle = np.arctan2(y, x)
      if angle == 0.0:
        continue
      step = np.clip(-angle, -self._swing, self._swing)
      c, s = np.cos(step), np.sin(step)
      physics.model.eq_data[eq, 3:5] = (c * x - s * y, s * x + c * y)

  def _release(self, physics, a):
    """Switches off agent `a`'s weld; returns the disc it held."""
    d = self.held[a]
    physics.data.eq_active[self._weld_ids[a, d]] = 0
    physics.model.dof_damping[self._disc_dof[d]] = self._floor_damping[d]
    physics.model.dof_frictionloss[self._disc_dof[d]] = self._floor_friction[d]
    self._set_bits(physics, [d], RESTING_BITS)
    self.held[a] = -1
    return d

  def _set_bits(self, physics, discs, bits):
    """Sets the collision (contype, conaffinity) of `discs`."""
    geoms = self._collision_geoms[discs]
    physics.model.geom_contype[geoms], physics.model.geom_conaffinity[geoms] = bits

  def _drop(self, physics, a, current, random_state):
    """Sets the held disc down, unless it hangs beyond the reach walls (where no resting
    disc may lie)."""
    if self.held[a] < 0:
      return None
    d = self.held[a]
    limit = self.layout.arena_half_size - self.layout.reach_inset - self.radius[d]
    if np.any(np.abs(self.positions(physics)[d]) > limit):
      return None
    self._release(physics, a)
    laid = max(self._floor_friction[d, 0], self.physics_params.laid_friction)
    physics.model.dof_frictionloss[self._disc_dof[d, :2]] = laid
    return d

  def _colour(self, colour, physics, a, current, random_state):
    """Colours the held disc, else the closest touched material disc."""
    if self.held[a] >= 0 and self._kinds[self.held[a]] == 'material':
      d = self.held[a]
    else:
      touched = [t for t in self._touched_discs(a, current, 'material')
                 if self.movable[t]]
      if not touched:
        return None
      d = touched[0]
    self.types[d] = self.vocabulary.sense_type_index(colour)
    physics.model.geom_rgba[self._visual_geoms[d]] = vocabulary.COLOUR_RGBA[colour]
    return d

  def _eat(self, physics, a, current, random_state):
    """Eats the closest touched food: hunger falls, the food reappears elsewhere."""
    touched = self._touched_discs(a, current, 'food')
    if not touched:
      return None
    d = touched[0]
    for holder in np.flatnonzero(self.held == d):
      self._release(physics, holder)
    self.body[a, body.HUNGER] = max(0.0, self.body[a, body.HUNGER]
                                    - self.body_params.eat_relief)
    self._respawn(physics, d, random_state)
    return d

  def _drink(self, physics, a, current, random_state):
    """Drinks from the closest touched water: thirst falls."""
    touched = self._touched_discs(a, current, 'water')
    if not touched:
      return None
    self.body[a, body.THIRST] = max(0.0, self.body[a, body.THIRST]
                                    - self.body_params.drink_relief)
    return touched[0]

  def _respawn(self, physics, d, random_state):
    """Moves movable disc `d` to a random free place."""
    spawner = layout_lib.Spawner(self.layout, random_state)
    xy = physics.data.xpos[self._body_ids, :2]
    for i in range(self.n_objects):
      if i != d:
        spawner.add(xy[i], self.radius[i])
    new = spawner.scatter(self.radius[d], what=f'respawned disc {d}')
    physics.data.qpos[self._disc_qpos[d, :2]] = new
    physics.data.qvel[self._disc_dof[d]] = 0

  # ---- senses ---------------------------------------------------------------------

  def positions(self, physics):
    """(M, 2) positions of every object, discs then agents."""
    return physics.data.xpos[self._body_ids, :2]

  def headings(self, physics):
    """(A,) headings of the agents in radians."""
    xmat = physics.data.xmat[self._body_ids[self.n_discs:]]
    return np.arctan2(xmat[:, 3], xmat[:, 0])

  def senses(self, physics):
    """Every agent's senses for the current physics state (computed once per state)."""
    key = (self.step_count, physics.data.time)
    if self._cache_key != key:
      self._cache = self._compute_senses(physics)
      self._cache_key = key
    return self._cache

  def _compute_senses(self, physics):
    """Synthesises vision, touch, events and body signals from the MuJoCo state."""
    na, nd, nt = self.n_agents, self.n_discs, self.n_types
    xy = self.positions(physics)
    xmat = physics.data.xmat[self._body_ids[nd:]]
    distance, bearing = senses_lib.relative_geometry(xy[nd:], xmat[:, [0, 3]], xy)
    gap = distance - self._gap_offset
    in_view = np.abs(bearing) <= senses_lib.HALF_FIELD                # (A, M)
    seen = in_view & self._not_self
    if not self.active.all():
      seen[:, nd:] &= self.active[None, :]
      in_view[:, nd:] &= self.active[None, :]
    holders = np.flatnonzero(self.held >= 0)
    if holders.size:
      seen[holders, self.held[holders]] = False
    in_view |= ~self._not_self
    vision = senses_lib.vision(gap, bearing, seen, self.types, nt, self.layout.range)
    if self.physics_params.sensor_noise:
      vision += self.physics_params.sensor_noise * self._noise.standard_normal(vision.shape)
      np.clip(vision, 0.0, 1.0, out=vision)
    touch = senses_lib.contact_matrix(physics.data.contact.geom, self._geom_object,
                                      self.n_objects)
    touching, holding_t, carry_bump = senses_lib.tactile(
        touch, nd, self.held, self.types, self._eye[self.types])
    agents_in_view = in_view[:, nd:].astype(float)                   # (A, A)
    events = np.zeros((na, na, len(self.vocabulary.interactions), nt))
    for ev in self.events:
      seers = in_view[:, ev.disc].copy()
      seers[ev.actor] = True
      events[seers, ev.actor, ev.interaction, ev.sense_type] = 1.0
    emotes = np.zeros((na, na, len(vocabulary.EMOTES)))
    for actor, e in self.emote_events:
      emotes[in_view[:, nd + actor], actor, e] = 1.0
    seen = agents_in_view[:, :, None]
    return Senses(
        vision=vision, touching=touching, holding=holding_t, carry_bump=carry_bump,
        events=events, emotes=emotes, others_visible=agents_in_view,
        others_touching=seen * touching[None], others_holding=seen * holding_t[None],
        others_carry_bump=seen * carry_bump[None], body=self.body.copy(),
        performed=self.performed.copy(), touch=touch, gap=gap, bearing=bearing)
