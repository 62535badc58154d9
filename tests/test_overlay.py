"""Tests for the PIL video overlays: name tags, the status box, the side panel."""

import numpy as np
import pytest

from vimaxson_mj.reporting import overlay


def _frame(height=120, width=160, value=90):
  """A uniform grey frame."""
  return np.full((height, width, 3), value, np.uint8)


def test_text_block_draws_in_box_and_leaves_far_pixels():
  frame = _frame()
  out = overlay.text_block(frame, ['t = 12.5 s', 'goal g2'], xy=(8, 8))
  assert out.shape == frame.shape and out.dtype == np.uint8
  assert not np.array_equal(out[8:40, 8:80], frame[8:40, 8:80])
  assert np.array_equal(out[80:, 100:], frame[80:, 100:])
  assert np.array_equal(frame, _frame())  # the input is not modified.


def test_text_block_accepts_a_string_and_empty_lines():
  frame = _frame()
  assert not np.array_equal(overlay.text_block(frame, 'one\ntwo'), frame)
  assert np.array_equal(overlay.text_block(frame, []), frame)


def test_text_block_box_past_the_edge_is_clipped():
  frame = _frame()
  out = overlay.text_block(frame, ['a long line of text', 'two'], xy=(140, 110))
  assert out.shape == frame.shape
  assert np.array_equal(out[:110], frame[:110]) and np.array_equal(out[:, :140],
                                                                    frame[:, :140])
  assert not np.array_equal(out[110:, 140:], frame[110:, 140:])
  off = overlay.text_block(frame, ['x'], xy=(500, 500))
  assert np.array_equal(off, frame)


def test_label_is_centred_above_the_pixel():
  frame = _frame(200, 200)
  out = overlay.label(frame, 'teacher', (100, 150))
  assert out.shape == frame.shape
  changed = np.any(out != frame, axis=2)
  rows, cols = np.nonzero(changed)
  assert rows.max() < 150
  assert abs((cols.min() + cols.max()) / 2 - 100) <= 2
  assert np.array_equal(out[160:], frame[160:])


def test_label_near_the_edge_stays_in_the_frame():
  out = overlay.label(_frame(), 'learner', (2, 3))
  assert out.shape == (120, 160, 3)
  changed = np.any(out != _frame(), axis=2)
  rows, cols = np.nonzero(changed)
  assert rows.min() == 0 and cols.min() == 0    # moved in, not cut off.


def test_hstack_panel_pads_the_shorter_with_white():
  frame, panel = _frame(120, 160), np.zeros((200, 80, 3), np.uint8)
  out = overlay.hstack_panel(frame, panel)
  assert out.shape == (200, 240, 3)
  assert np.all(out[120:, :160] == 255)
  assert np.array_equal(out[:, 160:], panel)


@pytest.mark.parametrize('call, message', [
    (lambda: overlay.text_block(np.zeros((4, 4)), ['x']), 'shape'),
    (lambda: overlay.text_block(np.zeros((0, 4, 3), np.uint8), ['x']), 'empty'),
    (lambda: overlay.text_block(_frame(), ['x'], size=0), 'size'),
    (lambda: overlay.text_block(_frame(), ['x'], colour=(1, 2)), 'colour'),
    (lambda: overlay.label(_frame(), 'x', (1, 1), background=(0, 0, 300)), 'background'),
    (lambda: overlay.label(_frame(), 'x', (1, 1), size=True), 'size'),
    (lambda: overlay.hstack_panel(_frame(), np.zeros((4, 4, 3), float)), 'uint8'),
])
def test_bad_input_raises_value_error(call, message):
  with pytest.raises(ValueError, match=message):
    call()
