"""A study's file: its cases, seeds, preset, fixed settings and a grid or sample of parameters.

`load` reads the TOML; every grid or sample point is made into `experiment.Settings` and
`physics_params.PhysicsParams` then (the study's ``preset``, `experiments.presets`, under
its ``[settings]`` and the point), so an unknown preset or field or an invalid value
fails before anything runs, naming it. A run's identity (`Job.run_id`) is a hash of its
case, seed and every parameter's value (not of the preset's name, which only chose them).
"""

import dataclasses
import hashlib
import itertools
import json
import os
import tomllib
from typing import Optional

import numpy as np

from vimaxson_mj.experiments import presets
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.study import columns

STUDY_KEYS = ('name', 'description', 'cases', 'seeds', 'output', 'workers', 'preset',
              'settings', 'grid', 'sample')
PARAMETERS = columns.PARAMETERS
SETTINGS_FIELDS, PHYSICS_FIELDS = columns.SETTINGS_FIELDS, columns.PHYSICS_FIELDS
coerce = columns.coerce
#: The most seeds, and sampled points, a study lists (each is a run per case and point:
#: a study this large would take weeks on one machine).
MAX_SEEDS = MAX_POINTS = 100_000


def make_settings(values, preset=presets.DEFAULT):
  """experiment.Settings from parameter values (a parameter not given keeps the value of
  `preset`, else its default)."""
  return presets.build(experiment.Settings(), preset, values)


@dataclasses.dataclass(frozen=True)
class Job:
  """One run of a study: a case, a seed and every parameter."""

  case: str
  seed: int
  params: tuple   # ((name, value), ...) in PARAMETERS order
  preset: str = presets.DEFAULT   # the study's preset (its values are in params)

  @property
  def param_dict(self):
    """The parameters as a dict."""
    return dict(self.params)

  @property
  def run_id(self):
    """A hash of the case, the seed and every parameter."""
    key = json.dumps({'case': self.case, 'seed': self.seed, **self.param_dict},
                     sort_keys=True)
    return hashlib.sha1(key.encode()).hexdigest()[:16]

  def settings(self):
    """The experiment.Settings of this run."""
    return make_settings(self.param_dict)


@dataclasses.dataclass
class Study:
  """A loaded study: its runs and where their results go."""

  name: str
  description: str
  preset: str
  cases: list
  seeds: list
  output: str
  workers: Optional[int]
  swept: list            # names of the parameters that take more than one value
  points: list           # one dict of every parameter per grid or sample point
  jobs: list


def _check_name(name, where):
  """ValueError unless `name` is a study parameter."""
  if name not in PARAMETERS:
    raise ValueError(f'unknown parameter {name!r} in {where}: valid are {list(PARAMETERS)}')


def _seeds(spec):
  """The seed list from a list, a count, or {start, count}."""
  if isinstance(spec, bool):
    raise ValueError(f'seeds must be a list, a count or {{start, count}}, got {spec!r}')
  if isinstance(spec, int):
    spec = {'start': 0, 'count': spec}
  if isinstance(spec, dict):
    unknown = set(spec) - {'start', 'count'}
    if unknown:
      raise ValueError(f'unknown key(s) {sorted(unknown)} in seeds: use start and count')
    start, count = spec.get('start', 0), spec.get('count')
    if (not isinstance(count, int) or isinstance(count, bool) or not 1 <= count <= MAX_SEEDS
        or not isinstance(start, int) or isinstance(start, bool) or start < 0):
      raise ValueError(f'seeds needs count >= 1 (at most {MAX_SEEDS}) and start >= 0, got '
                       f'{spec!r}')
    return list(range(start, start + count))
  if not isinstance(spec, list) or not spec:
    raise ValueError(f'seeds must be a non-empty list, a count or {{start, count}}, '
                     f'got {spec!r}')
  if not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in spec):
    raise ValueError(f'seeds must be integers >= 0, got {spec!r}')
  if len(set(spec)) != len(spec):
    raise ValueError(f'seeds has duplicates: {spec!r}')
  return list(spec)


def _cases(spec):
  """The case list; ValueError for an unknown case."""
  if isinstance(spec, str):
    spec = [spec]
  if not isinstance(spec, list) or not spec:
    raise ValueError(f'cases must be a non-empty list of {list(experiment.CASES)}, '
                     f'got {spec!r}')
  for c in spec:
    if c not in experiment.CASES:
      raise ValueError(f'unknown case {c!r}: valid cases are {list(experiment.CASES)}')
  if len(set(spec)) != len(spec):
    raise ValueError(f'cases has duplicates: {spec!r}')
  return list(spec)


def _grid(table):
  """The points of a [grid] table: every combination of its value lists."""
  if not table:
    raise ValueError('[grid] is empty: list at least one parameter and its values')
  axes = []
  for name, values in table.items():
    _check_name(name, '[grid]')
    if not isinstance(values, list):
      values = [values]
    if not values:
      raise ValueError(f'[grid] {name} has no values')
    values = [coerce(name, v) for v in values]
    if len(set(values)) != len(values):
      raise ValueError(f'[grid] {name} has duplicate values: {values}')
    axes.append((name, values))
  return [dict(zip([n for n, _ in axes], combo))
          for combo in itertools.product(*[v for _, v in axes])]


def _sample(table):
  """The points of a [sample] table: n random draws (seeded) of its parameters."""
  table = dict(table)
  n, seed = table.pop('n', None), table.pop('seed', 0)
  if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= MAX_POINTS:
    raise ValueError(f'[sample] needs n, the number of points (1 to {MAX_POINTS}), got '
                     f'{n!r}')
  if not table:
    raise ValueError('[sample] is empty: give at least one parameter to draw')
  rng = np.random.default_rng(seed)
  specs = []
  for name, spec in table.items():
    _check_name(name, '[sample]')
    if isinstance(spec, list):
      if not spec:
        raise ValueError(f'[sample] {name} has no values to choose from')
      specs.append((name, [coerce(name, v) for v in spec]))
    elif isinstance(spec, dict):
      unknown = set(spec) - {'low', 'high', 'log'}
      if unknown or 'low' not in spec or 'high' not in spec:
        raise ValueError(f'[sample] {name} needs {{low, high[, log]}}, got {spec!r}')
      try:
        low, high = coerce(name, spec['low']), coerce(name, spec['high'])
      except ValueError as e:
        raise ValueError(f'[sample] {name}: {e}') from None
      if not low < high or (spec.get('log') and low <= 0):
        raise ValueError(f'[sample] {name}: need 0 < low < high for log, low < high '
                         f'otherwise, got {spec!r}')
      specs.append((name, (low, high, bool(spec.get('log')))))
    else:
      raise ValueError(f'[sample] {name} must be a list or {{low, high}}, got {spec!r}')
  points = []
  for _ in range(n):
    point = {}
    for name, spec in specs:
      if isinstance(spec, list):
        point[name] = spec[int(rng.integers(len(spec)))]
      else:
        low, high, log = spec
        x = (float(np.exp(rng.uniform(np.log(low), np.log(high)))) if log
             else float(rng.uniform(low, high)))
        point[name] = coerce(name, float(f'{x:.6g}'))
    points.append(point)
  return points


def _full_params(base, point, where, preset=presets.DEFAULT):
  """Every parameter's value at `point` over `preset`, checked by building Settings."""
  try:
    settings = make_settings(dict(base, **point), preset)
  except (ValueError, TypeError) as e:
    raise ValueError(f'{where}: {e}') from None
  full = {k: getattr(settings, k) for k in SETTINGS_FIELDS}
  full.update({k: getattr(settings.physics_params, k) for k in PHYSICS_FIELDS})
  return full


def parse(doc, base_dir='.', default_name='study'):
  """A Study from a parsed TOML document; ValueError naming what is wrong."""
  unknown = set(doc) - set(STUDY_KEYS)
  if unknown:
    raise ValueError(f'unknown key(s) {sorted(unknown)} in the study: valid are '
                     f'{list(STUDY_KEYS)}')
  if ('grid' in doc) == ('sample' in doc):
    raise ValueError('a study needs exactly one of [grid] and [sample]')
  preset = doc.get('preset', presets.DEFAULT)
  if preset not in presets.PRESETS:
    raise ValueError(f'unknown preset {preset!r}: valid are {list(presets.PRESETS)}')
  settings = doc.get('settings', {})
  if not isinstance(settings, dict):
    raise ValueError('[settings] must be a table of parameter = value')
  base = {}
  for name, value in settings.items():
    _check_name(name, '[settings]')
    base[name] = coerce(name, value)
  raw = _grid(doc['grid']) if 'grid' in doc else _sample(doc['sample'])
  points = [_full_params(base, p, f'point {i} {p}', preset) for i, p in enumerate(raw)]
  swept = [n for n in PARAMETERS if len({p[n] for p in points}) > 1]
  cases = _cases(doc.get('cases', list(experiment.CASES)))
  seeds = _seeds(doc.get('seeds', 1))
  workers = doc.get('workers')
  if workers is not None and (not isinstance(workers, int) or workers < 1):
    raise ValueError(f'workers must be an integer >= 1, got {workers!r}')
  name = str(doc.get('name', default_name))
  output = os.path.join(base_dir, str(doc.get('output', name)))
  jobs, seen = [], set()
  for point in points:
    params = tuple((k, point[k]) for k in PARAMETERS)
    if params in seen:
      continue
    seen.add(params)
    jobs += [Job(c, s, params, preset) for c in cases for s in seeds]
  return Study(name=name, description=str(doc.get('description', '')), preset=preset,
               cases=cases,
               seeds=seeds, output=output, workers=workers, swept=swept, points=points,
               jobs=jobs)


def load(path):
  """A Study from a TOML file; output folders are relative to the file's folder."""
  with open(path, 'rb') as f:
    try:
      doc = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
      raise ValueError(f'{path}: not valid TOML: {e}') from None
  stem = os.path.splitext(os.path.basename(path))[0]
  try:
    return parse(doc, os.path.dirname(os.path.abspath(path)), stem)
  except ValueError as e:
    raise ValueError(f'{path}: {e}') from None
