"""A training loop on Gymnasium's `vimaxson/WallSolo-v0`, vectorised with SyncVectorEnv.

    python examples/gym_training.py --iterations 20 --steps 200

The policy is linear in the flattened observation (motion: a sigmoid scaled to the
action bounds; triggers: above 0.5) and is trained by random search: each iteration
tries a perturbation of its weights on every sub-environment and keeps it when its mean
return beats the current one. The wall's reward is sparse (1 per disc joining the
wall), so short runs mostly earn 0: the loop shows the plumbing, not a solved task.
"""

import argparse

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

import gymnasium
import numpy as np
from gymnasium.wrappers import FlattenObservation

from vimaxson_mj.environments.adapters import gym_env


def make_env():
  """One WallSolo env with its observation dict flattened to a vector."""
  return FlattenObservation(gymnasium.make('vimaxson/WallSolo-v0'))


def act(weights, obs, high):
  """Actions of the linear policy for a batch of flat observations."""
  out = obs @ weights
  return np.clip(high / (1 + np.exp(-out)), 0.0, high)


def rollout(envs, weights, steps, seed):
  """Mean return over the sub-environments of `steps` steps from reset(seed)."""
  obs, _ = envs.reset(seed=seed)
  high = envs.single_action_space.high
  total = np.zeros(envs.num_envs)
  for _ in range(steps):
    obs, reward, terminated, truncated, _ = envs.step(act(weights, obs, high))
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
  gym_env.register()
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
