"""Offscreen rendering of DiscoTech with ``mujoco.Renderer``, and mp4 video writing.

Rendering is kept apart from stepping: a `Renderer` reads a physics, it never steps it.
Settings are the fast ones for software GL (no shadows, reflections or multisampling;
see assets/xml/common/visual.xml); the collision proxies (geom group 3) and sites are
hidden so the picture shows the cylinders.
"""

import os

import imageio
import mujoco
import numpy as np

from vimaxson_mj.infra import gl
from vimaxson_mj.world.mjcf import names
from vimaxson_mj.infra import outputs

VISIBLE_GEOM_GROUPS = (0, 1, 2)


class RenderError(RuntimeError):
  """Offscreen rendering is not possible on this machine."""


def _check_backend():
  """Raises RenderError naming the backends tried when no offscreen GL is available."""
  backend = gl.choose_backend()
  if backend is None:
    raise RenderError(
        'no offscreen OpenGL backend: neither EGL (libEGL.so.1) nor OSMesa '
        '(libOSMesa.so) could be loaded. Install one (Debian: libegl1 or libosmesa6), '
        'or set MUJOCO_GL yourself.')
  return backend


def scene_option():
  """A mjvOption that shows geom groups 0-2 only (hides collision proxies and sites)."""
  option = mujoco.MjvOption()
  option.geomgroup[:] = 0
  option.geomgroup[list(VISIBLE_GEOM_GROUPS)] = 1
  option.sitegroup[:] = 0
  return option


class Renderer:
  """Renders a physics from one of its cameras into RGB frames."""

  def __init__(self, physics, width=480, height=480, camera=names.TOP_DOWN_CAMERA):
    """Makes a `mujoco.Renderer` for `physics`' model; `camera` is a name or an id."""
    backend = _check_backend()
    model = physics.model.ptr if hasattr(physics.model, 'ptr') else physics.model
    if width < 1 or height < 1:
      raise ValueError(f'frame size must be positive, got {width}x{height}')
    if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
      raise ValueError(
          f'frame size {width}x{height} exceeds the offscreen buffer '
          f'{model.vis.global_.offwidth}x{model.vis.global_.offheight} '
          '(raise <visual><global offwidth offheight/> in assets/xml/common/visual.xml)')
    self._camera = self._camera_id(model, camera)
    try:
      self._renderer = mujoco.Renderer(model, height=height, width=width)
    except Exception as e:
      raise RenderError(f'cannot create an offscreen {backend!r} GL context '
                        f'(MUJOCO_GL={os.environ.get("MUJOCO_GL")}): {e}') from e
    self._option = scene_option()
    self.width, self.height = width, height

  @staticmethod
  def _camera_id(model, camera):
    """Camera id of `camera` (a name, possibly namespaced, or an id)."""
    if isinstance(camera, (int, np.integer)):
      if not 0 <= camera < model.ncam:
        raise ValueError(f'camera id {camera} out of range: the model has {model.ncam}')
      return int(camera)
    all_names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i)
                 for i in range(model.ncam)]
    for i, name in enumerate(all_names):
      if name == camera or (name or '').endswith('/' + camera):
        return i
    raise ValueError(f'unknown camera {camera!r}: the model has {all_names}')

  def render(self, physics):
    """An (height, width, 3) uint8 frame of the current state."""
    data = physics.data.ptr if hasattr(physics.data, 'ptr') else physics.data
    self._renderer.update_scene(data, camera=self._camera, scene_option=self._option)
    return self._renderer.render()

  def pixels(self, physics, xy, z=0.06):
    """(n, 2) pixel coordinates (column, row) of world points `xy` seen by the camera."""
    model, data = physics.model, physics.data
    pos = data.cam_xpos[self._camera]
    mat = data.cam_xmat[self._camera].reshape(3, 3)
    pts = np.column_stack([np.asarray(xy, float), np.full(len(xy), z)]) - pos
    cam = pts @ mat                      # camera frame: x right, y up, -z forward
    f = 0.5 * self.height / np.tan(np.radians(model.cam_fovy[self._camera]) / 2)
    col = self.width / 2 + f * cam[:, 0] / -cam[:, 2]
    row = self.height / 2 - f * cam[:, 1] / -cam[:, 2]
    return np.column_stack([col, row])

  def close(self):
    """Frees the GL context."""
    self._renderer.close()

  def __enter__(self):
    return self

  def __exit__(self, *exc):
    self.close()


def check_video_path(path, fps=20):
  """The absolute `path` of an mp4 video at `fps`, or ValueError unless it can be written."""
  if not path.lower().endswith('.mp4'):
    raise ValueError(f'video path must end in .mp4, got {path!r}')
  if fps <= 0:
    raise ValueError(f'fps must be positive, got {fps}')
  return outputs.check(path, 'video')


class VideoWriter:
  """Writes RGB frames to an mp4 file (H.264 through imageio-ffmpeg).

  The frames go to a temporary file beside `path`, renamed to `path` by ``close()``: an
  interrupted video never replaces the file there (``close(keep=False)`` drops it).
  """

  def __init__(self, path, fps=20, quality=7):
    """Opens `path` for writing; fails at once when it cannot be written."""
    self.path = check_video_path(path, fps)
    self._partial = outputs.Partial(self.path)
    try:
      self._writer = imageio.get_writer(self._partial.path, fps=fps, codec='libx264',
                                        quality=quality, macro_block_size=16,
                                        ffmpeg_log_level='error')
    except BaseException:
      self._partial.discard()
      raise
    self.frames = 0

  def add(self, frame):
    """Appends one (H, W, 3) uint8 frame."""
    self._writer.append_data(np.asarray(frame))
    self.frames += 1

  def close(self, keep=True):
    """Finishes the file and renames it to `path`; with `keep` false removes it."""
    self._writer.close()
    if keep:
      self._partial.commit()
    else:
      self._partial.discard()

  def __enter__(self):
    return self

  def __exit__(self, kind, *_):
    self.close(keep=kind is None)
