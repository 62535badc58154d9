"""A study folder's lock: one process at a time runs a study into a folder.

The lock is ``OUTPUT/.lock``, holding the pid of the process that runs the study, under
an advisory ``flock``: the kernel drops it when that process ends however it ends, so a
lock file left by a dead process (kill -9) is simply taken over. A second process is
refused with `Locked`, naming the holder's pid.
"""

import contextlib
import fcntl
import os

LOCK_FILE = '.lock'


class Locked(ValueError):
  """The study folder is in use by another process."""


def _holder(fd):
  """The pid written in the open lock file `fd`, or None."""
  os.lseek(fd, 0, os.SEEK_SET)
  text = os.read(fd, 64).decode(errors='replace').strip()
  return int(text) if text.isdigit() else None


def _take(path):
  """The fd of `path`, locked by this process; Locked when another process holds it."""
  while True:
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
      fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
      holder = _holder(fd)
      os.close(fd)
      who = f'process {holder}' if holder else 'another process'
      raise Locked(f'the study folder {os.path.dirname(path)} is in use by {who} (lock '
                   f'file {path}): wait for it to finish, or stop it') from None
    try:
      same = os.stat(path).st_ino == os.fstat(fd).st_ino
    except FileNotFoundError:
      same = False
    if same:                      # not a file its last holder removed meanwhile
      return fd
    os.close(fd)


@contextlib.contextmanager
def locked(folder):
  """Holds `folder`'s lock within the block (Locked if another process holds it)."""
  path = os.path.join(folder, LOCK_FILE)
  fd = _take(path)
  try:
    os.ftruncate(fd, 0)
    os.pwrite(fd, f'{os.getpid()}\n'.encode(), 0)
    yield path
  finally:
    with contextlib.suppress(FileNotFoundError):
      os.remove(path)
    os.close(fd)
