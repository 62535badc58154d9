"""Dense-reward variants of the wall and forage tasks, for reinforcement learning.

The sparse tasks (`building.WallBuilding`, `forage.Forage`) stay as the paper's
experiments use them; these subclasses only add terms to the reward, computed after
each control step from the state the step left (they never act on the world, so the
trajectories under the same actions are the sparse task's).

Both add a *shaping* term, the change of a potential over the step, ``phi(s') -
phi(s)`` (Ng, Harada & Russell 1999): over an episode it sums to ``phi(last) -
phi(first)``, so it points the way without changing which policies are best.

`DenseWall` (suite ``wall_dense``, ``wall_solo_dense``): the sparse ``laid`` term (1 per
disc joining the wall) plus shaping with, per agent,

    phi = 0.2 [holds material] + 0.2 [holds material of the wall's colour]
          - 0.5 gap / side,

``gap`` the surface gap from the agent to the nearest free material disc outside the
wall when it holds nothing, else from its held disc to the wall's tip (the last disc
of the wall, the start marker while the wall is empty), ``side`` the arena's side.

`DenseForage` (suite ``forage_dense``): what the step's interactions did to the drives,
not their level: ``meal`` (hunger a meal took away), ``drink`` (thirst a drink took
away), ``hurt`` (minus the pain a sharp object added; its fading is not paid back, or
a hurt would cost nothing over time), plus shaping with

    phi = -0.5 (hunger gap_food + thirst gap_water) / side,

gaps to the nearest food and water. The drives' own rise per step is not paid.
"""

import numpy as np

from vimaxson_mj.environments import building
from vimaxson_mj.environments import forage
from vimaxson_mj.world import drives as drives_lib

#: Potential of holding material, and of holding it in the wall's colour.
HOLD_BONUS, COLOUR_BONUS = 0.2, 0.2
#: Weight of the (side-normalised) gap in the potentials.
GAP_WEIGHT = 0.5


class _Shaped:
  """Keeps each agent's potential and pays its change every control step."""

  def _start_shaping(self, physics):
    self._phi = self.potential(physics)
    self._shaping = np.zeros_like(self._phi)

  def _shape(self, physics):
    phi = self.potential(physics)
    self._shaping, self._phi = phi - self._phi, phi

  @property
  def _side(self):
    return 2.0 * self.layout.arena_half_size

  def _gaps(self, xy, sources, targets):
    """(len(sources),) surface gap from each source object to the nearest of `targets`
    (object indices), inf where there is none."""
    if not len(targets):
      return np.full(len(sources), np.inf)
    r = self.world.radius
    centre = np.linalg.norm(xy[sources][:, None] - xy[targets][None], axis=-1)
    return np.maximum(0.0, centre - r[sources][:, None] - r[targets][None]).min(axis=1)


class DenseWall(_Shaped, building.WallBuilding):
  """`building.WallBuilding` with the shaping of the module docstring."""

  def initialize_episode(self, physics, random_state):
    super().initialize_episode(physics, random_state)
    self._start_shaping(physics)

  def after_step(self, physics, random_state):
    super().after_step(physics, random_state)
    self._shape(physics)

  def potential(self, physics):
    """(A,) each agent's potential in the current state."""
    world, n = self.world, self.world.n_discs
    xy = world.positions(physics)
    held = world.held
    holding = (held >= 0) & np.isin(held, self._material_discs)
    coloured = holding & (world.types[np.maximum(held, 0)] == self._wall_type)
    in_wall = set(self.wall.tolist())
    free = [d for d in self._material_discs if d not in in_wall and d not in held]
    tip = int(self.wall[-1]) if len(self.wall) else self._ends[1]
    agents = np.arange(world.n_agents) + n
    gap = np.where(holding, self._gaps(xy, np.maximum(held, 0), [tip]),
                   self._gaps(xy, agents, free))
    gap = np.where(np.isfinite(gap), gap, self._side)
    return HOLD_BONUS * holding + COLOUR_BONUS * coloured - GAP_WEIGHT * gap / self._side

  def reward_terms(self, physics):
    return [{'laid': float(self._new), 'shaping': float(s)} for s in self._shaping]

  def agent_rewards(self, physics):
    return [np.float64(self._new + s) for s in self._shaping]


class DenseForage(_Shaped, forage.Forage):
  """`forage.Forage` paid for what meals, drinks and sharp objects change (module
  docstring)."""

  def initialize_episode(self, physics, random_state):
    super().initialize_episode(physics, random_state)
    self._drives = self.world.drives.copy()
    self._terms = np.zeros((self.world.n_agents, 3))
    self._start_shaping(physics)

  def after_step(self, physics, random_state):
    super().after_step(physics, random_state)
    before, after, p = self._drives, self.world.drives, self.world.drive_params
    need = (drives_lib.HUNGER, drives_lib.THIRST)
    rates = np.array([p.hunger_rate, p.thirst_rate])
    # What the drive would be from its own rise alone, less what it is: the relief.
    relief = np.maximum(0.0, np.minimum(before[:, need] + rates, 1.0) - after[:, need])
    pain = after[:, drives_lib.PAIN] - before[:, drives_lib.PAIN] * (1.0 - p.pain_decay)
    self._terms = np.column_stack([relief, -np.maximum(0.0, pain)])
    self._drives = after.copy()
    self._shape(physics)

  def potential(self, physics):
    """(A,) each agent's potential in the current state."""
    world = self.world
    xy = world.positions(physics)
    agents = np.arange(world.n_agents) + world.n_discs
    gaps = [self._gaps(xy, agents, np.flatnonzero(world.objects.of_kind(kind)))
            for kind in ('food', 'water')]
    gaps = [np.where(np.isfinite(g), g, self._side) for g in gaps]
    levels = world.drives
    return -GAP_WEIGHT * (levels[:, drives_lib.HUNGER] * gaps[0]
                          + levels[:, drives_lib.THIRST] * gaps[1]) / self._side

  def reward_terms(self, physics):
    return [{'meal': float(m), 'drink': float(d), 'hurt': float(h), 'shaping': float(s)}
            for (m, d, h), s in zip(self._terms, self._shaping)]

  def agent_rewards(self, physics):
    return [np.float64(t.sum() + s) for t, s in zip(self._terms, self._shaping)]
