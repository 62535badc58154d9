"""The wall-building experiment of section 5, end to end.

    python -m tasks.wall --render out.mp4                 # case B, seed 0, as a video
    python -m tasks.wall --case all --runs 10 --out results/   # the paper's table, figures

A run is one episode of a case (A: teacher alone; B: learner observes one pass, then
teacher and learner build; C: learner observes one pass, then builds alone); its time to
build is the control steps from the episode's start until the wall is complete. Runs of
several seeds go to worker processes; the rendered runs (the first seed of each case)
run in this process and are written to one video.
"""

import argparse
import json
import os
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

from vimaxson_mj import executor
from vimaxson_mj import experiment
from vimaxson_mj import wall_report


# ---- command line -------------------------------------------------------------------

def _positive(name, minimum=1):
  """An argparse type for integers >= `minimum`."""
  def parse(text):
    try:
      value = int(text)
    except ValueError:
      raise argparse.ArgumentTypeError(f'{name} must be an integer, got {text!r}') from None
    if value < minimum:
      raise argparse.ArgumentTypeError(f'{name} must be >= {minimum}, got {value}')
    return value
  return parse


def build_parser():
  """The command line of the experiment."""
  p = argparse.ArgumentParser(prog='python -m tasks.wall', description=__doc__.split('\n\n')[0],
                              formatter_class=argparse.RawDescriptionHelpFormatter)
  p.add_argument('--case', default='B', type=str.upper, choices=('A', 'B', 'C', 'ALL'),
                 help='A: teacher alone; B: teacher and learner; C: learner alone after '
                      'observing; all: A, B and C (default: B)')
  p.add_argument('--seed', type=_positive('--seed', 0), default=0, help='first seed')
  p.add_argument('--runs', type=_positive('--runs'), default=1,
                 help='runs per case, seeds seed..seed+runs-1 (default 1)')
  p.add_argument('--max-steps', type=_positive('--max-steps'),
                 default=experiment.Settings.max_steps,
                 help='control steps before a run is cut short (default %(default)s)')
  p.add_argument('--wall-length', type=_positive('--wall-length'), default=None,
                 help='stop when the wall holds this many discs (short runs; default: '
                      'when the wall is complete, joining the two ends)')
  p.add_argument('--exploration', default=experiment.Settings.exploration,
                 choices=('turns', 'all', 'none'),
                 help="exploration noise on the turns only, on all three motion outputs, "
                      "or none (default %(default)s)")
  p.add_argument('--teacher-forward', action='store_true',
                 help='give the teacher Move_Forward approach weights')
  p.add_argument('--repeat-demonstration', action='store_true',
                 help="the experimenter's oracle: show the teacher's pass again when the "
                      'learner did not see it whole (off by default)')
  p.add_argument('--arena', default=experiment.Settings.arena,
                 choices=tuple(experiment.ARENAS), help='the arena (default %(default)s)')
  p.add_argument('--scenario', default='default', choices=experiment.SCENARIOS,
                 help="'stray-green' puts a green disc on the way to brown (section 6.1)")
  p.add_argument('--render', metavar='PATH.mp4',
                 help='video of the first seed of each case (top-down, with overlay)')
  p.add_argument('--frame-every', type=_positive('--frame-every'), default=20,
                 help='take a video frame every K control steps (default 20)')
  p.add_argument('--json', metavar='PATH', help='write the results as JSON')
  p.add_argument('--out', metavar='DIR',
                 help="write the table, Figure 7, 8, 9 and 10 images and CSV into DIR")
  p.add_argument('--workers', type=_positive('--workers'), default=os.cpu_count() or 1,
                 help='worker processes for independent runs (default: the cores)')
  p.add_argument('--scheduler', metavar='tcp://HOST:PORT',
                 help='run on this Dask distributed scheduler instead of local processes '
                      '(a rendered run stays here)')
  p.add_argument('--quiet', action='store_true', help='no progress bar')
  return p


def _check_file(parser, path, flag, suffix=None):
  """parser.error unless `path` can be written (and ends with `suffix`)."""
  from vimaxson_mj import render
  if suffix and not path.lower().endswith(suffix):
    parser.error(f'{flag} must end in {suffix}, got {path!r}')
  try:
    render.check_writable(path, what=flag)
  except ValueError as e:
    parser.error(str(e))


def parse_args(argv=None):
  """Parses and checks every flag before any simulation starts."""
  parser = build_parser()
  args = parser.parse_args(argv)
  if args.render:
    _check_file(parser, args.render, '--render', '.mp4')
  if args.out:
    if os.path.exists(args.out) and not os.path.isdir(args.out):
      parser.error(f'--out {args.out!r} exists and is not a directory')
    try:
      os.makedirs(args.out, exist_ok=True)
    except OSError as e:
      parser.error(f'--out: cannot create {args.out!r}: {e.strerror}')
  if args.json:
    _check_file(parser, args.json, '--json')
  if args.scheduler:
    try:
      executor.check_scheduler(args.scheduler)
    except ValueError as e:
      parser.error(str(e))
  args.cases = list(experiment.CASES) if args.case == 'ALL' else [args.case]
  args.seeds = list(range(args.seed, args.seed + args.runs))
  try:
    args.settings = experiment.Settings(
        wall_length=args.wall_length, max_steps=args.max_steps, scenario=args.scenario,
        exploration=args.exploration, teacher_forward=args.teacher_forward,
        arena=args.arena, repeat_demonstration=args.repeat_demonstration)
  except ValueError as e:
    parser.error(str(e))
  return args


# ---- running ------------------------------------------------------------------------

def run_job(job):
  """Worker: one (case, seed, settings) run; returns (its RunResult as a dict, its
  Figure 7 networks record)."""
  case, seed, settings = job
  run = experiment.Run(case, seed, settings)
  return run.run().as_dict(), run.figure7_networks.record


def run_all(args, progress):
  """Every (case, seed) run; rendered ones here, the rest in workers.

  Returns ({case: [result dict per seed]}, {(case, seed): Figure 7 networks record}).
  """
  settings = args.settings
  results = {c: [None] * len(args.seeds) for c in args.cases}
  records = {}
  rendered = [(c, args.seeds[0]) for c in args.cases] if args.render else []
  remote = [(c, s, settings) for c in args.cases for s in args.seeds
            if (c, s) not in rendered]
  unfinished = 0

  def record(case, seed, outcome):
    nonlocal unfinished
    result, records[case, seed] = outcome
    results[case][args.seeds.index(seed)] = result
    unfinished += result['steps'] is None
    if unfinished:
      progress.set_postfix_str(f'{unfinished} not finished', refresh=False)
    progress.update()

  with executor.mapped(run_job, remote, min(args.workers, len(remote)), args.scheduler,
                       key=lambda job: f'wall-{job[0]}-{job[1]}') as finished:
    if rendered:
      from vimaxson_mj import video
      recorder = video.Recorder(args.render, args.frame_every)
      try:
        for case, seed in rendered:
          run = experiment.Run(case, seed, settings)
          recorder.watch(run)
          record(case, seed, (run.run(on_step=recorder).as_dict(),
                              run.figure7_networks.record))
      finally:
        recorder.close()
    for (case, seed, _), outcome in finished:
      record(case, seed, outcome)
  return results, records


def main(argv=None):
  """Runs the experiment and writes what the flags ask for."""
  args = parse_args(argv)
  start = time.time()
  progress = executor.progress(len(args.cases) * len(args.seeds), args.quiet)
  results, records = run_all(args, progress)
  progress.close()
  doc, traces = wall_report.summarize(results, args.seeds, args.settings)
  doc['wall_clock_seconds'] = round(time.time() - start, 1)
  print(wall_report.table(doc))
  for line in wall_report.unfinished_lines(doc, args.max_steps, args.wall_length):
    print(line)
  if args.json:
    with open(args.json, 'w') as f:
      json.dump(doc, f, indent=1)
  if args.out:
    wall_report.write_figures(args.out, doc, traces, records)
    print(f'figures and table written to {args.out}/')
  if args.render:
    print(f'video written to {args.render}')
  print(f'done in {time.time() - start:.1f} s')
  return doc


if __name__ == '__main__':
  main()
