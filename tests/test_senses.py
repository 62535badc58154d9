"""Vision geometry against the documented formula (senses.py), with teleported discs."""

import numpy as np
import pytest

from world_scenes import small_layout


@pytest.fixture
def scene(make_scene):
  s = make_scene(small_layout(n_red=2))
  s.park_all()
  s.place_agent(0, 0.0, 0.0, 0.0)
  return s


def _red(scene):
  return [i for i, d in enumerate(scene.world.discs) if d.colour == 'red']


def _sensors(scene, sense_type):
  ts = scene.step()
  vision = ts.observation[0]['vision']
  return vision[scene.vocabulary.vision_slice(sense_type)]


def _place_polar(scene, disc, bearing_deg, gap):
  r = scene.world.radius
  dist = gap + r[disc] + r[-1]
  b = np.radians(bearing_deg)
  scene.place_disc(disc, dist * np.cos(b), dist * np.sin(b))


def _expected(scene, bearing_deg, gap):
  rng = scene.task.layout.range
  return 1 - gap / rng, 1 - abs(bearing_deg) / 90


@pytest.mark.parametrize('bearing,side', [(45, 'left'), (10, 'left'), (-30, 'right'),
                                          (-89, 'right'), (89, 'left'), (0.0, 'right')])
def test_activation_formula_and_side(scene, bearing, side):
  red = _red(scene)
  _place_polar(scene, red[0], bearing, 0.5)
  d, a = _expected(scene, bearing, 0.5)
  got = _sensors(scene, 'red')
  want = [d, a, 0, 0] if side == 'left' else [0, 0, d, a]
  np.testing.assert_allclose(got, want, atol=1e-6)


@pytest.mark.parametrize('bearing', [91, 120, 180, -95, -150])
def test_nothing_seen_behind_the_180_degree_field(scene, bearing):
  _place_polar(scene, _red(scene)[0], bearing, 0.5)
  np.testing.assert_array_equal(_sensors(scene, 'red'), 0)


def test_closest_of_a_colour_wins_each_half(scene):
  red = _red(scene)
  _place_polar(scene, red[0], 30, 1.0)
  _place_polar(scene, red[1], 60, 0.4)
  d, a = _expected(scene, 60, 0.4)
  np.testing.assert_allclose(_sensors(scene, 'red')[:2], [d, a], atol=1e-6)


def test_sensor_names_follow_the_paper():
  from vimaxson_mj import vocabulary
  v = vocabulary.Vocabulary()
  assert v.vision_codes[:4] == ('RDL', 'RAL', 'RDR', 'RAR')
  assert v.vision_sensors[4:8] == ('Brown_Distance_Left', 'Brown_Angle_Left',
                                   'Brown_Distance_Right', 'Brown_Angle_Right')
  assert v.vision_codes[4:8] == ('BDL', 'BAL', 'BDR', 'BAR')


def test_markers_and_agents_are_seen(make_scene):
  s = make_scene(small_layout(n_agents=2))
  s.park_all()
  s.place_agent(0, -1.35, 1.0, np.pi / 2)     # facing north, brown up-left, green up-right
  s.place_agent(1, -1.35, 0.3, 0.0)           # behind agent 0
  vision = s.step().observation[0]['vision']
  v = s.vocabulary
  assert vision[v.vision_slice('brown')][0] > 0 and vision[v.vision_slice('brown')][2] == 0
  assert vision[v.vision_slice('green')][2] > 0 and vision[v.vision_slice('green')][0] == 0
  np.testing.assert_array_equal(vision[v.vision_slice('agent')], 0)
  vision1 = s.timestep.observation[1]['vision']
  assert vision1[v.vision_slice('agent')].max() > 0   # agent 1 looks east, sees 0 on its left


def _scene_with(make_scene, **layout):
  s = make_scene(small_layout(n_red=2, **layout))
  s.park_all()
  s.place_agent(0, 0.0, 0.0, 0.0)
  return s


@pytest.mark.parametrize('occlusion', [False, True])
def test_a_nearer_disc_hides_the_one_behind_only_with_occlusion(make_scene, occlusion):
  s = _scene_with(make_scene, occlusion=occlusion)
  near, far = _red(s)
  _place_polar(s, near, 20, 0.3)
  # Behind the near disc, on the same ray from the agent's centre.
  _place_polar(s, far, 20, 0.7)
  green = s.disc_of('marker', 'green')
  s.place_disc(green, 1.3, np.tan(np.radians(20)) * 1.3 - 0.02)   # on the ray: hidden
  got = _sensors(s, 'red')
  np.testing.assert_allclose(got[:2], _expected(s, 20, 0.3), atol=1e-6)
  green_left = _sensors(s, 'green')[:2]
  assert (green_left[0] == 0) == occlusion, green_left


def test_occlusion_spares_what_lies_beside_the_nearer_disc(make_scene):
  # Each half reads its own closest, so the other half's disc is read unless hidden
  # (in the whole field the nearer disc would be the one read anyway).
  s = _scene_with(make_scene, occlusion=True, closest='each-half')
  near, far = _red(s)
  _place_polar(s, near, 20, 0.3)
  _place_polar(s, far, -25, 0.7)      # the other half: nothing in front of it
  np.testing.assert_allclose(_sensors(s, 'red')[2:], _expected(s, -25, 0.7), atol=1e-6)


@pytest.mark.parametrize('gap', [0.05, 0.2, 1.0, 2.5])
def test_apparent_size_distance_reads_the_angular_size(make_scene, gap):
  s = _scene_with(make_scene, distance_sense='apparent-size')
  red = _red(s)[0]
  _place_polar(s, red, 30, gap)
  r, ra = s.world.radius[red], s.world.radius[-1]
  want = np.arcsin(r / (gap + r + ra)) / np.arcsin(r / (r + ra))
  np.testing.assert_allclose(_sensors(s, 'red')[:2], [want, 1 - 30 / 90], atol=1e-6)


def test_apparent_size_falls_steeply_near_and_slowly_far():
  from vimaxson_mj.world.senses import synthesis as senses
  distance = np.array([[0.2, 0.4, 2.0, 4.0]])
  radius = np.full(4, 0.08)
  got = senses.apparent_size(distance, radius, np.full((1, 4), 0.2), 10.0)[0]
  assert got[0] == 1.0 and got[0] - got[1] > 0.4 and got[2] - got[3] < 0.06, got


def test_bad_distance_sense_is_refused():
  with pytest.raises(ValueError, match="unknown distance_sense 'sonar'"):
    small_layout(distance_sense='sonar')


@pytest.mark.parametrize('closest', ['each-half', 'whole-field'])
def test_whole_field_reads_only_the_one_closest_disc(make_scene, closest):
  s = _scene_with(make_scene, closest=closest)
  near, far = _red(s)
  _place_polar(s, near, -25, 0.3)
  _place_polar(s, far, 20, 0.7)       # the other half, further
  got = _sensors(s, 'red')
  np.testing.assert_allclose(got[2:], _expected(s, -25, 0.3), atol=1e-6)
  want_left = _expected(s, 20, 0.7) if closest == 'each-half' else (0, 0)
  np.testing.assert_allclose(got[:2], want_left, atol=1e-6)


def test_bad_closest_is_refused():
  with pytest.raises(ValueError, match="unknown closest 'nearest'"):
    small_layout(closest='nearest')


@pytest.mark.parametrize('below,seen', [(0.35, True), (0.15, False)])
def test_a_disc_another_agent_carries_over_the_body_is_not_seen(make_scene, below, seen):
  from world_scenes import touch
  s = make_scene(small_layout(n_agents=2))
  s.park_all()
  s.place_agent(1, 0.6, 0.0, np.pi)          # facing west
  red = _red(s)[0]
  s.place_agent(0, -1.0, -1.0, np.pi)        # out of the way while agent 1 picks up
  touch(s, red, agent=1)
  s.step(s.action(), s.action(pick_up=1))
  held = s.world.positions(s.physics)[red]
  # Agent 0 faces north below the held disc: overlapped by it (lifted over the body, above
  # the eyes) or clear of it.
  s.place_agent(0, held[0], held[1] - below, np.pi / 2)
  red_vision = s.step().observation[0]['vision'][s.vocabulary.vision_slice('red')]
  assert (red_vision.max() > 0) == seen, red_vision
