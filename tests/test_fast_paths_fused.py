"""The control step's fused and Python paths (the speed work's sixth round) against the
numpy code they replace: the same values, bit for bit, on random cases with ties and zeros."""

import vimaxson_mj  # noqa: F401

import collections

import numpy as np
import pytest

from vimaxson_mj.world import chain
from vimaxson_mj import motion
from vimaxson_mj.world.senses import synthesis as senses
from vimaxson_mj.environments import suite
from vimaxson_mj import ufuncs
from vimaxson_mj import vocabulary as vocabulary_lib
from vimaxson_mj.brain import adapter as adapter_lib
from vimaxson_mj.world import actuation


def _same(a, b):
  """Whether two arrays hold the same bits in the same shape and dtype."""
  a, b = np.asarray(a), np.asarray(b)
  return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def _relative_geometry(agent_xy, heading_cos_sin, object_xy):
  """`senses.relative_geometry` as the release before computed it."""
  dx = object_xy[None, :, 0] - agent_xy[:, None, 0]
  dy = object_xy[None, :, 1] - agent_xy[:, None, 1]
  c, s = heading_cos_sin[:, 0:1], heading_cos_sin[:, 1:2]
  return np.hypot(dx, dy), np.arctan2(dy * c - dx * s, dx * c + dy * s)


def _vision(gap, bearing, seen, types, n_types, distance_activation, per_half=True):
  """`senses.vision` with its bins from `np.nonzero` (the release before)."""
  n_bins = gap.shape[0] * n_types * 2
  agent, obj = np.nonzero(seen)
  b, g = bearing[seen], gap[seen]
  bins = (agent * n_types + types[obj]) * 2 + (b <= 0)
  closest = np.full(n_bins, np.inf)
  np.minimum.at(closest, bins, g)
  if not per_half:
    both = np.minimum(closest[0::2], closest[1::2])
    closest[0::2] = closest[1::2] = both
  winner = g == closest[bins]
  at = bins[winner]
  out = np.zeros((n_bins, 2))
  out[at, 0] = distance_activation[seen][winner]
  out[at, 1] = np.maximum(1.0 - np.abs(b[winner]) / senses.HALF_FIELD, 0.0)
  return out.reshape(gap.shape[0], 4 * n_types)


def test_relative_geometry_as_before():
  rng = np.random.default_rng(0)
  for _ in range(500):
    n_agents, n_objects = rng.integers(1, 4), rng.integers(1, 40)
    objects = np.round(rng.uniform(-2, 2, (n_objects, 2)), rng.integers(1, 4))
    agents = objects[rng.choice(n_objects, n_agents)] if rng.random() < 0.3 else \
        rng.uniform(-2, 2, (n_agents, 2))
    heading = rng.uniform(-np.pi, np.pi, n_agents)
    cos_sin = np.stack([np.cos(heading), np.sin(heading)], axis=1)
    for got, want in zip(senses.relative_geometry(agents, cos_sin, objects),
                         _relative_geometry(agents, cos_sin, objects)):
      assert _same(got, want)


@pytest.mark.parametrize('per_half', [True, False])
def test_vision_bins_as_before(per_half):
  rng = np.random.default_rng(1)
  for _ in range(1500):
    n_agents, n_objects, n_types = rng.integers(1, 4), rng.integers(1, 30), rng.integers(1, 9)
    gap = np.round(rng.uniform(-0.1, 3.0, (n_agents, n_objects)), 1)     # ties
    bearing = np.round(rng.uniform(-np.pi, np.pi, (n_agents, n_objects)), 1)
    bearing[rng.random(bearing.shape) < 0.1] = 0.0
    seen = rng.random((n_agents, n_objects)) < rng.uniform(0, 1)
    types = rng.integers(0, n_types, n_objects)
    activation = senses.linear_distance(gap, 2.0)
    got = senses.vision(gap, bearing, seen, types, n_types, activation, per_half)
    assert _same(got, _vision(gap, bearing, seen, types, n_types, activation, per_half))


def test_vision_bins_follow_a_change_of_types():
  gap, bearing = np.array([[0.5, 0.2]]), np.array([[0.3, 0.3]])
  seen = np.ones((1, 2), dtype=bool)
  types = np.array([0, 1])
  first = senses.vision(gap, bearing, seen, types, 2, senses.linear_distance(gap, 2.0))
  types[1] = 0                                   # a disc coloured: its bin changes
  again = senses.vision(gap, bearing, seen, types, 2, senses.linear_distance(gap, 2.0))
  assert _same(again, _vision(gap, bearing, seen, types, 2, senses.linear_distance(gap, 2.0)))
  assert not _same(first, again)


def test_any_of_as_the_method():
  rng = np.random.default_rng(2)
  for _ in range(2000):
    values = rng.choice([0.0, -0.0, 1.0, np.nan, -2.5], rng.integers(0, 8))
    assert ufuncs.any_of(values) == values.any()
    assert ufuncs.any_of(values > 0) == (values > 0).any()


def test_motion_command_as_numpy():
  """`net_motion_rows` and the servo commands in Python floats as `net_motion`, then
  ``forward * unit / dt`` and ``np.radians(turn) / dt`` in numpy."""
  rng = np.random.default_rng(3)
  unit, dt = motion.unit_length(0.15), 0.05
  for _ in range(3000):
    raw = rng.choice([rng.uniform(-6, 6), 0.0, -0.0, 4.0, rng.uniform(0, 1e-300)],
                     (rng.integers(1, 4), 3))
    clipped = motion.clip_command(raw)
    turn, forward = motion.net_motion(clipped)
    turns, forwards = motion.net_motion_rows(clipped.tolist())
    assert _same(turns, turn) and _same(forwards, forward)
    assert _same([f * unit / dt for f in forwards], forward * unit / dt)
    assert _same([t * actuation.DEGREE / dt for t in turns], np.radians(turn) / dt)


def test_adapter_checks_any_mapping_and_refuses_the_rest():
  vocabulary = vocabulary_lib.Vocabulary()
  adapter = adapter_lib.Adapter(vocabulary, 0)
  obs = adapter_lib.empty_observation(vocabulary, 0)

  class Frozen(collections.abc.Mapping):
    """A read-only Mapping that is no dict."""

    def __getitem__(self, key):
      return obs[key]

    def __iter__(self):
      return iter(obs)

    def __len__(self):
      return len(obs)

  for mapping in (obs, collections.OrderedDict(obs), Frozen()):
    adapter.check(mapping)
  for wrong in (list(obs.values()), None):
    with pytest.raises(ValueError, match='must be a dict'):
      adapter.check(wrong)


class _Walls:
  """`chain.Walls` as the release before kept the last wall: while the nodes' positions
  are the same bytes, or their links compute the same."""

  def __init__(self, tolerance=chain.JOIN_TOLERANCE):
    self._tolerance = tolerance
    self._last = self._where = None

  def find(self, candidates, xy, radius, ends):
    """The wall, the last one while its nodes and links hold."""
    nodes = chain.wall_nodes(candidates, ends)
    node_xy, node_radius = np.asarray(xy, dtype=float)[nodes], np.asarray(radius)[nodes]
    where = node_xy.tobytes() + node_radius.tobytes()
    last = self._last
    if last is not None and where == self._where and _same(last.nodes, nodes):
      return last
    linked = chain.links(node_xy, node_radius, self._tolerance)
    if last is None or not (_same(last.nodes, nodes) and _same(last.linked, linked)):
      self._last = chain.Wall.of_links(nodes, linked)
    self._where = where
    return self._last


def _chain_scene(rng, n):
  """Discs along a line, some gaps close to the tolerance (ends first)."""
  radius = np.full(n, 0.08)
  step = 2 * 0.08 + chain.JOIN_TOLERANCE + rng.choice([-1e-3, -1e-12, 0.0, 1e-12, 1e-3], n)
  xy = np.stack([np.cumsum(step), rng.uniform(-1e-3, 1e-3, n)], axis=1)
  return xy, radius


def test_walls_kept_while_settled_as_before():
  """The same walls, and the same wall object kept, as the release before, over random
  moves: none, below rounding, small, near a link's tolerance, large, NaN."""
  rng = np.random.default_rng(4)
  for _ in range(60):
    n = rng.integers(3, 14)
    xy, radius = _chain_scene(rng, n)
    ours, theirs = chain.Walls(), _Walls()
    last_ours = last_theirs = None
    for _ in range(60):
      move = rng.choice([0.0, 1e-15, 1e-10, 1e-6, 1e-3, 3e-2])
      xy = xy + move * rng.standard_normal(xy.shape) * (rng.random(xy.shape) < 0.5)
      if rng.random() < 0.02:
        xy[rng.integers(n), 0] = np.nan
      candidates = np.flatnonzero(rng.random(n - 2) < 0.9) + 2
      got, want = ours.find(candidates, xy, radius, [0, 1]), theirs.find(
          candidates, xy, radius, [0, 1])
      assert _same(got.discs, want.discs) and got.complete == want.complete
      assert _same(got.linked, want.linked) and got.chain == want.chain
      assert (got is last_ours) == (want is last_theirs)
      last_ours, last_theirs = got, want


def test_others_tactile_as_each_product():
  rng = np.random.default_rng(5)
  for _ in range(500):
    n_agents, n_types = rng.integers(1, 4), rng.integers(1, 9)
    in_view = (rng.random((n_agents, n_agents)) < 0.5).astype(float)
    tactile = rng.choice([0.0, 1.0], (3, n_agents, n_types))
    got = senses.others_tactile(in_view, tactile)
    for k in range(3):
      assert _same(got[k], in_view[:, :, None] * tactile[k][None])


def test_free_material_follows_colours_and_grasps():
  """`WallBuilding.free_material` as the list it keeps, found from the state each time."""
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  env.reset()
  task, world = env.task, env.task.world
  rng = np.random.default_rng(6)
  for _ in range(300):
    if rng.random() < 0.3:
      world.types[rng.integers(world.n_discs)] = rng.integers(3)
    if rng.random() < 0.3:
      world.held[rng.integers(world.n_agents)] = rng.integers(-1, world.n_discs)
    types, held = world.types.tolist(), world.held.tolist()
    want = [d for d in task.material_discs
            if types[d] == task.wall_type and d not in held]
    assert task.free_material() == want

