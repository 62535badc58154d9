"""How a command line ends: stopped by a signal, failing to write, or done.

`ending` wraps a command's ``main``: within it SIGINT and SIGTERM stop the command once
(`interrupts.handled`; the command keeps what finished and exits 128 + the signal); a
stop that reaches it from outside the runs (while checking, or after the results were
saved) ends it with one line and that status; an output that cannot be written
(`outputs.OutputError`: a full disk, say) ends it with one line and status 1, the earlier
file left as it was; the output files it claimed are let go. Given its name and
arguments, it also takes the command's `provenance.stamp` as it starts (`started`), which
its records carry.
"""

import contextlib
import shlex
import signal
import sys

from vimaxson_mj.infra import interrupts
from vimaxson_mj.infra import outputs
from vimaxson_mj.infra import provenance


_saved = False      # whether the command's `saving` block has ended
_started = None     # the running command's provenance.stamp


def line(prog, argv=None):
  """The command line `prog` (e.g. 'python -m tasks.wall') with `argv` (default: this
  process's arguments), quoted as a shell would need it."""
  return shlex.join(shlex.split(prog) + list(sys.argv[1:] if argv is None else argv))


def started():
  """The running command's `provenance.stamp` (command, commit, date, platform), or {}
  outside a command given its name."""
  return dict(_started or {})


@contextlib.contextmanager
def ending(prog=None, argv=None):
  """The block is a command's main: signals, output failures and claims handled; with
  `prog`, its command line and code are stamped for its records (`started`)."""
  global _saved, _started
  _saved = False
  _started = provenance.stamp(line(prog, argv)) if prog else None
  outputs.forget_written()
  with interrupts.handled():
    try:
      yield
    except KeyboardInterrupt:
      name = signal.Signals(interrupts.received() or signal.SIGINT).name
      when = ('after the results were saved' if _saved else
              'before any run finished: the files at its output paths are left as they '
              'were')
      sys.stderr.write(f'stopped by {name} {when}\n')
      sys.exit(interrupts.status())
    except outputs.OutputError as e:
      sys.exit(f'error: {e}')
    finally:
      outputs.release()


@contextlib.contextmanager
def saving():
  """The block saves results: a first stop within it is held back until it is done."""
  global _saved
  with interrupts.deferred():
    yield
    _saved = True
