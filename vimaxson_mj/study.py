"""Physics-fidelity studies: a grid or random sample of parameters, run and tabulated.

A study is read from TOML (`load`): the cases, the seeds, fixed settings, and either a
``[grid]`` (every combination of the listed values) or a ``[sample]`` (``n`` random
points). Every grid point is made into `experiment.Settings` and
`physics_params.PhysicsParams` when the study is loaded, so an invalid value fails before
anything runs. Each run becomes one row of a tidy table (`COLUMNS`): every parameter,
then every metric. A run's identity (`Job.run_id`) is a hash of its case, seed and all
parameters, so a study that is started again skips the runs already in its table.
"""

import csv
import dataclasses
import hashlib
import itertools
import json
import os
import time
import tomllib
import traceback
from typing import Optional

import numpy as np

from vimaxson_mj import executor
from vimaxson_mj import experiment
from vimaxson_mj import metrics
from vimaxson_mj import physics_params

SETTINGS_FIELDS = tuple(f.name for f in dataclasses.fields(experiment.Settings)
                        if f.name != 'physics')
PHYSICS_FIELDS = tuple(f.name for f in dataclasses.fields(physics_params.PhysicsParams))
PARAMETERS = SETTINGS_FIELDS + PHYSICS_FIELDS

#: Type of every parameter (a str type name; 'float?' may be None).
PARAMETER_TYPES = {
    'wall_length': 'int?', 'max_steps': 'int', 'n_red': 'int?', 'scenario': 'str',
    'arena': 'str', 'n_unused_goals': 'int', 'repeat_demonstration': 'bool',
    'exploration': 'str', 'learner_noise': 'float', 'teacher_forward': 'bool',
    'mode': 'str', 'floor_damping': 'float', 'floor_friction': 'float', 'laid_friction': 'float', 'disc_mass': 'float', 'drive_force': 'float',
    'physics_timestep': 'float', 'grip_time_constant': 'float', 'sensor_noise': 'float',
    'actuator_noise': 'float', 'disc_radius': 'float?'}

#: The metric columns and their types.
METRIC_TYPES = {
    'finished': 'bool', 'steps': 'int?', 'steps_run': 'int?', 'wall_discs': 'int?',
    'complete': 'bool?',
    'straightness': 'float?', 'wall_damage': 'int?', 'grip_failures': 'int?',
    'tracking_turn_deg': 'float?', 'tracking_forward_units': 'float?',
    'physics_warnings': 'int?', 'misplaced_drops': 'int?', 'figure7': 'bool?',
    'figure7_first_pass': 'bool?', 'demonstrations': 'int?', 'observe_steps': 'int?',
    'error': 'str?'}
#: Columns that vary from machine to machine: left out when tables are compared.
TIMING_COLUMNS = ('wall_clock_s',)
COLUMN_TYPES = dict({'run_id': 'str', 'case': 'str', 'seed': 'int'}, **PARAMETER_TYPES,
                    **METRIC_TYPES, code_version='str', wall_clock_s='float?')
COLUMNS = tuple(COLUMN_TYPES)
STUDY_KEYS = ('name', 'description', 'cases', 'seeds', 'output', 'workers', 'settings',
              'grid', 'sample')
RESULTS_CSV = 'results.csv'


# ---- the study file -----------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Job:
  """One run of a study: a case, a seed and every parameter."""

  case: str
  seed: int
  params: tuple   # ((name, value), ...) in PARAMETERS order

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
    p = self.param_dict
    physics = physics_params.PhysicsParams(**{k: p[k] for k in PHYSICS_FIELDS})
    return experiment.Settings(physics=physics, **{k: p[k] for k in SETTINGS_FIELDS})


@dataclasses.dataclass
class Study:
  """A loaded study: its runs and where their results go."""

  name: str
  description: str
  cases: list
  seeds: list
  output: str
  workers: Optional[int]
  swept: list            # names of the parameters that take more than one value
  points: list           # one dict of every parameter per grid or sample point
  jobs: list


def coerce(name, value):
  """`value` as parameter `name`'s type; ValueError naming the problem."""
  kind = PARAMETER_TYPES[name]
  if kind.endswith('?') and value in (None, 'none', 'None'):
    return None
  kind = kind.rstrip('?')
  if kind == 'bool':
    if not isinstance(value, bool):
      raise ValueError(f'parameter {name} must be true or false, got {value!r}')
    return value
  if kind == 'str':
    if not isinstance(value, str):
      raise ValueError(f'parameter {name} must be a string, got {value!r}')
    return value
  if isinstance(value, bool) or not isinstance(value, (int, float)):
    raise ValueError(f'parameter {name} must be a number, got {value!r}')
  if kind == 'int':
    if value != int(value):
      raise ValueError(f'parameter {name} must be an integer, got {value!r}')
    return int(value)
  return float(value)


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
    if not isinstance(count, int) or count < 1 or not isinstance(start, int) or start < 0:
      raise ValueError(f'seeds needs count >= 1 and start >= 0, got {spec!r}')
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
  if not isinstance(n, int) or isinstance(n, bool) or n < 1:
    raise ValueError(f'[sample] needs n, the number of points (>= 1), got {n!r}')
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
      low, high = coerce(name, spec['low']), coerce(name, spec['high'])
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


def _full_params(base, point, where):
  """Every parameter's value at `point`, checked by building Settings."""
  values = dict(base, **point)
  try:
    physics = physics_params.PhysicsParams(**{k: values[k] for k in PHYSICS_FIELDS
                                              if k in values})
    settings = experiment.Settings(physics=physics, **{k: values[k] for k in
                                                       SETTINGS_FIELDS if k in values})
  except (ValueError, TypeError) as e:
    raise ValueError(f'{where}: {e}') from None
  full = {k: getattr(settings, k) for k in SETTINGS_FIELDS}
  full.update({k: getattr(physics, k) for k in PHYSICS_FIELDS})
  return full


def parse(doc, base_dir='.', default_name='study'):
  """A Study from a parsed TOML document; ValueError naming what is wrong."""
  unknown = set(doc) - set(STUDY_KEYS)
  if unknown:
    raise ValueError(f'unknown key(s) {sorted(unknown)} in the study: valid are '
                     f'{list(STUDY_KEYS)}')
  if ('grid' in doc) == ('sample' in doc):
    raise ValueError('a study needs exactly one of [grid] and [sample]')
  settings = doc.get('settings', {})
  if not isinstance(settings, dict):
    raise ValueError('[settings] must be a table of parameter = value')
  base = {}
  for name, value in settings.items():
    _check_name(name, '[settings]')
    base[name] = coerce(name, value)
  raw = _grid(doc['grid']) if 'grid' in doc else _sample(doc['sample'])
  points = [_full_params(base, p, f'point {i} {p}') for i, p in enumerate(raw)]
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
    jobs += [Job(c, s, params) for c in cases for s in seeds]
  return Study(name=name, description=str(doc.get('description', '')), cases=cases,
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


# ---- one run ------------------------------------------------------------------------

_CODE_VERSION = None


def code_version():
  """A hash of the simulation's sources (package .py files but this one, and the MJCF).

  Rows record it, so rows made by other code are seen (`run(rerun_stale=True)`).
  """
  global _CODE_VERSION
  if _CODE_VERSION is None:
    package = os.path.dirname(os.path.abspath(__file__))
    roots = [package, os.path.join(os.path.dirname(package), 'assets')]
    digest = hashlib.sha1()
    for root in roots:
      for folder, dirs, files in sorted(os.walk(root)):
        dirs.sort()
        for name in sorted(files):
          path = os.path.join(folder, name)
          if not name.endswith(('.py', '.xml')) or path == os.path.abspath(__file__):
            continue
          digest.update(os.path.relpath(path, root).encode())
          with open(path, 'rb') as f:
            digest.update(f.read())
    _CODE_VERSION = digest.hexdigest()[:12]
  return _CODE_VERSION


def run_job(job):
  """Runs one Job; returns its row (a crash is recorded in 'error', never raised)."""
  start = time.perf_counter()
  row = {'run_id': job.run_id, 'case': job.case, 'seed': job.seed, **job.param_dict}
  row.update({k: None for k in METRIC_TYPES})
  try:
    result, measured = metrics.measure(experiment.Run(job.case, job.seed, job.settings()))
    row.update(finished=result.steps is not None, steps=result.steps,
               steps_run=result.steps_run, wall_discs=result.wall_discs,
               complete=result.complete,
               straightness=result.straightness, misplaced_drops=result.misplaced_drops,
               figure7=result.figure7, figure7_first_pass=result.figure7_first_pass,
               demonstrations=result.demonstrations, observe_steps=result.observe_steps,
               **measured)
  except Exception as e:  # noqa: BLE001 - a crashed run is data, not a stop
    row['finished'] = False
    last = traceback.extract_tb(e.__traceback__)[-1]
    row['error'] = (f'{type(e).__name__}: {e} '
                    f'({os.path.basename(last.filename)}:{last.lineno})')
  row['code_version'] = code_version()
  row['wall_clock_s'] = round(time.perf_counter() - start, 3)
  return row


def failed_row(job, message):
  """The row of a job whose worker died before returning."""
  row = {'run_id': job.run_id, 'case': job.case, 'seed': job.seed, **job.param_dict}
  row.update({k: None for k in METRIC_TYPES}, finished=False, error=message,
             code_version=code_version(), wall_clock_s=None)
  return row


# ---- the table ----------------------------------------------------------------------

def _to_text(value):
  """A CSV cell: '' for None, repr-exact floats."""
  if value is None:
    return ''
  if isinstance(value, float):
    return repr(value)
  return str(value)


def _from_text(text, kind):
  """The value of a CSV cell of type `kind`."""
  if text == '' and (kind.endswith('?') or kind == 'str'):
    return None if kind.endswith('?') else ''
  kind = kind.rstrip('?')
  if kind == 'bool':
    if text not in ('True', 'False'):
      raise ValueError(f'not a bool: {text!r}')
    return text == 'True'
  if kind == 'int':
    return int(text)
  if kind == 'float':
    return float(text)
  return text


class Table:
  """The study's results.csv: appended one row at a time, read back typed."""

  def __init__(self, folder):
    """Opens (creating) `folder`/results.csv, repairing a row cut short by a kill."""
    os.makedirs(folder, exist_ok=True)
    self.path = os.path.join(folder, RESULTS_CSV)
    self.rows = self._read() if os.path.exists(self.path) else []
    self._rewrite()

  def _read(self):
    """The complete, distinct rows in the file (first occurrence of each run_id)."""
    with open(self.path, newline='') as f:
      text = f.read()
    if text and not text.endswith('\n'):
      text = text[:text.rfind('\n') + 1]       # the last row was cut short
    lines = list(csv.reader(text.splitlines()))
    if not lines:
      return []
    if tuple(lines[0]) != COLUMNS:
      raise ValueError(f'{self.path} has other columns than this version writes; '
                       'use another output folder')
    rows, seen = [], set()
    for cells in lines[1:]:
      if len(cells) != len(COLUMNS):
        continue
      try:
        row = {c: _from_text(t, COLUMN_TYPES[c]) for c, t in zip(COLUMNS, cells)}
      except ValueError:
        continue
      if row['run_id'] not in seen:
        seen.add(row['run_id'])
        rows.append(row)
    return rows

  def _rewrite(self):
    """Writes the header and the rows afresh (atomically)."""
    tmp = self.path + '.tmp'
    with open(tmp, 'w', newline='') as f:
      w = csv.writer(f)
      w.writerow(COLUMNS)
      for row in self.rows:
        w.writerow([_to_text(row[c]) for c in COLUMNS])
      f.flush()
      os.fsync(f.fileno())
    os.replace(tmp, self.path)

  @property
  def done_ids(self):
    """run_ids with a row."""
    return {r['run_id'] for r in self.rows}

  def drop_failed(self):
    """Removes the rows of crashed runs (so they run again)."""
    self.rows = [r for r in self.rows if not r['error']]
    self._rewrite()

  def drop_stale(self, version):
    """Removes the rows made by another code version (so they run again)."""
    self.rows = [r for r in self.rows if r['code_version'] == version]
    self._rewrite()

  def keep_only(self, run_ids):
    """Removes the rows of runs not in `run_ids` (runs no longer in the study)."""
    self.rows = [r for r in self.rows if r['run_id'] in run_ids]
    self._rewrite()

  def append(self, row):
    """Adds one row and makes it durable before returning."""
    with open(self.path, 'a', newline='') as f:
      csv.writer(f).writerow([_to_text(row.get(c)) for c in COLUMNS])
      f.flush()
      os.fsync(f.fileno())
    self.rows.append(row)


def comparable(rows):
  """Rows without timing columns, sorted by run_id: equal for equal runs."""
  return sorted(({k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in rows),
                key=lambda r: r['run_id'])


def write_parquet(rows, path):
  """Writes the rows as Parquet with typed columns; False when pyarrow is missing."""
  try:
    import pyarrow as pa
    import pyarrow.parquet as pq
  except ImportError:
    return False
  types = {'int': pa.int64(), 'float': pa.float64(), 'bool': pa.bool_(),
           'str': pa.string()}
  schema = pa.schema([(c, types[COLUMN_TYPES[c].rstrip('?')]) for c in COLUMNS])
  table = pa.table({c: [r.get(c) for r in rows] for c in COLUMNS}, schema=schema)
  pq.write_table(table, path)
  return True


# ---- running ------------------------------------------------------------------------

def run(study, workers=1, scheduler=None, retry_failed=False, prune=False,
        rerun_stale=False, on_row=None):
  """Runs the study's jobs that have no row yet; returns (Table, rows of this study).

  `retry_failed` runs crashed runs again; `prune` drops rows of runs not in the study;
  `rerun_stale` runs again the runs whose rows another code version made.
  """
  table = Table(study.output)
  if retry_failed:
    table.drop_failed()
  if rerun_stale:
    table.drop_stale(code_version())
  if prune:
    table.keep_only({j.run_id for j in study.jobs})
  done = table.done_ids
  todo = [j for j in study.jobs if j.run_id not in done]
  with executor.mapped(run_job, todo, workers, scheduler, on_error=failed_row,
                       key=lambda job: f'run-{job.run_id}') as results:
    for _, row in results:
      table.append(row)
      if on_row is not None:
        on_row(row)
  ids = {j.run_id for j in study.jobs}
  return table, [r for r in table.rows if r['run_id'] in ids]
