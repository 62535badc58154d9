"""A suite-style registry of vimaxson-mj environments, as ``dm_control.suite``.

    env = vimaxson_mj.suite.load('discotech', 'wall', task_kwargs={'random': 0})

``task_kwargs['random']`` seeds the environment (an int or a numpy RandomState);
other task kwargs go to the task's constructor, ``environment_kwargs`` to
``composer.Environment``.
"""

from dm_control import composer
from dm_control.rl import control

from vimaxson_mj import building
from vimaxson_mj import drives
from vimaxson_mj import forage
from vimaxson_mj import layout as layout_lib

DEFAULT_TIME_LIMIT = 600.0  # seconds of simulated time = 12000 control steps.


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


_TASKS = {('discotech', 'wall'): _wall, ('discotech', 'wall_solo'): _wall_solo,
          ('discotech', 'wall_survival'): _wall_survival, ('discotech', 'forage'): _forage}
ALL_TASKS = tuple(sorted(_TASKS))


def load(domain_name, task_name, task_kwargs=None, environment_kwargs=None):
  """Builds the composer Environment for (`domain_name`, `task_name`)."""
  key = (domain_name, task_name)
  if key not in _TASKS:
    domains = sorted({d for d, _ in ALL_TASKS})
    if domain_name not in domains:
      raise ValueError(f'unknown domain {domain_name!r}: valid domains are {domains}')
    raise ValueError(f'unknown task {task_name!r} in domain {domain_name!r}: valid tasks '
                     f'are {[t for d, t in ALL_TASKS if d == domain_name]}')
  task_kwargs = dict(task_kwargs or {})
  random_state = task_kwargs.pop('random', None)
  environment_kwargs = dict(environment_kwargs or {})
  environment_kwargs.setdefault('time_limit', DEFAULT_TIME_LIMIT)
  environment_kwargs.setdefault('strip_singleton_obs_buffer_dim', True)
  task = _TASKS[key](**task_kwargs)
  return Environment(task, random_state=random_state, **environment_kwargs)


class Environment(composer.Environment):
  """A composer Environment whose physics errors say where the episode diverged."""

  def step(self, action):
    try:
      return super().step(action)
    except control.PhysicsError as e:
      raise control.PhysicsError(
          f'physics diverged at control step {self.task.world.step_count} '
          f'(t={self.physics.data.time:.3f}s); the episode is over, call reset(). '
          f'Cause: {e}') from e
