"""The single-agent tasks as Gymnasium environments (needs the ``[gym]`` extra).

    import gymnasium
    env = gymnasium.make('vimaxson_mj:vimaxson/WallSoloDense-v0', render_mode='rgb_array')

`DiscoTechEnv` wraps the dm_control form of a single-agent task (`suite`). Its spaces
are float32: a flat observation ``Box`` in [0, 1] (``observation_mode='dict'``: the
`Dict` of the contract's arrays) and a normalised action ``Box(-1, 1)`` (`wrapping`).
The reward is the task's; ``info`` holds its terms (``reward_<name>``) and
``is_success``. A finished wall is ``terminated``, the time limit (`wrapping.EPISODE_STEPS`
control steps unless ``environment_kwargs`` sets ``time_limit``) ``truncated``. The
episode's randomness comes from ``task_kwargs['random']`` until ``reset(seed=...)``
reseeds it. An environment pickles and copies as its arguments (`wrapping.Rebuilt`).
Ids: `registration.ENV_IDS`.
"""

import gymnasium

from vimaxson_mj.environments.adapters import registration
from vimaxson_mj.environments.adapters import wrapping

ENV_IDS = registration.ENV_IDS


def register():
  """Registers `ENV_IDS` with gymnasium (importing vimaxson_mj already has)."""
  registration.register()


class DiscoTechEnv(wrapping.Rebuilt, gymnasium.Env):
  """One single-agent DiscoTech task as a `gymnasium.Env`."""

  metadata = {'render_modes': list(wrapping.RENDER_MODES), 'render_fps': 20}

  def __init__(self, task='wall_solo', task_kwargs=None, environment_kwargs=None,
               render_mode=None, observation_mode='flat', width=wrapping.FRAME_SIZE[0],
               height=wrapping.FRAME_SIZE[1], camera=wrapping.DEFAULT_CAMERA):
    """`task`: a single-agent suite task; the kwargs go to `suite.load`.

    `observation_mode`: 'flat' (a Box) or 'dict'. `width`, `height`, `camera`: the
    frames of ``render()`` (camera ``top_down``, ``perspective`` or ``agent``, which
    follows the agent).
    """
    self._keep_arguments(task=task, task_kwargs=task_kwargs,
                         environment_kwargs=environment_kwargs, render_mode=render_mode,
                         observation_mode=observation_mode, width=width, height=height,
                         camera=camera)
    wrapping.check_arguments(observation_mode, render_mode, width, height)
    self._env = wrapping.load(task, task_kwargs, environment_kwargs, multi_agent=False)
    self.render_mode, self._mode = render_mode, observation_mode
    self.metadata = dict(self.metadata, render_fps=round(1 / self._env.control_timestep()))
    self._spec = self._env.action_spec()
    self.observation_space = wrapping.observation_space(self._env.observation_spec(),
                                                        observation_mode)
    self.action_space = wrapping.action_space(self._spec)
    self._frames = wrapping.Frames(self._env, render_mode, width, height, camera)
    self._over = True

  @property
  def dm_env(self):
    """The wrapped dm_control environment."""
    return self._env

  def observation_layout(self):
    """[(key, slice, shape)] of the flat observation (`wrapping.observation_layout`)."""
    return wrapping.observation_layout(self._env.observation_spec())

  def task_action(self, action):
    """The task's action (motion in degrees and units, triggers 0 or 1) of `action`."""
    return wrapping.task_action(action, self._spec)

  def reset(self, *, seed=None, options=None):
    super().reset(seed=seed)
    if seed is not None:
      wrapping.seed(self._env, seed)
    timestep = self._env.reset()
    self._over = False
    return wrapping.observation(timestep.observation, self._mode), self._info()

  def step(self, action):
    if self._over:
      raise RuntimeError('the episode is over (or not begun): call reset()')
    timestep = self._env.step(self.task_action(action))
    terminated, truncated = wrapping.ends(timestep)
    self._over = terminated or truncated
    return (wrapping.observation(timestep.observation, self._mode), float(timestep.reward),
            terminated, truncated, self._info())

  def _info(self):
    """The info dict of the current state (`wrapping.info`)."""
    task, physics = self._env.task, self._env.physics
    return wrapping.info(task.reward_terms(physics)[0], task.agent_success(physics)[0])

  def render(self):
    return self._frames.render()

  def close(self):
    self._frames.close()
