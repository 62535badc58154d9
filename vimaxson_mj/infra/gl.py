"""Chooses the OpenGL backend for offscreen rendering, and loads no GL library until a frame.

Importing MuJoCo or dm_control with ``MUJOCO_GL=egl`` loads libEGL and, through Mesa,
libLLVM at once, even when nothing will render; Mesa's LLVM then clashes with the one
PyTorch's triton brings (a segmentation fault in ``torch.optim``). So when ``MUJOCO_GL``
is unset and no X display is set, `choose_backend` (called on importing the package)
sets ``MUJOCO_GL=disable`` for them and remembers, in ``VIMAXSON_MJ_GL``, that the
offscreen backend is ours to choose when the first frame is asked for (`context`): EGL
when its library is found on the system, else OSMesa. Nothing is loaded to find out
(``ctypes.util.find_library`` reads the linker's cache). ``VIMAXSON_MJ_GL`` is inherited
by subprocesses (vector environments' workers), which so choose the same way.

With a display, the choice is left to MuJoCo and dm_control (GLFW), so that
`dm_control.viewer` can open its window and offscreen frames still render. A user's own
``MUJOCO_GL`` is always respected (then MuJoCo itself loads its library at import). The
cost of the deferral: dm_control's own ``physics.render()`` has no backend in a process
that left ``MUJOCO_GL`` unset without a display; this package's renderers
(`vimaxson_mj.environments.render`, the environments' ``render()``) have one.
"""

import ctypes.util
import importlib
import os
import sys

BACKENDS = ('egl', 'osmesa')
#: What MuJoCo and dm_control use under an X display when MUJOCO_GL is unset.
DISPLAY_BACKEND = 'glfw'
#: Set (to 'auto' or a backend) when this package defers the offscreen backend.
DEFERRED = 'VIMAXSON_MJ_GL'
_DISABLED = ('disable', 'disabled', 'off', 'false', '0')
_LIBRARIES = {'egl': 'EGL', 'osmesa': 'OSMesa'}
#: MuJoCo's module of each backend's GL context.
_CONTEXT_MODULES = {'egl': 'mujoco.egl', 'osmesa': 'mujoco.osmesa', 'glfw': 'mujoco.glfw'}


def available(backend):
  """Whether the shared library of `backend` is installed (found, not loaded)."""
  return ctypes.util.find_library(_LIBRARIES[backend]) is not None


def loaded_libraries(names=('libEGL', 'libOSMesa', 'libLLVM')):
  """The shared libraries of this process (from /proc/self/maps) whose file name starts
  with one of `names`; empty where /proc is not there."""
  try:
    with open('/proc/self/maps') as maps:
      files = {line.split()[-1].rsplit('/', 1)[-1] for line in maps if '/' in line}
  except OSError:
    return []
  return sorted(f for f in files if f.startswith(tuple(names)))


def choose_backend():
  """Defers the offscreen backend when MUJOCO_GL is unset and there is no display
  (see the module docstring); returns the backend in use, None while deferred."""
  chosen = os.environ.get('MUJOCO_GL')
  if not chosen and os.environ.get('DISPLAY'):
    return DISPLAY_BACKEND
  if not chosen:
    os.environ['MUJOCO_GL'] = 'disable'
    os.environ.setdefault(DEFERRED, 'auto')
    return None
  if chosen in BACKENDS:
    os.environ.setdefault('PYOPENGL_PLATFORM', chosen)
  return None if deferred() else chosen


def load_now():
  """For a program that renders with MuJoCo's or dm_control's own renderers: when the
  backend is deferred, sets MUJOCO_GL to `offscreen_backend` now, before MuJoCo is
  imported (which then loads its library); returns the backend.

  Raises:
    RuntimeError: MuJoCo was imported already (it has read MUJOCO_GL).
  """
  if not deferred():
    return offscreen_backend()
  if 'mujoco' in sys.modules:
    raise RuntimeError('gl.load_now() must come before MuJoCo is imported: it reads '
                       'MUJOCO_GL once, at import')
  backend = offscreen_backend()
  if backend is not None:
    os.environ['MUJOCO_GL'] = backend
    os.environ.setdefault('PYOPENGL_PLATFORM', backend)
  return backend


def deferred():
  """Whether this package chose MUJOCO_GL=disable to defer the offscreen backend."""
  return (os.environ.get(DEFERRED) is not None
          and os.environ.get('MUJOCO_GL', '').lower() in _DISABLED)


def offscreen_backend():
  """The backend the first frame will use: MUJOCO_GL's, or when deferred EGL if found,
  else OSMesa if found; None when there is none."""
  if deferred():
    wanted = os.environ[DEFERRED]
    if wanted in BACKENDS:
      return wanted
    return next((b for b in BACKENDS if available(b)), None)
  chosen = os.environ.get('MUJOCO_GL', '').lower()
  if chosen in _DISABLED:
    return None
  return chosen or DISPLAY_BACKEND


def context(width, height):
  """A new GL context of `offscreen_backend` (its library loaded now), made current.

  Raises:
    RuntimeError: one line naming the backends tried, when none is available.
  """
  backend = offscreen_backend()
  if backend is None:
    raise RuntimeError(
        f'no offscreen OpenGL backend (MUJOCO_GL={os.environ.get("MUJOCO_GL")!r}): '
        'neither EGL (libEGL) nor OSMesa (libOSMesa) is installed, or rendering is '
        'disabled; install one (Debian: libegl1 or libosmesa6) or set MUJOCO_GL')
  if backend not in _CONTEXT_MODULES:
    raise RuntimeError(f'MUJOCO_GL={backend!r} is not an offscreen backend here: valid '
                       f'are {sorted(_CONTEXT_MODULES)}')
  if backend in BACKENDS:
    os.environ.setdefault('PYOPENGL_PLATFORM', backend)
  gl_context = importlib.import_module(_CONTEXT_MODULES[backend]).GLContext(width, height)
  gl_context.make_current()
  return backend, gl_context
