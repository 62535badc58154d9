"""Tests for the matplotlib figures: Figure 10 (walls) and Figures 8-9 (Policy weights)."""

import copy

import imageio.v3 as iio
import numpy as np
import pytest

from vimaxson_mj.reporting import figures
from vimaxson_mj.reporting import weight_figures

ENDS = [[-0.9, 1.2], [0.9, 1.2]]          # brown, green
WALL = [[0.74 - 0.16 * i, 1.2] for i in range(9)]  # chain order, from the green end
STRAY_GREEN = [0.3, 1.6]                  # green material off the wall
RED = [[-1.5, -1.5], [1.2, -0.6], [0.0, -1.0]]


def _run(case='A', seed=1, steps=2759, complete=True):
  """A synthetic run record: a straight 9-disc wall, one stray green disc, red discs."""
  discs = [ENDS[0] + ['brown', 'marker'], ENDS[1] + ['green', 'marker']]
  discs += [xy + ['green', 'material'] for xy in WALL]
  discs += [STRAY_GREEN + ['green', 'material']]
  discs += [xy + ['red', 'material'] for xy in RED]
  discs += [[-1.6, 1.7, 'blue', 'water']]
  return dict(case=case, seed=seed, steps=steps, complete=complete, straightness=0.0,
              misplaced_drops=1, arena_half_size=2.0, disc_radius=0.08,
              agent_radius=0.12, ends=copy.deepcopy(ENDS), wall_xy=copy.deepcopy(WALL),
              final_discs=discs)


def _three():
  """Runs for cases A, B and C (C unfinished)."""
  return [_run('A', 1), _run('B', 2, 1900), _run('C', 3, None, False)]


def _rgb(path):
  """The RGB pixels of a PNG."""
  return iio.imread(path)[..., :3].astype(int)


def _colour_count(image):
  """The number of distinct RGB colours in an image."""
  return len(np.unique(image[..., 0] << 16 | image[..., 1] << 8 | image[..., 2]))


def _hex(colour):
  """'#rrggbb' as an int array."""
  return np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])


def _near_colour(image, col, row, colour, radius=2, tolerance=40):
  """Whether a pixel within `radius` of (col, row) is within `tolerance` of `colour`."""
  patch = image[row - radius:row + radius + 1, col - radius:col + radius + 1]
  return np.abs(patch - _hex(colour)).max(axis=2).min() <= tolerance


def test_figure10_writes_a_wide_nonblank_png(tmp_path):
  path = str(tmp_path / 'fig10.png')
  assert figures.figure10(path, _three()) == path
  image = _rgb(path)
  height, width = image.shape[:2]
  assert 1350 <= width <= 1650 and 500 <= height <= 800
  assert _colour_count(image) > 50  # not blank
  assert (image == 255).all(axis=2).mean() < 0.95


def test_figure10_draws_discs_rings_and_strays_at_their_places(tmp_path):
  fig = figures.figure10_figure(_three())
  path = str(tmp_path / 'fig10.png')
  fig.savefig(path, dpi=figures.DPI)
  image = _rgb(path)
  assert image.shape[:2] == (round(fig.get_figheight() * fig.dpi),
                             round(fig.get_figwidth() * fig.dpi))
  assert len(fig.axes) == 3
  for ax in fig.axes:
    px = lambda xy: figures.pixel_of(fig, ax, xy)
    # Laid discs: green fill at the centre, the dark wall edge at one radius.
    for x, y in WALL[1:-1]:
      col, row = px((x, y))
      assert _near_colour(image, col, row, figures.COLOURS['green'], radius=1)
      edge_col, edge_row = px((x, y + 0.08))
      assert _near_colour(image, edge_col, edge_row, figures.WALL_EDGE, tolerance=60)
    # End markers: a filled centre and a ring of their colour at 1.6 radii, with the
    # background between them; a laid disc has no such ring.
    for (x, y), colour in zip(ENDS, ('brown', 'green')):
      col, row = px((x, y))
      assert _near_colour(image, col, row, figures.COLOURS[colour], radius=1)
      ring_col, ring_row = px((x, y + 1.6 * 0.08))
      assert _near_colour(image, ring_col, ring_row, figures.COLOURS[colour])
      gap_col, gap_row = px((x, y + 1.25 * 0.08))
      assert not _near_colour(image, gap_col, gap_row, figures.COLOURS[colour], radius=0)
    x, y = WALL[4]
    col, row = px((x, y + 1.6 * 0.08))
    assert not _near_colour(image, col, row, figures.COLOURS['green'], radius=1)
    # The stray green disc has the misplaced edge; the wall discs do not.
    col, row = px((STRAY_GREEN[0] + 0.08, STRAY_GREEN[1]))
    assert _near_colour(image, col, row, figures.MISPLACED_EDGE, radius=3)
    col, row = px((WALL[4][0], WALL[4][1] + 0.08))
    assert not _near_colour(image, col, row, figures.MISPLACED_EDGE, radius=3)
    # Red material is drawn red; far from any disc is the arena floor.
    for xy in RED:
      assert _near_colour(image, *px(xy), figures.COLOURS['red'], radius=1)
    col, row = px((-1.0, 0.2))
    assert _near_colour(image, col, row, '#f7f5ee', radius=0, tolerance=3)


def test_figure10_panel_texts_name_case_and_outcome():
  fig = figures.figure10_figure(_three())
  texts = [t.get_text() for t in fig.texts]
  assert 'A: teacher alone' in texts and 'B: teacher and learner' in texts
  assert 'C: learner alone' in texts
  joined = '\n'.join(texts)
  assert 'seed 1: 2759 steps, complete' in joined
  assert 'seed 3: not finished, incomplete' in joined
  assert 'straightness 0.00 agent diameters, 1 misplaced drop' in joined
  assert 'Walls built by the teacher alone (A)' in joined  # C is not complete
  labels = [t.get_text() for t in fig.legends[0].get_texts()]
  assert 'brown end marker' in labels and 'misplaced green disc (not in wall)' in labels
  annotations = {t.get_text() for ax in fig.axes for t in ax.texts}
  assert annotations == {'brown end', 'green end'}


def test_figure10_single_panel(tmp_path):
  path = str(tmp_path / 'one.png')
  figures.figure10(path, [_run()], title='Seed 1')
  height, width = _rgb(path).shape[:2]
  assert 450 <= width <= 650 and height > width


@pytest.mark.parametrize('change, message', [
    (lambda p: p.update(case='D'), "case must be 'A', 'B' or 'C'"),
    (lambda p: p.pop('wall_xy'), 'lacks wall_xy'),
    (lambda p: p.update(ends=[[0, 0]]), 'ends must hold 2'),
    (lambda p: p.update(disc_radius=0), 'disc_radius must be a positive number'),
    (lambda p: p.update(steps=-1), 'steps must be a non-negative int or None'),
    (lambda p: p.update(straightness='x'), 'straightness must be'),
    (lambda p: p['final_discs'].append([0, 0, 'purple', 'material']),
     "unknown colour 'purple'"),
    (lambda p: p['final_discs'].append([0, 0, 'red', 'rock']), "unknown kind 'rock'"),
    (lambda p: p.update(wall_xy=[[5.0, 0.0]]), 'outside the arena'),
])
def test_figure10_bad_run_raises_before_writing(tmp_path, change, message):
  run = _run()
  change(run)
  path = tmp_path / 'bad.png'
  with pytest.raises(ValueError, match=message):
    figures.figure10(str(path), [_run('A'), run])
  assert not path.exists()


def test_figure10_bad_panels_and_path(tmp_path):
  with pytest.raises(ValueError, match='1 to 3 run records, got 0'):
    figures.figure10(str(tmp_path / 'x.png'), [])
  with pytest.raises(ValueError, match='1 to 3 run records, got 4'):
    figures.figure10(str(tmp_path / 'x.png'), _three() + [_run()])
  with pytest.raises(ValueError, match='must end in .png'):
    figures.figure10(str(tmp_path / 'x.jpg'), [_run()])
  with pytest.raises(ValueError, match='does not exist'):
    figures.figure10(str(tmp_path / 'missing' / 'x.png'), [_run()])


def _traces(lengths):
  """Synthetic weight traces: connections 0 and 10 rise fast, 1 and 11 slowly."""
  traces = []
  for seed, n in enumerate(lengths):
    rng = np.random.default_rng(seed)
    t = np.arange(1, n + 1)[:, None]
    rate = np.full(12, 0.0)
    rate[[0, 10]], rate[[1, 11]] = 0.05, 0.003
    base = rng.uniform(0.0, 0.1, 12)
    traces.append(base + (1 - base) * (1 - np.exp(-rate * t)))
  return traces


def test_figures8_9_write_both_pngs(tmp_path):
  p8, p9 = str(tmp_path / 'f8.png'), str(tmp_path / 'f9.png')
  assert weight_figures.figures8_9(p8, p9, _traces([1800, 1200, 200])) == (p8, p9)
  for path in (p8, p9):
    image = _rgb(path)
    assert image.shape[:2] == (630, 1500)
    assert _colour_count(image) > 50
    # All four sensor colours appear (the lines), in every figure.
    for colour, _ in weight_figures.SENSOR_STYLES:
      assert (np.abs(image - _hex(colour)).max(axis=2) <= 10).sum() > 100


def test_figures8_9_titles_spans_and_medians(tmp_path):
  traces = _traces([1800, 1200, 200])
  fig8 = weight_figures.weights_figure(traces, 1, 250, 'Figure 8', '')
  fig9 = weight_figures.weights_figure(traces, 251, 1800, 'Figure 9', '')
  texts8 = '\n'.join(t.get_text() for t in fig8.texts)
  texts9 = '\n'.join(t.get_text() for t in fig9.texts)
  assert 'Figure 8: learning steps 1-250' in texts8
  assert 'Figure 9: learning steps 251-1800' in texts9
  assert '3 seeds' in texts8 and '2 of 3 seeds reach step 250' in texts8
  assert '1 of 3 seeds reach step 1800' in texts9
  assert weight_figures.FOOTNOTE in texts8 and weight_figures.FOOTNOTE in texts9
  tl, mf, tr = fig8.axes
  assert tl.get_ylim() == (-1.05, 1.05) and tl.get_xlim() == (1, 250)
  assert fig9.axes[0].get_xlim() == (251, 1800)
  # Line 0 of TL (BAL) is the median over seeds at each step.
  x, y = tl.get_lines()[0].get_data()
  assert x[0] == 1 and x[-1] == 250
  np.testing.assert_allclose(y[:200], np.median([t[:200, 0] for t in traces], axis=0))
  np.testing.assert_allclose(y[200:], np.median([t[200:250, 0] for t in traces[:2]],
                                                axis=0))  # the third seed has ended
  # Consistent sensor styles across panels and figures.
  for fig in (fig8, fig9):
    for ax in fig.axes:
      styles = [(l.get_color(), l.get_linestyle()) for l in ax.get_lines()[:4]]
      assert styles == list(weight_figures.SENSOR_STYLES)


def test_figures8_9_one_short_trace_skips_figure_9(tmp_path):
  p8, p9 = tmp_path / 'f8.png', tmp_path / 'f9.png'
  out = weight_figures.figures8_9(str(p8), str(p9), _traces([120]), goal_names=['g3'],
                                  seeds=[7])
  assert out == (str(p8), None)
  assert p8.exists() and not p9.exists()


@pytest.mark.parametrize('kwargs, message', [
    (dict(traces=[]), 'non-empty list'),
    (dict(traces=[np.zeros((10, 11))]), r'traces\[0\] must have shape \(n >= 1, 12\)'),
    (dict(traces=[np.full((10, 12), np.nan)]), 'non-finite weight'),
    (dict(traces=[np.zeros((10, 12))], seeds=[1, 2]), 'seeds must be None or a list'),
    (dict(traces=[np.zeros((10, 12))], split=0), 'split must be a positive int'),
])
def test_figures8_9_bad_input(tmp_path, kwargs, message):
  with pytest.raises(ValueError, match=message):
    weight_figures.figures8_9(str(tmp_path / 'a.png'), str(tmp_path / 'b.png'), **kwargs)
  assert not (tmp_path / 'a.png').exists()
