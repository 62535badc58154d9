"""The Gymnasium ids of the single-agent tasks, registered without importing the tasks.

Gymnasium 1.0 dropped its entry-point plugins; what it documents instead is a package
that registers its ids on import, named in the id (``'module:Env-v0'``) or passed to
``gymnasium.register_envs``. Importing ``vimaxson_mj`` calls `register` when Gymnasium
is installed, so every one of these works in a fresh process, a subprocess vector
env's worker included:

    gymnasium.make('vimaxson_mj:vimaxson/WallSolo-v0')
    import vimaxson_mj; gymnasium.register_envs(vimaxson_mj)
    gymnasium.make('vimaxson/WallSolo-v0')

This module imports gymnasium only; the environment (MuJoCo, dm_control) is imported
when an id is made.
"""

NAMESPACE = 'vimaxson'
#: Gymnasium id -> suite task, for every single-agent task.
ENV_IDS = {f'{NAMESPACE}/WallSolo-v0': 'wall_solo',
           f'{NAMESPACE}/WallSoloDense-v0': 'wall_solo_dense',
           f'{NAMESPACE}/Forage-v0': 'forage',
           f'{NAMESPACE}/ForageDense-v0': 'forage_dense'}
ENTRY_POINT = 'vimaxson_mj.environments.adapters.gym_env:DiscoTechEnv'
#: Control steps of an episode (`wrapping.EPISODE_STEPS`; kept here so that registering
#: imports nothing of the environment).
MAX_EPISODE_STEPS = 1000


def register():
  """Registers `ENV_IDS` with Gymnasium, each with ``max_episode_steps`` (again is
  harmless)."""
  import gymnasium
  for env_id, task in ENV_IDS.items():
    if env_id not in gymnasium.registry:
      gymnasium.register(env_id, entry_point=ENTRY_POINT, kwargs={'task': task},
                         max_episode_steps=MAX_EPISODE_STEPS)
