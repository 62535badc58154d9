"""How turn activations above 1 meet the 4-degree cap (brain/adapter.py), in physics."""

import numpy as np
import pytest

from vimaxson_mj import brain
from vimaxson_mj.experiments import wall as experiment
from world_scenes import small_layout


def _turn_between_two_near_discs(make_scene, saturation, steps=10):
  """Degrees a teacher approaching red turns in `steps` steps with a red disc close on
  each side: 20 degrees to its left and 50 to its right. Each half reads its own disc
  (closest 'each-half', with the uncentred noise it was measured with), so both turns
  are driven; in the whole field one disc of the two is read."""
  stage = make_scene(small_layout(n_red=2, closest='each-half'))
  stage.park_all()
  stage.place_agent(0, 0.0, 0.0, 0.0)
  left, right = np.flatnonzero(stage.world.objects.of_kind('material'))[:2]
  for disc, bearing in ((left, 20.0), (right, -50.0)):
    b = np.radians(bearing)
    stage.place_disc(disc, 0.4 * np.cos(b), 0.4 * np.sin(b))
  stage.step()
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, stage.vocabulary,
                               np.random.default_rng(0), index=0,
                               params=brain.agent.Params(
                                   noise=brain.agent.TEACHER_NOISE, exploration='turns',
                                   noise_centred=False, turn_saturation=saturation))
  start = stage.world.headings(stage.physics)[0]
  for _ in range(steps):
    stage.step(teacher.act(stage.obs()))
  assert teacher.motion_source == 'policy'
  return np.degrees(stage.world.headings(stage.physics)[0] - start)


def test_clipped_turns_cancel_between_two_near_discs(make_scene):
  # Both turn outputs are above 1 (angle + distance), so both give 4 degrees.
  assert abs(_turn_between_two_near_discs(make_scene, 'clip')) < 1.0


def test_scaled_turns_steer_toward_the_nearer_bearing(make_scene):
  # Scaled by the larger, the left turn keeps 4 degrees and the right its proportion.
  assert _turn_between_two_near_discs(make_scene, 'scale') > 4.0


def test_an_unknown_saturation_is_refused_by_name():
  with pytest.raises(ValueError, match="turn saturation 'soft'"):
    brain.agent.Params(turn_saturation='soft')
  with pytest.raises(ValueError, match="turn saturation 'soft'"):
    experiment.Settings(turn_saturation='soft')
