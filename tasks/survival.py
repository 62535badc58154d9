"""Survival experiments: vicarious learning in the forage arena, building while surviving.

    python -m tasks.survival --experiment vicarious --runs 10      # naive vs watched
    python -m tasks.survival --experiment build --runs 10          # cases A, B, C, drives on
    python -m tasks.survival --experiment interrupted --runs 20    # a hungry learner

*vicarious* (`vimaxson_mj.experiments.vicarious`): a learner that watched a demonstrator
eat and be hurt, against a naive one, alone in a fresh forage arena: steps until its
first meal, pain taken, sharp contacts. *build* (`vimaxson_mj.experiments.survival`): cases A, B
and C of section 5 in the survival wall (food and water in the arena, the drives on):
time to build, meals, steps with a drive above 0.8, starvations. *interrupted*
(`vimaxson_mj.experiments.interrupted`): a learner that gets hungry while it watches the
teacher's pass, leaves to eat and decides by itself when it has seen enough: Figure 7
networks, passes watched, out-of-order observation (a learner that knows where food is,
``forager``, and one with only the innate search, ``searcher``). Runs go to worker
processes; the rendered run (the first seed of condition ``vicarious`` or ``forager``,
or of case B) runs here into the video. Ctrl-C stops at once and writes the runs
finished so far to --json, marked incomplete (exit status 130).
"""

import argparse
import json
import math
import os
import sys
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

from vimaxson_mj.world import drives
from vimaxson_mj.infra import executor
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.experiments import interrupted as interrupted_experiment
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.infra import outputs
from vimaxson_mj.reporting import stats
from vimaxson_mj.experiments import survival
from vimaxson_mj.experiments import vicarious as vicarious_experiment
from vimaxson_mj.brain import adapter as brain_adapter
from vimaxson_mj.brain.innate import exploration as brain_exploration
from vimaxson_mj.brain.networks import value as brain_value
from tasks import wall as wall_cli

EXPERIMENTS = ('vicarious', 'build', 'interrupted')
#: The condition or case whose first seed --render shows.
RENDERED = {'vicarious': 'vicarious', 'build': 'B', 'interrupted': 'forager'}
#: The table's rows per experiment: (result key, label, decimals).
VICARIOUS_ROWS = (('first_meal', 'steps to first meal', 0),
                  ('felt_to_meal', 'first meal after hunger felt', 0),
                  ('sated_food_steps', 'steps touching food, sated', 0),
                  ('meals', 'meals', 1),
                  ('pain_taken', 'pain taken (sum of rises)', 2),
                  ('sharp_steps', 'steps touching sharp', 0),
                  ('sharp_pick_ups', 'sharp pick-ups', 1))
BUILD_ROWS = (('steps', 'time to build (steps)', 0), ('meals', 'meals (all agents)', 1),
              ('high_drive_steps', 'steps with a drive > 0.8', 0),
              ('starvations', 'starvations', 2), ('interruptions', 'interruptions', 1))
INTERRUPTED_ROWS = (('observe_steps', 'steps to end observation', 0),
                    ('passes', 'passes watched', 1),
                    ('departures', 'times it left the teacher', 1),
                    ('away_steps', 'steps away from the teacher', 0),
                    ('meals', 'learner meals', 1), ('starvations', 'learner starvations', 2),
                    ('steps', 'time to build (steps)', 0))
ROWS = {'vicarious': VICARIOUS_ROWS, 'build': BUILD_ROWS, 'interrupted': INTERRUPTED_ROWS}
#: Counted rows per experiment: (result key, label), runs whose value is true.
COUNTS = {'interrupted': (('figure7', 'networks equal Figure 7'),
                          ('figure7_first_pass', 'first pass alone: Figure 7'),
                          ('out_of_order', 'saw the sequence out of order'),
                          ('observe_steps', 'ended observation itself'))}
#: The wall experiment's learning, vision and exploration, which build and interrupted
#: take (each measured against the earlier ones, docs/experiments/survival.md); vicarious its vision
#: and exploration.
WALL_LEARNING = experiment.LEARNING_FIELDS
VICARIOUS_LEARNING = tuple(experiment.PREVIOUS_VISION_AND_NOISE)
#: Per experiment, the defaults of the flags the experiments share (None: argparse's).
DEFAULTS = {
    # The build's agents cross the arena for food and water, their wall in the way: the
    # body feels the discs it cannot push as walls (measured both ways, docs/experiments/survival.md).
    'build': dict(arena=experiment.Settings.arena, max_steps=experiment.Settings.max_steps,
                  felt_walls='immovable', value_gated=experiment.Settings.value_gated,
                  **{k: getattr(experiment.Settings, k) for k in WALL_LEARNING}),
    'vicarious': dict(reinforcement=vicarious_experiment.Settings.reinforcement,
                      **{k: getattr(vicarious_experiment.Settings, k)
                         for k in VICARIOUS_LEARNING}),
    'interrupted': dict(arena=interrupted_experiment.Settings.arena,
                        max_steps=interrupted_experiment.Settings.max_steps,
                        n_red=interrupted_experiment.Settings.n_red,
                        **{k: getattr(interrupted_experiment.Settings, k)
                           for k in WALL_LEARNING}),
}
#: Flags that only some experiments take (None when not given): the others keep the
#: settings they were measured with.
SCOPED_FLAGS = {'felt_walls': ('build',), 'value_gated': ('build',),
                'reinforcement': ('vicarious',),
                'bilateral': ('build', 'interrupted'),
                'turn_saturation': ('build', 'interrupted'),
                'closest': ('vicarious', 'build', 'interrupted'),
                'exploration': ('vicarious', 'build', 'interrupted'),
                'noise_centred': ('vicarious', 'build', 'interrupted')}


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
  p.add_argument('--runs', type=positive('--runs'), default=10,
                 help='runs per condition or case (default %(default)s)')
  p.add_argument('--watch-steps', type=positive('--watch-steps'),
                 default=vicarious_experiment.Settings.watch_steps,
                 help='vicarious: control steps the learner watches (default %(default)s)')
  p.add_argument('--trial-steps', type=positive('--trial-steps'),
                 default=vicarious_experiment.Settings.trial_steps,
                 help='vicarious: control steps of the trial (default %(default)s)')
  p.add_argument('--hunger-rate', type=_rate('--hunger-rate'),
                 default=drives.DriveParams.hunger_rate,
                 help='hunger rise per control step (default %(default)s)')
  p.add_argument('--thirst-rate', type=_rate('--thirst-rate'),
                 default=drives.DriveParams.thirst_rate,
                 help='thirst rise per control step (default %(default)s)')
  p.add_argument('--max-steps', type=positive('--max-steps'), default=None,
                 help='build, interrupted: control steps before a run is cut short '
                      f'(default {DEFAULTS["build"]["max_steps"]}, interrupted '
                      f'{DEFAULTS["interrupted"]["max_steps"]})')
  p.add_argument('--arena', default=None, choices=tuple(experiment.ARENAS),
                 help=f'build, interrupted: the arena (default {DEFAULTS["build"]["arena"]}, '
                      f'interrupted {DEFAULTS["interrupted"]["arena"]})')
  p.add_argument('--n-red', type=positive('--n-red', 0), default=None,
                 help='build, interrupted: red discs (default: the wall experiment\'s, '
                      f'interrupted {DEFAULTS["interrupted"]["n_red"]})')
  p.add_argument('--felt-walls', default=None, choices=layout_lib.FELT_WALLS,
                 help='build: what the body feels as a wall, the reach walls only or also '
                      f'the discs it cannot push (default {DEFAULTS["build"]["felt_walls"]})')
  p.add_argument('--bilateral', action=argparse.BooleanOptionalAction, default=None,
                 help="build, interrupted: the learner's Policy learns each change for the "
                      'mirror image too (default: on, as in the wall experiment)')
  p.add_argument('--turn-saturation', default=None, choices=brain_adapter.SATURATIONS,
                 help='build, interrupted: turn activations above 1 clipped each or scaled '
                      f'by the larger (default {DEFAULTS["build"]["turn_saturation"]})')
  p.add_argument('--closest', default=None, choices=layout_lib.CLOSEST,
                 help="what a colour's sensor pairs read, the closest object in each half "
                      f'or in the whole field (default {DEFAULTS["build"]["closest"]})')
  p.add_argument('--exploration', default=None, choices=tuple(brain_exploration.EXPLORATION),
                 help='which motion outputs get exploration noise (default '
                      f'{DEFAULTS["build"]["exploration"]})')
  p.add_argument('--noise-centred', action=argparse.BooleanOptionalAction, default=None,
                 help='exploration noise from U(-0.5, 0.5), the same credit without pushing '
                      'the body (default: on)')
  p.add_argument('--value-gated', action='store_true', default=None,
                 help="build: the learner's goals steer only by the sensors they value, "
                      'not by the random start of the others (default: off)')
  p.add_argument('--reinforcement', default=None, choices=brain_value.REINFORCEMENT,
                 help="vicarious: which Value rows reinforce the learner's Policy, the goal "
                      "in control's or every active goal's (the Value Network's "
                      'first-order output; default '
                      f'{DEFAULTS["vicarious"]["reinforcement"]})')
  p.add_argument('--learner-hunger', type=_rate('--learner-hunger'),
                 default=interrupted_experiment.Settings.learner_hunger,
                 help='interrupted: the learner\'s hunger at the start (default %(default)s)')
  p.add_argument('--render', metavar='PATH.mp4',
                 help='video of the first run (top-down, with overlay)')
  p.add_argument('--frame-every', type=positive('--frame-every'), default=20,
                 help='take a video frame every K control steps (default 20)')
  p.add_argument('--json', metavar='PATH',
                 help="write the results as JSON ('-': to standard output)")
  p.add_argument('--workers', type=positive('--workers'), default=os.cpu_count() or 1,
                 help='worker processes (default: the cores)')
  p.add_argument('--quiet', action='store_true', help='no progress bar')
  return p


def parse_args(argv=None):
  """Parses and checks every flag before any simulation starts."""
  parser = build_parser()
  args = parser.parse_args(argv)
  try:
    if args.render and not args.render.lower().endswith('.mp4'):
      raise ValueError(f'--render must end in .mp4, got {args.render!r}')
    if args.render:
      outputs.check(args.render, '--render')
    if args.json and args.json != outputs.STDOUT:
      outputs.check(args.json, '--json')
    outputs.distinct({'--render': args.render, '--json': args.json})
    rates = dict(hunger_rate=args.hunger_rate, thirst_rate=args.thirst_rate)
    for flag, experiments in SCOPED_FLAGS.items():
      if getattr(args, flag) is not None and args.experiment not in experiments:
        raise ValueError(f'--{flag.replace("_", "-")} is a {" and ".join(experiments)} '
                         f'option; the {args.experiment} experiment keeps what it was '
                         'measured with')
    for name, value in DEFAULTS.get(args.experiment, {}).items():
      if getattr(args, name) is None:
        setattr(args, name, value)
    if args.experiment == 'vicarious':
      args.groups = list(vicarious_experiment.CONDITIONS)
      args.settings = vicarious_experiment.Settings(
          watch_steps=args.watch_steps, trial_steps=args.trial_steps,
          watch_drives=drives.DriveParams(
              initial=vicarious_experiment.WATCH_DRIVES.initial, **rates),
          trial_drives=drives.DriveParams(**rates), reinforcement=args.reinforcement,
          **{k: getattr(args, k) for k in VICARIOUS_LEARNING})
    elif args.experiment == 'interrupted':
      args.groups = list(interrupted_experiment.CONDITIONS)
      args.settings = interrupted_experiment.Settings(
          arena=args.arena, n_red=args.n_red, max_steps=args.max_steps,
          learner_hunger=args.learner_hunger,
          **{k: getattr(args, k) for k in WALL_LEARNING}, **rates)
    else:
      args.groups = list(experiment.CASES)
      args.settings = experiment.Settings(max_steps=args.max_steps, arena=args.arena,
                                          n_red=args.n_red, felt_walls=args.felt_walls,
                                          drives=drives.DriveParams(**rates),
                                          value_gated=args.value_gated,
                                          **{k: getattr(args, k) for k in WALL_LEARNING})
  except ValueError as e:
    parser.error(str(e))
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


def run_all(args, progress):
  """Every run: ({group: [result or None per seed]}, interrupted)."""
  results = {g: [None] * len(args.seeds) for g in args.groups}
  jobs = [(args.experiment, g, s, args.settings) for g in args.groups for s in args.seeds]
  shown = RENDERED[args.experiment]
  rendered = [j for j in jobs if j[1] == shown and j[2] == args.seeds[0]] if args.render \
      else []
  remote = [j for j in jobs if j not in rendered]

  def record(job, result):
    results[job[1]][args.seeds.index(job[2])] = result
    progress.update()
  try:
    with executor.mapped(run_job, remote, min(args.workers, len(remote))) as finished:
      for job in rendered:
        record(job, _render(args, job))
      for job, result in finished:
        record(job, result)
  except KeyboardInterrupt:
    return results, True
  return results, False


# ---- the table ----------------------------------------------------------------------

def _value(result, key):
  """A result's value for a table row: per-agent lists summed (None stays None)."""
  v = result.get(key)
  return sum(v) if isinstance(v, list) else v


def summarize(args, results):
  """The JSON document: settings, per-group summaries (mean, 95% CI, n) and the runs."""
  rows = ROWS[args.experiment]
  doc = {'experiment': args.experiment, 'seeds': args.seeds,
         'settings': repr(args.settings), 'groups': {}}
  for group, runs in results.items():
    runs = [r for r in runs if r is not None]
    summary = {'runs': len(runs)}
    for key, _, _ in rows:
      values = [_value(r, key) for r in runs]
      m, lo, hi = stats.mean_ci(values)
      summary[key] = {'mean': stats.finite(m), 'ci95': [stats.finite(lo), stats.finite(hi)],
                      'n': int(sum(v is not None for v in values))}
    for key, _ in COUNTS.get(args.experiment, ()):
      summary[f'{key}_count'] = sum(bool(r[key]) for r in runs)
    if args.experiment == 'vicarious':
      for t in ('food', 'sharp'):
        values = [r[f'vicarious_{t}'] for r in runs]
        summary[f'vicarious_{t}'] = {str(k): values.count(k) for k in (-1, 0, 1)}
    doc['groups'][group] = dict(summary, results=runs)
  return doc


def table(doc):
  """The text table: one column per condition or case, mean [95% CI] (n) per row."""
  rows = ROWS[doc['experiment']]
  groups = doc['groups']
  width = 26
  lines = [f'{"":30}' + ''.join(f'{g:>{width}}' for g in groups),
           f'{"runs":30}' + ''.join(f'{s["runs"]:>{width}}' for s in groups.values())]
  for key, label, digits in rows:
    cells = []
    for s in groups.values():
      c = s[key]
      lo, hi = c['ci95']
      cells.append(f'{stats.fmt(c["mean"], digits)} [{stats.fmt(lo, digits)}, '
                   f'{stats.fmt(hi, digits)}] ({c["n"]})')
    lines.append(f'{label:30}' + ''.join(f'{c:>{width}}' for c in cells))
  for key, label in COUNTS.get(doc['experiment'], ()):
    cells = [f'{s[key + "_count"]} of {s["runs"]}' for s in groups.values()]
    lines.append(f'{label:30}' + ''.join(f'{c:>{width}}' for c in cells))
  if doc['experiment'] == 'vicarious':
    for t in ('food', 'sharp'):
      cells = ['  '.join(f'{sign}:{s[f"vicarious_{t}"][k]}'
                         for sign, k in (('+', '1'), ('0', '0'), ('-', '-1')))
               for s in groups.values()]
      lines.append(f'{"Vicarious Value, " + t:30}' + ''.join(f'{c:>{width}}' for c in cells))
  lines.append('mean [95% CI] (n: runs with a value; first meal: runs that ate, time to '
               'build: runs that finished)')
  if doc['experiment'] == 'vicarious':
    lines.append('Vicarious Value: runs whose learner valued the type +, 0 or - after '
                 'the watch')
  if doc['experiment'] == 'interrupted':
    lines.append('steps to end observation: runs whose learner ended it; passes: until '
                 'it did (or the run ended); networks: when it did')
  return '\n'.join(lines)


def main(argv=None):
  """Runs the experiment and writes what the flags ask for."""
  args = parse_args(argv)
  say = sys.stderr if args.json == outputs.STDOUT else sys.stdout
  start = time.time()
  progress = executor.progress(len(args.groups) * len(args.seeds), args.quiet)
  results, stopped = run_all(args, progress)
  progress.close()
  doc = summarize(args, results)
  doc['wall_clock_seconds'] = round(time.time() - start, 1)
  if stopped:
    done = sum(r is not None for runs in results.values() for r in runs)
    planned = len(args.groups) * len(args.seeds)
    doc['incomplete'] = {'runs_finished': done, 'runs_planned': planned}
    if args.json:
      wall_cli.write_json(args.json, doc)
    sys.stderr.write(f'interrupted: {done} of {planned} runs finished'
                     f'{", kept in " + args.json if args.json else ", nothing written"}\n')
    sys.exit(130)
  print(table(doc), file=say)
  if args.json:
    wall_cli.write_json(args.json, doc)
  wall_cli.say_done(args, start, say)
  return doc


if __name__ == '__main__':
  main()
