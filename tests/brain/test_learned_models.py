"""The contingency rule of the learned Model Networks and the learned Detection Network,
on made-up streams of senses (no physics)."""

import numpy as np
import pytest

from vimaxson_mj import vocabulary
from vimaxson_mj.brain.networks import detection
from vimaxson_mj.brain.networks import detection_learning
from vimaxson_mj.brain.networks import model_learning
from vimaxson_mj.brain.networks import models
from vimaxson_mj.brain import nodes as nodes_lib
from vimaxson_mj.brain.networks import sequence

VOCAB = vocabulary.Vocabulary(vocabulary.DEFAULT_PALETTE, 2)
NODES = nodes_lib.Nodes(VOCAB)
T, I = len(VOCAB.sense_types), len(VOCAB.interactions)


def rows_for(state):
  """Tactile rows (touching, holding, carry_bump) that the innate rule reads as `state`
  (a detection index of a simple node)."""
  rows = [np.zeros(T) for _ in range(3)]
  if state:
    kind, sense = divmod(state - 1, len(NODES.tactile_types))
    t = VOCAB.sense_types.index(NODES.tactile_types[sense])
    rows[kind][t] = 1.0
    if kind == 2:                 # a carry-bump needs something else held
      rows[1][(t + 1) % len(NODES.tactile_types)] = 1.0
  return rows


def stream(rng, learner, steps, partner_of, lag, visible=lambda t: True):
  """Feeds `learner` a random own stream and a partner that is `partner_of` it `lag`
  steps later (states by detection index, interactions by index)."""
  states = [0] * (lag + 1)
  acts = [None] * (lag + 1)
  own_state = 0
  for t in range(steps):
    if rng.random() < 0.1:
      own_state = int(rng.integers(1 + len(NODES.tactile_types)))  # Null or Touching_X
    act = int(rng.integers(I)) if rng.random() < 0.05 else None
    states.append(own_state)
    acts.append(act)
    own_events, partner_events = np.zeros((I, T)), np.zeros((I, T))
    if act is not None:
      own_events[act, 0] = 1.0
    p_state, p_act = states[-1 - lag], acts[-1 - lag]
    if p_act is not None:
      partner_events[partner_of['interaction'][p_act], 0] = 1.0
    learner.observe(own_state, own_events, rows_for(partner_of['state'][p_state]),
                    partner_events, visible(t))


@pytest.mark.parametrize('seed', range(5))
def test_the_rule_finds_a_permuted_mapping_not_the_identity(seed):
  """A partner whose states and acts are a permutation of the learner's, two steps late:
  the learned tables are that permutation (the rule does not assume one-to-one identity)."""
  rng = np.random.default_rng(seed)
  n_simple = 1 + len(NODES.tactile_types)
  perm_s = np.r_[0, 1 + rng.permutation(n_simple - 1)]
  perm_i = rng.permutation(I)
  learner = model_learning.ModelLearner(NODES)
  stream(rng, learner, 3000, {'state': perm_s, 'interaction': perm_i}, lag=2)
  inter, det = learner.tables()
  for a in range(I):
    assert inter.weights[perm_i[a]].tolist() == np.eye(I)[a].tolist()
  for s in range(n_simple):
    assert np.flatnonzero(det.weights[perm_s[s]]).tolist() == [s]
  assert det.weights[n_simple:].sum() == 0      # never seen: no model of it


@pytest.mark.parametrize('seed', range(3))
def test_independent_partner_gives_no_connection(seed):
  """A partner acting on its own (no correlation with the learner): nothing is learned."""
  rng = np.random.default_rng(seed)
  other = np.random.default_rng(seed + 100)
  learner = model_learning.ModelLearner(NODES)
  own_state = partner_state = 0
  for _ in range(3000):
    if rng.random() < 0.1:
      own_state = int(rng.integers(1, 6))
    if other.random() < 0.1:
      partner_state = int(other.integers(1, 6))
    own_e, part_e = np.zeros((I, T)), np.zeros((I, T))
    if rng.random() < 0.05:
      own_e[rng.integers(I), 0] = 1
    if other.random() < 0.05:
      part_e[other.integers(I), 0] = 1
    learner.observe(own_state, own_e, rows_for(partner_state), part_e, True)
  inter, det = learner.tables()
  assert inter.weights.sum() == 0 and det.weights.sum() == 0


def test_blinded_learner_learns_nothing():
  """The partner never in view: no onset of it is seen, both tables stay empty."""
  rng = np.random.default_rng(0)
  learner = model_learning.ModelLearner(NODES)
  ident = {'state': np.arange(len(NODES.detection)), 'interaction': np.arange(I)}
  stream(rng, learner, 2000, ident, lag=0, visible=lambda t: False)
  inter, det = learner.tables()
  assert inter.weights.sum() == 0 and det.weights.sum() == 0
  assert not learner.seen.any()


def test_learned_detection_model_maps_unlearned_rows_to_unknown():
  """A Detection-Model from a table: a Teacher node without a connection is unknown."""
  learner = model_learning.ModelLearner(NODES)
  _, det = learner.tables()
  det.weights[0, 0] = 1.0                        # Teacher_Null -> Null only
  model = models.DetectionModel(NODES, det)
  zero = np.zeros(T)
  assert model.forward(zero, zero, zero, True) == 0
  touch = zero.copy()
  touch[0] = 1.0
  assert model.forward(touch, zero, zero, True) == sequence.UNKNOWN
  assert not model.innate and models.DetectionModel(NODES).innate


def test_a_table_of_other_nodes_is_refused():
  """A learned table made for another palette does not fit this agent's nodes."""
  other = nodes_lib.Nodes(vocabulary.Vocabulary(('red', 'brown', 'green'), 2))
  inter, det = model_learning.ModelLearner(other).tables()
  with pytest.raises(ValueError, match='Detection-Model'):
    models.DetectionModel(NODES, det)
  with pytest.raises(ValueError, match='Interaction-Model'):
    models.InteractionModel(NODES, inter)


@pytest.mark.parametrize('window, threshold', [(-1, 0.5), (201, 0.5), (2, 0.0), (2, 1.5),
                                               (1.5, 0.5), (2, float('nan'))])
def test_rule_out_of_range(window, threshold):
  """A window or threshold out of range: one clear error naming the value."""
  with pytest.raises(ValueError, match='window|threshold'):
    model_learning.ContingencyRule(window, threshold)


def felt(touching=(), holding=(), bump=()):
  """A (3 T,) felt row from sense-type names."""
  row = np.zeros(3 * T, dtype=bool)
  for block, names in enumerate((touching, holding, bump)):
    for n in names:
      row[block * T + VOCAB.sense_types.index(n)] = True
  return row


def test_learned_detection_orders_kinds_by_rarity():
  """Carry-bumps only while holding (rarer), touching rarer still: the learned order
  is Touching > Carry_Bump > Holding, and it departs from the innate rule exactly where
  touching and holding are felt at once."""
  exp = ([felt(holding=['red'])] * 50 + [felt(holding=['red'], bump=['brown'])] * 20
         + [felt(touching=['red'])] * 5 + [felt()] * 25)
  net = detection_learning.LearnedDetection(NODES, exp)
  assert [k for k, _ in net.order()] == ['Touching', 'Carry_Bump', 'Holding']
  both = felt(touching=['green'], holding=['red'])
  assert NODES.detection[net.detect_felt(both)] == 'Touching_Green'
  innate = detection.Detection(NODES)
  assert NODES.detection[innate.detect(both[:T] * 1.0, both[T:2 * T] * 1.0,
                                       both[2 * T:] * 1.0)] == 'Holding_Red'
  bump = felt(holding=['red'], bump=['brown'])
  assert NODES.detection[net.detect_felt(bump)] == 'Carry_Bump_Brown'
  report = detection_learning.agreement(exp + [both], NODES)
  assert report['same']['one input'] == report['steps']['one input']
  assert report['departs'] == {'Holding_Red -> Touching_Green': 1}
