"""Completion rules of an imitation task: when is the construction done, from the world's
geometry alone (``tasks/sequences/*.toml``, `sequence_spec`).

* `Near` - ``count`` material discs of ``colour`` rest within ``distance`` (m, centre to
  centre) of a marker of colour ``marker`` (`gathering.Gathering`);
* `Chain` - laid material discs of ``colour`` link the marker ``start`` to the marker
  ``end`` (`building.WallBuilding`: section 5's completed wall is the chain of green discs
  from the green end to the brown one).

Each rule checks up front that it can be met in a layout (`check`) and by a pass that
drops discs of some colour (`check_pass`), and makes the composer task (`task`).
"""

import dataclasses

import numpy as np

from vimaxson_mj.environments import building
from vimaxson_mj.environments import gathering
from vimaxson_mj.world import layout as layout_lib


def _marker_colours(layout):
  """The colours of the layout's markers."""
  return [g.colour for g in layout.groups if g.kind == 'marker' and g.count]


def _material(layout):
  """How many material discs the layout holds."""
  return sum(g.count for g in layout.groups if g.kind == 'material')


@dataclasses.dataclass(frozen=True)
class Near:
  """`count` discs of `colour` within `distance` of a `marker` marker."""

  colour: str
  marker: str
  count: int
  distance: float

  def describe(self):
    """The rule in words."""
    return f'{self.count} {self.colour} discs within {self.distance:g} m of a {self.marker} marker'

  def check(self, layout):
    """ValueError unless the rule can be met in `layout`."""
    if self.marker not in _marker_colours(layout):
      raise ValueError(f'no {self.marker} marker in the layout (markers: '
                       f'{_marker_colours(layout)})')
    if not self.count >= 1:
      raise ValueError(f'count must be >= 1, got {self.count}')
    if _material(layout) < self.count:
      raise ValueError(f'{self.count} discs are to be gathered, but the layout has only '
                       f'{_material(layout)} material discs')
    touching = 2 * layout.disc_radius
    if not self.distance >= touching:
      raise ValueError(f'distance {self.distance} m is less than a disc touching the marker '
                       f'({touching:g} m, centre to centre)')
    ring = _ring_room(self.distance, layout.disc_radius)
    if self.count > ring:
      raise ValueError(f'{self.count} discs do not fit within {self.distance} m of a marker '
                       f'(at most {ring} around one)')

  def task(self, layout, physics_params):
    """The composer task of the rule."""
    return gathering.Gathering(layout, self.colour, self.marker, self.count, self.distance,
                               physics_params=physics_params)


def _ring_room(distance, disc_radius):
  """About how many discs fit, centres within `distance` of a marker's centre, around it."""
  area = np.pi * (distance + disc_radius) ** 2 - np.pi * disc_radius ** 2
  return int(area * layout_lib.HEX_DENSITY / disc_radius ** 2)


@dataclasses.dataclass(frozen=True)
class Chain:
  """Laid discs of `colour` that link the `start` marker to the `end` marker."""

  colour: str
  start: str
  end: str

  def describe(self):
    """The rule in words."""
    return f'a chain of {self.colour} discs from the {self.start} marker to the {self.end} one'

  @property
  def ends(self):
    """The (far, start) end colours, as `building.WallBuilding` takes them."""
    return (self.end, self.start)

  def check(self, layout):
    """ValueError unless the rule can be met in `layout`."""
    markers = _marker_colours(layout)
    for colour in self.ends:
      if markers.count(colour) != 1:
        raise ValueError(f'a chain needs exactly one {colour} marker, the layout has '
                         f'{markers.count(colour)}')
    if self.start == self.end:
      raise ValueError(f'a chain joins two markers of different colours, got {self.start} '
                       'twice')
    layout_lib.check_wall(layout, None, self.ends)

  def task(self, layout, physics_params):
    """The composer task of the rule."""
    return building.WallBuilding(layout, wall_colour=self.colour, ends=self.ends,
                                 physics_params=physics_params)


RULES = {'near': Near, 'chain': Chain}


def check_pass(rule, events):
  """ValueError unless the pass's drop leaves a disc that the rule counts."""
  dropped = events[-1].disc_type
  if dropped != rule.colour:
    raise ValueError(f'the pass drops a {dropped} disc, but the rule counts {rule.colour} '
                     'discs: the sequence can never complete it')
