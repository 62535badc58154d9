"""The floor and the boundary: resting discs resist shoving, carried discs stay inside."""

import numpy as np
import pytest

from vimaxson_mj.world import physics_params
from world_scenes import small_layout


def _drive_into_disc(make_scene, friction):
  """An agent drives at full speed into a resting red disc; how far the disc went in the
  last 40 of 60 steps (after the impact, which gives a little)."""
  s = make_scene(small_layout(),
                 physics_params=physics_params.PhysicsParams(floor_friction=friction))
  s.park_all()
  red = s.disc_of('material', 'red')
  s.place_agent(0, 0.0, 0.0, 0.0)
  s.place_disc(red, 0.25, 0.0)
  return _pushed(s, red)


def _pushed(s, disc):
  """How far `disc` moves in the last 40 of 60 full-speed forward steps of agent 0."""
  for _ in range(20):
    s.step(s.action(move_forward=4))
  start = s.world.positions(s.physics)[disc].copy()
  for _ in range(40):
    s.step(s.action(move_forward=4))
  return np.linalg.norm(s.world.positions(s.physics)[disc] - start)


def test_dry_floor_friction_above_the_drive_holds_a_resting_disc(make_scene):
  assert _drive_into_disc(make_scene, 80.0) < 0.002
  # Without it (viscous drag only, the default) the same push moves the disc.
  assert _drive_into_disc(make_scene, 0.0) > 0.05


def test_carried_disc_stays_inside_the_arena(make_scene):
  s = make_scene(small_layout())
  s.park_all()
  red = s.disc_of('material', 'red')
  s.place_agent(0, 0.0, 1.4, np.pi / 2)            # facing the north wall
  s.place_disc(red, 0.0, 1.4 + 0.12 + 0.08 + 0.003)
  s.step()
  s.step(s.action(pick_up=1))
  assert s.world.held[0] == red
  half = s.task.layout.arena_half_size
  worst = 0.0
  for k in range(80):                               # into the wall, then along it
    s.step(s.action(move_forward=4, turn_left=4 if k > 40 else 0))
    worst = max(worst, np.abs(s.world.positions(s.physics)[red]).max() + 0.08)
  assert worst <= half + 0.01                      # 1 cm of contact give at most



def _laying_scene(make_scene, laid):
  """A scene whose agent has picked up a red disc in front of it and laid it again."""
  s = make_scene(small_layout(),
                 physics_params=physics_params.PhysicsParams(laid_friction=laid))
  s.park_all()
  red = s.disc_of('material', 'red')
  s.place_agent(0, 0.0, 0.0, 0.0)
  s.place_disc(red, 0.12 + 0.08 + 0.003, 0.0)
  s.step()
  s.step(s.action(pick_up=1))
  assert s.world.held[0] == red
  s.step(s.action(drop=1))
  assert s.world.held[0] == -1
  return s, red


def _push_laid_disc(make_scene, laid):
  """An agent lays a red disc, backs off, then drives into it at full speed; how far the
  disc went in the last 40 of 60 steps of the push."""
  s, red = _laying_scene(make_scene, laid)
  for _ in range(15):
    s.step(s.action(move_forward=-4))
  return _pushed(s, red)


def test_a_laid_disc_is_set_in_place(make_scene):
  assert _push_laid_disc(make_scene, 80.0) < 0.002
  # Laid as loose as the rest (laid_friction 0), the same push moves it.
  assert _push_laid_disc(make_scene, 0.0) > 0.05


def test_picking_up_a_laid_disc_frees_it(make_scene):
  s, red = _laying_scene(make_scene, 80.0)
  s.step(s.action(pick_up=1))
  assert s.world.held[0] == red
  start = s.world.positions(s.physics)[red].copy()
  for _ in range(20):
    s.step(s.action(move_forward=4))
  assert np.linalg.norm(s.world.positions(s.physics)[red] - start) > 0.1
