"""tasks.stray_trace in real physics: what the eyes read at each brown bump in a small
arena with and without the stray green disc, and when a disc is shut in."""

import numpy as np
import pytest

import world_scenes
from tasks import stray_trace
from vimaxson_mj.experiments import wall as experiment


def small(scenario, max_steps):
  """The small arena's settings with conjunctive detection for every agent."""
  return experiment.Settings(arena='small', n_red=8, max_steps=max_steps, scenario=scenario,
                             conjunctive='all')


def test_in_the_default_scene_the_eyes_read_the_green_end_then_the_wall():
  r = stray_trace.trace('A', 0, small('default', 3000))
  assert r['steps'] is not None and r['misplaced'] == 0
  assert r['eyes']['end'] == 1 and set(r['eyes']) == {'end', 'wall'}


def test_with_the_stray_a_brown_holder_reads_it_and_then_the_drop_it_misplaced():
  """Conjunctive detection keeps the red carrier from dropping at the stray, but the
  agent holding brown reads the stray as the closest green, drops there, and the next
  one reads that misplaced disc (section 6.1's failure, one step later)."""
  r = stray_trace.trace('A', 0, small('stray-green', 1000))
  assert r['eyes'].get('stray', 0) >= 1 and r['eyes'].get('misplaced', 0) >= 1
  assert r['misplaced'] >= 2
  assert set(r['greened']) == {'brown'}          # no red carrier coloured at the stray


def test_a_disc_ringed_by_six_others_is_shut_in_and_by_five_is_not():
  stage = world_scenes.Stage(world_scenes.small_layout(n_red=6))
  w = stage.world
  brown, red = stage.disc_of('marker', 'brown'), np.flatnonzero(w.movable)
  stage.place_disc(brown, 0.0, 0.0)
  radius = float(w.radius[red[0]])
  xy = lambda: w.positions(stage.physics)
  assert stray_trace.free_degrees(w, xy(), brown, radius) == 360
  ring = (w.radius[brown] + radius) * 1.001
  for k, disc in enumerate(red):
    angle = k * np.pi / 3
    stage.place_disc(disc, ring * np.cos(angle), ring * np.sin(angle))
  assert stray_trace.free_degrees(w, xy(), brown, radius) == 0
  assert stray_trace.free_degrees(w, xy(), brown, radius, ignore=[red[0]]) > 0


def test_a_bad_case_is_refused_before_running(capsys):
  with pytest.raises(SystemExit):
    stray_trace.main(['--case', 'D'])
  assert '--case must be one of' in capsys.readouterr().err


def test_a_case_summary_gives_walls_steps_and_the_misplaced_drops_interval():
  run = lambda steps, misplaced, shut: dict(case='B', steps=steps, misplaced=misplaced,
                                            enclosed_at=shut, eyes={'wall': 2},
                                            greened={'brown': 1})
  text = stray_trace.summary([run(4000, 0, None), run(None, 2, 300), run(6000, 1, None)])
  assert text.startswith('B: complete 2/3, mean steps 5000, misplaced drops 1.0 (-1.5-3.5)')
  assert "brown shut in 1/3; eyes at colour_brown {'wall': 6}" in text
