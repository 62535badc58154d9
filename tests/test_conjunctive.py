"""Conjunctive detection (section 6.2): the nodes, the teacher's sequence, and the stray
green disc of section 6.1 in a real scene."""

import numpy as np
import pytest

import world_scenes
from vimaxson_mj import brain
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.brain.networks import detection as detection_lib
from vimaxson_mj.brain import nodes as nodes_lib
from vimaxson_mj.brain import teacher as teacher_lib


def test_a_carry_bump_names_the_held_disc_only_when_conjunctive():
  scene = world_scenes.Stage(world_scenes.small_layout())
  v = scene.vocabulary
  conj, simple = nodes_lib.Nodes(v, conjunctive=True), nodes_lib.Nodes(v)
  assert simple.detection == conj.detection[:len(simple.detection)]
  t = np.zeros(len(v.sense_types))
  held, bump = t.copy(), t.copy()
  held[v.sense_type_index('red')] = bump[v.sense_type_index('green')] = 1
  for nodes, name in ((simple, 'Carry_Bump_Green'), (conj, 'Carry_Bump_Green_Holding_Red')):
    assert nodes.detection[detection_lib.Detection(nodes).detect(t, held, bump)] == name
  assert conj.detection[detection_lib.Detection(conj).detect(t, held, t)] == 'Holding_Red'


def test_conjoin_splits_each_carry_bump_by_what_is_held_when_it_is_approached():
  v = world_scenes.small_layout().vocabulary
  nodes = nodes_lib.Nodes(v, conjunctive=True)
  wall = teacher_lib.conjoin(brain.WALL_SEQUENCE, nodes)
  assert dict(wall.interactions)['Carry_Bump_Green_Holding_Brown'] == 'colour_green'
  assert dict(wall.interactions)['Carry_Bump_Brown_Holding_Red'] == 'colour_brown'
  assert wall.goals == brain.WALL_SEQUENCE.goals
  lonely = brain.GoalSequence(goals=(('Null', 'red'),),
                              interactions=(('Carry_Bump_Blue', 'drop'),))
  with pytest.raises(ValueError, match='Carry_Bump_Blue: no goal approaches blue'):
    teacher_lib.conjoin(lonely, nodes)


def _carry_bump(scene, held, bumped):
  """Agent 0 picks up disc `held` facing south, and disc `bumped` is put against it;
  returns agent 0's observation then."""
  scene.place_agent(0, 0.0, 0.0, heading=-np.pi / 2)
  world_scenes.touch(scene, held)
  scene.step(scene.action(pick_up=1))
  w, p = scene.world, scene.physics
  agent_xy, held_xy = w.positions(p)[w.n_discs], w.positions(p)[held]
  ahead = (held_xy - agent_xy) / np.linalg.norm(held_xy - agent_xy)
  scene.place_disc(bumped, *(held_xy + ahead * (w.radius[held] + w.radius[bumped] + 0.002)))
  return scene.step().observation[0]


def _stray_scene():
  """The small scene with a stray green disc south of the agent's start."""
  stray = layout_lib.DiscGroup('material', colour='green', positions=((0.0, -0.6),))
  return world_scenes.Stage(world_scenes.small_layout(extra=(stray,)))


def _teacher(scene, untaught):
  """A conjunctive wall teacher reading untaught conjunctions as `untaught`."""
  params = brain.Params(noise=brain.agent.TEACHER_NOISE, untaught_conjunction=untaught)
  return brain.make_teacher(brain.WALL_SEQUENCE, scene.vocabulary, np.random.default_rng(0),
                            params=params, conjunctive=True)


@pytest.mark.parametrize('untaught, goal, state', [('nothing', None, 'Carry_Bump_Green_Holding_Red'),
                                                   ('holding', 'Approach_Brown', 'Holding_Red')])
def test_holding_red_against_the_stray_an_untaught_conjunction_may_keep_its_goal(
    untaught, goal, state):
  scene = _stray_scene()
  teacher = _teacher(scene, untaught)
  obs = _carry_bump(scene, scene.disc_of('material', 'red'), scene.disc_of('material', 'green'))
  act = teacher.act(obs)
  s = teacher.state_summary()
  assert s['own_detection'] == 'Carry_Bump_Green_Holding_Red'
  assert (s['detection'], s['goal']) == (state, goal)
  assert act[scene.vocabulary.action_index('colour_green')] == 0


@pytest.mark.parametrize('untaught, drops', [('nothing', 0), ('holding', 1)])
def test_a_green_disc_held_against_brown_is_dropped_only_when_untaught_acts_as_holding(
    untaught, drops):
  scene = _stray_scene()
  teacher = _teacher(scene, untaught)
  obs = _carry_bump(scene, scene.disc_of('material', 'green'), scene.disc_of('marker', 'brown'))
  act = teacher.act(obs)
  assert teacher.state_summary()['own_detection'] == 'Carry_Bump_Brown_Holding_Green'
  assert act[scene.vocabulary.action_index('drop')] == drops
  assert act[scene.vocabulary.action_index('colour_brown')] == 0


def test_a_taught_conjunction_acts_as_itself_under_either_reading():
  scene = _stray_scene()
  teacher = _teacher(scene, 'holding')
  obs = _carry_bump(scene, scene.disc_of('material', 'red'), scene.disc_of('marker', 'brown'))
  act = teacher.act(obs)
  assert teacher.state_summary()['detection'] == 'Carry_Bump_Brown_Holding_Red'
  assert act[scene.vocabulary.action_index('colour_brown')] == 1


def test_a_bad_untaught_reading_is_refused_before_a_run():
  from vimaxson_mj.experiments import wall as experiment
  with pytest.raises(ValueError, match="unknown untaught_conjunction 'ignore'"):
    experiment.Settings(untaught_conjunction='ignore')
  with pytest.raises(ValueError, match='unknown untaught_conjunction'):
    brain.Params(untaught_conjunction='ignore')


@pytest.mark.parametrize('conjunctive, colours', [(False, True), (True, False)])
def test_holding_red_against_a_stray_green_disc(conjunctive, colours):
  """Section 6.1's failure: a simple teacher holding red that bumps a green disc colours
  its disc green (and would drop it there); a conjunctive one does nothing."""
  scene = _stray_scene()
  v = scene.vocabulary
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, v, np.random.default_rng(0),
                               conjunctive=conjunctive)
  red, green = scene.disc_of('material', 'red'), scene.disc_of('material', 'green')
  obs = _carry_bump(scene, red, green)
  assert obs['carry_bump'][v.sense_type_index('green')] == 1
  act = teacher.act(obs)
  assert teacher.state_summary()['own_detection'] == (
      'Carry_Bump_Green_Holding_Red' if conjunctive else 'Carry_Bump_Green')
  assert act[v.action_index('colour_green')] == float(colours)


def test_a_colouring_the_learner_would_value_wrongly_is_refused_with_the_reason():
  with pytest.raises(ValueError, match=r'Carry_Bump_Brown -> colour_green cannot be learned'
                                       r'.*approach green instead of brown'):
    brain.GoalSequence(goals=(('Null', 'red'), ('Holding_Red', 'brown')),
                       interactions=(('Carry_Bump_Brown', 'colour_green'),))
  with pytest.raises(ValueError, match='Touching_Red -> colour_blue'):
    brain.GoalSequence(goals=(), interactions=(('Touching_Red', 'colour_blue'),))
  brain.GoalSequence(goals=(), interactions=(('Holding_Red', 'colour_blue'),))   # learnable
