"""Offscreen rendering of DiscoTech on MuJoCo's rendering API, and mp4 video writing.

Rendering is kept apart from stepping: a `Renderer` reads a physics, it never steps it.
Settings are the fast ones for software GL (no shadows, reflections or multisampling;
see assets/xml/common/visual.xml); the collision proxies (geom group 3) and sites are
hidden so the picture shows the cylinders. The GL context is made by the first
`Renderer` (`infra.gl.context`): importing this module loads no GL library. A camera is
one of the model's (``top_down``, ``perspective``) or ``agent_<n>``, which follows agent
n from behind and above, looking where it heads.
"""

import os

import imageio
import mujoco
import numpy as np

from vimaxson_mj.infra import gl
from vimaxson_mj.world.mjcf import names
from vimaxson_mj.infra import outputs

VISIBLE_GEOM_GROUPS = (0, 1, 2)
#: The camera that follows an agent: ``agent_<n>`` (``agent`` is agent 0).
AGENT_CAMERA = 'agent'
#: Distance (m) and elevation (degrees, negative looks down) of the agent camera.
AGENT_CAMERA_DISTANCE, AGENT_CAMERA_ELEVATION = 1.6, -35.0
MAX_GEOM = 10000


class RenderError(RuntimeError):
  """Offscreen rendering is not possible on this machine."""


def scene_option():
  """A mjvOption that shows geom groups 0-2 only (hides collision proxies and sites)."""
  option = mujoco.MjvOption()
  option.geomgroup[:] = 0
  option.geomgroup[list(VISIBLE_GEOM_GROUPS)] = 1
  option.sitegroup[:] = 0
  return option


def camera_names(model):
  """The cameras a `Renderer` of `model` takes: the model's, then one per agent."""
  model = getattr(model, 'ptr', model)
  fixed = [_short(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i))
           for i in range(model.ncam)]
  return fixed + [f'{AGENT_CAMERA}_{a}' for a in range(len(_agent_bodies(model)))]


def _short(name):
  """A namespaced MJCF name without its namespace."""
  return (name or '').rsplit('/', 1)[-1]


def _agent_bodies(model):
  """Body ids of the agents (``agent_<n>/body``), in agent order."""
  bodies = []
  while (b := mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY,
                                f'{names.agent_name(len(bodies))}/body')) >= 0:
    bodies.append(b)
  return bodies


class Renderer:
  """Renders a physics from one camera into RGB frames, or depth maps."""

  def __init__(self, physics, width=480, height=480, camera=names.TOP_DOWN_CAMERA):
    """Makes the GL context and MuJoCo's render context for `physics`' model.

    `camera`: a model camera's name (possibly namespaced) or id, or ``agent_<n>``.

    Raises:
      ValueError: a size below 1 or beyond the offscreen buffer, an unknown camera.
      RenderError: no offscreen GL here (one line naming what was tried).
    """
    model = getattr(physics.model, 'ptr', physics.model)
    if not (int(width) == width >= 1 and int(height) == height >= 1):
      raise ValueError(f'frame size must be whole numbers >= 1, got {width}x{height}')
    if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
      raise ValueError(
          f'frame size {width}x{height} exceeds the offscreen buffer '
          f'{model.vis.global_.offwidth}x{model.vis.global_.offheight} '
          '(raise <visual><global offwidth offheight/> in assets/xml/common/visual.xml)')
    self.width, self.height = int(width), int(height)
    self._camera, self._follow = self._make_camera(model, camera)
    self._model = model
    self._gl = self._context = None
    try:
      self.backend, self._gl = gl.context(self.width, self.height)
      self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
    except Exception as e:
      self.close()
      raise RenderError(f'cannot render offscreen: {e}') from e
    mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._context)
    self._context.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
    self._scene = mujoco.MjvScene(model, maxgeom=MAX_GEOM)
    self._option = scene_option()
    self._rect = mujoco.MjrRect(0, 0, self.width, self.height)

  @staticmethod
  def _make_camera(model, camera):
    """(MjvCamera, agent body followed or None) of `camera`."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
    if isinstance(camera, (int, np.integer)) and not isinstance(camera, bool):
      if not 0 <= camera < model.ncam:
        raise ValueError(f'camera id {camera} out of range: the model has {model.ncam}')
      cam.fixedcamid = int(camera)
      return cam, None
    choices = camera_names(model)
    if camera == AGENT_CAMERA:
      camera = f'{AGENT_CAMERA}_0'
    if camera in choices[model.ncam:]:
      cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
      body = _agent_bodies(model)[int(camera.rsplit('_', 1)[1])]
      cam.trackbodyid = body
      cam.distance, cam.elevation = AGENT_CAMERA_DISTANCE, AGENT_CAMERA_ELEVATION
      return cam, body
    for i, name in enumerate(choices[:model.ncam]):
      if camera == name or camera == mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i):
        cam.fixedcamid = i
        return cam, None
    raise ValueError(f'unknown camera {camera!r}: valid are {choices}')

  def _draw(self, physics):
    """Draws the current state of `physics` into the offscreen buffer."""
    if self._context is None:
      raise RuntimeError('the renderer is closed')
    data = getattr(physics.data, 'ptr', physics.data)
    if self._follow is not None:                 # look the way the agent heads
      xmat = data.xmat[self._follow]
      self._camera.azimuth = np.degrees(np.arctan2(xmat[3], xmat[0]))
    self._gl.make_current()
    mujoco.mjv_updateScene(self._model, data, self._option, None, self._camera,
                           mujoco.mjtCatBit.mjCAT_ALL.value, self._scene)
    mujoco.mjr_render(self._rect, self._scene, self._context)

  def render(self, physics):
    """An (height, width, 3) uint8 frame of the current state."""
    self._draw(physics)
    rgb = np.empty((self.height, self.width, 3), np.uint8)
    mujoco.mjr_readPixels(rgb, None, self._rect, self._context)
    return np.flipud(rgb)

  def depth(self, physics):
    """An (height, width) float32 map of the distance (m) from the camera plane."""
    self._draw(physics)
    buffer = np.empty((self.height, self.width), np.float32)
    mujoco.mjr_readPixels(None, buffer, self._rect, self._context)
    # MuJoCo's reversed-Z depth buffer back to metres (as mujoco.Renderer does it).
    extent = self._model.stat.extent
    near = np.float32(self._model.vis.map.znear * extent)
    far = np.float32(self._model.vis.map.zfar * extent)
    c = np.float32(-0.5) * (-(far + near) / (far - near)) - np.float32(0.5)
    d = np.float32(-0.5) * (-(np.float32(2) * far * near) / (far - near))
    return np.flipud((d / (buffer.astype(np.float64) + c)).astype(np.float32))

  def pixels(self, physics, xy, z=0.06):
    """(n, 2) pixel coordinates (column, row) of world points `xy` seen by a fixed camera."""
    if self._follow is not None:
      raise ValueError('pixels() needs a fixed camera, not one following an agent')
    model, data, cam_id = physics.model, physics.data, self._camera.fixedcamid
    pos = data.cam_xpos[cam_id]
    mat = data.cam_xmat[cam_id].reshape(3, 3)
    pts = np.column_stack([np.asarray(xy, float), np.full(len(xy), z)]) - pos
    cam = pts @ mat                      # camera frame: x right, y up, -z forward
    f = 0.5 * self.height / np.tan(np.radians(model.cam_fovy[cam_id]) / 2)
    col = self.width / 2 + f * cam[:, 0] / -cam[:, 2]
    row = self.height / 2 - f * cam[:, 1] / -cam[:, 2]
    return np.column_stack([col, row])

  def close(self):
    """Frees the render and GL contexts (again is harmless)."""
    if self._context is not None:
      self._gl.make_current()
      self._context.free()
    if self._gl is not None:
      self._gl.free()
    self._gl = self._context = None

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


def _last_line(error):
  """The line of `error`'s message (ffmpeg's are long) that says what went wrong."""
  lines = [line.strip() for line in str(error).splitlines() if line.strip()]
  telling = [line for line in lines if any(word in line.lower() for word in (
      'not found', 'no space', 'invalid data', 'error', 'failed'))]
  return (telling or lines or [type(error).__name__])[0]


def verify_video(path, frames):
  """ValueError unless the video at `path` decodes whole with `frames` frames (ffmpeg
  reads it through: a file cut short, by a full disk say, has no moov atom)."""
  import imageio_ffmpeg
  try:
    found, _ = imageio_ffmpeg.count_frames_and_secs(path)
  except (RuntimeError, OSError) as e:
    raise ValueError(f'the finished file does not decode ({_last_line(e)})') from None
  if found != frames:
    raise ValueError(f'the finished file holds {found} of its {frames} frames')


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
    """Finishes the file and, once `verify_video` has read all its frames back, renames
    it to `path` (OutputError, the earlier file kept, when it cannot); with `keep` false
    removes it."""
    try:
      self._writer.close()
    except Exception as e:  # noqa: BLE001 - ffmpeg failed (a full disk, say)
      self._partial.discard()
      if keep:
        raise outputs.OutputError(f'video {self.path} not written: the encoder failed '
                                  f'({type(e).__name__}: {_last_line(e)})') from None
      return
    if keep:
      self._partial.commit(verify=lambda path: verify_video(path, self.frames))
    else:
      self._partial.discard()

  def __enter__(self):
    return self

  def __exit__(self, kind, *_):
    self.close(keep=kind is None)
