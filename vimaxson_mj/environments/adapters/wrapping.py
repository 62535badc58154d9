"""What the Gymnasium and PettingZoo adapters share: spaces, actions, observations, info,
episode ends, frames and rebuilding from arguments.

Needs gymnasium (the ``[gym]`` or ``[pettingzoo]`` extra).

Spaces are float32 throughout. The observation is by default one flat ``Box`` in [0, 1]:
the contract's keys (`contract.OBSERVATION_KEYS`) in that order, each raveled in C order
(`observation_layout` gives each key's slice); ``observation_mode='dict'`` gives the
`Dict` of the same arrays instead. The action is a ``Box(-1, 1)`` of the task's length:
the three motion values scaled from [-1, 1] onto [0, their limit] (turn left and right
in 0..4 degrees, forward in 0..4 units), then one trigger per interaction and emote,
which fires when its value is above 0 (`task_action`).
"""

import numpy as np
from gymnasium import spaces

from vimaxson_mj import contract
from vimaxson_mj.environments import render
from vimaxson_mj.environments import suite
from vimaxson_mj.world import physics_params

DOMAIN = 'discotech'
OBSERVATION_MODES = ('flat', 'dict')
RENDER_MODES = ('rgb_array', 'depth_array')
#: Default frame size (width, height) and camera of ``render()``.
FRAME_SIZE = (320, 320)
DEFAULT_CAMERA = 'top_down'
#: Control steps of an episode for reinforcement learning (50 s of simulated time): an
#: episode of the suite (12,000 steps) is too long for the budgets RL runs on.
EPISODE_STEPS = 1000
#: Where a trigger of the normalised action fires (the task's 0.5 on its [0, 1]).
TRIGGER_THRESHOLD = 0.0


def observation_layout(spec):
  """[(key, slice, shape)] of one agent's flat observation, from its observation spec."""
  layout, start = [], 0
  for key in (k for k in contract.OBSERVATION_KEYS if k in spec):
    size = int(np.prod(spec[key].shape))
    layout.append((key, slice(start, start + size), tuple(spec[key].shape)))
    start += size
  return layout


def observation_space(spec, mode):
  """The float32 space of one agent's observation in `mode` ('flat' or 'dict')."""
  boxes = {key: spaces.Box(low=np.broadcast_to(spec[key].minimum, shape).astype(np.float32),
                           high=np.broadcast_to(spec[key].maximum, shape).astype(np.float32),
                           dtype=np.float32)
           for key, _, shape in observation_layout(spec)}
  if mode == 'dict':
    return spaces.Dict(boxes)
  return spaces.Box(low=np.concatenate([b.low.ravel() for b in boxes.values()]),
                    high=np.concatenate([b.high.ravel() for b in boxes.values()]),
                    dtype=np.float32)


def observation(obs, mode):
  """One agent's observation in `mode`, copied to float32 (the environment reuses its
  buffers)."""
  keys = [k for k in contract.OBSERVATION_KEYS if k in obs]
  if mode == 'dict':
    return {key: np.array(obs[key], dtype=np.float32) for key in keys}
  return np.concatenate([np.ravel(obs[key]) for key in keys]).astype(np.float32)


def action_space(spec):
  """The normalised action space of an action spec: float32 Box(-1, 1)."""
  return spaces.Box(low=-1.0, high=1.0, shape=spec.shape, dtype=np.float32)


def task_action(action, spec):
  """The task's action (float64, in the spec's bounds) of a normalised `action`: motion
  scaled onto [0, limit], each trigger 1 above `TRIGGER_THRESHOLD` else 0."""
  action = np.asarray(action, dtype=np.float64)
  if action.shape != spec.shape:
    raise ValueError(f'expected an action of shape {spec.shape}, got {action.shape}')
  n = len(contract.MOTION_LIMITS)
  motion = (np.clip(action[:n], -1.0, 1.0) + 1.0) / 2.0 * spec.maximum[:n]
  return np.r_[motion, (action[n:] > TRIGGER_THRESHOLD).astype(np.float64)]


def normalised_action(task_action_, spec):
  """The normalised action whose `task_action` is `task_action_` (triggers to +-1)."""
  task_action_ = np.asarray(task_action_, dtype=np.float64)
  n = len(contract.MOTION_LIMITS)
  motion = task_action_[:n] / spec.maximum[:n] * 2.0 - 1.0
  triggers = np.where(task_action_[n:] > 0.5, 1.0, -1.0)
  return np.r_[motion, triggers].astype(np.float32)


def info(terms, success):
  """An info dict: the reward terms as ``reward_<name>``, and ``is_success``."""
  return dict({f'reward_{name}': value for name, value in terms.items()},
              is_success=bool(success))


def ends(timestep):
  """(terminated, truncated) of a dm_env timestep: a LAST step with discount 0 ends the
  task (a finished wall), one with discount > 0 is cut short (the time limit)."""
  if not timestep.last():
    return False, False
  return bool(timestep.discount == 0), bool(timestep.discount > 0)


def check_arguments(observation_mode, render_mode, width, height):
  """ValueError naming the value and the choices, before anything is built."""
  if observation_mode not in OBSERVATION_MODES:
    raise ValueError(f'observation_mode must be one of {list(OBSERVATION_MODES)}, got '
                     f'{observation_mode!r}')
  if render_mode not in (None, *RENDER_MODES):
    raise ValueError(f'render_mode must be one of {list(RENDER_MODES)} or None, got '
                     f'{render_mode!r}')
  for name, value in (('width', width), ('height', height)):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
      raise ValueError(f'render {name} must be a whole number >= 1, got {value!r}')


def load(task, task_kwargs, environment_kwargs, multi_agent):
  """The suite environment of `task` (episodes of `EPISODE_STEPS` unless
  `environment_kwargs` sets ``time_limit``), checked to be of several agents or of one
  (`multi_agent`)."""
  environment_kwargs = dict(environment_kwargs or {})
  environment_kwargs.setdefault('time_limit', EPISODE_STEPS * physics_params.CONTROL_TIMESTEP)
  env = suite.load(DOMAIN, task, task_kwargs=task_kwargs,
                   environment_kwargs=environment_kwargs)
  n_agents = env.task.layout.n_agents
  if multi_agent and n_agents == 1:
    raise ValueError(f'task {task!r} has one agent: use '
                     'vimaxson_mj.environments.adapters.gym_env for it')
  if not multi_agent and n_agents > 1:
    raise ValueError(f'task {task!r} has {n_agents} agents: use '
                     f'vimaxson_mj.environments.adapters.pettingzoo_env for several agents')
  return env


def seed(env, value):
  """Reseeds `env`'s random state in place (the next reset draws the episode from it)."""
  if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < 0:
    raise ValueError(f'seed must be a non-negative int, got {value!r}')
  env.random_state.seed(int(value) % 2 ** 32)


class Rebuilt:
  """Pickles and copies an environment as the arguments it was made with: a copy is a
  new environment of the same arguments, to be reset before it steps (the episode under
  way is not carried over; MuJoCo's and dm_control's objects do not pickle)."""

  def _keep_arguments(self, **arguments):
    self._arguments = arguments

  def __getstate__(self):
    return {'arguments': self._arguments, 'spec': getattr(self, 'spec', None)}

  def __setstate__(self, state):
    self.__init__(**state['arguments'])
    if state.get('spec') is not None:         # set by gymnasium.make, not an argument
      self.spec = state['spec']


class Frames:
  """Frames of an environment in `render_mode` ('rgb_array', 'depth_array', or None: no
  frames) from `camera`; the renderer follows each recompiled physics."""

  def __init__(self, env, render_mode, width, height, camera):
    """Checks `camera` against the model's cameras and the agents' (ValueError)."""
    choices = render.camera_names(env.physics.model)
    if camera not in choices and camera != render.AGENT_CAMERA:
      raise ValueError(f'unknown camera {camera!r}: valid are {choices} (or '
                       f'{render.AGENT_CAMERA!r}, agent 0\'s)')
    self._env, self._mode, self._size, self._camera = env, render_mode, (width, height), camera
    self._renderer = self._model = None

  def render(self):
    """The current frame: (height, width, 3) uint8, or (height, width) float32 metres
    for 'depth_array'; None without a render mode."""
    if self._mode is None:
      return None
    model = self._env.physics.model.ptr
    if self._renderer is None or model is not self._model:
      self.close()
      self._renderer = render.Renderer(self._env.physics, *self._size, camera=self._camera)
      self._model = model
    if self._mode == 'depth_array':
      return self._renderer.depth(self._env.physics)
    return self._renderer.render(self._env.physics)

  def close(self):
    """Frees the renderer."""
    if self._renderer is not None:
      self._renderer.close()
    self._renderer = self._model = None
