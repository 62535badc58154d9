"""Independent jobs run in this process, in local worker processes or on a Dask cluster.

`mapped` starts ``fn(job)`` for every job and gives the results as they finish;
`progress` is the command lines' progress bar (tqdm, on stderr). Used by
``python -m tasks.wall`` (runs of cases and seeds) and by `study.run` (study rows).
"""

import concurrent.futures
import contextlib
import sys

import tqdm


@contextlib.contextmanager
def mapped(fn, jobs, workers=1, scheduler=None, on_error=None, key=None):
  """Starts fn(job) for each job; yields an iterator of (job, result) as they finish.

  With no `scheduler` and `workers` <= 1 the jobs run here, in order, as the iterator is
  read; otherwise they start at once, in `workers` local processes or on the Dask
  scheduler at address `scheduler` (task names `key(job)`). A job whose worker fails
  gives ``on_error(job, message)`` as its result, or raises when `on_error` is None.
  No jobs start nothing (no pool, no connection). Leaving the context cancels the jobs
  not yet done.
  """
  jobs = list(jobs)
  if not jobs:
    yield iter(())
  elif scheduler:
    with _dask(fn, jobs, scheduler, on_error, key) as finished:
      yield finished
  elif workers > 1:
    with _local(fn, jobs, workers, on_error) as finished:
      yield finished
  else:
    yield ((job, fn(job)) for job in jobs)


@contextlib.contextmanager
def _local(fn, jobs, workers, on_error):
  """The finished (job, result) pairs of a pool of `workers` local processes."""
  pool = concurrent.futures.ProcessPoolExecutor(workers)
  try:
    futures = {pool.submit(fn, job): job for job in jobs}
    yield _results(concurrent.futures.as_completed(futures), futures, on_error,
                   'worker died')
  finally:
    pool.shutdown(cancel_futures=True)


@contextlib.contextmanager
def _dask(fn, jobs, address, on_error, key):
  """The finished (job, result) pairs of the Dask cluster at `address`."""
  from dask import distributed
  with distributed.Client(address, timeout=30) as client:
    futures = {client.submit(fn, job, key=key(job) if key else None, pure=False): job
               for job in jobs}
    try:
      yield _results(distributed.as_completed(list(futures)), futures, on_error, 'dask')
    finally:
      client.cancel(list(futures))


def _results(done, futures, on_error, where):
  """(job, result) of each future in `done`; a failure through `on_error` if given."""
  for future in done:
    job = futures[future]
    try:
      result = future.result()
    except Exception as e:  # noqa: BLE001 - a worker died (segfault, OOM) or was lost
      if on_error is None:
        raise
      result = on_error(job, f'{where}: {type(e).__name__}: {e}')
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


def progress(total, quiet=False, initial=0):
  """A progress bar of `total` runs on stderr (`initial` done before); off when `quiet`."""
  return tqdm.tqdm(total=total, initial=initial, desc='runs', unit='run', file=sys.stderr,
                   disable=quiet, dynamic_ncols=True)
