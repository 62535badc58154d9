"""The completed wall: discs linked end to end, in constructed physical scenes."""

import vimaxson_mj  # noqa: F401

import numpy as np
import pytest

from vimaxson_mj.world import chain
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import layout as layout_lib
from world_scenes import Stage

R = 0.08                      # disc radius
ENDS = ((-0.6, 0.0), (0.6, 0.0))  # brown, green: surfaces 1.04 m apart


def _layout(n_red=8):
  """Brown and green ends 1.2 m apart across the arena's middle, red discs to the south."""
  groups = (layout_lib.DiscGroup('marker', colour='brown', positions=(ENDS[0],), fixed=True),
            layout_lib.DiscGroup('marker', colour='green', positions=(ENDS[1],), fixed=True),
            layout_lib.DiscGroup('material', colour='red', count=n_red,
                                 region=(-1.8, -1.8, 1.8, -1.0)))
  return layout_lib.Layout(groups=groups, n_agents=1, agent_region=(1.0, 1.0, 1.8, 1.8))


def _row(n=6, y=0.0):
  """Centres of `n` discs spaced evenly between the ends' surfaces, at height `y`."""
  span = (ENDS[1][0] - R) - (ENDS[0][0] + R)
  gap = (span - n * 2 * R) / (n + 1)
  x0 = ENDS[0][0] + R + gap + R
  return [(x0 + k * (2 * R + gap), y) for k in range(n)]


@pytest.fixture
def scene():
  return Stage(_layout())


def _lay(scene, points, colour='green'):
  """Puts red discs at `points`, paints them `colour`, parks the rest; one step."""
  scene.park_all()
  reds = [i for i, d in enumerate(scene.world.discs) if d.kind == 'material']
  for d, (x, y) in zip(reds, points):
    scene.place_disc(d, x, y)
    scene.world.types[d] = scene.vocabulary.sense_type_index(colour)
  scene.step()
  return reds[:len(points)]


def test_a_complete_chain_is_complete(scene):
  discs = _lay(scene, _row())
  assert scene.task.complete and scene.task.done()
  # Listed from the green end, the wall is the chain.
  assert list(scene.task.wall) == discs[::-1]
  found = scene.task.find_wall(scene.physics)
  assert found.chain == discs[::-1]
  assert scene.timestep.last()


def test_one_gap_leaves_the_wall_incomplete(scene):
  points = _row()
  del points[3]
  discs = _lay(scene, points)
  assert not scene.task.complete and not scene.timestep.last()
  # Both pieces still join an end: three from brown, two from green.
  assert sorted(scene.task.wall) == sorted(discs)


def test_a_chain_off_the_line_is_no_wall(scene):
  _lay(scene, _row(y=0.5))           # 2 agent diameters off: outside the corridor
  assert not scene.task.complete and len(scene.task.wall) == 0


def test_red_discs_in_line_are_no_wall(scene):
  _lay(scene, _row(), colour='red')
  assert not scene.task.complete and len(scene.task.wall) == 0


def test_a_crooked_complete_chain_is_complete_and_measured(scene):
  points = [(x, 0.05 * (-1) ** k) for k, (x, _) in enumerate(_row())]
  _lay(scene, points)
  assert scene.task.complete
  result = chain.straightness(np.array(points), np.array(ENDS), 0.24)
  assert result == pytest.approx(0.05 / 0.24, rel=1e-3)


def test_links_use_the_stated_tolerance():
  xy = [(0.0, 0.0), (2 * R + chain.JOIN_TOLERANCE - 1e-4, 0.0),
        (4 * R + 2 * chain.JOIN_TOLERANCE + 1e-3, 0.0)]
  linked = chain.links(xy, R)
  assert linked[0, 1] and not linked[1, 2]


def test_wall_of_pure_geometry():
  ends_xy = np.array(ENDS)
  row = np.array(_row())
  xy = np.concatenate([ends_xy, row])
  wall = chain.Wall(range(2, 8), xy, np.full(8, R), ends=(1, 0))
  assert wall.complete and list(wall.discs) == [7, 6, 5, 4, 3, 2]
  broken = chain.Wall([2, 3, 5, 6, 7], xy, np.full(8, R), ends=(1, 0))
  assert not broken.complete and broken.chain == []
  assert list(broken.discs) == [7, 6, 5, 3, 2]


def test_fewest_discs_of_the_default_arena():
  lay = layout_lib.wall_layout()
  d = np.linalg.norm(np.subtract(layout_lib.WALL_GREEN, layout_lib.WALL_BROWN))
  assert chain.min_discs(d, lay.disc_radius, lay.disc_radius) >= 8
  assert chain.min_discs(1.2, R, R) == 5          # (1.2 - 0.2) / 0.2


@pytest.mark.parametrize('kwargs,message', [
    (dict(green=(0.0, 2.5)), 'not inside the arena'),
    (dict(n_red=5), 'needs at least 8 material discs; the layout has 5'),
    (dict(green=(0.0, -0.15)), 'overlap'),
])
def test_impossible_walls_refused_before_simulating(kwargs, message):
  with pytest.raises(ValueError, match=message):
    Stage(layout_lib.wall_layout(n_agents=1, **kwargs))


def test_experiment_refuses_scarce_material():
  with pytest.raises(ValueError, match='needs at least 8 material discs'):
    experiment.Settings(n_red=4)
  assert experiment.Settings(n_red=4, wall_length=3).n_red == 4
