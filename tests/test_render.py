"""Offscreen frames and mp4 video, through EGL and OSMesa for real."""

import json
import os
import subprocess
import sys

import imageio
import numpy as np
import pytest

from vimaxson_mj.infra import gl
from vimaxson_mj.environments import render
from vimaxson_mj.environments import suite

_FRAME_SCRIPT = r'''
import sys, numpy as np
import vimaxson_mj
from vimaxson_mj.environments import suite
from vimaxson_mj.environments import render
env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
env.reset()
with render.Renderer(env.physics, 160, 120) as r:
    np.save(sys.argv[1], r.render(env.physics))
'''


def _required_backends():
  """Backends that must work here (CI sets VIMAXSON_REQUIRE_GL=egl,osmesa)."""
  return [b for b in os.environ.get('VIMAXSON_REQUIRE_GL', '').split(',') if b]


def _frame_through(backend, tmp_path):
  if not gl.available(backend):
    if backend in _required_backends():
      pytest.fail(f'{backend} is required (VIMAXSON_REQUIRE_GL) but its library is missing')
    pytest.skip(f'{backend} library not installed here')
  out = tmp_path / f'{backend}.npy'
  env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
  subprocess.run([sys.executable, '-c', _FRAME_SCRIPT, str(out)], check=True, env=env,
                 timeout=120)
  return np.load(out)


def test_same_frame_through_egl_and_osmesa(tmp_path):
  egl = _frame_through('egl', tmp_path)
  osmesa = _frame_through('osmesa', tmp_path)
  assert egl.shape == osmesa.shape == (120, 160, 3)
  assert egl.std() > 10                      # not blank
  diff = np.abs(egl.astype(int) - osmesa.astype(int))
  assert diff.mean() < 3 and np.mean(diff > 40) < 0.01


def test_video_written_with_non_blank_frames_of_requested_size(tmp_path):
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  env.reset()
  n = len(env.task.layout.vocabulary.actions)
  act = np.zeros(n)
  act[:3] = (2, 0, 4)
  path = str(tmp_path / 'clip.mp4')
  with render.Renderer(env.physics, 320, 240) as r, render.VideoWriter(path, fps=10) as v:
    for _ in range(12):
      env.step([act, act])
      v.add(r.render(env.physics))
  frames = list(imageio.v3.imiter(path))
  assert len(frames) == 12
  assert frames[0].shape == (240, 320, 3)
  assert all(f.std() > 10 for f in frames)
  assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 0.1  # things moved


def test_agents_visibly_distinct():
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  env.reset()
  rgba = env.physics.model.geom_rgba
  markers = [env.physics.bind(a.marker_geom).element_id for a in env.task.agents]
  assert np.abs(rgba[markers[0]] - rgba[markers[1]]).sum() > 1


def test_bad_camera_and_size(tmp_path):
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  with pytest.raises(ValueError, match="unknown camera 'nope'"):
    render.Renderer(env.physics, 64, 64, camera='nope')
  with pytest.raises(ValueError, match='exceeds the offscreen buffer'):
    render.Renderer(env.physics, 4000, 64)
