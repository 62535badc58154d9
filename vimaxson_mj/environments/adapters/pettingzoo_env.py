"""The multi-agent tasks as PettingZoo parallel environments (needs the ``[pettingzoo]`` extra).

    from vimaxson_mj.environments.adapters import pettingzoo_env
    env = pettingzoo_env.DiscoTechParallelEnv('wall', task_kwargs={'random': 0})
    observations, infos = env.reset()
    while env.agents:
      actions = {a: env.action_space(a).sample() for a in env.agents}
      observations, rewards, terminations, truncations, infos = env.step(actions)

`DiscoTechParallelEnv` wraps the dm_control form of a task of several agents (`suite`):
agents ``agent_0``, ``agent_1``, ... in index order (in the wall task ``agent_0`` is the
teacher's body); each observes its dict of arrays (agent rows relative to itself,
`contract`) and acts with its vector. A finished wall is a termination, the time limit a
truncation, for every agent at once (the episode ends for all). The episode's randomness
comes from ``task_kwargs['random']`` until ``reset(seed=...)`` reseeds it.
"""

import functools

from pettingzoo import ParallelEnv

from vimaxson_mj.world.mjcf import names
from vimaxson_mj.environments.adapters import wrapping


class DiscoTechParallelEnv(ParallelEnv):
  """One multi-agent DiscoTech task as a PettingZoo `ParallelEnv`."""

  metadata = {'name': 'vimaxson_discotech_v0', 'render_modes': list(wrapping.RENDER_MODES),
              'render_fps': 20, 'is_parallelizable': True}

  def __init__(self, task='wall', task_kwargs=None, environment_kwargs=None,
               render_mode=None):
    """`task`: a suite task of several agents; the kwargs go to `suite.load`."""
    self._env = wrapping.load(task, task_kwargs, environment_kwargs, render_mode,
                              multi_agent=True)
    self.render_mode = render_mode
    self.possible_agents = [names.agent_name(a)
                            for a in range(self._env.task.layout.n_agents)]
    self.agents = []
    self._observation_spaces = dict(zip(self.possible_agents, map(
        wrapping.space, self._env.observation_spec())))
    self._action_spaces = dict(zip(self.possible_agents, map(
        wrapping.space, self._env.action_spec())))
    self._frames = wrapping.Frames(self._env, render_mode)

  @property
  def dm_env(self):
    """The wrapped dm_control environment."""
    return self._env

  @functools.lru_cache(maxsize=None)
  def observation_space(self, agent):
    return self._observation_spaces[agent]

  @functools.lru_cache(maxsize=None)
  def action_space(self, agent):
    return self._action_spaces[agent]

  def reset(self, seed=None, options=None):
    if seed is not None:
      wrapping.seed(self._env, seed)
    timestep = self._env.reset()
    self.agents = list(self.possible_agents)
    return self._per_agent(map(wrapping.observation, timestep.observation)), self._infos()

  def step(self, actions):
    if not self.agents:
      raise RuntimeError('the episode is over (or not begun): call reset()')
    missing = [a for a in self.agents if a not in actions]
    if missing:
      raise ValueError(f'no action for {missing}: every agent acts at every step')
    timestep = self._env.step([actions[a] for a in self.possible_agents])
    terminated, truncated = wrapping.ends(timestep)
    observations = self._per_agent(map(wrapping.observation, timestep.observation))
    rewards = self._per_agent(map(float, timestep.reward))
    terminations = self._per_agent([terminated] * len(self.agents))
    truncations = self._per_agent([truncated] * len(self.agents))
    infos = self._infos()
    if terminated or truncated:
      self.agents = []
    return observations, rewards, terminations, truncations, infos

  def _per_agent(self, values):
    """{agent: value} of per-agent `values` in agent order."""
    return dict(zip(self.possible_agents, values))

  def _infos(self):
    """An empty info dict per agent."""
    return {a: {} for a in self.possible_agents}

  def render(self):
    return self._frames.render()

  def close(self):
    self._frames.close()
