"""Tests for the matplotlib plots: the networks panel (Figure 7) and study bar charts."""

import imageio.v3 as iio
import numpy as np
import pytest

from vimaxson_mj.reporting import plots

WALL_SEQUENCE = [('Null', 'g1', 1.0), ('Holding_Red', 'g2', 1.0),
                 ('Holding_Brown', 'g3', 1.0), ('Carry_Bump_Green', 'g4', 1.0)]
WALL_INTERACTION = [('Touching_Red', 'Pick_Up', 1.0),
                    ('Carry_Bump_Brown', 'Colour_Brown', 1.0),
                    ('Carry_Bump_Green', 'Colour_Green', 1.0),
                    ('Holding_Green', 'Drop', 1.0)]


def _bluish(image):
  """Whether some pixel is clearly blue (a positive weight's line)."""
  return np.any((image[..., 2].astype(int) - image[..., 0]) > 60)


def _reddish(image):
  """Whether some pixel is clearly red (a negative weight's line)."""
  return np.any((image[..., 0].astype(int) - image[..., 2]) > 60)


def test_network_panel_wall_table_is_drawn():
  panel = plots.network_panel(WALL_SEQUENCE, WALL_INTERACTION, 320, 480)
  empty = plots.network_panel([], [], 320, 480)
  assert panel.shape == (480, 320, 3) and panel.dtype == np.uint8
  assert empty.shape == (480, 320, 3)
  assert not np.array_equal(panel, empty)
  assert len(np.unique(panel.reshape(-1, 3), axis=0)) > 10
  assert _bluish(panel) and not _reddish(panel)


def test_network_panel_empty_is_not_blank():
  empty = plots.network_panel([], [], 320, 480, title='Learner')
  assert (empty < 200).any()  # the title and "no connections yet" are dark text.
  assert not _bluish(empty)


def test_network_panel_zero_weight_draws_no_line_and_other_sizes():
  zero = plots.network_panel([('Null', 'g1', 0.0)], [], 200, 150)
  assert zero.shape == (150, 200, 3)
  assert not _bluish(zero)
  negative = plots.network_panel([('Null', 'g1', -0.5)], [('Null', 'Drop', 2.0)],
                                 640, 300)
  assert negative.shape == (300, 640, 3)
  assert _reddish(negative) and _bluish(negative)


def test_network_panel_long_names_stay_inside():
  long = [(f'A_Very_Long_Detection_Name_{i}', f'goal_{i}', 1.0) for i in range(12)]
  panel = plots.network_panel(long, [], 160, 120, title='a title far too long to fit')
  assert panel.shape == (120, 160, 3)
  edge = np.concatenate([panel[:, 0], panel[:, -1]])
  assert np.all(edge == edge[0])   # nothing drawn on the left and right edges.


def test_bar_chart_with_errors(tmp_path):
  path = plots.bar_chart(tmp_path / 'bars.png', ['A', 'B', 'C'], [3.0, 5.5, 1.2],
                         errors=[0.5, 1.0, 0.0], title='Steps to learn',
                         ylabel='steps')
  image = iio.imread(path)
  assert image.shape == (400, 600, 3)
  bar = np.all(np.abs(image.astype(int) - (31, 119, 180)) < 3, axis=2)
  assert bar.sum() > 5000                       # three filled bars.
  plain = plots.bar_chart(tmp_path / 'plain.png', ['x'], [-1.0], width=200,
                          height=150)
  assert iio.imread(plain).shape == (150, 200, 3)


def test_bar_chart_errors_are_drawn(tmp_path):
  without = iio.imread(plots.bar_chart(tmp_path / 'a.png', ['A', 'B'], [3.0, 2.0]))
  zero = iio.imread(plots.bar_chart(tmp_path / 'b.png', ['A', 'B'], [3.0, 2.0],
                                    errors=[0.0, 0.0]))
  shown = iio.imread(plots.bar_chart(tmp_path / 'c.png', ['A', 'B'], [3.0, 2.0],
                                     errors=[0.5, 0.5]))
  assert np.array_equal(without, zero)
  assert not np.array_equal(without, shown)


@pytest.mark.parametrize('call, message', [
    (lambda p: plots.bar_chart(p, [], []), 'labels is empty'),
    (lambda p: plots.bar_chart(p, ['a', 'b'], [1.0]), 'one per label'),
    (lambda p: plots.bar_chart(p, ['a'], [float('nan')]), 'non-finite'),
    (lambda p: plots.bar_chart(p, ['a'], [1.0], errors=[1.0, 2.0]), 'errors'),
    (lambda p: plots.bar_chart(p, ['a'], [1.0], errors=[-1.0]), 'non-negative'),
    (lambda p: plots.bar_chart(p, ['a'], [1.0], height=0), 'height'),
    (lambda p: plots.bar_chart(p.parent / 'no' / 'x.png', ['a'], [1.0]), 'does not exist'),
    (lambda p: plots.network_panel([], [], 0, 100), 'width'),
    (lambda p: plots.network_panel([('a', 'b')], [], 100, 100), r'sequence\[0\]'),
    (lambda p: plots.network_panel([], [('a', 'b', 'x')], 100, 100), 'number'),
    (lambda p: plots.network_panel([('a', 'b', float('inf'))], [], 100, 100), 'finite'),
])
def test_bad_input_raises_value_error(tmp_path, call, message):
  with pytest.raises(ValueError, match=message):
    call(tmp_path / 'bad.png')
