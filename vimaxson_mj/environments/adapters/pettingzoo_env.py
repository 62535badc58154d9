"""The multi-agent tasks as PettingZoo parallel environments (needs the ``[pettingzoo]`` extra).

    from vimaxson_mj.environments.adapters.discotech import wall_dense_v0
    env = wall_dense_v0.parallel_env(task_kwargs={'random': 0})
    observations, infos = env.reset(seed=0)
    while env.agents:
      actions = {a: env.action_space(a).sample() for a in env.agents}
      observations, rewards, terminations, truncations, infos = env.step(actions)

`DiscoTechParallelEnv` wraps the dm_control form of a task of several agents (`suite`):
agents ``agent_0``, ``agent_1``, ... in index order (in the wall task ``agent_0`` is the
teacher's body); each observes its own arrays (agent rows relative to itself,
`contract`) as a flat float32 Box (or a `Dict`, ``observation_mode='dict'``) and acts
with a normalised Box(-1, 1) (`wrapping`). ``state()`` is every agent's flat
observation, concatenated in agent order (``state_space``), for a centralised critic.
``infos`` hold each agent's reward terms and ``is_success``. A finished wall is a
termination, the time limit a truncation, for every agent at once. The episode's
randomness comes from ``task_kwargs['random']`` until ``reset(seed=...)`` reseeds it.
An environment pickles and copies as its arguments (`wrapping.Rebuilt`). One module per
environment, PettingZoo's way: `discotech`.
"""

import functools

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from vimaxson_mj.world.mjcf import names
from vimaxson_mj.environments.adapters import wrapping


class DiscoTechParallelEnv(wrapping.Rebuilt, ParallelEnv):
  """One multi-agent DiscoTech task as a PettingZoo `ParallelEnv`."""

  metadata = {'name': 'vimaxson_discotech_v0', 'render_modes': list(wrapping.RENDER_MODES),
              'render_fps': 20, 'is_parallelizable': True}

  def __init__(self, task='wall', task_kwargs=None, environment_kwargs=None,
               render_mode=None, observation_mode='flat', width=wrapping.FRAME_SIZE[0],
               height=wrapping.FRAME_SIZE[1], camera=wrapping.DEFAULT_CAMERA):
    """`task`: a suite task of several agents; the kwargs go to `suite.load`.

    `observation_mode`: 'flat' (a Box) or 'dict'. `width`, `height`, `camera`: the
    frames of ``render()`` (camera ``top_down``, ``perspective`` or ``agent_<n>``).
    """
    self._keep_arguments(task=task, task_kwargs=task_kwargs,
                         environment_kwargs=environment_kwargs, render_mode=render_mode,
                         observation_mode=observation_mode, width=width, height=height,
                         camera=camera)
    wrapping.check_arguments(observation_mode, render_mode, width, height)
    self._env = wrapping.load(task, task_kwargs, environment_kwargs, multi_agent=True)
    self.render_mode, self._mode = render_mode, observation_mode
    self.metadata = dict(self.metadata, name=f'vimaxson_{task}_v0')
    self.possible_agents = [names.agent_name(a)
                            for a in range(self._env.task.layout.n_agents)]
    self.agents = []
    obs_specs, self._specs = self._env.observation_spec(), self._env.action_spec()
    self._observation_spaces = {a: wrapping.observation_space(s, observation_mode)
                                for a, s in zip(self.possible_agents, obs_specs)}
    self._action_spaces = {a: wrapping.action_space(s)
                           for a, s in zip(self.possible_agents, self._specs)}
    flat = [wrapping.observation_space(s, 'flat') for s in obs_specs]
    self.state_space = spaces.Box(low=np.concatenate([b.low for b in flat]),
                                  high=np.concatenate([b.high for b in flat]),
                                  dtype=np.float32)
    self._frames = wrapping.Frames(self._env, render_mode, width, height, camera)
    self._observation = None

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
    self._observation = timestep.observation
    return self._observations(), self._infos()

  def step(self, actions):
    if not self.agents:
      raise RuntimeError('the episode is over (or not begun): call reset()')
    missing = [a for a in self.agents if a not in actions]
    if missing:
      raise ValueError(f'no action for {missing}: every agent acts at every step')
    timestep = self._env.step([wrapping.task_action(actions[a], spec)
                               for a, spec in zip(self.possible_agents, self._specs)])
    terminated, truncated = wrapping.ends(timestep)
    self._observation = timestep.observation
    rewards = self._per_agent(map(float, timestep.reward))
    terminations = self._per_agent([terminated] * len(self.agents))
    truncations = self._per_agent([truncated] * len(self.agents))
    observations, infos = self._observations(), self._infos()
    if terminated or truncated:
      self.agents = []
    return observations, rewards, terminations, truncations, infos

  def state(self):
    """Every agent's flat observation, concatenated in agent order (`state_space`)."""
    if self._observation is None:
      raise RuntimeError('no state before the first reset(): call reset()')
    return np.concatenate([wrapping.observation(o, 'flat') for o in self._observation])

  def _observations(self):
    return self._per_agent(wrapping.observation(o, self._mode) for o in self._observation)

  def _per_agent(self, values):
    """{agent: value} of per-agent `values` in agent order."""
    return dict(zip(self.possible_agents, values))

  def _infos(self):
    """Each agent's reward terms and ``is_success`` (`wrapping.info`)."""
    task, physics = self._env.task, self._env.physics
    return self._per_agent(map(wrapping.info, task.reward_terms(physics),
                               task.agent_success(physics)))

  def render(self):
    return self._frames.render()

  def close(self):
    self._frames.close()

