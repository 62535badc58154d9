"""Pools the runs of several wall records (``tasks.wall --json`` files) into one table.

Run: python -m tasks.pool results/results.json results/seeds-10-19.json ...

Each case's runs are gathered from every file that has it; a seed found twice in one case
is refused (the files overlap), as is a file that is not a wall record of this version
(an imitation or survival record, a hand-broken one, one of no runs or an unknown case:
one line naming the file) or whose settings differ from the first file's. It says what
it pooled, and what it did not: an interrupted record's missing runs, failed runs. It prints, per case, the seeds pooled, the runs finished,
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
  """The record at `path`; ValueError naming the file when it is not a wall record of
  this version (`check`)."""
  try:
    with open(path, encoding='utf-8') as f:
      doc = json.load(f)
  except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
    raise ValueError(f'{path}: cannot read a JSON record: {e}') from None
  check(doc, path)
  return doc


#: What a record of another command holds that a wall record does not.
OTHER_KINDS = {'spec': 'a tasks.imitate record', 'experiment': 'a tasks.survival record',
               'generations': 'a tasks.imitate --generations record'}
#: The settings every wall record of this version names.
WALL_SETTINGS = ('max_steps', 'wall_length', 'arena')


def check(doc, path):
  """ValueError naming `path` and the problem unless `doc` is a wall record that can be
  pooled: its kind (made by tasks.wall), its version (the settings it names), and each
  case's runs, every one with a seed."""
  if not isinstance(doc, dict) or not isinstance(doc.get('cases'), dict):
    raise ValueError(f'{path}: not a wall record (no "cases"; made by tasks.wall --json?)')
  for key, kind in OTHER_KINDS.items():
    if key in doc:
      raise ValueError(f'{path}: {kind}, not a wall record: only tasks.wall records pool')
  settings = doc.get('settings')
  if not isinstance(settings, dict) or any(k not in settings for k in WALL_SETTINGS):
    raise ValueError(f'{path}: its settings do not name {list(WALL_SETTINGS)}: not a wall '
                     'record of this version')
  if not doc['cases']:
    raise ValueError(f'{path}: the record holds no runs')
  for case, summary in doc['cases'].items():
    if case not in experiment.CASES:
      raise ValueError(f'{path}: unknown case {case!r}: wall records hold cases '
                       f'{list(experiment.CASES)}')
    detail = summary.get('runs_detail') if isinstance(summary, dict) else None
    if not isinstance(detail, list):
      raise ValueError(f'{path}: case {case} has no "runs_detail" list of runs')
    if not detail:
      raise ValueError(f'{path}: case {case} holds no runs')
    for k, run in enumerate(detail):
      if not isinstance(run, dict):
        raise ValueError(f'{path}: case {case} run {k} is not a run (got {run!r:.40})')
      seed, steps_ = run.get('seed'), run.get('steps')
      if isinstance(seed, bool) or not isinstance(seed, int):
        raise ValueError(f'{path}: case {case} run {k} has no whole-number "seed"')
      if steps_ is not None and (isinstance(steps_, bool) or not isinstance(steps_, int)):
        raise ValueError(f'{path}: case {case} seed {seed}: "steps" must be a whole '
                         f'number or null, got {steps_!r}')
      straight = run.get('straightness')
      if straight is not None and (isinstance(straight, bool)
                                   or not isinstance(straight, (int, float))):
        raise ValueError(f'{path}: case {case} seed {seed}: "straightness" must be a '
                         f'number or null, got {straight!r}')


def notes(doc, path):
  """Lines saying what of `doc` is not pooled: the runs an interrupted record is
  missing, and its failed runs."""
  out = []
  incomplete = doc.get('incomplete')
  if incomplete is not None:
    done = incomplete.get('runs_finished') if isinstance(incomplete, dict) else None
    planned = incomplete.get('runs_planned') if isinstance(incomplete, dict) else None
    out.append(f'{path}: incomplete (interrupted: {done} of {planned} runs finished); its '
               'finished runs are pooled')
  errors = doc.get('errors')
  if errors:
    out.append(f'{path}: {len(errors)} failed run(s) not pooled (its "errors")')
  return out


#: Settings entries that say which runs a record holds, not how they were run.
WHICH_RUNS = ('cases',)


def configuration(doc):
  """The record's settings without the entries that say which runs it holds."""
  return {k: v for k, v in doc.get('settings', {}).items() if k not in WHICH_RUNS}


def pool(docs, paths):
  """{case: list of run details} over `docs`; ValueError on mixed settings or a seed twice."""
  runs = {}
  for doc, path in zip(docs, paths):
    check(doc, path)
    if configuration(doc) != configuration(docs[0]):
      raise ValueError(f'{path}: its settings differ from {paths[0]}\'s; pool runs of one '
                       f'configuration only')
    for case, summary in doc['cases'].items():
      detail = summary['runs_detail']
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
  for doc, path in zip(docs, args.records):
    for line in notes(doc, path):
      print(f'note: {line}', file=sys.stderr)
  total = sum(len(v) for v in runs.values())
  print(f'pooled {total} runs of cases {", ".join(c for c in experiment.CASES if c in runs)}'
        f' from {len(docs)} record(s): ' + ', '.join(
            f'{path} ({sum(len(e["runs_detail"]) for e in doc["cases"].values())} runs)'
            for doc, path in zip(docs, args.records)))
  print('\n'.join(lines(runs)))
  mixed = platforms(docs, args.records)
  if mixed:
    print('pooled over more than one platform (samples of one model, not the same runs):')
    print('\n'.join(mixed))
  return 0


if __name__ == '__main__':
  sys.exit(main())
