"""Faults, interrupts and outputs of the command lines, with real processes and signals.

Each test reproduces one fault once seen, on tiny runs (one-disc walls, few runs), and
checks what the command does now: a killed worker's runs are retried, workers (and the
video's drawing process) die with a killed parent, Ctrl-C keeps finished runs,
unwritable outputs are refused before any run, and a second study on one folder is
refused.
"""

import vimaxson_mj  # noqa: F401

import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import results_csv
from tasks import fidelity
from tasks import wall
from vimaxson_mj.infra import executor
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.infra import outputs
from vimaxson_mj.world import physics_params
from vimaxson_mj import study

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WAIT = 60        # s: the most any test waits for a process to reach a state

STUDY = """
name = "faults"
cases = ["A", "B"]
seeds = {{start = 0, count = {count}}}
output = "{output}"
[settings]
{wall}
[grid]
floor_damping = [600.0]
"""


def _study(tmp_path, count=1, long=False, output='out'):
  """A study file of 2 * count runs (one-disc walls; complete walls, tens of seconds a
  run, when `long`); returns its path."""
  path = tmp_path / 'study.toml'
  wall = '' if long else 'wall_length = 1\nmax_steps = 1000'
  path.write_text(STUDY.format(count=count, wall=wall, output=output))
  return str(path)


def _default_sigint():
  """In the child before exec: Ctrl-C's default action, whatever the test runner set (a
  Python started with SIGINT ignored keeps ignoring it)."""
  signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(argv, **kwargs):
  """A command line started in its own session, stderr read into `.err` as it comes."""
  proc = subprocess.Popen([sys.executable, '-m'] + argv, cwd=kwargs.pop('cwd', ROOT),
                          start_new_session=True, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, preexec_fn=_default_sigint, **kwargs)
  proc.err = b''

  def read():
    """Appends stderr to proc.err until it closes."""
    for chunk in iter(lambda: proc.stderr.read1(4096), b''):
      proc.err += chunk
  proc.reader = threading.Thread(target=read, daemon=True)
  proc.reader.start()
  return proc


def _finish(proc, timeout=WAIT * 2):
  """Waits for `proc`; returns (returncode, stdout, stderr) as text."""
  out = proc.stdout.read()
  proc.wait(timeout=timeout)
  proc.reader.join(timeout=5)
  return proc.returncode, out.decode(), proc.err.decode()


def _until(condition, proc=None, what='the condition'):
  """Polls `condition` until true; fails if `proc` ends first or after WAIT s."""
  deadline = time.time() + WAIT
  while not condition():
    if proc is not None and proc.poll() is not None:
      pytest.fail(f'the process ended before {what}: {getattr(proc, "err", b"").decode()}')
    if time.time() > deadline:
      pytest.fail(f'{what} did not happen within {WAIT} s')
    time.sleep(0.05)


def _state(pid):
  """The /proc state letter of `pid` ('' when it is gone)."""
  try:
    with open(f'/proc/{pid}/stat') as f:
      return f.read().rsplit(')', 1)[1].split()[0]
  except FileNotFoundError:
    return ''


def _children(pid):
  """The Python processes whose parent is `pid` and that are alive (read from /proc): its
  workers, not a short-lived helper such as the `git` that stamps a record."""
  kids = []
  for name in os.listdir('/proc'):
    if name.isdigit():
      try:
        with open(f'/proc/{name}/stat') as f:
          fields = f.read().rsplit(')', 1)[1].split()
        with open(f'/proc/{name}/cmdline', 'rb') as f:
          program = os.path.basename(f.read().split(b'\0', 1)[0])
      except OSError:
        continue
      if int(fields[1]) == pid and fields[0] not in 'ZX' and program.startswith(b'python'):
        kids.append(int(name))
  return kids


def _kill_group(proc):
  """Kills what is left of `proc`'s session (cleanup)."""
  try:
    os.killpg(proc.pid, signal.SIGKILL)
  except ProcessLookupError:
    pass
  proc.wait(timeout=15)


# ---- a dead worker ------------------------------------------------------------------

def test_a_killed_worker_is_retried_and_every_row_is_right(tmp_path):
  path = _study(tmp_path)
  reference = study.comparable(study.run(study.load(path), workers=1)[1])
  os.rename(tmp_path / 'out', tmp_path / 'reference')
  proc = _start(['tasks.fidelity', path, '--workers', '2', '--quiet', '--no-report'])
  try:
    _until(lambda: _children(proc.pid), proc, 'a worker started')
    os.kill(_children(proc.pid)[0], signal.SIGKILL)       # mid-run: it just started one
    code, _, err = _finish(proc)
  finally:
    _kill_group(proc)
  assert code == 0, err
  assert 'a worker process died' in err            # the kill hit a run in flight
  rows = study.Table(str(tmp_path / 'out')).rows
  assert not any(r['error'] for r in rows)
  assert study.comparable(rows) == reference


def test_failed_rows_are_retried_by_a_plain_rerun(tmp_path):
  path = _study(tmp_path)
  s = study.load(path)
  table, _ = study.run(s, workers=1)
  results_csv.set_cell(table.path, 0, 'error', 'worker died 3 times running it')
  rows = fidelity.main([path, '--quiet', '--no-report', '--workers', '1'])
  assert len(rows) == 2 and not any(r['error'] for r in rows)
  results_csv.set_cell(table.path, 0, 'error', 'worker died 3 times running it')
  rows = fidelity.main([path, '--quiet', '--no-report', '--workers', '1', '--keep-failed'])
  assert sum(bool(r['error']) for r in rows) == 1


def test_a_job_that_always_kills_its_worker_fails_alone():
  with executor.mapped(_square_or_die, range(5), workers=2, retries=1,
                       on_error=lambda job, message: message) as finished:
    rows = dict(finished)
  assert [rows[j] for j in (0, 1, 2, 4)] == [0, 1, 4, 16]
  assert rows[3].startswith('worker died 2 times')


def test_a_pool_found_broken_at_a_submit_is_rebuilt():
  """A worker that dies between two waits leaves the pool broken before the next
  submit (the race a killed worker can hit); the job is run again in a rebuilt pool."""
  import concurrent.futures
  with executor.Pool(1) as pool:
    dead = pool.submit(_square_or_die, 3)         # kills its worker: the pool breaks
    concurrent.futures.wait([dead])
    rows = dict(executor.run_in_pool(pool, _square_or_die, [1, 2], None, executor.RETRIES))
  assert rows == {1: 1, 2: 4}


def _square_or_die(x):
  """x squared; job 3 kills its own worker."""
  if x == 3:
    os.kill(os.getpid(), signal.SIGKILL)
  time.sleep(0.2)
  return x * x


# ---- a killed parent ----------------------------------------------------------------

@pytest.mark.parametrize('argv', [
    ['tasks.wall', '--case', 'C', '--runs', '2', '--workers', '2', '--quiet'],
    ['tasks.fidelity', '{study}', '--workers', '2', '--quiet', '--no-report'],
])
def test_workers_die_with_a_parent_killed_by_sigkill(tmp_path, argv):
  argv = [a.format(study=_study(tmp_path, long=True)) for a in argv]
  proc = _start(argv)
  try:
    _until(lambda: len(_children(proc.pid)) == 2, proc, 'two workers started')
    workers = _children(proc.pid)
    os.kill(proc.pid, signal.SIGKILL)             # the parent only, not its group
    proc.wait(timeout=WAIT)
    _until(lambda: all(_state(w) in ('', 'Z', 'X') for w in workers),
           what='the workers exiting')
  finally:
    _kill_group(proc)


# ---- Ctrl-C -------------------------------------------------------------------------

def test_ctrl_c_mid_table_writes_a_valid_partial_json(tmp_path):
  path = tmp_path / 'r.json'
  proc = _start(['tasks.wall', '--case', 'A', '--runs', '6', '--wall-length', '1',
                 '--workers', '1', '--json', str(path)])
  try:
    _until(lambda: b' 1/6' in proc.err, proc, 'the first run finishing')
    os.kill(proc.pid, signal.SIGINT)
    code, out, err = _finish(proc)
  finally:
    _kill_group(proc)
  assert code == 130, err
  assert 'Traceback' not in err
  assert err.strip().splitlines()[-1].startswith('interrupted: ')
  doc = json.loads(path.read_text())
  done = doc['incomplete']
  assert 1 <= done['runs_finished'] < 6 and done['runs_planned'] == 6
  assert len(doc['cases']['A']['runs_detail']) == done['runs_finished']
  assert done['runs_finished'] + len(done['missing']) == 6


def test_ctrl_c_while_rendering_keeps_the_old_video(tmp_path):
  video = tmp_path / 'v.mp4'
  video.write_bytes(b'an earlier video')
  proc = _start(['tasks.wall', '--case', 'A', '--render', str(video), '--quiet',
                 '--frame-every', '50'])
  try:
    _until(lambda: any(n.endswith('.partial.mp4') for n in os.listdir(tmp_path)), proc,
           'the video starting')
    os.kill(proc.pid, signal.SIGINT)
    code, _, err = _finish(proc)
  finally:
    _kill_group(proc)
  assert code == 130 and 'Traceback' not in err, err
  assert 'no video written' in err
  assert video.read_bytes() == b'an earlier video'
  assert os.listdir(tmp_path) == ['v.mp4']          # no partial file left


def test_the_video_is_dropped_when_its_run_is_killed(tmp_path):
  video = tmp_path / 'v.mp4'
  proc = _start(['tasks.wall', '--case', 'A', '--render', str(video), '--quiet',
                 '--frame-every', '50'])
  try:
    _until(lambda: any(n.endswith('.partial.mp4') for n in os.listdir(tmp_path)), proc,
           'the video starting')
    drawing = _children(proc.pid)                 # the video's drawing process
    assert len(drawing) == 1
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=WAIT)
    _until(lambda: _state(drawing[0]) in ('', 'Z', 'X'), what='the drawing process exiting')
    _until(lambda: not os.listdir(tmp_path), what='the partial video removed')
  finally:
    _kill_group(proc)


# ---- outputs refused before any run -------------------------------------------------

def _refused(capsys, parse, argv):
  """The last stderr line of `parse(argv)`, which must exit with status 2 (parsing runs
  nothing: it is the whole of what a command does before its first run)."""
  with pytest.raises(SystemExit) as e:
    parse(argv)
  assert e.value.code == 2
  return capsys.readouterr().err.strip().splitlines()[-1]


def test_unwritable_outputs_are_refused_before_any_run(tmp_path, capsys):
  # As root, chmod 0500 does not stop a write, and os.access says yes for /proc: /proc
  # refuses new files for everyone, and a file cannot hold one.
  (tmp_path / 'file').write_text('x')
  for flag, path in [('--json', '/proc/r.json'), ('--json', str(tmp_path / 'file/r.json')),
                     ('--render', '/proc/v.mp4'), ('--out', '/proc/results')]:
    message = _refused(capsys, wall.parse_args, [flag, path])
    assert 'error:' in message and path in message, message
  message = _refused(capsys, fidelity.parse_args, [_study(tmp_path, output='/proc/study')])
  assert "cannot create output folder '/proc/study'" in message


def test_two_outputs_naming_one_file_are_refused(tmp_path, capsys):
  message = _refused(capsys, wall.parse_args, ['--render', str(tmp_path / 'a.mp4'),
                                               '--json', str(tmp_path / 'a.mp4')])
  assert '--render and --json name the same file' in message
  message = _refused(capsys, wall.parse_args, ['--out', str(tmp_path), '--json',
                                               str(tmp_path / 'table.md')])
  assert '--json and --out table.md name the same file' in message


def test_outputs_are_atomic(tmp_path):
  target = tmp_path / 'r.json'
  target.write_text('old')
  with pytest.raises(RuntimeError):
    with outputs.atomic(str(target)) as f:
      f.write('half')
      raise RuntimeError('stopped')
  assert target.read_text() == 'old' and os.listdir(tmp_path) == ['r.json']
  outputs.write_text(str(target), 'new')
  assert target.read_text() == 'new' and oct(target.stat().st_mode & 0o777) != '0o600'


def test_json_to_standard_output(tmp_path):
  done = subprocess.run([sys.executable, '-m', 'tasks.wall', '--case', 'A', '--wall-length',
                         '1', '--max-steps', '300', '--quiet', '--json', '-'], cwd=ROOT,
                        capture_output=True, text=True, timeout=WAIT)
  assert done.returncode == 0, done.stderr
  assert json.loads(done.stdout)['seeds'] == [0]
  assert 'mean time to build' in done.stderr       # the table goes to stderr instead


# ---- the study folder's lock --------------------------------------------------------

def test_a_second_study_on_one_folder_is_refused_and_a_stale_lock_taken_over(tmp_path):
  path = _study(tmp_path, long=True)
  lock = tmp_path / 'out' / study.LOCK_FILE
  cmd = ['tasks.fidelity', path, '--workers', '1', '--quiet', '--no-report']
  first = _start(cmd)
  try:
    _until(lock.exists, first, 'the lock taken')
    code, out, err = _finish(_start(cmd))
    assert code == 1 and f'in use by process {first.pid}' in err, err
  finally:
    _kill_group(first)                 # SIGKILL: the lock file stays, stale
  assert lock.read_text().strip() == str(first.pid)
  with study.locked(str(tmp_path / 'out')):                 # taken over
    assert lock.read_text().strip() == str(os.getpid())
  assert not lock.exists()


# ---- a scheduler with no workers ----------------------------------------------------

def test_a_scheduler_without_workers_is_reported_after_the_timeout(tmp_path,
                                                                   idle_scheduler):
  done = subprocess.run(
      [sys.executable, '-m', 'tasks.fidelity', _study(tmp_path), '--quiet', '--scheduler',
       idle_scheduler, '--scheduler-timeout', '3'], cwd=ROOT, capture_output=True,
      text=True, timeout=WAIT * 2)
  assert done.returncode == 1
  message = done.stderr.strip().splitlines()[-1]
  assert 'has no workers after 3 s' in message, message
  assert '0 of 2 runs done' in message


# ---- limits checked when the flags are parsed ---------------------------------------

@pytest.mark.parametrize('argv,message', [
    (['--wall-length', '1000'], 'at most 34 fit'),
    (['--wall-length', '8'], 'wall_length 8 brings 36 red discs'),
    (['--scheduler-timeout', '0'], 'must be > 0 and finite'),
])
def test_limits_at_parsing(capsys, argv, message):
  with pytest.raises(SystemExit) as e:
    wall.parse_args(argv)
  assert e.value.code == 2 and message in capsys.readouterr().err


@pytest.mark.parametrize('make,message', [
    (lambda: physics_params.PhysicsParams(floor_damping=float('inf')), 'floor_damping must'),
    (lambda: physics_params.PhysicsParams(disc_mass=float('inf')), 'disc_mass must'),
    (lambda: physics_params.PhysicsParams(sensor_noise=float('inf')), 'sensor_noise must'),
    (lambda: experiment.Settings(n_unused_goals=-1), 'n_unused_goals must be >= 0'),
    (lambda: experiment.Settings(wall_length=50, n_red=30),
     'a wall of 50 discs needs as many material discs'),
])
def test_bad_parameters_are_refused(make, message):
  with pytest.raises(ValueError, match=message):
    make()


def test_layout_positions_are_checked():
  from vimaxson_mj.world import layout
  with pytest.raises(ValueError, match='is not finite'):
    layout.wall_layout(brown=(float('nan'), 0.0))
  with pytest.raises(ValueError, match=r'a brown marker at \(2.5, 0\) is not inside'):
    layout.wall_layout(brown=(2.5, 0.0))
