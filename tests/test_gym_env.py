"""The single-agent tasks as Gymnasium environments: gymnasium's checker, shimmy's
wrapper, the same observations as the dm_control form, episode ends and seeds."""

import vimaxson_mj  # noqa: F401

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from shimmy import dm_control_compatibility

from rl_scenes import finished_wall
from rl_scenes import small_wall
from vimaxson_mj.environments.adapters import gym_env
from vimaxson_mj.environments import suite

SMALL = {'random': 0, 'layout': small_wall(1)}


@pytest.fixture(scope='module', autouse=True)
def registered():
  gym_env.register()


def _check(env, *allowed):
  """gymnasium's checker, its warnings errors (but its advice on normalised actions and
  the `allowed` messages)."""
  with warnings.catch_warnings():
    warnings.simplefilter('error')
    for message in ('symmetric and normalized space',) + allowed:
      warnings.filterwarnings('ignore', message=f'.*{message}')
    check_env(env)


@pytest.mark.parametrize('env_id,task_kwargs', [
    ('vimaxson/WallSolo-v0', SMALL), ('vimaxson/Forage-v0', {'random': 0})])
def test_each_registered_env_passes_gymnasiums_checker(env_id, task_kwargs):
  env = gymnasium.make(env_id, render_mode='rgb_array', task_kwargs=task_kwargs,
                       environment_kwargs={'time_limit': 1.0})
  _check(env.unwrapped)
  env.reset(seed=1)
  frame = env.render()
  assert frame.shape == (320, 320, 3) and frame.dtype == np.uint8 and frame.std() > 0
  env.close()


def test_spaces_bounded_where_the_values_are():
  env = gym_env.DiscoTechEnv(task_kwargs=SMALL)
  for key, box in env.observation_space.spaces.items():
    assert box.is_bounded() and box.low.min() == 0 and box.high.max() == 1, key
  spec = env.dm_env.action_spec()
  np.testing.assert_array_equal(env.action_space.high, spec.maximum)
  np.testing.assert_array_equal(env.action_space.low, spec.minimum)


def test_same_observations_as_the_dm_control_form_and_shimmys_wrapper():
  ours = gym_env.DiscoTechEnv(task_kwargs=dict(SMALL, random=3))
  dm = suite.load('discotech', 'wall_solo', task_kwargs=dict(SMALL, random=3))
  shimmed = dm_control_compatibility.DmControlCompatibilityV0(
      suite.load('discotech', 'wall_solo', task_kwargs=dict(SMALL, random=3)))
  _check(shimmed, 'Not able to test alternative render modes')  # shimmy's, unregistered
  obs, _ = ours.reset(seed=3)
  ts = dm.reset()
  obs_shimmy, _ = shimmed.reset(seed=3)
  rng = np.random.default_rng(0)
  for step in range(15):
    for key in ts.observation:
      np.testing.assert_array_equal(obs[key], ts.observation[key], err_msg=f'{key} {step}')
      np.testing.assert_array_equal(obs_shimmy[key], ts.observation[key])
    action = ours.action_space.sample() if step else np.zeros(14)
    action[3:] = rng.random(11) < 0.2
    obs, reward, *_ = ours.step(action)
    ts = dm.step(action)
    obs_shimmy, reward_shimmy, *_ = shimmed.step(action)
    assert reward == ts.reward == reward_shimmy


def test_finished_wall_terminates_and_time_limit_truncates():
  env = gym_env.DiscoTechEnv(task_kwargs=dict(finished_wall(1), random=0))
  env.reset()
  assert env.step(np.zeros(14))[1:4] == (1.0, True, False)
  with pytest.raises(RuntimeError, match=r'call reset\(\)'):
    env.step(np.zeros(14))
  env = gym_env.DiscoTechEnv(task_kwargs=SMALL, environment_kwargs={'time_limit': 0.25})
  env.reset()
  ends = [env.step(np.zeros(14))[2:4] for _ in range(5)]
  assert ends == [(False, False)] * 4 + [(False, True)]


def test_task_seed_kept_until_reset_reseeds():
  a, b = (gym_env.DiscoTechEnv(task_kwargs=dict(SMALL, random=7)) for _ in range(2))
  first = a.reset()[0]['vision']
  np.testing.assert_array_equal(first, b.reset()[0]['vision'])
  seeded = a.reset(seed=11)[0]['vision']
  assert not np.array_equal(seeded, first)
  np.testing.assert_array_equal(b.reset(seed=11)[0]['vision'], seeded)
  np.testing.assert_array_equal(a.reset()[0]['vision'], b.reset()[0]['vision'])


def test_bad_arguments_say_what_is_wrong():
  with pytest.raises(ValueError, match="task 'wall' has 2 agents: use vimaxson_mj.environments.adapters.pettingzoo_env"):
    gym_env.DiscoTechEnv('wall')
  with pytest.raises(ValueError, match="render_mode must be one of \\['rgb_array'\\]"):
    gym_env.DiscoTechEnv(render_mode='human')
