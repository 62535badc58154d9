"""The interactive viewer under a real X server (Xvfb), and the GL choice with a display."""

import os
import select
import shutil
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture
def display():
  """The DISPLAY of a fresh Xvfb server (CI requires one: VIMAXSON_REQUIRE_XVFB=1)."""
  if shutil.which('Xvfb') is None:
    if os.environ.get('VIMAXSON_REQUIRE_XVFB'):
      pytest.fail('Xvfb is required (VIMAXSON_REQUIRE_XVFB) but not installed')
    pytest.skip('Xvfb not installed here')
  read, write = os.pipe()
  server = subprocess.Popen(['Xvfb', '-displayfd', str(write), '-screen', '0', '800x600x24',
                             '-nolisten', 'tcp'], pass_fds=(write,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
  os.close(write)
  try:
    number = _read_lines(read, 1, 30)
    assert number, 'Xvfb gave no display number'
    yield f':{number[0]}'
  finally:
    os.close(read)
    server.terminate()
    server.wait(timeout=10)


def _read_lines(fd, count, seconds):
  """Up to `count` lines from file descriptor `fd`, waiting at most `seconds`."""
  out = b''
  deadline = time.time() + seconds
  while out.count(b'\n') < count and time.time() < deadline:
    if select.select([fd], [], [], 0.5)[0]:
      chunk = os.read(fd, 4096)
      if not chunk:
        break
      out += chunk
  return out.decode().splitlines()[:count]


def _env(display):
  """This environment with `display` and no MUJOCO_GL (as a user's desktop has)."""
  env = {k: v for k, v in os.environ.items() if k not in ('MUJOCO_GL', 'PYOPENGL_PLATFORM')}
  return dict(env, DISPLAY=display)


def test_with_a_display_the_gl_choice_is_left_to_glfw(display):
  code = ('import os, vimaxson_mj; from vimaxson_mj.infra import gl; '
          'print(os.environ.get("MUJOCO_GL"), gl.choose_backend())')
  out = subprocess.run([sys.executable, '-c', code], env=_env(display), cwd=ROOT,
                       capture_output=True, text=True, timeout=60, check=True).stdout
  assert out.split() == ['None', 'glfw']


def test_the_viewer_opens_and_the_brains_step_it(display):
  viewer = subprocess.Popen(
      [sys.executable, '-m', 'tasks.view', 'wall', '--policy', 'learner', '--seed', '1',
       '--print-every', '10'], env=_env(display), cwd=ROOT, stdout=subprocess.PIPE,
      stderr=subprocess.PIPE)
  try:
    lines = _read_lines(viewer.stdout.fileno(), 3, 60)
  finally:
    viewer.terminate()
    _, err = viewer.communicate(timeout=30)
  assert lines == ['step 10: reward [0.0, 0.0]', 'step 20: reward [0.0, 0.0]',
                   'step 30: reward [0.0, 0.0]'], err.decode()[-2000:]
