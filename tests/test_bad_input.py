"""Bad input gets a clear error that names the problem."""

import os
import shutil

import numpy as np
import pytest
from dm_control.rl import control

from vimaxson_mj.environments import building
from vimaxson_mj.world import drives
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.world.mjcf import files as mjcf_files
from vimaxson_mj.environments import render
from vimaxson_mj.environments import suite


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


@pytest.mark.parametrize('kwargs,named', [
    ({'hunger_rate': -1e-4}, 'hunger_rate must lie in \\[0, 1\\], got -0.0001'),
    ({'thirst_rate': float('nan')}, 'thirst_rate must lie in \\[0, 1\\], got nan'),
    ({'pain_decay': -0.5}, 'pain_decay must lie in \\[0, 1\\], got -0.5'),
    ({'initial': (0.2, float('nan'), 0.0)}, 'initial must lie in \\[0, 1\\]'),
    ({'eat_relief': 'lots'}, "eat_relief must be a number in \\[0, 1\\], got 'lots'"),
])
def test_bad_drive_parameters_named(kwargs, named):
  with pytest.raises(ValueError, match=f'drive parameter {named}'):
    drives.DriveParams(**kwargs)


def test_unknown_kind_in_the_forage_task_named():
  with pytest.raises(ValueError, match="unknown object kind 'poison'"):
    suite.load('discotech', 'forage', task_kwargs={
        'layout': layout_lib.Layout(groups=(layout_lib.DiscGroup('poison', count=3),),
                                    n_agents=1)})


@pytest.mark.parametrize('kwargs,named', [
    ({'n_food': -1}, 'food group: count must be a whole number >= 0, got -1'),
    ({'n_water': float('nan')}, 'water group: count must be a whole number >= 0, got nan'),
    ({'n_sharp': 2.5}, 'sharp group: count must be a whole number >= 0, got 2.5'),
])
def test_bad_forage_counts_named(kwargs, named):
  with pytest.raises(ValueError, match=named):
    layout_lib.forage_layout(**kwargs)


def test_bad_wall_survival_counts_named():
  with pytest.raises(ValueError, match='food group: count must be a whole number >= 0'):
    layout_lib.wall_survival_layout(n_food=-2)
  with pytest.raises(ValueError, match='water group: count must be a whole number >= 0'):
    suite.load('discotech', 'wall_survival', task_kwargs={
        'layout': layout_lib.wall_survival_layout(n_water=1.5)})


def test_forage_without_food_is_allowed_but_an_empty_arena_is_refused():
  """Survival may be impossible (a study may want it): hunger then only rises."""
  env = suite.load('discotech', 'forage', task_kwargs={
      'random': 0, 'layout': layout_lib.forage_layout(n_food=0)})
  env.reset()
  assert 'food' not in [d.kind for d in env.task.scene.discs]
  with pytest.raises(ValueError, match='at least one disc: every group is empty'):
    layout_lib.forage_layout(n_food=0, n_water=0, n_sharp=0)


def test_crowded_layout_fails_when_made():
  with pytest.raises(ValueError, match='too many discs to scatter: 40 red would cover'):
    layout_lib.wall_layout(n_red=40, brown=(-0.3, 0.3), green=(0.3, 0.3),
                           arena_half_size=0.7, material_region=None, agent_region=None)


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
    try:
      (locked / 'probe').write_text('')
      pytest.skip('running as a user who can write anywhere (root): tests/test_faults.py '
                  'refuses a folder that refuses files for everyone')
    except PermissionError:
      pass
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
