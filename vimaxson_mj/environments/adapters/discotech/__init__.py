"""The multi-agent DiscoTech tasks as PettingZoo environments, one module each with its
version (PettingZoo's convention):

    from vimaxson_mj.environments.adapters.discotech import wall_dense_v0
    parallel = wall_dense_v0.parallel_env(task_kwargs={'random': 0})
    aec = wall_dense_v0.env()

Modules: `wall_v0`, `wall_dense_v0`, `wall_survival_v0`, `forage_v0`, `forage_dense_v0`
(forage with two agents unless ``task_kwargs`` says otherwise). Every argument goes to
`pettingzoo_env.DiscoTechParallelEnv`.
"""

from vimaxson_mj.environments.adapters import pettingzoo_env


def factories(task, n_agents=None):
  """(env, parallel_env) of `task`: the AEC and the parallel environment, each taking
  `DiscoTechParallelEnv`'s arguments; `n_agents` is the default ``task_kwargs['n_agents']``."""

  def parallel_env(task_kwargs=None, **kwargs):
    """The parallel environment (`pettingzoo_env.DiscoTechParallelEnv`)."""
    task_kwargs = dict(task_kwargs or {})
    if n_agents is not None:
      task_kwargs.setdefault('n_agents', n_agents)
    return pettingzoo_env.DiscoTechParallelEnv(task, task_kwargs=task_kwargs, **kwargs)

  def env(task_kwargs=None, **kwargs):
    """The AEC environment (PettingZoo's conversion of the parallel one)."""
    from pettingzoo.utils import conversions
    return conversions.parallel_to_aec(parallel_env(task_kwargs, **kwargs))

  return env, parallel_env
