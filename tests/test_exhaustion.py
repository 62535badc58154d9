"""A run stops when nothing is left to build with (vimaxson_mj.experiments.exhaustion), in physics."""

import dataclasses

import numpy as np

from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.experiments import exhaustion

SMALL = experiment.Settings(arena='small', n_red=8, max_steps=3000)


def _recolour_material(run, colour):
  """Every material disc takes `colour` (as a colouring interaction leaves it)."""
  world = run.world
  material = np.flatnonzero(world.objects.of_kind('material'))
  world.types[material] = world.vocabulary.sense_type_index(colour)


def test_a_teacher_has_work_while_red_is_left_and_none_once_it_is_gone():
  run = experiment.Run('A', 0, SMALL)
  assert exhaustion.worked_types(run.teacher) == {'red'}
  assert not exhaustion.exhausted(run.world, run.agents)
  _recolour_material(run, 'green')
  assert exhaustion.exhausted(run.world, run.agents)
  # A disc still held can still be laid.
  run.world.held[0] = np.flatnonzero(run.world.objects.of_kind('material'))[0]
  assert not exhaustion.exhausted(run.world, run.agents)


def test_a_learner_still_observing_may_yet_learn_to_work_anything():
  run = experiment.Run('B', 0, SMALL)
  assert run.learner.mode == 'observe' and exhaustion.worked_types(run.learner) == set()
  _recolour_material(run, 'green')
  assert not exhaustion.exhausted(run.world, run.agents)
  run.learner.mode = 'imitate'
  assert exhaustion.exhausted(run.world, run.agents)


def test_an_exhausted_run_stops_unfinished_and_says_when():
  run = experiment.Run('A', 0, SMALL)
  for _ in range(5):
    run.step()
  assert run.exhausted_at is None
  _recolour_material(run, 'green')
  result = run.run()
  assert result.steps is None and not result.complete
  assert result.exhausted_at == 6 == result.steps_run
  # Without it the run would have gone on to its step budget (a short one: any will do).
  short = dataclasses.replace(SMALL, max_steps=200)
  budget = experiment.Run('A', 0, short)
  _recolour_material(budget, 'green')
  assert budget.run(stop_at_wall=False).steps_run == short.max_steps


def test_a_run_that_builds_is_not_stopped_by_it():
  result = experiment.Run('A', 0, SMALL).run()
  assert result.complete and result.exhausted_at is None
  assert np.isfinite(result.steps)


def test_with_the_drives_on_a_run_goes_on_after_its_material_is_gone():
  from vimaxson_mj.world import drives
  settings = dataclasses.replace(SMALL, drives=drives.DriveParams(), max_steps=40)
  run = experiment.Run('A', 0, settings)
  _recolour_material(run, 'green')
  result = run.run()
  assert result.exhausted_at is None and result.steps_run == 40
