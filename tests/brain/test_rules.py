"""Each learning rule and innate network against small hand-computed cases."""

import numpy as np
import pytest

from vimaxson_mj import vocabulary
from vimaxson_mj.brain.networks import detection
from vimaxson_mj.brain import nodes
from vimaxson_mj.brain.networks import policy
from vimaxson_mj.brain.networks import sequence
from vimaxson_mj.brain.networks import value
from vimaxson_mj.brain import vicarious

V = vocabulary.Vocabulary()
NODES = nodes.Nodes(V)


# -- Policy (section 3) ---------------------------------------------------------------

def test_reinforcement_sign_rules():
  # sensor:    0 up, V+   1 down, V+   2 up, V-   3 down, V-   4 up, V=0
  prev = np.array([0.2, 0.5, 0.4, 0.6, 0.1])
  now = np.array([0.3, 0.25, 0.6, 0.5, 0.9])
  v = np.array([1.0, 1.0, -1.0, -1.0, 0.0])
  r = policy.reinforcement(v, prev, now, np.zeros(5))
  np.testing.assert_allclose(r, [0.1, -0.25, -0.2, 0.1, 0.0])


def test_reinforcement_ignores_sensors_that_saw_nothing_on_either_step():
  prev = np.array([0.0, 0.9, 0.5])
  now = np.array([0.8, 0.0, 0.7])           # appears, disappears (midline crossing), moves
  r = policy.reinforcement(np.ones(3), prev, now, np.zeros(3))
  np.testing.assert_allclose(r, [0.0, 0.0, 0.2])


def test_reinforcement_uses_only_the_sign_of_the_value_weight():
  prev, now = np.array([0.2, 0.2]), np.array([0.4, 0.4])
  r = policy.reinforcement(np.array([0.3, -0.01]), prev, now, np.zeros(2))
  np.testing.assert_allclose(r, [0.2, -0.2])


def test_policy_learning_changes_only_the_goal_and_output_column_and_clips():
  w = np.full((3, 2, 3), 0.05)
  r = np.array([0.1, -0.2, 0.5])
  policy.policy_learning(w, r, goal=1, output=2, rate=1.5)
  expected = np.full((3, 2, 3), 0.05)
  expected[:, 1, 2] = [0.05 + 0.15, 0.05 - 0.3, 0.05 + 0.75]
  np.testing.assert_allclose(w, expected)
  policy.policy_learning(w, r, goal=1, output=2, rate=1.5)
  np.testing.assert_allclose(w[:, 1, 2], [0.35, -0.55, 1.0])     # 1.55 clipped to 1
  policy.policy_learning(w, -4 * r, goal=1, output=2, rate=1.5)
  np.testing.assert_allclose(w[:, 1, 2], [-0.25, 0.65, -1.0])


def test_bilateral_learning_changes_the_mirror_image_too():
  # two sense types (8 sensors): DL AL DR AR of each; outputs TL TR MF.
  mirror = policy.mirror_sensors(8)
  np.testing.assert_array_equal(mirror, [2, 3, 0, 1, 6, 7, 4, 5])
  r = np.array([0.1, 0.2, 0.0, -0.3, 0.0, 0.0, 0.4, 0.0])
  w = np.zeros((8, 2, 3))
  policy.policy_learning(w, r, goal=0, output=0, rate=1.0, mirror=mirror)   # Turn_Left
  np.testing.assert_allclose(w[:, 0, 0], r)
  np.testing.assert_allclose(w[:, 0, 1], r[mirror])      # RDR -> TR gets RDL -> TL's change
  assert not w[:, 1].any() and not w[:, 0, 2].any()
  w[:] = 0
  policy.policy_learning(w, r, goal=1, output=2, rate=1.0, mirror=mirror)   # Move_Forward
  np.testing.assert_allclose(w[:, 1, 2], r + r[mirror])  # its own mirror: both changes
  policy.policy_learning(w, 10 * r, goal=1, output=2, rate=1.0, mirror=mirror)
  assert np.abs(w).max() == 1.0                          # clipped on both columns
  with pytest.raises(ValueError, match='4 sensors per sense type'):
    policy.mirror_sensors(6)


def test_bilateral_learning_keeps_mirror_symmetric_weights_symmetric():
  rng = np.random.default_rng(0)
  mirror = policy.mirror_sensors(8)
  w = np.zeros((8, 1, 3))
  for _ in range(200):
    policy.policy_learning(w, rng.normal(0, 0.1, 8), 0, int(rng.integers(3)), 1.0, mirror)
  np.testing.assert_allclose(w[mirror][:, :, [1, 0, 2]], w)


def test_policy_forward_is_equation_1():
  p = policy.Policy(NODES, np.random.default_rng(0).uniform(-1, 1, (
      len(NODES.sensors), len(NODES.goals), 3)))
  i = np.random.default_rng(1).random(len(NODES.sensors))
  for g in (np.eye(len(NODES.goals))[5] * 0.7, np.random.default_rng(2).random(len(NODES.goals))):
    expected = np.array([sum(i[a] * g[b] * p.weights[a, b, o] for a in range(len(i))
                             for b in range(len(g))) for o in range(3)])
    np.testing.assert_allclose(p.forward(i, g), expected)


def test_figure8_numbering():
  p = policy.Policy(NODES)
  for k, (sensor, output) in enumerate(
      [(s, o) for o in ('Turn_Left', 'Move_Forward', 'Turn_Right')
       for s in ('BAL', 'BDL', 'BAR', 'BDR')]):
    p.set(sensor, 'g1', output, k + 1)
  np.testing.assert_array_equal(p.figure8('g1', 'brown'), np.arange(1, 13))
  assert policy.Policy.figure8_labels()[10] == '10: BAR->TR'


# -- Value (section 3) ----------------------------------------------------------------

def test_value_learning_sets_positive_when_the_goal_falls_and_negative_when_it_rises():
  w = np.zeros((4, 8))
  mask = value.sensor_mask([0.0, 1.0])                  # second type: sensors 4..7
  assert value.value_learning(w, 2, -0.5, mask)
  np.testing.assert_array_equal(w[2], [0, 0, 0, 0, 1, 1, 1, 1])
  assert value.value_learning(w, 2, 0.3, mask)
  np.testing.assert_array_equal(w[2], [0, 0, 0, 0, -1, -1, -1, -1])
  assert value.value_learning(w, 0, 0.2, value.sensor_mask([1.0, 0.0]))
  np.testing.assert_array_equal(w[0], [-1, -1, -1, -1, 0, 0, 0, 0])
  assert np.count_nonzero(w) == 8


def test_value_learning_ignores_small_changes_and_missing_objects():
  w = np.zeros((2, 8))
  assert not value.value_learning(w, 0, -0.05, value.sensor_mask([1, 1]))
  assert not value.value_learning(w, 0, -0.9, value.sensor_mask([0, 0]))
  assert not w.any()


# -- Algorithm 1 ----------------------------------------------------------------------

def test_sequence_learning_steps_3_and_4():
  s, wa = np.zeros((3, 4)), np.full((3, 2), 0.7)
  g_prev, g_now = np.array([0, 1.0, 0, 0.5]), np.array([0, 0, 0, 0.5])
  d_prev, d_now = np.array([1.0, 0, 0]), np.array([0, 0, 1.0])
  sequence.sequence_learning(s, wa, g_prev, g_now, d_prev, d_now, np.array([1.0, 0.0]))
  expected_s = np.zeros((3, 4))
  expected_s[0, 1] = 1.0              # the detection node that fell -> the goal that fell
  np.testing.assert_array_equal(s, expected_s)
  np.testing.assert_array_equal(wa, [[0.7, 0.7], [0.7, 0.7], [1.0, 0.0]])  # row set to A


def test_sequence_learning_sets_the_size_of_the_goal_fall():
  s, wa = np.zeros((2, 2)), np.zeros((2, 1))
  sequence.sequence_learning(s, wa, np.array([0.8, 0]), np.array([0.2, 0]),
                             np.array([0, 1.0]), np.array([1.0, 0]), np.array([1.0]))
  np.testing.assert_allclose(s, [[0, 0], [0.6, 0]])
  np.testing.assert_array_equal(wa, [[1.0], [0.0]])


def test_detection_history_keeps_the_state_before_the_last_change():
  h = sequence.DetectionHistory()
  assert not h.complete()
  for state in (0, 0, 1, 1, 1):
    h.update(state)
  assert (h.previous, h.current) == (0, 1) and h.complete()
  h.update(2)
  assert (h.previous, h.current) == (1, 2)
  h.update(sequence.UNKNOWN)
  assert (h.previous, h.current) == (sequence.UNKNOWN, sequence.UNKNOWN)
  h.update(2)
  assert not h.complete()


def test_goal_selection_is_random_from_the_unused_pool_and_reproducible():
  learners = [sequence.SequenceLearner(NODES) for _ in range(2)]
  s, v = np.zeros((len(NODES.detection), len(NODES.goals))), np.zeros((len(NODES.goals), 36))
  bank = set(range(4, 12))
  picks = []
  for learner in learners:
    rng = np.random.default_rng(7)
    order = []
    for _ in range(8):
      g = learner.select(rng, s, v)
      learner.consumed[g] = True
      order.append(g)
    assert set(order) == bank                 # every un-used node once, no other goal
    assert learner.select(rng, s, v) is None and learner.exhausted
    picks.append(order)
  assert picks[0] == picks[1]
  assert picks[0] != sorted(picks[0])         # not simply in order


def test_goal_pool_excludes_nodes_with_weights():
  learner = sequence.SequenceLearner(NODES)
  s, v = np.zeros((len(NODES.detection), len(NODES.goals))), np.zeros((len(NODES.goals), 36))
  s[0, NODES.goal('g1')] = 1.0
  v[NODES.goal('g2'), 3] = -1.0
  pool = {NODES.goals[g] for g in learner.pool(s, v)}
  assert pool == {f'g{k}' for k in range(3, 9)}


# -- Detection (section 2.3) ------------------------------------------------------------

def tactile(touching=(), holding=None, bump=()):
  """Tactile vectors over the vocabulary's sense types."""
  t = np.zeros((3, len(V.sense_types)))
  for name in touching:
    t[0, V.sense_type_index(name)] = 1
  if holding:
    t[1, V.sense_type_index(holding)] = 1
  for name in bump:
    t[2, V.sense_type_index(name)] = 1
  return t


@pytest.mark.parametrize('touching, holding, bump, expected', [
    ((), None, (), 'Null'),
    (('red',), None, (), 'Touching_Red'),
    (('green', 'red'), None, (), 'Touching_Red'),            # tie: palette order
    (('food',), None, (), 'Touching_Food'),
    (('agent',), None, (), 'Null'),                          # agents are not discs
    (('brown',), 'red', (), 'Holding_Red'),                  # holding beats touching
    ((), 'red', ('brown',), 'Carry_Bump_Brown'),
    (('green',), 'red', ('green', 'brown'), 'Carry_Bump_Brown'),   # tie: palette order
    ((), 'brown', ('brown',), 'Holding_Brown'),              # bumping its own colour
    ((), 'green', ('brown', 'green'), 'Carry_Bump_Brown'),
    ((), 'red', ('agent',), 'Holding_Red'),
    ((), None, ('green',), 'Null'),                          # no held disc, no bump
])
def test_detection_rule(touching, holding, bump, expected):
  det = detection.Detection(NODES)
  assert det.name(det.detect(*tactile(touching, holding, bump))) == expected


# -- Emotes and the Vicarious node ----------------------------------------------------------

def test_emotes_need_an_own_event_and_a_large_change():
  assert vicarious.emotes(np.array([-0.5, 0, 0]), True) == (True, False)
  assert vicarious.emotes(np.array([0, 0, 0.4]), True) == (False, True)
  assert vicarious.emotes(np.array([-0.5, 0, 0]), False) == (False, False)
  assert vicarious.emotes(np.array([-0.05, 0, 0.05]), True) == (False, False)


def test_vicarious_node_falls_on_grin_rises_on_grimace_and_returns_to_rest():
  node = vicarious.VicariousNode(n_agents=2, n_types=3)
  ev = np.zeros((2, 2, 3))
  ev[0, 1, 2] = 1.0                                   # agent 0 acts on a type-2 object
  emotes = np.zeros((2, 2))
  delta, types = node.update(ev, emotes.copy(), self_index=1)
  assert delta == 0 and types is None
  emotes[0, 0] = 1.0                                  # its grin is seen a step later
  delta, types = node.update(np.zeros((2, 2, 3)), emotes.copy(), self_index=1)
  assert delta == -0.5 and list(types) == [False, False, True]
  delta, types = node.update(np.zeros((2, 2, 3)), np.zeros((2, 2)), self_index=1)
  assert delta == 0.5 and types is None
  emotes[0] = [0.0, 1.0]
  delta, _ = node.update(np.zeros((2, 2, 3)), emotes.copy(), self_index=1)
  assert delta == 0.5 and node.level == 1.0


def test_vicarious_node_ignores_own_emotes():
  node = vicarious.VicariousNode(n_agents=2, n_types=3)
  emotes = np.array([[0.0, 0.0], [1.0, 0.0]])
  delta, types = node.update(np.zeros((2, 2, 3)), emotes, self_index=1)
  assert delta == 0 and types is None
