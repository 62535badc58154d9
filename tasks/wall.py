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
import csv
import dataclasses
import json
import os
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)
import imageio
import numpy as np

from vimaxson_mj import executor
from vimaxson_mj import experiment
from vimaxson_mj import stats

PAPER = {'A': 10152.5, 'B': 6672.0, 'C': 15969.6}
FIGURE8_LABELS = ('BAL->TL', 'BDL->TL', 'BAR->TL', 'BDR->TL', 'BAL->MF', 'BDL->MF',
                  'BAR->MF', 'BDR->MF', 'BAL->TR', 'BDL->TR', 'BAR->TR', 'BDR->TR')
VIDEO_SIZE = 480
PANEL_WIDTH = 320
STATUS_HEIGHT = 84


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
  args.cases = list(experiment.CASES) if args.case == 'ALL' else [args.case]
  args.seeds = list(range(args.seed, args.seed + args.runs))
  try:
    args.settings = experiment.Settings(
        wall_length=args.wall_length, max_steps=args.max_steps, scenario=args.scenario,
        exploration=args.exploration, teacher_forward=args.teacher_forward,
        arena=args.arena)
  except ValueError as e:
    parser.error(str(e))
  return args


# ---- the video ----------------------------------------------------------------------

class Recorder:
  """Renders every k-th control step of runs, with an overlay, into one mp4."""

  def __init__(self, path, every):
    from vimaxson_mj import render
    self._render = render
    self.writer = render.VideoWriter(path, fps=25)
    self.every = every
    self._renderer = None
    self._panel_key, self._panel = None, None

  def watch(self, run):
    """Starts recording `run` (a new renderer for its physics)."""
    if self._renderer is not None:
      self._renderer.close()
    self._renderer = self._render.Renderer(run.env.physics, VIDEO_SIZE, VIDEO_SIZE)
    self.frame(run)

  def __call__(self, run):
    """The on_step hook: a frame every `every` steps and at the end."""
    if run.step_count % self.every == 0 or run.done:
      self.frame(run)

  def frame(self, run):
    """Renders and writes one annotated frame of `run`."""
    from vimaxson_mj import overlay
    from vimaxson_mj import plots
    physics = run.env.physics
    image = self._renderer.render(physics)
    world = run.world
    names = ['teacher', 'learner']
    xy = world.positions(physics)[world.n_discs:]
    for a, (col, row) in enumerate(self._renderer.pixels(physics, xy)):
      if world.active[a]:
        image = overlay.label(image, names[a], (int(col), int(row) - 16))
    brain = run.learner or run.teacher
    net = brain.networks
    key = (run.learner is not None, tuple(net.sequence.nonzero()),
           tuple(net.interaction.nonzero()))
    if key != self._panel_key:         # the networks change a few times a run
      self._panel_key, self._panel = key, plots.network_panel(
          net.sequence.nonzero(), net.interaction.nonzero(), PANEL_WIDTH,
          VIDEO_SIZE - STATUS_HEIGHT,
          title='Learner networks' if run.learner else 'Teacher networks')
    panel = self._panel
    status = np.full((STATUS_HEIGHT, PANEL_WIDTH, 3), 255, np.uint8)
    status = overlay.text_block(status, overlay_lines(run), xy=(4, 4), size=12,
                                colour=(255, 255, 255), background=(40, 40, 60, 255))
    self.writer.add(overlay.hstack_panel(image, np.concatenate([panel, status])))

  def close(self):
    """Finishes the video."""
    if self._renderer is not None:
      self._renderer.close()
    self.writer.close()


def overlay_lines(run):
  """The overlay text: case, step, wall, and each agent's state and goal."""
  goal = ('complete' if run.task.complete else 'open') if run.settings.wall_length is None \
      else f'of {run.settings.wall_length}'
  lines = [f'case {run.case}  seed {run.seed}  step {run.step_count}',
           f'wall {len(run.task.wall)} discs ({goal})']
  t = run.teacher.state_summary()
  if run.world.active[experiment.TEACHER]:
    lines.append(f'teacher: {t["own_detection"]} -> {t["goal"] or "wander"}')
  else:
    lines.append('teacher: removed')
  if run.learner is not None:
    s = run.learner.state_summary()
    if s['mode'] == 'observe':
      lines.append(f'learner: observing (pass {run.protocol.demonstrations + 1}), '
                   f'goal {s["learning_goal"]}')
    else:
      lines.append(f'learner: {s["own_detection"]} -> {s["goal"] or "wander"}')
  return lines


# ---- running ------------------------------------------------------------------------

def run_job(job):
  """Worker: one (case, seed, settings) run; returns its RunResult as a dict."""
  case, seed, settings = job
  return experiment.Run(case, seed, settings).run().as_dict()


def run_all(args, progress):
  """Every (case, seed) run; rendered ones here, the rest in workers. {case: [dict]}."""
  settings = args.settings
  results = {c: [None] * len(args.seeds) for c in args.cases}
  rendered = [(c, args.seeds[0]) for c in args.cases] if args.render else []
  remote = [(c, s, settings) for c in args.cases for s in args.seeds
            if (c, s) not in rendered]
  unfinished = 0

  def record(case, seed, result):
    nonlocal unfinished
    results[case][args.seeds.index(seed)] = result
    unfinished += result['steps'] is None
    if unfinished:
      progress.set_postfix_str(f'{unfinished} not finished', refresh=False)
    progress.update()

  with executor.mapped(run_job, remote, min(args.workers, len(remote))) as finished:
    if rendered:
      recorder = Recorder(args.render, args.frame_every)
      try:
        for case, seed in rendered:
          run = experiment.Run(case, seed, settings)
          recorder.watch(run)
          record(case, seed, run.run(on_step=recorder).as_dict())
      finally:
        recorder.close()
    for (case, seed, _), result in finished:
      record(case, seed, result)
  return results


# ---- results ------------------------------------------------------------------------

def summarize(args, results):
  """The JSON document: per-case steps in seed order, their statistics, every run's wall.

  The Figures 8-9 traces are taken out of the runs (``traces``: {case: [trace per seed]})
  and returned beside the document, which stays small.
  """
  cases, traces = {}, {}
  for case, runs in results.items():
    traces[case] = [r.pop('brown_trace', []) for r in runs]
    steps = [r['steps'] for r in runs]
    mean, lo, hi = stats.mean_ci(steps)
    entry = {
        'steps': steps, 'finished': sum(s is not None for s in steps), 'runs': len(runs),
        'complete': sum(bool(r['complete']) for r in runs),
        'mean_steps': stats.finite(mean), 'ci95': [stats.finite(lo), stats.finite(hi)],
        'paper_mean_steps': PAPER[case],
        'straightness': [r['straightness'] for r in runs],
        'mean_straightness': stats.mean(r['straightness'] for r in runs),
        'misplaced_drops': [r['misplaced_drops'] for r in runs],
        'attracted_drops': [r['attracted_drops'] for r in runs],
        'largest_stray_chain': [r['largest_stray_chain'] for r in runs],
        'wall_discs': [r['wall_discs'] for r in runs],
        'runs_detail': runs}
    if case != 'A':
      entry['figure7_first_pass'] = [r['figure7_first_pass'] for r in runs]
      entry['figure7'] = [r['figure7'] for r in runs]
      entry['demonstrations'] = [r['demonstrations'] for r in runs]
    cases[case] = entry
  doc = {'cases': cases, 'seeds': args.seeds,
         'settings': dict(dataclasses.asdict(args.settings), cases=args.cases)}
  if 'A' in results:
    doc['ratios'] = {}
    for case in ('B', 'C'):
      if case in results:
        r, lo, hi = stats.ratio_ci([x['steps'] for x in results[case]],
                                   [x['steps'] for x in results['A']])
        doc['ratios'][f'{case}/A'] = {'ratio': stats.finite(r),
                                      'ci95': [stats.finite(lo), stats.finite(hi)],
                                      'paper': PAPER[case] / PAPER['A']}
  return doc, traces


def table(doc):
  """Figure 10's table as markdown."""
  goal = 'complete walls' if doc['settings']['wall_length'] is None else \
      f'walls of {doc["settings"]["wall_length"]} discs'
  lines = [f'| case | mean time to build (steps) | 95% CI | paper | finished ({goal}) | '
           'straightness (agent diameters) | wall discs | misplaced drops | '
           'of them next to a misplaced disc | longest stray chain |',
           '|---|---|---|---|---|---|---|---|---|---|']
  for case, e in doc['cases'].items():
    low, high = e['ci95']
    ci = '-' if low is None else f'{stats.fmt(low, 0)}-{stats.fmt(high, 0)}'
    lines.append(
        f'| {case} | {stats.fmt(e["mean_steps"], 1)} | {ci} | {e["paper_mean_steps"]} | '
        f'{e["finished"]}/{e["runs"]} | {stats.fmt(e["mean_straightness"], 2)} | '
        f'{stats.fmt(float(np.mean(e["wall_discs"])), 1)} | '
        f'{sum(e["misplaced_drops"])} | {sum(e["attracted_drops"])} | '
        f'{max(e["largest_stray_chain"])} |')
  for name, r in doc.get('ratios', {}).items():
    low, high = r['ci95']
    lines.append(f'\n{name}: {stats.fmt(r["ratio"], 2)} (95% CI {stats.fmt(low, 2)}-'
                 f'{stats.fmt(high, 2)}; paper {r["paper"]:.2f})')
  for case, e in doc['cases'].items():
    if 'figure7_first_pass' in e:
      first = sum(bool(x) for x in e['figure7_first_pass'])
      final = sum(bool(x) for x in e['figure7'])
      lines.append(f'\nFigure 7 networks, case {case}: {first}/{e["runs"]} seeds after the '
                   f'first observed pass, {final}/{e["runs"]} when the learner stopped '
                   f'observing')
  return '\n'.join(lines)


def figure10_runs(doc):
  """One run per case for Figure 10: the first seed whose wall is complete, else the first."""
  chosen = []
  for e in doc['cases'].values():
    runs = e['runs_detail']
    chosen.append(next((r for r in runs if r['complete']), runs[0]))
  return chosen


def write_figures(args, doc, traces):
  """Figures 7-10, the table and the Figures 8-9 CSV into args.out (no re-simulation
  but Figure 7's observed pass)."""
  from vimaxson_mj import figures
  os.makedirs(args.out, exist_ok=True)
  with open(os.path.join(args.out, 'table.md'), 'w') as f:
    f.write(table(doc) + '\n\n' + '\n'.join(drop_geometry(doc)) + '\n')
  figures.figure10(os.path.join(args.out, 'figure10.png'), figure10_runs(doc))
  learner_cases = [c for c in args.cases if c in ('B', 'C')]
  if not learner_cases:
    return
  _figure7(args.out, learner_cases[0], args.seeds[0], args.settings)
  # Figures 8-9 from the learner-alone runs (C) if there are any, else from B.
  case = 'C' if 'C' in learner_cases else learner_cases[0]
  runs = doc['cases'][case]['runs_detail']
  kept = [(r['seed'], r['brown_goal'], np.array(t)) for r, t in zip(runs, traces[case])
          if len(t)]
  if not kept:
    return
  with open(os.path.join(args.out, 'figure8_9.csv'), 'w', newline='') as f:
    w = csv.writer(f)
    w.writerow(['case', 'seed', 'goal', 'learning_step'] + list(FIGURE8_LABELS))
    for seed, goal, trace in kept:
      for i, row in enumerate(trace):
        w.writerow([case, seed, goal, i + 1] + [f'{x:.5f}' for x in row])
  figures.figures8_9(os.path.join(args.out, 'figure8.png'),
                     os.path.join(args.out, 'figure9.png'),
                     [t for _, _, t in kept], goal_names=[g for _, g, _ in kept],
                     seeds=[s for s, _, _ in kept])
  summary = '\n'.join(figure8_summary([t for _, _, t in kept]))
  print(summary)
  with open(os.path.join(args.out, 'table.md'), 'a') as f:
    f.write(f'\n{summary}\n')


def figure8_summary(traces):
  """The paper's Figures 8-9 claims, measured over the seeds' traces, as markdown lines."""
  traces = [np.asarray(t) for t in traces if len(t)]
  k = {name: i for i, name in enumerate(FIGURE8_LABELS)}
  end = experiment.FIGURE8_STEPS
  early = [t[249] for t in traces if len(t) >= 250]
  late = [t[end - 1] for t in traces if len(t) >= end]
  lines = [f'Figures 8-9 over {len(traces)} seeds ({len(early)} reach learning step 250, '
           f'{len(late)} reach step {end}):']
  if early:
    two = sum(set(np.argsort(w)[-2:]) == {k['BAL->TL'], k['BAR->TR']} for w in early)
    lines.append(f'- step 250: BAL->TL and BAR->TR the two largest of the 12 in {two} of '
                 f'{len(early)} (paper: both rise quickly); medians BAL->TL '
                 f'{np.median([w[k["BAL->TL"]] for w in early]):.2f}, BAR->TR '
                 f'{np.median([w[k["BAR->TR"]] for w in early]):.2f}')
  if late:
    dl, dr = ([w[k[n]] for w in late] for n in ('BDL->TL', 'BDR->TR'))
    both = sum(a > 0.9 and b > 0.9 for a, b in zip(dl, dr))
    lines.append(f'- step {end}: BDL->TL median {np.median(dl):.2f} (lowest '
                 f'{min(dl):.2f}), BDR->TR median {np.median(dr):.2f} (lowest {min(dr):.2f}); '
                 f'both above 0.9 in {both} of {len(late)} (paper: rise to 1, more slowly)')
  mf = [k[n] for n in FIGURE8_LABELS if n.endswith('->MF')]
  rise = [float((t[:, mf] - t[0, mf]).max()) for t in traces]
  high = sum(float(t[-1, mf].max()) > 0.5 for t in traces)
  lines.append(f'- Move_Forward: largest rise of a weight {max(rise):.2f}; a weight above 0.5 '
               f'at the end in {high} of {len(traces)} seeds (paper: did not rise)')
  return lines


def drop_geometry(doc):
  """Where the drops that joined the wall fell, and where their agents had coloured the
  disc brown, per case: the measurements behind the wall's straightness (markdown)."""
  lines = ['Drops that joined the wall, all runs (offsets in agent diameters):', '',
           "| case | drops | the agent's offset from the line when it coloured the disc "
           'brown (median of abs) | RMS offset of the drops in the half near green | in '
           'the half near brown |', '|---|---|---|---|---|']
  for case, e in doc['cases'].items():
    joined = [d for r in e['runs_detail'] for d in r['drops'] if d[4]]
    if not joined:
      continue
    coloured = [abs(d[5]) for d in joined if d[5] is not None]
    rms = lambda ds: float(np.sqrt(np.mean([d[3] ** 2 for d in ds]))) if ds else None
    lines.append(f'| {case} | {len(joined)} | '
                 f'{stats.fmt(float(np.median(coloured)) if coloured else None, 2)} | '
                 f'{stats.fmt(rms([d for d in joined if d[2] < 0.5]), 2)} | '
                 f'{stats.fmt(rms([d for d in joined if d[2] >= 0.5]), 2)} |')
  return lines


def unfinished_lines(doc, max_steps, wall_length):
  """One line per run that did not finish: what its wall and material came to."""
  goal = 'complete' if wall_length is None else f'{wall_length} discs long'
  lines = []
  for case, e in doc['cases'].items():
    for r in e['runs_detail']:
      if r['steps'] is None:
        red = sum(d[2] == 'red' and d[3] == 'material' for d in r['final_discs'])
        lines.append(
            f'case {case} seed {r["seed"]}: the wall was not {goal} within --max-steps '
            f'{max_steps}: {r["wall_discs"]} discs joined to an end at the end, '
            f'{sum(r["laid_by"])} drops had joined it; {r["misplaced_drops"]} misplaced '
            f'drops, longest stray chain {r["largest_stray_chain"]}; {red} red left')
  return lines


def _figure7(out, case, seed, settings):
  """The learner's networks after observation, as text and picture."""
  from vimaxson_mj import plots
  run = experiment.Run(case, seed, settings)
  while run.phase == 'observe' and run.step_count < settings.max_steps:
    run.step()
  net = run.learner.networks
  with open(os.path.join(out, 'figure7.txt'), 'w') as f:
    f.write(f'case {case}, seed {seed}, after {run.demonstrations} observed pass(es), '
            f'{run.step_count} steps; matches docs/readings.md: '
            f'{experiment.matches_figure7(run.learner)}\n\n{net.describe()}\n')
  imageio.imwrite(os.path.join(out, 'figure7.png'), plots.network_panel(
      net.sequence.nonzero(), net.interaction.nonzero(), 480, 400,
      title=f'Figure 7: learner after observing (seed {seed})'))


def main(argv=None):
  """Runs the experiment and writes what the flags ask for."""
  args = parse_args(argv)
  start = time.time()
  progress = executor.progress(len(args.cases) * len(args.seeds), args.quiet)
  results = run_all(args, progress)
  progress.close()
  doc, traces = summarize(args, results)
  doc['wall_clock_seconds'] = round(time.time() - start, 1)
  print(table(doc))
  for line in unfinished_lines(doc, args.max_steps, args.wall_length):
    print(line)
  if args.json:
    with open(args.json, 'w') as f:
      json.dump(doc, f, indent=1)
  if args.out:
    write_figures(args, doc, traces)
    print(f'figures and table written to {args.out}/')
  if args.render:
    print(f'video written to {args.render}')
  print(f'done in {time.time() - start:.1f} s')
  return doc


if __name__ == '__main__':
  main()
