"""The video's legibility: tags placed clear of what they would cover, ringed end markers,
marked panel nodes and a status box of one width."""

import numpy as np

from vimaxson_mj.reporting import overlay
from vimaxson_mj.reporting import plots


def _frame(h=200, w=200):
  return np.full((h, w, 3), 230, np.uint8)


def _shared(a, b):
  """Area shared by two (left, top, right, bottom) boxes."""
  w, h = min(a[2], b[2]) - max(a[0], b[0]), min(a[3], b[3]) - max(a[1], b[1])
  return max(w, 0) * max(h, 0)


def _circle_box(x, y, r):
  return (x - r, y - r, x + r, y + r)


def test_a_tag_goes_to_the_side_that_covers_nothing():
  size = overlay.tag_size('learner')
  centre, clearance = (100, 100), 12
  # A big disc above the agent covers its right, left and above: below is free.
  blocked = [(100, 40, 60)]
  left, top, side = overlay.place_tag(size, centre, clearance, blocked, frame_size=(200, 200))
  assert overlay.TAG_DIRECTIONS[side] == (0, 1)
  box = (left, top, left + size[0], top + size[1])
  assert all(_shared(box, _circle_box(*c)) == 0 for c in blocked)
  # Never over its own agent: the box starts beyond the clearance.
  assert top >= centre[1] + clearance - 1


def test_a_tag_stays_inside_the_frame_and_off_another_tag():
  size = overlay.tag_size('teacher')
  left, top, _ = overlay.place_tag(size, (195, 100), 10, [], frame_size=(200, 200))
  assert 0 <= left and left + size[0] <= 200
  first = overlay.place_tag(size, (100, 100), 10, [], frame_size=(200, 200))
  taken = [(first[0], first[1], first[0] + size[0], first[1] + size[1])]
  other = overlay.place_tag(size, (100, 100), 10, [], taken, frame_size=(200, 200))
  box = (other[0], other[1], other[0] + size[0], other[1] + size[1])
  assert _shared(box, taken[0]) == 0


def test_a_tag_is_nearer_its_own_agent_than_a_rival():
  size = overlay.tag_size('teacher')
  own, rival = (100, 100), (100, 130)
  left, top, _ = overlay.place_tag(size, own, 12, [], frame_size=(200, 200), rivals=[rival],
                                   prefer=3)                     # below: towards the rival
  middle = (left + size[0] / 2, top + size[1] / 2)
  assert np.hypot(middle[0] - own[0], middle[1] - own[1]) < np.hypot(
      middle[0] - rival[0], middle[1] - rival[1])


def test_a_ring_is_drawn_around_the_marker_not_over_it():
  out = overlay.ring(_frame(), (100, 100), 20, (0, 160, 0), width=3)
  assert (out[100, 100] == 230).all()                 # the marker itself is left alone
  assert not (out[100, 120] == 230).all() or not (out[100, 119] == 230).all()
  assert (out[100, 140] == 230).all()                 # nothing beyond the ring


def test_highlight_tints_its_box_only():
  frame = _frame()
  out = overlay.highlight(frame, (10, 10, 50, 30), (255, 196, 0), 0.5)
  assert (out[20, 20] != frame[20, 20]).any()
  assert (out[40, 60] == frame[40, 60]).all()


def test_the_status_box_keeps_its_width_whatever_its_lines():
  def box_width(lines):
    out = overlay.text_block(np.full((80, 300, 3), 255, np.uint8), lines, xy=(4, 4),
                             background=(40, 40, 60, 255), width=290)
    dark = np.flatnonzero((out[10] < 100).all(axis=1))
    return dark.max() - dark.min()
  assert box_width(['short']) == box_width(['a much longer line of status text'])


def test_the_panel_gives_a_box_for_every_node():
  sequence = [('Null', 'g2', 1.0), ('Holding_Red', 'g7', 1.0)]
  interaction = [('Touching_Red', 'Pick_Up', 1.0)]
  image, boxes = plots.network_panel_boxes(sequence, interaction, 320, 396)
  assert image.shape == (396, 320, 3)
  assert set(boxes) == {('detection', 'Null'), ('detection', 'Holding_Red'),
                        ('detection', 'Touching_Red'), ('goal', 'g2'), ('goal', 'g7'),
                        ('interaction', 'Pick_Up')}
  for left, top, right, bottom in boxes.values():
    assert 0 <= left < right <= 320 and 0 <= top < bottom <= 396
  assert np.array_equal(image, plots.network_panel(sequence, interaction, 320, 396))
