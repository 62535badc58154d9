"""What every DiscoTech task shares: the scene, per-agent specs and the world's hooks.

A task subclasses `DiscoTechTask` and adds its reward and its end (`agent_rewards`,
`should_terminate_episode`, and `after_step` for what it tracks); the scene, the
observables, the action and reward specs and the physics hooks come from here.

The form follows dm_control: a task of one agent has one action spec, one observation
dict and a scalar reward (as `dm_control.suite`); a task of several has a list of each,
one entry per agent (as `dm_control.locomotion.soccer`). `per_agent` and `in_form`
convert between a task's form and per-agent lists.
"""

import numpy as np
from dm_control import composer
from dm_env import specs

from vimaxson_mj import contract
from vimaxson_mj.world import physics_params as physics_params_lib
from vimaxson_mj.world.mjcf import scene as scene_lib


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
    self.multi_agent = layout.n_agents > 1
    self._action_spec = specs.BoundedArray(
        shape=(len(v.actions),), dtype=np.float64, name='\t'.join(v.actions),
        minimum=np.zeros(len(v.actions)), maximum=contract.action_maximum(v))

  @property
  def root_entity(self):
    return self.scene.arena

  @property
  def observables(self):
    return self.in_form(self.scene.observables())

  @property
  def agents(self):
    return self.scene.agents

  def per_agent(self, value):
    """`value` (an observation, reward or action in this task's form) as a per-agent list."""
    return list(value) if self.multi_agent else [value]

  def in_form(self, values):
    """Per-agent `values` in this task's form: the list, or a single agent's value."""
    values = list(values)
    return values if self.multi_agent else values[0]

  def action_spec(self, physics):
    """Per agent: [TL deg, TR deg, MF units] then interaction triggers (in this form)."""
    return self.in_form(self._action_spec for _ in self.scene.agents)

  def get_reward_spec(self):
    return self.in_form(specs.Array(shape=(), dtype=np.float64, name='reward')
                        for _ in self.scene.agents)

  def get_reward(self, physics):
    return self.in_form(self.agent_rewards(physics))

  def agent_rewards(self, physics):
    """Each agent's reward for the last control step (a task defines it)."""
    raise NotImplementedError

  def reward_terms(self, physics):
    """Each agent's reward for the last control step as named terms summing to it (a
    dict per agent; a task names its own terms)."""
    return [{'reward': float(r)} for r in self.agent_rewards(physics)]

  def agent_success(self, physics):
    """Per agent, whether the task counts the current state a success (none by default)."""
    return [False for _ in self.scene.agents]

  def _single_action(self, action):
    """A single agent's `action`, its shape checked (ValueError says what was expected)."""
    shape = np.shape(action)
    if shape != self._action_spec.shape:
      raise ValueError(f'this task has one agent: expected one action of shape '
                       f'{self._action_spec.shape} = {self._action_spec.name.split()}, '
                       f'got shape {shape}')
    return action

  def after_compile(self, physics, random_state):
    self.world.after_compile(physics)

  def initialize_episode(self, physics, random_state):
    self.world.initialize_episode(physics, random_state)

  def before_step(self, physics, action, random_state):
    if not self.multi_agent:
      action = [self._single_action(action)]
    self.world.apply_actions(physics, action, random_state)

  @property
  def acts_per_substep(self):
    """Whether a hook acts between physics substeps: 'ideal' mode imposes velocities, and
    a task that overrides a substep hook acts in its own way."""
    cls = type(self)
    return (self.world.actuation.ideal
            or cls.before_substep is not DiscoTechTask.before_substep
            or cls.after_substep is not composer.Task.after_substep)

  def before_substep(self, physics, action, random_state):
    self.world.before_substep(physics)
