"""Video overlays in PIL: agent name tags placed clear of the scene, end-marker rings,
node highlights, a status text box, the side panel.

Frames are uint8 RGB arrays of shape (H, W, 3). Every function returns a new
frame and leaves its input alone; a tag or box is blended into its own region
of the frame only, so an overlay costs what its box covers, not the frame.
Text uses PIL's scalable default font (Pillow >= 10.1).
"""

import functools
import numbers

import numpy as np
from PIL import Image
from PIL import ImageDraw
from PIL import ImageFont


@functools.lru_cache(maxsize=None)
def _font(size):
  """PIL's default font at `size` pixels."""
  return ImageFont.load_default(size=max(1, int(round(size))))


def _check_frame(frame, name='frame'):
  """Returns `frame` as a uint8 (H, W, 3) array, or raises ValueError."""
  array = np.asarray(frame)
  if array.ndim != 3 or array.shape[2] != 3:
    raise ValueError(f'{name} must have shape (H, W, 3), got {array.shape}')
  if array.shape[0] == 0 or array.shape[1] == 0:
    raise ValueError(f'{name} is empty: shape {array.shape}')
  if array.dtype != np.uint8:
    raise ValueError(f'{name} must be uint8, got dtype {array.dtype}')
  return array


def _rgba(colour, name):
  """Returns `colour` (RGB or RGBA, 0-255) as an RGBA tuple, or raises ValueError."""
  try:
    values = tuple(int(c) for c in colour)
  except TypeError:
    raise ValueError(f'{name} must be an RGB or RGBA tuple, got {colour!r}') from None
  if len(values) not in (3, 4) or any(c < 0 or c > 255 for c in values):
    raise ValueError(f'{name} must be an RGB or RGBA tuple of 0-255, got {colour!r}')
  return values if len(values) == 4 else values + (255,)


def _check_font_size(size):
  """Raises ValueError unless size is a positive number."""
  if not isinstance(size, numbers.Real) or isinstance(size, bool) or size <= 0:
    raise ValueError(f'size must be a positive number, got {size!r}')


@functools.lru_cache(maxsize=None)
def _line_metrics(font):
  """(top of the ink, line height) of `font`: a height that fits 'A', 'g' and '|'."""
  _, top, _, bottom = font.getbbox('Ag|')
  return top, bottom - top


@functools.lru_cache(maxsize=512)
def _ink(text, size, fill):
  """`text` drawn in `fill` on a transparent image of its ink box, and the box's offset.

  Cached: the tags and most status lines repeat from frame to frame.
  """
  font = _font(size)
  left, top, right, bottom = font.getbbox(text)
  strip = Image.new('RGBA', (max(right - left, 1), max(bottom - top, 1)), (0, 0, 0, 0))
  ImageDraw.Draw(strip).text((-left, -top), text, font=font, fill=fill)
  return strip, (left, top)


def _blend(frame, xy, size, paint):
  """A copy of `frame` with `paint(layer)` blended into the box at `xy` of `size`.

  `paint` draws on a transparent RGBA layer of the box's size, in box coordinates;
  the part of the box outside the frame is dropped.
  """
  out = frame.copy()
  x, y = xy
  width, height = size
  left, top = max(x, 0), max(y, 0)
  right, bottom = min(x + width, frame.shape[1]), min(y + height, frame.shape[0])
  if right <= left or bottom <= top:
    return out
  layer = Image.new('RGBA', (width, height), (0, 0, 0, 0))
  paint(layer)
  layer = layer.crop((left - x, top - y, right - x, bottom - y))
  base = Image.fromarray(out[top:bottom, left:right], 'RGB').convert('RGBA')
  out[top:bottom, left:right] = np.asarray(
      Image.alpha_composite(base, layer).convert('RGB'))
  return out


def text_block(frame, lines, xy=(8, 8), size=14, colour=(255, 255, 255),
               background=(0, 0, 0, 160), width=None):
  """A copy of `frame` with `lines` of text on a semi-transparent box at `xy`.

  `lines` is a string (split on newlines) or a sequence of values. With `width`, the
  box is at least that many pixels wide, so a box whose lines change keeps its size.
  """
  frame = _check_frame(frame)
  _check_font_size(size)
  fill, back = _rgba(colour, 'colour'), _rgba(background, 'background')
  lines = lines.split('\n') if isinstance(lines, str) else [str(l) for l in lines]
  if not any(lines):
    return frame.copy()
  pad = max(2, int(round(size * 0.3)))
  spacing = max(1, int(round(size * 0.25)))
  ascent, line_height = _line_metrics(_font(size))
  inks = [_ink(line, size, fill) for line in lines if line]
  rows = [i * (line_height + spacing) for i, line in enumerate(lines) if line]
  box_width = max(max(strip.width for strip, _ in inks) + 2 * pad, int(width or 0))
  box_height = len(lines) * line_height + (len(lines) - 1) * spacing + 2 * pad

  def paint(layer):
    ImageDraw.Draw(layer).rectangle([0, 0, box_width - 1, box_height - 1], fill=back)
    for (strip, (left, top)), row in zip(inks, rows):
      layer.alpha_composite(strip, (pad + left, pad + row + top - ascent))

  return _blend(frame, (int(xy[0]), int(xy[1])), (box_width, box_height), paint)


def tag_size(text, size=13):
  """(width, height) in pixels of the name tag `tag` draws for `text`."""
  _check_font_size(size)
  pad = max(2, int(round(size * 0.25)))
  strip, _ = _ink(str(text), size, (0, 0, 0, 255))
  return strip.width + 2 * pad, _line_metrics(_font(size))[1] + 2 * pad


def tag(frame, text, top_left, size=13, colour=(0, 0, 0), background=(255, 255, 255, 200)):
  """A copy of `frame` with a name tag (text on a rounded box) whose corner is `top_left`."""
  frame = _check_frame(frame)
  _check_font_size(size)
  fill, back = _rgba(colour, 'colour'), _rgba(background, 'background')
  text = str(text)
  if not text:
    return frame.copy()
  pad = max(2, int(round(size * 0.25)))
  strip, _ = _ink(text, size, fill)
  box_width, box_height = tag_size(text, size)

  def paint(layer):
    ImageDraw.Draw(layer).rounded_rectangle(
        [0, 0, box_width - 1, box_height - 1], radius=max(1, pad), fill=back)
    layer.alpha_composite(strip, (pad, pad))

  return _blend(frame, (int(top_left[0]), int(top_left[1])), (box_width, box_height), paint)


def label(frame, text, xy, size=13, colour=(0, 0, 0), background=(255, 255, 255, 200)):
  """A copy of `frame` with a small text tag centred just above pixel `xy`.

  The tag is moved inside the frame where it would stick out.
  """
  frame = _check_frame(frame)
  _check_font_size(size)
  if not str(text):
    return frame.copy()
  box_width, box_height = tag_size(text, size)
  height, width = frame.shape[:2]
  gap = max(2, int(round(size * 0.3)))
  left = int(round(xy[0] - box_width / 2))
  top = int(round(xy[1])) - gap - box_height
  left = min(max(left, 0), max(width - box_width, 0))
  top = min(max(top, 0), max(height - box_height, 0))
  return tag(frame, text, (left, top), size, colour, background)


#: Where a tag may sit around its agent, tried in this order: right, left, above, below,
#: then the four diagonals (unit vectors, image rows grow downwards).
TAG_DIRECTIONS = ((1, 0), (-1, 0), (0, -1), (0, 1), (1, -1), (-1, -1), (1, 1), (-1, 1))


def _shared(boxes, others):
  """(n, m) areas (pixels) shared by n boxes and m boxes, each (left, top, right, bottom)."""
  boxes, others = np.asarray(boxes, float).reshape(-1, 4), np.asarray(others, float).reshape(-1, 4)
  w = (np.minimum(boxes[:, None, 2], others[None, :, 2]) -
       np.maximum(boxes[:, None, 0], others[None, :, 0]))
  h = (np.minimum(boxes[:, None, 3], others[None, :, 3]) -
       np.maximum(boxes[:, None, 1], others[None, :, 1]))
  return np.clip(w, 0, None) * np.clip(h, 0, None)


def place_tag(size, centre, clearance, obstacles, taken=(), frame_size=None, prefer=None,
              rivals=()):
  """Where a tag of `size` (w, h) goes beside the agent at pixel `centre`.

  The tag sits `clearance` pixels from the centre (the agent's radius and a gap) in one
  of `TAG_DIRECTIONS`, the one whose box covers the least of `obstacles` ((x, y, r)
  circles, by their bounding boxes: agents, discs, rings), of the boxes in `taken` (tags
  placed already) and of what lies outside `frame_size` (w, h), and whose middle is
  nearer its own agent than any of `rivals` (the other agents' centres), so a tag is read
  as its own agent's; `prefer` (a direction index) wins ties, so a tag does not hop from
  side to side while its agent moves.

  Returns:
    (left, top, direction index).
  """
  w, h = size
  cx, cy = centre
  d = np.array(TAG_DIRECTIONS, float)
  diagonal = (d[:, 0] != 0) & (d[:, 1] != 0)
  reach = np.where(diagonal, 0.71, 1.0) * clearance    # a diagonal's corner at the circle
  # The box's nearest edge (or corner) `clearance` away from the centre along d.
  left = cx + d[:, 0] * reach - np.where(d[:, 0] < 0, w, np.where(d[:, 0] > 0, 0, w / 2))
  top = cy + d[:, 1] * reach - np.where(d[:, 1] < 0, h, np.where(d[:, 1] > 0, 0, h / 2))
  boxes = np.column_stack([left, top, left + w, top + h])
  cost = np.zeros(len(d))
  if len(obstacles):
    c = np.asarray(obstacles, float).reshape(-1, 3)
    circles = np.column_stack([c[:, 0] - c[:, 2], c[:, 1] - c[:, 2], c[:, 0] + c[:, 2],
                               c[:, 1] + c[:, 2]])
    cost += _shared(boxes, circles).sum(axis=1)
  if len(taken):
    cost += 4 * _shared(boxes, taken).sum(axis=1)
  if frame_size is not None:
    cost += 8 * (w * h - _shared(boxes, (0, 0, frame_size[0], frame_size[1]))[:, 0])
  if len(rivals):
    middle = boxes[:, :2] + (w / 2, h / 2)
    own = np.hypot(middle[:, 0] - cx, middle[:, 1] - cy)
    r = np.asarray(rivals, float).reshape(-1, 2)
    nearer = np.hypot(middle[:, None, 0] - r[None, :, 0], middle[:, None, 1] - r[None, :, 1])
    cost += w * h * (nearer < own[:, None]).sum(axis=1)
  best = int(np.argmin(cost))                          # the first of equals in order
  if prefer is not None and cost[prefer] <= cost[best] + 1e-9:
    best = int(prefer)
  return int(round(left[best])), int(round(top[best])), best


def ring_pixels(shape, centre, radius, width=3):
  """(rows, columns) of the pixels of a circle outline `width` wide whose inner edge is
  `radius` pixels from `centre`, within a frame of `shape` (an end marker's ring)."""
  outer = float(radius) + width
  top, left = max(int(centre[1] - outer) - 1, 0), max(int(centre[0] - outer) - 1, 0)
  bottom = min(int(np.ceil(centre[1] + outer)) + 2, shape[0])
  right = min(int(np.ceil(centre[0] + outer)) + 2, shape[1])
  rows, cols = np.mgrid[top:bottom, left:right]
  d = np.hypot(cols + 0.5 - centre[0], rows + 0.5 - centre[1])
  inside = (d >= radius) & (d <= outer)
  return rows[inside], cols[inside]


def ring(frame, centre, radius, colour, width=3):
  """A copy of `frame` with a circle outline `width` wide just outside `radius` pixels
  from `centre` (an end marker's ring, as in Figure 10)."""
  frame = _check_frame(frame)
  out = frame.copy()
  rows, cols = ring_pixels(frame.shape, centre, radius, width)
  out[rows, cols] = _rgba(colour, 'colour')[:3]
  return out


def highlight(frame, box, colour=(255, 196, 0), alpha=0.45):
  """A copy of `frame` with `box` (left, top, right, bottom) tinted by `colour`."""
  frame = _check_frame(frame)
  out = frame.copy()
  left, top = max(int(box[0]), 0), max(int(box[1]), 0)
  right, bottom = min(int(np.ceil(box[2])), frame.shape[1]), min(int(np.ceil(box[3])),
                                                                 frame.shape[0])
  if right > left and bottom > top:
    region = out[top:bottom, left:right].astype(np.float32)
    out[top:bottom, left:right] = (region * (1 - alpha) +
                                   np.asarray(colour[:3], np.float32) * alpha).astype(np.uint8)
  return out


def hstack_panel(frame, panel):
  """`panel` placed right of `frame`; the shorter one is padded with white below."""
  frame = _check_frame(frame, 'frame')
  panel = _check_frame(panel, 'panel')
  height = max(frame.shape[0], panel.shape[0])
  canvas = np.full((height, frame.shape[1] + panel.shape[1], 3), 255, np.uint8)
  canvas[:frame.shape[0], :frame.shape[1]] = frame
  canvas[:panel.shape[0], frame.shape[1]:] = panel
  return canvas
