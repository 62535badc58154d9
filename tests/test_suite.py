"""The dm_env contract and suite_test.py's checks for every registered task."""

import vimaxson_mj  # noqa: F401

import copy

import mujoco
import numpy as np
import pytest
from absl.testing import absltest
from absl.testing import parameterized
from dm_control import composer
from dm_control.rl import control
from dm_env import specs
from dm_env import test_utils

from vimaxson_mj.environments import building
from vimaxson_mj import contract
from vimaxson_mj.world.mjcf import names
from vimaxson_mj.world import physics_params
from vimaxson_mj.environments import suite


class ContractTest(test_utils.EnvironmentTestMixin):
  """dm_env's contract, with episodes short enough to reach their end."""

  def make_object_under_test(self):
    return suite.load(self.domain, self.task, task_kwargs={'random': 3},
                      environment_kwargs={'time_limit': 0.5})

  def make_action_sequence(self):
    rng = np.random.default_rng(0)
    for _ in range(40):  # 0.5 s is 10 control steps: this crosses episode ends.
      yield _random_actions(self.environment, rng)


def _contract_case(domain, task):
  name = f'{domain.capitalize()}{task.title().replace("_", "")}ContractTest'
  return type(name, (ContractTest, absltest.TestCase), {'domain': domain, 'task': task})


for _domain, _task in suite.ALL_TASKS:
  globals()[_contract_case(_domain, _task).__name__] = _contract_case(_domain, _task)


def _random_actions(env, rng):
  """Uniform random actions in the task's form (one array, or a list of one per agent)."""
  task = env.task
  return task.in_form(rng.uniform(s.minimum, s.maximum)
                      for s in task.per_agent(env.action_spec()))


def _flat(task, observation):
  """Every agent's observation arrays, concatenated."""
  return np.concatenate([np.ravel(v) for o in task.per_agent(observation)
                         for v in o.values()])


#: The tasks with a scene of their own: a dense task (``*_dense``) is its sparse task's scene,
#: physics and observations with a shaped reward, so the scene's tests below run once per
#: scene; every task, dense ones too, passes the dm_env contract above.
SCENES = tuple((d, t) for d, t in suite.ALL_TASKS if not t.endswith('_dense'))


@pytest.mark.parametrize('domain,task', SCENES)
def test_observations_finite_and_match_spec_and_seeds_lay_out_differently(domain, task):
  """Also (the same reset environment of seed 1): seeds 1 and 2 lay out differently."""
  env = suite.load(domain, task, task_kwargs={'random': 1})
  specs = env.observation_spec()
  ts = env.reset()
  _assert_seed_2_lays_out_differently(env, domain, task)
  rng = np.random.default_rng(1)
  for _ in range(30):
    for obs, spec in zip(env.task.per_agent(ts.observation), env.task.per_agent(specs)):
      assert obs.keys() == spec.keys()
      for key, value in obs.items():
        spec[key].validate(value)
        assert np.all(np.isfinite(value)), key
    ts = env.step(_random_actions(env, rng))


@pytest.mark.parametrize('domain,task', SCENES)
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
  trace = [_flat(env.task, ts.observation)]
  for _ in range(steps):
    ts = env.step(_random_actions(env, rng))
    trace.append(_flat(env.task, ts.observation))
  return np.array(trace), env


@pytest.mark.parametrize('domain,task', SCENES)
def test_same_seed_bit_identical_over_hundreds_of_steps_and_after_a_restore(domain, task):
  """Also: restoring the state of the rolled-out environment replays bit for bit."""
  a, _ = _rollout(domain, task, 7, 300)
  b, env = _rollout(domain, task, 7, 300)
  np.testing.assert_array_equal(a, b)
  _assert_restore_state_with_warmstart_is_bit_identical(env, np.random.default_rng(5))


def _episode(env, rng, steps):
  """Observations and rewards of a reset and `steps` random control steps."""
  ts = env.reset()
  trace = [_flat(env.task, ts.observation)]
  for _ in range(steps):
    ts = env.step(_random_actions(env, rng))
    trace.append(np.r_[_flat(env.task, ts.observation), np.ravel(ts.reward)])
  return trace


@pytest.mark.parametrize('task', ['wall', 'forage'])
def test_later_resets_reuse_the_compiled_model_and_replay_composers_recompiling_ones(task):
  """Without recompiling (the default: no task here changes its MJCF between episodes),
  a second episode is bit-identical to composer's recompiled one, after a first episode
  that changed the model (colours, welds, floor drag or collision bits)."""
  envs = [suite.load('discotech', task, task_kwargs={'random': 4},
                     environment_kwargs=kwargs)
          for kwargs in ({'recompile_mjcf_every_episode': True}, {})]
  traces, physics = [], []
  for env in envs:
    rng = np.random.default_rng(8)
    env.reset()
    model = env.physics.model.ptr
    start = copy.copy(model)
    for _ in range(150):
      env.step(_random_actions(env, rng))
    changed = [f for f in ('geom_rgba', 'dof_damping', 'dof_frictionloss', 'geom_contype')
               if not np.array_equal(getattr(model, f), getattr(start, f))]
    assert changed or env.physics.data.eq_active.any(), 'the first episode changed nothing'
    physics.append(model)
    traces.append((_episode(env, rng, 150), env.physics.data.qpos.copy()))
    physics.append(env.physics.model.ptr)
  assert physics[0] is not physics[1] and physics[2] is physics[3]
  for a, b in zip(traces[0][0], traces[1][0]):
    np.testing.assert_array_equal(a, b)
  np.testing.assert_array_equal(traces[0][1], traces[1][1])


def test_a_task_that_changes_its_mjcf_each_episode_is_recompiled_by_default():
  class Recoloured(building.WallBuilding):
    def initialize_episode_mjcf(self, random_state):
      self.scene.arena.mjcf_model.find('geom', names.FLOOR).rgba = random_state.uniform(size=4)

  env = suite.Environment(Recoloured(), random_state=0)
  env.reset()
  before = env.physics.model.ptr
  env.reset()
  assert suite.changes_mjcf_per_episode(env.task) and env.physics.model.ptr is not before
  assert not suite.changes_mjcf_per_episode(suite.load('discotech', 'wall').task)


def _assert_seed_2_lays_out_differently(env_a, domain, task):
  """Every movable body of the reset `env_a` (seed 1) is elsewhere with seed 2; the fixed
  end markers are where the layout puts them."""
  env_b = suite.load(domain, task, task_kwargs={'random': 2})
  env_b.reset()
  xa = env_a.task.world.positions(env_a.physics)
  xb = env_b.task.world.positions(env_b.physics)
  movable = np.r_[env_a.task.world.movable, np.ones(env_a.task.world.n_agents, bool)]
  assert np.all(np.abs(xa[movable] - xb[movable]).max(axis=1) > 1e-6)
  # Fixed end markers stay where the layout puts them.
  np.testing.assert_array_equal(xa[~movable], xb[~movable])


def _assert_restore_state_with_warmstart_is_bit_identical(env, rng):
  """The same 30 controls from `env`'s integration state (warmstart included), restored
  twice, give bit-identical positions."""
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
  valid = ("valid tasks are \\['forage', 'forage_dense', 'wall', 'wall_dense', 'wall_solo', "
           "'wall_solo_dense', 'wall_survival'\\]")
  with pytest.raises(ValueError, match=valid):
    suite.load('discotech', 'nope')


def test_per_agent_specs_in_soccers_form():
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  assert len(env.action_spec()) == len(env.observation_spec()) == len(env.reward_spec()) == 2
  assert len(suite.load('discotech', 'wall_survival').action_spec()) == 2
  assert len(suite.load('discotech', 'forage', task_kwargs={'n_agents': 3}).action_spec()) == 3
  v = env.task.layout.vocabulary
  assert env.action_spec()[0].shape == (len(v.actions),)
  assert env.action_spec()[0].name.split('\t') == list(v.actions)
  assert env.observation_spec()[0]['vision'].shape == (4 * len(v.sense_types),)


@pytest.mark.parametrize('task', ['wall_solo', 'forage'])
def test_single_agent_tasks_in_dm_controls_single_agent_form(task):
  env = suite.load('discotech', task, task_kwargs={'random': 0})
  v = env.task.layout.vocabulary
  assert isinstance(env.action_spec(), specs.BoundedArray)
  assert env.action_spec().shape == (len(v.actions),)
  assert env.action_spec().name.split('\t') == list(v.actions)
  assert env.reward_spec().shape == ()
  assert set(env.observation_spec()) == set(contract.OBSERVATION_KEYS)
  ts = env.reset()
  assert set(ts.observation) == set(contract.OBSERVATION_KEYS)
  ts = env.step(np.zeros(len(v.actions)))
  assert np.shape(ts.reward) == () and np.isfinite(ts.reward)
  with pytest.raises(ValueError, match=r'one agent: expected one action of shape \(14,\)'):
    env.step([np.zeros(len(v.actions))])


def test_observation_specs_are_bounded_to_zero_one():
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  for spec in env.observation_spec()[0].values():
    assert isinstance(spec, specs.BoundedArray), spec.name
    assert np.all(spec.minimum == 0) and np.all(spec.maximum == 1), spec.name


@pytest.mark.parametrize('time_limit,steps', [(1.5, 30), (0.05, 1), (0.07, 2)])
def test_episode_lasts_exactly_time_limit_over_control_timestep(time_limit, steps):
  # 1.5 s: physics time after 30 steps falls just short of 1.5 (composer alone gives 31).
  env = suite.load('discotech', 'wall_solo', task_kwargs={'random': 0},
                   environment_kwargs={'time_limit': time_limit})
  for _ in range(2):
    ts, count = env.reset(), 0
    while not ts.last():
      ts = env.step(np.zeros(env.action_spec().shape))
      count += 1
    assert count == steps
    assert ts.discount == 1.0          # a time limit truncates: the discount stays 1
  assert env.step(np.zeros(env.action_spec().shape)).first()


def test_default_episode_is_12000_steps():
  assert suite.step_limit(suite.DEFAULT_TIME_LIMIT, 0.05) == 12000
  assert suite.step_limit(float('inf'), 0.05) == float('inf')
  with pytest.raises(ValueError, match='time_limit must be > 0'):
    suite.step_limit(0.0, 0.05)


def test_load_takes_suites_visualize_reward_and_refuses_what_does_not_apply():
  suite.load('discotech', 'wall_solo', visualize_reward=False)
  with pytest.raises(ValueError, match='visualize_reward=True is not supported'):
    suite.load('discotech', 'wall_solo', visualize_reward=True)
  with pytest.raises(ValueError, match=r"\['n_sub_steps'\] do not apply here: valid are"):
    suite.load('discotech', 'wall_solo', environment_kwargs={'n_sub_steps': 2})
  env = suite.load('discotech', 'wall_solo', task_kwargs={'random': 0},
                   environment_kwargs={'fixed_initial_state': True})
  first = env.reset().observation['vision'].copy()
  env.step(np.zeros(env.action_spec().shape))
  np.testing.assert_array_equal(env.reset().observation['vision'], first)


def test_actions_from_any_iterable_in_agent_order():
  a = suite.load('discotech', 'wall', task_kwargs={'random': 5})
  b = suite.load('discotech', 'wall', task_kwargs={'random': 5})
  a.reset(), b.reset()
  rng = np.random.default_rng(0)
  for _ in range(5):
    actions = _random_actions(a, rng)
    ts_a = a.step(actions)
    ts_b = b.step({'player_0': actions[0], 'player_1': actions[1]}.values())
    np.testing.assert_array_equal(_flat(a.task, ts_a.observation),
                                  _flat(b.task, ts_b.observation))
  b.step(iter(actions))
  b.step(np.stack(actions))
  with pytest.raises(ValueError, match=r'agent order, got a dict \(pass its values\(\)\)'):
    b.step({'player_0': actions[0], 'player_1': actions[1]})


def test_agent_rows_are_relative_to_the_observer():
  env = suite.load('discotech', 'forage', task_kwargs={'random': 2, 'n_agents': 3})
  for observer, obs in enumerate(env.reset().observation):
    senses = env.task.world.senses(env.physics)
    order = contract.agent_order(3, observer)
    assert order[0] == observer and sorted(order) == [0, 1, 2]
    assert obs['others_visible'][0] == 1                  # itself, always in view
    for key in contract.AGENT_KEYS:
      np.testing.assert_array_equal(obs[key], getattr(senses, key)[observer][order])
      np.testing.assert_array_equal(contract.to_agent_order(obs, observer)[key],
                                    getattr(senses, key)[observer])
    for agent in range(3):
      assert order[contract.agent_row(3, observer, agent)] == agent


def test_a_diverged_episode_refuses_to_step_until_reset():
  env = suite.load('discotech', 'wall_solo', task_kwargs={'random': 0})
  env.reset()
  zero = np.zeros(env.action_spec().shape)
  env.physics.data.qvel[0] = np.nan
  with pytest.raises(control.PhysicsError, match='physics diverged at control step 1'):
    env.step(zero)
  with pytest.raises(RuntimeError, match=r'diverged at control step 1 .*call reset\(\)'):
    env.step(zero)
  assert env.reset().first()
  assert env.step(zero).mid()


def _composer_rollout(env, steps, seed):
  """Observations and final qpos of `steps` random steps by composer's own `step` and
  observation updater."""
  ts = env.reset()
  env.observe_as_composer()
  rng = np.random.default_rng(seed)
  trace = [_flat(env.task, ts.observation)]
  for _ in range(steps):
    ts = composer.Environment.step(env, _random_actions(env, rng))
    trace.append(_flat(env.task, ts.observation))
  return np.array(trace), env.physics.data.qpos.copy()


@pytest.mark.parametrize('mode', ['dynamic', 'ideal'])
def test_control_step_is_bit_identical_to_composers(mode):
  kwargs = {'random': 2, 'physics_params': physics_params.PhysicsParams(
      mode=mode, sensor_noise=0.1, actuator_noise=0.1)}
  ours = suite.load('discotech', 'wall', task_kwargs=kwargs)
  assert ours.per_substep == (mode == 'ideal')
  ts = ours.reset()
  rng = np.random.default_rng(9)
  trace = [_flat(ours.task, ts.observation)]
  for _ in range(150):
    ts = ours.step(_random_actions(ours, rng))
    trace.append(_flat(ours.task, ts.observation))
  theirs, qpos = _composer_rollout(suite.load('discotech', 'wall', task_kwargs=kwargs),
                                   150, 9)
  np.testing.assert_array_equal(np.array(trace), theirs)
  np.testing.assert_array_equal(ours.physics.data.qpos, qpos)


def test_observables_read_in_one_batch_are_their_own_values():
  """The updater reads the scene's observables in one batch (`agent_observations`); each
  value is the observable's own, a fresh array."""
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  ts = env.reset()
  assert env.observation_updater.plain
  rng = np.random.default_rng(0)
  for _ in range(30):
    last, ts = ts, env.step(_random_actions(env, rng))
  for agent, obs, before in zip(env.task.agents, ts.observation, last.observation):
    assert list(obs) == list(contract.OBSERVATION_KEYS)
    for key, value in obs.items():
      np.testing.assert_array_equal(value, agent.observables.get_observable(key)(env.physics))
      assert value.dtype == np.float64 and value.flags.c_contiguous
      assert not np.shares_memory(value, before[key])


@pytest.mark.parametrize('change', ['disable', 'corrupt'])
def test_an_observable_disabled_or_corrupted_leaves_the_others_batched(change):
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  observable = env.task.agents[1].observables.get_observable('touching')
  if change == 'disable':
    observable.enabled = False
  else:
    observable.corruptor = lambda value, random_state: value + 0.5
  reference = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  ts, ref = env.reset(), reference.reset()
  rng = np.random.default_rng(1)
  for _ in range(10):
    actions = _random_actions(env, rng)
    ts, ref = env.step(actions), reference.step(actions)
  np.testing.assert_array_equal(_flat(env.task, ts.observation[:1]),
                                _flat(reference.task, ref.observation[:1]))
  obs, ref_obs = ts.observation[1], ref.observation[1]
  assert list(obs) == [k for k in ref_obs if change == 'corrupt' or k != 'touching']
  for key, value in obs.items():
    extra = 0.5 if key == 'touching' else 0.0
    np.testing.assert_array_equal(value, ref_obs[key] + extra)


def test_buffered_observables_and_substep_hooks_take_composers_path():
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  env.task.agents[0].observables.get_observable('vision').buffer_size = 3
  calls = []
  env.add_extra_hook('after_substep', lambda physics, random_state: calls.append(1))
  env.reset()
  assert env.per_substep and not env.observation_updater.plain
  ts = env.step(_random_actions(env, np.random.default_rng(0)))
  assert len(calls) == env.task.physics_steps_per_control_step
  assert ts.observation[0]['vision'].shape[0] == 3


def test_a_task_with_its_own_substep_hook_steps_substep_by_substep():
  calls = []

  class Counting(building.WallBuilding):
    def after_substep(self, physics, random_state):
      calls.append(physics.data.time)

  env = suite.Environment(Counting(), time_limit=float('inf'))
  env.reset()
  assert env.per_substep
  env.step([np.zeros(s.shape) for s in env.action_spec()])
  assert len(calls) == env.task.physics_steps_per_control_step


def test_a_jammed_default_wall_still_places_every_disc():
  """Seed 456 jams random placement at red disc 32 (2000 random tries find no room); the
  grid fall-back of `layout.Spawner` finds a free place, and no two discs overlap."""
  env = suite.load('discotech', 'wall', task_kwargs={'random': 456})
  env.reset()
  world = env.task.world
  xy, r = world.positions(env.physics)[:world.n_discs], world.radius[:world.n_discs]
  gap = np.linalg.norm(xy[:, None] - xy[None], axis=-1) - r[:, None] - r[None]
  np.fill_diagonal(gap, np.inf)
  assert gap.min() > 0
