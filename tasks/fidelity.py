"""Physics-fidelity studies of the wall experiment: a TOML grid or sample, run and reported.

    python -m tasks.fidelity tasks/studies/friction.toml            # local processes
    python -m tasks.fidelity STUDY.toml --scheduler tcp://HOST:8786  # a Dask cluster

The study file names the cases, the seeds, fixed [settings] and a [grid] (or [sample])
of parameters; see vimaxson_mj/study.py. Every run is appended to OUTPUT/results.csv as
soon as it finishes, so a study that is interrupted resumes where it stopped when started
again. At the end the table is also written as Parquet (with pyarrow), each swept
parameter's metrics are plotted with 95% intervals per case, and OUTPUT/report.md
summarises the study.
"""

import argparse
import collections
import os
import sys
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)
import numpy as np

from vimaxson_mj import stats
from vimaxson_mj import study as study_lib

#: Metrics plotted against each swept parameter: column -> (axis label, kind).
PLOTTED = {
    'steps': ('time to build (control steps, finished runs)', 'mean'),
    'finished': ('fraction of runs that built the wall', 'fraction'),
    'wall_damage': ('discs displaced from the wall after being laid', 'mean'),
    'straightness': ('wall straightness (RMS, agent diameters)', 'mean'),
    'grip_failures': ('grip failures (weld stretched > 2 cm)', 'mean'),
    'tracking_turn_deg': ('turn tracking error (deg per step)', 'mean'),
    'tracking_forward_units': ('forward tracking error (units per step)', 'mean'),
    'physics_warnings': ('MuJoCo warnings', 'mean'),
    'figure7_first_pass': ('fraction with Figure 7 after the first pass', 'fraction'),
}


# ---- command line -------------------------------------------------------------------

def build_parser():
  """The command line of the study runner."""
  p = argparse.ArgumentParser(prog='python -m tasks.fidelity',
                              description=__doc__.split('\n\n')[0],
                              formatter_class=argparse.RawDescriptionHelpFormatter)
  p.add_argument('study', metavar='STUDY.toml', help='the study file')
  p.add_argument('--out', metavar='DIR', help="output folder (default: the study's)")
  p.add_argument('--workers', type=int, default=None,
                 help="local worker processes (default: the study's, else the cores)")
  p.add_argument('--scheduler', metavar='tcp://HOST:PORT',
                 help='run on this Dask distributed scheduler instead of local processes')
  p.add_argument('--retry-failed', action='store_true',
                 help='run again the runs recorded with an error')
  p.add_argument('--rerun-stale', action='store_true',
                 help='run again the runs whose rows other simulation code made')
  p.add_argument('--prune', action='store_true',
                 help='drop rows of runs that are no longer in the study (changed grid)')
  p.add_argument('--no-report', action='store_true', help='no plots and no report.md')
  p.add_argument('--quiet', action='store_true', help='no progress bar')
  return p


def parse_args(argv=None):
  """Parses the flags and loads the study (every grid point checked) before any run."""
  parser = build_parser()
  args = parser.parse_args(argv)
  if not os.path.isfile(args.study):
    parser.error(f'study file {args.study!r} does not exist')
  try:
    args.loaded = study_lib.load(args.study)
  except ValueError as e:
    parser.error(str(e))
  if args.out:
    args.loaded.output = args.out
  if args.workers is None:
    args.workers = args.loaded.workers or os.cpu_count() or 1
  if args.workers < 1:
    parser.error(f'--workers must be >= 1, got {args.workers}')
  if args.scheduler:
    if not args.scheduler.startswith(('tcp://', 'tls://', 'inproc://', 'ws://')):
      parser.error(f'--scheduler must be an address like tcp://HOST:PORT, '
                   f'got {args.scheduler!r}')
    try:
      import dask.distributed  # noqa: F401
    except ImportError:
      parser.error("--scheduler needs Dask: pip install 'vimaxson-mj[study]'")
  out = args.loaded.output
  if os.path.exists(out) and not os.path.isdir(out):
    parser.error(f'output {out!r} exists and is not a directory')
  try:
    os.makedirs(out, exist_ok=True)
  except OSError as e:
    parser.error(f'cannot create output folder {out!r}: {e.strerror}')
  return args


# ---- progress -----------------------------------------------------------------------

class Progress:
  """A one-line text progress bar on stderr: runs done, failed and remaining."""

  def __init__(self, total, skipped=0, quiet=False):
    self.total, self.quiet = total, quiet
    self.skipped = skipped
    self.done = self.failed = 0
    self._start = time.time()
    self._last = 0.0

  def add(self, row):
    """Counts one finished run."""
    self.done += 1
    self.failed += bool(row['error'])
    self.update(force=True)

  def update(self, force=False):
    """Redraws the bar (at most ten times a second unless `force`)."""
    now = time.time()
    if self.quiet or (not force and now - self._last < 0.1):
      return
    self._last = now
    width = 30
    finished = self.skipped + self.done
    filled = int(width * finished / max(self.total, 1))
    resumed = f' ({self.skipped} from before)' if self.skipped else ''
    sys.stderr.write(f'\rruns [{"#" * filled}{"." * (width - filled)}] {finished}/'
                     f'{self.total} done{resumed}, {self.failed} failed, '
                     f'{self.total - finished} remaining {now - self._start:5.0f}s')
    sys.stderr.flush()

  def close(self):
    """Ends the bar's line."""
    if not self.quiet:
      self.update(force=True)
      sys.stderr.write('\n')


# ---- report -------------------------------------------------------------------------

def _fmt(x, digits=1):
  """A number for a table, '-' for NaN or None."""
  if x is None or (isinstance(x, float) and np.isnan(x)):
    return '-'
  return f'{x:.{digits}f}'


def _ci(values, digits=1):
  """'mean [low, high]' of the values that are not None."""
  mean, lo, hi = stats.mean_ci(values)
  if np.isnan(lo):
    return _fmt(mean, digits)
  return f'{_fmt(mean, digits)} [{_fmt(lo, digits)}, {_fmt(hi, digits)}]'


def _order(value):
  """A sort key putting numbers in numeric order, then None, then strings."""
  if isinstance(value, (int, float)) and not isinstance(value, bool):
    return (0, float(value), '')
  return (1 if value is None else 2, 0.0, str(value))


def _point_key(row, swept):
  """The values of the swept parameters in `row`."""
  return tuple(row[n] for n in swept)


def _point_text(key, swept):
  """'name=value, ...' of a point ('all' when nothing is swept)."""
  return ', '.join(f'{n}={v}' for n, v in zip(swept, key)) or 'all runs'


def _ok(rows):
  """The rows of runs that did not crash."""
  return [r for r in rows if not r['error']]


def summary_table(study, rows):
  """Per point and case: runs, time to build and the other metrics, as markdown."""
  swept = study.swept
  groups = collections.defaultdict(list)
  for r in rows:
    groups[(_point_key(r, swept), r['case'])].append(r)
  head = [(n) for n in swept] + [
      'case', 'runs', 'finished', 'failed', 'time to build [95% CI]', 'wall damage',
      'straightness', 'grip failures', 'turn err (deg)', 'fwd err (units)',
      'warnings', 'Fig. 7 first pass']
  lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
  order = sorted(groups, key=lambda k: (tuple(_order(v) for v in k[0]), k[1]))
  for key, case in order:
    g = groups[(key, case)]
    ok = _ok(g)
    fig7 = [r['figure7_first_pass'] for r in ok if r['figure7_first_pass'] is not None]
    cells = [str(v) for v in key] + [
        case, str(len(g)), str(sum(bool(r['finished']) for r in g)),
        str(len(g) - len(ok)), _ci([r['steps'] for r in ok], 0),
        _ci([r['wall_damage'] for r in ok], 2), _ci([r['straightness'] for r in ok], 2),
        _ci([r['grip_failures'] for r in ok], 2),
        _ci([r['tracking_turn_deg'] for r in ok], 2),
        _ci([r['tracking_forward_units'] for r in ok], 2),
        str(sum(r['physics_warnings'] or 0 for r in ok)),
        f'{sum(fig7)}/{len(fig7)}' if fig7 else '-']
    lines.append('| ' + ' | '.join(cells) + ' |')
  return '\n'.join(lines)


def _ordering(means):
  """'holds' or 'does not hold' for B < A < C on `means` {case: mean}."""
  return 'holds' if means['B'] < means['A'] < means['C'] else 'does not hold'


def ratio_lines(study, rows):
  """B/A and C/A time-to-build ratios per point, and whether B < A < C holds.

  Ratios are given over the runs that finished and, as a bound when some did not, with
  an unfinished run's time counted as the steps it ran (max_steps): a lower bound.
  """
  swept = study.swept
  by_point = collections.defaultdict(lambda: collections.defaultdict(list))
  for r in _ok(rows):
    by_point[_point_key(r, swept)][r['case']].append(r)
  lines = []
  for key in sorted(by_point, key=lambda k: tuple(_order(v) for v in k)):
    runs = by_point[key]
    if 'A' not in runs:
      continue
    fin = {c: [r['steps'] for r in v] for c, v in runs.items()}
    cens = {c: [r['steps'] if r['steps'] is not None else r['steps_run'] for r in v]
            for c, v in runs.items()}
    counts = ', '.join(f'{c} {sum(x is not None for x in v)}/{len(v)}'
                       for c, v in sorted(fin.items()))
    lines.append(f'- {_point_text(key, swept)} (finished: {counts}):')
    censored = any(None in v for v in fin.values())
    for label, data in (('finished runs', fin), ('unfinished counted as max_steps, a '
                                                 'lower bound', cens))[:1 + censored]:
      parts = []
      for case in ('B', 'C'):
        if case in data:
          ratio, lo, hi = stats.ratio_ci(data[case], data['A'])
          if np.isnan(ratio):
            parts.append(f'{case}/A: no finished runs of {case} or A')
            continue
          one = ', includes 1' if lo <= 1 <= hi else ''
          parts.append(f'{case}/A = {_fmt(ratio, 2)} (95% CI {_fmt(lo, 2)}-{_fmt(hi, 2)}'
                       f'{one})')
      if all(c in data for c in 'ABC'):
        n_fin = {c: sum(x is not None for x in v) for c, v in data.items()}
        if min(n_fin.values()) < 2:
          parts.append('B < A < C undetermined (a case has < 2 finished runs)')
        else:
          means = {c: stats.mean_ci(v)[0] for c, v in data.items()}
          parts.append(f'B < A < C {_ordering(means)}')
      lines.append(f'  - {label}: ' + '; '.join(parts))
  return lines


def _group_values(rows, name, metric, kind):
  """{(case, value): [metric values]} of the runs that did not crash."""
  groups = collections.defaultdict(list)
  for r in _ok(rows):
    v = r[metric]
    if kind == 'fraction' and v is not None:
      v = float(bool(v))
    groups[(r['case'], r[name])].append(v)
  return groups


def plot(study, rows, folder):
  """One PNG per swept parameter and metric: means with 95% CIs per case; the paths."""
  from vimaxson_mj import plots
  paths = []
  for name in study.swept:
    for metric, (label, kind) in PLOTTED.items():
      groups = _group_values(rows, name, metric, kind)
      keys = sorted(groups, key=lambda k: (k[0], _order(k[1])))
      labels, values, errors = [], [], []
      for case, value in keys:
        mean, lo, hi = stats.mean_ci(groups[(case, value)])
        if np.isnan(mean):
          continue
        labels.append(f'{case} {value}')
        values.append(mean)
        errors.append(0.0 if np.isnan(hi) else (hi - lo) / 2)
      if not labels:
        continue
      path = os.path.join(folder, f'{name}-{metric}.png')
      plots.bar_chart(path, labels, values, errors=errors,
                      title=f'{label} vs {name} (case value; 95% CI)', ylabel=label,
                      width=max(640, 70 * len(labels)), height=420)
      paths.append(path)
  return paths


def report(study, rows, plots, elapsed=None):
  """The one-page markdown report of the study."""
  failed = [r for r in rows if r['error']]
  lines = [f'# Study: {study.name}', '']
  if study.description:
    lines += [study.description.strip(), '']
  swept = ', '.join(study.swept) or 'nothing'
  lines += [f'{len(rows)}/{len(study.jobs)} runs ({len(failed)} crashed); cases '
            f'{", ".join(study.cases)}; seeds {study.seeds[0]}..{study.seeds[-1]} '
            f'({len(study.seeds)}); {len(study.points)} parameter point(s), swept: {swept}.',
            '']
  fixed = {n: v for n, v in study.points[0].items() if n not in study.swept}
  lines += ['Fixed parameters: ' + ', '.join(f'{n}={v}' for n, v in fixed.items()), '']
  lines += ['Time to build: mean over runs that finished, with a 95% Student t interval; '
            'other metrics: mean [95% CI] over runs that did not crash.', '',
            summary_table(study, rows), '']
  ratios = ratio_lines(study, rows)
  if ratios:
    lines += ['## Ratios of mean time to build (percentile bootstrap 95% CI)', ''] + ratios
    lines.append('')
  if failed:
    lines += ['## Crashed runs', '']
    lines += [f'- case {r["case"]} seed {r["seed"]} ({r["run_id"]}): {r["error"]}'
              for r in failed[:20]]
    lines.append('')
  if plots:
    lines += ['## Plots', '']
    lines += [f'- [{os.path.basename(p)}]({os.path.basename(p)})' for p in plots]
    lines.append('')
  versions = sorted({r['code_version'] for r in rows})
  lines.append(f'Simulation code version(s) of the rows: {", ".join(versions)}' +
               (' - MIXED: rerun with --rerun-stale' if len(versions) > 1 else '') + '.')
  compute = sum(r['wall_clock_s'] or 0 for r in rows)
  lines.append(f'Compute: {compute:.0f} s of runs in all (sum of wall_clock_s).')
  return '\n'.join(lines) + '\n'


def finish(study, rows, elapsed=None, plots=True):
  """Parquet, plots and report.md into the study's folder; returns the report text."""
  study_lib.write_parquet(rows, os.path.join(study.output, 'results.parquet'))
  paths = plot(study, rows, study.output) if plots else []
  text = report(study, rows, paths, elapsed)
  with open(os.path.join(study.output, 'report.md'), 'w') as f:
    f.write(text)
  return text


def main(argv=None):
  """Runs the study (what is not done yet) and writes its table, plots and report."""
  args = parse_args(argv)
  study = args.loaded
  start = time.time()
  table = study_lib.Table(study.output)
  if args.retry_failed:
    table.drop_failed()
  if args.prune:
    table.keep_only({j.run_id for j in study.jobs})
  if args.rerun_stale:
    table.drop_stale(study_lib.code_version())
  ids = {j.run_id for j in study.jobs}
  stale = sum(r['code_version'] != study_lib.code_version() for r in table.rows
              if r['run_id'] in ids)
  if stale and not args.quiet:
    sys.stderr.write(f'warning: {stale} row(s) were made by other simulation code '
                     f'(--rerun-stale runs them again)\n')
  skipped = len(ids & table.done_ids)
  where = args.scheduler or f'{args.workers} local worker(s)'
  if not args.quiet:
    sys.stderr.write(f'{study.name}: {len(study.jobs)} runs, {skipped} already done, '
                     f'on {where}\n')
  progress = Progress(len(study.jobs), skipped, args.quiet)
  progress.update(force=True)
  del table
  try:
    _, rows = study_lib.run(study, workers=args.workers, scheduler=args.scheduler,
                            on_row=progress.add)
  except (OSError, TimeoutError) as e:
    if not args.scheduler:
      raise
    progress.close()
    sys.exit(f'cannot reach the Dask scheduler {args.scheduler}: {e} (finished runs are '
             f'kept; start the study again to resume)')
  progress.close()
  if not args.no_report:
    text = finish(study, rows, time.time() - start)
    print(text)
  print(f'{len(rows)} rows in {os.path.join(study.output, study_lib.RESULTS_CSV)}; '
        f'{sum(bool(r["error"]) for r in rows)} failed; {time.time() - start:.1f} s')
  return rows


if __name__ == '__main__':
  main()
