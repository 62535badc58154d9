"""The experiment's results as documents: the JSON summary, the tables, the figures.

Everything here is drawn from the runs' records (`experiment.RunResult` dicts, the
Figures 8-9 traces and the Figure 7 networks recorded by `observers`); nothing
simulates again.
"""

import csv
import dataclasses
import os

import imageio
import numpy as np

from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.infra import outputs
from vimaxson_mj.infra import provenance
from vimaxson_mj.reporting import stats

PAPER = {'A': 10152.5, 'B': 6672.0, 'C': 15969.6}
FIGURE8_LABELS = ('BAL->TL', 'BDL->TL', 'BAR->TL', 'BDR->TL', 'BAL->MF', 'BDL->MF',
                  'BAR->MF', 'BDR->MF', 'BAL->TR', 'BDL->TR', 'BAR->TR', 'BDR->TR')


def summarize(results, seeds, settings, preset='default'):
  """The JSON document: per-case steps in seed order, their statistics, every run's wall,
  the preset (`experiments.presets`) and every field of `settings`.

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
  doc = {'cases': cases, 'seeds': seeds, 'platform': provenance.platform(),
         'preset': preset,
         'settings': dict(dataclasses.asdict(settings), cases=list(results))}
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
  if doc['settings'].get('repeat_demonstration'):
    shown = [n for e in doc['cases'].values() for n in e.get('demonstrations') or [] if n]
    lines.append(f"\nThe experimenter's repeat oracle was on (--set repeat_demonstration=true): "
                 f'{sum(n > 1 for n in shown)} of {len(shown)} learners were shown more '
                 f'than one pass')
  return '\n'.join(lines)


def figure10_runs(doc):
  """One run per case for Figure 10: the first seed whose wall is complete, else the first."""
  chosen = []
  for e in doc['cases'].values():
    runs = e['runs_detail']
    chosen.append(next((r for r in runs if r['complete']), runs[0]))
  return chosen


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
        when = (f'within --max-steps {max_steps}' if r.get('exhausted_at') is None else
                f'when nothing was left to build with, at step {r["exhausted_at"]} '
                f'(the run stopped there)')
        lines.append(
            f'case {case} seed {r["seed"]}: the wall was not {goal} {when}: '
            f'{r["wall_discs"]} discs joined to an end at the end, '
            f'{sum(r["laid_by"])} drops had joined it; {r["misplaced_drops"]} misplaced '
            f'drops, longest stray chain {r["largest_stray_chain"]}; {red} red left')
  return lines


#: The files `write_figures` writes into its folder.
FIGURE_FILES = ('table.md', 'figure7.txt', 'figure7.png', 'figure8_9.csv', 'figure8.png',
                'figure9.png', 'figure10.png')


def write_figures(out, doc, traces, figure7):
  """The table, Figures 7-10 and the Figures 8-9 CSV into `out`, drawn from the run
  records (`figure7`: {(case, seed): the run's `observers.Figure7Networks` record});
  returns the Figures 8-9 summary lines (None without them)."""
  os.makedirs(out, exist_ok=True)
  summary = _figures(out, doc, traces, figure7)
  outputs.write_text(os.path.join(out, 'table.md'),
                     table(doc) + '\n\n' + '\n'.join(drop_geometry(doc)) + '\n' +
                     (f'\n{summary}\n' if summary else ''))
  return summary


def _figures(out, doc, traces, figure7):
  """Figures 7-10 and the Figures 8-9 CSV into `out`; returns the Figures 8-9 summary
  (None without learner runs or traces)."""
  from vimaxson_mj.reporting import figures
  from vimaxson_mj.reporting import weight_figures
  figures.figure10(os.path.join(out, 'figure10.png'), figure10_runs(doc))
  learner_cases = [c for c in doc['cases'] if c in ('B', 'C')]
  if not learner_cases:
    return None
  first = doc['cases'][learner_cases[0]]['runs_detail'][0]
  write_figure7(out, first, figure7.get((first['case'], first['seed'])))
  # Figures 8-9 from the learner-alone runs (C) if there are any, else from B.
  case = 'C' if 'C' in learner_cases else learner_cases[0]
  runs = doc['cases'][case]['runs_detail']
  kept = [(r['seed'], r['brown_goal'], np.array(t)) for r, t in zip(runs, traces[case])
          if len(t)]
  if not kept:
    return None
  with outputs.atomic(os.path.join(out, 'figure8_9.csv'), newline='') as f:
    w = csv.writer(f)
    w.writerow(['case', 'seed', 'goal', 'learning_step'] + list(FIGURE8_LABELS))
    for seed, goal, trace in kept:
      for i, row in enumerate(trace):
        w.writerow([case, seed, goal, i + 1] + [f'{x:.5f}' for x in row])
  weight_figures.figures8_9(os.path.join(out, 'figure8.png'),
                            os.path.join(out, 'figure9.png'),
                            [t for _, _, t in kept], goal_names=[g for _, g, _ in kept],
                            seeds=[s for s, _, _ in kept])
  return '\n'.join(figure8_summary([t for _, _, t in kept]))


def write_figure7(out, result, record):
  """The learner's networks when it stopped observing, as text and picture, from its run's
  result and `observers.Figure7Networks` record (text only if it never stopped)."""
  from vimaxson_mj.reporting import plots
  head = f"case {result['case']}, seed {result['seed']}, "
  with outputs.atomic(os.path.join(out, 'figure7.txt')) as f:
    if record is None:
      f.write(head + f"the learner never stopped observing in {result['steps_run']} "
              'steps\n')
      return
    f.write(head + f"after {record['demonstrations']} observed pass(es), "
            f"{record['steps']} steps; matches docs/model.md: {result['figure7']}\n\n"
            f"{result['networks']}\n")
  with outputs.atomic(os.path.join(out, 'figure7.png'), 'wb') as f:
    imageio.imwrite(f, plots.network_panel(
        record['sequence'], record['interaction'], 480, 400,
        title=f"Figure 7: learner after observing (seed {result['seed']})"), format='png')
