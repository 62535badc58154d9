"""Saving and loading agents' weights (.npz with node names)."""

import numpy as np
import pytest

import kinematic
import streams
from vimaxson_mj import vocabulary
from vimaxson_mj import brain

V = vocabulary.Vocabulary()


def trained_learner(seed=0):
  """A learner that observed one wall pass and imitated for a few steps."""
  learner = brain.make_learner(V, np.random.default_rng(seed))
  for obs in streams.wall_stream(V):
    learner.act(obs)
  learner.mode = 'imitate'
  world = kinematic.KinematicWorld(V, np.random.default_rng(1), disc_types=('red', 'brown'),
                                   index=1)
  for _ in range(200):
    world.step(learner.act(world.observation()))
  return learner


def test_round_trip_gives_identical_actions(tmp_path):
  """Loaded weights act exactly as the saved ones, from the same (fresh) step state.

  Only weights are stored, not an agent's step state (its wander direction, last
  sensors), so the loaded copy is compared with a fresh agent given the learner's weights
  directly, not with the learner, whose step state differs.
  """
  learner = trained_learner()
  path = tmp_path / 'learner.npz'
  learner.save(path)
  copy = brain.make_learner(V, np.random.default_rng(99), mode='imitate')
  assert not np.array_equal(copy.networks.policy.weights, learner.networks.policy.weights)
  copy.load(path)
  for name in ('policy', 'value', 'interaction', 'sequence'):
    np.testing.assert_array_equal(getattr(copy.networks, name).weights,
                                  getattr(learner.networks, name).weights)
  direct = brain.make_learner(V, np.random.default_rng(6), mode='perform')
  for name in ('policy', 'value', 'interaction', 'sequence'):
    getattr(direct.networks, name).weights[...] = getattr(learner.networks, name).weights
  copy.mode = 'perform'
  direct.rng, copy.rng = np.random.default_rng(5), np.random.default_rng(5)
  world = kinematic.KinematicWorld(V, np.random.default_rng(2), disc_types=('red', 'brown'),
                                   index=1)
  for _ in range(100):
    obs = world.observation()
    a, b = direct.act(obs), copy.act(obs)
    np.testing.assert_array_equal(a, b)
    world.step(a)


def test_several_agents_in_one_file(tmp_path):
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0))
  learner = trained_learner()
  brain.save(tmp_path / 'both.npz', {'teacher': teacher, 'learner': learner})
  teacher2 = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(1))
  teacher2.networks.policy.weights[:] = 0
  learner2 = brain.make_learner(V, np.random.default_rng(3))
  brain.load(tmp_path / 'both.npz', {'teacher': teacher2, 'learner': learner2})
  np.testing.assert_array_equal(teacher2.networks.policy.weights,
                                teacher.networks.policy.weights)
  assert learner2.networks.sequence.nonzero() == learner.networks.sequence.nonzero()
  with pytest.raises(ValueError, match=r"agent 'pupil'.*\['learner', 'teacher'\]"):
    brain.load(tmp_path / 'both.npz', {'pupil': learner2})


def test_loading_mismatched_names_or_shapes_says_which(tmp_path):
  path = tmp_path / 'learner.npz'
  trained_learner().save(path)
  bigger = brain.make_learner(V, np.random.default_rng(0), n_unused=9)
  with pytest.raises(ValueError, match=r'policy goals: the file has 12 nodes, the agent 13'):
    bigger.load(path)
  other = brain.make_learner(vocabulary.Vocabulary(palette=('red', 'blue', 'brown', 'green',
                                                            'yellow')),
                             np.random.default_rng(0))
  with pytest.raises(ValueError, match=r"policy sensors: node 4 is 'BDL' in the file but "
                                       r"'UDL' in the agent"):
    other.load(path)
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0))
  with pytest.raises(ValueError, match='goals'):
    teacher.load(path)
  # a failed load changes nothing
  before = bigger.networks.policy.weights.copy()
  with pytest.raises(ValueError):
    bigger.load(path)
  np.testing.assert_array_equal(bigger.networks.policy.weights, before)


def test_tampered_shape_is_reported(tmp_path):
  path = tmp_path / 'learner.npz'
  learner = brain.make_learner(V, np.random.default_rng(0))
  learner.save(path)
  data = dict(np.load(path))
  data['agent.value'] = data['agent.value'][:, :5]
  np.savez(path, **data)
  with pytest.raises(ValueError, match=r'value weights have shape \(12, 5\).*\(12, 36\)'):
    learner.load(path)
