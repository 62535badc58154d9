"""Emotes, vicarious learning and survival while building, in real physics.

Small forage scenes staged as in test_forage: a real brain eats or picks up a sharp disc
by its own networks and reflexes, and grins or grimaces on the next step; another real
brain sees it (or not) and its Vicarious node and Value Network learn (or not).
"""

import numpy as np
import pytest

from vimaxson_mj import brain
from vimaxson_mj.world import drives
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.environments import forage
from vimaxson_mj.experiments.survival import interrupted as interrupted_experiment
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.experiments.survival import building as survival
from vimaxson_mj.experiments.survival import vicarious as vicarious_experiment
from vimaxson_mj.brain import nodes as nodes_lib
from vimaxson_mj.brain.networks import value as value_lib
from vimaxson_mj.brain import vicarious as vicarious_lib
from world_scenes import touch

NOTHING = brain.GoalSequence(goals=(), interactions=())
EATER, OBSERVER = 0, 1


def _stage(make_scene, observer_heading, seed=3, actor_x=0.0):
  """One food and one sharp disc parked; the actor at (`actor_x`, 0) facing east, the
  observer 0.6 m west of it facing `observer_heading`."""
  lay = layout_lib.forage_layout(n_food=1, n_water=1, n_sharp=1, n_agents=2,
                                 arena_half_size=1.2)
  s = make_scene(lay, seed=seed, task_type=forage.Forage)
  s.park_all()
  s.place_agent(EATER, actor_x, 0.0, 0.0)
  s.place_agent(OBSERVER, actor_x - 0.6, 0.0, observer_heading)
  s.step()
  return s


def _brains(stage, sequence, needs=()):
  """The actor (a teacher of `sequence` with `needs`) and an observing learner."""
  v = stage.vocabulary
  actor = brain.make_teacher(sequence, v, np.random.default_rng(0), index=EATER,
                             needs=needs)
  observer = brain.make_learner(v, np.random.default_rng(1), index=OBSERVER,
                                teacher=EATER, mode='observe')
  return actor, observer


def _play(stage, actor, observer, steps, hold_actor=False):
  """Both brains act for `steps` steps; returns the actor's emotes and the Vic levels."""
  v = stage.vocabulary
  grin, grimace = v.action_index('grin'), v.action_index('grimace')
  emotes, levels = [], []
  for _ in range(steps):
    obs = stage.timestep.observation
    a, b = actor.act(obs[EATER]), observer.act(obs[OBSERVER])
    if hold_actor:
      a[:3] = 0.0            # the experimenter holds the actor in place
    emotes.append((a[grin] > 0.5, a[grimace] > 0.5))
    levels.append(observer.vicarious.level)
    stage.step(a, b)
  return np.array(emotes), np.array(levels)


def _vicarious_row(learner):
  """The learner's Value weights from its Vicarious node, by sense type."""
  v = learner.networks.value.weights[learner.nodes.goal(nodes_lib.VICARIOUS)]
  return {t: v[learner.nodes.sensors_of(t)] for t in learner.vocabulary.sense_types}


@pytest.fixture(name='food_scene')
def _food_scene(make_scene):
  return _stage(make_scene, 0.0)


def test_eating_in_view_makes_the_vic_node_fall_and_food_valued(food_scene):
  s = food_scene
  actor, observer = _brains(s, NOTHING, needs=brain.teacher.SURVIVAL_NEEDS)
  s.world.drives[EATER, drives.HUNGER] = 0.5      # hungry enough for the eating reflex
  touch(s, s.disc_of('food'), agent=EATER)
  hunger = s.world.drives[EATER, drives.HUNGER]
  emotes, levels = _play(s, actor, observer, 5)
  assert s.world.drives[EATER, drives.HUNGER] < hunger - value_lib.LARGE_CHANGE
  assert emotes[:, 0].any() and not emotes[:, 1].any()      # it grinned, never grimaced
  assert levels.min() == 0.0 and levels[0] == vicarious_lib.VIC_REST
  row = _vicarious_row(observer)
  np.testing.assert_array_equal(row['food'], 1.0)
  assert not any(w.any() for t, w in row.items() if t != 'food')


def test_a_meal_seen_counts_where_it_was_eaten_not_where_the_food_reappears(make_scene):
  # The eaten food respawns at a random place; with seed 2 it reappears behind the
  # observer. The meal happened in front of it, so it is seen: the observer values food.
  # (Judged where the food lay after the step, the meal went unseen and nothing was
  # learned: 5 of 10 watched learners of the vicarious experiment valued food.)
  s = _stage(make_scene, 0.0, seed=2, actor_x=0.6)
  actor, observer = _brains(s, NOTHING, needs=brain.teacher.SURVIVAL_NEEDS)
  s.world.drives[EATER, drives.HUNGER] = 0.5      # hungry enough for the eating reflex
  food = s.disc_of('food')
  touch(s, food, agent=EATER)
  emotes, levels = _play(s, actor, observer, 5)
  assert emotes[:, 0].any() and levels.min() == 0.0                  # grin seen
  bearing = s.world.senses(s.physics).bearing[OBSERVER, food]
  assert abs(bearing) > np.radians(120)          # the food is now behind the observer
  np.testing.assert_array_equal(_vicarious_row(observer)['food'], 1.0)


@pytest.mark.parametrize('reinforcement', value_lib.REINFORCEMENT)
def test_a_hungry_learner_that_values_food_only_vicariously(make_scene, reinforcement):
  # As after the watch: the learner never ate (its Hunger row is empty) and its
  # Vicarious row values food. Hungry (0.45: Hunger in control, above the Vicarious node
  # at rest), food ahead-left: with 'all-goals' the Vicarious row reinforces the Hunger
  # sub-network, which learns from the food's moves; with 'in-control' Hunger's
  # connections keep their random start.
  lay = layout_lib.forage_layout(n_food=1, n_water=1, n_sharp=1, n_agents=2,
                                 arena_half_size=1.2)
  s = make_scene(lay, seed=0, task_type=forage.Forage)
  s.park_all()
  s.world.deactivate(s.physics, EATER)
  s.place_agent(OBSERVER, -0.6, 0.0, 0.0)
  s.place_disc(s.disc_of('food'), 0.0, 0.35)
  s.step()
  learner = brain.make_learner(
      s.vocabulary, np.random.default_rng(1), index=OBSERVER, teacher=EATER,
      mode='imitate', params=brain.agent.Params(exploration='turns',
                                                reinforcement=reinforcement))
  learner.networks.value.set_type(nodes_lib.VICARIOUS, 'food', 1.0)
  s.world.drives[OBSERVER, drives.HUNGER] = 0.45
  food, hunger = learner.nodes.sensors_of('food'), learner.nodes.goal('Hunger')
  start = learner.networks.policy.weights[food, hunger].copy()
  in_control = []
  for _ in range(30):
    b = learner.act(s.timestep.observation[OBSERVER])
    in_control.append(learner.state_summary()['goal'])
    s.step(np.zeros_like(b), b)
  assert in_control[1:] == ['Hunger'] * 29
  change = np.abs(learner.networks.policy.weights[food, hunger] - start).max()
  if reinforcement == 'all-goals':
    assert change > 0.1
  else:
    assert change == 0.0


def test_a_sharp_pick_up_in_view_makes_the_vic_node_rise_and_sharp_negative(food_scene):
  s = food_scene
  actor, observer = _brains(s, vicarious_experiment.DEMONSTRATION)
  touch(s, s.disc_of('sharp'), agent=EATER)
  emotes, levels = _play(s, actor, observer, 5)
  assert s.world.drives[EATER, drives.PAIN] >= drives.DriveParams().pick_up_sharp_pain * 0.9
  assert emotes[:, 1].any() and not emotes[:, 0].any()      # it grimaced
  assert levels.max() == 1.0
  row = _vicarious_row(observer)
  np.testing.assert_array_equal(row['sharp'], -1.0)
  assert not any(w.any() for t, w in row.items() if t != 'sharp')


def test_touching_a_sharp_disc_alone_hurts_too_little_to_grimace(food_scene):
  # Touch adds touch_sharp_pain (0.05) a step, below LARGE_CHANGE, and is no event of
  # the actor's: only picking a sharp disc up raises a grimace.
  s = food_scene
  actor, observer = _brains(s, NOTHING)
  touch(s, s.disc_of('sharp'), agent=EATER)
  pain = []
  for _ in range(10):
    pain.append(s.world.drives[EATER, drives.PAIN])
    emotes, _ = _play(s, actor, observer, 1, hold_actor=True)
    assert not emotes.any()
  assert pain[-1] > pain[0] and np.diff(pain).max() < value_lib.LARGE_CHANGE
  assert not observer.networks.value.weights[observer.nodes.goal('Vicarious')].any()


def test_an_observer_facing_away_sees_no_grin_and_learns_nothing(make_scene):
  s = _stage(make_scene, np.pi)          # the actor is behind the observer
  actor, observer = _brains(s, NOTHING, needs=brain.teacher.SURVIVAL_NEEDS)
  s.world.drives[EATER, drives.HUNGER] = 0.5      # hungry enough for the eating reflex
  touch(s, s.disc_of('food'), agent=EATER)
  emotes, levels = _play(s, actor, observer, 5)
  assert emotes[:, 0].any()                                  # the actor did grin
  np.testing.assert_array_equal(levels, vicarious_lib.VIC_REST)
  assert not observer.networks.value.weights.any()


def test_a_hungry_teacher_carrying_red_drops_it_eats_and_builds_on():
  # Small arena, a wall of 2 discs; hunger starts just below DRIVE_URGENT and rises
  # fast, so the need takes control while the teacher carries red (seed 7 does; in seeds
  # 0-6 it takes control before the first pick-up).
  settings = experiment.Settings(
      arena='small', n_red=8, wall_length=2, max_steps=4000,
      drives=drives.DriveParams(initial=(0.58, 0.0, 0.0), hunger_rate=2e-4,
                                thirst_rate=0.0))
  run = experiment.Run('A', 7, settings)
  record = survival.Survival(1)
  eat = run.world.vocabulary.interactions.index('eat')
  interrupted_at, ate_after = None, None
  while not run.done:
    run.step()
    record.after_step(run)
    if interrupted_at is None and 'red' in record.interrupted_holding[0]:
      interrupted_at = run.step_count
      assert run.world.held[0] >= 0
    if interrupted_at and ate_after is None and any(e.interaction == eat
                                                    for e in run.world.events):
      ate_after = run.step_count
  assert interrupted_at is not None and ate_after is not None
  assert run.finished_at is not None and run.finished_at > ate_after
  assert record.fields()['starvations'] == [0]


# ---- interrupted demonstrations (any-order learning, section 6) ----------------------

FED = interrupted_experiment.Settings(learner_hunger=0.2)   # never urgent on its own


def _observe_until_enough(run, on_step=None, limit=3000):
  """Steps `run` until its learner ends observation; returns enough() before each step."""
  learner, said = run.learner, []
  while learner.mode == 'observe':
    assert run.step_count < limit
    said.append(learner.seen_enough.enough(learner.learner.steps))
    run.step()
    if on_step is not None:
      on_step(run)
  return said


def test_an_interrupted_learner_completes_its_networks_from_the_missed_part_out_of_order():
  # Constructed: the experimenter makes the learner hungry as soon as it has learned the
  # pick-up; it leaves for the food along the north wall, misses colour brown, comes
  # back for colour green and the drop, and sees colour brown in the next pass. Seed 2:
  # of seeds 0-7 with the defaults' learning, 2 and 6 miss colour brown so (the others
  # are back in time); with the earlier learning seed 0 did.
  run = interrupted_experiment.Run('forager', 2, FED)
  learner = run.learner
  marks = {}

  def on_step(r):
    if 'hungry' not in marks and learner.learner.steps:
      r.world.drives[interrupted_experiment.LEARNER, drives.HUNGER] = 0.65
      marks['hungry'] = r.step_count
    if 'first pass' not in marks and r.protocol.demonstrations == 1:
      marks['first pass'] = r.step_count
    if 'first pass' in marks and 'after' not in marks and \
        learner.detection == learner.nodes.detection_index('Null'):
      marks['after'] = (experiment.matches_figure7(learner), len(learner.learner.steps))
  said = _observe_until_enough(run, on_step)
  record = run.watch.fields()
  assert record['departures'] == 1 and record['away_steps'] > 50
  assert marks['after'] == (False, 3)          # the first pass left a part missing
  assert record['learned_order'] == ['pick_up', 'colour_green', 'drop', 'colour_brown']
  assert record['out_of_order'] and run.protocol.demonstrations == 2
  assert experiment.matches_figure7(learner)
  assert not any(said) and learner.seen_enough.enough(learner.learner.steps)
  assert run.world.drives[interrupted_experiment.LEARNER, drives.HUNGER] < 0.6   # it ate


def test_the_seen_enough_rule_says_no_before_the_pass_is_whole_and_yes_after(seeds):
  """In every one of 2 seeds (conftest's `seeds`) of a fed learner, which never leaves:
  no until the pass's last event, yes once the teacher is back in Null."""
  for seed in seeds(2):
    run = interrupted_experiment.Run('forager', seed, FED)
    learner, null = run.learner, run.learner.nodes.detection_index('Null')
    seen = []                     # (step, teacher's state, steps learned) after each step
    said = _observe_until_enough(
        run, lambda r: seen.append((r.step_count, learner.detection,
                                    len(learner.learner.steps))))
    drop = next(k for k, (_, _, n) in enumerate(seen) if n == 4)
    assert run.watch.fields()['departures'] == 0, seed
    assert not any(said[:drop + 1]), seed      # no, until the pass's last event ...
    back = next(k for k in range(drop, len(seen)) if seen[k][1] == null)
    assert back == len(seen) - 1, seed         # ... and yes once the teacher is in Null
    assert run.protocol.demonstrations == 1 and experiment.matches_figure7(learner), seed
    assert learner.mode == 'imitate', seed
