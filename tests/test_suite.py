"""The dm_env contract and suite_test.py's checks for every registered task."""

import vimaxson_mj  # noqa: F401

import mujoco
import numpy as np
import pytest
from absl.testing import absltest
from absl.testing import parameterized
from dm_env import test_utils

from vimaxson_mj import suite


class ContractTest(test_utils.EnvironmentTestMixin):
  """dm_env's contract, with episodes short enough to reach their end."""

  def make_object_under_test(self):
    return suite.load(self.domain, self.task, task_kwargs={'random': 3},
                      environment_kwargs={'time_limit': 0.5})

  def make_action_sequence(self):
    spec = self.environment.action_spec()
    rng = np.random.default_rng(0)
    for _ in range(40):  # 0.5 s is 10 control steps: this crosses episode ends.
      yield [rng.uniform(s.minimum, s.maximum) for s in spec]


def _contract_case(domain, task):
  name = f'{domain.capitalize()}{task.title().replace("_", "")}ContractTest'
  return type(name, (ContractTest, absltest.TestCase), {'domain': domain, 'task': task})


for _domain, _task in suite.ALL_TASKS:
  globals()[_contract_case(_domain, _task).__name__] = _contract_case(_domain, _task)


def _random_actions(env, rng):
  return [rng.uniform(s.minimum, s.maximum) for s in env.action_spec()]


@pytest.mark.parametrize('domain,task', suite.ALL_TASKS)
def test_observations_finite_and_match_spec(domain, task):
  env = suite.load(domain, task, task_kwargs={'random': 1})
  specs = env.observation_spec()
  ts = env.reset()
  rng = np.random.default_rng(1)
  for _ in range(30):
    for obs, spec in zip(ts.observation, specs):
      assert obs.keys() == spec.keys()
      for key, value in obs.items():
        spec[key].validate(value)
        assert np.all(np.isfinite(value)), key
    ts = env.step(_random_actions(env, rng))


@pytest.mark.parametrize('domain,task', suite.ALL_TASKS)
def test_every_element_named_and_two_cameras(domain, task):
  env = suite.load(domain, task, task_kwargs={'random': 0})
  model = env.physics.model.ptr
  kinds = {'body': mujoco.mjtObj.mjOBJ_BODY, 'geom': mujoco.mjtObj.mjOBJ_GEOM,
           'joint': mujoco.mjtObj.mjOBJ_JOINT, 'actuator': mujoco.mjtObj.mjOBJ_ACTUATOR,
           'site': mujoco.mjtObj.mjOBJ_SITE, 'camera': mujoco.mjtObj.mjOBJ_CAMERA,
           'equality': mujoco.mjtObj.mjOBJ_EQUALITY, 'light': mujoco.mjtObj.mjOBJ_LIGHT}
  counts = {'body': model.nbody, 'geom': model.ngeom, 'joint': model.njnt,
            'actuator': model.nu, 'site': model.nsite, 'camera': model.ncam,
            'equality': model.neq, 'light': model.nlight}
  for kind, obj in kinds.items():
    start = 1 if kind == 'body' else 0  # body 0 is MuJoCo's world.
    for i in range(start, counts[kind]):
      assert mujoco.mj_id2name(model, obj, i), f'unnamed {kind} {i}'
  assert model.ncam >= 2


def _rollout(domain, task, seed, steps):
  env = suite.load(domain, task, task_kwargs={'random': seed})
  ts = env.reset()
  rng = np.random.default_rng(123)
  trace = [np.concatenate([np.ravel(v) for o in ts.observation for v in o.values()])]
  for _ in range(steps):
    ts = env.step(_random_actions(env, rng))
    trace.append(np.concatenate([np.ravel(v) for o in ts.observation for v in o.values()]))
  return np.array(trace), env


@pytest.mark.parametrize('domain,task', suite.ALL_TASKS)
def test_same_seed_bit_identical_over_hundreds_of_steps(domain, task):
  a, _ = _rollout(domain, task, 7, 300)
  b, _ = _rollout(domain, task, 7, 300)
  np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize('domain,task', suite.ALL_TASKS)
def test_different_seeds_give_different_layouts(domain, task):
  env_a = suite.load(domain, task, task_kwargs={'random': 1})
  env_b = suite.load(domain, task, task_kwargs={'random': 2})
  env_a.reset(), env_b.reset()
  xa = env_a.task.world.positions(env_a.physics)
  xb = env_b.task.world.positions(env_b.physics)
  movable = np.r_[env_a.task.world.movable, np.ones(env_a.task.world.n_agents, bool)]
  assert np.all(np.abs(xa[movable] - xb[movable]).max(axis=1) > 1e-6)
  # Fixed end markers stay where the layout puts them.
  np.testing.assert_array_equal(xa[~movable], xb[~movable])


@pytest.mark.parametrize('domain,task', suite.ALL_TASKS)
def test_restore_state_with_warmstart_is_bit_identical(domain, task):
  env = suite.load(domain, task, task_kwargs={'random': 4})
  env.reset()
  rng = np.random.default_rng(5)
  for _ in range(20):
    env.step(_random_actions(env, rng))
  physics = env.physics
  spec = mujoco.mjtState.mjSTATE_INTEGRATION
  size = mujoco.mj_stateSize(physics.model.ptr, spec)
  state = np.empty(size)
  mujoco.mj_getState(physics.model.ptr, physics.data.ptr, state, spec)
  ctrl = [rng.uniform(0, 1, 3) for _ in range(30)]
  runs = []
  for _ in range(2):
    mujoco.mj_setState(physics.model.ptr, physics.data.ptr, state, spec)
    physics.forward()  # dm_control steps assume derived quantities are current.
    out = []
    for c in ctrl:
      physics.data.ctrl[:3] = c
      physics.step()
      out.append(physics.data.qpos.copy())
    runs.append(np.array(out))
  np.testing.assert_array_equal(runs[0], runs[1])


def test_unknown_names_raise_with_valid_ones():
  with pytest.raises(ValueError, match="valid domains are \\['discotech'\\]"):
    suite.load('nope', 'wall')
  valid = "valid tasks are \\['forage', 'wall', 'wall_solo', 'wall_survival'\\]"
  with pytest.raises(ValueError, match=valid):
    suite.load('discotech', 'nope')


def test_per_agent_specs():
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  assert len(env.action_spec()) == 2
  assert len(env.observation_spec()) == 2
  for task, n_agents in (('wall_solo', 1), ('wall_survival', 2), ('forage', 1)):
    assert len(suite.load('discotech', task).action_spec()) == n_agents, task
  v = env.task.layout.vocabulary
  assert env.action_spec()[0].shape == (len(v.actions),)
  assert env.observation_spec()[0]['vision'].shape == (4 * len(v.sense_types),)
