"""Policy learning in the kinematic test world (Figures 8 and 9) and the teacher's approach."""

import numpy as np
import pytest

import kinematic
from vimaxson_mj import vocabulary
from vimaxson_mj import brain

V = vocabulary.Vocabulary(n_agents=1)
TL_ANGLE, TR_ANGLE = 0, 10          # Figure 8: BAL->TL, BAR->TR
DISTANCE_TURN = (1, 11)             # BDL->TL, BDR->TR
MOVE_FORWARD = slice(4, 8)


def brown_learner(seed):
  """A fresh learner (random Policy < 0.1) whose goal g1 values brown and is on in Null."""
  learner = brain.make_learner(V, np.random.default_rng(seed), index=0, teacher=None,
                               mode='imitate')
  learner.networks.sequence.table.set('Null', 'g1', 1.0)
  learner.networks.value.set_type('g1', 'brown', 1.0)
  return learner


def learn(seed, marks=(250, 1800)):
  """Runs the learner; Figure 8 weights after each mark of steps with brown in view."""
  learner = brown_learner(seed)
  world = kinematic.KinematicWorld(V, np.random.default_rng(seed + 100), spawn=(50, 200))
  start = learner.figure8('g1')
  assert start.min() >= 0 and start.max() < 0.1
  seen, out = 0, {}
  for _ in range(20000):
    visible = world.sees('brown')
    world.step(learner.act(world.observation()))
    if visible:
      seen += 1
      if seen in marks:
        out[seen] = learner.figure8('g1')
        if seen == max(marks):
          return start, out, world.touches
  raise AssertionError('brown was seen too rarely')


@pytest.mark.parametrize('seed', range(4))
def test_figures_8_and_9_pattern(seed):
  start, w, touches = learn(seed)
  early, late = w[250], w[1800]
  # Figure 8: the angle -> same-side turn weights rise first and are the largest.
  assert set(np.argsort(early)[-2:]) == {TL_ANGLE, TR_ANGLE}
  assert early[TL_ANGLE] > 0.5 and early[TR_ANGLE] > 0.5
  # Figure 9: the distance -> same-side turn weights rise more slowly, toward 1.
  assert early[list(DISTANCE_TURN)].max() < 0.5
  # (With the scanning wander one side is often learned first: by 1800 steps one
  # distance weight has passed 0.6 and the other 0.45.)
  assert late[list(DISTANCE_TURN)].max() > 0.6
  assert late[list(DISTANCE_TURN)].min() > 0.45
  # ... and the Move_Forward weights do not rise: it approaches by turning back and forth.
  assert (late[MOVE_FORWARD] - start[MOVE_FORWARD]).max() < 0.2
  assert touches >= 5                     # it does reach brown discs


def test_policy_learning_is_reproducible_from_the_seed():
  a, b = learn(7, marks=(100,)), learn(7, marks=(100,))
  np.testing.assert_array_equal(a[1][100], b[1][100])
  c = learn(8, marks=(100,))
  assert not np.array_equal(a[1][100], c[1][100])


def test_perform_mode_does_not_learn():
  learner = brown_learner(0)
  learner.mode = 'perform'
  before = learner.networks.policy.weights.copy()
  world = kinematic.KinematicWorld(V, np.random.default_rng(0), spawn=(50, 200))
  for _ in range(300):
    world.step(learner.act(world.observation()))
  np.testing.assert_array_equal(learner.networks.policy.weights, before)


def test_hand_set_teacher_reaches_a_disc_in_view():
  seq = brain.GoalSequence(goals=(('Null', 'brown'),), interactions=())
  teacher = brain.make_teacher(seq, V, np.random.default_rng(1), index=0)
  rng = np.random.default_rng(0)
  steps = []
  for _ in range(40):
    world = kinematic.KinematicWorld(V, rng, spawn=(50, 200))
    r, bearing = rng.uniform(12, 200), np.radians(rng.uniform(-89, 89))
    world.discs[0] = r * np.array([np.cos(bearing), np.sin(bearing)])
    world.observation()
    for step in range(1000):
      if world.step(teacher.act(world.observation())):
        break
    else:
      raise AssertionError(f'teacher did not reach a disc at {r:.0f} units, '
                           f'{np.degrees(bearing):.0f} deg')
    steps.append(step)
  # No Move_Forward weights: it closes in by turning back and forth (0.1 unit per
  # degree turned), about a unit a step, so a disc 12-200 units away takes a few hundred.
  assert np.median(steps) < 400


def test_observed_goal_learns_to_approach_brown():
  """End to end: one observed wall pass, then the goal of Holding_Red learns Figure 8."""
  import streams
  v2 = vocabulary.Vocabulary()
  learner = brain.make_learner(v2, np.random.default_rng(21))
  for obs in streams.wall_stream(v2):
    learner.act(obs)
  learner.mode = 'imitate'
  goal = next(g for d, g, _ in learner.networks.sequence.nonzero() if d == 'Holding_Red')
  world = kinematic.KinematicWorld(v2, np.random.default_rng(22), index=1, spawn=(50, 200))
  seen = 0
  while seen < 250:
    visible = world.sees('brown')
    obs = world.observation()
    obs['holding'][v2.sense_type_index('red')] = 1.0
    world.step(learner.act(obs))
    assert learner.state_summary()['goal'] == goal
    seen += visible
  w = learner.figure8(goal)
  assert set(np.argsort(w)[-2:]) == {TL_ANGLE, TR_ANGLE}
