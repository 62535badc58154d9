"""Shared fixtures: the seeds of the statistical tests, world scenes, and a real Dask
cluster on loopback."""

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

import os
import signal
import socket
import subprocess
import sys
import time

import pytest

from world_scenes import Stage


#: Where the statistical tests' seeds start: `VIMAXSON_TEST_SEED_BASE=1000 pytest` runs
#: every claim on a second, disjoint set of seeds (0 unless set).
SEED_BASE_VARIABLE = 'VIMAXSON_TEST_SEED_BASE'


def _seed_base():
  """The seed base from the environment, refused in one line unless an int >= 0."""
  text = os.environ.get(SEED_BASE_VARIABLE, '0')
  try:
    base = int(text)
  except ValueError:
    base = -1
  if base < 0:
    raise pytest.UsageError(f'{SEED_BASE_VARIABLE}={text!r}: must be an integer >= 0')
  return base


class Seeds:
  """The seeds of the statistical tests: `seeds(n)` is [base, ..., base + n - 1].

  Every test that asserts a property over seeds takes them from here, so that one
  variable moves the whole suite onto another seed set. Tests of plumbing (a file is
  written, an error is refused) keep their one seed: they assert nothing about learning.
  """

  def __init__(self, base):
    self.base = base

  def __call__(self, n):
    """The first `n` seeds of the set."""
    return list(range(self.base, self.base + n))

  def fails_from(self, request, base, reason):
    """Marks the running test a strict xfail when the set starts at `base`: a claim
    measured not to hold on that set (`reason` says what was measured), kept as it is."""
    if self.base == base:
      request.applymarker(pytest.mark.xfail(reason=reason, strict=True))


def pytest_configure(config):
  _seed_base()                       # a bad value stops the session before any test


def pytest_report_header(config):
  return f'statistical tests on seeds from {_seed_base()} ({SEED_BASE_VARIABLE})'


@pytest.fixture(scope='session')
def seeds():
  """The session's `Seeds`."""
  return Seeds(_seed_base())


@pytest.fixture
def make_scene():
  """Builds a `world_scenes.Stage` from a layout."""
  return Stage


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.dirname(sys.executable)


def _free_port():
  """A TCP port free on loopback now."""
  with socket.socket() as s:
    s.bind(('127.0.0.1', 0))
    return s.getsockname()[1]


def _listening(port):
  """Whether something accepts connections on loopback `port`."""
  with socket.socket() as s:
    return s.connect_ex(('127.0.0.1', port)) == 0


def _wait_for_workers(address, count, seconds=60):
  """Blocks until the scheduler at `address` has `count` workers."""
  from dask import distributed
  deadline = time.time() + seconds
  while True:
    try:
      with distributed.Client(address, timeout=5) as client:
        client.wait_for_workers(count, timeout=max(1, deadline - time.time()))
      return
    except (OSError, TimeoutError):
      if time.time() > deadline:
        raise
      time.sleep(0.5)


def _stop(procs):
  """Kills each of `procs` with its process group (a worker's nannies and processes)."""
  for proc in procs:
    try:
      os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
      pass
    proc.wait(timeout=15)


@pytest.fixture
def idle_scheduler(tmp_path):
  """The address of a real `dask scheduler` with no worker."""
  pytest.importorskip('dask.distributed')
  port = _free_port()
  proc = subprocess.Popen(
      [os.path.join(BIN, 'dask'), 'scheduler', '--host', '127.0.0.1', '--port', str(port),
       '--no-dashboard'], cwd=str(tmp_path), start_new_session=True,
      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
  try:
    deadline = time.time() + 60
    while not _listening(port):
      assert proc.poll() is None and time.time() < deadline, 'the scheduler did not start'
      time.sleep(0.1)
    yield f'tcp://127.0.0.1:{port}'
  finally:
    _stop([proc])


def _start_cluster(tmp_path):
  """A real `dask scheduler` and one `dask worker` of 2 processes on loopback, logging to
  `tmp_path`: (address, processes, log file), once the workers have joined."""
  port = _free_port()
  address = f'tcp://127.0.0.1:{port}'
  logs = open(tmp_path / 'dask.log', 'w')
  procs = [subprocess.Popen(
      [os.path.join(BIN, 'dask'), 'scheduler', '--host', '127.0.0.1', '--port', str(port),
       '--no-dashboard'], stdout=logs, stderr=logs, cwd=str(tmp_path),
      start_new_session=True)]
  try:
    procs.append(subprocess.Popen(
        [os.path.join(BIN, 'dask'), 'worker', address, '--nworkers', '2', '--nthreads',
         '1', '--no-dashboard'], stdout=logs, stderr=logs, cwd=ROOT,
        start_new_session=True))
    _wait_for_workers(address, 2)
  except BaseException:
    _stop(procs)
    logs.close()
    raise
  return address, procs, logs


class _Cluster:
  """The session's cluster, started on first use and stopped after the last test of this
  process that uses it (an idle cluster still takes CPU from the tests that follow)."""

  def __init__(self, tmp_path_factory, users):
    """`users`: how many collected tests of this process use the cluster."""
    self.tmp_path_factory, self.users, self.started = tmp_path_factory, users, None

  def address(self):
    """The cluster's address, starting it if it is not running."""
    if self.started is None:
      self.started = _start_cluster(self.tmp_path_factory.mktemp('dask'))
    return self.started[0]

  def done_with(self):
    """Counts one user finished; stops the cluster once every user has."""
    self.users -= 1
    if self.users <= 0:
      self.stop()

  def stop(self):
    """Kills the cluster's processes, if it is running."""
    if self.started is not None:
      _, procs, logs = self.started
      self.started = None
      _stop(procs)
      logs.close()


@pytest.fixture(scope='session')
def _cluster(request, tmp_path_factory):
  """The session's `_Cluster`, stopped at the end of the session at the latest."""
  pytest.importorskip('dask.distributed')
  users = sum('dask_cluster' in item.fixturenames for item in request.session.items)
  cluster = _Cluster(tmp_path_factory, users)
  yield cluster
  cluster.stop()


@pytest.fixture
def dask_cluster(_cluster):
  """The address of a real `dask scheduler` with one `dask worker` of 2 processes (one
  cluster for the tests that use it: starting and stopping one takes about 10 s)."""
  try:
    yield _cluster.address()
  finally:
    _cluster.done_with()
