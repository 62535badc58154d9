"""Policy learning in the kinematic test world (Figures 8 and 9) and the teacher's approach.

The Figures 8-9 tests run the default exploration ('all': U(0, 1) on each of the three
motion outputs) on 20 seeds (conftest's `seeds`: 0-19, or 1000-1019 with
VIMAXSON_TEST_SEED_BASE=1000), the measurement of ``figures89.py``, which prints the
same figures (vimaxson_mj/brain/README.md quotes them). A learner's path diverges with
the last bit of a floating-point result, so each claim is a count or a median over the
20 seeds; each test's docstring states its thresholds beside the figures measured on
seeds 0-19 / 1000-1019, and a claim that does not hold on the second set is kept as it
is and marked a strict xfail there. The paper's claims (section 5) and what holds under
'all' in this world:

* Figure 8, "BAL->TL and BAR->TR both rise quickly" (the two largest by 250 steps): the
  largest weight at 250 is one of the two in 20 / 19 of 20 seeds ("every seed" holds on
  seeds 0-19 only), but they are the two
  largest in only 7 / 11 and both above 0.5 in 9 / 15 (one side's angle and distance
  weights are often learned before the other side's angle weight). That the paper's
  form fails in most seeds holds on seeds 0-19 only (strict xfail on 1000-1019).
* Figure 9, "the distance weights also rise to 1, but more slowly" (by 1800): holds in
  most seeds: both BDL->TL and BDR->TR above 0.9 in 14 / 17 of 20 (medians 1.0), and at
  250 a distance weight is below the same side's angle weight in 35 / 37 of 40 sides.
* Figure 9, "the weights to Move_Forward did not rise": does NOT hold. The distance ->
  Move_Forward weights rise (median rise 0.31 / 0.22, largest 0.99 / 0.94); one exceeds
  0.5 by 1800 in 10 / 6 of 20 seeds (at least 8 holds on seeds 0-19 only). With
  turn-only noise ('turns') it holds, but only because Move_Forward then never wins the
  credit (test_turn_only_exploration_keeps_move_forward_flat).
"""

import numpy as np
import pytest

import figures89
import kinematic
from figures89 import ANGLE_TURN, DISTANCE_TURN, MOVE_FORWARD, V
from figures89 import brown_learner, learn
from vimaxson_mj import vocabulary
from vimaxson_mj import brain

N_SEEDS = 20
#: The second seed set the claims were measured on (VIMAXSON_TEST_SEED_BASE=1000).
SECOND = 1000
#: The tests of the 20 runs share one worker under pytest-xdist (the runs are built once).
RUNS = pytest.mark.xdist_group('policy-learning-runs')


@pytest.fixture(scope='module')
def runs(seeds):
  """The 20 default-exploration runs of figures89.learn (weights at 250 and 1800)."""
  return [learn(seed) for seed in seeds(N_SEEDS)]


@pytest.fixture(scope='module')
def summary(runs):
  """figures89.summarise of the 20 runs."""
  return figures89.summarise(runs)


@RUNS
def test_runs_start_from_small_random_weights(runs):
  for start, _, _ in runs:
    assert start.min() >= 0 and start.max() < 0.1


@RUNS
def test_figure_8_an_angle_weight_rises_first(request, seeds, summary):
  """The largest of the 12 weights at 250 is BAL->TL or BAR->TR in every seed (20 of 20
  on seeds 0-19)."""
  seeds.fails_from(request, SECOND, 'seeds 1000-1019: in 19 of 20')
  assert summary['largest_is_angle_250'] == N_SEEDS, summary


@RUNS
def test_figure_8_both_angle_weights_first_fails_in_most_seeds(request, seeds, summary):
  """The paper's "BAL->TL and BAR->TR both rise quickly" (the two largest at 250) holds
  in at most half the seeds, and both are above 0.5 in at most 12 of 20 (measured 7
  and 9 on seeds 0-19). With 'turns' it is 20 of 20."""
  seeds.fails_from(request, SECOND, 'seeds 1000-1019: the two largest in 11 of 20, both '
                   'above 0.5 in 15 (the paper\'s form holds in a small majority)')
  assert summary['angle_first_250'] <= N_SEEDS // 2, summary
  assert summary['both_angle_above_0.5_250'] <= 12, summary


@RUNS
def test_figure_9_distance_weights_rise_to_1_more_slowly(runs, summary):
  """Holds in most seeds: BDL->TL and BDR->TR near 1 by 1800, below the angle weights at 250.

  Asserted over the 20 seeds (measured on seeds 0-19 / 1000-1019): both distance weights
  above 0.9 in more than half of them, the paper's "most" (14 / 17: a margin of 3 / 6
  seeds); their medians above 0.95 (1.0 / 1.0); the lowest of each above 0.4 (0.52 and
  0.59 / 0.45 and 0.82); at 250, a distance weight below the same side's angle weight in
  at least 32 of 40 sides (35 / 37); at 1800 both angle weights still above 0.6 in at
  least 19 (19 / 19).
  """
  assert summary['dist_both_above_0.9'] > N_SEEDS // 2, summary
  assert summary['bdl_tl_median'] > 0.95 and summary['bdr_tr_median'] > 0.95, summary
  assert summary['bdl_tl_min'] > 0.4 and summary['bdr_tr_min'] > 0.4, summary
  assert summary['dist_below_angle_250'] >= 32, summary          # of 40 sides: more slowly
  late = np.array([w[1800] for _, w, _ in runs])[:, list(ANGLE_TURN)]
  assert (late.min(axis=1) > 0.6).sum() >= 19                    # the angle weights stay high


@RUNS
def test_figure_9_move_forward_weights_rise_under_honest_exploration(runs, summary):
  """Does NOT hold: the paper's "Move_Forward did not rise".

  With noise on all three outputs the distance -> Move_Forward weights rise (moving
  forward brings the disc nearer): their median rise over the 20 seeds is above 0.1
  (0.31 / 0.22), and the largest rise above 0.8 (0.99 / 0.94); the angle ->
  Move_Forward weights fall (median rise below 0.1: -0.44 / -0.52).
  """
  assert summary['mf_max_rise'] > 0.8, summary
  late = np.array([w[1800] for _, w, _ in runs])
  start = np.array([s for s, _, _ in runs])
  rise = (late - start)[:, MOVE_FORWARD]                     # BAL, BDL, BAR, BDR -> MF
  assert np.median(rise[:, [1, 3]]) > 0.1 > np.median(rise[:, [0, 2]])


@RUNS
def test_figure_9_a_move_forward_weight_ends_above_half_in_many_seeds(request, seeds,
                                                                      summary):
  """A Move_Forward weight exceeds 0.5 by 1800 in at least 8 of 20 seeds (10 on seeds
  0-19)."""
  seeds.fails_from(request, SECOND, 'seeds 1000-1019: in 6 of 20')
  assert summary['mf_above_0.5'] >= 8, summary


@RUNS
def test_learners_reach_brown_discs(runs):
  """Every learner reaches a brown disc at least 5 times in its run (fewest 8 / 7)."""
  assert min(t for _, _, t in runs) >= 5


CENTRED = pytest.mark.xdist_group('policy-learning-centred')


@pytest.fixture(scope='module')
def centred(seeds):
  """figures89.measure of the 20 seeds under 'all' with the noise centred (the wall
  experiment's): the same credit draw for draw, no push forward."""
  return figures89.measure(seeds(N_SEEDS), 'all-centred')


@CENTRED
def test_centred_noise_gives_figure_8(centred):
  """BAL->TL and BAR->TR are the two largest at 250 in at least 18 of 20 seeds (20 /
  18; uncentred 7 / 11); the distance weights rise more slowly (both above 0.9 at 1800
  in at most 5: 2 / 4; uncentred 14 / 17)."""
  assert centred['angle_first_250'] >= 18, centred
  assert centred['dist_both_above_0.9'] <= 5, centred


@CENTRED
def test_centred_noise_gives_figure_9s_move_forward_finding(request, seeds, centred):
  """A Move_Forward weight ends above 0.5 in at most 4 of 20 seeds (2 on seeds 0-19;
  uncentred 10)."""
  seeds.fails_from(request, SECOND, 'seeds 1000-1019: in 5 of 20')
  assert centred['mf_above_0.5'] <= 4, centred


def test_turn_only_exploration_keeps_move_forward_flat(seeds):
  """'turns' (the earlier rule): Figure 8's order and a flat Move_Forward, built in, in
  each of 3 seeds (Move_Forward never wins the credit)."""
  for seed in seeds(3):
    start, w, _ = learn(seed, exploration='turns')
    assert figures89.angle_first(w[250]), seed
    assert np.abs(w[1800][MOVE_FORWARD] - start[MOVE_FORWARD]).max() < 0.01, seed


def test_without_exploration_learning_is_slow(seeds):
  """'none': 1800 steps leave the distance weights low: their median over 3 seeds is
  below 0.5 (20-seed median 0.15 and 0.26 on seeds 0-19)."""
  late = np.array([learn(seed, exploration='none')[1][1800] for seed in seeds(3)])
  assert np.median(late[:, list(DISTANCE_TURN)]) < 0.5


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


def teacher_steps(forward_drive, n=40):
  """Steps a brown teacher takes to reach a disc put 12-200 units away, in view, n times."""
  seq = brain.GoalSequence(goals=(('Null', 'brown'),), interactions=())
  teacher = brain.make_teacher(seq, V, np.random.default_rng(1), index=0,
                               forward_drive=forward_drive)
  rng = np.random.default_rng(0)
  steps = []
  for _ in range(n):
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
  return np.array(steps)


#: The tests of the hand-set teacher's approaches share one worker under pytest-xdist
#: (its 40 approaches are made once).
TEACHER = pytest.mark.xdist_group('policy-learning-teacher')


@pytest.fixture(scope='module')
def plain_teacher_steps():
  """teacher_steps of the hand-set teacher without the Move_Forward weights."""
  return teacher_steps(forward_drive=False)


@TEACHER
def test_hand_set_teacher_reaches_a_disc_in_view(plain_teacher_steps):
  # No Move_Forward weights: it closes in by turning back and forth (0.1 unit per
  # degree turned), about a unit a step, so a disc 12-200 units away takes a few hundred.
  assert np.median(plain_teacher_steps) < 400


@TEACHER
def test_forward_drive_teacher_is_faster(plain_teacher_steps):
  """With the Move_Forward weights the teacher drives straight at the disc."""
  plain, forward = plain_teacher_steps, teacher_steps(True)
  assert np.median(forward) < 0.5 * np.median(plain)


def test_forward_drive_sets_the_move_forward_weights():
  seq = brain.GoalSequence(goals=(('Null', 'brown'),), interactions=())
  plain = brain.make_teacher(seq, V, np.random.default_rng(0))
  drive = brain.make_teacher(seq, V, np.random.default_rng(0), forward_drive=True)
  p, d = plain.networks.policy, drive.networks.policy
  assert not [w for w in p.nonzero() if w[2] == 'Move_Forward']
  assert sorted((s, w) for s, _, o, w in d.nonzero() if o == 'Move_Forward') == [
      ('BAL', 0.5), ('BAR', 0.5), ('BDL', 0.25), ('BDR', 0.25)]
  turns = lambda pol: sorted(w for w in pol.nonzero() if w[2] != 'Move_Forward')
  assert turns(p) == turns(d)                  # the turn weights are the same
  with pytest.raises(ValueError, match='forward_drive'):
    brain.make_teacher(seq, V, np.random.default_rng(0), forward_drive='yes')


def test_observed_goal_learns_to_approach_brown():
  """End to end: one observed wall pass, then the goal of Holding_Red learns to turn to brown.

  As in test_figure_8_an_angle_weight_rises_first, what holds under 'all' is that an
  angle -> same-side turn weight is the largest at 250 steps: here BAR->TR is 1.0 while
  BAL->TL is 0.29, below BDR->TR (0.32), so they are not the paper's two largest.
  """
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
  assert int(np.argmax(w)) in ANGLE_TURN and w.max() > 0.5
