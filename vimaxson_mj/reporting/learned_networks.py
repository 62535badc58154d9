"""The tables and figures of docs/learned-networks.md, written from the records.

`write(records, page)` reads ``wall.json``, ``phases.json`` and ``robustness.json``
(``python -m tasks.learned_networks ...``) from the folder `records`, draws the figures
into ``docs/learned-networks/`` beside the page, and rewrites every generated block of
the page (between ``<!-- generated: learned-networks NAME -->`` and ``<!-- end
generated -->``, the markers of ``python -m tasks.report``, which fills the same blocks
from `blocks` and checks them in CI); the prose around them is left as it is. No number
on the page is typed by hand.
"""

import json
import os
import re

import numpy as np

from vimaxson_mj.experiments import learned_networks as ln
from vimaxson_mj.infra import outputs
from vimaxson_mj.reporting import stats

BLOCK = re.compile(r'(<!-- generated: learned-networks (?P<name>[\w-]+) -->\n)(?P<body>.*?)'
                   r'(<!-- end generated -->)', re.S)
WALL_ROWS = ([f'Seen_{a}' for a in ln.WALL_INTERACTIONS]
             + [f'Teacher_{d}' for d in ln.WALL_STATES])


def load(folder, name):
  """The record `name`.json in `folder`, or None when there is none."""
  path = os.path.join(folder, f'{name}.json')
  if not os.path.exists(path):
    return None
  with open(path) as f:
    return json.load(f)


def wilson(k, n):
  """'k/n [low, high]': the Wilson 95% interval of a proportion (scipy)."""
  if n == 0:
    return '-'
  from scipy import stats as sps
  ci = sps.binomtest(int(k), int(n)).proportion_ci(method='wilson')
  return f'{k}/{n} [{ci.low:.2f}, {ci.high:.2f}]'


def mean_ci(values, digits=1):
  """'mean [low, high]' of the finite values (Student's t), '-' when there are none."""
  x = [v for v in values if v is not None]
  if not x:
    return '-'
  if len(x) == 1:
    return f'{x[0]:.{digits}f} (n=1)'
  m, lo, hi = stats.mean_ci(x)
  return f'{m:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}] (n={len(x)})'


def provenance_line(doc):
  """One line: the command, the date, the commit and the CPU of a record."""
  p = doc['platform']
  return (f'Record: `{doc["command"]}` ({doc["date"]}, commit `{str(doc["commit"])[:12]}`, '
          f'{p["cpu"]}, numpy {p["numpy"]}, MuJoCo {p["mujoco"]}).')


def table(header, rows):
  """A markdown table."""
  out = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
  out += ['| ' + ' | '.join(str(c) for c in row) + ' |' for row in rows]
  return '\n'.join(out)


def phases_tables(doc):
  """{block: markdown} of the phase-length record."""
  lengths = [str(n) for n in doc['settings']['lengths']]
  runs = doc['runs']
  n = len(runs)
  summary = []
  for length in lengths:
    at = [r['lengths'][length] for r in runs]
    summary.append((length, wilson(sum(s['wall_rows_right'] for s in at), n),
                    wilson(sum(s['no_wrong_row'] for s in at), n),
                    f'{np.mean([s["rows_right"] for s in at]):.1f}',
                    f'{np.mean([s["rows_wrong"] for s in at]):.1f}'))
  per_row = []
  for row in WALL_ROWS:
    per_row.append([f'`{row}`'] + [
        f'{sum(r["lengths"][length]["rows"][row] == "right" for r in runs)}/{n}'
        for length in lengths])
  default = str(ln.Settings().phase_steps)
  det = detection_table(doc, default if default in lengths else lengths[-1])
  return {
      'phases-summary': table(['phase (steps)', 'wall rows = innate', 'no wrong row',
                               'rows = innate (mean, of all)', 'wrong rows (mean)'],
                              summary) + '\n\n' + provenance_line(doc),
      'phases-rows': table(['connection'] + [f'{k} steps' for k in lengths], per_row),
      'detection': det}


def detection_table(doc, length):
  """The learned Detection Network against the innate rule, per situation, 10 seeds."""
  runs = [r['lengths'][length]['detection'] for r in doc['runs']]
  labels = sorted({k for d in runs for k in d['steps']},
                  key=lambda k: -sum(d['steps'].get(k, 0) for d in runs))
  rows = []
  for label in labels:
    steps = sum(d['steps'].get(label, 0) for d in runs)
    same = sum(d['same'].get(label, 0) for d in runs)
    seeds = sum(d['steps'].get(label, 0) > 0 and d['same'].get(label, 0) == d['steps'][label]
                for d in runs)
    seen = sum(d['steps'].get(label, 0) > 0 for d in runs)
    rows.append((label, steps, f'{same / steps:.3f}', f'{seeds}/{seen}'))
  innate = list(reversed(ln.nodes_lib.DETECTION_KINDS))
  order = sum(d['order'] == innate for d in runs)
  departs = {}
  for d in runs:
    for k, v in d['departs'].items():
      departs[k] = departs.get(k, 0) + v
  top = sorted(departs.items(), key=lambda kv: -kv[1])[:6]
  return (table(['situation felt', 'steps (all seeds)', 'same node as innate',
                 'seeds agreeing on every step'], rows)
          + f'\n\nLearned order of the kinds equals the innate Carry_Bump > Holding > '
            f'Touching in {order}/{len(runs)} seeds (phase of {length} steps).'
          + '\n\nWhere it departs (innate -> learned, steps over all seeds): '
          + ('; '.join(f'`{k}` {v}' for k, v in top) or 'nowhere') + '.')


def wall_tables(doc):
  """{block: markdown} of the wall record: B and C, innate and learned."""
  rows = []
  for case in ('B', 'C'):
    for kind in ln.MODEL_NETWORKS:
      runs = [r for r in doc['runs'] if r['case'] == case and r['model_networks'] == kind]
      if not runs:
        continue
      n = len(runs)
      rows.append((case, kind, wilson(sum(bool(r['figure7_first_pass']) for r in runs), n),
                   wilson(sum(r['steps'] is not None for r in runs), n),
                   wilson(sum(bool(r['complete']) for r in runs), n),
                   mean_ci([r['steps'] for r in runs]),
                   mean_ci([r['straightness'] for r in runs], 2)))
  same = [(r['case'], r['seed']) for r in doc['runs'] if r['model_networks'] == 'learned'
          and r['phase']['wall_rows_right']]
  twins = 0
  for case, seed in same:
    a = [r for r in doc['runs'] if (r['case'], r['seed']) == (case, seed)]
    if len(a) == 2 and a[0]['steps_run'] == a[1]['steps_run'] and a[0]['steps'] == a[1]['steps']:
      twins += 1
  learned = [r for r in doc['runs'] if r['model_networks'] == 'learned']
  note = (f'\n\nLearned runs whose wall rows equal the innate ones: {len(same)}/{len(learned)}; '
          f'of these, {twins} ran step for step as the innate run of the same case and seed.')
  return {'wall': table(['case', 'Model Networks', 'Figure 7 after one pass', 'finished',
                         'complete wall', 'steps (finished; mean [95% CI])',
                         'straightness (agent diameters)'], rows)
          + note + '\n\n' + provenance_line(doc)}


def robustness_tables(docs):
  """{block: markdown} of the robustness records (their runs pooled by variant)."""
  rows = []
  every = [r for doc in docs for r in doc['runs']]
  names = list(dict.fromkeys(r['variant'] for r in every))
  for name in names:
    runs = [r for r in every if r['variant'] == name]
    n = len(runs)
    failing = {}
    for r in runs:
      for row in WALL_ROWS:
        if r['phase']['rows'][row] != 'right':
          failing[row] = failing.get(row, 0) + 1
    worst = ', '.join(f'`{k}` {v}' for k, v in sorted(failing.items(), key=lambda kv: -kv[1])
                      [:4]) or 'none'
    rows.append((name, wilson(sum(r['phase']['wall_rows_right'] for r in runs), n),
                 f'{np.mean([r["phase"]["rows_right"] for r in runs]):.1f}',
                 f'{np.mean([r["phase"]["rows_empty"] for r in runs]):.1f}',
                 f'{np.mean([r["phase"]["rows_wrong"] for r in runs]):.1f}',
                 f'{np.mean([r["phase"]["seen_steps"] / r["phase"]["steps"] for r in runs]):.2f}',
                 wilson(sum(bool(r['first_pass']['figure7_first_pass']) for r in runs), n),
                 worst))
  return {'robustness': table(['variant', 'wall rows = innate', 'rows = innate (mean)',
                               'empty rows (mean)', 'wrong rows (mean)',
                               'partner in view (fraction of steps)',
                               'Figure 7 after one pass (case B)',
                               'wall rows not innate (seeds)'], rows)
          + ''.join('\n\n' + provenance_line(doc) for doc in docs)}


def figure_phase_lengths(doc, path):
  """Per wall connection, the seeds whose learned row equals the innate, by phase length."""
  import matplotlib
  matplotlib.use('Agg')
  from matplotlib import pyplot as plt
  lengths = doc['settings']['lengths']
  runs = doc['runs']
  fig, ax = plt.subplots(figsize=(7.5, 4.5))
  for k, row in enumerate(WALL_ROWS):
    y = [np.mean([r['lengths'][str(n)]['rows'][row] == 'right' for r in runs])
         for n in lengths]
    ax.plot(lengths, y, marker='o', ls='-' if row.startswith('Teacher') else '--',
            label=row, color=matplotlib.colormaps['tab20'](k))
  y = [np.mean([r['lengths'][str(n)]['wall_rows_right'] for r in runs]) for n in lengths]
  ax.plot(lengths, y, color='k', lw=3, label='all wall rows')
  ax.axvline(ln.Settings().phase_steps, color='grey', ls=':', label='default phase')
  ax.set_xscale('log')
  ax.set_xticks(lengths, [str(n) for n in lengths])
  ax.minorticks_off()
  ax.set_xlabel('phase length (control steps)')
  ax.set_ylabel(f'fraction of {len(runs)} seeds: learned row = innate')
  ax.set_ylim(-0.03, 1.03)
  ax.legend(fontsize=6, ncol=2, loc='lower right')
  fig.tight_layout()
  with outputs.atomic(path, 'wb') as f:
    fig.savefig(f, format='png', dpi=120)
  plt.close(fig)


def blocks(folder):
  """{block name: markdown} of every record in `folder` (a block whose record is missing
  is not in it)."""
  out = {}
  phases = load(folder, 'phases')
  if phases:
    out.update(phases_tables(phases))
  wall_doc = load(folder, 'wall')
  if wall_doc:
    out.update(wall_tables(wall_doc))
  docs = [d for d in (load(folder, 'robustness'), load(folder, 'robustness-teacher')) if d]
  if docs:
    out.update(robustness_tables(docs))
  return out


def write(folder, page):
  """Draws the figures and rewrites the page's generated blocks; returns what it did."""
  done = []
  figures = os.path.join(os.path.dirname(page), 'learned-networks')
  phases = load(folder, 'phases')
  if phases:
    os.makedirs(figures, exist_ok=True)
    figure_phase_lengths(phases, os.path.join(figures, 'phase-length.png'))
    done.append(f'figure {figures}/phase-length.png')
  tables = blocks(folder)
  with open(page) as f:
    text = f.read()

  def fill(m):
    name = m.group('name')
    if name not in tables:
      return m.group(0)
    done.append(f'table {name}')
    return m.group(1) + tables[name] + '\n' + m.group(4)

  outputs.write_text(page, BLOCK.sub(fill, text))
  return done + [f'page {page} rewritten']
