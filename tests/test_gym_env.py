"""The single-agent tasks as Gymnasium environments: registered ids, gymnasium's checker,
the spaces SB3 and CleanRL take, the same observations as the dm_control form and
shimmy's wrapper, info, episode ends, seeds, pickling and copying, frames."""

import vimaxson_mj  # noqa: F401

import copy
import os
import pickle
import subprocess
import sys
import warnings

import cloudpickle
import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from shimmy import dm_control_compatibility

from rl_scenes import finished_wall
from rl_scenes import small_forage
from rl_scenes import small_wall
from vimaxson_mj import contract
from vimaxson_mj.environments.adapters import gym_env
from vimaxson_mj.environments.adapters import wrapping
from vimaxson_mj.environments import suite
from vimaxson_mj.environments import render

SMALL = {'random': 0, 'layout': small_wall(1)}
FORAGE = {'random': 0, 'layout': small_forage(1)}
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _check(env, *allowed):
  """gymnasium's checker with its warnings errors (but the `allowed` messages)."""
  with warnings.catch_warnings():
    warnings.simplefilter('error')
    for message in allowed:
      warnings.filterwarnings('ignore', message=f'.*{message}')
    check_env(env)


@pytest.fixture(scope='module')
def small_env():
  """A reset WallSoloDense environment of the small arena, agent camera frames."""
  env = gymnasium.make('vimaxson/WallSoloDense-v0', task_kwargs=SMALL, render_mode='rgb_array',
                       width=40, height=30, camera='agent')
  env.reset(seed=0)
  return env


@pytest.mark.parametrize('env_id,task_kwargs,render', [
    ('vimaxson/WallSolo-v0', SMALL, False), ('vimaxson/WallSoloDense-v0', SMALL, True),
    ('vimaxson/Forage-v0', FORAGE, False), ('vimaxson/ForageDense-v0', FORAGE, True)])
def test_each_registered_env_passes_gymnasiums_checker_with_no_warning(env_id, task_kwargs,
                                                                       render):
  """Rendering is checked on the dense pair only (its check builds one environment per
  render mode); the sparse pair's frames come from the same code."""
  env = gymnasium.make(env_id, render_mode='rgb_array', task_kwargs=task_kwargs,
                       environment_kwargs={'time_limit': 1.0})
  assert env.spec.max_episode_steps == wrapping.EPISODE_STEPS
  with warnings.catch_warnings():
    warnings.simplefilter('error')
    check_env(env.unwrapped, skip_render_check=not render)
  env.reset(seed=1)
  frame = env.render()
  assert frame.shape == (320, 320, 3) and frame.dtype == np.uint8 and frame.std() > 0
  env.close()


def test_the_spaces_sb3_checks_float32_flat_box_and_a_symmetric_normalised_action(small_env):
  obs_space, act_space = small_env.observation_space, small_env.action_space
  assert isinstance(obs_space, gymnasium.spaces.Box) and len(obs_space.shape) == 1
  assert obs_space.dtype == np.float32 and act_space.dtype == np.float32
  assert np.all(obs_space.low == 0) and np.all(obs_space.high == 1)
  assert np.all(act_space.low == -1) and np.all(act_space.high == 1)
  obs, info = small_env.reset(seed=0)
  assert obs.dtype == np.float32 and obs_space.contains(obs)
  assert set(info) == {'reward_laid', 'reward_shaping', 'is_success'}
  spec = small_env.unwrapped.dm_env.observation_spec()
  boxes = wrapping.observation_space(spec, 'dict').spaces
  assert sorted(boxes) == sorted(contract.OBSERVATION_KEYS)
  assert all(b.dtype == np.float32 for b in boxes.values())
  layout = small_env.unwrapped.observation_layout()
  assert [key for key, _, _ in layout] == list(contract.OBSERVATION_KEYS)
  assert layout[-1][1].stop == obs_space.shape[0]


def test_the_action_maps_onto_the_tasks_motion_limits_and_triggers_fire_above_zero(small_env):
  env = small_env.unwrapped
  maximum = env.dm_env.action_spec().maximum
  low = env.task_action(-np.ones(14))
  np.testing.assert_array_equal(low, np.zeros(14))
  high = env.task_action(np.ones(14))
  np.testing.assert_array_equal(high, maximum)
  mid = env.task_action(np.r_[np.zeros(3), [0.0, 1e-6, -1e-6] * 3, 0.0, 0.5])
  np.testing.assert_array_equal(mid[:3], maximum[:3] / 2)
  np.testing.assert_array_equal(mid[3:], [0, 1, 0] * 3 + [0, 1])


def test_same_observations_as_the_dm_control_form_and_shimmys_wrapper():
  ours = gym_env.DiscoTechEnv(task_kwargs=dict(SMALL, random=3))
  dm = suite.load('discotech', 'wall_solo', task_kwargs=dict(SMALL, random=3))
  shimmed = dm_control_compatibility.DmControlCompatibilityV0(
      suite.load('discotech', 'wall_solo', task_kwargs=dict(SMALL, random=3)))
  _check(shimmed, 'Not able to test alternative render modes',   # shimmy's own spaces
         'symmetric and normalized space')
  obs, _ = ours.reset(seed=3)
  ts = dm.reset()
  obs_shimmy, _ = shimmed.reset(seed=3)
  layout = ours.observation_layout()
  rng = np.random.default_rng(0)
  for step in range(15):
    as_dict = wrapping.observation(ts.observation, 'dict')
    for key, where, shape in layout:
      value = ts.observation[key]
      np.testing.assert_array_equal(obs[where].reshape(shape), value.astype(np.float32),
                                    err_msg=f'{key} {step}')
      np.testing.assert_array_equal(as_dict[key], obs[where].reshape(shape))
      np.testing.assert_array_equal(obs_shimmy[key], value)
    action = rng.uniform(-1, 1, 14).astype(np.float32)
    obs, reward, *_ = ours.step(action)
    ts = dm.step(ours.task_action(action))
    obs_shimmy, reward_shimmy, *_ = shimmed.step(ours.task_action(action))
    assert reward == ts.reward == reward_shimmy


def test_dense_variants_pay_their_terms_and_the_sparse_reward_unchanged():
  """The dense wall's reward is its terms' sum; under the same actions the sparse and
  dense tasks' observations are the same (shaping reads the world, never acts)."""
  sparse = gym_env.DiscoTechEnv('wall_solo', task_kwargs=dict(SMALL, random=5))
  dense = gym_env.DiscoTechEnv('wall_solo_dense', task_kwargs=dict(SMALL, random=5))
  a, _ = sparse.reset()
  b, _ = dense.reset()
  rng = np.random.default_rng(2)
  shaping = []
  for _ in range(40):
    action = rng.uniform(-1, 1, 14)
    a, ra, *_, ia = sparse.step(action)
    b, rb, *_, ib = dense.step(action)
    np.testing.assert_array_equal(a, b)
    assert ra == ia['reward_laid'] == ib['reward_laid']
    assert rb == pytest.approx(ib['reward_laid'] + ib['reward_shaping'], abs=1e-12)
    shaping.append(ib['reward_shaping'])
  assert np.count_nonzero(shaping) > 20      # the shaping moves as the agent moves


def test_finished_wall_terminates_with_success_and_time_limit_truncates():
  env = gym_env.DiscoTechEnv(task_kwargs=dict(finished_wall(1), random=0))
  env.reset()
  _, reward, terminated, truncated, info = env.step(-np.ones(14))
  assert (reward, terminated, truncated, info['is_success']) == (1.0, True, False, True)
  with pytest.raises(RuntimeError, match=r'call reset\(\)'):
    env.step(-np.ones(14))
  env = gym_env.DiscoTechEnv(task_kwargs=SMALL, environment_kwargs={'time_limit': 0.25})
  env.reset()
  ends = [env.step(-np.ones(14))[2:4] for _ in range(5)]
  assert ends == [(False, False)] * 4 + [(False, True)]


def test_task_seed_kept_until_reset_reseeds():
  a, b = (gym_env.DiscoTechEnv(task_kwargs=dict(SMALL, random=7)) for _ in range(2))
  first = a.reset()[0]
  np.testing.assert_array_equal(first, b.reset()[0])
  seeded = a.reset(seed=11)[0]
  assert not np.array_equal(seeded, first)
  np.testing.assert_array_equal(b.reset(seed=11)[0], seeded)
  np.testing.assert_array_equal(a.reset()[0], b.reset()[0])


def test_pickle_and_deepcopy_round_trips_rebuild_the_same_environment(small_env):
  small_env.step(small_env.action_space.sample())   # mid-episode: a copy starts afresh
  copiers = {'cloudpickle': lambda e: cloudpickle.loads(cloudpickle.dumps(e)),
             'pickle': lambda e: pickle.loads(pickle.dumps(e)), 'deepcopy': copy.deepcopy}
  rng = np.random.default_rng(0)
  for name, copier in copiers.items():
    twin = copier(small_env)
    assert twin.spec.id == 'vimaxson/WallSoloDense-v0', name
    assert twin.unwrapped is not small_env.unwrapped
    np.testing.assert_array_equal(twin.reset(seed=9)[0], small_env.reset(seed=9)[0])
    for _ in range(5):
      action = rng.uniform(-1, 1, 14)
      ours, theirs = small_env.step(action), twin.step(action)
      np.testing.assert_array_equal(ours[0], theirs[0], err_msg=name)
      assert ours[1:] == theirs[1:], name
    twin.close()


def test_render_sizes_cameras_and_depth(small_env):
  small_env.reset(seed=0)
  frame = small_env.render()
  assert frame.shape == (30, 40, 3) and frame.dtype == np.uint8
  physics = small_env.unwrapped.dm_env.physics
  with render.Renderer(physics, 40, 30) as top_down:
    assert not np.array_equal(frame, top_down.render(physics))   # the agent's camera
  env = gym_env.DiscoTechEnv(task_kwargs=SMALL, render_mode='depth_array', width=64,
                             height=48, camera='perspective')
  env.reset(seed=0)
  depth = env.render()
  assert depth.shape == (48, 64) and depth.dtype == np.float32
  assert 0 < depth.min() < depth.max()
  env.close()


def test_make_by_id_in_a_subprocess_vector_env_with_no_import_of_ours():
  """A fresh interpreter that imports gymnasium only; the workers are spawned (nothing
  inherited from the parent)."""
  code = '''
import gymnasium, sys
envs = gymnasium.make_vec('vimaxson_mj:vimaxson/ForageDense-v0', num_envs=2,
                          vectorization_mode='async', vector_kwargs={'context': 'spawn'},
                          environment_kwargs={'time_limit': 0.5})
assert 'vimaxson_mj' in sys.modules   # imported by make_vec, for the id's module
obs, info = envs.reset(seed=0)
for _ in range(12):
  obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
print(type(envs).__name__, obs.shape, obs.dtype, sorted(k for k in info if not k.startswith('_')))
envs.close()
'''
  env = {k: v for k, v in os.environ.items() if k not in ('MUJOCO_GL', 'VIMAXSON_MJ_GL')}
  out = subprocess.run([sys.executable, '-c', code], cwd=ROOT, env=env, capture_output=True,
                       text=True, timeout=120)
  assert out.returncode == 0, out.stderr[-2000:]
  assert out.stdout.split('\n')[0] == (
      "AsyncVectorEnv (2, 190) float32 ['is_success', 'reward_drink', 'reward_hurt', "
      "'reward_meal', 'reward_shaping']")


def test_bad_arguments_say_what_is_wrong():
  with pytest.raises(ValueError, match="task 'wall' has 2 agents: use vimaxson_mj.environments.adapters.pettingzoo_env"):
    gym_env.DiscoTechEnv('wall')
  with pytest.raises(ValueError, match=r"render_mode must be one of \['rgb_array', 'depth_array'\] or None, got 'human'"):
    gym_env.DiscoTechEnv(render_mode='human')
  with pytest.raises(ValueError, match=r"observation_mode must be one of \['flat', 'dict'\], got 'image'"):
    gym_env.DiscoTechEnv(observation_mode='image')
  with pytest.raises(ValueError, match='render width must be a whole number >= 1, got 0'):
    gym_env.DiscoTechEnv(width=0)
  with pytest.raises(ValueError, match=r"unknown camera 'side': valid are \['top_down', 'perspective', 'agent_0'\]"):
    gym_env.DiscoTechEnv(task_kwargs=SMALL, camera='side')
  with pytest.raises(gymnasium.error.NameNotFound, match='WallSoloo'):
    gymnasium.make('vimaxson/WallSoloo-v0')
