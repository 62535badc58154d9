"""The node banks of a VI-MAXSON agent (paper Figure 1), named as the paper names them.

Every bank is a tuple of node names built from the shared ``Vocabulary``; nothing here
spells a colour or an interaction by hand.

* sensor nodes: the bilateral vision sensors, by their paper codes (``RDL``, ``RAL``,
  ``RDR``, ``RAR``, ... in ``Vocabulary.vision_codes`` order);
* reinforcement nodes: one per sensor, ``R_<code>`` (Value Network outputs);
* goal nodes: ``Hunger``, ``Thirst``, ``Pain``, ``Vicarious``, then named approach goals
  (``Approach_Red``), then the bank of un-used goal nodes ``g1 .. gN``;
* detection nodes: ``Null``, ``Touching_X``, ``Holding_X``, ``Carry_Bump_X`` for every
  non-agent sense type X (the palette colours, then food, water, sharp); with
  ``conjunctive`` (section 6.2) also ``Carry_Bump_X_Holding_Y`` for every X != Y;
* output nodes: ``Turn_Left``, ``Turn_Right``, ``Move_Forward``;
* interaction output nodes: ``Pick_Up``, ``Drop``, ``Colour_X``, ``Eat``, ``Drink``;
* emotive output nodes: ``Grin``, ``Grimace``.
"""

import dataclasses
import functools

from vimaxson_mj import vocabulary as vocab

DRIVES = ('Hunger', 'Thirst', 'Pain')
VICARIOUS = 'Vicarious'
NULL = 'Null'
DETECTION_KINDS = ('Touching', 'Holding', 'Carry_Bump')
MIN_UNUSED_GOALS = 8


def node_name(action_name):
  """Paper-style node name of a vocabulary action, e.g. ``pick_up`` -> ``Pick_Up``."""
  return '_'.join(part.capitalize() for part in action_name.split('_'))


def conjunction(bump_type, held_type):
  """Name of a conjunctive detection node, e.g. (green, brown) ->
  ``Carry_Bump_Green_Holding_Brown``."""
  return (f'{detection_node("Carry_Bump", bump_type)}_'
          f'{detection_node("Holding", held_type)}')


def approach_goal(sense_type):
  """Name of the goal node that approaches `sense_type`, e.g. ``Approach_Red``."""
  return f'Approach_{sense_type.capitalize()}'


def detection_node(kind, sense_type):
  """Name of a detection node, e.g. (``Holding``, ``red``) -> ``Holding_Red``."""
  return f'{kind}_{sense_type.capitalize()}'


def index_of(names, name, bank):
  """Index of `name` in the tuple `names`; ValueError names the bank and its nodes."""
  try:
    return names.index(name)
  except ValueError:
    raise ValueError(f'unknown {bank} node {name!r}: the {bank} nodes are '
                     f'{list(names)}') from None


@dataclasses.dataclass(frozen=True)
class Nodes:
  """All node banks of one agent: the vocabulary plus its goal bank."""

  vocabulary: vocab.Vocabulary
  approach: tuple = ()
  n_unused: int = MIN_UNUSED_GOALS
  conjunctive: bool = False

  def __post_init__(self):
    object.__setattr__(self, 'approach', tuple(self.approach))
    for t in self.approach:
      if t not in self.tactile_types:
        raise ValueError(f'cannot approach {t!r}: approach goals take one of '
                         f'{list(self.tactile_types)}')
    if len(set(self.approach)) != len(self.approach):
      raise ValueError(f'approach goals {list(self.approach)} repeat a sense type')
    if self.n_unused < 0:
      raise ValueError(f'n_unused must be >= 0, got {self.n_unused}')
    if len(set(self.sensors)) != len(self.sensors):
      raise ValueError(f'sensor codes are not unique: {self.sensors}')

  @functools.cached_property
  def tactile_types(self):
    """Sense types that detection nodes report: every type except ``agent``."""
    return tuple(t for t in self.vocabulary.sense_types if t != 'agent')

  @functools.cached_property
  def sensors(self):
    """Vision sensor node names (paper codes), in observation order."""
    return self.vocabulary.vision_codes

  @functools.cached_property
  def reinforcement(self):
    """Reinforcement node names, one per sensor."""
    return tuple(f'R_{s}' for s in self.sensors)

  @functools.cached_property
  def unused(self):
    """Names of the un-used goal nodes ``g1 .. gN``."""
    return tuple(f'g{k + 1}' for k in range(self.n_unused))

  @functools.cached_property
  def goals(self):
    """Goal node names: drives, Vicarious, approach goals, un-used goals."""
    return (DRIVES + (VICARIOUS,) + tuple(approach_goal(t) for t in self.approach)
            + self.unused)

  @functools.cached_property
  def unused_slice(self):
    """Slice of the goal bank holding the un-used goal nodes."""
    return slice(len(self.goals) - self.n_unused, len(self.goals))

  @functools.cached_property
  def detection(self):
    """Detection node names: Null, then Touching_X, Holding_X, Carry_Bump_X, then (with
    ``conjunctive``) the conjunctions Carry_Bump_X_Holding_Y, X-major."""
    simple = (NULL,) + tuple(detection_node(k, t) for k in DETECTION_KINDS
                             for t in self.tactile_types)
    return simple + tuple(conjunction(x, y) for x, y in self.conjunction_pairs)

  @functools.cached_property
  def conjunction_pairs(self):
    """(bumped type, held type) of each conjunctive node, in bank order; () if simple."""
    types = self.tactile_types
    return tuple((x, y) for x in types for y in types if x != y) if self.conjunctive else ()

  @functools.cached_property
  def outputs(self):
    """Movement output node names."""
    return tuple(node_name(a) for a in vocab.MOTION_ACTIONS)

  @functools.cached_property
  def interactions(self):
    """Interaction output node names, in vocabulary order."""
    return tuple(node_name(a) for a in self.vocabulary.interactions)

  @functools.cached_property
  def emotes(self):
    """Emotive output node names."""
    return tuple(node_name(e) for e in vocab.EMOTES)

  def goal(self, name):
    """Index of goal node `name`."""
    return index_of(self.goals, name, 'goal')

  def detection_index(self, name):
    """Index of detection node `name`."""
    return index_of(self.detection, name, 'detection')

  def interaction(self, name):
    """Index of an interaction output node, by node name or vocabulary name."""
    return index_of(self.interactions, node_name(name), 'interaction output')

  def sensor(self, name):
    """Index of sensor node `name` (paper code, e.g. ``BAL``)."""
    return index_of(self.sensors, name, 'sensor')

  def sensors_of(self, sense_type):
    """Slice of the sensor bank for the four sensors of `sense_type`."""
    return self.vocabulary.vision_slice(sense_type)
