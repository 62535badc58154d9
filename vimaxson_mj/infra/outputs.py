"""Output files: checked up front by writing there, written whole or not at all.

`check` proves a path writable before any compute is spent by creating and removing a
file in its folder (``os.access`` says yes to root on a read-only or virtual file
system); `distinct` refuses two outputs that name one file; `atomic` and `atomic_path`
write to a temporary file in the same folder and rename it over the target only when
the writing finished, so an interrupted or failed write leaves the old file (or none),
never a truncated one. The path ``-`` (`STDOUT`) means standard output where allowed.
"""

import contextlib
import os
import sys
import tempfile

#: The output path that means standard output (``--json -``).
STDOUT = '-'


def _umask():
  """The process's umask (read by setting and restoring it)."""
  mask = os.umask(0o22)
  os.umask(mask)
  return mask


def check(path, what='output'):
  """The absolute `path`, or ValueError unless a file can be created there now."""
  path = os.path.abspath(path)
  folder = os.path.dirname(path)
  if os.path.isdir(path):
    raise ValueError(f'{what} path {path} is a directory')
  if not os.path.isdir(folder):
    reason = 'is a file, not a folder' if os.path.exists(folder) else 'does not exist'
    raise ValueError(f'cannot write {what} {path}: folder {folder} {reason}')
  try:
    fd, probe = tempfile.mkstemp(dir=folder, prefix='.probe-')
  except OSError as e:
    reason = 'is not writable' if isinstance(e, PermissionError) else 'refuses new files'
    raise ValueError(f'cannot write {what} {path}: folder {folder} {reason} '
                     f'({e.strerror})') from None
  os.close(fd)
  os.remove(probe)
  return path


def check_folder(folder, what='output folder'):
  """Creates `folder` if needed; ValueError unless a file can be created in it now."""
  if os.path.exists(folder) and not os.path.isdir(folder):
    raise ValueError(f'{what} {folder!r} exists and is not a directory')
  try:
    os.makedirs(folder, exist_ok=True)
  except OSError as e:
    raise ValueError(f'cannot create {what} {folder!r}: {e.strerror}') from None
  check(os.path.join(folder, 'probe'), what)
  return folder


def distinct(named):
  """ValueError if two of `named` ({flag: path or None}) are the same file."""
  seen = {}
  for flag, path in named.items():
    if path is None or path == STDOUT:
      continue
    real = os.path.realpath(path)
    if real in seen:
      raise ValueError(f'{seen[real]} and {flag} name the same file {real}: give each '
                       'output its own path')
    seen[real] = flag


def check_video_and_json(render, json_path, more=None):
  """ValueError unless the video `render` (an .mp4) and `json_path` (or `STDOUT`) can be
  written now, and they and `more` ({flag: path}) are distinct files; None skips one."""
  if render and not render.lower().endswith('.mp4'):
    raise ValueError(f'--render must end in .mp4, got {render!r}')
  if render:
    check(render, '--render')
  if json_path and json_path != STDOUT:
    check(json_path, '--json')
  distinct({'--render': render, '--json': json_path, **(more or {})})


class Partial:
  """A temporary file beside `path` (same suffix) that becomes `path` on `commit`."""

  def __init__(self, path):
    self.target = os.path.abspath(path)
    folder, name = os.path.split(self.target)
    fd, self.path = tempfile.mkstemp(dir=folder, prefix=f'.{name}.',
                                     suffix=f'.partial{os.path.splitext(name)[1]}')
    os.close(fd)
    os.chmod(self.path, 0o666 & ~_umask())   # as open() would make it, not mkstemp's 0600

  def commit(self):
    """Renames the temporary file to the target."""
    os.replace(self.path, self.target)

  def discard(self):
    """Removes the temporary file."""
    with contextlib.suppress(FileNotFoundError):
      os.remove(self.path)


@contextlib.contextmanager
def atomic_path(path):
  """Yields a temporary path beside `path` (same suffix); renamed to `path` on success,
  removed on failure."""
  partial = Partial(path)
  try:
    yield partial.path
  except BaseException:
    partial.discard()
    raise
  partial.commit()


@contextlib.contextmanager
def atomic(path, mode='w', newline=None):
  """Yields a file that becomes `path` when the block ends without an error (`STDOUT`:
  standard output)."""
  if path == STDOUT:
    yield sys.stdout
    sys.stdout.flush()
    return
  with atomic_path(path) as tmp:
    with open(tmp, mode, newline=newline) as f:
      yield f
      f.flush()
      os.fsync(f.fileno())


def write_text(path, text):
  """Writes `text` to `path` atomically."""
  with atomic(path) as f:
    f.write(text)
