"""Named variants of the model (presets) and typed field assignments over a settings tree.

The model the project stands behind is the default of every settings field, written once
where the field lives (`brain.agent.Params`, `world.layout.Layout`,
`world.physics_params.PhysicsParams`, `wall.Settings`). A variant is not a flag: it is a
`Preset` in `PRESETS`, a named set of field values, the way Gymnasium keeps ``Hopper-v4``
beside ``Hopper-v5``. An experiment's settings are its own defaults, then a preset, then
single fields (``--set FIELD=VALUE``, a study's or a sequence file's ``[settings]``).

A settings tree is a frozen dataclass whose scalar fields (bool, int, float, str, each
maybe None) can be set by name, and whose dataclass-valued fields named in `NESTED` are
searched too: `wall.Settings` holds its `PhysicsParams`; the survival experiments'
settings hold the wall's `wall.Settings`. Names are unique over a tree, so ``floor_friction``
or ``closest`` is one name wherever it sits.
"""

import dataclasses
import math
import types
import typing

#: The dataclass-valued fields whose own fields are set by name (one tree of settings).
NESTED = ('wall', 'physics_params')
SCALARS = (bool, int, float, str)
DEFAULT = 'default'


@dataclasses.dataclass(frozen=True)
class Preset:
  """A named variant: field values over an experiment's defaults, and who uses it."""

  name: str
  description: str
  changes: tuple = ()      # ((field, value), ...)
  used_by: tuple = ()      # the studies, records, sequence files and tests that use it

  def __post_init__(self):
    object.__setattr__(self, 'changes', tuple(tuple(c) for c in self.changes))


_EARLIER_LEARNING = (('bilateral', False), ('turn_saturation', 'clip'))
_EARLIER_VISION = (('closest', 'each-half'), ('exploration', 'turns'),
                   ('noise_centred', False))

#: The registry: every variant a study, record, sequence file or test uses.
PRESETS = {p.name: p for p in (
    Preset(DEFAULT, 'the model: whole-field vision, centred exploration noise on all three '
           'motion outputs, bilateral Policy learning with scaled turns',
           used_by=('tasks.wall, tasks.imitate (tasks/sequences/wall.toml), every '
                    'study in tasks/studies, results/current',)),
    Preset('earlier-learning', "one-sided Policy learning, each turn clipped to the cap on "
           "its own (the releases before bilateral learning)", _EARLIER_LEARNING,
           used_by=('the vicarious experiment (its own defaults: the learning it was '
                    'measured with)', 'results/one-sided', 'tests/test_survival_cli.py')),
    Preset('earlier-vision', 'the closest of a colour in each half, uncentred turn-only '
           'noise (the releases before whole-field vision and centred noise)',
           _EARLIER_VISION,
           used_by=('tasks/sequences/fetch.toml, paint.toml, relay.toml',
                    'results/each-half-turns', 'tests/test_learning_physics.py',
                    'tests/test_wall_cli.py')),
    Preset('earlier', 'both earlier choices: one-sided clipped learning, each-half vision, '
           'uncentred turn-only noise', _EARLIER_LEARNING + _EARLIER_VISION,
           used_by=('results/survival/*-previous.json (tasks.survival --preset earlier)',
                    'tests/test_survival_cli.py')),
)}


def preset(name):
  """The `Preset` called `name`; ValueError naming it and the valid ones."""
  if name not in PRESETS:
    raise ValueError(f'unknown preset {name!r}: valid are {list(PRESETS)}')
  return PRESETS[name]


# ---- the fields of a settings tree ---------------------------------------------------

Field = typing.NamedTuple('Field', [('path', tuple), ('type', type), ('optional', bool)])


def _kind(cls, field, hints):
  """(scalar type, optional) of `field` of dataclass `cls`, or None if not a scalar."""
  hint = hints[field.name]
  args = [a for a in typing.get_args(hint) if a is not type(None)]
  base = args[0] if len(args) == 1 and typing.get_origin(hint) in (
      typing.Union, types.UnionType) else hint
  if base not in SCALARS:
    return None
  return base, base is not hint or field.default is None


def fields(root):
  """{name: Field} of every scalar field that can be set in the settings tree `root`."""
  found = {}

  def walk(obj, path):
    hints = typing.get_type_hints(type(obj))
    for f in dataclasses.fields(obj):
      value = getattr(obj, f.name)
      if f.name in NESTED and dataclasses.is_dataclass(value):
        walk(value, path + (f.name,))
        continue
      kind = _kind(type(obj), f, hints)
      if kind is None:
        continue
      if f.name in found:
        raise TypeError(f'field {f.name} is in the settings tree twice')
      found[f.name] = Field(path, *kind)
  walk(root, ())
  return found


def values(root):
  """{name: value} of every settable field of `root` (what a record names)."""
  out = {}
  for name, field in fields(root).items():
    obj = root
    for part in field.path:
      obj = getattr(obj, part)
    out[name] = getattr(obj, name)
  return out


def _check_field(name, known):
  """ValueError for a field `name` not among `known`."""
  if name not in known:
    raise ValueError(f'unknown field {name!r}: valid are {sorted(known)}')


def coerce(name, value, field):
  """A TOML `value` as `field`'s type; ValueError naming the field and what it takes."""
  if field.optional and value in (None, 'none', 'None'):
    return None
  what = {bool: 'true or false', int: 'an integer', float: 'a number',
          str: 'a string'}[field.type] + (' (or none)' if field.optional else '')
  if field.type is bool or field.type is str:
    if not isinstance(value, field.type):
      raise ValueError(f'{name} must be {what}, got {value!r}')
    return value
  if isinstance(value, bool) or not isinstance(value, (int, float)):
    raise ValueError(f'{name} must be {what}, got {value!r}')
  if not math.isfinite(value):
    raise ValueError(f'{name} must be finite, got {value!r}')
  if field.type is int:
    if value != int(value):
      raise ValueError(f'{name} must be {what}, got {value!r}')
    return int(value)
  return float(value)


def parse_text(name, text, field):
  """The command-line `text` of field `name` as its type (true/false, numbers, none)."""
  if field.type is bool:
    words = {'true': True, 'false': False, 'yes': True, 'no': False, 'on': True,
             'off': False}
    if text.lower() in words:
      return words[text.lower()]
    if not (field.optional and text.lower() == 'none'):
      raise ValueError(f'{name} must be true or false, got {text!r}')
  if field.optional and text.lower() == 'none':
    return None
  if field.type in (int, float):
    try:
      number = float(text) if field.type is float else int(text)
    except ValueError:
      kind = 'an integer' if field.type is int else 'a number'
      raise ValueError(f'{name} must be {kind}'
                       f'{" (or none)" if field.optional else ""}, got {text!r}') from None
    return coerce(name, number, field)
  return text


def parse_assignment(text):
  """'FIELD=VALUE' as (field, text); ValueError naming the problem."""
  name, sep, value = text.partition('=')
  if not sep or not name.strip():
    raise ValueError(f'--set takes FIELD=VALUE, got {text!r}')
  return name.strip(), value.strip()


# ---- building settings ---------------------------------------------------------------

def replace(root, changes):
  """`root` with the fields in `changes` ({name: typed value}) replaced, each at its place
  in the tree; ValueError for an unknown field or a value the settings refuse."""
  known = fields(root)
  by_path = {}
  for name, value in changes.items():
    _check_field(name, known)
    by_path.setdefault(known[name].path, {})[name] = value

  def rebuild(obj, path):
    own = dict(by_path.get(path, {}))
    for f in dataclasses.fields(obj):
      child = getattr(obj, f.name)
      sub = path + (f.name,)
      if f.name in NESTED and any(p[:len(sub)] == sub for p in by_path):
        own[f.name] = rebuild(child, sub)
    if not own:
      return obj
    # A settings class may know what a change implies (wall.Settings: a derived count).
    change = getattr(obj, 'replace', None) or (lambda **c: dataclasses.replace(obj, **c))
    try:
      return change(**own)
    except TypeError as e:
      raise ValueError(str(e)) from None
  return rebuild(root, ())


def typed(root, raw, where=None, from_text=False):
  """`raw` ({name: TOML value, or text with `from_text`}) typed for the tree `root`;
  ValueError naming the field (and `where` it was given)."""
  known = fields(root)
  out = {}
  for name, value in raw.items():
    try:
      _check_field(name, known)
      out[name] = (parse_text if from_text else coerce)(name, value, known[name])
    except ValueError as e:
      raise ValueError(f'{where}: {e}' if where else str(e)) from None
  return out


def build(base, name=DEFAULT, changes=None, where=None):
  """`base` (an experiment's default settings) with preset `name`, then `changes`
  ({field: typed value}); ValueError naming the preset or the field."""
  p = preset(name)
  try:
    settings = replace(base, dict(p.changes))
  except ValueError as e:
    raise ValueError(f'preset {name!r}: {e}') from None
  try:
    return replace(settings, dict(changes or {}))
  except ValueError as e:
    raise ValueError(f'{where}: {e}' if where else str(e)) from None


def from_command_line(base, name, assignments):
  """`base` with preset `name` and the ``--set FIELD=VALUE`` texts `assignments`."""
  raw = {}
  for text in assignments:
    field, value = parse_assignment(text)
    raw[field] = value
  return build(base, name, typed(base, raw, '--set', from_text=True), '--set')


def record(settings, name):
  """What a record says of its settings: the preset's name and every field's value."""
  return {'preset': name, 'fields': values(settings)}


def _differences(settings, reference):
  """The fields (name=value) in which `settings` differs from `reference`."""
  mine, theirs = values(settings), values(reference)
  return [f'`{k}={v}`' for k, v in mine.items() if k in theirs and theirs[k] != v]


def describe():
  """The registry as markdown (docs/presets.md is this, checked by a test)."""
  # Imported here: the experiments' own settings import this module.
  from vimaxson_mj.experiments import wall
  from vimaxson_mj.experiments.survival import building as survival, interrupted, vicarious
  from vimaxson_mj.world import drives
  lines = ['# Presets', '',
           'The model the project stands behind is the default of every settings field, '
           'written once where the field lives (`brain.agent.Params`, '
           '`world.layout.Layout`, `world.physics_params.PhysicsParams`, '
           '`experiments.wall.Settings`). A preset is a named variant of it, as Gymnasium '
           'keeps `Hopper-v4` beside `Hopper-v5`: `--preset NAME` on `tasks.wall`, '
           '`tasks.imitate` and `tasks.survival`; `preset = "NAME"` at the top of a study '
           "or in a sequence file's `[settings]`. Single fields go on top with "
           '`--set FIELD=VALUE` (or `[settings]`), typed and checked before any run. '
           "Every record names its preset and every field's value.", '',
           'Generated from `vimaxson_mj.experiments.presets.PRESETS` by '
           '`presets.describe()` (a test keeps this page equal to it).', '',
           '| preset | what it is | what it changes | who uses it |', '|---|---|---|---|']
  for p in PRESETS.values():
    changes = ', '.join(f'`{k}={v}`' for k, v in p.changes) or 'nothing: the model'
    lines.append(f'| `{p.name}` | {p.description} | {changes} | {"; ".join(p.used_by)} |')
  model = wall.Settings()
  bases = (('`tasks.wall`, `tasks.imitate`, studies', model),
           ('`tasks.survival --experiment build`',
            survival.build_settings(drives.DriveParams())),
           ('`tasks.survival --experiment interrupted`', interrupted.Settings().wall),
           ('`tasks.survival --experiment vicarious`', vicarious.Settings().wall))
  lines += ['', "A preset applies over an experiment's own settings, which differ from the "
            'model only in its scene or in what it was measured with:', '',
            '| experiment | its own settings (before a preset) |', '|---|---|']
  for name, settings in bases:
    lines.append(f'| {name} | {", ".join(_differences(settings, model)) or "the model"} |')
  return '\n'.join(lines) + '\n'
