"""How a command line ends: stopped by a signal, failing to write, or done.

`ending` wraps a command's ``main``: within it SIGINT and SIGTERM stop the command once
(`interrupts.handled`; the command keeps what finished and exits 128 + the signal); a
stop that reaches it from outside the runs (while checking, or after the results were
saved) ends it with one line and that status; an output that cannot be written
(`outputs.OutputError`: a full disk, say) ends it with one line and status 1, the earlier
file left as it was; the output files it claimed are let go.
"""

import contextlib
import signal
import sys

from vimaxson_mj.infra import interrupts
from vimaxson_mj.infra import outputs


_saved = False      # whether the command's `saving` block has ended


@contextlib.contextmanager
def ending():
  """The block is a command's main: signals, output failures and claims handled."""
  global _saved
  _saved = False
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
