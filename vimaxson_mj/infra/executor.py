"""Independent jobs run in this process, in local worker processes or on a Dask cluster.

`mapped` starts ``fn(job)`` for every job and gives the results as they finish;
`progress` is the command lines' progress bar (tqdm, on stderr). Used by
``python -m tasks.wall`` (runs of cases and seeds) and by `study.run` (study rows).

Faults (docs/getting-started.md, "Faults and interrupts"): local workers ignore SIGINT (the parent decides
what Ctrl-C keeps) and end themselves when the parent is gone, even if it was killed
with SIGKILL (`watch_parent`). A worker that dies takes the process pool down with it
(concurrent.futures cannot tell which job killed it): the pool is rebuilt and every job
that was in flight is started again, up to `RETRIES` times; a job that was in flight at
an earlier death runs with no other such job beside it, so a job that kills its worker
every time uses up its own retries, not its neighbours'. Leaving `mapped` early (an
exception, Ctrl-C) kills the workers at once, and so does leaving it at the end (a
worker stopped by SIGSTOP would otherwise be waited on for good).

Each job has a time limit (`TIME_LIMIT` seconds by default, far beyond any run of the
package's commands; the command lines' --time-limit): a job still running when it is
spent is recorded as a `Failure` with ``timed_out`` set (through `on_error`), the pool
is rebuilt (its worker is replaced: a stuck or stopped worker cannot hold the command),
and the other jobs in flight are started again without counting against their retries.
In this process (one worker) the limit is a SIGALRM timer.
"""

import argparse
import collections
import concurrent.futures
import contextlib
import dataclasses
import multiprocessing
import os
import signal
import sys
import threading
import time

import tqdm

from vimaxson_mj.infra import interrupts

#: Times a job whose worker process died is started again before it counts as failed.
RETRIES = 2
#: Seconds between a worker's checks that its parent is alive.
WATCH_PERIOD = 0.5
#: Seconds `mapped` waits for a Dask scheduler to have a worker (the command lines'
#: --scheduler-timeout).
SCHEDULER_TIMEOUT = 60.0
#: Seconds a job may run before it is stopped and recorded as timed out (the command
#: lines' --time-limit): 6 hours, a default no run of the default settings is meant to
#: reach (a run of at most 40000 control steps; set it lower to catch a stuck worker soon).
TIME_LIMIT = 6 * 3600.0


class SchedulerError(RuntimeError):
  """The Dask scheduler cannot be reached or has no workers."""


@dataclasses.dataclass(frozen=True)
class Failure:
  """What a job that failed gives as its result with ``on_error=Failure``: its error, and
  whether it was stopped by the time limit."""

  error: str
  timed_out: bool = False

  def __post_init__(self):
    if not isinstance(self.error, str) or not self.error:
      raise ValueError(f'a Failure needs its error message, got {self.error!r}')


class TimeLimit(Exception):
  """A job ran past its time limit."""


def failure(job, message):
  """An `on_error` that makes each failed job's result a `Failure` (timed out when the
  message says so)."""
  del job
  return Failure(message, timed_out=message.startswith(TIMED_OUT))


#: How the message of a job stopped by its time limit begins.
TIMED_OUT = 'timed out'


@contextlib.contextmanager
def mapped(fn, jobs, workers=1, scheduler=None, on_error=None, key=None,
           retries=RETRIES, scheduler_timeout=SCHEDULER_TIMEOUT, time_limit=TIME_LIMIT):
  """Starts fn(job) for each job; yields an iterator of (job, result) as they finish.

  With no `scheduler` and `workers` <= 1 the jobs run here, in order, as the iterator is
  read; otherwise they start at once, in `workers` local processes or on the Dask
  scheduler at address `scheduler` (task names `key(job)`; SchedulerError when it has
  no worker within `scheduler_timeout` seconds). A job whose local worker died is
  started again up to `retries` times. A job that fails, or runs past `time_limit`
  seconds (None: no limit; not on Dask), gives ``on_error(job, message)`` as its result
  (`failure`: a `Failure`), or raises when `on_error` is None. No jobs start nothing (no
  pool, no connection). Leaving the context stops the jobs not yet done.
  """
  if time_limit is not None and not 0 < time_limit < float('inf'):
    raise ValueError(f'time_limit must be a number of seconds > 0, got {time_limit!r}')
  jobs = list(jobs)
  if not jobs:
    yield iter(())
  elif scheduler:
    with _dask(fn, jobs, scheduler, on_error, key, scheduler_timeout) as finished:
      yield finished
  elif workers > 1:
    with Pool(workers) as pool:
      yield run_in_pool(pool, fn, jobs, on_error, retries, time_limit)
  else:
    yield _here(fn, jobs, on_error, time_limit)


# ---- this process -------------------------------------------------------------------

def _here(fn, jobs, on_error, time_limit):
  """(job, fn(job)) of each job, run here in order, each under `time_limit`."""
  for job in jobs:
    try:
      with _alarm(time_limit):
        result = fn(job)
    except TimeLimit as e:
      result = _failed(on_error, job, f'{TIMED_OUT} after {time_limit:g} s', e)
    except Exception as e:  # noqa: BLE001 - fn raised: the job's failure
      result = _failed(on_error, job, f'{type(e).__name__}: {e}', e)
    yield job, result


@contextlib.contextmanager
def _alarm(seconds):
  """TimeLimit raised in the block after `seconds` (a SIGALRM timer; only in the main
  thread, and None: no limit)."""
  if seconds is None or threading.current_thread() is not threading.main_thread():
    yield
    return

  def expired(signum, frame):
    raise TimeLimit(f'{TIMED_OUT} after {seconds:g} s')
  previous = signal.signal(signal.SIGALRM, expired)
  signal.setitimer(signal.ITIMER_REAL, seconds)
  try:
    yield
  finally:
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, previous)


# ---- local processes ----------------------------------------------------------------

def _alive(pid):
  """Whether process `pid` exists and is not a zombie (Linux /proc; else a signal 0)."""
  try:
    with open(f'/proc/{pid}/stat') as f:
      return f.read().rsplit(')', 1)[1].split()[0] not in ('Z', 'X')
  except FileNotFoundError:
    return False
  except OSError:
    try:
      os.kill(pid, 0)
    except ProcessLookupError:
      return False
    return True


def watch_parent(parent):
  """A worker's initializer: ignore SIGINT (SIGTERM kills it), and exit when process
  `parent` is gone."""
  signal.signal(signal.SIGINT, signal.SIG_IGN)
  interrupts.reset_in_worker()
  direct = os.getppid() == parent

  def watch():
    """Polls the parent; ends this process without cleanup once it is gone."""
    while (not direct or os.getppid() == parent) and _alive(parent):
      time.sleep(WATCH_PERIOD)
    os._exit(1)
  threading.Thread(target=watch, name='watch-parent', daemon=True).start()


@contextlib.contextmanager
def _sigint_ignored():
  """SIGINT ignored within the block (in the main thread; elsewhere nothing changes)."""
  if threading.current_thread() is not threading.main_thread():
    yield
    return
  previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
  try:
    yield
  finally:
    signal.signal(signal.SIGINT, previous)


class Pool:
  """A process pool whose workers die with this process; rebuilt after a worker dies."""

  def __init__(self, workers):
    self.workers = workers
    self._pool, self._before = None, set()

  def submit(self, fn, job):
    """Starts fn(job) in a worker (starting the pool if needed); returns its future."""
    if self._pool is None:
      self._before = set(multiprocessing.active_children())
      self._pool = concurrent.futures.ProcessPoolExecutor(
          self.workers, initializer=watch_parent, initargs=(os.getpid(),))
    return self._pool.submit(fn, job)

  def close(self):
    """Kills the workers and shuts the pool down (jobs still running are lost; a worker
    that is stuck or stopped cannot hold this up)."""
    if self._pool is None:
      return
    with _sigint_ignored(), interrupts.deferred():   # a second Ctrl-C waits for this
      for process in set(multiprocessing.active_children()) - self._before:
        process.kill()
      self._pool.shutdown(wait=True, cancel_futures=True)
      self._pool = None

  def __enter__(self):
    return self

  def __exit__(self, *_):
    self.close()


def run_in_pool(pool, fn, jobs, on_error, retries, time_limit=None):
  """(job, result) of each job as it finishes in `pool`, a job whose worker died
  started again in a rebuilt pool up to `retries` times, a job past `time_limit`
  seconds failed and its pool rebuilt."""
  pending = collections.deque(range(len(jobs)))
  deaths = collections.Counter()
  running = {}                                   # future -> job index
  started = {}                                   # future -> when it was submitted
  while pending or running:
    # A worker may die between two waits: the pool is then found broken at a submit.
    broken = _fill(pool, fn, jobs, pending, running, deaths)
    now = time.monotonic()
    started.update({f: now for f in running if f not in started})
    wait = (None if time_limit is None or not running else
            max(0.0, min(started[f] for f in running) + time_limit - now))
    done = (concurrent.futures.wait(running, timeout=wait, return_when='FIRST_COMPLETED')[0]
            if running else ())
    for future in done:
      try:
        result = future.result()
      except concurrent.futures.process.BrokenProcessPool as e:
        broken = e
        continue
      except Exception as e:  # noqa: BLE001 - fn raised in the worker
        result = _failed(on_error, jobs[running[future]], f'{type(e).__name__}: {e}', e)
      started.pop(future, None)
      yield jobs[running.pop(future)], result
    if broken is not None:
      started.clear()
      yield from _after_death(pool, jobs, on_error, retries, pending, running, deaths,
                              broken)
      continue
    late = [f for f in running if time_limit is not None
            and time.monotonic() - started[f] >= time_limit]
    if late:
      started.clear()
      yield from _after_time_limit(pool, jobs, on_error, pending, running, late,
                                   time_limit)


def _after_time_limit(pool, jobs, on_error, pending, running, late, time_limit):
  """Jobs `late` (futures) ran past the time limit: yields (job, failure) for each,
  kills the pool (a new one replaces its workers) and queues the other jobs in flight
  again, first, their retries untouched."""
  pool.close()
  sys.stderr.write(f'{len(late)} job(s) ran past the time limit of {time_limit:g} s '
                   f'(--time-limit): recorded as timed out; the workers are replaced and '
                   f'the {len(running) - len(late)} other job(s) in flight started again\n')
  for future in late:
    job = jobs[running.pop(future)]
    yield job, _failed(on_error, job, f'{TIMED_OUT} after {time_limit:g} s',
                       TimeLimit(f'{TIMED_OUT} after {time_limit:g} s'))
  for i in sorted(running.values(), reverse=True):
    pending.appendleft(i)
  running.clear()


def _fill(pool, fn, jobs, pending, running, deaths):
  """Submits pending jobs until every worker has one; at most one job that was in
  flight at a worker's death at a time. Returns the BrokenProcessPool of a pool whose
  worker died since the last wait (the job stays pending), else None."""
  suspect_running = any(deaths[i] for i in running.values())
  for i in list(pending):
    if len(running) >= pool.workers:
      return None
    if deaths[i] and suspect_running:
      continue
    try:
      future = pool.submit(fn, jobs[i])
    except concurrent.futures.process.BrokenProcessPool as e:
      return e
    pending.remove(i)
    running[future] = i
    suspect_running = suspect_running or bool(deaths[i])
  return None


def _after_death(pool, jobs, on_error, retries, pending, running, deaths, error):
  """A worker died: rebuilds the pool and queues the jobs in flight again (first),
  yielding (job, failure) for those out of retries."""
  pool.close()
  sys.stderr.write(f'a worker process died ({type(error).__name__}); the pool is rebuilt '
                   f'and the {len(running)} job(s) in flight are started again (each at '
                   f'most {retries} times)\n')
  for i in sorted(running.values(), reverse=True):
    deaths[i] += 1
    if deaths[i] > retries:
      yield jobs[i], _failed(on_error, jobs[i], f'worker died {deaths[i]} times running '
                             f'it (killed by a signal or out of memory?): '
                             f'{type(error).__name__}', error)
    else:
      pending.appendleft(i)
  running.clear()


def _failed(on_error, job, message, error):
  """on_error(job, message), or `error` raised when there is no on_error."""
  if on_error is None:
    raise error
  return on_error(job, message)


# ---- Dask ---------------------------------------------------------------------------

@contextlib.contextmanager
def _dask(fn, jobs, address, on_error, key, timeout):
  """The finished (job, result) pairs of the Dask cluster at `address`."""
  from dask import distributed
  try:
    client = distributed.Client(address, timeout=min(timeout, 30))
  except (OSError, TimeoutError) as e:
    raise SchedulerError(f'cannot reach the Dask scheduler {address}: {e}') from None
  with client:
    try:
      client.wait_for_workers(1, timeout=timeout)
    except (OSError, TimeoutError):
      raise SchedulerError(f'the Dask scheduler {address} has no workers after '
                           f'{timeout:g} s (--scheduler-timeout)') from None
    futures = {client.submit(fn, job, key=key(job) if key else None, pure=False): job
               for job in jobs}
    try:
      yield _dask_results(distributed.as_completed(list(futures)), futures, on_error)
    finally:
      client.cancel(list(futures))


def _dask_results(done, futures, on_error):
  """(job, result) of each Dask future in `done`; a failure through `on_error`."""
  for future in done:
    job = futures[future]
    try:
      result = future.result()
    except Exception as e:  # noqa: BLE001 - a worker died or was lost, or fn raised
      result = _failed(on_error, job, f'dask: {type(e).__name__}: {e}', e)
    yield job, result


def check_scheduler(address):
  """Raises ValueError unless `address` is a Dask scheduler address and Dask is here."""
  if not address.startswith(('tcp://', 'tls://', 'inproc://', 'ws://')):
    raise ValueError(f'--scheduler must be an address like tcp://HOST:PORT, got '
                     f'{address!r}')
  try:
    import dask.distributed  # noqa: F401
  except ImportError:
    raise ValueError("--scheduler needs Dask: pip install 'vimaxson-mj[study]'") from None


def _seconds(text):
  """An argparse type for a finite number of seconds > 0."""
  try:
    value = float(text)
  except ValueError:
    raise argparse.ArgumentTypeError(f'must be a number of seconds, got {text!r}') from None
  if not 0 < value < float('inf'):
    raise argparse.ArgumentTypeError(f'must be > 0 and finite, got {text}')
  return value


def add_timeout_flag(parser):
  """Adds --scheduler-timeout (seconds to wait for a Dask worker) to a command line."""
  parser.add_argument('--scheduler-timeout', type=_seconds, default=SCHEDULER_TIMEOUT,
                      metavar='SECONDS',
                      help='give up when the Dask scheduler has no worker within this '
                           'time (default %(default)g)')


def add_time_limit_flag(parser):
  """Adds --time-limit (seconds a run may take before it is recorded as timed out)."""
  parser.add_argument('--time-limit', type=_seconds, default=TIME_LIMIT, metavar='SECONDS',
                      help='stop a run that takes longer, record it as timed out and '
                           'replace its worker (default %(default)g)')


def progress(total, quiet=False, initial=0):
  """A progress bar of `total` runs on stderr (`initial` done before); off when `quiet`."""
  return tqdm.tqdm(total=total, initial=initial, desc='runs', unit='run', file=sys.stderr,
                   disable=quiet, dynamic_ncols=True)
