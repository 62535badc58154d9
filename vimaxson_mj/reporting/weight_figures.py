"""Matplotlib figures for the paper's Figures 8-9 (the brown Policy weights).

`figures8_9` plots the 12 Policy Network weights from the brown sensors through the goal
that learns to approach brown, against learning time, as the median over seeds with a
25th-75th percentile band, on the Agg canvas (pyplot's global state is never touched).
"""

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from vimaxson_mj.reporting import figure_checks
from vimaxson_mj.reporting import figures

DPI = figures.DPI  # the resolution of Figure 10
SENSORS = ('BAL', 'BDL', 'BAR', 'BDR')
SENSOR_NAMES = ('Brown_Angle_Left', 'Brown_Distance_Left', 'Brown_Angle_Right',
                'Brown_Distance_Right')
OUTPUTS = (('TL', 'Turn_Left'), ('MF', 'Move_Forward'), ('TR', 'Turn_Right'))
# Angle sensors solid, distance sensors dashed; left blues, right oranges.
SENSOR_STYLES = (('#0a3d91', '-'), ('#4fa8e8', '--'), ('#c23b00', '-'), ('#f0a020', '--'))
FOOTNOTE = ('B brown; A angle; D distance; L left; R right; '
            'TL Turn_Left; MF Move_Forward; TR Turn_Right')


def _check_traces(traces, goal_names, seeds, split):
  """Validates the Figures 8-9 inputs and returns the traces as float arrays."""
  if not isinstance(traces, (list, tuple)) or not traces:
    raise ValueError('traces must be a non-empty list of (n, 12) arrays')
  if not (figure_checks.is_int(split) and split >= 1):
    raise ValueError(f'split must be a positive int, got {split!r}')
  arrays = []
  for i, trace in enumerate(traces):
    try:
      array = np.asarray(trace, dtype=float)
    except (TypeError, ValueError):
      raise ValueError(f'traces[{i}] is not a numeric array') from None
    if array.ndim != 2 or array.shape[1] != 12 or array.shape[0] < 1:
      raise ValueError(f'traces[{i}] must have shape (n >= 1, 12), got {array.shape}')
    if not np.all(np.isfinite(array)):
      raise ValueError(f'traces[{i}] holds a non-finite weight')
    arrays.append(array)
  for name, values in (('goal_names', goal_names), ('seeds', seeds)):
    if values is not None and (not isinstance(values, (list, tuple))
                               or len(values) != len(arrays)):
      raise ValueError(f'{name} must be None or a list with one entry per trace '
                       f'({len(arrays)})')
  if seeds is not None and not all(figure_checks.is_int(s) for s in seeds):
    raise ValueError(f'seeds must be ints, got {list(seeds)!r}')
  return arrays


def _percentiles(values, qs):
  """Per-column percentiles `qs` of (seeds, steps) `values`, ignoring NaNs (fast nanpercentile)."""
  ordered = np.sort(values, axis=0)  # NaNs last
  count = np.sum(np.isfinite(values), axis=0)
  columns = np.arange(values.shape[1])
  out = []
  for q in qs:
    position = q / 100 * (count - 1)
    low = np.floor(position).astype(int)
    high = np.minimum(low + 1, count - 1)
    frac = position - low
    out.append(ordered[low, columns] * (1 - frac) + ordered[high, columns] * frac)
  return out


def weights_figure(arrays, first, last, figure_name, who):
  """One of Figures 8-9: learning steps `first`..`last` in three panels.

  Args:
    arrays: the checked traces, one (n, 12) array of Figure 8 weights per seed.
    first, last: the learning steps the figure spans (1-based, inclusive).
    figure_name: the title's name ('Figure 8').
    who: what the traces are of, for the subtitle.

  Returns:
    The matplotlib Figure (not saved).
  """
  width, height = 10.0, 4.2
  fig = Figure(figsize=(width, height), dpi=DPI)
  FigureCanvasAgg(fig)
  axes = fig.subplots(1, 3, sharey=True, gridspec_kw=dict(
      left=0.6 / width, right=1 - 0.15 / width, bottom=1.05 / height,
      top=1 - 0.95 / height, wspace=0.08))
  steps = np.arange(first, last + 1)
  lengths = np.array([len(a) for a in arrays])
  reach = int(np.sum(lengths >= last))
  # Weights at each step, NaN where a seed's trace has ended.
  stack = np.full((len(arrays), len(steps), 12), np.nan)
  for i, a in enumerate(arrays):
    part = a[first - 1:last]
    stack[i, :len(part)] = part
  alive = np.sum(np.isfinite(stack[:, :, 0]), axis=0) > 0
  for out, ax in enumerate(axes):
    short, long_name = OUTPUTS[out]
    for s, (colour, style) in enumerate(SENSOR_STYLES):
      k = 4 * out + s
      values = stack[:, alive, k]
      x = steps[alive]
      if len(arrays) == 1:
        ax.plot(x, values[0], color=colour, ls=style, lw=1.4,
                label=f'{SENSORS[s]} ({SENSOR_NAMES[s]})')
      else:
        low, mid, high = _percentiles(values, (25, 50, 75))
        ax.fill_between(x, low, high, color=colour, alpha=0.15, lw=0)
        ax.plot(x, mid, color=colour, ls=style, lw=1.4,
                label=f'{SENSORS[s]} ({SENSOR_NAMES[s]})')
    ax.set_title(f'to {long_name} ({short}): connections {4 * out}-{4 * out + 3}',
                 fontsize=9)
    ax.set_xlim(first, last) if last > first else ax.set_xlim(first - 0.5, last + 0.5)
    ax.set_ylim(-1.05, 1.05)
    ax.axhline(0, color='#999999', lw=0.6, zorder=0)
    ax.grid(True, color='#e5e5e5', lw=0.6)
    ax.set_xlabel('learning step', fontsize=8)
    ax.tick_params(labelsize=7)
  axes[0].set_ylabel('weight', fontsize=8)
  if len(arrays) == 1:
    detail = who
  else:
    detail = (f'median of the {len(arrays)} seeds that reach each step, band 25th-75th '
              f'percentile; {reach} of {len(arrays)} seeds reach step {last}')
  fig.text(0.5, 1 - 0.08 / height, f'{figure_name}: learning steps {first}-{last}',
           ha='center', va='top', fontsize=11, fontweight='bold')
  fig.text(0.5, 1 - 0.33 / height, 'Policy Network weights from the brown sensors '
           'through the goal that learns to approach brown\n' + detail,
           ha='center', va='top', fontsize=8, linespacing=1.4)
  handles, labels = axes[0].get_legend_handles_labels()
  fig.legend(handles, labels, loc='lower center', ncol=4, fontsize=8, frameon=False,
             bbox_to_anchor=(0.5, 0.24 / height), borderaxespad=0, handlelength=3)
  fig.text(0.5, 0.06 / height, FOOTNOTE + '.  Learning step: a step with that goal '
           'active and brown in view.', ha='center', va='bottom', fontsize=7,
           color='#444444')
  return fig


def figures8_9(path8, path9, traces, goal_names=None, seeds=None, split=250):
  """Draws the paper's Figures 8 and 9 (brown Policy weights) as PNGs.

  `traces` holds one (n_i, 12) array per seed: row t is the 12 weights after
  learning step t + 1, connection k from sensor k % 4 (BAL, BDL, BAR, BDR) to
  output k // 4 (TL, MF, TR). Figure 8 spans learning steps 1..split and Figure 9
  split+1..max n_i. Returns (path8, path9), path9 None when no trace exceeds `split`.
  """
  arrays = _check_traces(traces, goal_names, seeds, split)
  out8 = figure_checks.png_path(path8, 'Figure 8')
  longest = max(len(a) for a in arrays)
  out9 = figure_checks.png_path(path9, 'Figure 9') if longest > split else None
  if len(arrays) == 1:
    parts = []
    if seeds is not None:
      parts.append(f'seed {seeds[0]}')
    if goal_names is not None:
      parts.append(f'goal {goal_names[0]}')
    who = ', '.join(parts or ['one seed']) + f', {longest} learning steps recorded'
  else:
    who = ''
  figures.save(weights_figure(arrays, 1, split, 'Figure 8', who), out8)
  if out9 is None:
    return path8, None
  figures.save(weights_figure(arrays, split + 1, longest, 'Figure 9', who), out9)
  return path8, path9
