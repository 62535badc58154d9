"""Builds a DiscoTech scene from a layout: arena, agents, discs, grasp welds, world state."""

import dataclasses
import functools

import numpy as np

from dm_control.composer.observation import observable
from dm_env import specs

from vimaxson_mj.world.senses import observations as agent_observations
from vimaxson_mj import contract
from vimaxson_mj.world import drives
from vimaxson_mj.world.mjcf import entities
from vimaxson_mj import motion
from vimaxson_mj.world.mjcf import names
from vimaxson_mj.world import physics_params as physics_params_lib
from vimaxson_mj.world import discotech

#: Marker colours that tell agents apart in a video (white, black, then others).
AGENT_MARKERS = ((1, 1, 1, 1), (0.1, 0.1, 0.1, 1), (1, 0.5, 0, 1), (0.6, 0.2, 0.9, 1))


class Scene:
  """The composer entities of one layout and the World that animates them."""

  def __init__(self, layout, physics_params=physics_params_lib.PhysicsParams(),
               drive_params=drives.DriveParams(), xml_dir=None):
    """Builds the MJCF: every disc and agent attached to the arena, welds inactive."""
    if physics_params.disc_radius is not None:
      layout = dataclasses.replace(layout, disc_radius=physics_params.disc_radius)
    self.layout = layout
    self.physics_params = physics_params
    control_timestep = physics_params_lib.CONTROL_TIMESTEP
    self.arena = entities.Arena(half_size=layout.arena_half_size, xml_dir=xml_dir,
                                reach_inset=layout.reach_inset)
    self.arena.mjcf_model.option.timestep = physics_params.physics_timestep
    self.agents = self._add_agents(control_timestep, xml_dir)
    self.discs = self._add_discs(xml_dir)
    self.welds = self._add_welds()
    self.world = discotech.World(layout, self.agents, self.discs, self.welds,
                                 control_timestep, drive_params,
                                 physics_params=physics_params)
    shapes = contract.observation_shapes(layout.vocabulary)
    batch = agent_observations.Batch(self.world)
    for a, agent in enumerate(self.agents):
      for k, key in enumerate(contract.OBSERVATION_KEYS):
        agent.observables.add_observable(
            key, _Bounded(self._sense(a, key), shapes[key], batch=(batch, a, k)))

  def _add_agents(self, control_timestep, xml_dir):
    """Attaches the layout's agents, their servos bounded a little above full speed."""
    layout, params = self.layout, self.physics_params
    max_speed, max_yaw = motion.max_speeds(layout.agent_radius, control_timestep)
    agents = []
    for a in range(layout.n_agents):
      agent = entities.Agent(names.agent_name(a), radius=layout.agent_radius,
                             marker_rgba=AGENT_MARKERS[a % len(AGENT_MARKERS)],
                             max_speed=1.2 * max_speed, max_yaw_rate=1.2 * max_yaw,
                             drive_force=params.drive_force, xml_dir=xml_dir)
      self.arena.attach(agent)
      agents.append(agent)
    return agents

  def _add_discs(self, xml_dir):
    """Attaches the layout's discs, in layout order."""
    params = self.physics_params
    discs = []
    for i, (group, _) in enumerate(self.layout.discs):
      disc = entities.Disc(names.disc_name(i), group.kind, group.colour,
                           radius=self.layout.disc_radius_of(group), fixed=group.fixed,
                           damping=params.floor_damping, mass=params.disc_mass,
                           friction=params.floor_friction,
                           xml_dir=xml_dir)
      self.arena.attach(disc)
      discs.append(disc)
    return discs

  def _add_welds(self):
    """(A, N) inactive agent-disc welds (None for a fixed disc)."""
    equality = self.arena.mjcf_model.equality
    solref = (self.physics_params.grip_time_constant, 1.0)
    return [[None if d.fixed else equality.add(
        'weld', name=names.weld_name(a, i), body1=agent.body, body2=d.body,
        active='false', solref=solref)
             for i, d in enumerate(self.discs)]
            for a, agent in enumerate(self.agents)]

  def _sense(self, agent, key):
    """An observable callable reading one of `agent`'s senses (agent rows in its order)."""
    world = self.world
    if key in contract.AGENT_KEYS:
      order = contract.as_slice(contract.agent_order(len(self.agents), agent))

      def read_rows(physics):
        return getattr(world.senses(physics), key)[agent][order]
      return read_rows

    def read(physics):
      return getattr(world.senses(physics), key)[agent]
    return read

  def observables(self):
    """Per-agent observable dicts, in agent order (as dm_control soccer does)."""
    return [agent.observables.as_dict(fully_qualified=False) for agent in self.agents]

  def enable_observables(self):
    """Switches on every agent observable."""
    for agent in self.agents:
      for obs in agent.observables.as_dict().values():
        obs.enabled = True


class _Bounded(observable.Generic):
  """A Generic observable whose spec says its bounds (`contract.OBSERVATION_BOUNDS`).

  `batch`: (reader, agent, index): the same value is ``reader.read(physics)[agent][index]``
  (`agent_observations.Batch`), which the updater reads once for all observables
  (`stepping`).
  """

  def __init__(self, raw_observation_callable, shape, batch=None):
    super().__init__(raw_observation_callable)
    self.batch = batch
    low, high = contract.OBSERVATION_BOUNDS
    self._spec = specs.BoundedArray(shape, np.float64, low, high)

  @property
  def array_spec(self):
    return self._spec

  def _callable(self, physics):
    """The raw callable bound to `physics` (Generic's lambda costs a frame more a read)."""
    return functools.partial(self._raw_callable, physics)
