"""The multi-agent tasks as PettingZoo parallel environments: pettingzoo's API test,
shimmy's wrapper, the same observations as the dm_control form, episode ends and seeds."""

import vimaxson_mj  # noqa: F401

import warnings

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test
from shimmy import dm_control_multiagent_compatibility

from rl_scenes import finished_wall
from rl_scenes import small_wall
from vimaxson_mj.environments.adapters import pettingzoo_env
from vimaxson_mj.environments import suite

SMALL = {'random': 0, 'layout': small_wall(2)}
AGENTS = ['agent_0', 'agent_1']


@pytest.mark.parametrize('task,task_kwargs', [
    ('wall', SMALL), ('forage', {'random': 0, 'n_agents': 2})])
def test_passes_pettingzoos_parallel_api_test(task, task_kwargs):
  env = pettingzoo_env.DiscoTechParallelEnv(task, task_kwargs=task_kwargs,
                                            environment_kwargs={'time_limit': 1.0},
                                            render_mode='rgb_array')
  with warnings.catch_warnings():
    warnings.simplefilter('error')
    parallel_api_test(env, num_cycles=30)
  env.reset()
  assert env.render().shape == (320, 320, 3)
  env.close()


def test_same_observations_as_the_dm_control_form_and_shimmys_wrapper():
  ours = pettingzoo_env.DiscoTechParallelEnv(task_kwargs=dict(SMALL, random=3))
  dm = suite.load('discotech', 'wall', task_kwargs=dict(SMALL, random=3))
  shimmed = dm_control_multiagent_compatibility.DmControlMultiAgentCompatibilityV0(
      suite.load('discotech', 'wall', task_kwargs=dict(SMALL, random=3)))
  obs, _ = ours.reset()
  ts = dm.reset()
  obs_shimmy, _ = shimmed.reset(seed=3)    # shimmy's reset(seed=None) draws from entropy
  rng = np.random.default_rng(0)
  for step in range(15):
    for a, agent in enumerate(AGENTS):
      for key, value in ts.observation[a].items():
        np.testing.assert_array_equal(obs[agent][key], value, err_msg=f'{agent} {key} {step}')
        np.testing.assert_array_equal(obs_shimmy[f'player_{a}'][key], value)
    actions = {agent: ours.action_space(agent).sample() for agent in AGENTS}
    for action in actions.values():
      action[3:] = rng.random(11) < 0.2
    obs, rewards, *_ = ours.step(actions)
    ts = dm.step(list(actions.values()))
    obs_shimmy, rewards_shimmy, *_ = shimmed.step(
        {f'player_{a}': actions[agent] for a, agent in enumerate(AGENTS)})
    assert list(rewards.values()) == ts.reward == list(rewards_shimmy.values())


def test_finished_wall_terminates_and_time_limit_truncates():
  env = pettingzoo_env.DiscoTechParallelEnv(task_kwargs=dict(finished_wall(2), random=0))
  env.reset()
  _, rewards, terminations, truncations, _ = env.step({a: np.zeros(14) for a in AGENTS})
  assert rewards == dict.fromkeys(AGENTS, 1.0)
  assert terminations == dict.fromkeys(AGENTS, True)
  assert truncations == dict.fromkeys(AGENTS, False)
  assert env.agents == []
  with pytest.raises(RuntimeError, match=r'call reset\(\)'):
    env.step({a: np.zeros(14) for a in AGENTS})
  env = pettingzoo_env.DiscoTechParallelEnv(task_kwargs=SMALL,
                                            environment_kwargs={'time_limit': 0.1})
  env.reset()
  env.step({a: np.zeros(14) for a in AGENTS})
  _, _, terminations, truncations, _ = env.step({a: np.zeros(14) for a in AGENTS})
  assert terminations == dict.fromkeys(AGENTS, False)
  assert truncations == dict.fromkeys(AGENTS, True)


def test_task_seed_kept_until_reset_reseeds():
  a, b = (pettingzoo_env.DiscoTechParallelEnv(task_kwargs=dict(SMALL, random=7))
          for _ in range(2))
  first = a.reset()[0]['agent_1']['vision']
  np.testing.assert_array_equal(first, b.reset()[0]['agent_1']['vision'])
  seeded = a.reset(seed=11)[0]['agent_1']['vision']
  assert not np.array_equal(seeded, first)
  np.testing.assert_array_equal(b.reset(seed=11)[0]['agent_1']['vision'], seeded)


def test_bad_arguments_say_what_is_wrong():
  with pytest.raises(ValueError, match="task 'wall_solo' has one agent: use vimaxson_mj.environments.adapters.gym_env"):
    pettingzoo_env.DiscoTechParallelEnv('wall_solo')
  env = pettingzoo_env.DiscoTechParallelEnv(task_kwargs=SMALL)
  env.reset()
  with pytest.raises(ValueError, match=r"no action for \['agent_1'\]"):
    env.step({'agent_0': np.zeros(14)})
  with pytest.raises(ValueError, match='seed must be a non-negative int, got -1'):
    env.reset(seed=-1)
