"""Pure PIL/numpy drawing helpers: video overlays, network panels and simple charts.

Frames are uint8 RGB numpy arrays of shape (H, W, 3). The overlay helpers
(`text_block`, `label`, `side_by_side`, `hstack_panel`) never modify their input;
they return a new frame. `network_panel` draws the learner's Sequence and
Interaction Networks as in Figure 7 of Crabbe & Dyer; `line_plot` and `bar_chart`
write PNG figures without matplotlib.

Text uses PIL's default font: the scalable one (`ImageFont.load_default(size=...)`,
Pillow >= 10.1 with FreeType) when available, else the fixed bitmap font.
The charts and the network panel are drawn at twice their size and downsampled,
which antialiases the lines.
"""

import functools
import math
import numbers

import numpy as np
from PIL import Image
from PIL import ImageDraw
from PIL import ImageFont

# Twelve distinct, non-grey colours (Figure 8 of the paper plots 12 series).
PALETTE = (
    (31, 119, 180),   # blue
    (255, 127, 14),   # orange
    (44, 160, 44),    # green
    (214, 39, 40),    # red
    (148, 103, 189),  # purple
    (140, 86, 75),    # brown
    (227, 119, 194),  # pink
    (188, 189, 34),   # olive
    (23, 190, 207),   # cyan
    (0, 0, 128),      # navy
    (128, 0, 64),     # wine
    (0, 128, 128),    # teal
)
# Series with index >= DASHED_FROM are drawn dashed.
DASHED_FROM = 6

_WHITE = (255, 255, 255)
_DARK = (30, 30, 30)
_AXIS = (60, 60, 60)
_GRID = (225, 225, 225)
_POSITIVE = (30, 90, 200)
_NEGATIVE = (200, 50, 40)
_SUPERSAMPLE = 2


# ----------------------------------------------------------------------------
# Validation and low-level helpers.


@functools.lru_cache(maxsize=None)
def _font(size):
  """The default PIL font at `size` pixels (the fixed bitmap font on old Pillow)."""
  size = max(1, int(round(size)))
  try:
    return ImageFont.load_default(size=size)
  except TypeError:  # Pillow < 10.1: no size argument.
    return ImageFont.load_default()


def _check_size(width, height):
  """Raises ValueError unless width and height are positive integers."""
  for name, value in (('width', width), ('height', height)):
    if (not isinstance(value, numbers.Integral) or isinstance(value, bool)
        or value <= 0):
      raise ValueError(f'{name} must be a positive integer, got {value!r}')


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


def _rgba(colour, name='colour'):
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


def _text_size(font, text):
  """(width, height) of `text` in `font`, from its ink box."""
  left, top, right, bottom = font.getbbox(text)
  return right - left, bottom - top


def _line_height(font):
  """A line spacing for `font` that fits ascenders and descenders."""
  left, top, right, bottom = font.getbbox('Ag|')
  return bottom - top


def _text(draw, xy, text, font, fill, anchor='la'):
  """Draws `text` with its ink box anchored at `xy` ('l'/'m'/'r' + 't'/'m'/'b').

  Anchoring is done here rather than by PIL so the bitmap fallback font works too.
  """
  left, top, right, bottom = draw.textbbox((0, 0), text, font=font)
  x, y = xy
  horizontal, vertical = anchor[0], anchor[1]
  if horizontal == 'm':
    x -= (right - left) / 2
  elif horizontal == 'r':
    x -= right - left
  if vertical == 'm':
    y -= (bottom - top) / 2
  elif vertical in ('b', 'd'):
    y -= bottom - top
  draw.text((x - left, y - top), text, font=font, fill=fill)


def _fit_text(text, font, max_width):
  """`text`, shortened with '..' if needed so it is at most `max_width` wide."""
  if _text_size(font, text)[0] <= max_width:
    return text
  while len(text) > 1 and _text_size(font, text + '..')[0] > max_width:
    text = text[:-1]
  return text + '..'


def _as_lines(lines):
  """A list of strings from a string (split on newlines) or a sequence of values."""
  if isinstance(lines, str):
    return lines.split('\n')
  return [str(line) for line in lines]


def _downsample(image, width, height):
  """The supersampled `image` resized to (width, height) as a uint8 RGB array."""
  image = image.convert('RGB').resize((width, height), Image.LANCZOS)
  return np.asarray(image, dtype=np.uint8)


def _save_png(path, array):
  """Writes the RGB array as a PNG at `path`; returns `path`."""
  Image.fromarray(array, 'RGB').save(path, format='PNG')
  return path


# ----------------------------------------------------------------------------
# Video overlays.


def text_block(frame, lines, xy=(8, 8), size=14, colour=(255, 255, 255),
               background=(0, 0, 0, 160)):
  """A copy of `frame` with `lines` of text on a semi-transparent box at `xy`."""
  frame = _check_frame(frame)
  _check_font_size(size)
  fill = _rgba(colour, 'colour')
  back = _rgba(background, 'background')
  lines = _as_lines(lines)
  if not lines or not any(lines):
    return frame.copy()
  font = _font(size)
  pad = max(2, int(round(size * 0.3)))
  line_height = _line_height(font)
  spacing = max(1, int(round(size * 0.25)))
  text_width = max(_text_size(font, line)[0] for line in lines)
  box_width = text_width + 2 * pad
  box_height = len(lines) * line_height + (len(lines) - 1) * spacing + 2 * pad
  x, y = int(xy[0]), int(xy[1])

  base = Image.fromarray(frame, 'RGB').convert('RGBA')
  overlay = Image.new('RGBA', base.size, (0, 0, 0, 0))
  draw = ImageDraw.Draw(overlay)
  draw.rectangle([x, y, x + box_width - 1, y + box_height - 1], fill=back)
  ascent_offset = font.getbbox('Ag|')[1]
  for i, line in enumerate(lines):
    top = y + pad + i * (line_height + spacing)
    draw.text((x + pad, top - ascent_offset), line, font=font, fill=fill)
  return np.asarray(Image.alpha_composite(base, overlay).convert('RGB'))


def label(frame, text, xy, size=13, colour=(0, 0, 0), background=(255, 255, 255, 200)):
  """A copy of `frame` with a small text tag centred just above pixel `xy`."""
  frame = _check_frame(frame)
  _check_font_size(size)
  fill = _rgba(colour, 'colour')
  back = _rgba(background, 'background')
  text = str(text)
  if not text:
    return frame.copy()
  font = _font(size)
  pad = max(2, int(round(size * 0.25)))
  text_width, _ = _text_size(font, text)
  line_height = _line_height(font)
  box_width = text_width + 2 * pad
  box_height = line_height + 2 * pad
  height, width = frame.shape[:2]
  gap = max(2, int(round(size * 0.3)))
  left = int(round(xy[0] - box_width / 2))
  top = int(round(xy[1])) - gap - box_height
  # Keep the tag inside the frame where possible.
  left = min(max(left, 0), max(width - box_width, 0))
  top = min(max(top, 0), max(height - box_height, 0))

  base = Image.fromarray(frame, 'RGB').convert('RGBA')
  overlay = Image.new('RGBA', base.size, (0, 0, 0, 0))
  draw = ImageDraw.Draw(overlay)
  draw.rounded_rectangle([left, top, left + box_width - 1, top + box_height - 1],
                         radius=max(1, pad), fill=back)
  _text(draw, (left + box_width / 2, top + pad), text, font, fill, 'mt')
  return np.asarray(Image.alpha_composite(base, overlay).convert('RGB'))


def side_by_side(frames, gap=8, background=(255, 255, 255), captions=None):
  """Frames concatenated left to right with `gap` pixels between, optional captions."""
  frames = [_check_frame(f, f'frames[{i}]') for i, f in enumerate(frames)]
  if not frames:
    raise ValueError('frames is empty: need at least one frame')
  if not isinstance(gap, numbers.Integral) or gap < 0:
    raise ValueError(f'gap must be a non-negative integer, got {gap!r}')
  back = _rgba(background, 'background')[:3]
  if captions is not None:
    captions = [str(c) for c in captions]
    if len(captions) != len(frames):
      raise ValueError(f'captions has {len(captions)} entries but there are '
                       f'{len(frames)} frames')
  height = max(f.shape[0] for f in frames)
  width = sum(f.shape[1] for f in frames) + gap * (len(frames) - 1)
  caption_height = 0
  if captions:
    caption_size = int(np.clip(height / 18, 12, 28))
    font = _font(caption_size)
    caption_height = _line_height(font) + 2 * max(3, caption_size // 3)
  canvas = np.empty((height + caption_height, width, 3), np.uint8)
  canvas[:] = back
  x = 0
  lefts = []
  for f in frames:
    canvas[:f.shape[0], x:x + f.shape[1]] = f
    lefts.append(x)
    x += f.shape[1] + gap
  if not captions:
    return canvas
  image = Image.fromarray(canvas, 'RGB')
  draw = ImageDraw.Draw(image)
  for left, f, caption in zip(lefts, frames, captions):
    text = _fit_text(caption, font, f.shape[1])
    _text(draw, (left + f.shape[1] / 2, height + caption_height / 2), text, font,
          _DARK, 'mm')
  return np.asarray(image)


def hstack_panel(frame, panel):
  """`panel` placed right of `frame`; the shorter one is padded with white below."""
  frame = _check_frame(frame, 'frame')
  panel = _check_frame(panel, 'panel')
  height = max(frame.shape[0], panel.shape[0])
  canvas = np.full((height, frame.shape[1] + panel.shape[1], 3), 255, np.uint8)
  canvas[:frame.shape[0], :frame.shape[1]] = frame
  canvas[:panel.shape[0], frame.shape[1]:] = panel
  return canvas


# ----------------------------------------------------------------------------
# The learner's networks (Figure 7).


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


def _unique(names):
  """`names` without repeats, in order of first appearance."""
  return list(dict.fromkeys(names))


def _column_ys(count, top, bottom):
  """`count` evenly spaced row centres between `top` and `bottom`."""
  step = (bottom - top) / max(count, 1)
  return [top + (i + 0.5) * step for i in range(count)]


def network_panel(sequence, interaction, width, height, title='Learner networks'):
  """The Sequence (detection -> goal) and Interaction (detection -> interaction) nets.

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
  _check_size(width, height)
  sequence = _check_connections(sequence, 'sequence')
  interaction = _check_connections(interaction, 'interaction')
  s = _SUPERSAMPLE
  W, H = width * s, height * s
  image = Image.new('RGBA', (W, H), (250, 250, 246, 255))
  draw = ImageDraw.Draw(image)
  margin = max(3 * s, int(min(W, H) * 0.02))

  title_size = np.clip(min(width / 16, height / 20), 9, 20) * s
  title_font = _font(title_size)
  title_text = _fit_text(str(title), title_font, W - 2 * margin)
  _text(draw, (W / 2, margin), title_text, title_font, _DARK, 'mt')
  top = margin + _line_height(title_font) + margin

  detections = _unique([d for d, _, _ in sequence] + [d for d, _, _ in interaction])
  goals = _unique(g for _, g, _ in sequence)
  outputs = _unique(o for _, o, _ in interaction)
  if not detections:
    font = _font(np.clip(width / 22, 8, 16) * s)
    _text(draw, (W / 2, (top + H) / 2), _fit_text('no connections yet', font, W),
          font, (110, 110, 110), 'mm')
    return _downsample(image, width, height)

  # Column headers.
  header_size = np.clip(min(width / 24, height / 30), 7, 13) * s
  header_font = _font(header_size)
  headers_y = top
  top += _line_height(header_font) + margin
  bottom = H - margin

  # The largest font (<= 14 px) at which the three name columns, with two gaps for
  # the lines, fit across and the rows fit down; names are shortened if even the
  # smallest font is too wide.
  rows = max(len(detections), len(goals), len(outputs))
  dot = max(2 * s, int(round(2.5 * s)))
  available = W - 2 * margin - 8 * dot - 2 * 0.1 * W
  size = 14 * s
  while True:
    font = _font(size)
    widths = [max((_text_size(font, n)[0] for n in names), default=0)
              for names in (goals, detections, outputs)]
    row_fits = rows * _line_height(font) * 1.3 <= bottom - top
    if (sum(widths) <= available and row_fits) or size <= 7 * s:
      break
    size -= s
  if sum(widths) > available:
    scale = max(available, 0) / sum(widths)
    widths = [w * scale for w in widths]
  goal_right = margin + widths[0]                     # goal names end here,
  goal_dot = goal_right + 2 * dot                     # their dots,
  centre = (goal_dot + W - margin - widths[2] - 2 * dot) / 2
  det_left = centre - widths[1] / 2 - 2 * dot         # detection left dots,
  det_right = centre + widths[1] / 2 + 2 * dot        # detection right dots,
  out_dot = W - margin - widths[2] - 2 * dot          # interaction dots,
  out_left = out_dot + 2 * dot                        # interaction names start here.

  for text, x in (('Sequence', (goal_dot + det_left) / 2),
                  ('Detection', centre),
                  ('Interaction', (det_right + out_dot) / 2)):
    _text(draw, (x, headers_y), _fit_text(text, header_font, W / 3), header_font,
          (100, 100, 100), 'mt')

  det_y = dict(zip(detections, _column_ys(len(detections), top, bottom)))
  goal_y = dict(zip(goals, _column_ys(len(goals), top, bottom)))
  out_y = dict(zip(outputs, _column_ys(len(outputs), top, bottom)))

  # Connections, on their own layer so their alpha blends.
  weights = [abs(w) for _, _, w in sequence + interaction if w != 0]
  biggest = max(weights, default=1.0)
  links = Image.new('RGBA', (W, H), (0, 0, 0, 0))
  link_draw = ImageDraw.Draw(links)
  for connections, target_x, target_y, source_x in (
      (sequence, goal_dot, goal_y, det_left),
      (interaction, out_dot, out_y, det_right)):
    for detection, target, weight in connections:
      if weight == 0:
        continue
      strength = abs(weight) / biggest
      colour = _POSITIVE if weight > 0 else _NEGATIVE
      alpha = int(round(70 + 185 * strength))
      line_width = max(1, int(round((0.6 + 2.4 * strength) * s)))
      link_draw.line([(source_x, det_y[detection]), (target_x, target_y[target])],
                     fill=colour + (alpha,), width=line_width)
  image = Image.alpha_composite(image, links)
  draw = ImageDraw.Draw(image)

  def node(x, y):
    draw.ellipse([x - dot, y - dot, x + dot, y + dot], fill=_DARK)

  for name, y in det_y.items():
    node(det_left, y)
    node(det_right, y)
    _text(draw, (centre, y), _fit_text(name, font, widths[1]), font, _DARK, 'mm')
  for name, y in goal_y.items():
    node(goal_dot, y)
    _text(draw, (goal_right, y), _fit_text(name, font, widths[0]), font, _DARK, 'rm')
  for name, y in out_y.items():
    node(out_dot, y)
    _text(draw, (out_left, y), _fit_text(name, font, widths[2]), font, _DARK, 'lm')
  return _downsample(image, width, height)


# ----------------------------------------------------------------------------
# Charts.


def _nice_ticks(low, high, count=5):
  """About `count` round tick values within [low, high]."""
  span = high - low
  raw = span / max(count - 1, 1)
  magnitude = 10 ** math.floor(math.log10(raw))
  for factor in (1, 2, 2.5, 5, 10):
    step = factor * magnitude
    if span / step <= count - 1 + 0.5:
      break
  first = math.ceil(low / step - 1e-9) * step
  ticks = []
  value = first
  while value <= high + step * 1e-9:
    ticks.append(0.0 if abs(value) < step * 1e-9 else value)
    value = first + len(ticks) * step
  return ticks, step


def _tick_text(value, step):
  """A short label for tick `value` on an axis with spacing `step`."""
  if value != 0 and (abs(value) >= 1e5 or abs(value) < 1e-3):
    return f'{value:.3g}'
  decimals = max(0, -math.floor(math.log10(step) + 1e-9))
  if step * 10 ** decimals % 1 > 1e-6:  # e.g. step 0.25.
    decimals += 1
  return f'{value:.{decimals}f}'


def _limits(values, pad_fraction):
  """(low, high) covering `values`, padded; a degenerate range is widened."""
  low, high = float(min(values)), float(max(values))
  if high == low:
    spread = abs(low) * 0.1 or 0.5
    return low - spread, high + spread
  pad = (high - low) * pad_fraction
  return low - pad, high + pad


def _check_limits(limits, name):
  """Returns (low, high) floats with low < high, or raises ValueError."""
  try:
    low, high = (float(v) for v in limits)
  except (TypeError, ValueError):
    raise ValueError(f'{name} must be (low, high), got {limits!r}') from None
  if not (math.isfinite(low) and math.isfinite(high)) or low >= high:
    raise ValueError(f'{name} must be finite with low < high, got {limits!r}')
  return low, high


def _dashed_line(draw, points, fill, width, dash, gap):
  """Draws the polyline `points` as dashes of length `dash` separated by `gap`."""
  period = dash + gap
  phase = 0.0  # distance travelled along the pattern.
  for (x0, y0), (x1, y1) in zip(points[:-1], points[1:]):
    length = math.hypot(x1 - x0, y1 - y0)
    travelled = 0.0
    while travelled < length:
      in_dash = phase < dash
      remaining = (dash - phase) if in_dash else (period - phase)
      step = min(remaining, length - travelled)
      if in_dash:
        a, b = travelled / length, (travelled + step) / length
        draw.line([(x0 + (x1 - x0) * a, y0 + (y1 - y0) * a),
                   (x0 + (x1 - x0) * b, y0 + (y1 - y0) * b)], fill=fill, width=width)
      travelled += step
      phase = (phase + step) % period


def _vertical_text(image, xy, text, font, fill):
  """Pastes `text` rotated 90 degrees (reading upwards) centred at `xy`."""
  text_width, text_height = _text_size(font, text)
  pad = 4
  strip = Image.new('RGBA', (text_width + 2 * pad, _line_height(font) + 2 * pad),
                    (0, 0, 0, 0))
  _text(ImageDraw.Draw(strip), (pad, pad), text, font, fill, 'lt')
  strip = strip.rotate(90, expand=True)
  x = int(round(xy[0] - strip.width / 2))
  y = int(round(xy[1] - strip.height / 2))
  image.alpha_composite(strip, (max(x, 0), max(y, 0)))


class _Axes:
  """A plot area on a supersampled canvas, with data-to-pixel mapping and axes."""

  def __init__(self, image, box, xlim, ylim, font):
    self.image = image
    self.draw = ImageDraw.Draw(image)
    self.left, self.top, self.right, self.bottom = box
    self.xlim, self.ylim = xlim, ylim
    self.font = font

  def x(self, value):
    """Pixel column of data x `value`."""
    low, high = self.xlim
    return self.left + (value - low) / (high - low) * (self.right - self.left)

  def y(self, value):
    """Pixel row of data y `value`."""
    low, high = self.ylim
    return self.bottom - (value - low) / (high - low) * (self.bottom - self.top)

  def frame(self, s, xticks=True):
    """Draws grid lines, tick labels and the axis lines."""
    draw, font = self.draw, self.font
    tick = 4 * s
    yticks, ystep = _nice_ticks(*self.ylim)
    for value in yticks:
      y = self.y(value)
      draw.line([(self.left, y), (self.right, y)], fill=_GRID, width=s)
      draw.line([(self.left - tick, y), (self.left, y)], fill=_AXIS, width=s)
      _text(draw, (self.left - tick - 3 * s, y), _tick_text(value, ystep), font, _DARK,
            'rm')
    if xticks:
      ticks, xstep = _nice_ticks(*self.xlim)
      for value in ticks:
        x = self.x(value)
        draw.line([(x, self.top), (x, self.bottom)], fill=_GRID, width=s)
        draw.line([(x, self.bottom), (x, self.bottom + tick)], fill=_AXIS, width=s)
        _text(draw, (x, self.bottom + tick + 3 * s), _tick_text(value, xstep), font,
              _DARK, 'mt')
    draw.line([(self.left, self.top), (self.left, self.bottom),
               (self.right, self.bottom)], fill=_AXIS, width=s)


def _check_series(series):
  """Returns `series` as a list of (name, x, y) float arrays, or raises ValueError."""
  series = list(series)
  if not series:
    raise ValueError('series is empty: need at least one (name, x, y)')
  result = []
  for i, entry in enumerate(series):
    try:
      name, x, y = entry
    except (TypeError, ValueError):
      raise ValueError(f'series[{i}] must be (name, x, y), got {entry!r}') from None
    try:
      x = np.asarray(x, dtype=float)
      y = np.asarray(y, dtype=float)
    except (TypeError, ValueError):
      raise ValueError(f'series[{i}] ({name!r}) x and y must be numbers') from None
    if x.ndim != 1 or y.ndim != 1:
      raise ValueError(f'series[{i}] ({name!r}) x and y must be 1-D, got shapes '
                       f'{x.shape} and {y.shape}')
    if len(x) != len(y):
      raise ValueError(f'series[{i}] ({name!r}) x and y lengths differ: '
                       f'{len(x)} != {len(y)}')
    if len(x) == 0:
      raise ValueError(f'series[{i}] ({name!r}) is empty')
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
      raise ValueError(f'series[{i}] ({name!r}) has non-finite values')
    result.append((str(name), x, y))
  return result


def _chart_canvas(width, height, aspect, reference, title_scale):
  """A supersampled white canvas with fonts sized for a chart of width x height."""
  s = _SUPERSAMPLE
  image = Image.new('RGBA', (width * s, height * s), _WHITE + (255,))
  draw = ImageDraw.Draw(image)
  base = np.clip(min(width, height * aspect) / reference[0] * reference[1], 8, 16)
  font = _font(base * s)
  return (image, draw, base, font, _font(base * title_scale * s),
          int(round(base * 0.8 * s)), _line_height(font))


def line_plot(path, series, title, xlabel, ylabel, width=800, height=500, ylim=None):
  """Writes a PNG line chart of `series` [(name, x, y), ...] with a legend; returns path.

  Up to 12 series get distinct colours (series 6-11 dashed); further series reuse them.
  """
  _check_size(width, height)
  series = _check_series(series)
  if ylim is not None:
    ylim = _check_limits(ylim, 'ylim')
  s = _SUPERSAMPLE
  W, H = width * s, height * s
  image, draw, base, font, title_font, margin, line_height = _chart_canvas(
      width, height, aspect=1.6, reference=(800, 13), title_scale=1.35)

  xlim = _limits(np.concatenate([x for _, x, _ in series]), 0.0)
  if ylim is None:
    ylim = _limits(np.concatenate([y for _, _, y in series]), 0.05)
  yticks, ystep = _nice_ticks(*ylim)
  ytick_width = max(_text_size(font, _tick_text(v, ystep))[0] for v in yticks)

  names = [_fit_text(name, font, W * 0.3) for name, _, _ in series]
  swatch = int(round(28 * s * base / 13))
  legend_width = swatch + margin // 2 + max(_text_size(font, n)[0] for n in names)
  left = margin + line_height + margin + ytick_width + 7 * s
  top = margin + _line_height(title_font) + margin
  right = W - margin - legend_width - margin
  bottom = H - margin - line_height - margin - line_height - 7 * s
  if right - left < 20 * s or bottom - top < 20 * s:
    raise ValueError(f'width {width} x height {height} is too small for the plot '
                     'area, labels and legend')

  _text(draw, ((left + right) / 2, margin), _fit_text(str(title), title_font, W),
        title_font, _DARK, 'mt')
  _text(draw, ((left + right) / 2, H - margin), str(xlabel), font, _DARK, 'mb')
  _vertical_text(image, (margin + line_height / 2, (top + bottom) / 2), str(ylabel),
                 font, _DARK)
  axes = _Axes(image, (left, top, right, bottom), xlim, ylim, font)
  axes.frame(s)

  # Lines go on a layer the size of the plot area, which clips them to it.
  layer = Image.new('RGBA', (int(right - left) + 1, int(bottom - top) + 1), (0, 0, 0, 0))
  layer_draw = ImageDraw.Draw(layer)
  line_width = 2 * s
  for i, (_, x, y) in enumerate(series):
    colour = PALETTE[i % len(PALETTE)] + (255,)
    points = [(axes.x(a) - left, axes.y(b) - top) for a, b in zip(x, y)]
    if len(points) == 1:
      (px, py), r = points[0], 2 * line_width
      layer_draw.ellipse([px - r, py - r, px + r, py + r], fill=colour)
    elif i % len(PALETTE) >= DASHED_FROM:
      _dashed_line(layer_draw, points, colour, line_width, 7 * s, 4 * s)
    else:
      layer_draw.line(points, fill=colour, width=line_width, joint='curve')
  image.alpha_composite(layer, (int(left), int(top)))

  # Legend, to the right of the plot area.
  draw = ImageDraw.Draw(image)
  legend_left = right + margin
  row = line_height * 1.45
  for i, name in enumerate(names):
    y = top + (i + 0.5) * row
    if y > H - margin:
      break
    colour = PALETTE[i % len(PALETTE)]
    points = [(legend_left, y), (legend_left + swatch, y)]
    if i % len(PALETTE) >= DASHED_FROM:
      _dashed_line(draw, points, colour, line_width, 7 * s, 4 * s)
    else:
      draw.line(points, fill=colour, width=line_width)
    _text(draw, (legend_left + swatch + margin // 2, y), name, font, _DARK, 'lm')
  return _save_png(path, _downsample(image, width, height))


def bar_chart(path, labels, values, errors=None, title='', ylabel='', width=600,
              height=400, reference=None):
  """Writes a PNG bar chart with optional error bars and reference ticks; returns path.

  Args:
    path: Where to write the PNG.
    labels: One name per bar.
    values: One height per bar.
    errors: Optional symmetric error per bar (non-negative), drawn as capped bars.
    title: Heading above the chart.
    ylabel: Label of the value axis.
    width: Image width in pixels.
    height: Image height in pixels.
    reference: Optional value per bar (None to skip a bar), drawn as a black
      horizontal tick across the bar, e.g. the paper's numbers.
  """
  _check_size(width, height)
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
  if reference is not None:
    reference = list(reference)
    if len(reference) != len(labels):
      raise ValueError(f'reference must have one per label: {len(labels)} labels, '
                       f'{len(reference)} reference values')
    try:
      reference = [None if r is None else float(r) for r in reference]
    except (TypeError, ValueError):
      raise ValueError('reference entries must be numbers or None') from None
    if any(r is not None and not math.isfinite(r) for r in reference):
      raise ValueError('reference has non-finite entries')

  s = _SUPERSAMPLE
  W, H = width * s, height * s
  image, draw, base, font, title_font, margin, line_height = _chart_canvas(
      width, height, aspect=1.5, reference=(600, 12), title_scale=1.3)

  spread = errors if errors is not None else np.zeros_like(values)
  extremes = list(values + spread) + list(values - spread) + [0.0]
  extremes += [r for r in (reference or []) if r is not None]
  low, high = min(extremes), max(extremes)
  if high == low:
    high = low + 1.0
  pad = (high - low) * 0.08
  ylim = (low - pad if low < 0 else 0.0, high + pad if high > 0 else 0.0)
  yticks, ystep = _nice_ticks(*ylim)
  ytick_width = max(_text_size(font, _tick_text(v, ystep))[0] for v in yticks)

  has_title = bool(str(title))
  left = margin + (line_height + margin if str(ylabel) else 0) + ytick_width + 7 * s
  top = margin + (_line_height(title_font) + margin if has_title else line_height)
  right = W - margin
  bottom = H - margin - line_height - 5 * s
  if reference is not None:
    bottom -= line_height + margin // 2
  if right - left < 4 * s * len(labels) or bottom - top < 20 * s:
    raise ValueError(f'width {width} x height {height} is too small for the chart')

  if has_title:
    _text(draw, ((left + right) / 2, margin), _fit_text(str(title), title_font, W),
          title_font, _DARK, 'mt')
  if str(ylabel):
    _vertical_text(image, (margin + line_height / 2, (top + bottom) / 2), str(ylabel),
                   font, _DARK)
  axes = _Axes(image, (left, top, right, bottom), (0.0, float(len(labels))), ylim, font)
  axes.frame(s, xticks=False)
  draw = ImageDraw.Draw(image)

  slot = (right - left) / len(labels)
  bar = slot * 0.6
  zero = axes.y(0.0)
  for i, (name, value) in enumerate(zip(labels, values)):
    centre = left + (i + 0.5) * slot
    y = axes.y(value)
    draw.rectangle([centre - bar / 2, min(y, zero), centre + bar / 2, max(y, zero)],
                   fill=PALETTE[0], outline=(20, 70, 120), width=s)
    if errors is not None and errors[i] > 0:
      y0, y1 = axes.y(value - errors[i]), axes.y(value + errors[i])
      cap = bar * 0.2
      draw.line([(centre, y0), (centre, y1)], fill=_DARK, width=s)
      draw.line([(centre - cap, y0), (centre + cap, y0)], fill=_DARK, width=s)
      draw.line([(centre - cap, y1), (centre + cap, y1)], fill=_DARK, width=s)
    if reference is not None and reference[i] is not None:
      y = axes.y(reference[i])
      draw.line([(centre - bar * 0.6, y), (centre + bar * 0.6, y)], fill=(0, 0, 0),
                width=3 * s)
    _text(draw, (centre, bottom + 5 * s), _fit_text(name, font, slot * 0.95), font,
          _DARK, 'mt')
  if reference is not None:
    y = H - margin - line_height / 2
    key = int(round(20 * s * base / 12))
    text = 'reference'
    text_width = _text_size(font, text)[0]
    x = right - text_width - key - margin // 2
    draw.line([(x, y), (x + key, y)], fill=(0, 0, 0), width=3 * s)
    _text(draw, (x + key + margin // 2, y), text, font, _DARK, 'lm')
  return _save_png(path, _downsample(image, width, height))
