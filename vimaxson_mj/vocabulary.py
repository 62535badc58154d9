"""The shared vocabulary of DiscoTech: colours, object kinds, sense types, actions.

World and brain both speak in these names; nothing else in the project spells them.

* A *palette* is a tuple of colour names (``DEFAULT_PALETTE`` unless a layout says
  otherwise). Building material and markers take palette colours.
* A *sense type* is what a vision sensor or a touch reports: every palette colour, then
  the non-colour kinds ``food``, ``water``, ``sharp`` and ``agent``.
* An agent's action vector is ``[turn_left, turn_right, move_forward]`` (degrees,
  degrees, units; see ``motion``) followed by one trigger per interaction
  (``pick_up, drop, colour_<c> for c in palette, eat, drink``) and per emote
  (``grin, grimace``); a trigger fires when its value is above ``TRIGGER_THRESHOLD``.
* Vision sensors come four per sense type, in the paper's order ``DL, AL, DR, AR``
  (e.g. ``RDL, RAL, RDR, RAR`` for red).
"""

import dataclasses
import functools

DEFAULT_PALETTE = ('red', 'brown', 'green', 'blue', 'yellow')

#: RGBA of every colour a palette may use.
COLOUR_RGBA = {
    'red': (0.85, 0.15, 0.12, 1.0),
    'brown': (0.50, 0.30, 0.12, 1.0),
    'green': (0.15, 0.70, 0.20, 1.0),
    'blue': (0.15, 0.35, 0.85, 1.0),
    'yellow': (0.95, 0.85, 0.15, 1.0),
    'orange': (0.95, 0.55, 0.10, 1.0),
    'purple': (0.55, 0.20, 0.70, 1.0),
    'white': (0.92, 0.92, 0.92, 1.0),
    'black': (0.10, 0.10, 0.10, 1.0),
}

#: RGBA of the kinds that are not coloured by the palette.
KIND_RGBA = {
    'food': (0.95, 0.60, 0.70, 1.0),
    'water': (0.30, 0.80, 0.95, 1.0),
    'sharp': (0.55, 0.55, 0.60, 1.0),
}

#: One-letter codes of the paper's sensor names (BAL = Brown_Angle_Left).
ABBREVIATION = {
    'red': 'R', 'brown': 'B', 'green': 'G', 'blue': 'U', 'yellow': 'Y',
    'orange': 'O', 'purple': 'P', 'white': 'W', 'black': 'K',
    'food': 'F', 'water': 'Wa', 'sharp': 'S', 'agent': 'A',
}

#: Kinds of object in a layout. ``material`` and ``marker`` take a palette colour.
OBJECT_KINDS = ('material', 'marker', 'food', 'water', 'sharp', 'agent')
COLOURED_KINDS = ('material', 'marker')
#: Sense types that are kinds rather than colours, in their fixed order.
KIND_SENSE_TYPES = ('food', 'water', 'sharp', 'agent')

MOTION_ACTIONS = ('turn_left', 'turn_right', 'move_forward')
EMOTES = ('grin', 'grimace')
SENSOR_PARTS = (('Distance', 'Left'), ('Angle', 'Left'),
                ('Distance', 'Right'), ('Angle', 'Right'))
TRIGGER_THRESHOLD = 0.5


def check_colour(colour, palette):
  """Raises ValueError unless `colour` is in `palette`."""
  if colour not in palette:
    raise ValueError(f'unknown colour {colour!r}: the palette is {list(palette)}')


def check_palette(palette):
  """Returns `palette` as a tuple after checking its colours are known and distinct."""
  palette = tuple(palette)
  if not palette:
    raise ValueError('the palette is empty: give at least one colour')
  unknown = [c for c in palette if c not in COLOUR_RGBA]
  if unknown:
    raise ValueError(f'unknown colour(s) {unknown} in palette: known colours are '
                     f'{sorted(COLOUR_RGBA)}')
  if len(set(palette)) != len(palette):
    raise ValueError(f'palette {list(palette)} repeats a colour')
  return palette


@dataclasses.dataclass(frozen=True)
class Vocabulary:
  """Every name the world and the brain share, for one palette and agent count."""

  palette: tuple = DEFAULT_PALETTE
  n_agents: int = 2

  def __post_init__(self):
    object.__setattr__(self, 'palette', check_palette(self.palette))
    if self.n_agents < 1:
      raise ValueError(f'n_agents must be at least 1, got {self.n_agents}')

  @functools.cached_property
  def sense_types(self):
    """Palette colours then the kinds food, water, sharp, agent."""
    return self.palette + KIND_SENSE_TYPES

  def sense_type_index(self, name):
    """Index of sense type `name`; ValueError names the valid ones."""
    try:
      return self.sense_types.index(name)
    except ValueError:
      raise ValueError(f'unknown sense type {name!r}: valid are '
                       f'{list(self.sense_types)}') from None

  @functools.cached_property
  def interactions(self):
    """Interaction names in action-vector order."""
    return (('pick_up', 'drop') + tuple(f'colour_{c}' for c in self.palette)
            + ('eat', 'drink'))

  @functools.cached_property
  def actions(self):
    """Every entry of an agent's action vector, in order."""
    return MOTION_ACTIONS + self.interactions + EMOTES

  def action_index(self, name):
    """Index of action `name` in the action vector."""
    try:
      return self.actions.index(name)
    except ValueError:
      raise ValueError(f'unknown action {name!r}: valid are {list(self.actions)}') from None

  @functools.cached_property
  def vision_sensors(self):
    """Full sensor names, e.g. ``Red_Distance_Left``, type-major in DL, AL, DR, AR order."""
    return tuple(f'{t.capitalize()}_{q}_{s}' for t in self.sense_types
                 for q, s in SENSOR_PARTS)

  @functools.cached_property
  def vision_codes(self):
    """Short sensor names as in the paper, e.g. ``RDL, RAL, RDR, RAR``."""
    return tuple(f'{ABBREVIATION.get(t, t[:2].capitalize())}{q[0]}{s[0]}'
                 for t in self.sense_types for q, s in SENSOR_PARTS)

  def vision_slice(self, sense_type):
    """Slice of the flat vision vector holding the four sensors of `sense_type`."""
    i = self.sense_type_index(sense_type)
    return slice(4 * i, 4 * i + 4)
