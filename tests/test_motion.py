"""The paper's motion model, and the physical drive tracking it."""

import numpy as np
import pytest

from vimaxson_mj import motion
from world_scenes import small_layout


def test_paper_example_combines_commands():
  turn, forward = motion.net_motion([1.8, 3.2, 1.6])
  assert turn == pytest.approx(-1.4)      # 1.4 degrees to the right
  assert forward == pytest.approx(2.1)    # 1.6 + 0.1 * (3.2 + 1.8)


def test_commands_clip_to_model_ranges():
  np.testing.assert_array_equal(motion.clip_command([9, -1, 5]), [4, 0, 4])


@pytest.mark.parametrize('command', [(0, 0, 4), (4, 0, 0), (0, 4, 2), (1.8, 3.2, 1.6),
                                     (2, 0, 1), (0.5, 0, 0.5)])
def test_drive_tracks_command_in_free_space(make_scene, command):
  scene = make_scene(small_layout())
  scene.park_all()
  scene.place_agent(0, 0.0, -0.5, 0.3)
  unit = motion.unit_length(scene.task.layout.agent_radius)
  want_turn, want_forward = motion.net_motion(command)
  act = scene.action(turn_left=command[0], turn_right=command[1], move_forward=command[2])
  for step in range(8):
    x0 = scene.world.positions(scene.physics)[-1].copy()
    h0 = scene.world.headings(scene.physics)[0]
    scene.step(act)
    x1 = scene.world.positions(scene.physics)[-1]
    h1 = scene.world.headings(scene.physics)[0]
    if step < 3:
      continue  # the servos settle in the first steps
    turn = np.degrees(np.angle(np.exp(1j * (h1 - h0))))
    chord = (h0 + h1) / 2
    forward = np.dot(x1 - x0, [np.cos(chord), np.sin(chord)]) / unit
    assert abs(turn - want_turn) <= 0.1 * abs(want_turn) + 1e-9
    assert abs(forward - want_forward) <= 0.1 * abs(want_forward) + 1e-9
