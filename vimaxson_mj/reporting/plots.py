"""Matplotlib plots sized in pixels: the learner's networks and the studies' bar charts.

`network_panel` draws the Sequence and Interaction Networks as in Figure 7 of
Crabbe & Dyer, into an RGB array (for figure7.png and the video's side panel);
`bar_chart` writes a study's means with error bars to a PNG. Figures are drawn
on the Agg canvas at 72 dpi, so a point is a pixel; pyplot is never touched.
"""

import math
import numbers
import textwrap

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from PIL import Image

from vimaxson_mj.infra import outputs

DPI = 72                 # one point is one pixel
DARK = '#1e1e1e'
BAR = '#1f77b4'          # matplotlib's tab:blue
BAR_EDGE = '#144678'
GRID = '#e1e1e1'
PANEL_BACKGROUND = '#fafaf6'
POSITIVE = (30 / 255, 90 / 255, 200 / 255)
NEGATIVE = (200 / 255, 50 / 255, 40 / 255)
DOT = 2.5                # node radius, pixels
LINE_SPACING = 1.2       # a text line's height, in font sizes


def _check_size(width, height):
  """Raises ValueError unless width and height are positive integers."""
  for name, value in (('width', width), ('height', height)):
    if (not isinstance(value, numbers.Integral) or isinstance(value, bool)
        or value <= 0):
      raise ValueError(f'{name} must be a positive integer, got {value!r}')


def _figure(width, height, facecolor='white', layout=None):
  """A Figure of width x height pixels on the Agg canvas."""
  # Half a pixel more, because Agg truncates the figure's size to whole pixels.
  fig = Figure(figsize=((width + 0.5) / DPI, (height + 0.5) / DPI), dpi=DPI,
               facecolor=facecolor, layout=layout)
  FigureCanvasAgg(fig)
  return fig


def _pixels(fig):
  """The drawn figure as a (height, width, 3) uint8 array."""
  fig.canvas.draw()
  return np.array(fig.canvas.buffer_rgba())[..., :3]


def _text_width(fig, text, size):
  """The width in pixels of `text` at font `size`."""
  renderer = fig.canvas.get_renderer()
  width, _, _ = renderer.get_text_width_height_descent(
      text, FontProperties(size=size), ismath=False)
  return width


# ---- the learner's networks (Figure 7) ----------------------------------------------

def _check_connections(connections, name):
  """Returns `connections` as a list of (str, str, float), or raises ValueError."""
  result = []
  for i, entry in enumerate(connections):
    try:
      source, target, weight = entry
    except (TypeError, ValueError):
      raise ValueError(f'{name}[{i}] must be (detection, node, weight), '
                       f'got {entry!r}') from None
    try:
      weight = float(weight)
    except (TypeError, ValueError):
      raise ValueError(f'{name}[{i}] weight must be a number, got {weight!r}') from None
    if not math.isfinite(weight):
      raise ValueError(f'{name}[{i}] weight is not finite: {weight!r}')
    result.append((str(source), str(target), weight))
  return result


def _rows(names, top, bottom):
  """{name: row centre} for `names` (repeats dropped) evenly spaced in [top, bottom]."""
  names = list(dict.fromkeys(names))
  step = (bottom - top) / max(len(names), 1)
  return {n: top + (i + 0.5) * step for i, n in enumerate(names)}


def _name_size(fig, columns, available, rows, room):
  """The largest font size (<= 14 px) at which the columns fit across and down."""
  widths = [max((_text_width(fig, n, 10) / 10 for n in names), default=0)
            for names in columns]
  size = min(14, available / max(sum(widths), 1e-9), room / (rows * LINE_SPACING * 1.3))
  size = math.floor(size) if size >= 1 else size
  return size, [w * size for w in widths]


def _links(ax, connections, source_x, source_y, target_x, target_y, biggest):
  """One line per non-zero weight: blue positive, red negative, bolder if larger."""
  segments, colours, widths = [], [], []
  for source, target, weight in connections:
    if weight == 0:
      continue
    strength = abs(weight) / biggest
    segments.append([(source_x, source_y[source]), (target_x, target_y[target])])
    colours.append((POSITIVE if weight > 0 else NEGATIVE) + ((70 + 185 * strength) / 255,))
    widths.append(0.6 + 2.4 * strength)
  ax.add_collection(LineCollection(segments, colors=colours, linewidths=widths,
                                   capstyle='round'))


def _title(ax, title, width, height, margin):
  """Draws `title` centred at the top, shrunk to fit; returns the y below it."""
  size = float(np.clip(min(width / 16, height / 20), 9, 20))
  text_width = _text_width(ax.figure, title, size)
  size = min(size, size * (width - 2 * margin) / max(text_width, 1))
  ax.text(width / 2, margin, title, size=size, color=DARK, ha='center', va='top')
  return margin + LINE_SPACING * size + margin


def network_panel(sequence, interaction, width, height, title='Learner networks'):
  """The Sequence (detection -> goal) and Interaction (detection -> interaction) nets.

  The image of `network_panel_boxes`, without its node boxes.

  Args:
    sequence: (detection_name, goal_name, weight) connections.
    interaction: (detection_name, interaction_name, weight) connections.
    width: Panel width in pixels.
    height: Panel height in pixels.
    title: Heading drawn at the top.

  Returns:
    A (height, width, 3) uint8 array: goal nodes on the left, detection nodes in the
    middle, interaction nodes on the right, one line per non-zero weight (thicker and
    more opaque for larger |weight|; blue positive, red negative).
  """
  return network_panel_boxes(sequence, interaction, width, height, title)[0]


def network_panel_boxes(sequence, interaction, width, height, title='Learner networks'):
  """`network_panel`'s image and where each node is drawn, so a video can mark nodes.

  Returns:
    (image, boxes): the (height, width, 3) uint8 panel and {(column, name): (left, top,
    right, bottom)} in pixels, column 'goal', 'detection' or 'interaction', each box
    around the node's name and dots.
  """
  _check_size(width, height)
  sequence = _check_connections(sequence, 'sequence')
  interaction = _check_connections(interaction, 'interaction')
  fig = _figure(width, height, PANEL_BACKGROUND)
  ax = fig.add_axes((0, 0, 1, 1), xlim=(0, width), ylim=(height, 0))
  ax.set_axis_off()
  margin = max(3, int(min(width, height) * 0.02))
  top = _title(ax, str(title), width, height, margin)
  pairs = sequence + interaction
  if not pairs:
    ax.text(width / 2, (top + height) / 2, 'no connections yet', color='#6e6e6e',
            size=float(np.clip(width / 22, 8, 16)), ha='center', va='center')
    return _pixels(fig), {}
  header_size = float(np.clip(min(width / 24, height / 30), 7, 13))
  headers_y, top = top, top + LINE_SPACING * header_size + margin
  bottom = height - margin
  det_y = _rows([d for d, _, _ in pairs], top, bottom)
  goal_y = _rows([g for _, g, _ in sequence], top, bottom)
  out_y = _rows([o for _, o, _ in interaction], top, bottom)

  columns = (goal_y, det_y, out_y)
  available = width - 2 * margin - 8 * DOT - 0.2 * width
  size, widths = _name_size(fig, columns, available, max(map(len, columns)),
                            bottom - top)
  goal_right = margin + widths[0]                     # goal names end here,
  goal_dot = goal_right + 2 * DOT                     # their dots,
  out_dot = width - margin - widths[2] - 2 * DOT      # interaction dots,
  centre = (goal_dot + out_dot) / 2                   # detection names' centre,
  det_left = centre - widths[1] / 2 - 2 * DOT         # detection left dots,
  det_right = centre + widths[1] / 2 + 2 * DOT        # detection right dots.

  for text, x in (('Sequence', (goal_dot + det_left) / 2), ('Detection', centre),
                  ('Interaction', (det_right + out_dot) / 2)):
    ax.text(x, headers_y, text, size=header_size, color='#646464', ha='center',
            va='top')
  biggest = max((abs(w) for _, _, w in pairs if w != 0), default=1.0)
  _links(ax, sequence, det_left, det_y, goal_dot, goal_y, biggest)
  _links(ax, interaction, det_right, det_y, out_dot, out_y, biggest)
  dots = []
  for names, xs, x, align in ((goal_y, [goal_dot], goal_right, 'right'),
                              (det_y, [det_left, det_right], centre, 'center'),
                              (out_y, [out_dot], out_dot + 2 * DOT, 'left')):
    for name, y in names.items():
      ax.text(x, y, name, size=size, color=DARK, ha=align, va='center')
      dots += [(dot_x, y) for dot_x in xs]
  ax.scatter(*zip(*dots), s=(2 * DOT) ** 2, c=DARK, linewidths=0, zorder=3)
  half = 0.75 * size                                  # half a name's line, pixels
  spans = {'goal': (margin, goal_dot + 2 * DOT), 'detection': (det_left - 2 * DOT,
                                                               det_right + 2 * DOT),
           'interaction': (out_dot - 2 * DOT, width - margin)}
  boxes = {(column, name): (spans[column][0], y - half, spans[column][1], y + half)
           for column, names in (('goal', goal_y), ('detection', det_y),
                                 ('interaction', out_y)) for name, y in names.items()}
  return _pixels(fig), boxes


# ---- study bar charts ---------------------------------------------------------------

def _check_bars(labels, values, errors):
  """(labels, values, errors) as a list of str and float arrays, or ValueError."""
  labels = [str(l) for l in labels]
  if not labels:
    raise ValueError('labels is empty: need at least one bar')
  values = np.asarray(values, dtype=float)
  if values.ndim != 1 or len(values) != len(labels):
    raise ValueError(f'values must be 1-D with one per label: {len(labels)} labels, '
                     f'values shape {values.shape}')
  if not np.all(np.isfinite(values)):
    raise ValueError('values has non-finite entries')
  if errors is not None:
    errors = np.asarray(errors, dtype=float)
    if errors.shape != values.shape:
      raise ValueError(f'errors must have one per label: {len(labels)} labels, '
                       f'errors shape {errors.shape}')
    if not np.all(np.isfinite(errors)) or np.any(errors < 0):
      raise ValueError('errors must be finite and non-negative')
  return labels, values, errors


def bar_chart(path, labels, values, errors=None, title='', ylabel='', width=600,
              height=400):
  """Writes a PNG bar chart with optional symmetric error bars; returns `path`.

  Args:
    path: Where to write the PNG.
    labels: One name per bar.
    values: One height per bar.
    errors: Optional half-width per bar (non-negative), drawn as capped bars.
    title: Heading above the chart, wrapped to the width.
    ylabel: Label of the value axis.
    width: Image width in pixels.
    height: Image height in pixels.
  """
  _check_size(width, height)
  labels, values, errors = _check_bars(labels, values, errors)
  outputs.check(path, 'bar chart')
  size = float(np.clip(min(width, height * 1.5) / 600 * 12, 8, 16))
  fig = _figure(width, height, layout='constrained')
  ax = fig.add_subplot()
  x = np.arange(len(labels))
  ax.bar(x, values, width=0.6, color=BAR, edgecolor=BAR_EDGE, linewidth=1)
  shown = errors > 0 if errors is not None else np.zeros(len(x), bool)
  if shown.any():                  # a zero error draws nothing, not a flat cap
    ax.errorbar(x[shown], values[shown], yerr=errors[shown], fmt='none', ecolor=DARK,
                elinewidth=1, capthick=1, capsize=min(0.12 * width / len(x), 15))
  ax.set_xticks(x, labels, size=size)
  ax.tick_params(axis='y', labelsize=size)
  ax.set_xlim(-0.5, len(labels) - 0.5)
  ax.set_ylabel(ylabel, size=size)
  if title:
    chars = max(10, int(width / (0.55 * 1.3 * size)))
    ax.set_title(textwrap.fill(str(title), chars), size=1.3 * size)
  ax.yaxis.grid(True, color=GRID)
  ax.set_axisbelow(True)
  ax.spines[['top', 'right']].set_visible(False)
  with outputs.atomic(path, 'wb') as f:
    Image.fromarray(_pixels(fig), 'RGB').save(f, format='PNG')
  return path
