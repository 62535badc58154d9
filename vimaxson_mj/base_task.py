"""What every DiscoTech task shares: the scene, per-agent specs and the world's hooks.

A task subclasses `DiscoTechTask` and adds its reward and its end (`get_reward`,
`should_terminate_episode`, and `after_step` for what it tracks); the scene, the
observables, the action and reward specs and the physics hooks come from here.
"""

import numpy as np
from dm_control import composer
from dm_env import specs

from vimaxson_mj import contract
from vimaxson_mj import physics_params as physics_params_lib
from vimaxson_mj import scene as scene_lib


class DiscoTechTask(composer.Task):
  """A composer task over one `scene.Scene`: one action, observation and reward per agent."""

  def __init__(self, layout, physics_params, drive_params, xml_dir):
    """Builds the scene of `layout` and switches on every agent's observables."""
    self.scene = scene_lib.Scene(layout, physics_params, drive_params, xml_dir)
    self.layout = self.scene.layout
    self.world = self.scene.world
    self.set_timesteps(control_timestep=physics_params_lib.CONTROL_TIMESTEP,
                       physics_timestep=physics_params.physics_timestep)
    self.scene.enable_observables()
    v = layout.vocabulary
    self._action_spec = specs.BoundedArray(
        shape=(len(v.actions),), dtype=np.float64, name='action',
        minimum=np.zeros(len(v.actions)), maximum=contract.action_maximum(v))

  @property
  def root_entity(self):
    return self.scene.arena

  @property
  def observables(self):
    return self.scene.observables()

  @property
  def agents(self):
    return self.scene.agents

  def action_spec(self, physics):
    """One action spec per agent: [TL deg, TR deg, MF units] then interaction triggers."""
    return [self._action_spec for _ in self.scene.agents]

  def get_reward_spec(self):
    return [specs.Array(shape=(), dtype=np.float64, name='reward')
            for _ in self.scene.agents]

  def after_compile(self, physics, random_state):
    self.world.after_compile(physics)

  def initialize_episode(self, physics, random_state):
    self.world.initialize_episode(physics, random_state)

  def before_step(self, physics, action, random_state):
    self.world.apply_actions(physics, action, random_state)

  def before_substep(self, physics, action, random_state):
    self.world.before_substep(physics)
