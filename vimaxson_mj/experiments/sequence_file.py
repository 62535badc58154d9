"""A sequence file (``tasks/sequences/*.toml``): the layout, the teacher's goal sequence
and the completion rule of one imitation task, checked whole before any simulation.

    name = "fetch"                      # optional (default: the file's stem)
    description = "..."                 # optional
    palette = ["red", "blue"]           # optional (default: vocabulary.DEFAULT_PALETTE)

    [arena]                             # optional; every key optional
    half_size = 1.5                     # m (default 2.0)
    agent_region = [x0, y0, x1, y1]     # where the agents start (default: anywhere)
    keep_out = [[x0, y0, x1, y1], ...]  # where nothing is scattered

    [[group]]                           # one table per group of discs, in spawn order
    kind = "marker"                     # marker (fixed, needs positions) or material
    colour = "blue"
    positions = [[0.0, 0.8]]            # or count = N and region = [x0, y0, x1, y1]

    [sequence]                          # detection state -> sense type to approach;
    goals = [["Null", "red"], ...]      # detection state -> interaction
    interactions = [["Touching_Red", "pick_up"], ...]

    [completion]
    rule = "near"                       # colour, marker, count, distance (m)
    # rule = "chain"                    # colour, from, to (marker colours)

    [settings]                          # optional: a preset (experiments.presets), then
    preset = "earlier-vision"           # experiment.Settings fields that apply to any
    max_steps = 20000                   # sequence, and PhysicsParams fields

    [sequence]                          # or: the brain's built-in sequence of section 5
    builtin = "wall"                    # (brain.WALL_SEQUENCE), instead of goals and
                                        # interactions

`load` returns a `Spec`; every problem is a ValueError that names the file, the key and
what is wrong: malformed TOML, unknown keys, colours outside the palette, unknown
detection states or interactions, a state with two goals, a pass that cannot be followed
to its drop in the layout (`brain.observed_pass.trace`), an entry the pass never uses
(`observed_pass.untaught`), a pass a learner cannot learn
(`observed_pass.check_learnable`), a rule the layout or the pass cannot complete.
"""

import dataclasses
import math
import os
import tomllib

from vimaxson_mj import brain
from vimaxson_mj.environments import completion
from vimaxson_mj.experiments import presets
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj import vocabulary as vocabulary_lib
from vimaxson_mj.brain import nodes as nodes_lib
from vimaxson_mj.brain import observed_pass

TOP_KEYS = ('name', 'description', 'palette', 'arena', 'group', 'sequence', 'completion',
            'settings')
ARENA_KEYS = ('half_size', 'agent_region', 'keep_out')
GROUP_KEYS = ('kind', 'colour', 'count', 'positions', 'region')
GROUP_KINDS = ('marker', 'material')
SEQUENCE_KEYS = ('goals', 'interactions', 'builtin')
#: The built-in sequences a file may name (``[sequence] builtin``): one home each.
BUILTIN = {'wall': brain.WALL_SEQUENCE}
RULE_KEYS = {'near': ('rule', 'colour', 'marker', 'count', 'distance'),
             'chain': ('rule', 'colour', 'from', 'to')}
#: The Settings fields that belong to the wall's scene, not to a sequence file.
WALL_ONLY = ('wall_length', 'n_red', 'scenario', 'arena')
SETTINGS_KEYS = ('preset',) + tuple(p for p in presets.fields(experiment.Settings())
                                     if p not in WALL_ONLY)


class SpecError(ValueError):
  """A problem in a sequence file, with the key it is at."""

  def __init__(self, key, problem):
    super().__init__(f'{key}: {problem}')


@dataclasses.dataclass(frozen=True)
class Spec:
  """A loaded sequence file: everything an imitation run needs."""

  name: str
  description: str
  palette: tuple
  arena: dict
  groups: tuple
  sequence: brain.GoalSequence
  rule: object                     # a completion rule (completion.Near or Chain)
  settings: experiment.Settings    # the preset, then the file's [settings] fields
  events: tuple                    # the teacher's pass on paper (observed_pass.Event)
  preset: str = presets.DEFAULT    # the [settings] table's preset
  changes: tuple = ()              # its fields, ((name, typed value), ...)

  def settings_with(self, preset=None, changes=None):
    """The file's settings under `preset` (default: the file's), its fields, then
    `changes` ({field: typed value}); ValueError naming the preset or field."""
    return presets.build(experiment.Settings(), preset or self.preset,
                         dict(self.changes, **(changes or {})))

  def layout(self, n_agents):
    """The arena for `n_agents` agents; the learner starts behind the teacher."""
    return layout_lib.Layout(
        groups=self.groups, palette=self.palette, n_agents=n_agents,
        arena_half_size=self.arena.get('half_size', 2.0),
        agent_region=self.arena.get('agent_region'),
        keep_out=self.arena.get('keep_out', ()),
        follow_distance=experiment.LEARNER_START_BEHIND if n_agents > 1 else None,
        **experiment.layout_settings(self.settings))

  def predicted(self, conjunctive=False):
    """The networks one pass should give the learner (`observed_pass.predicted`)."""
    return observed_pass.predicted(self.events, conjunctive)


def _table(doc, key, keys, required=False):
  """`doc[key]` as a dict (empty if absent and not `required`), its keys checked."""
  value = doc.get(key)
  if value is None:
    if required:
      raise SpecError(key, 'missing')
    return {}
  if not isinstance(value, dict):
    raise SpecError(key, f'must be a table, got {value!r}')
  _known(value, keys, key)
  return value


def _known(table, keys, where):
  """SpecError for a key of `table` not in `keys`."""
  unknown = sorted(set(table) - set(keys))
  if unknown:
    raise SpecError(where, f'unknown key(s) {unknown}: valid are {list(keys)}')


def _number(v):
  """Whether `v` is a finite number (TOML's inf and nan are not)."""
  return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _box(value, key):
  """An (x0, y0, x1, y1) tuple of finite floats."""
  if not isinstance(value, list) or len(value) != 4 or not all(_number(v) for v in value):
    raise SpecError(key, f'must be [x_min, y_min, x_max, y_max], four finite numbers, '
                         f'got {value!r}')
  return tuple(float(v) for v in value)


def _arena(doc):
  """The [arena] table, checked."""
  table = _table(doc, 'arena', ARENA_KEYS)
  arena = {}
  if 'half_size' in table:
    h = table['half_size']
    most = layout_lib.MAX_ARENA_HALF_SIZE
    if not _number(h) or not 0 < h <= most:
      raise SpecError('arena.half_size', f'must be a number > 0 and at most {most:g} (m), '
                                         f'got {h!r}')
    arena['half_size'] = float(h)
  if 'agent_region' in table:
    arena['agent_region'] = _box(table['agent_region'], 'arena.agent_region')
  if 'keep_out' in table:
    boxes = table['keep_out']
    if not isinstance(boxes, list):
      raise SpecError('arena.keep_out', f'must be a list of boxes, got {boxes!r}')
    arena['keep_out'] = tuple(_box(b, f'arena.keep_out[{k}]') for k, b in enumerate(boxes))
  return arena


def _group(table, k, palette):
  """One [[group]] table as a layout.DiscGroup."""
  key = f'group[{k}]'
  if not isinstance(table, dict):
    raise SpecError(key, f'must be a table, got {table!r}')
  _known(table, GROUP_KEYS, key)
  kind = table.get('kind')
  if kind not in GROUP_KINDS:
    raise SpecError(f'{key}.kind', f'must be one of {list(GROUP_KINDS)}, got {kind!r}')
  colour = table.get('colour')
  if colour not in palette:
    raise SpecError(f'{key}.colour', f'{colour!r} is not in the palette {list(palette)}')
  positions = table.get('positions')
  if positions is not None:
    if not isinstance(positions, list) or not all(
        isinstance(p, list) and len(p) == 2 and all(_number(v) for v in p)
        for p in positions):
      raise SpecError(f'{key}.positions', f'must be a list of [x, y], finite numbers, got '
                                          f'{positions!r}')
    positions = tuple(tuple(float(v) for v in p) for p in positions)
  count = table.get('count', None if positions is None else len(positions))
  if kind == 'marker' and positions is None:
    raise SpecError(key, 'a marker is fixed: give its positions')
  if positions is None and 'region' not in table:
    raise SpecError(key, 'give positions, or count and region')
  if (isinstance(count, bool) or not isinstance(count, int)
      or not 0 <= count <= layout_lib.MAX_DISCS):
    raise SpecError(f'{key}.count', f'must be a whole number from 0 to '
                                    f'{layout_lib.MAX_DISCS}, got {count!r}')
  region = _box(table['region'], f'{key}.region') if 'region' in table else None
  group = layout_lib.DiscGroup(kind, count=count, colour=colour, region=region,
                               positions=positions, fixed=kind == 'marker')
  try:
    group.check(palette)
  except ValueError as e:
    raise SpecError(key, e) from None
  return group


def _pairs(table, name, check_state, check_value):
  """`sequence.<name>` as ((state, value), ...), each pair checked, no state twice."""
  key = f'sequence.{name}'
  pairs = table.get(name)
  if not isinstance(pairs, list) or not pairs:
    raise SpecError(key, f'must be a non-empty list of [state, value] pairs, got {pairs!r}')
  seen = {}
  for k, pair in enumerate(pairs):
    where = f'{key}[{k}]'
    if not (isinstance(pair, list) and len(pair) == 2
            and all(isinstance(v, str) for v in pair)):
      raise SpecError(where, f'must be a [state, value] pair of strings, got {pair!r}')
    state, value = pair
    check_state(state, where)
    check_value(value, where)
    if state in seen:
      raise SpecError(where, f'{state} already has {seen[state][1]!r} ({key}'
                             f'[{seen[state][0]}]): a state has one {name[:-1]}')
    seen[state] = (k, value)
  return tuple(tuple(p) for p in pairs)


def _sequence(doc, vocab):
  """The [sequence] table as a brain.GoalSequence (names checked against `vocab`)."""
  table = _table(doc, 'sequence', SEQUENCE_KEYS, required=True)
  if 'builtin' in table:
    name = table['builtin']
    if name not in BUILTIN:
      raise SpecError('sequence.builtin', f'unknown sequence {name!r}: built in are '
                                          f'{list(BUILTIN)}')
    if set(table) != {'builtin'}:
      raise SpecError('sequence', 'give builtin or goals and interactions, not both')
    return BUILTIN[name]
  nodes = nodes_lib.Nodes(vocab)

  def state(name, where):
    if name not in nodes.detection:
      raise SpecError(where, f'unknown detection state {name!r}: states are Null, '
                             f'Touching_X, Holding_X, Carry_Bump_X for X in '
                             f'{list(nodes.tactile_types)}')

  def target(name, where):
    if name not in nodes.tactile_types:
      raise SpecError(where, f'cannot approach {name!r}: a goal approaches one of '
                             f'{list(nodes.tactile_types)}')

  def interaction(name, where):
    if name not in vocab.interactions:
      raise SpecError(where, f'unknown interaction {name!r}: valid are '
                             f'{list(vocab.interactions)} (colours from the palette)')

  goals = _pairs(table, 'goals', state, target)
  interactions = _pairs(table, 'interactions', state, interaction)
  try:
    return brain.GoalSequence(goals=goals, interactions=interactions)
  except ValueError as e:
    raise SpecError('sequence.interactions', e) from None


def _rule(doc, palette):
  """The [completion] table as a completion rule."""
  table = _table(doc, 'completion', sorted({k for ks in RULE_KEYS.values() for k in ks}),
                 required=True)
  name = table.get('rule')
  if name not in RULE_KEYS:
    raise SpecError('completion.rule', f'must be one of {list(RULE_KEYS)}, got {name!r}')
  _known(table, RULE_KEYS[name], f'completion (rule {name!r})')
  missing = [k for k in RULE_KEYS[name] if k not in table]
  if missing:
    raise SpecError('completion', f'rule {name!r} needs {missing}')
  for k in RULE_KEYS[name]:
    if k in ('colour', 'marker', 'from', 'to') and table[k] not in palette:
      raise SpecError(f'completion.{k}', f'{table[k]!r} is not in the palette '
                                         f'{list(palette)}')
  if name == 'near':
    count, distance = table['count'], table['distance']
    if (isinstance(count, bool) or not isinstance(count, int)
        or not 1 <= count <= layout_lib.MAX_DISCS):
      raise SpecError('completion.count', f'must be a whole number from 1 to '
                                          f'{layout_lib.MAX_DISCS}, got {count!r}')
    # Beyond the largest arena's diagonal every disc would count: no rule at all.
    most = 2 * math.sqrt(2) * layout_lib.MAX_ARENA_HALF_SIZE
    if not _number(distance) or not 0 < distance <= most:
      raise SpecError('completion.distance', f'must be a number > 0 and at most {most:.4g} '
                                             f'(m), got {distance!r}')
    return completion.Near(table['colour'], table['marker'], count, float(distance))
  return completion.Chain(table['colour'], table['from'], table['to'])


def _settings(doc):
  """The [settings] table as (its preset, its typed fields, experiment.Settings)."""
  table = dict(_table(doc, 'settings', SETTINGS_KEYS))
  name = table.pop('preset', presets.DEFAULT)
  if name not in presets.PRESETS:
    raise SpecError('settings.preset', f'unknown preset {name!r}: valid are '
                                       f'{list(presets.PRESETS)}')
  changes = {}
  for field, value in table.items():
    try:
      changes.update(presets.typed(experiment.Settings(), {field: value}))
    except ValueError as e:
      raise SpecError(f'settings.{field}', e) from None
  try:
    return name, tuple(changes.items()), presets.build(experiment.Settings(), name, changes)
  except ValueError as e:
    raise SpecError('settings', e) from None


def _present(groups):
  """(sense types of every disc, sense types of the material) of `groups`."""
  present = {g.colour for g in groups if g.count}
  return present, {g.colour for g in groups if g.count and g.kind == 'material'}


def parse(doc, default_name='sequence'):
  """A Spec from a parsed TOML document; SpecError naming the key and the problem."""
  _known(doc, TOP_KEYS, 'the file')
  palette = doc.get('palette', list(vocabulary_lib.DEFAULT_PALETTE))
  if not isinstance(palette, list):
    raise SpecError('palette', f'must be a list of colour names, got {palette!r}')
  try:
    palette = vocabulary_lib.check_palette(palette)
  except (ValueError, TypeError) as e:
    raise SpecError('palette', e) from None
  arena = _arena(doc)
  groups = doc.get('group')
  if not isinstance(groups, list) or not groups:
    raise SpecError('group', 'give at least one [[group]] of discs')
  groups = tuple(_group(g, k, palette) for k, g in enumerate(groups))
  sequence = _sequence(doc, vocabulary_lib.Vocabulary(palette))
  rule = _rule(doc, palette)
  preset, changes, settings = _settings(doc)
  spec = Spec(name=str(doc.get('name', default_name)),
              description=str(doc.get('description', '')), palette=palette, arena=arena,
              groups=groups, sequence=sequence, rule=rule, settings=settings, events=(),
              preset=preset, changes=changes)
  for n_agents in (1, 2):
    try:
      layout = spec.layout(n_agents)
    except ValueError as e:
      raise SpecError('group', e) from None
  try:
    rule.check(layout)
  except ValueError as e:
    raise SpecError('completion', e) from None
  present, movable = _present(groups)
  seen = []
  try:
    events = observed_pass.trace(sequence, present, movable, seen)
    observed_pass.check_learnable(events, present, movable)
  except observed_pass.PassError as e:
    raise SpecError('sequence', e) from None
  for table, k in observed_pass.untaught(sequence, seen):
    state, value = getattr(sequence, table)[k]
    why = ('its state has an interaction, which happens at once'
           if state in dict(sequence.interactions) else 'the pass never enters that state')
    raise SpecError(f'sequence.{table}[{k}]', f'{state} -> {value} is never used in one '
                    f'pass ({why}: {" -> ".join(s.name for s in seen)}), so one observed '
                    'pass cannot teach it')
  try:
    completion.check_pass(rule, events)
  except ValueError as e:
    raise SpecError('completion', e) from None
  return dataclasses.replace(spec, events=tuple(events))


def load(path):
  """A Spec from the sequence file `path`; ValueError naming the file, key and problem."""
  if os.path.isdir(path):
    raise ValueError(f'{path}: is a directory, not a sequence file')
  if not os.path.isfile(path):
    raise ValueError(f'{path}: no such sequence file')
  try:
    with open(path, 'rb') as f:
      doc = tomllib.load(f)
  except tomllib.TOMLDecodeError as e:
    raise ValueError(f'{path}: not valid TOML: {e}') from None
  except (OSError, UnicodeDecodeError) as e:
    raise ValueError(f'{path}: cannot read the sequence file: {e}') from None
  try:
    return parse(doc, os.path.splitext(os.path.basename(path))[0])
  except SpecError as e:
    raise ValueError(f'{path}: {e}') from None
