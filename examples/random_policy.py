"""A random policy in the dm_control form: the two-agent wall, one action per agent.

    python examples/random_policy.py --steps 200
"""

import argparse

import vimaxson_mj  # noqa: F401  (loads no GL library until a frame)

import numpy as np

from vimaxson_mj.environments import suite


def main(argv=None):
  """Steps the wall with uniform random actions; prints the steps and the rewards."""
  p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
  p.add_argument('--task', default='wall', choices=[t for _, t in suite.ALL_TASKS])
  p.add_argument('--steps', type=int, default=1000)
  p.add_argument('--seed', type=int, default=0)
  args = p.parse_args(argv)
  env = suite.load('discotech', args.task, task_kwargs={'random': args.seed})
  rng = np.random.default_rng(args.seed)
  timestep, total = env.reset(), 0.0
  specs = env.task.per_agent(env.action_spec())
  for _ in range(args.steps):
    actions = [rng.uniform(s.minimum, s.maximum) for s in specs]
    timestep = env.step(env.task.in_form(actions))
    total += np.sum(timestep.reward)
    if timestep.last():
      break
  print(f'{args.task}: {env.task.world.step_count} steps, reward {total:g} (all agents)')


if __name__ == '__main__':
  main()
