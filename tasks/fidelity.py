"""Physics-fidelity studies of the wall experiment: a TOML grid or sample, run and reported.

    python -m tasks.fidelity tasks/studies/friction.toml            # local processes
    python -m tasks.fidelity STUDY.toml --scheduler tcp://HOST:8786  # a Dask cluster

The study file names the cases, the seeds, fixed [settings] and a [grid] (or [sample])
of parameters; see vimaxson_mj/study/. Every run is appended to OUTPUT/results.csv as
soon as it finishes, so a study that is interrupted resumes where it stopped when started
again; OUTPUT/.lock keeps a second process from running the study into the same
folder meanwhile. Ctrl-C or SIGTERM keeps every finished row (exit status 130 or 143; a
second signal is ignored while the table is read back). At the end the table is also written as Parquet (with pyarrow), each swept
parameter's metrics are plotted with 95% intervals per case, and OUTPUT/report.md
summarises the study.
"""

import argparse
import json
import os
import signal
import sys
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

from vimaxson_mj.infra import command
from vimaxson_mj.infra import executor
from vimaxson_mj.infra import interrupts
from vimaxson_mj.infra import outputs
from vimaxson_mj import study as study_lib

#: Parquet, plots and report.md of a study (vimaxson_mj/study/report.py).
finish = study_lib.finish
#: The file in a study folder that says what made its files (`write_provenance`).
PROVENANCE = 'provenance.json'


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
  executor.add_timeout_flag(p)
  executor.add_time_limit_flag(p)
  p.add_argument('--retry-failed', action='store_true',
                 help='run again the runs recorded with an error (the default)')
  p.add_argument('--keep-failed', action='store_true',
                 help='do not run again the runs recorded with an error')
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
    try:
      executor.check_scheduler(args.scheduler)
    except ValueError as e:
      parser.error(str(e))
  if args.retry_failed and args.keep_failed:
    parser.error('--retry-failed and --keep-failed contradict each other')
  try:
    outputs.check_folder(args.loaded.output, 'output folder')
    study_lib.check_columns(args.loaded.output)
  except ValueError as e:
    parser.error(str(e))
  return args


# ---- progress -----------------------------------------------------------------------

def counter(progress, skipped=0):
  """An on_row hook: counts each finished run, and the failed ones, on `progress`."""
  resumed = f', {skipped} from before' if skipped else ''
  failed = 0

  def add(row):
    nonlocal failed
    failed += bool(row['error'])
    progress.set_postfix_str(f'{failed} failed{resumed}', refresh=False)
    progress.update()
  progress.set_postfix_str(f'0 failed{resumed}')
  return add


def write_provenance(study, added):
  """Appends this command's stamp (`command.started`, and how many rows it added) to the
  study folder's provenance.json, which names what made the folder's files: each start of
  the study, resumed or not, is one entry."""
  path = os.path.join(study.output, PROVENANCE)
  entries = []
  if os.path.exists(path):
    try:
      with open(path) as f:
        entries = json.load(f).get('made_by', [])
    except (OSError, ValueError, AttributeError):
      entries = []
  entries.append(dict(command.started(), rows_added=added,
                      code_version=study_lib.code_version()))
  files = sorted(n for n in os.listdir(study.output)
                 if n != PROVENANCE and not n.startswith('.'))
  outputs.write_text(path, json.dumps({'study': study.name, 'made_by': entries,
                                       'outputs': files}, indent=1) + '\n')


def main(argv=None):
  """Runs the study (what is not done yet) and writes its table, plots and report
  (`command.ending`: SIGINT and SIGTERM keep every finished row, output failures)."""
  with command.ending('python -m tasks.fidelity', argv):
    args = parse_args(argv)
    outputs.make_folder(args.loaded.output)
    try:
      with study_lib.locked(args.loaded.output):
        return _main(args)
    except study_lib.Locked as e:
      sys.exit(f'error: {e}')


def _main(args):
  """main() holding the study folder's lock."""
  study = args.loaded
  start = time.time()
  table = study_lib.Table(study.output)
  if not args.keep_failed:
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
  progress = executor.progress(len(study.jobs), args.quiet, initial=skipped)
  del table
  csv_path = os.path.join(study.output, study_lib.RESULTS_CSV)
  try:
    _, rows = study_lib.run(study, workers=args.workers, scheduler=args.scheduler,
                            on_row=counter(progress, skipped),
                            scheduler_timeout=args.scheduler_timeout,
                            time_limit=args.time_limit)
  except (KeyboardInterrupt, executor.SchedulerError) as e:
    with command.saving():
      progress.close()
      done = len(ids & study_lib.Table(study.output).done_ids)
      write_provenance(study, done - skipped)
      kept = (f'{done} of {len(study.jobs)} runs done, kept in {csv_path}; start the '
              'study again to resume')
      if isinstance(e, KeyboardInterrupt):
        name = 'terminated' if interrupts.received() == signal.SIGTERM else 'interrupted'
        sys.stderr.write(f'{name}: {kept}\n')
        sys.exit(interrupts.status())
      sys.exit(f'error: {e} ({kept})')
  progress.close()
  if not args.no_report:
    text = finish(study, rows, time.time() - start)
    print(text)
  write_provenance(study, len(ids & {r['run_id'] for r in rows}) - skipped)
  failed = sum(bool(r['error']) for r in rows)
  print(f'{len(rows)} rows in {csv_path}; {failed} failed'
        f'{" (a rerun runs them again)" if failed else ""}; {time.time() - start:.1f} s')
  return rows


if __name__ == '__main__':
  sys.exit(1 if any(r['error'] for r in main()) else 0)
