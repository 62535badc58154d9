"""A PettingZoo parallel loop on the two-agent wall (`discotech.wall_v0`), random actions.

    python examples/pettingzoo_loop.py --steps 200
"""

import argparse

import sys

import vimaxson_mj  # noqa: F401  (loads no GL library until a frame)

try:
  from vimaxson_mj.environments.adapters.discotech import wall_v0
except ImportError:
  sys.exit("examples/pettingzoo_loop.py needs PettingZoo: pip install -e '.[pettingzoo]'")


def main(argv=None):
  """Steps the wall until the episode ends or `--steps`; prints what each agent earned."""
  p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
  p.add_argument('--steps', type=int, default=1000)
  p.add_argument('--seed', type=int, default=0)
  args = p.parse_args(argv)
  env = wall_v0.parallel_env(task_kwargs={'random': args.seed})
  observations, _ = env.reset()
  for agent in env.possible_agents:
    env.action_space(agent).seed(args.seed)
  returns, steps = dict.fromkeys(env.possible_agents, 0.0), 0
  while env.agents and steps < args.steps:
    actions = {agent: env.action_space(agent).sample() for agent in env.agents}
    observations, rewards, terminations, truncations, _ = env.step(actions)
    for agent, reward in rewards.items():
      returns[agent] += reward
    steps += 1
  print(f'wall: {steps} steps, returns {returns}')
  env.close()


if __name__ == '__main__':
  main()
