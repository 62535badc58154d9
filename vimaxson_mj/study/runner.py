"""Running a study: each job measured (`run_job`) and appended to the study's table.

A crashed run is a row with its error, never a stop. Rows record `code_version`, so rows
made by other simulation code are seen and, when asked, run again.
"""

import ast
import dataclasses
import hashlib
import os
import time
import traceback

from vimaxson_mj.infra import executor
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.study import metrics
from vimaxson_mj.study import columns
from vimaxson_mj.study import table as table_lib

_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: What is not simulation (running, tabulating and drawing results): left out of
#: code_version, so a change there does not make a study's rows stale.
_PLUMBING = (os.path.dirname(os.path.abspath(__file__)),
             os.path.join(_PACKAGE, 'infra'), os.path.join(_PACKAGE, 'reporting'))
_CODE_VERSION = None


def _plumbing(path):
  """Whether `path` is one of the study's own sources (not simulation)."""
  return any(path == p or path.startswith(p + os.sep) for p in _PLUMBING)


def code_of(path):
  """What of a source file is code: a .py file's syntax tree without its docstrings (so
  neither a comment nor a docstring changes it), an MJCF file's bytes."""
  with open(path, 'rb') as f:
    source = f.read()
  if not path.endswith('.py'):
    return source
  tree = ast.parse(source, path)
  for node in ast.walk(tree):
    body = getattr(node, 'body', None)
    if (isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
        and body and isinstance(body[0], ast.Expr)
        and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str)):
      node.body = body[1:] or [ast.Pass()]
  return ast.dump(tree).encode()


def code_version():
  """A hash of the simulation's code (the package's .py files but the study's, the
  infrastructure's and the reporting's, without comments or docstrings; and the MJCF).
  Rows record it, so rows made by other code are seen (`run(rerun_stale=True)`).
  """
  global _CODE_VERSION
  if _CODE_VERSION is None:
    digest = hashlib.sha1()
    for root in (_PACKAGE, os.path.join(os.path.dirname(_PACKAGE), 'assets')):
      for folder, dirs, files in sorted(os.walk(root)):
        dirs.sort()
        for name in sorted(files):
          path = os.path.join(folder, name)
          if not name.endswith(('.py', '.xml')) or _plumbing(path):
            continue
          digest.update(os.path.relpath(path, root).encode())
          digest.update(code_of(path))
    _CODE_VERSION = digest.hexdigest()[:12]
  return _CODE_VERSION


def _row(job, measured, seconds):
  """The table row of `job` with its Metrics `measured`."""
  return {'run_id': job.run_id, 'case': job.case, 'seed': job.seed, 'preset': job.preset,
          **job.param_dict,
          **dataclasses.asdict(measured), 'code_version': code_version(),
          'wall_clock_s': seconds}


def run_job(job):
  """Runs one Job; returns its row (a crash is recorded in 'error', never raised)."""
  start = time.perf_counter()
  try:
    result, measured = metrics.measure(experiment.Run(job.case, job.seed, job.settings()))
    outcome = columns.Metrics(
        finished=result.steps is not None, **measured,
        **{name: getattr(result, name) for name in columns.RESULT_METRICS})
  except Exception as e:  # noqa: BLE001 - a crashed run is data, not a stop
    last = traceback.extract_tb(e.__traceback__)[-1]
    outcome = columns.Metrics(error=f'{type(e).__name__}: {e} '
                                    f'({os.path.basename(last.filename)}:{last.lineno})')
  return _row(job, outcome, round(time.perf_counter() - start, 3))


def failed_row(job, message):
  """The row of a job whose worker died before returning."""
  return _row(job, columns.Metrics(error=message), None)


def run(study, workers=1, scheduler=None, retry_failed=False, prune=False,
        rerun_stale=False, on_row=None, scheduler_timeout=executor.SCHEDULER_TIMEOUT,
        time_limit=executor.TIME_LIMIT):
  """Runs the study's jobs that have no row yet; returns (Table, rows of this study).

  `retry_failed` runs crashed runs again; `prune` drops rows of runs not in the study;
  `rerun_stale` runs again the runs whose rows another code version made. A run whose
  worker process died is started again (`executor.RETRIES` times) before its row records
  the death; a run past `time_limit` seconds is a row recording that it timed out.
  """
  table = table_lib.Table(study.output)
  if retry_failed:
    table.drop_failed()
  if rerun_stale:
    table.drop_stale(code_version())
  if prune:
    table.keep_only({j.run_id for j in study.jobs})
  done = table.done_ids
  todo = [j for j in study.jobs if j.run_id not in done]
  with executor.mapped(run_job, todo, workers, scheduler, on_error=failed_row,
                       key=lambda job: f'run-{job.run_id}',
                       scheduler_timeout=scheduler_timeout,
                       time_limit=time_limit) as results:
    for _, row in results:
      table.append(row)
      if on_row is not None:
        on_row(row)
  ids = {j.run_id for j in study.jobs}
  return table, [r for r in table.rows if r['run_id'] in ids]
