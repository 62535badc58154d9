"""Small real scenes to teleport discs and agents in, for the world tests."""

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

import dm_env
import numpy as np
from dm_control import composer

from vimaxson_mj.environments import building
from vimaxson_mj.world import layout as layout_lib


def small_layout(extra=(), n_agents=1, n_red=2, **kwargs):
  """Brown and green ends in a corner, `n_red` red discs far away, plus `extra` groups."""
  groups = (layout_lib.DiscGroup('marker', colour='brown', positions=((-1.6, 1.6),),
                                 fixed=True),
            layout_lib.DiscGroup('marker', colour='green', positions=((-1.1, 1.6),),
                                 fixed=True),
            layout_lib.DiscGroup('material', colour='red', count=n_red,
                                 region=(1.0, -1.8, 1.8, -1.0))) + tuple(extra)
  return layout_lib.Layout(groups=groups, n_agents=n_agents, **kwargs)


def touch(stage, disc, agent=0, bearing=0.0):
  """Puts `disc` just inside `agent`'s contact skin, at `bearing` from its heading, and
  steps once so that it settles."""
  w = stage.world
  xy = w.positions(stage.physics)[w.n_discs + agent]
  h = w.headings(stage.physics)[agent] + bearing
  dist = w.radius[disc] + w.radius[w.n_discs + agent] + 0.0055   # skin: 2 x 3 mm
  stage.place_disc(disc, xy[0] + dist * np.cos(h), xy[1] + dist * np.sin(h))
  return stage.step()


class Stage:
  """A task's environment with helpers to place things and act (not `scene.Scene`, the
  MJCF); the task is a `task_type` (default: the wall) on `layout`. Its timesteps hold
  per-agent lists of observations and rewards whatever the task's form."""

  def __init__(self, layout, seed=0, task_type=building.WallBuilding, **task_kwargs):
    self.task = task_type(layout=layout, **task_kwargs)
    self.env = composer.Environment(self.task, random_state=seed,
                                    strip_singleton_obs_buffer_dim=True)
    self.timestep = self._lists(self.env.reset())
    self.world = self.task.world
    self.vocabulary = layout.vocabulary

  @property
  def physics(self):
    return self.env.physics

  def place_agent(self, agent, x, y, heading=0.0):
    """Teleports an agent, at rest."""
    self.world.place_agent(self.physics, agent, x, y, heading)

  def place_disc(self, disc, x, y):
    """Teleports a movable disc (or moves a fixed one), at rest."""
    self.world.place_disc(self.physics, disc, x, y)

  def park_all(self):
    """Moves every movable disc to a row along the south reach wall, out of the way."""
    lay = self.task.layout
    edge = lay.arena_half_size - lay.reach_inset - lay.disc_radius - 0.01
    for i, d in enumerate(np.flatnonzero(self.world.movable)):
      self.place_disc(d, -edge + 0.2 * i, -edge)

  def action(self, **triggers):
    """An action vector with the named entries set (e.g. move_forward=4, pick_up=1)."""
    a = np.zeros(len(self.vocabulary.actions))
    for name, value in triggers.items():
      a[self.vocabulary.action_index(name)] = value
    return a

  def step(self, *actions):
    """Steps with one action per agent (zeros for agents not given)."""
    n = self.world.n_agents
    acts = list(actions) + [np.zeros(len(self.vocabulary.actions))] * (n - len(actions))
    self.timestep = self._lists(self.env.step(self.task.in_form(acts)))
    return self.timestep

  def _lists(self, timestep):
    """`timestep` with per-agent lists of observations and rewards."""
    reward = None if timestep.reward is None else self.task.per_agent(timestep.reward)
    return dm_env.TimeStep(timestep.step_type, reward, timestep.discount,
                           self.task.per_agent(timestep.observation))

  def obs(self, agent=0):
    return self.timestep.observation[agent]

  def disc_of(self, kind, colour=None):
    """Index of the first disc of `kind` (and `colour`)."""
    return next(i for i, d in enumerate(self.world.discs)
                if d.kind == kind and (colour is None or d.colour == colour))
