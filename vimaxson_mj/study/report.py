"""A study's report: per point and case a row of metrics, ratios of time to build, plots.

`finish` writes results.parquet (with pyarrow), one PNG per swept parameter and plotted
metric (means with 95% intervals per case) and report.md into the study's folder.
"""

import collections
import os

import numpy as np

from vimaxson_mj.infra import outputs
from vimaxson_mj.reporting import stats
from vimaxson_mj.study import table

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



def _ci(values, digits=1):
  """'mean [low, high]' of the values that are not None."""
  mean, lo, hi = stats.mean_ci(values)
  if np.isnan(lo):
    return stats.fmt(mean, digits)
  return f'{stats.fmt(mean, digits)} [{stats.fmt(lo, digits)}, {stats.fmt(hi, digits)}]'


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
          parts.append(f'{case}/A = {stats.fmt(ratio, 2)} (95% CI {stats.fmt(lo, 2)}-'
                       f'{stats.fmt(hi, 2)}{one})')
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
  from vimaxson_mj.reporting import plots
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


def markdown(study, rows, plots, elapsed=None):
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
  lines += [f'Preset: {study.preset} (docs/presets.md). Fixed parameters: '
            + ', '.join(f'{n}={v}' for n, v in fixed.items()), '']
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
  table.write_parquet(rows, os.path.join(study.output, 'results.parquet'))
  paths = plot(study, rows, study.output) if plots else []
  text = markdown(study, rows, paths, elapsed)
  outputs.write_text(os.path.join(study.output, 'report.md'), text)
  return text
