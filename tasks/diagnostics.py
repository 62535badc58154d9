"""What the diagnostic commands (`tasks.green_weights`, `tasks.drop_geometry`) share:
their seed flags, the wall's --preset and --set, and the Settings those give."""

import argparse

from tasks import wall as wall_cli
from vimaxson_mj.experiments import wall as experiment


def parser(prog, description):
  """A diagnostic's parser with --seed, --runs, --preset and --set."""
  p = argparse.ArgumentParser(prog=prog, description=description)
  p.add_argument('--seed', type=int, default=0, help='first seed (default 0)')
  p.add_argument('--runs', type=int, default=10, help='seeds to run (default 10)')
  wall_cli.add_settings_flags(p)
  return p


def parse(p, argv, shorthands=()):
  """(args, experiment.Settings of --preset and --set over the `shorthands`, 'FIELD=VALUE'
  texts of the command's own flags); bad seed flags are refused."""
  args = wall_cli.parse_with_retired(p, argv)
  if args.seed < 0 or args.runs < 1:
    p.error('--seed must be >= 0 and --runs >= 1')
  return args, wall_cli.settings_of(p, args, experiment.Settings(), shorthands(args)
                                    if callable(shorthands) else shorthands)


def add_case_flag(p, default):
  """Adds --case (A, B, C or all; `default`) to parser `p`."""
  p.add_argument('--case', default=default, help=f'A, B, C or all (default {default})')


def cases_and_seeds(p, args):
  """(the cases --case names, the seeds of --seed and --runs); a bad --case is refused."""
  cases = list(experiment.CASES) if args.case.upper() == 'ALL' else [args.case.upper()]
  if any(c not in experiment.CASES for c in cases):
    p.error(f'--case must be one of {list(experiment.CASES)} or all, got {args.case!r}')
  return cases, range(args.seed, args.seed + args.runs)
