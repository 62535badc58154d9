"""Pools the runs of several wall records (``tasks.wall --json`` files) into one table.

Run: python -m tasks.pool results/results.json results/seeds-10-19.json ...

Each case's runs are gathered from every file that has it; a seed found twice in one case
is refused (the files overlap), as is a file that is not a wall record or whose settings
differ from the first file's. It prints, per case, the seeds pooled, the runs finished,
the mean time to build with its 95% interval and the mean straightness, then B/A and C/A
with their bootstrap intervals (`stats.ratio_ci`), over finished runs. Records made on
different platforms (`provenance`: versions, CPU) are pooled as samples of one model, and
the table says so: their runs are not each other's bit for bit.
"""

import argparse
import json
import sys

from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.reporting import stats


def load(path):
  """The record at `path`; ValueError naming the file when it is not a wall record."""
  try:
    with open(path) as f:
      doc = json.load(f)
  except (OSError, json.JSONDecodeError) as e:
    raise ValueError(f'{path}: cannot read a JSON record: {e}') from None
  if not isinstance(doc, dict) or not isinstance(doc.get('cases'), dict):
    raise ValueError(f'{path}: not a wall record (no "cases"; made by tasks.wall --json?)')
  return doc


#: Settings entries that say which runs a record holds, not how they were run.
WHICH_RUNS = ('cases',)


def configuration(doc):
  """The record's settings without the entries that say which runs it holds."""
  return {k: v for k, v in doc.get('settings', {}).items() if k not in WHICH_RUNS}


def pool(docs, paths):
  """{case: list of run details} over `docs`; ValueError on mixed settings or a seed twice."""
  runs = {}
  for doc, path in zip(docs, paths):
    if configuration(doc) != configuration(docs[0]):
      raise ValueError(f'{path}: its settings differ from {paths[0]}\'s; pool runs of one '
                       f'configuration only')
    for case, summary in doc['cases'].items():
      detail = summary.get('runs_detail')
      if detail is None:
        raise ValueError(f'{path}: case {case} has no "runs_detail"')
      seen = {r['seed'] for r in runs.get(case, [])}
      twice = sorted(seen & {r['seed'] for r in detail})
      if twice:
        raise ValueError(f'{path}: case {case} seeds {twice} are already pooled from '
                         f'an earlier file')
      runs.setdefault(case, []).extend(detail)
  return runs


def steps(detail):
  """Time to build of each run (None where the wall was not finished)."""
  return [r['steps'] for r in detail]


def platforms(docs, paths):
  """One line per distinct platform of `docs` with the files made on it, when there are two
  or more (a record made before records named theirs counts as 'not recorded')."""
  made_on = {}
  for doc, path in zip(docs, paths):
    key = json.dumps(doc.get('platform', 'not recorded'), sort_keys=True)
    made_on.setdefault(key, []).append(path)
  if len(made_on) < 2:
    return []
  return [f'platform {json.loads(k)}: {", ".join(v)}' for k, v in made_on.items()]


def lines(runs):
  """The printed table: one line per case, then the ratios."""
  out = []
  for case in experiment.CASES:
    if case not in runs:
      continue
    detail = runs[case]
    seeds = sorted(r['seed'] for r in detail)
    finished = stats.finished(steps(detail))
    mean, low, high = stats.mean_ci(finished)
    straight = stats.mean(r.get('straightness') for r in detail)
    done = len(finished)
    out.append(f'{case}: seeds {seeds[0]}-{seeds[-1]} ({len(seeds)} runs), finished '
               f'{done}/{len(seeds)}, mean {stats.fmt(mean)} ({stats.fmt(low)}-'
               f'{stats.fmt(high)}) steps, straightness {stats.fmt(straight, 2)}')
  for case in ('B', 'C'):
    if case in runs and 'A' in runs:
      ratio, low, high = stats.ratio_ci(steps(runs[case]), steps(runs['A']))
      out.append(f'{case}/A: {ratio:.2f} (95% CI {low:.2f}-{high:.2f})')
  return out


def main(argv=None):
  """Command line: pool the records named and print the table."""
  p = argparse.ArgumentParser(prog='python -m tasks.pool', description=__doc__.split('\n')[0])
  p.add_argument('records', nargs='+', help='tasks.wall --json files')
  args = p.parse_args(argv)
  try:
    docs = [load(path) for path in args.records]
    runs = pool(docs, args.records)
  except ValueError as e:
    p.exit(2, f'error: {e}\n')
  print('\n'.join(lines(runs)))
  mixed = platforms(docs, args.records)
  if mixed:
    print('pooled over more than one platform (samples of one model, not the same runs):')
    print('\n'.join(mixed))
  return 0


if __name__ == '__main__':
  sys.exit(main())
