"""Survival experiments: vicarious learning in the forage arena, building while surviving.

    python -m tasks.survival --experiment vicarious --runs 10      # naive vs watched
    python -m tasks.survival --experiment build --runs 10          # cases A, B, C, drives on
    python -m tasks.survival --experiment interrupted --runs 20    # a hungry learner

*vicarious* (`vimaxson_mj.experiments.survival.vicarious`): a learner that watched a demonstrator
eat and be hurt, against a naive one, alone in a fresh forage arena: steps until its
first meal, pain taken, sharp contacts. *build* (`vimaxson_mj.experiments.survival.building`): cases A, B
and C of section 5 in the survival wall (food and water in the arena, the drives on):
time to build, meals, steps with a drive above 0.8, starvations. *interrupted*
(`vimaxson_mj.experiments.survival.interrupted`): a learner that gets hungry while it watches the
teacher's pass, leaves to eat and decides by itself when it has seen enough: Figure 7
networks, passes watched, out-of-order observation (a learner that knows where food is,
``forager``, and one with only the innate search, ``searcher``). Runs go to worker
processes; the rendered run (the first seed of condition ``vicarious`` or ``forager``,
or of case B) runs here into the video. Ctrl-C (or SIGTERM) stops at once and writes the
runs finished so far to --json, marked incomplete (exit status 130, 143 for SIGTERM). A
run that fails is an error row (``errors``) and the others go on; the exit status is
then 1.
"""

import argparse
import math
import os
import sys
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

from vimaxson_mj.infra import command
from vimaxson_mj.infra import interrupts
from vimaxson_mj.world import drives
from vimaxson_mj.infra import executor
from vimaxson_mj.experiments import presets
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.experiments.survival import interrupted as interrupted_experiment
from vimaxson_mj.infra import outputs
from vimaxson_mj.experiments.survival import building as survival
from vimaxson_mj.experiments.survival import vicarious as vicarious_experiment
from vimaxson_mj.reporting import tables
from tasks import wall as wall_cli

EXPERIMENTS = ('vicarious', 'build', 'interrupted')
#: The condition or case whose first seed --render shows.
RENDERED = {'vicarious': 'vicarious', 'build': 'B', 'interrupted': 'forager'}
#: The flags that set one field of an experiment's settings (--set FIELD=VALUE too): a
#: field the experiment does not have is refused, naming it.
SHORTHANDS = ('max_steps', 'watch_steps', 'trial_steps', 'learner_hunger')


def _rate(name):
  """An argparse type for a drive rate: a finite number in [0, 1]."""
  def parse(text):
    try:
      value = float(text)
    except ValueError:
      raise argparse.ArgumentTypeError(f'{name} must be a number, got {text!r}') from None
    if not math.isfinite(value) or not 0 <= value <= 1:
      raise argparse.ArgumentTypeError(f'{name} must be a finite number in [0, 1], got '
                                       f'{text}')
    return value
  return parse


def build_parser():
  """The command line of the survival experiments."""
  positive = wall_cli._positive   # pylint: disable=protected-access
  p = argparse.ArgumentParser(prog='python -m tasks.survival',
                              description=__doc__.split('\n\n')[0],
                              formatter_class=argparse.RawDescriptionHelpFormatter)
  p.add_argument('--experiment', required=True, choices=EXPERIMENTS)
  p.add_argument('--seed', type=positive('--seed', 0), default=0, help='first seed')
  p.add_argument('--runs', type=positive('--runs', maximum=wall_cli.MAX_RUNS), default=10,
                 help='runs per condition or case (default %(default)s)')
  p.add_argument('--max-steps', type=positive('--max-steps'), default=None,
                 help='build, interrupted: control steps before a run is cut short '
                      f'(--set max_steps; default {experiment.Settings.max_steps}, '
                      f'interrupted {interrupted_experiment.WALL.max_steps})')
  p.add_argument('--watch-steps', type=positive('--watch-steps'), default=None,
                 help='vicarious: control steps the learner watches (--set watch_steps; '
                      f'default {vicarious_experiment.Settings.watch_steps})')
  p.add_argument('--trial-steps', type=positive('--trial-steps'), default=None,
                 help='vicarious: control steps of the trial (--set trial_steps; default '
                      f'{vicarious_experiment.Settings.trial_steps})')
  p.add_argument('--learner-hunger', type=_rate('--learner-hunger'), default=None,
                 help="interrupted: the learner's hunger at the start (--set "
                      f'learner_hunger; default {interrupted_experiment.Settings.learner_hunger})')
  p.add_argument('--hunger-rate', type=_rate('--hunger-rate'),
                 default=drives.DriveParams.hunger_rate,
                 help='hunger rise per control step (default %(default)s)')
  p.add_argument('--thirst-rate', type=_rate('--thirst-rate'),
                 default=drives.DriveParams.thirst_rate,
                 help='thirst rise per control step (default %(default)s)')
  wall_cli.add_settings_flags(p, what="the experiment's model (its own defaults: "
                                      'docs/presets.md)')
  p.add_argument('--render', metavar='PATH.mp4',
                 help='video of the first run (top-down, with overlay)')
  p.add_argument('--frame-every', type=positive('--frame-every'), default=20,
                 help='take a video frame every K control steps (default 20)')
  p.add_argument('--json', metavar='PATH',
                 help="write the results as JSON ('-': to standard output)")
  p.add_argument('--workers', type=positive('--workers'), default=os.cpu_count() or 1,
                 help='worker processes (default: the cores)')
  p.add_argument('--quiet', action='store_true', help='no progress bar')
  executor.add_time_limit_flag(p)
  return p


def experiment_base(name, hunger_rate, thirst_rate):
  """The settings of experiment `name` before any preset: its own defaults, with the
  drive rates."""
  rates = dict(hunger_rate=hunger_rate, thirst_rate=thirst_rate)
  if name == 'vicarious':
    return vicarious_experiment.Settings(
        watch_drives=drives.DriveParams(initial=vicarious_experiment.WATCH_DRIVES.initial,
                                        **rates),
        trial_drives=drives.DriveParams(**rates))
  if name == 'interrupted':
    return interrupted_experiment.Settings(**rates)
  return survival.build_settings(drives.DriveParams(**rates))


def parse_args(argv=None):
  """Parses and checks every flag before any simulation starts."""
  parser = build_parser()
  args = wall_cli.parse_with_retired(parser, argv)
  try:
    outputs.check_video_and_json(args.render, args.json)
    base = experiment_base(args.experiment, args.hunger_rate, args.thirst_rate)
  except ValueError as e:
    parser.error(str(e))
  known = presets.fields(base)
  for name in SHORTHANDS:
    if getattr(args, name) is not None and name not in known:
      parser.error(f'--{name.replace("_", "-")} is not an option of the {args.experiment} '
                   'experiment')
  shorthands = [f'{name}={getattr(args, name)}' for name in SHORTHANDS
                if getattr(args, name) is not None]
  args.settings = wall_cli.settings_of(parser, args, base, shorthands)
  args.groups = list({'vicarious': vicarious_experiment.CONDITIONS,
                      'interrupted': interrupted_experiment.CONDITIONS}.get(
                          args.experiment, experiment.CASES))
  args.seeds = list(range(args.seed, args.seed + args.runs))
  return args


# ---- running ------------------------------------------------------------------------

def run_job(job, on_step=None):
  """One (experiment, condition or case, seed, settings) run; its result dict."""
  name, group, seed, settings = job
  if name == 'vicarious':
    return vicarious_experiment.Run(group, seed, settings).run(on_step)
  if name == 'interrupted':
    return interrupted_experiment.Run(group, seed, settings).run(on_step)
  result, record = survival.run_build(group, seed, settings, on_step)
  return dict(result, **record)


def _render(args, job):
  """`job` here, into the video at --render (written only once complete)."""
  from vimaxson_mj.reporting import video
  lines = {'vicarious': video.vicarious_lines,
           'interrupted': video.interrupted_lines}.get(args.experiment)
  recorder = video.Recorder(args.render, args.frame_every, lines)
  watched = [None]

  def on_step(run):
    if run.env is not watched[0]:          # the vicarious run changes episode once
      watched[0] = run.env
      recorder.watch(run)
    recorder(run)
  try:
    result = run_job(job, on_step)
  except BaseException:
    recorder.close(keep=False)
    raise
  recorder.close()
  return result


def _render_all(args, rendered, record):
  """The `rendered` jobs here, into the video; a run that fails is an error row."""
  for job in rendered:
    try:
      result = _render(args, job)
    except Exception as e:  # noqa: BLE001 - a failed run is an error row
      if isinstance(e, outputs.OutputError):
        raise
      result = executor.Failure(f'{type(e).__name__}: {e}')
    record(job, result)


def run_all(args, progress):
  """Every run: ({group: [result or None per seed]}, interrupted)."""
  results = {g: [None] * len(args.seeds) for g in args.groups}
  jobs = [(args.experiment, g, s, args.settings) for g in args.groups for s in args.seeds]
  shown = RENDERED[args.experiment]
  rendered = [j for j in jobs if j[1] == shown and j[2] == args.seeds[0]] if args.render \
      else []
  remote = [j for j in jobs if j not in rendered]

  args.failures = []

  def record(job, result):
    if isinstance(result, executor.Failure):
      args.failures.append([job[1], job[2], result])
    else:
      results[job[1]][args.seeds.index(job[2])] = result
    progress.update()
  try:
    with executor.mapped(run_job, remote, min(args.workers, len(remote)),
                         on_error=executor.failure, time_limit=args.time_limit) as finished:
      if rendered:
        wall_cli.render_video(args, rendered, record, _render_all)
      for job, result in finished:
        record(job, result)
  except KeyboardInterrupt:
    return results, True
  return results, False


# ---- the table ----------------------------------------------------------------------

def summarize(args, results):
  """The JSON document of `results` (`tables.survival_summary`)."""
  return tables.survival_summary(args.experiment, args.seeds, args.settings, args.preset,
                                 results)


def main(argv=None):
  """Runs the experiment and writes what the flags ask for (`command.ending`: signals,
  output failures)."""
  with command.ending('python -m tasks.survival', argv):
    return _main(argv)


def _main(argv):
  """main() within `command.ending`."""
  args = parse_args(argv)
  say = sys.stderr if args.json == outputs.STDOUT else sys.stdout
  start = time.time()
  progress = executor.progress(len(args.groups) * len(args.seeds), args.quiet)
  results, stopped = run_all(args, progress)
  with command.saving():
    progress.close()
    doc = summarize(args, results)
    if args.failures:
      doc['errors'] = wall_cli.error_rows(args.failures)
    doc['wall_clock_seconds'] = round(time.time() - start, 1)
    if stopped:
      done = sum(r is not None for runs in results.values() for r in runs)
      planned = len(args.groups) * len(args.seeds)
      doc['incomplete'] = {'runs_finished': done, 'runs_planned': planned}
      keep = not (not done and args.json and args.json != outputs.STDOUT
                  and os.path.exists(args.json))
      if args.json and keep:
        wall_cli.write_json(args.json, doc)
      where = ((f', kept in {args.json}' if keep else f', so {args.json} is left as it '
                'was') if args.json else ', nothing written')
      sys.stderr.write(f'{wall_cli.signal_name()}: {done} of {planned} runs finished'
                       f'{where}\n')
      sys.exit(interrupts.status())
    print(tables.survival_table(doc), file=say)
    wall_cli.report_failures(args.failures, say)
    if args.json:
      wall_cli.write_json(args.json, doc)
    wall_cli.say_done(args, start, say)
  if args.failures:
    sys.exit(f'{len(args.failures)} run(s) failed (the record lists them under "errors")')
  if getattr(args, 'video_error', None):
    sys.exit(1)
  return doc


if __name__ == '__main__':
  main()
