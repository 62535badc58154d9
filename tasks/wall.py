"""The wall-building experiment of section 5, end to end.

    python -m tasks.wall --render out.mp4                 # case B, seed 0, as a video
    python -m tasks.wall --case all --runs 10 --out results/   # the paper's table, figures

A run is one episode of a case (A: teacher alone; B: learner observes one pass, then
teacher and learner build; C: learner observes one pass, then builds alone); its time to
build is the control steps from the episode's start until the wall is complete. Runs of
several seeds go to worker processes; the rendered runs (the first seed of each case)
run in this process and are written to one video. Ctrl-C stops at once and writes the
runs finished so far to --json, marked incomplete (exit status 130).
"""

import argparse
import json
import os
import sys
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

from vimaxson_mj.infra import executor
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.infra import outputs
from vimaxson_mj.reporting import wall_report
from vimaxson_mj.brain import adapter as brain_adapter
from vimaxson_mj.brain.innate import untaught as brain_untaught


# ---- command line -------------------------------------------------------------------

JSON_HELP = ("write the results as JSON ('-': to standard output, the table and messages "
             'then to standard error)')


def add_learning_flags(p):
  """Adds the learning flags, --turn-saturation, --bilateral and --value-gated, to `p`
  (experiment.Settings' defaults; also the diagnostics')."""
  p.add_argument('--turn-saturation', default=experiment.Settings.turn_saturation,
                 choices=brain_adapter.SATURATIONS,
                 help='turn activations above 1: each clipped to the 4-degree cap on its '
                      'own, or both scaled by the larger (default %(default)s)')
  p.add_argument('--bilateral', action=argparse.BooleanOptionalAction,
                 default=experiment.Settings.bilateral,
                 help="the learner's Policy learns each change for the connection's "
                      "mirror image too, left and right swapped (default: on)")
  p.add_argument('--value-gated', action=argparse.BooleanOptionalAction,
                 default=experiment.Settings.value_gated,
                 help="a learner's goal steers only by the sensors it values (its Value "
                      "weights), not by the random start of the others (default: off)")


def add_vision_flags(p):
  """Adds the vision flags, --occlusion, --distance-sense and --closest, to parser `p`
  (experiment.Settings' defaults; also the diagnostics')."""
  p.add_argument('--occlusion', action=argparse.BooleanOptionalAction,
                 default=experiment.Settings.occlusion,
                 help='a nearer disc or agent hides what lies behind it from vision '
                      '(default: %(default)s)')
  p.add_argument('--distance-sense', default=experiment.Settings.distance_sense,
                 choices=layout_lib.DISTANCE_SENSES,
                 help="how vision reads distance: linear in the gap over the sensor's "
                      "range, or from the object's apparent size (default %(default)s)")
  p.add_argument('--closest', default=experiment.Settings.closest,
                 choices=layout_lib.CLOSEST,
                 help='what a colour\'s two sensor pairs read: the closest object of the '
                      'colour in each half of the field, or the one closest in the whole '
                      'field, on its side\'s pair (default %(default)s)')


def learning_and_vision(args):
  """The experiment.Settings keywords of the learning and vision flags in `args`."""
  return dict(turn_saturation=args.turn_saturation, bilateral=args.bilateral,
              value_gated=args.value_gated, occlusion=args.occlusion,
              distance_sense=args.distance_sense, closest=args.closest)


def add_untaught_flag(p):
  """Adds --untaught-conjunction (experiment.Settings.untaught_conjunction) to `p`."""
  p.add_argument('--untaught-conjunction', default=experiment.Settings.untaught_conjunction,
                 choices=brain_untaught.UNTAUGHT,
                 help='in a conjunction nothing was taught to, an agent does nothing (it '
                      'wanders) or acts on the Holding_Y state the conjunction replaced '
                      '(default %(default)s)')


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
  p.add_argument('--noise-centred', action=argparse.BooleanOptionalAction,
                 default=experiment.Settings.noise_centred,
                 help='exploration noise drawn from U(-0.5, 0.5): the same credit as U(0, '
                      '1) without pushing the body (default: on)')
  p.add_argument('--no-wall-reflex', dest='wall_reflex', action='store_false',
                 help="switch off the agents' innate turn away from a wall felt in front")
  add_learning_flags(p)
  add_vision_flags(p)
  p.add_argument('--felt-walls', default=experiment.Settings.felt_walls,
                 choices=layout_lib.FELT_WALLS,
                 help='what the body feels as a wall (the wall reflex turns from it): the '
                      'reach walls only, or also the discs it cannot push (default '
                      '%(default)s)')
  p.add_argument('--teacher-forward', action='store_true',
                 help='give the teacher Move_Forward approach weights')
  p.add_argument('--repeat-demonstration', action='store_true',
                 help="the experimenter's oracle: show the teacher's pass again when the "
                      'learner did not see it whole (off by default)')
  p.add_argument('--arena', default=experiment.Settings.arena,
                 choices=tuple(experiment.ARENAS), help='the arena (default %(default)s)')
  p.add_argument('--scenario', default='default', choices=experiment.SCENARIOS,
                 help="'stray-green' puts a green disc 0.45 m south of brown (section 6.1); "
                      "'stray-green-band' puts it on the wall's axis in the middle of the "
                      "red band, on the red carriers' way (default %(default)s)")
  p.add_argument('--conjunctive', default='none', choices=experiment.CONJUNCTIVE,
                 help='conjunctive detection (section 6.2): for no agent, the learner '
                      'only, or all agents (default %(default)s)')
  add_untaught_flag(p)
  add_run_flags(p, JSON_HELP)
  p.add_argument('--out', metavar='DIR',
                 help="write the table, Figure 7, 8, 9 and 10 images and CSV into DIR")
  p.add_argument('--scheduler', metavar='tcp://HOST:PORT',
                 help='run on this Dask distributed scheduler instead of local processes '
                      '(a rendered run stays here)')
  executor.add_timeout_flag(p)
  return p


def _check_outputs(args):
  """ValueError unless every output can be written now, each to its own file."""
  named = {}
  if args.out:
    outputs.check_folder(args.out, '--out')
    named.update({f'--out {name}': os.path.join(args.out, name)
                  for name in wall_report.FIGURE_FILES})
  outputs.check_video_and_json(args.render, args.json, named)


def add_run_flags(parser, json_help):
  """The flags a run command shares: --render, --frame-every, --json (`json_help`),
  --workers, --quiet."""
  positive = _positive
  parser.add_argument('--render', metavar='PATH.mp4',
                      help='video of the first seed of each case (top-down, with overlay)')
  parser.add_argument('--frame-every', type=positive('--frame-every'), default=20,
                      help='take a video frame every K control steps (default 20)')
  parser.add_argument('--json', metavar='PATH', help=json_help)
  parser.add_argument('--workers', type=positive('--workers'),
                      default=os.cpu_count() or 1,
                      help='worker processes for independent runs (default: the cores)')
  parser.add_argument('--quiet', action='store_true', help='no progress bar')


def parse_args(argv=None):
  """Parses and checks every flag before any simulation starts."""
  parser = build_parser()
  args = parser.parse_args(argv)
  try:
    _check_outputs(args)
  except ValueError as e:
    parser.error(str(e))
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
        exploration=args.exploration, noise_centred=args.noise_centred,
        teacher_forward=args.teacher_forward,
        wall_reflex=args.wall_reflex, felt_walls=args.felt_walls,
        **learning_and_vision(args), arena=args.arena,
        repeat_demonstration=args.repeat_demonstration, conjunctive=args.conjunctive,
        untaught_conjunction=args.untaught_conjunction)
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

  Returns ({case: [result dict per seed]}, {(case, seed): Figure 7 networks record},
  interrupted): after Ctrl-C the runs not finished are None and `interrupted` is true.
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

  try:
    with executor.mapped(run_job, remote, min(args.workers, len(remote)), args.scheduler,
                         key=lambda job: f'wall-{job[0]}-{job[1]}',
                         scheduler_timeout=args.scheduler_timeout) as finished:
      if rendered:
        render_runs(args, rendered, record)
      for (case, seed, _), outcome in finished:
        record(case, seed, outcome)
  except KeyboardInterrupt:
    return results, records, True
  return results, records, False


def render_runs(args, rendered, record):
  """The `rendered` (case, seed) runs, here, into the video (which replaces the file at
  --render only once complete); `record(case, seed, outcome)` takes each."""
  from vimaxson_mj.reporting import video
  recorder = video.Recorder(args.render, args.frame_every)
  try:
    for case, seed in rendered:
      run = experiment.Run(case, seed, args.settings)
      recorder.watch(run)
      record(case, seed, (run.run(on_step=recorder).as_dict(),
                          run.figure7_networks.record))
  except BaseException:
    recorder.close(keep=False)
    raise
  recorder.close()


def finished_only(results):
  """`results` without the runs that did not finish (cases with none left out)."""
  kept = {c: [r for r in runs if r is not None] for c, runs in results.items()}
  return {c: runs for c, runs in kept.items() if runs}


def write_json(path, doc):
  """Writes `doc` as JSON to `path` (atomically; '-': standard output)."""
  with outputs.atomic(path) as f:
    json.dump(doc, f, indent=1)
    f.write('\n')


def interrupted(args, results, start):
  """After Ctrl-C: the finished runs to --json, marked incomplete; one line on stderr."""
  planned = len(args.cases) * len(args.seeds)
  kept = finished_only(results)
  done = sum(len(runs) for runs in kept.values())
  where = 'nothing written (no --json)'
  if args.json:
    doc, _ = wall_report.summarize(kept, args.seeds, args.settings)
    doc['incomplete'] = {
        'runs_finished': done, 'runs_planned': planned,
        'missing': [[c, s] for c, runs in results.items()
                    for s, r in zip(args.seeds, runs) if r is None]}
    doc['wall_clock_seconds'] = round(time.time() - start, 1)
    write_json(args.json, doc)
    where = (f'kept in {"standard output" if args.json == outputs.STDOUT else args.json}'
             ' (marked incomplete)')
  video = '; no video written' if args.render else ''
  sys.stderr.write(f'interrupted: {done} of {planned} runs finished, {where}; '
                   f'{planned - done} dropped{video}\n')
  return 130


def say_done(args, start, say):
  """The last lines of a command: where the video went, and how long it all took."""
  if args.render:
    print(f'video written to {args.render}', file=say)
  print(f'done in {time.time() - start:.1f} s', file=say)


def main(argv=None):
  """Runs the experiment and writes what the flags ask for."""
  args = parse_args(argv)
  say = sys.stderr if args.json == outputs.STDOUT else sys.stdout
  start = time.time()
  progress = executor.progress(len(args.cases) * len(args.seeds), args.quiet)
  try:
    results, records, stopped = run_all(args, progress)
  except executor.SchedulerError as e:
    progress.close()
    sys.exit(f'error: {e}')
  progress.close()
  if stopped:
    sys.exit(interrupted(args, results, start))
  doc, traces = wall_report.summarize(results, args.seeds, args.settings)
  doc['wall_clock_seconds'] = round(time.time() - start, 1)
  print(wall_report.table(doc), file=say)
  for line in wall_report.unfinished_lines(doc, args.max_steps, args.wall_length):
    print(line, file=say)
  if args.json:
    write_json(args.json, doc)
  if args.out:
    summary = wall_report.write_figures(args.out, doc, traces, records)
    if summary:
      print(summary, file=say)
    print(f'figures and table written to {args.out}/', file=say)
  say_done(args, start, say)
  return doc


if __name__ == '__main__':
  main()
