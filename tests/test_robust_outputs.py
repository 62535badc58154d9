"""Outputs that respect what they replace: devices, FIFOs, symlinks, a full disk, a video
cut short, two writers of one file, a refused command's folders (issue 31, items 1, 2, 11).

The full-disk cases use a real 1 MB tmpfs (mounted here as root; skipped, saying why,
where mounting is not allowed).
"""

import json
import os
import shutil
import stat
import subprocess
import sys
import time

import numpy as np
import pytest

from tasks import wall
from vimaxson_mj.infra import outputs
from vimaxson_mj.environments import render
from vimaxson_mj.study import table as table_lib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: A short wall run on the small arena (a second or two).
SHORT = ['--arena', 'small', '--wall-length', '1', '--case', 'A', '--quiet']


def _refused(capsys, argv):
  """The one-line error of wall.parse_args(argv), which must exit with status 2."""
  with pytest.raises(SystemExit) as e:
    wall.parse_args(argv)
  assert e.value.code == 2
  err = capsys.readouterr().err
  assert 'Traceback' not in err
  return err.strip().splitlines()[-1]


@pytest.fixture
def full_disk(tmp_path):
  """A mounted 1 MB tmpfs (yields its path); skipped where it cannot be mounted."""
  mount = tmp_path / 'disk'
  mount.mkdir()
  if os.geteuid() != 0 or shutil.which('mount') is None:
    pytest.skip('mounting a small tmpfs needs root and mount(8); not available here')
  done = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=1m', 'tmpfs', str(mount)],
                        capture_output=True, text=True)
  if done.returncode != 0:
    pytest.skip(f'cannot mount a tmpfs here ({done.stderr.strip()})')
  try:
    yield mount
  finally:
    subprocess.run(['umount', '-l', str(mount)], check=False)


def _fill(folder, leave=0):
  """Fills the file system of `folder` up to `leave` bytes free (a file 'filler')."""
  with open(folder / 'filler', 'wb') as f:
    try:
      while True:
        free = os.statvfs(folder).f_bavail * os.statvfs(folder).f_frsize
        if free <= leave:
          break
        f.write(b'\0' * min(65536, free - leave))
        f.flush()
    except OSError:
      pass


# ---- item 1: what stands at the output path ------------------------------------------

def test_a_fifo_or_device_is_refused_never_replaced(tmp_path, capsys):
  fifo = tmp_path / 'pipe.json'
  os.mkfifo(fifo)
  message = _refused(capsys, ['--json', str(fifo)])
  assert 'FIFO' in message and str(fifo) in message
  message = _refused(capsys, ['--render', str(tmp_path / 'pipe.json.mp4'), '--json',
                              str(fifo)])
  assert 'FIFO' in message
  with pytest.raises(ValueError, match='FIFO'):                 # an OutputError
    outputs.write_text(str(fifo), 'x')
  assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
  try:
    os.mknod(tmp_path / 'null.json', stat.S_IFCHR | 0o666, os.makedev(1, 3))
  except PermissionError:
    return                                  # not root: the FIFO said it already
  message = _refused(capsys, ['--json', str(tmp_path / 'null.json')])
  assert 'character device' in message
  assert stat.S_ISCHR(os.lstat(tmp_path / 'null.json').st_mode)


def test_a_symlink_is_written_through_to_its_target(tmp_path):
  target = tmp_path / 'target.json'
  target.write_text('old')
  link = tmp_path / 'sl.json'
  link.symlink_to(target.name)
  outputs.write_text(str(link), 'new')
  assert os.path.islink(link) and target.read_text() == 'new'
  # results.csv through a symlink too: the study table shares the code.
  study = tmp_path / 'study'
  study.mkdir()
  real_csv = tmp_path / 'kept.csv'
  (study / table_lib.RESULTS_CSV).symlink_to(real_csv)
  table_lib.Table(str(study))
  assert os.path.islink(study / table_lib.RESULTS_CSV)
  assert real_csv.read_text().startswith('run_id,')
  assert sorted(os.listdir(tmp_path)) == ['kept.csv', 'sl.json', 'study', 'target.json']


# ---- item 11: an empty --json, a refused command's folders, two writers ---------------

def test_an_empty_json_path_is_refused(capsys):
  assert '--json needs a file name' in _refused(capsys, ['--json', ''])


def test_a_refused_command_creates_no_out_folder(tmp_path, capsys):
  out = tmp_path / 'a' / 'b' / 'c'
  message = _refused(capsys, ['--out', str(out), '--arena', 'small', '--wall-length',
                              '100'])
  assert 'wall_length 100' in message
  assert not (tmp_path / 'a').exists()


def test_a_second_writer_of_one_json_is_refused_and_ctrl_c_keeps_the_earlier_file(
    tmp_path, capsys):
  """Item 11: two commands writing one file at once, and Ctrl-C before any run finished
  (the earlier complete record must stay as it was)."""
  record = tmp_path / 'same.json'
  record.write_text('{"complete": true}\n')
  # A run long enough (a complete wall of the default arena, thousands of steps) that it
  # is still going when the second writer is refused and Ctrl-C comes, however loaded the
  # machine; it costs only the second or so until the Ctrl-C.
  proc = subprocess.Popen([sys.executable, '-m', 'tasks.wall', '--case', 'A', '--runs', '1',
                           '--workers', '1', '--json', str(record)], cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE)
  err = b''
  try:
    deadline = time.time() + 60
    os.set_blocking(proc.stderr.fileno(), False)
    while b'0/1' not in err:                  # the progress bar: it is running
      assert proc.poll() is None and time.time() < deadline, err.decode()
      err += proc.stderr.read() or b''
      time.sleep(0.01)
    message = _refused(capsys, ['--json', str(record)])
    assert f'is being written by process {proc.pid}' in message
    proc.send_signal(2)
    _, rest = proc.communicate(timeout=60)
  finally:
    proc.kill()
  err = (err + rest).decode()
  assert proc.returncode == 130 and 'Traceback' not in err, err
  assert 'left as it was' in err or 'left as they were' in err    # in a run, or before
  assert record.read_text() == '{"complete": true}\n'


# ---- items 2 and 11: a full disk -----------------------------------------------------

def _frames(n, size=64, seed=0):
  """`n` random RGB frames (noise does not compress: the video needs its bytes)."""
  rng = np.random.default_rng(seed)
  return [rng.integers(0, 256, (size, size, 3), dtype=np.uint8) for _ in range(n)]


def test_a_video_cut_short_by_a_full_disk_leaves_the_earlier_one(full_disk):
  old = full_disk / 'old.mp4'
  with render.VideoWriter(str(old), fps=25) as writer:
    for frame in _frames(5, seed=1):
      writer.add(frame)
  before = old.read_bytes()
  _fill(full_disk, leave=16384)
  writer = render.VideoWriter(str(old), fps=25)
  for frame in _frames(60, 128):
    writer.add(frame)
  with pytest.raises(ValueError, match='not written.*earlier file is left'):  # OutputError
    writer.close()
  assert old.read_bytes() == before
  assert sorted(os.listdir(full_disk)) == ['filler', 'old.mp4']


def test_a_full_disk_is_one_line_and_keeps_the_earlier_files(full_disk, tmp_path):
  """The command line: a video and a record on a full disk, earlier files at both paths."""
  old_video, old_json = full_disk / 'old.mp4', full_disk / 'old.json'
  with render.VideoWriter(str(old_video), fps=25) as writer:
    writer.add(_frames(1)[0])
  old_json.write_text('{"earlier": true}\n')
  videos, records = old_video.read_bytes(), old_json.read_text()
  _fill(full_disk)
  done = subprocess.run([sys.executable, '-m', 'tasks.wall', *SHORT, '--max-steps', '40',
                         '--frame-every', '4', '--render', str(old_video),
                         '--json', str(old_json)], cwd=ROOT, capture_output=True,
                        text=True, timeout=300)
  assert done.returncode == 1 and 'Traceback' not in done.stderr, done.stderr
  errors = [line for line in done.stderr.splitlines() if line.startswith('error:')]
  assert any('video' in line and 'not written' in line for line in errors), done.stderr
  assert any('--json' in line and 'No space left' in line and 'earlier file is left' in line
             for line in errors), done.stderr
  assert 'video written' not in done.stdout
  assert old_video.read_bytes() == videos and old_json.read_text() == records
  assert sorted(os.listdir(full_disk)) == ['filler', 'old.json', 'old.mp4']
  json.loads(records)
