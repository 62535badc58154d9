"""Arena layouts: what discs a DiscoTech world holds, how big, and where they spawn.

A layout is plain data, validated when it is made. Positions of fixed discs may be a
value or a ``dm_control.composer.variation`` distribution; scattered discs and agents
are placed at random in their regions, without overlap, from the episode's
``random_state``.
"""

import dataclasses
from typing import Any, Optional, Tuple

import numpy as np
from dm_control.composer import variation

from vimaxson_mj.world import chain
from vimaxson_mj import vocabulary

Region = Tuple[float, float, float, float]  # x_min, y_min, x_max, y_max
#: The largest share of a region that its scattered discs (each with half the spawn
#: clearance round it) may cover. Random placement jams near 0.5: the wall's 32 red discs
#: cover 0.42 of their band and always fit; 36 cover 0.48 and failed in 2 of 3 seeds.
MAX_FILL = 0.45
#: How far from the line between the ends a laid disc's centre may lie, in agent radii
#: (`building`'s corridor).
LAID_HALF_WIDTH = 2.5
#: What an agent's body may feel as a wall (`Layout.felt_walls`).
FELT_WALLS = ('reach', 'immovable')
#: How vision reads distance (`Layout.distance_sense`, `senses`): linear in the gap over
#: the sensor range, or from the object's apparent (angular) size.
DISTANCE_SENSES = ('linear', 'apparent-size')
#: What a vision sensor pair reads (`Layout.closest`, `senses.vision`): the closest object
#: of its colour in its own half of the field, or the closest in the whole field.
CLOSEST = ('each-half', 'whole-field')
#: Discs per square metre of a hexagonal packing, times the disc radius squared.
HEX_DENSITY = 1 / (2 * np.sqrt(3))
#: The largest arena (half its side, m): 25 times the default; every length of a layout
#: (radii, distances, region corners) is finite and within this of the centre.
MAX_ARENA_HALF_SIZE = 50.0
#: The most discs in one group and agents in a layout: each is a MuJoCo body, and the
#: model and the per-step sensing grow with them (the wall scene has 34 discs, 2 agents).
MAX_DISCS, MAX_AGENTS = 2000, 16


def check_choice(name, value, choices):
  """ValueError naming `name` unless `value` is one of `choices`."""
  if value not in choices:
    raise ValueError(f'unknown {name} {value!r}: valid values are {list(choices)}')


def _plain_xy(value):
  """A fixed position as an (x, y) float array, or None for a distribution."""
  if isinstance(value, variation.Variation):
    return None
  try:
    xy = np.asarray(value, dtype=float)
  except (TypeError, ValueError):
    raise ValueError(f'a disc position must be (x, y), got {value!r}') from None
  if xy.shape != (2,):
    raise ValueError(f'a disc position must be (x, y), got {value!r}')
  return xy


def _check_region(region, what):
  """Raises ValueError unless `region` is a non-empty (x0, y0, x1, y1) box of finite
  numbers."""
  if region is None:
    return
  try:
    box = np.asarray(region, dtype=float)
  except (TypeError, ValueError):
    box = None
  if box is None or box.shape != (4,) or not np.all(np.isfinite(box)):
    raise ValueError(f'{what}: region must be (x_min, y_min, x_max, y_max), four finite '
                     f'numbers, got {region}')
  if not region[0] < region[2] or not region[1] < region[3]:
    raise ValueError(f'{what}: region must be (x_min, y_min, x_max, y_max) with '
                     f'min < max, got {region}')


@dataclasses.dataclass(frozen=True)
class DiscGroup:
  """`count` discs of one kind (and colour), fixed at `positions` or scattered in `region`.

  `positions`, if given, is a sequence of (x, y) values or distributions, one per disc;
  such discs are fixed (no joints) when `fixed` is true. Otherwise discs are movable
  and scattered in `region` (default: the whole arena).
  """

  kind: str
  count: int = 1
  colour: Optional[str] = None
  region: Optional[Region] = None
  positions: Optional[Tuple[Any, ...]] = None
  fixed: bool = False
  radius: Optional[float] = None

  def check(self, palette):
    """Raises ValueError naming what is wrong with this group."""
    if self.kind not in vocabulary.OBJECT_KINDS or self.kind == 'agent':
      raise ValueError(f'unknown object kind {self.kind!r}: valid kinds are '
                       f'{[k for k in vocabulary.OBJECT_KINDS if k != "agent"]}')
    if self.kind in vocabulary.COLOURED_KINDS:
      if self.colour is None:
        raise ValueError(f'a {self.kind} group needs a colour from {list(palette)}')
      vocabulary.check_colour(self.colour, palette)
    elif self.colour is not None:
      raise ValueError(f'{self.kind} discs have no palette colour (got {self.colour!r})')
    if (isinstance(self.count, bool) or not isinstance(self.count, (int, np.integer))
        or self.count < 0):
      raise ValueError(f'{self.kind} group: count must be a whole number >= 0, got '
                       f'{self.count!r}')
    if self.positions is not None and len(self.positions) != self.count:
      raise ValueError(f'{self.kind} group: {len(self.positions)} positions for '
                       f'{self.count} discs')
    if self.fixed and self.positions is None:
      raise ValueError(f'{self.kind} group: fixed discs need positions')
    for value in self.positions or ():
      xy = _plain_xy(value)
      if xy is not None and not np.all(np.isfinite(xy)):
        raise ValueError(f'{self.kind} group: position {tuple(value)} is not finite')
    if self.radius is not None and not 0 < self.radius <= MAX_ARENA_HALF_SIZE:
      raise ValueError(f'{self.kind} group: radius must be > 0 and at most '
                       f'{MAX_ARENA_HALF_SIZE:g} m, got {self.radius}')
    _check_region(self.region, f'{self.kind} group')


@dataclasses.dataclass(frozen=True)
class Layout:
  """The arena: its size, the agents, and the groups of discs, with spawn rules."""

  groups: Tuple[DiscGroup, ...]
  palette: Tuple[str, ...] = vocabulary.DEFAULT_PALETTE
  n_agents: int = 2
  arena_half_size: float = 2.0
  agent_radius: float = 0.12
  disc_radius: float = 0.08
  agent_region: Optional[Region] = None
  keep_out: Tuple[Region, ...] = ()
  sensor_range: Optional[float] = None
  spawn_clearance: float = 0.04
  follow_distance: Optional[float] = None
  #: What the body feels as a wall (`senses.touching_wall`): 'reach', the reach walls
  #: only, or 'immovable', also any disc it cannot push (fixed, or laid in place).
  felt_walls: str = 'reach'
  #: Whether a nearer object hides what lies behind it from vision (`senses.occluded`).
  occlusion: bool = False
  #: How vision reads distance: one of DISTANCE_SENSES.
  distance_sense: str = 'linear'
  #: Which closest object the vision sensors read: one of CLOSEST. The model reads the
  #: one closest of a colour in the whole field; 'each-half' is the earlier reading.
  closest: str = 'whole-field'

  def __post_init__(self):
    object.__setattr__(self, 'palette', vocabulary.check_palette(self.palette))
    object.__setattr__(self, 'groups', tuple(self.groups))
    if not 1 <= self.n_agents <= MAX_AGENTS:
      raise ValueError(f'n_agents must be from 1 to {MAX_AGENTS}, got {self.n_agents}')
    for name in ('arena_half_size', 'agent_radius', 'disc_radius', 'spawn_clearance',
                 'sensor_range', 'follow_distance'):
      value = getattr(self, name)
      if value is not None and not 0 < value <= MAX_ARENA_HALF_SIZE * 4:
        raise ValueError(f'{name} must be > 0 and finite (at most '
                         f'{MAX_ARENA_HALF_SIZE * 4:g} m), got {value}')
    if self.arena_half_size > MAX_ARENA_HALF_SIZE:
      raise ValueError(f'arena_half_size must be at most {MAX_ARENA_HALF_SIZE:g} m, got '
                       f'{self.arena_half_size}')
    if self.follow_distance is not None and not self.follow_distance > 2 * self.agent_radius:
      raise ValueError(f'follow_distance must exceed an agent diameter, got '
                       f'{self.follow_distance}')
    check_choice('felt_walls', self.felt_walls, FELT_WALLS)
    check_choice('distance_sense', self.distance_sense, DISTANCE_SENSES)
    check_choice('closest', self.closest, CLOSEST)
    for group in self.groups:
      group.check(self.palette)
    if not any(g.count for g in self.groups):
      raise ValueError('a layout needs at least one disc: every group is empty')
    _check_region(self.agent_region, 'agent_region')
    for region in self.keep_out:
      _check_region(region, 'keep_out')
    self._check_positions()
    self._check_room()
    for group in self.groups:       # after the room check, which says how many would fit
      if group.count > MAX_DISCS:
        raise ValueError(f'{group.kind} group: count must be at most {MAX_DISCS}, got '
                         f'{group.count}')

  def _check_positions(self):
    """ValueError for a disc given a position outside the arena."""
    for group in self.groups:
      r = self.disc_radius_of(group)
      for value in group.positions or ():
        xy = _plain_xy(value)
        if xy is not None and np.any(np.abs(xy) > self.arena_half_size - r):
          raise ValueError(f'a {group.colour or group.kind} {group.kind} at '
                           f'({xy[0]:g}, {xy[1]:g}) '
                           f'is not inside the arena (half size {self.arena_half_size} m, '
                           f'disc radius {r} m)')

  def _check_room(self):
    """ValueError when the discs scattered in a region cannot all fit there."""
    scattered = {}
    for group in self.groups:
      if group.positions is None and group.count:
        scattered.setdefault(group.region, []).append(group)
    for region, groups in scattered.items():
      need = sum(g.count * np.pi * (self.disc_radius_of(g) + self.spawn_clearance / 2) ** 2
                 for g in groups)
      room = self._free_area(region, max(self.disc_radius_of(g) for g in groups))
      if room <= 0:
        names = ', '.join(f'{g.count} {g.colour or g.kind}' for g in groups)
        raise ValueError(f'no room to scatter {names} discs in '
                         f'{f"region {region}" if region else "the arena"}: discs of '
                         f'radius {max(self.disc_radius_of(g) for g in groups)} m do not '
                         'fit there')
      if need > MAX_FILL * room:
        names = ', '.join(f'{g.count} {g.colour or g.kind}' for g in groups)
        where = f'region {region}' if region else 'the arena'
        raise ValueError(f'too many discs to scatter: {names} would cover '
                         f'{need / room:.0%} of {where} ({room:.2f} m2 free); random '
                         f'placement needs them under {MAX_FILL:.0%}: at most '
                         f'{int(MAX_FILL * room / need * sum(g.count for g in groups))} fit')

  def _free_area(self, region, radius):
    """The area (m2) that discs of `radius` scattered in `region` can cover: the box
    their centres may take, grown by a radius, less the keep-out boxes in it."""
    half = self.arena_half_size - self.reach_inset - radius - self.spawn_clearance
    box = np.array(region or (-half, -half, half, half), dtype=float)
    box = np.r_[np.maximum(box[:2], -half), np.minimum(box[2:], half)]
    grow = radius + self.spawn_clearance / 2
    box += np.r_[-grow, -grow, grow, grow]
    area = _area(box)
    for k in self.keep_out:
      area -= _area(np.r_[np.maximum(box[:2], k[:2]), np.minimum(box[2:], k[2:])])
    return max(area, 0.0)

  @property
  def vocabulary(self):
    """The shared names for this layout's palette and agent count."""
    return vocabulary.Vocabulary(self.palette, self.n_agents)

  @property
  def reach_inset(self):
    """How far inside the boundary agents and resting discs stop (m): the widest disc an
    agent can carry."""
    return 2 * max([self.disc_radius] + [g.radius for g in self.groups if g.radius])

  @property
  def range(self):
    """Vision range in metres: the arena's diagonal unless set."""
    return self.sensor_range or 2 * np.sqrt(2) * self.arena_half_size

  @property
  def discs(self):
    """One (group, index-in-group) pair per disc, in disc order."""
    return [(g, i) for g in self.groups for i in range(g.count)]

  def disc_radius_of(self, group):
    """Radius of the discs of `group`."""
    return group.radius or self.disc_radius


#: The default wall (model choice, docs/model.md, "The experiment"): ends 1.8 m apart on a
#: north-south line, the brown end towards the south where the red material lies, so an
#: agent carrying red meets the brown end from beyond it and then heads along the line.
WALL_BROWN, WALL_GREEN = (0.0, -0.2), (0.0, 1.6)
#: The colours of the wall's (far, start) end markers: it grows from green toward brown.
WALL_ENDS = ('brown', 'green')
#: Where the red discs lie: a band 1.6 m wide behind the brown end (model choice,
#: measured both ways in tasks/studies/arena.toml: with red across the whole south a
#: learner beside the teacher slows it down, B/A 1.25 against 0.79; docs/studies/arena.md).
WALL_MATERIAL_REGION = (-0.8, -1.9, 0.8, -0.6)
#: Where the agents start: the arena's southern part.
WALL_AGENT_REGION = (-1.9, -1.9, 1.9, -0.6)


def wall_layout(n_red=32, brown=WALL_BROWN, green=WALL_GREEN, n_agents=2,
                palette=vocabulary.DEFAULT_PALETTE, arena_half_size=2.0,
                material_region=WALL_MATERIAL_REGION, agent_region=WALL_AGENT_REGION,
                **kwargs):
  """The wall-building scene of section 5: fixed brown and green ends, scattered red discs.

  Red discs lie in `material_region` and agents start in `agent_region` (None: anywhere);
  both keep out of the corridor between the two ends.
  """
  margin = 0.3
  corridor = (min(brown[0], green[0]) - margin, min(brown[1], green[1]) - margin,
              max(brown[0], green[0]) + margin, max(brown[1], green[1]) + margin)
  groups = (DiscGroup('marker', colour='brown', positions=(brown,), fixed=True),
            DiscGroup('marker', colour='green', positions=(green,), fixed=True),
            DiscGroup('material', count=n_red, colour='red', region=material_region))
  return Layout(groups=groups, palette=palette, n_agents=n_agents,
                arena_half_size=arena_half_size, keep_out=(corridor,),
                agent_region=agent_region, **kwargs)


#: The forage scene's counts (model choice): enough food that one agent rarely walks far
#: for a meal, fewer water pools (drinking leaves them in place), sharp objects between.
FORAGE_FOOD, FORAGE_WATER, FORAGE_SHARP = 6, 4, 6
#: Food and water added to the wall scene when the drives are on (model choice).
SURVIVAL_FOOD, SURVIVAL_WATER = 4, 4


def survival_groups(n_food, n_water, n_sharp=0):
  """Food, water and sharp discs scattered over the whole arena (outside keep-outs)."""
  return (DiscGroup('food', count=n_food), DiscGroup('water', count=n_water),
          DiscGroup('sharp', count=n_sharp))


def forage_layout(n_food=FORAGE_FOOD, n_water=FORAGE_WATER, n_sharp=FORAGE_SHARP,
                  n_agents=1, **kwargs):
  """The forage scene: food, water and sharp objects scattered, agents anywhere."""
  return Layout(groups=survival_groups(n_food, n_water, n_sharp), n_agents=n_agents,
                **kwargs)


def wall_survival_layout(n_food=SURVIVAL_FOOD, n_water=SURVIVAL_WATER, **kwargs):
  """`wall_layout(**kwargs)` with food and water scattered outside the corridor."""
  layout = wall_layout(**kwargs)
  return dataclasses.replace(layout,
                             groups=layout.groups + survival_groups(n_food, n_water))


def _fixed_xy(group):
  """The (x, y) of a one-disc group's fixed position, or None if it is a distribution."""
  return _plain_xy(group.positions[0]) if group.positions else None


def wall_room(layout, distance):
  """The most discs that can lie in the corridor between ends `distance` apart, where a
  disc counts as laid (`building`: within 2.5 agent radii of the line), packed tight."""
  area = distance * 2 * LAID_HALF_WIDTH * layout.agent_radius
  return int(area * HEX_DENSITY / layout.disc_radius ** 2)


def check_wall(layout, wall_length=None, ends=WALL_ENDS):
  """Raises ValueError unless a complete wall (or one of `wall_length` discs) can be
  built in `layout`: both end markers (of the colours `ends`) inside the arena, apart,
  and enough material."""
  markers = {g.colour: g for g in layout.groups if g.kind == 'marker'}
  material = sum(g.count for g in layout.groups if g.kind == 'material')
  if wall_length is not None and material < wall_length:
    raise ValueError(f'a wall of {wall_length} discs needs as many material discs; the '
                     f'layout has {material}')
  xys = [_fixed_xy(markers[c]) for c in ends]
  if any(e is None for e in xys):
    return                      # drawn per episode: checked when placed
  if wall_length is not None:
    most = wall_room(layout, float(np.linalg.norm(xys[1] - xys[0])))
    if wall_length > most:
      raise ValueError(f'a wall of {wall_length} discs does not fit between the ends: the '
                       f'corridor where discs count as laid holds at most {most}')
    return
  radii = [layout.disc_radius_of(markers[c]) for c in ends]
  for colour, xy, r in zip(ends, xys, radii):
    if not np.all(np.isfinite(xy)) or np.any(np.abs(xy) > layout.arena_half_size - r):
      raise ValueError(f'the {colour} end at {tuple(xy)} is not inside the arena '
                       f'(half size {layout.arena_half_size} m): the ends cannot be joined '
                       f'within it')
  distance = float(np.linalg.norm(xys[1] - xys[0]))
  if distance < sum(radii):
    raise ValueError(f'the {ends[0]} and {ends[1]} ends overlap ({distance:.3f} m apart)')
  need = chain.min_discs(distance, sum(radii) / 2, layout.disc_radius)
  if material < need:
    raise ValueError(f'a complete wall between ends {distance:.2f} m apart needs at least '
                     f'{need} material discs; the layout has {material}')


def _area(box):
  """The area of an (x0, y0, x1, y1) box, 0 when empty."""
  return float(max(box[2] - box[0], 0) * max(box[3] - box[1], 0))


def _inside(point, region):
  """Whether `point` lies inside `region`."""
  return region[0] <= point[0] <= region[2] and region[1] <= point[1] <= region[3]


class Spawner:
  """Samples non-overlapping positions inside the arena, avoiding keep-out regions."""

  MAX_TRIES = 2000

  def __init__(self, layout, random_state):
    self._layout = layout
    self._random = random_state
    self._placed = []  # (x, y, radius)

  def add(self, xy, radius):
    """Records an already-placed disc."""
    self._placed.append((float(xy[0]), float(xy[1]), radius))

  def fixed(self, value, radius):
    """Evaluates a fixed position (a value or a distribution) and records it."""
    xy = np.asarray(variation.evaluate(value, random_state=self._random), dtype=float)
    if xy.shape != (2,):
      raise ValueError(f'a disc position must be (x, y), got {xy!r}')
    self.add(xy, radius)
    return xy

  def _bounds(self, radius, region):
    """The (lo, hi) corners inside which a disc of `radius` may be centred in `region`,
    inside the reach walls (``Layout.reach_inset`` inside the boundary)."""
    half = (self._layout.arena_half_size - self._layout.reach_inset - radius
            - self._layout.spawn_clearance)
    region = region or (-half, -half, half, half)
    return np.maximum(region[:2], -half), np.minimum(region[2:], half)

  def fits(self, xy, radius, region=None):
    """Whether a disc of `radius` at `xy` is inside the arena, clear of keep-out regions
    and of every disc placed so far."""
    lo, hi = self._bounds(radius, region)
    if np.any(xy < lo) or np.any(xy > hi):
      return False
    if any(_inside(xy, r) for r in self._layout.keep_out):
      return False
    gap = self._layout.spawn_clearance
    return all((xy[0] - x) ** 2 + (xy[1] - y) ** 2 >= (radius + r + gap) ** 2
               for x, y, r in self._placed)

  def sample(self, radius, region=None, what='disc'):
    """A random free position for a disc of `radius`, not yet recorded."""
    lo, hi = self._bounds(radius, region)
    if np.any(lo >= hi):
      raise ValueError(f'{what}: region {region} leaves no room inside the arena')
    for _ in range(self.MAX_TRIES):
      xy = self._random.uniform(lo, hi)
      if self.fits(xy, radius, region):
        return xy
    free = self._free_grid(radius, region, lo, hi)
    if len(free):
      return free[self._random.randint(len(free))]
    raise ValueError(f'cannot place {what} without overlap: no free place is left after '
                     f'{self.MAX_TRIES} random tries and a search on a grid of '
                     f'{self.GRID_STEP:g} disc radii; the layout is too crowded for its arena')

  #: Spacing of the fall-back search for a free place, in disc radii.
  GRID_STEP = 0.25

  def _free_grid(self, radius, region, lo, hi):
    """(K, 2) free centres on a grid over [lo, hi], for when random tries found none."""
    step = self.GRID_STEP * radius
    xs, ys = (np.arange(a, b + step / 2, step) for a, b in zip(lo, hi))
    grid = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    return np.array([xy for xy in grid if self.fits(xy, radius, region)]).reshape(-1, 2)

  def scatter(self, radius, region=None, what='disc'):
    """A random free position for a disc of `radius` in `region` (default: the arena)."""
    xy = self.sample(radius, region, what)
    self.add(xy, radius)
    return xy
