"""What the Gymnasium and PettingZoo adapters share: spaces, observations, episode ends, frames.

Needs gymnasium (the ``[gym]`` or ``[pettingzoo]`` extra).
"""

import numpy as np
from dm_env import specs
from gymnasium import spaces

from vimaxson_mj.environments import render
from vimaxson_mj.environments import suite

DOMAIN = 'discotech'
#: The frame size of ``render_mode='rgb_array'`` (width, height), top-down camera.
FRAME_SIZE = (320, 320)


def space(spec):
  """The gymnasium space of a dm_env spec: a Box (bounded where the spec is) or a Dict."""
  if isinstance(spec, dict):
    return spaces.Dict({key: space(value) for key, value in spec.items()})
  if isinstance(spec, specs.BoundedArray):
    low = np.broadcast_to(spec.minimum, spec.shape).astype(spec.dtype)
    high = np.broadcast_to(spec.maximum, spec.shape).astype(spec.dtype)
    return spaces.Box(low=low, high=high, shape=spec.shape, dtype=spec.dtype)
  return spaces.Box(low=-np.inf, high=np.inf, shape=spec.shape, dtype=spec.dtype)


def observation(obs):
  """A copy of one agent's observation dict (the environment reuses its buffers)."""
  return {key: np.array(value) for key, value in obs.items()}


def ends(timestep):
  """(terminated, truncated) of a dm_env timestep: a LAST step with discount 0 ends the
  task (a finished wall), one with discount > 0 is cut short (the time limit)."""
  if not timestep.last():
    return False, False
  return bool(timestep.discount == 0), bool(timestep.discount > 0)


RENDER_MODES = ('rgb_array',)


def load(task, task_kwargs, environment_kwargs, render_mode, multi_agent):
  """The suite environment of `task`, checked to be of several agents or of one
  (`multi_agent`), after checking `render_mode`."""
  if render_mode not in (None, *RENDER_MODES):
    raise ValueError(f'render_mode must be one of {list(RENDER_MODES)} or None, got '
                     f'{render_mode!r}')
  env = suite.load(DOMAIN, task, task_kwargs=task_kwargs,
                   environment_kwargs=environment_kwargs)
  n_agents = env.task.layout.n_agents
  if multi_agent and n_agents == 1:
    raise ValueError(f'task {task!r} has one agent: use vimaxson_mj.environments.adapters.gym_env for it')
  if not multi_agent and n_agents > 1:
    raise ValueError(f'task {task!r} has {n_agents} agents: use '
                     f'vimaxson_mj.environments.adapters.pettingzoo_env for several agents')
  return env


def seed(env, value):
  """Reseeds `env`'s random state in place (the next reset draws the episode from it)."""
  if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < 0:
    raise ValueError(f'seed must be a non-negative int, got {value!r}')
  env.random_state.seed(int(value) % 2 ** 32)


class Frames:
  """Top-down RGB frames of an environment in `render_mode` ('rgb_array', or None: no
  frames); the renderer follows each recompiled physics."""

  def __init__(self, env, render_mode, size=FRAME_SIZE):
    self._env, self._mode, self._size = env, render_mode, size
    self._renderer = self._model = None

  def render(self):
    """The current frame, (height, width, 3) uint8 (None without a render mode)."""
    if self._mode is None:
      return None
    model = self._env.physics.model.ptr
    if self._renderer is None or model is not self._model:
      self.close()
      self._renderer = render.Renderer(self._env.physics, *self._size)
      self._model = model
    return self._renderer.render(self._env.physics)

  def close(self):
    """Frees the renderer."""
    if self._renderer is not None:
      self._renderer.close()
    self._renderer = self._model = None
