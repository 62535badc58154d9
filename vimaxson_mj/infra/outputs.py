"""Output files: checked up front by writing there, written whole or not at all.

`resolve` says which file writing a path replaces: a symlink's target, and only a regular
file (a device, a FIFO or a directory is refused, never replaced). `check` proves a path
writable before any compute is spent by creating and removing a file in its folder
(``os.access`` says yes to root on a read-only or virtual file system); `distinct`
refuses two outputs that name one file; `claim` refuses a second process writing the
same file. `atomic` and `atomic_path` write to a temporary file in the same folder and
rename it over the target only when the writing finished (and, for `Partial.commit`, a
check of the finished file passed), so an interrupted or failed write, a full disk
say, leaves the old file (or none), never a truncated one, and fails with one
`OutputError` line. The path ``-`` (`STDOUT`) means standard output where allowed.
"""

import contextlib
import errno
import hashlib
import os
import socket
import stat
import struct
import sys
import tempfile

from vimaxson_mj.infra import interrupts

#: The output path that means standard output (``--json -``).
STDOUT = '-'


def _umask():
  """The process's umask (read by setting and restoring it)."""
  mask = os.umask(0o22)
  os.umask(mask)
  return mask


class OutputError(ValueError):
  """An output that cannot be written (checked up front, or failing as it is written)."""


def _kind(mode):
  """What a file of `mode` (os.stat's) is, in words."""
  for test, name in ((stat.S_ISDIR, 'a directory'), (stat.S_ISFIFO, 'a FIFO (named pipe)'),
                     (stat.S_ISCHR, 'a character device'), (stat.S_ISBLK, 'a block device'),
                     (stat.S_ISSOCK, 'a socket')):
    if test(mode):
      return name
  return 'not a regular file'


def resolve(path, what='output'):
  """The file that writing `path` replaces: the target of a symlink (followed all the
  way), as an absolute path; OutputError unless nothing or a regular file stands there.

  A rename over `path` itself would replace a device, a FIFO or a symlink with a regular
  file (and leave a symlink's target unwritten), so the rename goes to what it names.
  """
  if isinstance(path, os.PathLike):
    path = os.fspath(path)
  if not isinstance(path, str) or not path:
    raise OutputError(f'{what} path must be a file name, got {path!r}')
  full = os.path.abspath(path)
  real = os.path.realpath(full)
  try:
    mode = os.stat(real).st_mode
  except FileNotFoundError:
    return real
  except OSError as e:
    raise OutputError(f'cannot write {what} {full}: {e.strerror}') from None
  if not stat.S_ISREG(mode):
    named = full if real == full else f'{full} (-> {real})'
    raise OutputError(f'{what} path {named} is {_kind(mode)}: only a regular file, or '
                      'a new one, can be written there')
  return real


def check(path, what='output'):
  """The file `path` names (`resolve`), or OutputError unless a file can be created
  there now."""
  path = resolve(path, what)
  folder = os.path.dirname(path)
  if not os.path.isdir(folder):
    reason = 'is a file, not a folder' if os.path.exists(folder) else 'does not exist'
    raise OutputError(f'cannot write {what} {path}: folder {folder} {reason}')
  try:
    fd, probe = tempfile.mkstemp(dir=folder, prefix='.probe-')
  except OSError as e:
    reason = 'is not writable' if isinstance(e, PermissionError) else 'refuses new files'
    raise OutputError(f'cannot write {what} {path}: folder {folder} {reason} '
                      f'({e.strerror})') from None
  os.close(fd)
  os.remove(probe)
  return path


def check_folder(folder, what='output folder'):
  """The absolute `folder`, or OutputError unless it is (or can be made) a folder that
  takes new files; nothing is created (a command refused later leaves no folder tree)."""
  full = os.path.abspath(folder)
  if os.path.exists(full) and not os.path.isdir(full):
    raise OutputError(f'{what} {folder!r} exists and is not a directory')
  existing = full
  while not os.path.exists(existing):
    existing = os.path.dirname(existing)
  if not os.path.isdir(existing):
    raise OutputError(f'cannot create {what} {folder!r}: {existing} is not a directory')
  try:
    check(os.path.join(existing, 'probe'), what)
  except OutputError as e:
    if existing == full:
      raise
    raise OutputError(f'cannot create {what} {folder!r}: {e}') from None
  return full


def make_folder(folder, what='output folder'):
  """Creates `folder` (checked by `check_folder`) when the command writes into it."""
  try:
    os.makedirs(folder, exist_ok=True)
  except OSError as e:
    raise OutputError(f'cannot create {what} {folder!r}: {e.strerror}') from None
  return folder


# ---- one writer per output file -----------------------------------------------------

_claims = {}   # real path -> the listening socket that holds it


def _claim_name(real):
  """The abstract Unix socket name that holds the output file `real` (Linux: a name in
  no file system, freed by the kernel when its process ends however it ends)."""
  return b'\0vimaxson-mj-output-' + hashlib.sha1(real.encode()).hexdigest().encode()


def _holder(name):
  """The pid of the process listening on abstract socket `name`, or None."""
  with contextlib.suppress(OSError), socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
    s.connect(name)
    creds = s.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize('3i'))
    return struct.unpack('3i', creds)[0]
  return None


def claim(path, what='output'):
  """Holds the output file `path` for this process until `release`: OutputError when
  another process holds it (two commands writing one file: the last would silently
  win). Where abstract Unix sockets are missing (not Linux) nothing is held.

  The claim is a listening socket bound to a name made from the file's real path: the
  kernel frees it when the process ends however it ends (kill -9 included), and it
  leaves nothing in the output's folder.
  """
  real = resolve(path, what)
  if real in _claims or not sys.platform.startswith('linux'):
    return real
  name = _claim_name(real)
  sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
  try:
    sock.bind(name)
  except OSError as e:
    sock.close()
    if e.errno != errno.EADDRINUSE:
      return real                   # no abstract sockets here: nothing to hold
    holder = _holder(name)
    who = f'process {holder}' if holder else 'another process'
    raise OutputError(f'{what} {real} is being written by {who}: wait for it to finish, '
                      'or give another path') from None
  sock.listen(1)
  _claims[real] = sock
  return real


def release():
  """Lets go of every output file this process claimed."""
  while _claims:
    _claims.popitem()[1].close()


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
  """OutputError unless the video `render` (an .mp4) and `json_path` (or `STDOUT`) can
  be written now, and they and `more` ({flag: path}) are distinct files; None skips one.
  Both are claimed (`claim`) for this process."""
  for flag, path in (('--render', render), ('--json', json_path)):
    if path is not None and not path:
      raise OutputError(f'{flag} needs a file name, got an empty one')
  if render and not render.lower().endswith('.mp4'):
    raise OutputError(f'--render must end in .mp4, got {render!r}')
  if render:
    check(render, '--render')
  if json_path and json_path != STDOUT:
    check(json_path, '--json')
  distinct({'--render': render, '--json': json_path, **(more or {})})
  for flag, path in (('--render', render), ('--json', json_path)):
    if path and path != STDOUT:
      claim(path, flag)


def _failed(what, path, error):
  """The OutputError of a write to `path` that failed with OSError `error`."""
  kept = 'the earlier file is left as it was' if os.path.exists(path) else 'nothing written'
  return OutputError(f'cannot write {what} {path}: {error.strerror or error} ({kept})')


class Partial:
  """A temporary file beside `path` (same suffix) that becomes `path` on `commit`.

  `path` is resolved first (`resolve`: a symlink's target, a regular file or nothing);
  the temporary file is made and named with a stopping signal held back, so a Ctrl-C
  cannot leave it behind unnamed.
  """

  def __init__(self, path, what='output'):
    self.target, self.what = resolve(path, what), what
    folder, name = os.path.split(self.target)
    self.path = None
    try:
      with interrupts.deferred():
        try:
          fd, self.path = tempfile.mkstemp(dir=folder, prefix=f'.{name}.',
                                           suffix=f'.partial{os.path.splitext(name)[1]}')
        except OSError as e:
          raise _failed(what, self.target, e) from None
        os.close(fd)
        os.chmod(self.path, 0o666 & ~_umask())  # as open() would make it, not mkstemp's
    except KeyboardInterrupt:                     # held back until the file was named
      self.discard()
      raise

  def commit(self, verify=None):
    """Renames the temporary file to the target, after `verify(path)` (which raises
    ValueError for a file that must not replace the target) accepted it; on any failure
    the temporary file is removed and the target left as it was."""
    try:
      if verify is not None:
        try:
          verify(self.path)
        except ValueError as e:
          kept = ('the earlier file is left as it was' if os.path.exists(self.target)
                  else 'nothing written')
          raise OutputError(f'{self.what} {self.target} not written: {e} ({kept})') from None
      with interrupts.deferred():
        os.replace(self.path, self.target)
    except BaseException:
      self.discard()
      raise

  def discard(self):
    """Removes the temporary file."""
    if self.path is not None:
      with contextlib.suppress(FileNotFoundError):
        os.remove(self.path)


_written = []   # the paths written through atomic_path since forget_written()


def written():
  """The paths written (atomically) since the command began, in order, each once."""
  return list(dict.fromkeys(_written))


def relative(paths, record, drop=None):
  """`paths` relative to the folder of the file `record` (without `drop`), as a record
  lists the files made beside it."""
  folder = os.path.dirname(os.path.abspath(record))
  gone = os.path.realpath(drop) if drop else None
  return [os.path.relpath(p, folder) for p in paths if os.path.realpath(p) != gone]


def forget_written():
  """Starts a new list of written paths (`written`)."""
  _written.clear()


@contextlib.contextmanager
def atomic_path(path, what='output'):
  """Yields a temporary path beside `path` (same suffix); renamed to `path` on success,
  removed on failure (an OSError, a full disk say, becomes an OutputError)."""
  partial = Partial(path, what)
  try:
    yield partial.path
  except OSError as e:
    partial.discard()
    raise _failed(what, partial.target, e) from None
  except BaseException:
    partial.discard()
    raise
  try:
    partial.commit()
  except OSError as e:
    raise _failed(what, partial.target, e) from None
  _written.append(partial.target)


@contextlib.contextmanager
def atomic(path, mode='w', newline=None, what='output'):
  """Yields a file that becomes `path` when the block ends without an error (`STDOUT`:
  standard output)."""
  if path == STDOUT:
    yield sys.stdout
    sys.stdout.flush()
    return
  with atomic_path(path, what) as tmp:
    with open(tmp, mode, newline=newline) as f:
      yield f
      f.flush()
      os.fsync(f.fileno())


def write_text(path, text, what='output'):
  """Writes `text` to `path` atomically."""
  with atomic(path, what=what) as f:
    f.write(text)
