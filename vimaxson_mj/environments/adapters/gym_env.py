"""The single-agent tasks as Gymnasium environments (needs the ``[gym]`` extra).

    from vimaxson_mj.environments.adapters import gym_env
    gym_env.register()                       # explicit: importing registers nothing
    env = gymnasium.make('vimaxson/WallSolo-v0', render_mode='rgb_array')

`DiscoTechEnv` wraps the dm_control form of a single-agent task (`suite`): the
observation is the agent's dict of arrays (a `Dict` of `Box` spaces bounded to [0, 1]),
the action its vector (a `Box` from the action spec), the reward the task's. A finished
wall is ``terminated``, the time limit ``truncated``. The episode's randomness comes from
``task_kwargs['random']`` until ``reset(seed=...)`` reseeds it.
"""

import gymnasium

from vimaxson_mj.environments.adapters import wrapping

#: Gymnasium id -> suite task, for every single-agent task.
ENV_IDS = {'vimaxson/WallSolo-v0': 'wall_solo', 'vimaxson/Forage-v0': 'forage'}


def register():
  """Registers `ENV_IDS` with gymnasium (again is harmless)."""
  for env_id, task in ENV_IDS.items():
    if env_id not in gymnasium.registry:
      gymnasium.register(env_id, entry_point=DiscoTechEnv, kwargs={'task': task})


class DiscoTechEnv(gymnasium.Env):
  """One single-agent DiscoTech task as a `gymnasium.Env`."""

  metadata = {'render_modes': list(wrapping.RENDER_MODES), 'render_fps': 20}

  def __init__(self, task='wall_solo', task_kwargs=None, environment_kwargs=None,
               render_mode=None):
    """`task`: a single-agent suite task; the kwargs go to `suite.load`."""
    self._env = wrapping.load(task, task_kwargs, environment_kwargs, render_mode,
                              multi_agent=False)
    self.render_mode = render_mode
    self.metadata = dict(self.metadata, render_fps=round(1 / self._env.control_timestep()))
    self.observation_space = wrapping.space(self._env.observation_spec())
    self.action_space = wrapping.space(self._env.action_spec())
    self._frames = wrapping.Frames(self._env, render_mode)
    self._over = True

  @property
  def dm_env(self):
    """The wrapped dm_control environment."""
    return self._env

  def reset(self, *, seed=None, options=None):
    super().reset(seed=seed)
    if seed is not None:
      wrapping.seed(self._env, seed)
    timestep = self._env.reset()
    self._over = False
    return wrapping.observation(timestep.observation), {}

  def step(self, action):
    if self._over:
      raise RuntimeError('the episode is over (or not begun): call reset()')
    timestep = self._env.step(action)
    terminated, truncated = wrapping.ends(timestep)
    self._over = terminated or truncated
    return (wrapping.observation(timestep.observation), float(timestep.reward),
            terminated, truncated, {})

  def render(self):
    return self._frames.render()

  def close(self):
    self._frames.close()
