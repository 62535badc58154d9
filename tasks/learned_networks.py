"""Learned Model Networks and Detection Network (docs/learned-networks.md), end to end.

    python -m tasks.learned_networks wall --case all --runs 10 --json W.json   # B, C both ways
    python -m tasks.learned_networks phases --runs 10 --json P.json   # tables by phase length
    python -m tasks.learned_networks robustness --runs 10 --json R.json
    python -m tasks.learned_networks report --records results/learned-networks
    MUJOCO_GL=egl python -m tasks.learned_networks video --out phase.mp4 --phase-steps 600

``wall`` runs cases B and C with the innate and with learned Model Networks (each learned
run first runs the mirror rig's phase from its seed); ``phases`` reads one phase per seed
at several lengths (and the learned Detection Network); ``robustness`` runs the phase's
variants and the first pass a learner with those networks sees; ``report`` writes the
figures and the tables of docs/learned-networks.md from the records. Every flag is
checked before any simulation (one line, exit status 2).
"""

import argparse
import dataclasses
import json
import os
import shlex
import sys
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

from vimaxson_mj.experiments import learned_networks as ln
from vimaxson_mj.experiments import wall
from vimaxson_mj.infra import executor
from vimaxson_mj.infra import outputs
from vimaxson_mj.infra import provenance
from tasks import wall as wall_cli

CASES = {'B': ('B',), 'C': ('C',), 'all': ('B', 'C')}
#: The run fields a record keeps of each wall run.
KEPT = ('case', 'seed', 'steps', 'steps_run', 'complete', 'wall_discs', 'straightness',
        'misplaced_drops', 'figure7', 'figure7_first_pass', 'observe_steps')


def _lengths(text):
  """An argparse type: comma-separated phase lengths, each >= 1."""
  try:
    values = tuple(sorted({int(v) for v in text.split(',')}))
  except ValueError:
    raise argparse.ArgumentTypeError(f'--lengths must be integers separated by commas, '
                                     f'got {text!r}') from None
  if not values or values[0] < 1:
    raise argparse.ArgumentTypeError(f'--lengths must all be >= 1, got {text!r}')
  return values


def add_phase_flags(p):
  """The flags of the phase (`learned_networks.Settings`)."""
  d = ln.Settings()
  p.add_argument('--phase-steps', type=int, default=d.phase_steps,
                 help=f'control steps of the mirror phase (default {d.phase_steps})')
  p.add_argument('--reset-every', type=int, default=d.reset_every,
                 help=f'steps between two settings of the rig (default {d.reset_every})')
  p.add_argument('--window', type=int, default=d.window,
                 help=f'onsets within this many steps co-occur (default {d.window})')
  p.add_argument('--threshold', type=float, default=d.threshold,
                 help=f'least contingency of a connection, in (0, 1] (default '
                      f'{d.threshold})')
  p.add_argument('--partner-palette', default=d.partner_palette,
                 help=f'{list(ln.PALETTES)} (default {d.partner_palette})')
  p.add_argument('--partner-never', default='',
                 help='interactions the partner never mirrors, comma-separated')
  p.add_argument('--partner-view', default=d.partner_view,
                 help=f'{list(ln.VIEWS)} (default {d.partner_view})')
  p.add_argument('--partner-distance', type=float, default=None,
                 help=f'learner to partner, m (default {ln.DISTANCE})')


def add_run_flags(p, runs=10):
  """Seeds, workers, --json, --quiet."""
  p.add_argument('--runs', type=wall_cli._positive('--runs'), default=runs,
                 help=f'seeds per point (default {runs})')
  p.add_argument('--seed', type=int, default=0, help='first seed (default 0)')
  p.add_argument('--workers', type=wall_cli._positive('--workers'), default=os.cpu_count() or 1,
                 help='worker processes (default: the cores)')
  p.add_argument('--json', metavar='PATH', help="the record ('-': standard output)")
  p.add_argument('--quiet', action='store_true', help='no progress bar')


def build_parser():
  """The command line."""
  parser = argparse.ArgumentParser(prog='python -m tasks.learned_networks',
                                   description=__doc__.split('\n')[0])
  sub = parser.add_subparsers(dest='command', required=True)
  p = sub.add_parser('wall', help='cases B and C with innate and learned Model Networks')
  p.add_argument('--case', choices=sorted(CASES), default='all')
  p.add_argument('--model-networks', choices=list(ln.MODEL_NETWORKS) + ['both'],
                 default='both')
  p.add_argument('--arena', default='north-south', help=f'{list(wall.ARENAS)}')
  p.add_argument('--wall-length', type=int, default=None,
                 help='stop at this many wall discs (default: a complete wall)')
  p.add_argument('--n-red', type=int, default=None, help='red discs (default: the arena\'s)')
  p.add_argument('--max-steps', type=int, default=wall.Settings().max_steps)
  add_phase_flags(p)
  add_run_flags(p)
  p = sub.add_parser('phases', help='the learned tables by phase length')
  p.add_argument('--lengths', type=_lengths, default=ln.PHASE_LENGTHS,
                 help=f'phase lengths, comma-separated (default '
                      f'{",".join(map(str, ln.PHASE_LENGTHS))})')
  add_phase_flags(p)
  add_run_flags(p)
  p = sub.add_parser('robustness', help='the variants of the phase, and one pass seen')
  p.add_argument('--variants', default='all',
                 help=f'comma-separated of {list(ln.VARIANTS)} (default all)')
  add_run_flags(p)
  p = sub.add_parser('video', help='a video of the mirror phase (MUJOCO_GL=egl)')
  p.add_argument('--out', required=True, metavar='PATH.mp4')
  p.add_argument('--seed', type=int, default=0)
  p.add_argument('--frame-every', type=wall_cli._positive('--frame-every'), default=4)
  add_phase_flags(p)
  p = sub.add_parser('report', help='figures and tables of the page from the records')
  p.add_argument('--records', default='results/learned-networks',
                 help='folder of wall.json, phases.json, robustness.json')
  p.add_argument('--page', default='docs/learned-networks.md',
                 help='the page whose generated tables are rewritten')
  return parser


def phase_settings(args, model_networks='learned'):
  """The `learned_networks.Settings` of the flags."""
  never = tuple(n for n in args.partner_never.split(',') if n)
  return ln.Settings(model_networks=model_networks, phase_steps=args.phase_steps,
                     reset_every=args.reset_every, window=args.window,
                     threshold=args.threshold, partner_palette=args.partner_palette,
                     partner_never=never, partner_view=args.partner_view,
                     partner_distance=args.partner_distance)


def parse_args(argv=None):
  """Parses and checks every flag before any simulation starts."""
  parser = build_parser()
  args = parser.parse_args(argv)
  try:
    if args.command == 'video':
      outputs.check_video_and_json(args.out, None)
    if args.command in ('wall', 'phases', 'video'):
      args.settings = phase_settings(args)
    if args.command == 'wall':
      args.wall_settings = wall.Settings(arena=args.arena, wall_length=args.wall_length,
                                         n_red=args.n_red, max_steps=args.max_steps)
    if args.command == 'robustness':
      names = list(ln.VARIANTS) if args.variants == 'all' else args.variants.split(',')
      unknown = [n for n in names if n not in ln.VARIANTS]
      if unknown:
        raise ValueError(f'--variants: unknown {unknown}: valid are {list(ln.VARIANTS)}')
      args.names = names
    if getattr(args, 'json', None):
      outputs.check(args.json, '--json')
  except ValueError as e:
    parser.error(str(e))
  return args


def record(argv, experiment, settings, runs, started):
  """A record: the command, platform, date, code commit (`started`: the commit and date
  taken when the command started), settings and runs."""
  return {'command': shlex.join(['python', '-m', 'tasks.learned_networks'] + argv),
          'experiment': experiment, 'date': started[1], 'commit': started[0],
          'platform': provenance.platform(), 'settings': settings, 'runs': runs}


def mapped(fn, jobs, args):
  """The results of `fn` over `jobs` (in job order), through the project's executor."""
  progress = executor.progress(len(jobs), args.quiet)
  out = [None] * len(jobs)
  with executor.mapped(fn, jobs, min(args.workers, len(jobs))) as finished:
    for job, result in finished:
      out[jobs.index(job)] = result
      progress.update()
  progress.close()
  return out


def wall_command(args):
  """Cases B and C, innate and learned: the runs' records."""
  kinds = ln.MODEL_NETWORKS if args.model_networks == 'both' else (args.model_networks,)
  jobs = [(case, seed, args.wall_settings,
           dataclasses.replace(args.settings, model_networks=kind))
          for kind in kinds for case in CASES[args.case]
          for seed in range(args.seed, args.seed + args.runs)]
  runs = []
  for job, (result, phase) in zip(jobs, mapped(ln.run_job, jobs, args)):
    kept = {k: result[k] for k in KEPT}
    kept['model_networks'] = job[3].model_networks
    kept['phase'] = None if phase is None else {
        k: phase[k] for k in ('wall_rows_right', 'no_wrong_row', 'rows_right', 'rows')}
    runs.append(kept)
  return {'wall': _asdict(args.wall_settings), 'phase': _asdict(args.settings)}, runs


def phases_command(args):
  """One phase per seed read at each length."""
  jobs = [(args.settings, seed, args.lengths)
          for seed in range(args.seed, args.seed + args.runs)]
  runs = [{'seed': job[1], 'lengths': {str(n): s for n, s in out.items()}}
          for job, out in zip(jobs, mapped(ln.phase_lengths_job, jobs, args))]
  return {'phase': _asdict(args.settings), 'lengths': list(args.lengths)}, runs


def robustness_command(args):
  """The variants, each its phase and one pass seen."""
  ws = wall.Settings()
  jobs = [(name, ln.Settings(model_networks='learned', **ln.VARIANTS[name]), seed, ws)
          for name in args.names for seed in range(args.seed, args.seed + args.runs)]
  runs = mapped(ln.variant_job, jobs, args)
  for r in runs:
    r['phase'].pop('detection', None)
  return {'variants': {n: _plain(ln.VARIANTS[n]) for n in args.names},
          'wall': _asdict(ws)}, runs


def video_command(args):
  """The mirror phase of one seed, drawn every --frame-every steps into --out."""
  from vimaxson_mj.reporting import video
  phase = ln.Phase(args.settings, args.seed)
  recorder = video.Recorder(args.out, args.frame_every, lines=ln.phase_lines)
  try:
    phase.step()
    recorder.watch(ln.PhaseView(phase))
    phase.run(on_step=lambda p: recorder(ln.PhaseView(p)))
  except BaseException:
    recorder.close(keep=False)
    raise
  recorder.close()
  print(f'video written to {args.out} ({recorder.frames} frames)')


def _plain(value):
  """`value` with tuples as lists (JSON)."""
  return json.loads(json.dumps(value))


def _asdict(settings):
  """A settings dataclass as a JSON-ready dict."""
  return _plain(dataclasses.asdict(settings))


def main(argv=None):
  """Runs the subcommand and writes its record."""
  argv = list(sys.argv[1:] if argv is None else argv)
  args = parse_args(argv)
  if args.command == 'report':
    from vimaxson_mj.reporting import learned_networks as report
    for line in report.write(args.records, args.page):
      print(line)
    return None
  if args.command == 'video':
    return video_command(args)
  start = time.time()
  started = (provenance.commit(), provenance.now())
  command = {'wall': wall_command, 'phases': phases_command,
             'robustness': robustness_command}[args.command]
  settings, runs = command(args)
  doc = record(argv, args.command, settings, runs, started)
  doc['wall_clock_seconds'] = round(time.time() - start, 1)
  if args.json:
    with outputs.atomic(args.json) as f:
      json.dump(doc, f, indent=1)
      f.write('\n')
  say = sys.stderr if args.json == outputs.STDOUT else sys.stdout
  print(f'{len(runs)} runs done in {time.time() - start:.1f} s', file=say)
  return doc


if __name__ == '__main__':
  main()
