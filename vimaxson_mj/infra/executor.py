"""Independent jobs run in this process, in local worker processes or on a Dask cluster.

`mapped` starts ``fn(job)`` for every job and gives the results as they finish;
`progress` is the command lines' progress bar (tqdm, on stderr). Used by
``python -m tasks.wall`` (runs of cases and seeds) and by `study.run` (study rows).

Faults (README "Faults and interrupts"): local workers ignore SIGINT (the parent decides
what Ctrl-C keeps) and end themselves when the parent is gone, even if it was killed
with SIGKILL (`watch_parent`). A worker that dies takes the process pool down with it
(concurrent.futures cannot tell which job killed it): the pool is rebuilt and every job
that was in flight is started again, up to `RETRIES` times; a job that was in flight at
an earlier death runs with no other such job beside it, so a job that kills its worker
every time uses up its own retries, not its neighbours'. Leaving `mapped` early (an
exception, Ctrl-C) kills the workers at once.
"""

import argparse
import collections
import concurrent.futures
import contextlib
import multiprocessing
import os
import signal
import sys
import threading
import time

import tqdm

#: Times a job whose worker process died is started again before it counts as failed.
RETRIES = 2
#: Seconds between a worker's checks that its parent is alive.
WATCH_PERIOD = 0.5
#: Seconds `mapped` waits for a Dask scheduler to have a worker (the command lines'
#: --scheduler-timeout).
SCHEDULER_TIMEOUT = 60.0


class SchedulerError(RuntimeError):
  """The Dask scheduler cannot be reached or has no workers."""


@contextlib.contextmanager
def mapped(fn, jobs, workers=1, scheduler=None, on_error=None, key=None,
           retries=RETRIES, scheduler_timeout=SCHEDULER_TIMEOUT):
  """Starts fn(job) for each job; yields an iterator of (job, result) as they finish.

  With no `scheduler` and `workers` <= 1 the jobs run here, in order, as the iterator is
  read; otherwise they start at once, in `workers` local processes or on the Dask
  scheduler at address `scheduler` (task names `key(job)`; SchedulerError when it has
  no worker within `scheduler_timeout` seconds). A job whose local worker died is
  started again up to `retries` times. A job that fails gives ``on_error(job, message)``
  as its result, or raises when `on_error` is None. No jobs start nothing (no pool, no
  connection). Leaving the context stops the jobs not yet done.
  """
  jobs = list(jobs)
  if not jobs:
    yield iter(())
  elif scheduler:
    with _dask(fn, jobs, scheduler, on_error, key, scheduler_timeout) as finished:
      yield finished
  elif workers > 1:
    with Pool(workers) as pool:
      yield run_in_pool(pool, fn, jobs, on_error, retries)
  else:
    yield ((job, fn(job)) for job in jobs)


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
  """A worker's initializer: ignore SIGINT, and exit when process `parent` is gone."""
  signal.signal(signal.SIGINT, signal.SIG_IGN)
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

  def close(self, kill=False):
    """Shuts the pool down; with `kill`, kills its workers first (running jobs are lost)."""
    if self._pool is None:
      return
    with _sigint_ignored():                     # a second Ctrl-C waits for this
      if kill:
        for process in set(multiprocessing.active_children()) - self._before:
          process.kill()
      self._pool.shutdown(wait=True, cancel_futures=True)
      self._pool = None

  def __enter__(self):
    return self

  def __exit__(self, kind, *_):
    self.close(kill=kind is not None)


def run_in_pool(pool, fn, jobs, on_error, retries):
  """(job, result) of each job as it finishes in `pool`, a job whose worker died
  started again in a rebuilt pool up to `retries` times."""
  pending = collections.deque(range(len(jobs)))
  deaths = collections.Counter()
  running = {}                                   # future -> job index
  while pending or running:
    # A worker may die between two waits: the pool is then found broken at a submit.
    broken = _fill(pool, fn, jobs, pending, running, deaths)
    done = (concurrent.futures.wait(running, return_when='FIRST_COMPLETED')[0]
            if running else ())
    for future in done:
      try:
        result = future.result()
      except concurrent.futures.process.BrokenProcessPool as e:
        broken = e
        continue
      except Exception as e:  # noqa: BLE001 - fn raised in the worker
        result = _failed(on_error, jobs[running[future]], f'{type(e).__name__}: {e}', e)
      yield jobs[running.pop(future)], result
    if broken is not None:
      yield from _after_death(pool, jobs, on_error, retries, pending, running, deaths,
                              broken)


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
  pool.close(kill=True)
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


def progress(total, quiet=False, initial=0):
  """A progress bar of `total` runs on stderr (`initial` done before); off when `quiet`."""
  return tqdm.tqdm(total=total, initial=initial, desc='runs', unit='run', file=sys.stderr,
                   disable=quiet, dynamic_ncols=True)
