"""The control step's Python fast paths (the speed work's fifth round) against the numpy
formulas they replace: the same values, bit for bit, on random cases with ties, zeros and
NaNs."""

import vimaxson_mj  # noqa: F401

import numpy as np
import pytest
from dm_control.rl import control

from vimaxson_mj.world.senses import synthesis as senses
from vimaxson_mj.environments import stepping
from vimaxson_mj.environments import suite
from vimaxson_mj import ufuncs
from vimaxson_mj.brain.innate import arbitration


def _in_control(goals, n_drives):
  """`arbitration.in_control` in numpy (the release before)."""
  top = goals.max()
  if n_drives and goals[:n_drives].max() >= top > 0:
    return int(goals[:n_drives].argmax())
  return len(goals) - 1 - int(goals[::-1].argmax())


def _drive_goals(levels, urgent):
  """`arbitration.drive_goals` in numpy (the release before)."""
  with np.errstate(divide='ignore', invalid='ignore'):
    out = np.divide(levels, urgent)
  np.minimum(out, 1.0, out=out)
  out[levels < arbitration.DRIVE_FELT] = 0.0
  return out


def _tactile(contact_object, n_discs, held, types, n_types):
  """`senses.tactile` as the contact matrix's rows times the types' one-hot (before)."""
  touch = senses.contact_matrix(np.array(contact_object, dtype=int).reshape(-1, 2),
                                len(types))
  onehot = np.eye(n_types)[types]
  rows = touch[n_discs:n_discs + len(held)].astype(float)
  holding, carry_bump = np.zeros((len(held), n_types)), np.zeros((len(held), n_types))
  for agent, disc in enumerate(held.tolist()):
    if disc >= 0:
      rows[agent, disc] = 0.0
      holding[agent, types[disc]] = 1.0
      bump = touch[disc].astype(float)
      bump[n_discs + agent] = 0.0
      carry_bump[agent] = np.minimum(bump @ onehot, 1.0)
  return np.minimum(rows @ onehot, 1.0), holding, carry_bump


def _same(a, b):
  """Whether two arrays hold the same bits in the same shape and dtype."""
  a, b = np.asarray(a), np.asarray(b)
  return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def test_goal_in_control_and_drive_goals_as_numpy():
  rng = np.random.default_rng(0)
  for _ in range(3000):
    goals = np.round(rng.uniform(-0.2, 1.2, rng.integers(1, 12)), 1)
    if rng.random() < 0.1:
      goals[rng.integers(len(goals))] = np.nan
    n_drives = int(rng.integers(0, min(4, len(goals)) + 1))
    assert arbitration.in_control(goals, n_drives) == _in_control(goals, n_drives)
    levels = np.round(rng.uniform(0, 1, 3), 2)
    if rng.random() < 0.1:
      levels[rng.integers(3)] = np.nan
    urgent = float(rng.choice([0.6, 0.3, 1.0, 0.0]))
    with np.errstate(divide='ignore', invalid='ignore'):
      got = arbitration.drive_goals(levels, urgent, np.zeros(3))
    assert _same(got, _drive_goals(levels, urgent))


def test_tactile_senses_as_the_contact_matrix_formula():
  rng = np.random.default_rng(1)
  for _ in range(2000):
    n_discs, n_agents, n_types = int(rng.integers(1, 8)), int(rng.integers(1, 4)), 5
    m = n_discs + n_agents
    pairs = rng.integers(-1, m, (int(rng.integers(0, 10)), 2)).tolist()
    types = rng.integers(0, n_types, m)
    held = np.where(rng.random(n_agents) < 0.5, rng.integers(0, n_discs, n_agents), -1)
    got = senses.tactile(pairs, n_discs, held, types, n_types)
    want = _tactile(pairs, n_discs, held, types, n_types)
    assert all(_same(g, w) for g, w in zip(got, want))


def test_ufuncs_any_and_max_as_the_methods():
  rng = np.random.default_rng(2)
  for _ in range(500):
    x = np.where(rng.random(7) < 0.7, 0.0, rng.normal(size=7))
    if rng.random() < 0.2:
      x[rng.integers(7)] = np.nan
    assert ufuncs.any_of(x) == bool(x.any()) and ufuncs.any_of(x > 0) == bool((x > 0).any())
    assert _same(ufuncs.max_of(x), x.max())


def test_physics_step_is_dm_controls_step():
  a = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  b = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  a.reset(), b.reset()
  rng = np.random.default_rng(3)
  for _ in range(20):
    ctrl = rng.uniform(-1, 1, a.physics.model.nu)
    a.physics.data.ctrl[:] = b.physics.data.ctrl[:] = ctrl
    stepping.physics_step(a.physics, 10)
    b.physics.step(10)
  assert _same(a.physics.data.qpos, b.physics.data.qpos)
  assert _same(a.physics.data.qvel, b.physics.data.qvel)
  a.physics.data.qvel[0] = b.physics.data.qvel[0] = np.nan
  with pytest.raises(control.PhysicsError) as ours:
    stepping.physics_step(a.physics, 10)
  with pytest.raises(control.PhysicsError) as theirs:
    b.physics.step(10)
  assert str(ours.value) == str(theirs.value)
  assert str(ours.value).startswith('Physics state is invalid. Warning(s) raised: mjWARN_')
  with a.physics.suppress_physics_errors():
    stepping.physics_step(a.physics, 10)               # logged, not raised
