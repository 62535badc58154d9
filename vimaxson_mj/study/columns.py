"""The columns of a study's table and their types, read from the dataclasses they hold.

A row is a run's identity (run_id, case, seed), the study's preset, every parameter (the fields of
`experiment.Settings` but its physics and its survival drives (studies run the wall with the
drives off), then those of `physics_params.PhysicsParams`),
the run's `Metrics`, and its bookkeeping (code_version, wall_clock_s). A column's type is
a `Kind`: a Python type and whether the column may be empty (None).
"""

import collections
import dataclasses
import typing
from typing import Optional

from vimaxson_mj.experiments import presets
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import physics_params

Kind = collections.namedtuple('Kind', 'type optional')
CELL_TYPES = (bool, int, float, str)


@dataclasses.dataclass
class Metrics:
  """What a study records of one run; None where a crashed run measured nothing."""

  finished: bool = False
  steps: Optional[int] = None
  steps_run: Optional[int] = None
  wall_discs: Optional[int] = None
  complete: Optional[bool] = None
  straightness: Optional[float] = None
  wall_damage: Optional[int] = None            # from here to physics_warnings: metrics.py
  grip_failures: Optional[int] = None
  tracking_turn_deg: Optional[float] = None
  tracking_forward_units: Optional[float] = None
  physics_warnings: Optional[int] = None
  misplaced_drops: Optional[int] = None
  figure7: Optional[bool] = None
  figure7_first_pass: Optional[bool] = None
  demonstrations: Optional[int] = None
  observe_steps: Optional[int] = None
  error: Optional[str] = None                  # what a crashed run raised, and where


def kinds(cls, skip=()):
  """{field: Kind} of dataclass `cls`: Optional[X] or a None default may be empty."""
  hints = typing.get_type_hints(cls)
  found = {}
  for field in dataclasses.fields(cls):
    if field.name in skip:
      continue
    hint = hints[field.name]
    args = [a for a in typing.get_args(hint) if a is not type(None)]
    base = args[0] if len(args) == 1 else hint
    if base not in CELL_TYPES:
      raise TypeError(f'{cls.__name__}.{field.name} is {hint}: a table cell holds one '
                      f'of {[t.__name__ for t in CELL_TYPES]} (or None)')
    found[field.name] = Kind(base, base is not hint or field.default is None)
  return found


SETTINGS_KINDS = kinds(experiment.Settings, skip=('physics_params', 'drives'))
PHYSICS_KINDS = kinds(physics_params.PhysicsParams)
PARAMETER_KINDS = dict(SETTINGS_KINDS, **PHYSICS_KINDS)
SETTINGS_FIELDS, PHYSICS_FIELDS = tuple(SETTINGS_KINDS), tuple(PHYSICS_KINDS)
PARAMETERS = tuple(PARAMETER_KINDS)
METRICS = tuple(kinds(Metrics))
#: Metrics that are fields of experiment.RunResult (the rest come from metrics.measure).
RESULT_METRICS = tuple(f.name for f in dataclasses.fields(experiment.RunResult)
                       if f.name in METRICS and f.name != 'finished')
#: Columns that vary from machine to machine: left out when tables are compared.
TIMING_COLUMNS = ('wall_clock_s',)
COLUMN_KINDS = dict({'run_id': Kind(str, False), 'case': Kind(str, False),
                     'seed': Kind(int, False), 'preset': Kind(str, False)},
                    **PARAMETER_KINDS, **kinds(Metrics),
                    code_version=Kind(str, False), wall_clock_s=Kind(float, True))
COLUMNS = tuple(COLUMN_KINDS)


def coerce(name, value):
  """`value` as parameter `name`'s type (`presets.coerce`); ValueError naming the problem."""
  kind = PARAMETER_KINDS[name]
  try:
    return presets.coerce(name, value, presets.Field((name,), kind.type, kind.optional))
  except ValueError as e:
    raise ValueError(f'parameter {e}') from None


def to_text(value):
  """A CSV cell: '' for None, repr-exact floats."""
  if value is None:
    return ''
  if isinstance(value, float):
    return repr(value)
  return str(value)


def from_text(text, kind):
  """The value of a CSV cell of `kind`; ValueError when the text is not one."""
  if text == '' and (kind.optional or kind.type is str):
    return None if kind.optional else ''
  if kind.type is bool:
    if text not in ('True', 'False'):
      raise ValueError(f'not a bool: {text!r}')
    return text == 'True'
  return kind.type(text)
