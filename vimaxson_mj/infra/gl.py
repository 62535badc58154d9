"""Chooses the OpenGL backend for offscreen rendering before MuJoCo loads one.

When ``MUJOCO_GL`` is unset and no X display is set (``DISPLAY``), EGL is taken if its
library loads, else OSMesa. With a display, the choice is left to MuJoCo and dm_control
(GLFW), so that `dm_control.viewer` can open its window and offscreen frames still
render. A user's own ``MUJOCO_GL`` is always respected. Whether the backend really
renders is checked when the first renderer is made (``vimaxson_mj.environments.render``).
"""

import ctypes
import os

BACKENDS = ('egl', 'osmesa')
#: What MuJoCo and dm_control use under an X display when MUJOCO_GL is unset.
DISPLAY_BACKEND = 'glfw'
_LIBRARIES = {'egl': ('libEGL.so.1', 'libEGL.so'),
              'osmesa': ('libOSMesa.so.8', 'libOSMesa.so.6', 'libOSMesa.so')}


def available(backend):
  """Whether the shared library of `backend` can be loaded."""
  for name in _LIBRARIES[backend]:
    try:
      ctypes.CDLL(name)
      return True
    except OSError:
      continue
  return False


def choose_backend():
  """Sets MUJOCO_GL (and PYOPENGL_PLATFORM) when unset; returns the backend in use."""
  chosen = os.environ.get('MUJOCO_GL')
  if not chosen and os.environ.get('DISPLAY'):
    return DISPLAY_BACKEND
  if not chosen:
    chosen = next((b for b in BACKENDS if available(b)), None)
    if chosen is None:
      return None
    os.environ['MUJOCO_GL'] = chosen
  if chosen in BACKENDS:
    os.environ.setdefault('PYOPENGL_PLATFORM', chosen)
  return chosen
