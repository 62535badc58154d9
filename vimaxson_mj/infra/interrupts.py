"""Stopping a command: SIGINT and SIGTERM stop it once, and the save that follows runs whole.

Within `handled` the first SIGINT or SIGTERM raises KeyboardInterrupt where the command
is (a batch scheduler or ``timeout`` sends SIGTERM, a terminal SIGINT: both mean "stop
and keep what finished"); every later one is noted and ignored, so a second Ctrl-C
cannot cut short the writing of the runs already finished. `status` is then the exit
status the shell expects of that signal (130 for SIGINT, 143 for SIGTERM). `deferred`
holds a first signal back over a step that must not be cut in two (a temporary file
made and named, a rename): it is raised when the step is done.

The handler runs in the main thread whatever thread the kernel chose to deliver the
signal to (Python's rule), so a flag it reads is enough: no signal mask is needed.
"""

import contextlib
import os
import signal
import threading

#: The signals that stop a command.
SIGNALS = (signal.SIGINT, signal.SIGTERM)

_received = None       # the first stopping signal received within `handled`
_deferring = 0         # depth of `deferred` blocks now open
_pending = False       # a first signal came within `deferred`: raise at its end


def _handler(signum, frame):
  """The first stopping signal raises KeyboardInterrupt (later, if deferred); the rest
  are noted on stderr only."""
  del frame
  global _received, _pending
  if _received is not None:
    # os.write: a handler may run inside a print to stderr (no reentrant buffered write).
    os.write(2, f'{signal.Signals(signum).name} ignored: already stopping, saving what '
                'finished\n'.encode())
    return
  _received = signum
  if _deferring:
    _pending = True
    return
  raise KeyboardInterrupt


def _main_thread():
  """Whether this is the main thread (the only one that may set signal handlers)."""
  return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def handled():
  """Within the block SIGINT and SIGTERM raise KeyboardInterrupt once, then are ignored;
  the earlier handlers come back after it (unless it was stopped: then both stay
  ignored while the process ends)."""
  global _received, _pending
  if not _main_thread():
    yield
    return
  _received, _pending = None, False
  previous = {s: signal.signal(s, _handler) for s in SIGNALS}
  try:
    yield
  finally:
    for s, handler in previous.items():
      # After a stop the process is ending: a later signal must not kill it on its way
      # out (with the wrong status, or mid-flush of what it saved).
      signal.signal(s, signal.SIG_IGN if _received is not None else handler)


def received():
  """The first stopping signal received in the current `handled` block, or None."""
  return _received


def status():
  """The exit status of a command stopped by a signal: 128 + its number (130 when it was
  stopped by a KeyboardInterrupt that no signal of ours raised)."""
  return 128 + (_received or signal.SIGINT)


@contextlib.contextmanager
def deferred():
  """A first stopping signal within the block is raised only when the block ends."""
  global _deferring, _pending
  _deferring += 1
  try:
    yield
  finally:
    _deferring -= 1
  if not _deferring and _pending:
    _pending = False
    raise KeyboardInterrupt


def reset_in_worker():
  """In a forked worker: SIGTERM back to its default (SIGINT is the executor's to set)."""
  signal.signal(signal.SIGTERM, signal.SIG_DFL)
