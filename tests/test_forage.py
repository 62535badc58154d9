"""The forage and wall_survival tasks in real physics: eating, thirst, pain, reward."""

import dataclasses

import numpy as np
import pytest

from vimaxson_mj.environments import building
from vimaxson_mj.world import drives
from vimaxson_mj.environments import forage
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.environments import suite
from world_scenes import touch


@pytest.fixture
def stage(make_scene):
  """The default forage scene, every disc parked along the south wall, the agent central."""
  s = make_scene(layout_lib.forage_layout(), task_type=forage.Forage)
  s.park_all()
  s.place_agent(0, 0.0, 0.0, 0.0)
  s.step()
  return s


def _assert_reward_is_one_minus_mean_drive(ts):
  for reward, obs in zip(ts.reward, ts.observation):
    assert reward == pytest.approx(1.0 - obs['body'].mean(), abs=1e-12)


def test_eating_touched_food_lowers_hunger_and_the_food_reappears_elsewhere(stage):
  w, p = stage.world, stage.physics
  food = stage.disc_of('food')
  before = touch(stage, food)
  assert before.observation[0]['touching'][stage.vocabulary.sense_type_index('food')] == 1
  hunger, where = w.drives[0, drives.HUNGER], w.positions(p)[food].copy()
  ts = stage.step(stage.action(eat=1))
  assert ts.observation[0]['body'][drives.HUNGER] < hunger - 0.1
  assert ts.reward[0] > before.reward[0]
  _assert_reward_is_one_minus_mean_drive(ts)
  xy = w.positions(p)
  assert np.linalg.norm(xy[food] - where) > 0.05
  gaps = np.linalg.norm(xy - xy[food], axis=1) - w.radius - w.radius[food]
  assert np.delete(gaps, food).min() > 0          # clear of every other object
  assert ts.observation[0]['touching'].sum() == 0  # no longer at the agent's mouth


def test_drinking_touched_water_lowers_thirst(stage):
  touch(stage, stage.disc_of('water'))
  thirst = stage.world.drives[0, drives.THIRST]
  ts = stage.step(stage.action(drink=1))
  assert ts.observation[0]['body'][drives.THIRST] < thirst - 0.1


def test_hunger_and_thirst_rise_and_the_reward_falls(stage):
  ts = stage.timestep
  bodies, rewards = [ts.observation[0]['body'].copy()], [ts.reward[0]]
  for _ in range(50):
    ts = stage.step()
    _assert_reward_is_one_minus_mean_drive(ts)
    bodies.append(ts.observation[0]['body'].copy())
    rewards.append(ts.reward[0])
  bodies = np.array(bodies)
  assert np.all(np.diff(bodies[:, drives.HUNGER]) > 0)
  assert np.all(np.diff(bodies[:, drives.THIRST]) > 0)
  np.testing.assert_array_equal(bodies[:, drives.PAIN], 0)
  assert np.all(np.diff(rewards) < 0)


def test_touching_a_sharp_object_raises_pain_and_lowers_the_reward(stage):
  calm = stage.step()
  assert calm.observation[0]['body'][drives.PAIN] == 0
  touch(stage, stage.disc_of('sharp'))
  ts = stage.step()
  assert ts.observation[0]['body'][drives.PAIN] > 0
  assert ts.reward[0] < calm.reward[0] - ts.observation[0]['body'][drives.PAIN] / 3 + 1e-9


def test_forage_defaults_one_agent_and_takes_more():
  env = suite.load('discotech', 'forage', task_kwargs={'random': 0})
  assert env.action_spec().shape == (len(env.task.layout.vocabulary.actions),)
  assert env.task.layout.n_agents == 1
  kinds = [d.kind for d in env.task.scene.discs]
  assert {k: kinds.count(k) for k in set(kinds)} == {
      'food': layout_lib.FORAGE_FOOD, 'water': layout_lib.FORAGE_WATER,
      'sharp': layout_lib.FORAGE_SHARP}
  pair = suite.load('discotech', 'forage', task_kwargs={'random': 0, 'n_agents': 2})
  ts = pair.reset()
  ts = pair.step([np.zeros(s.shape) for s in pair.action_spec()])
  assert len(ts.reward) == len(ts.observation) == 2
  _assert_reward_is_one_minus_mean_drive(ts)


def test_forage_runs_to_the_suite_time_limit():
  env = suite.load('discotech', 'forage', task_kwargs={'random': 0})
  assert env.time_limit == suite.DEFAULT_TIME_LIMIT
  assert not env.task.should_terminate_episode(env.physics)


def test_wall_survival_is_the_wall_plus_food_and_water_with_rising_drives():
  wall = layout_lib.wall_layout()
  lay = layout_lib.wall_survival_layout()
  assert lay.groups[:len(wall.groups)] == wall.groups
  assert dataclasses.replace(lay, groups=wall.groups) == wall
  env = suite.load('discotech', 'wall_survival', task_kwargs={'random': 0})
  assert isinstance(env.task, building.WallBuilding)
  kinds = [d.kind for d in env.task.scene.discs]
  assert kinds.count('food') == layout_lib.SURVIVAL_FOOD
  assert kinds.count('water') == layout_lib.SURVIVAL_WATER
  assert env.task.world.drive_params == drives.DriveParams()
  b0 = env.reset().observation[0]['body'].copy()
  for _ in range(5):
    ts = env.step([np.zeros(s.shape) for s in env.action_spec()])
  b1 = ts.observation[0]['body']
  assert b1[drives.HUNGER] > b0[drives.HUNGER] and b1[drives.THIRST] > b0[drives.THIRST]
  # The plain wall keeps its drives off.
  assert suite.load('discotech', 'wall').task.world.drive_params == building.WALL_DRIVES


def test_wall_survival_food_and_water_keep_out_of_the_corridor():
  env = suite.load('discotech', 'wall_survival', task_kwargs={'random': 2})
  env.reset()
  task, w = env.task, env.task.world
  xy = w.positions(env.physics)[:w.n_discs]
  corridor = task.layout.keep_out[0]
  for d, disc in enumerate(task.scene.discs):
    if disc.kind in ('food', 'water'):
      inside = (corridor[0] <= xy[d, 0] <= corridor[2]
                and corridor[1] <= xy[d, 1] <= corridor[3])
      assert not inside, (d, xy[d])


def test_reward_formula():
  state = np.array([[0.0, 0.0, 0.0], [0.3, 0.6, 0.9]])
  assert forage.reward(state) == [1.0, pytest.approx(0.4)]
