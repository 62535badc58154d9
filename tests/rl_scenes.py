"""Small wall scenes for the Gymnasium and PettingZoo adapter tests."""

import dataclasses

from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import layout as layout_lib


def small_wall(n_agents, n_red=6):
  """The small arena's wall layout (a 2.4 m square, ends 0.8 m apart)."""
  return layout_lib.wall_layout(n_agents=n_agents, n_red=n_red, **experiment.ARENAS['small'])


def finished_wall(n_agents):
  """Task kwargs of a one-disc wall whose disc lies laid beside the green end from the
  start: the first step finishes it."""
  lay = small_wall(n_agents, n_red=4)
  laid = layout_lib.DiscGroup('material', colour='green', positions=((0.0, 0.43),))
  return {'layout': dataclasses.replace(lay, groups=lay.groups + (laid,)), 'wall_length': 1}


def small_forage(n_agents=1):
  """A forage layout in the small arena (2.4 m square), a few of each kind."""
  return layout_lib.forage_layout(n_food=3, n_water=3, n_sharp=2, n_agents=n_agents,
                                  arena_half_size=1.2)
