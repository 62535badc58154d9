"""Learning where it happens: VI-MAXSON agents in the physical world, small arena.

The paper's claims tested here: one observed pass of the teacher gives the learner the
Sequence and Interaction networks of Figure 7 (the table of docs/model.md), and a
learner that then builds alone (case C) lays discs into the wall with the Policy it
learns itself, bilaterally (each weight as its mirror image).

A run diverges with the last bit of a floating-point result, so each claim is a count
over 3 seeds (conftest's `seeds`: 0-2, or 1000-1002 with VIMAXSON_TEST_SEED_BASE=1000);
each docstring states the figures measured on seeds 0-2 / 1000-1002 beside the
thresholds. A claim that does not hold on the second set is kept and marked a strict
xfail there.
"""

import dataclasses

import numpy as np

import vimaxson_mj  # noqa: F401

import pytest

from vimaxson_mj.experiments import presets
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.experiments import protocol

SMALL = experiment.Settings(arena='small', n_red=10, max_steps=8000)
N_SEEDS = 3
#: The second seed set the claims were measured on (VIMAXSON_TEST_SEED_BASE=1000).
SECOND = 1000
#: Mirror image of each of Figure 8's 12 weights (left and right swapped, TL and TR).
MIRROR = [10, 11, 8, 9, 6, 7, 4, 5, 2, 3, 0, 1]
#: The tests of the shared runs (`observed`, `built`, `uncentred`) take one worker under
#: pytest-xdist (the runs are made once); the others may run on any worker.
SHARED = pytest.mark.xdist_group('learning-physics-observed')


@pytest.fixture(scope='module')
def observed(seeds):
  """Case C runs of 3 seeds stepped until the learner stops observing."""
  runs = []
  for seed in seeds(N_SEEDS):
    run = experiment.Run('C', seed, SMALL)
    while run.phase is not protocol.Phase.BUILD and run.step_count < 3000:
      run.step()
    runs.append(run)
  return runs


@pytest.fixture(scope='module')
def built(observed):
  """The observed runs run on to their end: [(run, result, discs the teacher laid
  before it was removed)]."""
  out = []
  for run in observed:
    laid_by_teacher = run.drop_log.laid_by[experiment.TEACHER]
    out.append((run, run.run(), laid_by_teacher))
  return out


def brown_weights(run):
  """The 12 Figure 8 weights of the learner's goal that values brown."""
  return run.learner.figure8(experiment.goal_valuing(run.learner, 'brown'), 'brown')


@SHARED
def test_one_observed_pass_gives_figure7(observed):
  """In every seed (3 of 3 / 3 of 3) the learner stops observing after one pass, with
  the networks of Figure 7."""
  for run in observed:
    assert run.phase is protocol.Phase.BUILD, \
        f'seed {run.seed}: the learner never stopped observing'
    assert run.protocol.demonstrations == 1
    assert run.protocol.figure7_first_pass and experiment.matches_figure7(run.learner)
    # The teacher laid exactly one disc in the pass, and the learner saw its four events.
    assert int(run.learner.learner.consumed.sum()) == 4


@SHARED
def test_the_learner_alone_lays_discs_into_the_wall(built):
  """With the defaults (the whole field, centred noise on all three outputs), once the
  teacher is removed the learner lays at least 3 discs into the wall in every seed (laid
  7, 6, 5 / 4, 6, 5) and completes the small wall in at least 2 of 3 (2 / 3: seed 1
  stopped with nothing left to build with)."""
  complete = 0
  for run, result, laid_by_teacher in built:
    assert not run.world.active[experiment.TEACHER]
    assert run.drop_log.laid_by[experiment.TEACHER] == laid_by_teacher  # it was removed
    assert run.drop_log.laid_by[experiment.LEARNER] >= 3, run.seed
    complete += result.steps is not None
  assert complete >= 2, f'{complete} of {N_SEEDS} complete the small wall'


@SHARED
def test_the_learner_learns_its_own_policy_bilaterally(built):
  """In every seed an angle weight of the brown goal (BAL->TL or BAR->TR) rises well
  above its start (< 0.1): above 0.3 (1.0 in all 6 measured). Bilateral learning (the
  default) learns every weight with its mirror image, so the 12 differ from their mirror
  images by no more than the random start (< 0.1; at most 0.095 / 0.059)."""
  for run, _, _ in built:
    weights = brown_weights(run)
    assert max(weights[0], weights[10]) > 0.3, (run.seed, weights)
    assert abs(weights - weights[MIRROR]).max() < 0.1, (run.seed, weights)


def test_one_sided_learning_leaves_crossed_weights_far_apart(seeds):
  """Without bilateral learning the learner's weights end far from their mirror images:
  more than 0.3 apart in every seed by step 3000 (largest differences 0.63, 1.04, 0.59 /
  0.87, 0.86, 0.59)."""
  one_sided = dataclasses.replace(SMALL, bilateral=False, max_steps=3000)
  for seed in seeds(N_SEEDS):
    run = experiment.Run('C', seed, one_sided)
    run.run()
    w = brown_weights(run)
    assert abs(w - w[MIRROR]).max() > 0.3, (seed, w)


def test_a_conjunctive_learner_learns_the_conjunctive_figure7_in_one_pass(seeds):
  """Section 6.2: with conjunctive detection Algorithm 1 learns the wall from one pass,
  the carry-bump states naming the held disc (Carry_Bump_Brown_Holding_Red, ...), in
  every seed (3 of 3 / 3 of 3)."""
  settings = experiment.Settings(arena='small', n_red=10, max_steps=3000,
                                 conjunctive='learner')
  for seed in seeds(N_SEEDS):
    run = experiment.Run('C', seed, settings)
    while run.phase is not protocol.Phase.BUILD and run.step_count < 3000:
      run.step()
    assert run.phase is protocol.Phase.BUILD and run.protocol.figure7_first_pass, seed
    interactions = sorted((r, c) for r, c, _ in run.learner.networks.interaction.nonzero())
    assert interactions == [('Carry_Bump_Brown_Holding_Red', 'Colour_Brown'),
                            ('Carry_Bump_Green_Holding_Brown', 'Colour_Green'),
                            ('Holding_Green', 'Drop'), ('Touching_Red', 'Pick_Up')], seed
    rows = {r for r, _, _ in run.learner.networks.sequence.nonzero()}
    assert rows == {'Null', 'Holding_Red', 'Holding_Brown',
                    'Carry_Bump_Green_Holding_Brown'}, seed


def test_seeing_two_discs_at_once_raises_the_crossed_distance_weights(seeds):
  """docs/studies/closest.md: a learner that sees the closest green disc
  in each half (the releases before) is credited for a disc on the other side whenever a turn
  carries it forward, so its crossed distance weight GDR->TL rises with GDL->TL; one
  that sees the one closest disc in the whole field keeps it near its random start.

  Over 3 seeds, by the end of the run or step 4000: with the whole field GDR->TL stays
  below 0.3 in every seed (at most 0.15 / 0.09), and with each half its mean is more
  than 0.2 above the whole field's (0.41 against 0.00 / 0.29 against 0.04: GDR->TL 0.79,
  0.03, 0.41 / 0.10, 0.07, 0.69 where GDL->TL is 0.64, 0.05, 0.91 / 0.11, 0.10, 1.00).
  """
  crossed = {}
  for closest in ('each-half', 'whole-field'):
    # Measured with the exploration of the releases before (turn-only, uncentred noise).
    settings = presets.build(SMALL, 'earlier-vision', {'closest': closest, 'max_steps': 4000})
    crossed[closest] = []
    for seed in seeds(N_SEEDS):
      run = experiment.Run('C', seed, settings)
      run.run()
      w = run.learner.figure8(experiment.goal_valuing(run.learner, 'green'), 'green')
      crossed[closest].append(w[3])                    # GDR->TL (GDL->TL is w[1])
  assert max(crossed['whole-field']) < 0.3, crossed
  assert np.mean(crossed['each-half']) - np.mean(crossed['whole-field']) > 0.2, crossed


@pytest.fixture(scope='module')
def uncentred(seeds):
  """Case C runs of the same 3 seeds with noise drawn from U(0, 1): [(run, result)]."""
  settings = dataclasses.replace(SMALL, noise_centred=False)
  out = []
  for seed in seeds(N_SEEDS):
    run = experiment.Run('C', seed, settings)
    out.append((run, run.run()))
  return out


@SHARED
def test_uncentred_noise_completes_fewer_walls(built, uncentred):
  """docs/replication.md: noise drawn from U(0, 1) adds on average
  half of itself to every output, on Move_Forward 2 units a step. Over the same 3 seeds
  fewer learners complete the small wall with it than with centred noise (0 against 2 /
  1 against 3), and at most one does."""
  centred = sum(result.steps is not None for _, result, _ in built)
  pushed = sum(result.steps is not None for _, result in uncentred)
  assert pushed < centred and pushed <= 1, (pushed, centred)


@SHARED
def test_uncentred_noise_pushes_the_learner_past_the_green_end(request, seeds, uncentred):
  """The learners that misplace a disc with uncentred noise overshoot the green end:
  in at least 2 of 3 seeds the first misplaced drop lies beyond it (3 of 3 on seeds
  0-2)."""
  seeds.fails_from(request, SECOND, 'seeds 1000-1002: in none; two misplace no disc, '
                   'the third first drops short of green')
  beyond = 0
  for run, result in uncentred:
    if len(result.misplaced_xy):
      layout = run.task.layout
      green = next(g for g in layout.groups if g.colour == 'green').positions[0]
      brown = next(g for g in layout.groups if g.colour == 'brown').positions[0]
      ahead = np.sign(green[1] - brown[1])         # the wall runs from green towards brown
      beyond += (result.misplaced_xy[0][1] - green[1]) * ahead > 0
  assert beyond >= 2, f'{beyond} of {N_SEEDS}'
