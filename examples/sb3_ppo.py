"""PPO (Stable-Baselines3) on a registered id, in a process that imported vimaxson_mj first.

    pip install -e '.[rl]'      # Stable-Baselines3, which brings PyTorch
    python examples/sb3_ppo.py --env vimaxson/WallSoloDense-v0 --timesteps 4096

Runs SB3's own ``check_env`` on the environment, trains ``MlpPolicy`` for
``--timesteps`` steps on ``--envs`` subprocess environments (``SubprocVecEnv``: each
worker makes the id afresh), then prints the mean return of a few deterministic
episodes. The package is imported before PyTorch on purpose: no GL library is loaded
until something renders, so PyTorch (and triton, where it is installed) loads beside it.
"""

import argparse
import sys
import warnings

import vimaxson_mj  # noqa: F401  (first: registers the ids; loads no GL library)

try:
  from stable_baselines3 import PPO
  from stable_baselines3.common.env_checker import check_env
  from stable_baselines3.common.env_util import make_vec_env
  from stable_baselines3.common.vec_env import SubprocVecEnv
except ImportError:
  sys.exit("examples/sb3_ppo.py needs Stable-Baselines3 and PyTorch: pip install -e '.[rl]'")
import gymnasium

from vimaxson_mj.environments.adapters import registration


def main(argv=None):
  """Checks the environment, trains PPO, prints the check's warnings and the returns."""
  p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
  p.add_argument('--env', default='vimaxson/WallSoloDense-v0',
                 choices=sorted(registration.ENV_IDS))
  p.add_argument('--timesteps', type=int, default=8192)
  p.add_argument('--envs', type=int, default=2, help='subprocess environments')
  p.add_argument('--episodes', type=int, default=2, help='evaluation episodes')
  p.add_argument('--seed', type=int, default=0)
  args = p.parse_args(argv)
  for name in ('timesteps', 'envs', 'episodes'):
    if getattr(args, name) < 1:
      p.error(f'--{name} must be >= 1, got {getattr(args, name)}')
  with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter('always')
    check_env(gymnasium.make(args.env))
  print(f'SB3 check_env({args.env}): {len(caught)} warnings '
        f'{[str(w.message) for w in caught]}', flush=True)
  # The module prefix makes each spawned worker import the package, Gymnasium's way.
  envs = make_vec_env(f'vimaxson_mj:{args.env}', n_envs=args.envs, seed=args.seed,
                      vec_env_cls=SubprocVecEnv)
  model = PPO('MlpPolicy', envs, n_steps=max(64, args.timesteps // (2 * args.envs)),
              seed=args.seed, device='cpu', verbose=0)
  model.learn(total_timesteps=args.timesteps)
  envs.close()
  env = gymnasium.make(args.env)
  returns = []
  for episode in range(args.episodes):
    obs, _ = env.reset(seed=args.seed + 1000 + episode)
    total, over = 0.0, False
    while not over:
      obs, reward, terminated, truncated, info = env.step(model.predict(obs, deterministic=True)[0])
      total, over = total + reward, terminated or truncated
    returns.append(total)
  print(f'PPO {args.timesteps} steps on {args.env}: returns {[round(r, 3) for r in returns]}, '
        f'success {info["is_success"]}')


if __name__ == '__main__':
  main()
