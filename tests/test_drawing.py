"""Tests for the PIL drawing helpers (overlays, network panel, charts)."""

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

import imageio.v3 as iio
import numpy as np
import pytest

from vimaxson_mj import drawing

WALL_SEQUENCE = [('Null', 'g1', 1.0), ('Holding_Red', 'g2', 1.0),
                 ('Holding_Brown', 'g3', 1.0), ('Carry_Bump_Green', 'g4', 1.0)]
WALL_INTERACTION = [('Touching_Red', 'Pick_Up', 1.0),
                    ('Carry_Bump_Brown', 'Colour_Brown', 1.0),
                    ('Carry_Bump_Green', 'Colour_Green', 1.0),
                    ('Holding_Green', 'Drop', 1.0)]


def _frame(height=120, width=160, value=90):
  """A uniform grey frame."""
  return np.full((height, width, 3), value, np.uint8)


def _distinct_colours(image, min_saturation=40):
  """The number of distinct clearly non-grey colours in an RGB image."""
  pixels = image.reshape(-1, 3).astype(int)
  saturated = pixels.max(axis=1) - pixels.min(axis=1) >= min_saturation
  return len(np.unique(pixels[saturated], axis=0))


def test_text_block_draws_in_box_and_leaves_far_pixels():
  frame = _frame()
  out = drawing.text_block(frame, ['t = 12.5 s', 'goal g2'], xy=(8, 8))
  assert out.shape == frame.shape and out.dtype == np.uint8
  assert not np.array_equal(out[8:40, 8:80], frame[8:40, 8:80])
  assert np.array_equal(out[80:, 100:], frame[80:, 100:])
  assert np.array_equal(frame, _frame())  # the input is not modified.


def test_text_block_accepts_a_string_and_empty_lines():
  frame = _frame()
  assert not np.array_equal(drawing.text_block(frame, 'one\ntwo'), frame)
  assert np.array_equal(drawing.text_block(frame, []), frame)


def test_label_is_centred_above_the_pixel():
  frame = _frame(200, 200)
  out = drawing.label(frame, 'teacher', (100, 150))
  assert out.shape == frame.shape
  changed = np.any(out != frame, axis=2)
  rows, cols = np.nonzero(changed)
  assert rows.max() < 150
  assert abs((cols.min() + cols.max()) / 2 - 100) <= 2
  assert np.array_equal(out[160:], frame[160:])


def test_label_near_the_edge_stays_in_the_frame():
  out = drawing.label(_frame(), 'learner', (2, 3))
  assert out.shape == (120, 160, 3)
  assert np.any(out != _frame())


def test_network_panel_wall_table_is_drawn():
  panel = drawing.network_panel(WALL_SEQUENCE, WALL_INTERACTION, 320, 480)
  empty = drawing.network_panel([], [], 320, 480)
  assert panel.shape == (480, 320, 3) and panel.dtype == np.uint8
  assert empty.shape == (480, 320, 3)
  assert not np.array_equal(panel, empty)
  assert len(np.unique(panel.reshape(-1, 3), axis=0)) > 10
  # Positive weights are drawn as blue lines.
  assert np.any((panel[..., 2].astype(int) - panel[..., 0]) > 60)


def test_network_panel_empty_is_not_blank():
  empty = drawing.network_panel([], [], 320, 480, title='Learner')
  assert (empty < 200).any()  # the title and "no connections yet" are dark text.


def test_network_panel_zero_weight_draws_no_line_and_other_sizes():
  zero = drawing.network_panel([('Null', 'g1', 0.0)], [], 200, 150)
  assert zero.shape == (150, 200, 3)
  assert not np.any((zero[..., 2].astype(int) - zero[..., 0]) > 60)
  negative = drawing.network_panel([('Null', 'g1', -0.5)], [('Null', 'Drop', 2.0)],
                                   640, 300)
  assert negative.shape == (300, 640, 3)
  assert np.any((negative[..., 0].astype(int) - negative[..., 2]) > 60)  # red line.


def test_side_by_side_pads_and_captions():
  frames = [_frame(100, 50), _frame(80, 60, 30), _frame(100, 40, 200)]
  out = drawing.side_by_side(frames, gap=8)
  assert out.shape == (100, 50 + 60 + 40 + 16, 3)
  assert np.all(out[80:, 58:118] == 255)  # the short frame is padded with white.
  assert np.array_equal(out[:80, 58:118], frames[1])
  captioned = drawing.side_by_side(frames, gap=8, captions=['A', 'B', 'C'])
  assert captioned.shape[0] > 100 and captioned.shape[1] == out.shape[1]
  assert (captioned[100:] < 128).any()


def test_hstack_panel_pads_the_shorter_with_white():
  frame, panel = _frame(120, 160), np.zeros((200, 80, 3), np.uint8)
  out = drawing.hstack_panel(frame, panel)
  assert out.shape == (200, 240, 3)
  assert np.all(out[120:, :160] == 255)
  assert np.array_equal(out[:, 160:], panel)


def test_line_plot_twelve_series(tmp_path):
  x = np.linspace(0, 50000, 40)
  series = [(f'w{i}', x, np.tanh(x / 10000 * (i + 1) / 6) * (1 - i / 20))
            for i in range(12)]
  path = drawing.line_plot(tmp_path / 'weights.png', series, 'Weights',
                           'learning time (steps)', 'weight', width=800, height=500)
  image = iio.imread(path)
  assert image.shape == (500, 800, 3)
  assert _distinct_colours(image) > 6


def test_line_plot_single_point_and_ylim(tmp_path):
  path = drawing.line_plot(tmp_path / 'p.png', [('a', [1.0], [2.0])], 't', 'x', 'y',
                           width=400, height=300, ylim=(0, 5))
  assert iio.imread(path).shape == (300, 400, 3)


def test_bar_chart_with_errors_and_reference(tmp_path):
  path = drawing.bar_chart(tmp_path / 'bars.png', ['A', 'B', 'C'], [3.0, 5.5, 1.2],
                           errors=[0.5, 1.0, 0.2], title='Steps to learn',
                           ylabel='steps', reference=[3.2, None, 1.0])
  image = iio.imread(path)
  assert image.shape == (400, 600, 3)
  assert _distinct_colours(image) > 0
  plain = drawing.bar_chart(tmp_path / 'plain.png', ['x'], [-1.0], width=200,
                            height=150)
  assert iio.imread(plain).shape == (150, 200, 3)


@pytest.mark.parametrize('call, message', [
    (lambda p: drawing.line_plot(p, [], 't', 'x', 'y'), 'series is empty'),
    (lambda p: drawing.line_plot(p, [('a', [1, 2], [1])], 't', 'x', 'y'),
     'lengths differ'),
    (lambda p: drawing.line_plot(p, [('a', [1], [1])], 't', 'x', 'y', width=0),
     'width'),
    (lambda p: drawing.line_plot(p, [('a', [], [])], 't', 'x', 'y'), 'empty'),
    (lambda p: drawing.line_plot(p, [('a', [1], [1])], 't', 'x', 'y', ylim=(2, 1)),
     'ylim'),
    (lambda p: drawing.bar_chart(p, [], []), 'labels is empty'),
    (lambda p: drawing.bar_chart(p, ['a', 'b'], [1.0]), 'one per label'),
    (lambda p: drawing.bar_chart(p, ['a'], [1.0], errors=[1.0, 2.0]), 'errors'),
    (lambda p: drawing.bar_chart(p, ['a'], [1.0], height=0), 'height'),
    (lambda p: drawing.network_panel([], [], 0, 100), 'width'),
    (lambda p: drawing.network_panel([('a', 'b')], [], 100, 100), r'sequence\[0\]'),
    (lambda p: drawing.side_by_side([]), 'frames is empty'),
    (lambda p: drawing.side_by_side([_frame()], captions=['A', 'B']), 'captions'),
    (lambda p: drawing.text_block(np.zeros((4, 4)), ['x']), 'shape'),
    (lambda p: drawing.text_block(_frame(), ['x'], size=0), 'size'),
    (lambda p: drawing.hstack_panel(_frame(), np.zeros((4, 4, 3), float)), 'uint8'),
])
def test_bad_input_raises_value_error(tmp_path, call, message):
  with pytest.raises(ValueError, match=message):
    call(tmp_path / 'bad.png')
