"""Bad input gets a clear error that names the problem."""

import os
import shutil

import numpy as np
import pytest
from dm_control.rl import control

from vimaxson_mj import building
from vimaxson_mj import layout as layout_lib
from vimaxson_mj import mjcf_files
from vimaxson_mj import render
from vimaxson_mj import suite


@pytest.fixture
def xml_copy(tmp_path):
  """A private copy of assets/xml to break."""
  target = tmp_path / 'xml'
  shutil.copytree(mjcf_files.xml_dir(), target)
  return target


def test_missing_mjcf_file_named(xml_copy):
  os.remove(xml_copy / 'disc.xml')
  with pytest.raises(FileNotFoundError, match='disc.xml'):
    building.WallBuilding(xml_dir=str(xml_copy))


def test_malformed_mjcf_file_named(xml_copy):
  (xml_copy / 'agent.xml').write_text('<mujoco model="agent"><worldbody><body>')
  with pytest.raises(ValueError, match='malformed MJCF file .*agent.xml'):
    building.WallBuilding(xml_dir=str(xml_copy))


def test_unknown_colour_in_layout():
  with pytest.raises(ValueError, match="unknown colour 'mauve'"):
    layout_lib.DiscGroup('material', colour='mauve').check(('red', 'green'))
  with pytest.raises(ValueError, match="unknown colour 'mauve'"):
    layout_lib.Layout(groups=(layout_lib.DiscGroup('material', colour='mauve'),))


def test_unknown_kind_in_layout():
  with pytest.raises(ValueError, match="unknown object kind 'rock'"):
    layout_lib.Layout(groups=(layout_lib.DiscGroup('rock'),))


def test_crowded_layout_fails_not_hangs():
  lay = layout_lib.wall_layout(n_red=40, brown=(-0.3, 0.3), green=(0.3, 0.3),
                               arena_half_size=0.7, material_region=None,
                               agent_region=None)
  env = suite.load('discotech', 'wall', task_kwargs={'layout': lay, 'random': 0})
  with pytest.raises(ValueError, match='too crowded'):
    env.reset()


@pytest.fixture(scope='module')
def env():
  e = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  e.reset()
  return e


def test_action_of_wrong_shape(env):
  n = len(env.task.layout.vocabulary.actions)
  with pytest.raises(ValueError, match=r'agent 1: action has shape \(3,\), expected'):
    env.step([np.zeros(n), np.zeros(3)])
  with pytest.raises(ValueError, match='list of 2 per-agent actions'):
    env.step([np.zeros(n)])


def test_action_with_nan(env):
  n = len(env.task.layout.vocabulary.actions)
  bad = np.zeros(n)
  bad[2] = np.nan
  with pytest.raises(ValueError, match=r"agent 0: action is not finite in \['move_forward'\]"):
    env.step([bad, np.zeros(n)])


def test_unwritable_video_path(tmp_path):
  with pytest.raises(ValueError, match='does not exist'):
    render.VideoWriter(str(tmp_path / 'no' / 'such' / 'dir' / 'v.mp4'))
  with pytest.raises(ValueError, match='must end in .mp4'):
    render.VideoWriter(str(tmp_path / 'v.avi'))
  locked = tmp_path / 'locked'
  locked.mkdir()
  locked.chmod(0o500)
  try:
    if os.access(locked, os.W_OK):
      pytest.skip('running as a user who can write anywhere')
    with pytest.raises(ValueError, match='not writable'):
      render.VideoWriter(str(locked / 'v.mp4'))
  finally:
    locked.chmod(0o700)


def test_directory_as_video_path(tmp_path):
  (tmp_path / 'x.mp4').mkdir()
  with pytest.raises(ValueError, match='is a directory'):
    render.VideoWriter(str(tmp_path / 'x.mp4'))


def test_divergence_ends_episode_with_error():
  e = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  e.reset()
  n = len(e.task.layout.vocabulary.actions)
  e.physics.data.qvel[0] = np.nan
  with pytest.raises(control.PhysicsError, match=r'physics diverged at control step 1 .*mjWARN_BADQPOS'):
    e.step([np.zeros(n)] * 2)
