"""A gathering task: bring material discs of one colour to a marker (a completion rule of
`completion.Near`, for sequences other than the wall).

A disc is *gathered* when it rests, held by no agent, has colour `colour` and its centre
lies within `distance` of the centre of a marker of colour `marker`. Every agent is
rewarded 1 for each disc newly gathered; the episode ends when `count` discs are
gathered at once, or at the environment's time limit.
"""

import numpy as np

from vimaxson_mj.environments import base_task
from vimaxson_mj.environments import building
from vimaxson_mj.world import physics_params as physics_params_lib


class Gathering(base_task.DiscoTechTask):
  """Gather `count` discs of `colour` within `distance` (m) of a `marker` marker."""

  def __init__(self, layout, colour, marker, count, distance,
               physics_params=physics_params_lib.PhysicsParams(),
               drive_params=building.WALL_DRIVES, xml_dir=None):
    """Builds the scene of `layout` (the rule checked by `completion.Near`)."""
    super().__init__(layout, physics_params, drive_params, xml_dir)
    v = layout.vocabulary
    self.colour, self.count, self.distance = colour, count, distance
    self._type = v.sense_type_index(colour)
    self._material = self.world.objects.of_kind('material')
    self._markers = np.array([i for i, d in enumerate(self.scene.discs)
                              if d.kind == 'marker' and d.colour == marker])

  def initialize_episode(self, physics, random_state):
    super().initialize_episode(physics, random_state)
    self._ever = np.zeros(self.world.n_discs, dtype=bool)
    self._new = 0
    self.gathered = np.zeros(0, dtype=int)

  def after_step(self, physics, random_state):
    self.gathered = self.gathered_discs(physics)
    fresh = self.gathered[~self._ever[self.gathered]]
    self._ever[fresh] = True
    self._new = len(fresh)

  def gathered_discs(self, physics):
    """Indices of the discs gathered now."""
    n = self.world.n_discs
    xy = self.world.positions(physics)[:n]
    near = np.linalg.norm(xy[:, None] - xy[self._markers][None], axis=-1) <= self.distance
    ok = near.any(axis=1) & self._material & (self.world.types[:n] == self._type)
    ok[self.world.held[self.world.held >= 0]] = False
    return np.flatnonzero(ok)

  def agent_rewards(self, physics):
    return [np.float64(self._new) for _ in self.scene.agents]

  def done(self):
    """Whether `count` discs are gathered."""
    return len(self.gathered) >= self.count

  def should_terminate_episode(self, physics):
    return self.done()

  def get_discount(self, physics):
    return np.float64(0.0 if self.should_terminate_episode(physics) else 1.0)
