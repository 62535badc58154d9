"""Learning where it happens: VI-MAXSON agents in the physical world, small arena, fixed seeds.

The paper's claims tested here: one observed pass of the teacher gives the learner the
Sequence and Interaction networks of Figure 7 (the table of docs/model.md), and a
learner that then builds alone (case C) lays discs into the wall with the Policy it
learns itself, bilaterally (each weight as its mirror image).
"""

import dataclasses

import numpy as np

import vimaxson_mj  # noqa: F401

import pytest

from vimaxson_mj.experiments import presets
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.experiments import protocol

SMALL = experiment.Settings(arena='small', n_red=10, max_steps=8000)
#: Both tests step the same runs: one worker under pytest-xdist (the runs are built once).
pytestmark = pytest.mark.xdist_group('learning-physics-observed')


@pytest.fixture(scope='module')
def observed():
  """Case C runs of seeds 0-2 stepped until the learner stops observing."""
  runs = []
  for seed in range(3):
    run = experiment.Run('C', seed, SMALL)
    while run.phase is not protocol.Phase.BUILD and run.step_count < 3000:
      run.step()
    runs.append(run)
  return runs


def test_one_observed_pass_gives_figure7(observed):
  for run in observed:
    assert run.phase is protocol.Phase.BUILD, \
        f'seed {run.seed}: the learner never stopped observing'
    assert run.protocol.demonstrations == 1
    assert run.protocol.figure7_first_pass and experiment.matches_figure7(run.learner)
    # The teacher laid exactly one disc in the pass, and the learner saw its four events.
    assert int(run.learner.learner.consumed.sum()) == 4


def test_the_learner_alone_lays_discs_into_the_wall(observed):
  # Seed 0. With the defaults (the whole field, centred noise on all three outputs) the
  # learners of seeds 0-5 complete the small wall in 2413-4106 steps, laying 4-6 of its
  # discs; with uncentred noise 3 of the 6 lay none by step 8000 (they overshoot the
  # green end and drop beyond it).
  run = observed[0]
  assert not run.world.active[experiment.TEACHER]
  laid_by_teacher = run.drop_log.laid_by[experiment.TEACHER]
  assert run.run().steps is not None                          # it completes the wall
  assert run.drop_log.laid_by[experiment.TEACHER] == laid_by_teacher  # the teacher was removed
  assert run.drop_log.laid_by[experiment.LEARNER] >= 3
  # It learned its own Policy: an angle weight of the brown goal rose well above its start.
  goal = experiment.goal_valuing(run.learner, 'brown')
  weights = run.learner.figure8(goal, 'brown')
  assert max(weights[0], weights[10]) > 0.3      # BAL->TL or BAR->TR; they start < 0.1
  # Bilateral learning (the default): every weight learned as its mirror image learned,
  # so the 12 differ from their mirror images (left and right swapped, TL and TR
  # swapped) by no more than the random start (< 0.1). One-sided learning gives this
  # learner crossed weights far apart.
  mirror = [10, 11, 8, 9, 6, 7, 4, 5, 2, 3, 0, 1]
  assert abs(weights - weights[mirror]).max() < 0.1
  one_sided = experiment.Run('C', 0, dataclasses.replace(SMALL, bilateral=False))
  one_sided.run()
  w = one_sided.learner.figure8(experiment.goal_valuing(one_sided.learner, 'brown'), 'brown')
  assert abs(w - w[mirror]).max() > 0.3


def test_a_conjunctive_learner_learns_the_conjunctive_figure7_in_one_pass():
  """Section 6.2: with conjunctive detection Algorithm 1 learns the wall from one pass,
  the carry-bump states naming the held disc (Carry_Bump_Brown_Holding_Red, ...)."""
  settings = experiment.Settings(arena='small', n_red=10, max_steps=3000,
                                 conjunctive='learner')
  run = experiment.Run('C', 0, settings)
  while run.phase is not protocol.Phase.BUILD and run.step_count < 3000:
    run.step()
  assert run.phase is protocol.Phase.BUILD and run.protocol.figure7_first_pass
  interactions = sorted((r, c) for r, c, _ in run.learner.networks.interaction.nonzero())
  assert interactions == [('Carry_Bump_Brown_Holding_Red', 'Colour_Brown'),
                          ('Carry_Bump_Green_Holding_Brown', 'Colour_Green'),
                          ('Holding_Green', 'Drop'), ('Touching_Red', 'Pick_Up')]
  rows = {r for r, _, _ in run.learner.networks.sequence.nonzero()}
  assert rows == {'Null', 'Holding_Red', 'Holding_Brown', 'Carry_Bump_Green_Holding_Brown'}


@pytest.mark.parametrize('closest', ['each-half', 'whole-field'])
def test_seeing_two_discs_at_once_raises_the_crossed_distance_weights(closest):
  """docs/studies/closest.md: a learner that sees the closest green disc
  in each half (the releases before) is credited for a disc on the other side whenever a turn
  carries it forward, so its crossed distance weight GDR->TL rises with GDL->TL; one
  that sees the one closest disc in the whole field keeps it near its random start."""
  # Measured with the exploration of the releases before (turn-only, uncentred noise).
  before = presets.build(SMALL, 'earlier-vision', {'closest': closest})
  run = experiment.Run('C', 0, before)
  assert run.run().steps is not None                   # seed 0 completes the small wall
  w = run.learner.figure8(experiment.goal_valuing(run.learner, 'green'), 'green')
  same_side, crossed = w[1], w[3]                      # GDL->TL, GDR->TL
  assert same_side > 0.6, w
  assert (crossed > 0.6) if closest == 'each-half' else (crossed < 0.3), w


def test_uncentred_noise_pushes_the_learner_past_the_green_end():
  """docs/replication.md: noise drawn from U(0, 1) adds on average
  half of itself to every output, on Move_Forward 2 units a step. Measured both ways:
  the learner of seed 0 that completes the small wall with centred noise (above) lays
  none of its discs into it with uncentred noise; it overshoots the green end and its
  first misplaced drop lies beyond it."""
  run = experiment.Run('C', 0, dataclasses.replace(SMALL, noise_centred=False))
  result = run.run()
  assert result.steps is None
  assert run.drop_log.laid_by[experiment.LEARNER] == 0
  assert result.misplaced_drops >= 5
  green = next(g for g in run.task.layout.groups if g.colour == 'green').positions[0]
  brown = next(g for g in run.task.layout.groups if g.colour == 'brown').positions[0]
  beyond = np.sign(green[1] - brown[1])            # the wall runs from green towards brown
  assert (result.misplaced_xy[0][1] - green[1]) * beyond > 0, result.misplaced_xy[0]
