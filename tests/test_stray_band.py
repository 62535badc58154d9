"""The 'stray-green-band' scenario: its stray green disc lies on the wall's axis in the
middle of the red band, where the eyes of a holder of brown at brown do not reach it from
the default band; in real physics (the small arena) the simple rule colours red green
there and conjunctive detection does not; bad scenarios and arenas are refused."""

import numpy as np
import pytest

from tasks import stray_trace
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import layout as layout_lib


def settings(scenario, arena='small', **kwargs):
  """The scenario's settings in `arena` (the small one with 8 red discs by default)."""
  n_red = 8 if arena == 'small' else None
  return experiment.Settings(arena=arena, n_red=n_red, scenario=scenario, **kwargs)


def loose_green_xy(scenario, arena='small'):
  """(K, 2) positions of the movable green discs in the reset world of a case A run."""
  run = experiment.Run('A', 0, settings(scenario, arena))
  world = run.world
  green = world.vocabulary.sense_type_index('green')
  xy = world.positions(run.env.physics)[:world.n_discs]
  return xy[world.movable & (world.types[:world.n_discs] == green)]


@pytest.mark.parametrize('arena, where', [('small', (0.0, -0.825)),
                                          ('north-south', (0.0, -1.25))])
def test_the_band_stray_lies_on_the_axis_at_the_middle_of_the_red_band(arena, where):
  # small: brown (0, -0.2), band y in [-1.1, -0.55]; default: brown (0, -0.2), band
  # y in [-1.9, -0.6]: the axis past brown enters the band 0.35 / 0.4 m from brown and
  # leaves it 0.9 / 1.7 m from brown.
  xy = loose_green_xy('stray-green-band', arena)
  assert xy.shape == (1, 2)
  np.testing.assert_allclose(xy[0], where, atol=1e-3)


def test_the_old_stray_stays_045_m_south_of_brown():
  np.testing.assert_allclose(loose_green_xy('stray-green')[0], (0.0, -0.65), atol=1e-3)
  assert loose_green_xy('default').shape == (0, 2)


def test_in_the_default_band_a_holder_of_brown_at_brown_has_the_stray_behind_it():
  """An agent whose disc touches brown has its centre d from brown; a disc D past brown on
  the axis is in its 180-degree field only when it came from more than acos(d / D) off
  the axis: more than the widest bearing of the band from brown."""
  lay = experiment.scene_layout(settings('stray-green-band', 'north-south'), 2)
  brown = np.array(layout_lib.WALL_BROWN)
  stray = np.array(experiment.band_stray_xy(lay))
  brown_radius = lay.disc_radius_of(next(g for g in lay.groups if g.colour == 'brown'))
  d = brown_radius + 2 * lay.disc_radius + lay.agent_radius   # brown, carried disc, agent
  off_axis = np.degrees(np.arccos(d / np.linalg.norm(stray - brown)))
  x0, y0, x1, y1 = layout_lib.WALL_MATERIAL_REGION
  corners = np.array([(x, y) for x in (x0, x1) for y in (y0, y1)]) - brown
  widest = np.degrees(np.max(np.arctan2(np.abs(corners[:, 0]), -corners[:, 1])))
  assert widest < off_axis
  assert np.linalg.norm(stray - brown) < np.linalg.norm(np.array(layout_lib.WALL_GREEN)
                                                        - brown)


def test_at_the_band_stray_the_simple_rule_colours_red_green_and_conjunctions_do_not():
  simple = stray_trace.trace('A', 0, settings('stray-green-band', max_steps=800,
                                              conjunctive='none'))
  conjoined = stray_trace.trace('A', 0, settings('stray-green-band', max_steps=800,
                                                 conjunctive='all'))
  assert simple['greened'].get('red', 0) >= 1
  assert 'red' not in conjoined['greened']
  for r in (simple, conjoined):              # a bearing from brown at every brown bump
    assert len(r['brown_bearings']) == len(r['eyes_order']) == sum(r['eyes'].values()) >= 1
    assert all(0 <= b <= 180 for b in r['brown_bearings'])


def test_an_arena_without_a_red_band_is_refused_for_the_band_stray():
  with pytest.raises(ValueError, match="'stray-green-band' needs an arena whose red discs"):
    experiment.Settings(arena='east-west', scenario='stray-green-band')


def test_a_bad_scenario_is_refused_before_running(capsys):
  with pytest.raises(SystemExit):
    stray_trace.main(['--scenario', 'stray-green-middle'])
  err = capsys.readouterr().err
  assert "invalid choice: 'stray-green-middle'" in err and 'stray-green-band' in err


def test_an_unknown_scenario_setting_names_the_valid_ones():
  with pytest.raises(ValueError, match="unknown scenario 'band'.*stray-green-band"):
    experiment.Settings(scenario='band')
