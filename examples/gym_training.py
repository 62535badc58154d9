"""A training loop on Gymnasium's `vimaxson/WallSolo-v0`, vectorised with SyncVectorEnv.

    python examples/gym_training.py --iterations 20 --steps 200

The policy is linear in the flat observation, squashed by tanh onto the normalised
action Box(-1, 1) (a trigger fires above 0), and is trained by random search: each iteration
tries a perturbation of its weights on every sub-environment and keeps it when its mean
return beats the current one. The wall's reward is sparse (1 per disc joining the
wall), so short runs mostly earn 0: the loop shows the plumbing, not a solved task.
"""

import argparse

import sys

import vimaxson_mj  # noqa: F401  (registers the ids; loads no GL library)

try:
  import gymnasium
except ImportError:
  sys.exit("examples/gym_training.py needs Gymnasium: pip install -e '.[gym]'")
import numpy as np


def make_env():
  """One WallSolo env (a flat float32 observation, a normalised action)."""
  return gymnasium.make('vimaxson/WallSolo-v0')


def act(weights, obs):
  """Actions of the linear policy for a batch of flat observations."""
  return np.tanh(obs @ weights).astype(np.float32)


def rollout(envs, weights, steps, seed):
  """Mean return over the sub-environments of `steps` steps from reset(seed)."""
  obs, _ = envs.reset(seed=seed)
  total = np.zeros(envs.num_envs)
  for _ in range(steps):
    obs, reward, terminated, truncated, _ = envs.step(act(weights, obs))
    total += reward
  return total.mean()


def main(argv=None):
  """Random search over the policy's weights; prints each iteration's return."""
  p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
  p.add_argument('--iterations', type=int, default=50)
  p.add_argument('--steps', type=int, default=2000, help='steps per rollout')
  p.add_argument('--envs', type=int, default=2, help='sub-environments')
  p.add_argument('--seed', type=int, default=0)
  args = p.parse_args(argv)
  envs = gymnasium.vector.SyncVectorEnv([make_env] * args.envs)
  rng = np.random.default_rng(args.seed)
  shape = (envs.single_observation_space.shape[0], envs.single_action_space.shape[0])
  weights = rng.normal(0.0, 0.01, shape)
  best = rollout(envs, weights, args.steps, args.seed)
  for it in range(args.iterations):
    trial = weights + rng.normal(0.0, 0.05, shape)
    score = rollout(envs, trial, args.steps, args.seed + it + 1)
    if score > best:
      weights, best = trial, score
    print(f'iteration {it}: return {score:g} (best {best:g})', flush=True)
  envs.close()


if __name__ == '__main__':
  main()
