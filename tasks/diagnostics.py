"""What the diagnostic commands (`tasks.green_weights`, `tasks.drop_geometry`) share:
their seed flags, the wall's learning and vision flags, and the Settings those give."""

import argparse

from tasks import wall as wall_cli
from vimaxson_mj import experiment


def parser(prog, description):
  """A diagnostic's parser with --seed, --runs and the learning and vision flags."""
  p = argparse.ArgumentParser(prog=prog, description=description)
  p.add_argument('--seed', type=int, default=0, help='first seed (default 0)')
  p.add_argument('--runs', type=int, default=10, help='seeds to run (default 10)')
  wall_cli.add_learning_flags(p)
  wall_cli.add_vision_flags(p)
  return p


def parse(p, argv):
  """(args, experiment.Settings of the learning and vision flags); bad seed flags are
  refused."""
  args = p.parse_args(argv)
  if args.seed < 0 or args.runs < 1:
    p.error('--seed must be >= 0 and --runs >= 1')
  return args, experiment.Settings(**wall_cli.learning_and_vision(args))
