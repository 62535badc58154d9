"""Matplotlib figure for the paper: Figure 10 (the walls; Figures 8-9 in `weight_figures`).

`figure10` draws the finished walls of cases A, B and C from the run records'
geometry (disc positions, colours and kinds), not from a render. Figures are
`matplotlib.figure.Figure` objects drawn on the Agg canvas; pyplot's global state is
never touched.
"""

import textwrap

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from vimaxson_mj.reporting import figure_checks
from vimaxson_mj.infra import outputs

DPI = 150
CASE_TITLES = {'A': 'A: teacher alone', 'B': 'B: teacher and learner',
               'C': 'C: learner alone'}
CASE_WHO = {'A': 'the teacher alone', 'B': 'the teacher and the learner',
            'C': 'the learner alone'}
COLOURS = {'red': '#d62728', 'green': '#2ca02c', 'brown': '#8c564b',
           'blue': '#1f77b4', 'yellow': '#e8c500', None: '#bdbdbd'}
KINDS = ('material', 'marker', 'food', 'water', 'sharp')
WALL_EDGE = '#111111'       # the dark edge of a disc in the wall
MISPLACED_EDGE = '#ff00ff'  # the dashed edge of a green disc left off the wall
MARKER_RING = 1.6           # an end marker's ring radius, in disc radii

_PANEL_KEYS = ('case', 'seed', 'steps', 'complete', 'straightness', 'misplaced_drops',
               'arena_half_size', 'disc_radius', 'agent_radius', 'ends', 'wall_xy',
               'final_discs')

def _check_panel(i, panel):
  """Validates one run record for Figure 10 and returns it normalised."""
  where = f'panels[{i}]'
  if not isinstance(panel, dict):
    raise ValueError(f'{where} must be a dict (a run record), got {type(panel).__name__}')
  missing = [k for k in _PANEL_KEYS if k not in panel]
  if missing:
    raise ValueError(f'{where} lacks {", ".join(missing)}')
  if panel['case'] not in CASE_TITLES:
    raise ValueError(f"{where}: case must be 'A', 'B' or 'C', got {panel['case']!r}")
  if not figure_checks.is_int(panel['seed']):
    raise ValueError(f"{where}: seed must be an int, got {panel['seed']!r}")
  if panel['steps'] is not None and not (figure_checks.is_int(panel['steps']) and panel['steps'] >= 0):
    raise ValueError(f"{where}: steps must be a non-negative int or None, "
                     f"got {panel['steps']!r}")
  if not isinstance(panel['complete'], (bool, np.bool_)):
    raise ValueError(f"{where}: complete must be a bool, got {panel['complete']!r}")
  if panel['straightness'] is not None and not (
      figure_checks.is_real(panel['straightness']) and panel['straightness'] >= 0):
    raise ValueError(f"{where}: straightness must be a non-negative number or None, "
                     f"got {panel['straightness']!r}")
  if not (figure_checks.is_int(panel['misplaced_drops']) and panel['misplaced_drops'] >= 0):
    raise ValueError(f"{where}: misplaced_drops must be a non-negative int, "
                     f"got {panel['misplaced_drops']!r}")
  for key in ('arena_half_size', 'disc_radius', 'agent_radius'):
    if not (figure_checks.is_real(panel[key]) and panel[key] > 0):
      raise ValueError(f'{where}: {key} must be a positive number, got {panel[key]!r}')
  half = float(panel['arena_half_size'])
  ends = figure_checks.points(panel['ends'], f'{where}: ends', count=2)
  wall = figure_checks.points(panel['wall_xy'], f'{where}: wall_xy')
  if not isinstance(panel['final_discs'], (list, tuple)):
    raise ValueError(f'{where}: final_discs must be a list of [x, y, colour, kind], '
                     f"got {type(panel['final_discs']).__name__}")
  discs = []
  for j, disc in enumerate(panel['final_discs']):
    if not isinstance(disc, (list, tuple)) or len(disc) != 4:
      raise ValueError(f'{where}: final_discs[{j}] must be [x, y, colour, kind], '
                       f'got {disc!r}')
    x, y, colour, kind = disc
    if not (figure_checks.is_real(x) and figure_checks.is_real(y)):
      raise ValueError(f'{where}: final_discs[{j}] has a bad position {x!r}, {y!r}')
    if colour not in COLOURS:
      raise ValueError(f'{where}: final_discs[{j}] has unknown colour {colour!r}')
    if kind not in KINDS:
      raise ValueError(f'{where}: final_discs[{j}] has unknown kind {kind!r}')
    discs.append((float(x), float(y), colour, kind))
  outside = [f'{n} {p.tolist()}' for n, p in
             [('ends', e) for e in ends] + [('wall_xy', w) for w in wall]
             if np.any(np.abs(p) > half + 1e-9)]
  if outside:
    raise ValueError(f'{where}: {outside[0]} lies outside the arena [-{half}, {half}]^2')
  return dict(panel, ends=ends, wall_xy=wall, final_discs=discs,
              arena_half_size=half, disc_radius=float(panel['disc_radius']),
              agent_radius=float(panel['agent_radius']))


def _subtitle(panel):
  """The two lines under a Figure 10 panel's title."""
  steps = 'not finished' if panel['steps'] is None else f"{panel['steps']} steps"
  done = 'complete' if panel['complete'] else 'incomplete'
  s = panel['straightness']
  straight = ('straightness n/a' if s is None
              else f'straightness {s:.2f} agent diameters')
  n = panel['misplaced_drops']
  drops = f"{n} misplaced drop{'' if n == 1 else 's'}"
  return f"seed {panel['seed']}: {steps}, {done}\n{straight}, {drops}"


def _near(point, points, tolerance):
  """Index of the point in `points` nearest `point` if within `tolerance`, else None."""
  if not len(points):
    return None
  d = np.hypot(*(np.asarray(points) - point).T)
  k = int(np.argmin(d))
  return k if d[k] <= tolerance else None


def _draw_panel(ax, panel, side):
  """Draws one run's arena, discs, wall and end markers on `ax`, `side` inches wide."""
  h, r = panel['arena_half_size'], panel['disc_radius']
  ends, wall = panel['ends'], panel['wall_xy']
  tol = r  # a final disc within one radius of a wall slot or an end is that disc
  ax.set_xlim(-h, h)
  ax.set_ylim(-h, h)
  ax.set_aspect('equal')
  ax.set_facecolor('#f7f5ee')
  ax.set_xticks([])
  ax.set_yticks([])
  for spine in ax.spines.values():
    spine.set_linewidth(1.5)
    spine.set_color('#555555')
  ax.plot(ends[:, 0], ends[:, 1], ls=(0, (4, 3)), lw=0.8, color='#8a8a8a', zorder=1)

  wall_colour = ['green'] * len(wall)
  for x, y, colour, kind in panel['final_discs']:
    if kind == 'marker' and _near((x, y), ends, tol) is not None:
      continue  # drawn below as a labelled end
    slot = _near((x, y), wall, tol) if kind == 'material' else None
    if slot is not None:
      wall_colour[slot] = colour
      continue
    if kind == 'marker':
      _ring(ax, (x, y), r, colour)
      continue
    misplaced = kind == 'material' and colour == 'green'
    face = COLOURS[colour]
    if misplaced:
      ax.add_patch(Circle((x, y), r, facecolor=face, edgecolor=MISPLACED_EDGE, lw=1.8,
                          ls=(0, (2, 1)), zorder=3))
    elif kind == 'material':
      ax.add_patch(Circle((x, y), r, facecolor=face, edgecolor='none', zorder=2))
    else:  # food, water, sharp: lighter, with an edge in their colour
      ax.add_patch(Circle((x, y), r, facecolor=face, alpha=0.45, edgecolor=face,
                          lw=0.8, zorder=2))

  if len(wall) > 1:
    ax.plot(wall[:, 0], wall[:, 1], lw=0.8, color=WALL_EDGE, zorder=4)
  for (x, y), colour in zip(wall, wall_colour):
    ax.add_patch(Circle((x, y), r, facecolor=COLOURS[colour], edgecolor=WALL_EDGE,
                        lw=1.2, zorder=3))

  centre = ends.mean(axis=0)
  offset = MARKER_RING * r / (2 * h) * side * 72 + 6  # points from centre past the ring
  for (x, y), colour, name in zip(ends, ('brown', 'green'), ('brown end', 'green end')):
    _ring(ax, (x, y), r, colour)
    away = np.array([x, y]) - centre
    norm = np.linalg.norm(away)
    away = away / norm if norm > 0 else np.array([0.0, 1.0])
    ax.annotate(name, (x, y), xytext=tuple(offset * away), textcoords='offset points',
                ha='left' if away[0] > 0.3 else 'right' if away[0] < -0.3 else 'center',
                va='bottom' if away[1] > 0.3 else 'top' if away[1] < -0.3 else 'center',
                fontsize=7, color='#333333', zorder=6, annotation_clip=False)


def _ring(ax, xy, r, colour):
  """An end marker: a filled disc inside a thick ring of its colour."""
  ax.add_patch(Circle(xy, r, facecolor=COLOURS[colour], edgecolor='none', zorder=5))
  ax.add_patch(Circle(xy, MARKER_RING * r, facecolor='none', edgecolor=COLOURS[colour],
                      lw=2.4, zorder=5))


def _figure10_legend():
  """Legend handles for Figure 10, one per kind of mark."""
  def disc(face, edge, mew=1.2):
    return Line2D([], [], ls='none', marker='o', ms=9, markerfacecolor=face,
                  markeredgecolor=edge, markeredgewidth=mew)
  ring = Line2D([], [], ls='none', marker='o', ms=12, markerfacecolor='white',
                markeredgecolor=COLOURS['brown'], markeredgewidth=2.4)
  centre = Line2D([], [], ls='none', marker='o', ms=6, markerfacecolor=COLOURS['brown'],
                  markeredgecolor='none')
  green_ring = Line2D([], [], ls='none', marker='o', ms=12, markerfacecolor='white',
                      markeredgecolor=COLOURS['green'], markeredgewidth=2.4)
  green_centre = Line2D([], [], ls='none', marker='o', ms=6,
                        markerfacecolor=COLOURS['green'], markeredgecolor='none')
  line = Line2D([], [], ls=(0, (4, 3)), lw=0.8, color='#8a8a8a')
  handles = [((ring, centre), 'brown end marker'),
             ((green_ring, green_centre), 'green end marker'),
             (disc(COLOURS['green'], WALL_EDGE), 'wall disc (joined in chain order)'),
             (disc(COLOURS['green'], MISPLACED_EDGE, mew=1.8),
              'misplaced green disc (not in wall)'),
             (disc(COLOURS['red'], 'none'), 'red material'),
             (line, 'end-to-end line')]
  return [h for h, _ in handles], [label for _, label in handles]


def figure10_figure(panels, title=None):
  """Figure 10 as a matplotlib Figure (validated; not saved); see `figure10`."""
  if not isinstance(panels, (list, tuple)) or not 1 <= len(panels) <= 3:
    raise ValueError('panels must be a list of 1 to 3 run records, got '
                     + (f'{len(panels)}' if isinstance(panels, (list, tuple))
                        else repr(type(panels).__name__)))
  if title is not None and not isinstance(title, str):
    raise ValueError(f'title must be a string or None, got {title!r}')
  checked = [_check_panel(i, p) for i, p in enumerate(panels)]
  n = len(checked)
  if title is None:
    title = _default_title(checked)
  title_lines = textwrap.wrap(title, width=48 * n) or ['']
  legend_rows = 2 if n > 1 else 3
  # Layout in inches, bottom up: legend, panels, panel titles, figure title.
  side, gap, margin = (3.1 if n > 1 else 3.6), 0.2, 0.1
  legend_h, heads_h, title_h = 0.2 * legend_rows + 0.1, 0.55, 0.2 * len(title_lines) + 0.12
  width = n * side + (n - 1) * gap + 2 * margin
  height = round((legend_h + side + heads_h + title_h) * DPI) / DPI  # whole pixels
  fig = Figure(figsize=(width, height), dpi=DPI)
  FigureCanvasAgg(fig)
  for i, panel in enumerate(checked):
    left = margin + i * (side + gap)
    ax = fig.add_axes((left / width, legend_h / height, side / width, side / height))
    _draw_panel(ax, panel, side)
    centre = (left + side / 2) / width
    top = (legend_h + side) / height
    fig.text(centre, top + 0.04 / height, _subtitle(panel), ha='center', va='bottom',
             fontsize=7, color='#333333', linespacing=1.3)
    fig.text(centre, top + (heads_h - 0.02) / height, CASE_TITLES[panel['case']],
             ha='center', va='top', fontsize=10, fontweight='bold')
  fig.text(0.5, 1 - 0.06 / height, '\n'.join(title_lines), ha='center', va='top',
           fontsize=9)
  handles, labels = _figure10_legend()
  fig.legend(handles, labels, loc='lower center', bbox_to_anchor=(0.5, 0.02 / height),
             ncol=3 if n > 1 else 2, fontsize=7 if n > 1 else 6.5, frameon=False,
             handletextpad=0.4, columnspacing=1.5 if n > 1 else 0.8, borderaxespad=0)
  return fig


def _default_title(panels):
  """The caption-like title for Figure 10's panels, as in the paper."""
  who = [f"{CASE_WHO[p['case']]} ({p['case']})" for p in panels]
  listed = who[0] if len(who) == 1 else ', '.join(who[:-1]) + ', and ' + who[-1]
  if len(who) == 2:
    listed = ' and '.join(who)
  done = all(p['complete'] for p in panels)
  noun = 'wall' if len(panels) == 1 else 'walls'
  return f"{'Completed ' + noun if done else noun.capitalize()} built by {listed}"


def pixel_of(fig, ax, xy):
  """The (column, row) pixel in the figure's saved PNG of data point `xy` on `ax`."""
  x, y = ax.transData.transform(xy)
  _, height = fig.canvas.get_width_height()
  return int(round(x)), int(round(height - y))


def save(fig, path):
  """Writes `fig` as a PNG at `path` (atomically: the whole image or the old file)."""
  with outputs.atomic(path, 'wb') as f:
    fig.savefig(f, dpi=DPI, format='png')


def figure10(path, panels, title=None):
  """Draws the paper's Figure 10 (completed walls of cases A, B, C) as a PNG at `path`.

  `panels` is a list of 1-3 run records (dicts as the experiment writes to JSON:
  case, seed, steps, complete, straightness, misplaced_drops, arena_half_size,
  disc_radius, agent_radius, ends, wall_xy, final_discs). One square panel per run
  shows the whole arena. Returns `path`.
  """
  path_out = figure_checks.png_path(path, 'figure')
  fig = figure10_figure(panels, title)
  save(fig, path_out)
  return path
