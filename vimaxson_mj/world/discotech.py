"""The DiscoTech world: one control step of the logical state over a compiled physics.

`World` owns no mechanism of its own; it composes the binding (ids), the state, the
actuation, the interactions, the grasps, the placement and the sensing, and calls them
in the order of a control step: senses at the start, motion commands, interactions,
grasp swing, drives.
"""

import numpy as np

from vimaxson_mj.world import drives as drives_lib
from vimaxson_mj.world.mjcf import entities
from vimaxson_mj.world import physics_params as physics_params_lib
from vimaxson_mj.world import actuation as actuation_lib
from vimaxson_mj.world import binding as binding_lib
from vimaxson_mj.world import grasp
from vimaxson_mj.world import interactions as interactions_lib
from vimaxson_mj.world import placement
from vimaxson_mj.world.senses import sensing as sensing_lib
from vimaxson_mj.world import state as state_lib


def _of_state(name, doc):
  """A read-only `World` property: `State`'s attribute `name`."""
  return property(lambda self: getattr(self.state, name), doc=doc)


class World:
  """Logical state and senses of DiscoTech, bound to one compiled physics.

  Public attributes: `layout`, `vocabulary`, `agents`, `discs` (the entities),
  `n_agents`, `n_discs`, `n_objects`, `radius` (M,), `movable` (N,), `objects`,
  `state` (`state.State`), and after compilation `binding` (`binding.Binding`).
  """

  def __init__(self, layout, agents, discs, welds, control_timestep,
               drive_params=drives_lib.DriveParams(), grasp_half_angle_deg=180.0,
               physics_params=physics_params_lib.PhysicsParams()):
    """`agents`, `discs`: the attached entities; `welds`: (A, N) weld elements or None."""
    if not 0 < grasp_half_angle_deg <= 180:
      raise ValueError(f'grasp_half_angle_deg must be in (0, 180], got {grasp_half_angle_deg}')
    self.grasp_half_angle = np.radians(grasp_half_angle_deg)
    self.layout, self.vocabulary = layout, layout.vocabulary
    self.agents, self.discs, self._welds = agents, discs, welds
    self.drive_params, self.physics_params = drive_params, physics_params
    self.objects = state_lib.Objects(discs, agents, self.vocabulary)
    self.n_agents, self.n_discs = self.objects.n_agents, self.objects.n_discs
    self.n_objects = self.objects.n_objects
    self.radius, self.movable = self.objects.radius, self.objects.movable
    self.state = state_lib.State(self.objects, len(self.vocabulary.interactions),
                                 drive_params)
    self.actuation = actuation_lib.Actuation(self.vocabulary, self.n_agents,
                                             layout.agent_radius, control_timestep,
                                             physics_params)
    self._sharp = self.vocabulary.sense_type_index('sharp')
    self._noise = np.random.default_rng(0)
    self.binding = self._sensing = self._grasps = self._interactions = None

  # ---- the logical state, by the names the experiment and tasks read ------------

  types = _of_state('types', '(M,) sense-type index of each object.')
  held = _of_state('held', '(A,) disc each agent holds, -1 for none.')
  drives = _of_state('drives', '(A, 3) hunger, thirst and pain of each agent.')
  events = _of_state('events', 'The `state.Event`s of the last control step.')
  active = _of_state('active', '(A,) bool: False once an agent has left the world.')
  step_count = _of_state('step_count', 'Control steps since the episode began.')

  # ---- composer callbacks ---------------------------------------------------------

  def after_compile(self, physics):
    """Caches the ids of every body, geom, joint, actuator and weld."""
    self.binding = binding_lib.Binding(physics, self.agents, self.discs, self._welds)
    self._grasps = grasp.Grasps(self.binding, self.n_discs,
                                self.physics_params.laid_friction)
    self._interactions = interactions_lib.Interactions(
        self.state, self.objects, self.binding, self._grasps, self.layout,
        self.drive_params, self.grasp_half_angle)
    self._sensing = sensing_lib.Sensing(self.state, self.objects, self.binding,
                                        self.layout, self.physics_params.sensor_noise,
                                        self.physics_params.drive_force)

  def initialize_episode(self, physics, random_state):
    """Places discs and agents, resets colours, grasps and drives."""
    self._noise = np.random.default_rng(random_state.randint(2 ** 31))
    placement.spawn(physics, self.binding, self.objects, self.layout, self.discs,
                    random_state)
    physics.data.qvel[:] = 0
    physics.data.ctrl[:] = 0
    self._grasps.reset(physics, self.movable)
    self.state.reset()
    self._sensing.invalidate()
    physics.model.geom_rgba[self.binding.visual_geoms] = [
        entities.rgba_of(d.kind, d.colour) for d in self.discs]
    physics.forward()

  def apply_actions(self, physics, actions, random_state):
    """Sets the drive commands, performs triggered interactions, advances the drives."""
    actions = self.actuation.check(actions)
    if not all(self.active.tolist()):
      actions[~self.active] = 0.0
    current = self.senses(physics)
    self.state.begin_step()
    self.actuation.command(physics, self.binding, actions, self._noise)
    for a, triggers in enumerate(self.actuation.triggers(actions).tolist()):
      if any(triggers):
        self._interactions.perform(physics, a, triggers, current, random_state)
    self._grasps.centre(physics, self.held)
    drives_lib.drift(self.drives, self.drive_params, current.touching[:, self._sharp])
    self.state.step_count += 1
    self._sensing.invalidate()

  def before_substep(self, physics):
    """In 'ideal' mode, imposes each free agent's commanded velocity exactly."""
    self.actuation.impose(physics, self.binding, self.n_discs, self.held, self.active)

  def check_actions(self, actions):
    """Returns the actions as an (A, n_actions) array; ValueError names what is wrong."""
    return self.actuation.check(actions)

  # ---- outside interventions ------------------------------------------------------

  def deactivate(self, physics, agent):
    """Takes `agent` out of the world: it sets down what it holds, leaves the arena,
    is seen by no one and ignores its actions (the paper's "teacher is removed")."""
    if self.held[agent] >= 0:
      self._interactions.release(physics, agent)
    self.active[agent] = False
    park = self.layout.arena_half_size + 10.0 + 2.0 * agent
    placement.set_agent_pose(physics, self.binding, agent, (park, park, 0.0))
    physics.forward()
    self._sensing.invalidate()

  def place_agent(self, physics, agent, x, y, heading=0.0):
    """Teleports `agent` to (x, y) facing `heading` (radians), at rest (a scene helper)."""
    placement.teleport_agent(physics, self.binding, agent, x, y, heading)

  def place_disc(self, physics, disc, x, y):
    """Teleports `disc` to (x, y), at rest (a fixed one moves its body; a scene helper)."""
    placement.teleport_disc(physics, self.binding, self.objects, disc, x, y)

  # ---- reading the world ----------------------------------------------------------

  def positions(self, physics):
    """(M, 2) positions of every object, discs then agents."""
    return self.binding.positions(physics)

  def headings(self, physics):
    """(A,) headings of the agents in radians."""
    return self.binding.headings(physics)

  def senses(self, physics):
    """Every agent's senses for the current physics state (computed once per state)."""
    return self._sensing.senses(physics, self._noise)
