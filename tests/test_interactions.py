"""Pick up, drop, colour, eat, drink, pain, emotes, events and detection states."""

import numpy as np
import pytest

from vimaxson_mj import contract
from vimaxson_mj.world import drives
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj import vocabulary
from world_scenes import small_layout
from world_scenes import touch as _touch

EXTRA = (layout_lib.DiscGroup('food', count=1, region=(1.0, 1.0, 1.8, 1.8)),
         layout_lib.DiscGroup('water', count=1, region=(1.0, 1.0, 1.8, 1.8)),
         layout_lib.DiscGroup('sharp', count=1, region=(1.0, 1.0, 1.8, 1.8)))
#: Agent 0's row in agent 1's per-agent arrays (its own is row 0).
ZERO_IN_ONE = contract.agent_row(2, 1, 0)


@pytest.fixture
def scene(make_scene):
  s = make_scene(small_layout(EXTRA, n_agents=2, n_red=2),
                 drive_params=drives.DriveParams())
  s.park_all()
  s.place_agent(0, 0.0, 0.0, 0.0)
  s.place_agent(1, 0.0, -1.0, np.pi / 2)    # looking north at agent 0
  s.step()
  return s


def _performed(ts, scene, name, agent=0):
  v = scene.vocabulary
  names = v.interactions + vocabulary.EMOTES
  return ts.observation[agent]['performed'][names.index(name)]


def test_pick_up_welds_without_jump_and_carries(scene):
  red = scene.disc_of('material', 'red')
  ts = _touch(scene, red)
  assert ts.observation[0]['touching'][scene.vocabulary.sense_type_index('red')] == 1
  w, p = scene.world, scene.physics
  before = w.positions(p)[red].copy()
  ts = scene.step(scene.action(pick_up=1))
  assert _performed(ts, scene, 'pick_up') == 1
  assert np.linalg.norm(w.positions(p)[red] - before) < 5e-4    # no jump at the grasp
  assert ts.observation[0]['holding'][scene.vocabulary.sense_type_index('red')] == 1
  rel = w.positions(p)[red] - w.positions(p)[w.n_discs]
  for _ in range(30):
    scene.step(scene.action(move_forward=1, turn_left=4))
  rel_after = w.positions(p)[red] - w.positions(p)[w.n_discs]
  assert abs(np.linalg.norm(rel_after) - np.linalg.norm(rel)) < 2e-3   # carried rigidly
  assert np.linalg.norm(w.positions(p)[w.n_discs] - w.positions(p)[w.n_discs] * 0) > 0
  ts = scene.step(scene.action(drop=1))
  assert _performed(ts, scene, 'drop') == 1
  assert ts.observation[0]['holding'].sum() == 0


def test_interactions_that_do_not_apply_change_nothing(scene):
  w, p = scene.world, scene.physics
  state = p.data.qpos.copy(), w.types.copy(), w.drives.copy()
  ts = scene.step(scene.action(pick_up=1, drop=1, colour_green=1, eat=1, drink=1))
  for name in ('pick_up', 'drop', 'colour_green', 'eat', 'drink'):
    assert _performed(ts, scene, name) == 0, name
  np.testing.assert_array_equal(w.types, state[1])
  assert ts.observation[0]['events'].sum() == 0
  np.testing.assert_allclose(p.data.qpos, state[0], atol=1e-9)


def test_colour_held_else_touched_disc_changes_rendering(scene):
  w, p = scene.world, scene.physics
  red = scene.disc_of('material', 'red')
  _touch(scene, red)
  ts = scene.step(scene.action(colour_blue=1))   # touched, not held
  assert _performed(ts, scene, 'colour_blue') == 1
  assert w.types[red] == scene.vocabulary.sense_type_index('blue')
  np.testing.assert_allclose(p.model.geom_rgba[w.binding.visual_geoms[red]],
                             vocabulary.COLOUR_RGBA['blue'])
  _touch(scene, red)
  assert _performed(scene.step(scene.action(pick_up=1)), scene, 'pick_up') == 1
  ts = scene.step(scene.action(colour_yellow=1))  # held
  assert ts.observation[0]['holding'][scene.vocabulary.sense_type_index('yellow')] == 1
  np.testing.assert_allclose(p.model.geom_rgba[w.binding.visual_geoms[red]],
                             vocabulary.COLOUR_RGBA['yellow'])


def test_eat_lowers_hunger_and_food_reappears(scene):
  w, p = scene.world, scene.physics
  food = scene.disc_of('food')
  _touch(scene, food)
  hunger = w.drives[0, drives.HUNGER]
  where = w.positions(p)[food].copy()
  ts = scene.step(scene.action(eat=1))
  assert _performed(ts, scene, 'eat') == 1
  assert ts.observation[0]['body'][drives.HUNGER] < hunger - 0.1
  # It reappeared at a random free place: moved, and clear of every other object.
  xy = w.positions(p)
  assert np.linalg.norm(xy[food] - where) > 0.05
  gaps = np.linalg.norm(xy - xy[food], axis=1) - w.radius - w.radius[food]
  assert np.delete(gaps, food).min() > 0


def test_drink_lowers_thirst(scene):
  _touch(scene, scene.disc_of('water'))
  thirst = scene.world.drives[0, drives.THIRST]
  ts = scene.step(scene.action(drink=1))
  assert _performed(ts, scene, 'drink') == 1
  assert ts.observation[0]['body'][drives.THIRST] < thirst - 0.1


def test_needs_rise_over_time(scene):
  b0 = scene.obs()['body'].copy()
  for _ in range(10):
    scene.step()
  b1 = scene.obs()['body']
  assert b1[drives.HUNGER] > b0[drives.HUNGER] and b1[drives.THIRST] > b0[drives.THIRST]


def test_touching_and_picking_up_sharp_hurts(scene):
  sharp = scene.disc_of('sharp')
  assert scene.obs()['body'][drives.PAIN] == 0
  _touch(scene, sharp)
  ts = scene.step()
  touching_pain = ts.observation[0]['body'][drives.PAIN]
  assert touching_pain > 0
  _touch(scene, sharp)
  ts = scene.step(scene.action(pick_up=1))
  assert _performed(ts, scene, 'pick_up') == 1
  assert ts.observation[0]['body'][drives.PAIN] > touching_pain + 0.3


def test_events_seen_only_inside_field_of_view(scene):
  red = scene.disc_of('material', 'red')
  _touch(scene, red)
  ts = scene.step(scene.action(pick_up=1, grin=1))
  v = scene.vocabulary
  pick, red_t = v.interactions.index('pick_up'), v.sense_type_index('red')
  assert ts.observation[0]['events'][0, pick, red_t] == 1       # own event
  assert ts.observation[1]['events'][ZERO_IN_ONE, pick, red_t] == 1  # agent 1 looks at it
  assert ts.observation[1]['emotes'][ZERO_IN_ONE, 0] == 1
  scene.step(scene.action(drop=1))
  scene.place_agent(1, 0.0, -1.0, -np.pi / 2)                   # agent 1 turns away
  _touch(scene, red)
  ts = scene.step(scene.action(pick_up=1, grimace=1))
  assert ts.observation[0]['events'][0, pick, red_t] == 1
  assert ts.observation[1]['events'].sum() == 0
  assert ts.observation[1]['emotes'].sum() == 0
  assert ts.observation[1]['others_visible'][ZERO_IN_ONE] == 0
  assert ts.observation[1]['others_holding'][ZERO_IN_ONE].sum() == 0


def test_every_detection_input_reachable(scene):
  """Null, Touching_X, Holding_X and Carry_Bump_X all arise, and others see them."""
  v = scene.vocabulary
  red_t, brown_t = v.sense_type_index('red'), v.sense_type_index('brown')
  obs = scene.obs()
  assert obs['touching'].sum() == obs['holding'].sum() == obs['carry_bump'].sum() == 0
  red = scene.disc_of('material', 'red')
  ts = _touch(scene, red)
  assert ts.observation[0]['touching'][red_t] == 1
  assert ts.observation[1]['others_touching'][ZERO_IN_ONE, red_t] == 1
  ts = scene.step(scene.action(pick_up=1))
  assert ts.observation[0]['holding'][red_t] == 1
  assert ts.observation[0]['touching'][red_t] == 0               # a held disc is not touched
  assert ts.observation[1]['others_holding'][ZERO_IN_ONE, red_t] == 1
  # Carry the disc into the brown marker: move the agent so the held disc meets brown.
  brown = scene.disc_of('marker', 'brown')
  w, p = scene.world, scene.physics
  agent_xy = w.positions(p)[w.n_discs]
  held_xy = w.positions(p)[red]
  scene.place_disc(brown, *(held_xy + (held_xy - agent_xy) / np.linalg.norm(held_xy - agent_xy)
                            * (w.radius[red] + w.radius[brown] + 0.002)))
  ts = scene.step()
  assert ts.observation[0]['carry_bump'][brown_t] == 1
  assert ts.observation[1]['others_carry_bump'][ZERO_IN_ONE, brown_t] == 1
