"""The multi-agent tasks as PettingZoo environments: one module per environment,
pettingzoo's API, seed and AEC tests, shimmy's wrapper, the same observations as the
dm_control form, state(), SuperSuit's vector envs, episode ends, seeds and copies."""

import vimaxson_mj  # noqa: F401

import copy
import warnings

import cloudpickle
import numpy as np
import pytest
import supersuit
from pettingzoo.test import api_test
from pettingzoo.test import parallel_api_test
from pettingzoo.test import parallel_seed_test
from shimmy import dm_control_multiagent_compatibility

from rl_scenes import finished_wall
from rl_scenes import small_forage
from rl_scenes import small_wall
from vimaxson_mj.environments.adapters import pettingzoo_env
from vimaxson_mj.environments.adapters import wrapping
from vimaxson_mj.environments.adapters.discotech import forage_dense_v0
from vimaxson_mj.environments.adapters.discotech import wall_dense_v0
from vimaxson_mj.environments.adapters.discotech import wall_v0
from vimaxson_mj.environments import suite

SMALL = {'random': 0, 'layout': small_wall(2)}
SHORT = {'time_limit': 1.0}
AGENTS = ['agent_0', 'agent_1']


@pytest.mark.parametrize('module,task_kwargs', [
    (wall_dense_v0, SMALL), (forage_dense_v0, {'random': 0, 'layout': small_forage(2)})])
def test_passes_pettingzoos_parallel_api_and_seed_tests(module, task_kwargs):
  env = module.parallel_env(task_kwargs=task_kwargs, environment_kwargs=SHORT,
                            render_mode='rgb_array')
  with warnings.catch_warnings():
    warnings.simplefilter('error')
    parallel_api_test(env, num_cycles=30)
  parallel_seed_test(lambda: module.parallel_env(task_kwargs=task_kwargs,
                                                 environment_kwargs=SHORT), num_cycles=10)
  env.reset()
  assert env.render().shape == (320, 320, 3)
  env.close()


def test_the_aec_form_passes_pettingzoos_api_test():
  api_test(wall_v0.env(task_kwargs=SMALL, environment_kwargs={'time_limit': 0.5}),
           num_cycles=5)


def test_state_is_every_agents_flat_observation_for_a_centralised_critic():
  env = wall_dense_v0.parallel_env(task_kwargs=SMALL)
  observations, infos = env.reset(seed=0)
  state = env.state()
  assert state.dtype == np.float32 and env.state_space.contains(state)
  np.testing.assert_array_equal(state, np.concatenate([observations[a] for a in AGENTS]))
  assert set(infos['agent_1']) == {'reward_laid', 'reward_shaping', 'is_success'}


def test_same_observations_as_the_dm_control_form_and_shimmys_wrapper():
  ours = pettingzoo_env.DiscoTechParallelEnv(task_kwargs=dict(SMALL, random=3),
                                             observation_mode='dict')
  dm = suite.load('discotech', 'wall', task_kwargs=dict(SMALL, random=3))
  shimmed = dm_control_multiagent_compatibility.DmControlMultiAgentCompatibilityV0(
      suite.load('discotech', 'wall', task_kwargs=dict(SMALL, random=3)))
  obs, _ = ours.reset()
  ts = dm.reset()
  obs_shimmy, _ = shimmed.reset(seed=3)    # shimmy's reset(seed=None) draws from entropy
  rng = np.random.default_rng(0)
  specs = dm.action_spec()
  for step in range(15):
    for a, agent in enumerate(AGENTS):
      for key, value in ts.observation[a].items():
        np.testing.assert_array_equal(obs[agent][key], value.astype(np.float32),
                                      err_msg=f'{agent} {key} {step}')
        np.testing.assert_array_equal(obs_shimmy[f'player_{a}'][key], value)
    actions = {agent: rng.uniform(-1, 1, 14) for agent in AGENTS}
    task_actions = [wrapping.task_action(actions[agent], s) for agent, s in zip(AGENTS, specs)]
    obs, rewards, *_ = ours.step(actions)
    ts = dm.step(task_actions)
    obs_shimmy, rewards_shimmy, *_ = shimmed.step(
        {f'player_{a}': task_actions[a] for a in range(2)})
    assert list(rewards.values()) == ts.reward == list(rewards_shimmy.values())


def test_supersuits_vector_envs_of_two_copies():
  """pettingzoo_env_to_vec_env_v1 + concat_vec_envs_v1 (2 copies): one row per agent
  and copy; the copies (pickled) are environments of the same arguments, seeded apart."""
  env = wall_dense_v0.parallel_env(task_kwargs=SMALL, environment_kwargs=SHORT)
  vec = supersuit.concat_vec_envs_v1(supersuit.pettingzoo_env_to_vec_env_v1(env), 2,
                                     num_cpus=0, base_class='gymnasium')
  obs, _ = vec.reset(seed=0)
  assert obs.shape == (4, env.observation_space('agent_0').shape[0]) and obs.dtype == np.float32
  assert not np.array_equal(obs[:2], obs[2:])          # SuperSuit seeds copy i with 0 + i
  np.testing.assert_array_equal(vec.reset(seed=0)[0], obs)
  rng = np.random.default_rng(1)
  truncated_at = None
  for step in range(25):                                # crosses an episode end (20 steps)
    obs, rewards, terminated, truncated, infos = vec.step(rng.uniform(-1, 1, (4, 14)))
    assert obs.shape == (4, 301) and rewards.shape == (4,)
    if truncated.all() and truncated_at is None:
      truncated_at = step
  assert truncated_at == 19
  vec.close()


def test_pickle_and_deepcopy_rebuild_the_environment():
  env = wall_dense_v0.parallel_env(task_kwargs=SMALL)
  env.reset(seed=2)
  for twin in (cloudpickle.loads(cloudpickle.dumps(env)), copy.deepcopy(env)):
    assert twin.agents == [] and twin.possible_agents == AGENTS
    a, _ = twin.reset(seed=5)
    b, _ = env.reset(seed=5)
    for agent in AGENTS:
      np.testing.assert_array_equal(a[agent], b[agent])


def test_finished_wall_terminates_and_time_limit_truncates():
  env = pettingzoo_env.DiscoTechParallelEnv(task_kwargs=dict(finished_wall(2), random=0))
  env.reset()
  _, rewards, terminations, truncations, infos = env.step({a: -np.ones(14) for a in AGENTS})
  assert rewards == dict.fromkeys(AGENTS, 1.0)
  assert terminations == dict.fromkeys(AGENTS, True)
  assert truncations == dict.fromkeys(AGENTS, False)
  assert all(infos[a]['is_success'] for a in AGENTS)
  assert env.agents == []
  with pytest.raises(RuntimeError, match=r'call reset\(\)'):
    env.step({a: -np.ones(14) for a in AGENTS})
  env = pettingzoo_env.DiscoTechParallelEnv(task_kwargs=SMALL,
                                            environment_kwargs={'time_limit': 0.1})
  env.reset()
  env.step({a: -np.ones(14) for a in AGENTS})
  _, _, terminations, truncations, _ = env.step({a: -np.ones(14) for a in AGENTS})
  assert terminations == dict.fromkeys(AGENTS, False)
  assert truncations == dict.fromkeys(AGENTS, True)


def test_bad_arguments_say_what_is_wrong():
  with pytest.raises(ValueError, match="task 'wall_solo' has one agent: use vimaxson_mj.environments.adapters.gym_env"):
    pettingzoo_env.DiscoTechParallelEnv('wall_solo')
  with pytest.raises(ValueError, match=r"observation_mode must be one of \['flat', 'dict'\], got 'x'"):
    wall_v0.parallel_env(observation_mode='x')
  with pytest.raises(ValueError, match='render height must be a whole number >= 1, got -3'):
    wall_v0.parallel_env(height=-3)
  env = pettingzoo_env.DiscoTechParallelEnv(task_kwargs=SMALL)
  with pytest.raises(RuntimeError, match=r'no state before the first reset\(\)'):
    env.state()
  env.reset()
  with pytest.raises(ValueError, match=r"no action for \['agent_1'\]"):
    env.step({'agent_0': np.zeros(14)})
  with pytest.raises(ValueError, match='seed must be a non-negative int, got -1'):
    env.reset(seed=-1)
