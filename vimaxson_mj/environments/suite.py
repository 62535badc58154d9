"""A suite-style registry of vimaxson-mj environments, as ``dm_control.suite``.

    env = vimaxson_mj.environments.suite.load('discotech', 'wall', task_kwargs={'random': 0})

``task_kwargs['random']`` seeds the environment (an int or a numpy RandomState);
other task kwargs go to the task's constructor, ``environment_kwargs`` (those of
``ENVIRONMENT_KWARGS``) to ``composer.Environment``. A task of one agent has dm_control's
single-agent form (one action spec, one observation dict, a scalar reward), a task of
several soccer's lists (`base_task`). An episode lasts exactly ``time_limit /
control_timestep`` control steps, as in ``dm_control.rl.control``.
"""

import math

import dm_env
from dm_control import composer
from dm_control.rl import control

from vimaxson_mj.environments import building
from vimaxson_mj.environments import dense
from vimaxson_mj.world import drives
from vimaxson_mj.environments import forage
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.environments import stepping

DEFAULT_TIME_LIMIT = 600.0  # seconds of simulated time = 12000 control steps.
#: The `composer.Environment` arguments that apply here. Not offered: ``n_sub_steps``
#: (the control step is the paper's), ``strip_singleton_obs_buffer_dim`` (always on: the
#: observation shapes are `contract`'s), ``raise_exception_on_physics_error`` (always
#: on: a diverged episode raises and says where).
ENVIRONMENT_KWARGS = ('time_limit', 'max_reset_attempts', 'recompile_mjcf_every_episode',
                      'fixed_initial_state', 'delayed_observation_padding', 'legacy_step')


def _wall(n_agents=2, **kwargs):
  """Section 5's wall with one or two agents."""
  kwargs.setdefault('layout', layout_lib.wall_layout(n_agents=n_agents))
  return building.WallBuilding(**kwargs)


def _wall_solo(**kwargs):
  """The wall scene with a single agent."""
  return _wall(n_agents=1, **kwargs)


def _wall_survival(n_agents=2, **kwargs):
  """The wall with food and water in the arena and the drives on (they rise)."""
  kwargs.setdefault('layout', layout_lib.wall_survival_layout(n_agents=n_agents))
  kwargs.setdefault('drive_params', drives.DriveParams())
  return building.WallBuilding(**kwargs)


def _forage(n_agents=1, **kwargs):
  """Food, water and sharp objects; rewarded for low drives (`forage.Forage`)."""
  kwargs.setdefault('layout', layout_lib.forage_layout(n_agents=n_agents))
  return forage.Forage(**kwargs)


def _wall_dense(n_agents=2, **kwargs):
  """The wall, rewarded densely for reinforcement learning (`dense.DenseWall`)."""
  kwargs.setdefault('layout', layout_lib.wall_layout(n_agents=n_agents))
  return dense.DenseWall(**kwargs)


def _wall_solo_dense(**kwargs):
  """The dense wall with a single agent."""
  return _wall_dense(n_agents=1, **kwargs)


def _forage_dense(n_agents=1, **kwargs):
  """Forage paid for what meals, drinks and sharp objects change (`dense.DenseForage`)."""
  kwargs.setdefault('layout', layout_lib.forage_layout(n_agents=n_agents))
  return dense.DenseForage(**kwargs)


_TASKS = {('discotech', 'wall'): _wall, ('discotech', 'wall_solo'): _wall_solo,
          ('discotech', 'wall_survival'): _wall_survival, ('discotech', 'forage'): _forage,
          # Dense-reward variants for reinforcement learning, as dm_control names its
          # sparse and dense tasks apart (the sparse ones above are unchanged).
          ('discotech', 'wall_dense'): _wall_dense,
          ('discotech', 'wall_solo_dense'): _wall_solo_dense,
          ('discotech', 'forage_dense'): _forage_dense}
ALL_TASKS = tuple(sorted(_TASKS))


def load(domain_name, task_name, task_kwargs=None, environment_kwargs=None,
         visualize_reward=False):
  """Builds the composer Environment for (`domain_name`, `task_name`).

  `visualize_reward` is dm_control.suite's argument: True is refused, since no object here
  changes colour with the reward (the discs' colours are what the agents see).
  """
  key = (domain_name, task_name)
  if key not in _TASKS:
    domains = sorted({d for d, _ in ALL_TASKS})
    if domain_name not in domains:
      raise ValueError(f'unknown domain {domain_name!r}: valid domains are {domains}')
    raise ValueError(f'unknown task {task_name!r} in domain {domain_name!r}: valid tasks '
                     f'are {[t for d, t in ALL_TASKS if d == domain_name]}')
  if visualize_reward:
    raise ValueError('visualize_reward=True is not supported: the discs\' colours are what '
                     'the agents see, so none is recoloured by the reward')
  task_kwargs = dict(task_kwargs or {})
  random_state = task_kwargs.pop('random', None)
  environment_kwargs = dict(environment_kwargs or {})
  unknown = sorted(set(environment_kwargs) - set(ENVIRONMENT_KWARGS))
  if unknown:
    raise ValueError(f'environment_kwargs {unknown} do not apply here: valid are '
                     f'{list(ENVIRONMENT_KWARGS)}')
  environment_kwargs.setdefault('time_limit', DEFAULT_TIME_LIMIT)
  task = _TASKS[key](**task_kwargs)
  return Environment(task, random_state=random_state, **environment_kwargs)


def changes_mjcf_per_episode(task):
  """Whether `task` or one of its entities overrides ``initialize_episode_mjcf``."""
  if type(task).initialize_episode_mjcf is not composer.Task.initialize_episode_mjcf:
    return True
  return any(type(e).initialize_episode_mjcf is not composer.Entity.initialize_episode_mjcf
             for e in task.root_entity.iter_entities())


class Environment(composer.Environment):
  """A composer Environment with episodes of exactly ``time_limit / control_timestep``
  steps, and physics errors that say where the episode diverged and end it until reset.

  Its control step is composer's, without composer's per-substep costs where nothing
  acts between substeps (`stepping`).
  """

  def __init__(self, task, time_limit=float('inf'), recompile_mjcf_every_episode=None,
               **kwargs):
    """As `composer.Environment`, observations unbuffered (`contract`'s shapes).

    `recompile_mjcf_every_episode` (composer's option) defaults to whether the task or
    one of its entities changes the MJCF between episodes (overrides
    ``initialize_episode_mjcf``); none here does, and each episode's
    ``initialize_episode`` restores every model entry the world changes (colours, welds,
    floor drag, collision bits, fixed discs' places), so later resets reuse the compiled
    model (the first reset compiles, as composer's does).
    """
    if recompile_mjcf_every_episode is None:
      recompile_mjcf_every_episode = changes_mjcf_per_episode(task)
    self._extra_substep_hooks = False
    super().__init__(task, time_limit=time_limit, strip_singleton_obs_buffer_dim=True,
                     recompile_mjcf_every_episode=recompile_mjcf_every_episode, **kwargs)
    self._step_limit = step_limit(time_limit, task.control_timestep)
    self._step_count = 0
    self._diverged = None

  @property
  def time_limit(self):
    """Seconds an episode lasts (inf: until the task ends it)."""
    return self._time_limit

  @property
  def per_substep(self):
    """Whether a control step runs its substeps one by one (something acts between
    them), rather than as one `physics.step(n)`."""
    return self._per_substep

  @property
  def observation_updater(self):
    """The `stepping.Updater` that reads the observables."""
    return self._observation_updater

  def observe_as_composer(self):
    """Reads the observables with composer's own updater from now on (until the physics
    is recompiled): the reference the batched reads are checked against."""
    self._observation_updater = self._observation_updater.composer

  def reset(self):
    self._step_count = 0
    self._diverged = None
    return super().reset()

  def step(self, action):
    if self._diverged is not None:
      raise RuntimeError(f'{self._diverged}; call reset() before stepping again')
    if self._reset_next_step:
      return super().step(action)        # composer's reset on the step after the last
    try:
      timestep = self._control_step(action)
    except control.PhysicsError as e:
      self._diverged = (f'physics diverged at control step {self.task.world.step_count} '
                        f'(t={self.physics.data.time:.3f}s)')
      raise control.PhysicsError(f'{self._diverged}; the episode is over, call reset(). '
                                 f'Cause: {e}') from e
    self._step_count += 1
    if timestep.mid() and self._step_count >= self._step_limit:
      self._reset_next_step = True
      timestep = timestep._replace(step_type=dm_env.StepType.LAST)
    return timestep

  def add_extra_hook(self, hook_name, hook_callable):
    super().add_extra_hook(hook_name, hook_callable)
    self._extra_substep_hooks |= hook_name in stepping.SUBSTEP_HOOKS
    self._per_substep = self._per_substep or self._extra_substep_hooks

  def _recompile_physics_and_update_observables(self):
    super()._recompile_physics_and_update_observables()
    self._per_substep = self._extra_substep_hooks or stepping.acts_per_substep(self._task)

  def _make_observation_updater(self):
    return stepping.Updater(self._task.observables, super()._make_observation_updater())

  def _control_step(self, action):
    """composer's control step, its substeps one `physics.step(n)` when no hook acts
    between them and its observables read once (`stepping`)."""
    physics, updater, n = self._physics_proxy, self._observation_updater, self._n_sub_steps
    self._hooks.before_step(physics, action, self._random_state)
    updater.prepare_for_next_control_step()
    if self._per_substep:
      for i in range(n):
        self._substep(action)
        if i < n - 1:
          updater.substep_update()
    else:
      stepping.physics_step(self._physics, n)
    self._hooks.after_step(physics, self._random_state)
    updater.read()
    reward = self._task.get_reward(physics)
    discount = self._task.get_discount(physics)
    terminating = (self._task.should_terminate_episode(physics)
                   or self._physics.time() >= self._time_limit)
    step_type = dm_env.StepType.LAST if terminating else dm_env.StepType.MID
    self._reset_next_step = terminating
    return dm_env.TimeStep(step_type, reward, discount, updater.get_observation())


def step_limit(time_limit, control_timestep):
  """Control steps in `time_limit` seconds (inf for inf; a fraction of a step rounds up)."""
  if time_limit == float('inf'):
    return float('inf')
  if not time_limit > 0:
    raise ValueError(f'time_limit must be > 0 seconds, got {time_limit}')
  steps = time_limit / control_timestep
  return max(1, round(steps) if math.isclose(steps, round(steps)) else math.ceil(steps))
