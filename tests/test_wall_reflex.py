"""The wall sense and the innate turn away from a wall (brain/wall_reflex.py), in physics."""

import numpy as np
import pytest

from vimaxson_mj import brain
from world_scenes import small_layout, touch


def _against_east_wall(scene, heading_deg):
  """Puts agent 0 against the east reach wall at `heading_deg` and steps once."""
  lay = scene.task.layout
  x = lay.arena_half_size - lay.reach_inset - lay.agent_radius - 0.002
  scene.place_agent(0, x, 0.0, np.radians(heading_deg))
  return scene.step().observation[0]['touching_wall']


@pytest.fixture
def scene(make_scene):
  s = make_scene(small_layout(n_red=2))
  s.park_all()
  return s


@pytest.mark.parametrize('heading,felt', [(0, [1, 1]), (30, [0, 1]), (-30, [1, 0]),
                                          (80, [0, 1]), (90, [0, 0]), (180, [0, 0]),
                                          (-120, [0, 0])])
def test_a_wall_is_felt_in_the_front_quarter_it_lies_in(scene, heading, felt):
  # Heading 30 degrees (north of east): the east wall lies 30 degrees to the right.
  got = _against_east_wall(scene, heading)
  if heading == 0:       # dead ahead: the contact's bearing decides the side, one is felt
    assert got.sum() == 1
  else:
    np.testing.assert_array_equal(got, felt)


def test_nothing_is_felt_in_the_open(scene):
  scene.place_agent(0, 0.0, 0.0, 0.0)
  np.testing.assert_array_equal(scene.step().observation[0]['touching_wall'], [0, 0])


def _walk(scene, reflex, steps=40):
  """A wandering agent (no goal) placed facing into the east wall, `steps` steps."""
  agent = brain.make_learner(scene.vocabulary, np.random.default_rng(3), index=0,
                             teacher=None, params=brain.agent.Params(wall_reflex=reflex),
                             mode='imitate')
  _against_east_wall(scene, 10)
  felt, sources = 0, []
  for _ in range(steps):
    obs = scene.obs()
    felt += obs['touching_wall'].any()
    scene.step(agent.act(obs))
    sources.append(agent.motion_source)
  heading = np.degrees(scene.world.headings(scene.physics)[0])
  return felt, sources, heading


def test_the_reflex_turns_an_agent_away_from_the_wall_it_faces(scene):
  felt, sources, heading = _walk(scene, reflex=True)
  assert sources[0] == 'wall'
  assert abs(heading) > 85          # it has turned until the wall is beside or behind it
  assert felt < 30                  # and it is not pressed against it any more


def test_without_the_reflex_the_wanderer_stays_at_the_wall_longer(make_scene):
  with_reflex = make_scene(small_layout(n_red=2))
  with_reflex.park_all()
  without = make_scene(small_layout(n_red=2))
  without.park_all()
  felt_on, _, _ = _walk(with_reflex, reflex=True)
  felt_off, sources, _ = _walk(without, reflex=False)
  assert 'wall' not in sources
  assert felt_off > felt_on


def test_a_corner_does_not_trap_the_reflex(scene):
  # Facing into the south-east corner both walls are felt; one bout turns one way out.
  agent = brain.make_learner(scene.vocabulary, np.random.default_rng(3), index=0,
                             teacher=None, mode='imitate')
  lay = scene.task.layout
  edge = lay.arena_half_size - lay.reach_inset - lay.agent_radius - 0.002
  scene.place_agent(0, edge, -edge, np.radians(-45))
  scene.step()
  assert scene.obs()['touching_wall'].tolist() == [1, 1]
  turns = []
  for _ in range(80):
    action = agent.act(scene.obs())
    if agent.motion_source == 'wall':
      turns.append(np.sign(action[0] - action[1]))
    scene.step(action)
  assert len(set(turns)) == 1                      # one way, never back and forth
  assert not scene.obs()['touching_wall'].any()
  assert np.linalg.norm(scene.world.positions(scene.physics)[-1]) < np.sqrt(2) * edge - 0.05


def _against_laid_disc(make_scene, felt_walls):
  """Agent 0 picks up a red disc ahead, drops it (which sets it in place) and moves on
  into it: the `touching_wall` it then feels, and its `touching`."""
  stage = make_scene(small_layout(n_red=2, felt_walls=felt_walls))
  stage.park_all()
  stage.place_agent(0, 0.0, 0.0, 0.0)
  touch(stage, stage.disc_of('material', 'red'), bearing=np.radians(20))
  stage.step(stage.action(pick_up=1))
  assert stage.world.held[0] >= 0
  stage.step(stage.action(drop=1))
  assert stage.world.held[0] < 0
  for _ in range(3):
    obs = stage.step(stage.action(move_forward=2)).observation[0]
  assert obs['touching'].any()
  return obs['touching_wall']


def test_a_laid_disc_is_felt_as_a_wall_only_when_immovable_discs_are(make_scene):
  assert _against_laid_disc(make_scene, 'immovable').sum() == 1
  np.testing.assert_array_equal(_against_laid_disc(make_scene, 'reach'), [0, 0])


def test_a_loose_disc_is_not_felt_as_a_wall(make_scene):
  stage = make_scene(small_layout(n_red=2, felt_walls='immovable'))
  stage.park_all()
  stage.place_agent(0, 0.0, 0.0, 0.0)
  got = touch(stage, stage.disc_of('material', 'red'), bearing=np.radians(20))
  np.testing.assert_array_equal(got.observation[0]['touching_wall'], [0, 0])
  assert got.observation[0]['touching'].any()       # touched, but it can be pushed


def test_an_unknown_felt_walls_is_refused_by_name():
  with pytest.raises(ValueError, match="felt_walls 'glass'"):
    small_layout(felt_walls='glass')
