"""The forage task: keep hunger, thirst and pain low among food, water and sharp objects.

Food, water and sharp discs lie scattered (`layout.forage_layout`). Hunger and thirst
rise every control step; eating touched food lowers hunger and the food reappears at a
random free place, drinking touched water lowers thirst, and touching or picking up a
sharp object raises pain, which fades by itself (`drives`, `world.interactions`).

Reward, per agent and control step, after the step's interactions and drift:

    r = 1 - (hunger + thirst + pain) / 3,   in [0, 1]

so an agent whose drives stay at 0 earns 1 a step. Nothing ends the episode but the
environment's time limit; a drive may saturate at 1 (starvation is allowed, and
reported by the drives, not hidden). An agent succeeds (`agent_success`, the
environments' ``is_success``) while every drive is below ``SATED``. For learning, the
level is a poor signal (it moves little whatever the agent does): `dense.DenseForage`
pays what meals and drinks change.
"""

import numpy as np

from vimaxson_mj.environments import base_task
from vimaxson_mj.world import drives
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.world import physics_params as physics_params_lib


#: A forage agent succeeds while hunger, thirst and pain are all below this.
SATED = 0.5


def reward(drive_state):
  """Per-agent reward from (A, 3) drives: 1 minus their mean."""
  return [np.float64(1.0 - np.mean(row)) for row in drive_state]


class Forage(base_task.DiscoTechTask):
  """Eat, drink and keep clear of sharp objects; rewarded for low drives."""

  def __init__(self, layout=None, physics_params=physics_params_lib.PhysicsParams(),
               drive_params=drives.DriveParams(), xml_dir=None):
    """Builds the scene; `layout` defaults to `layout.forage_layout()` (one agent)."""
    super().__init__(layout or layout_lib.forage_layout(), physics_params, drive_params,
                     xml_dir)

  def agent_rewards(self, physics):
    return reward(self.world.drives)

  def reward_terms(self, physics):
    return [{'comfort': float(r)} for r in self.agent_rewards(physics)]

  def agent_success(self, physics):
    """Per agent, whether every drive is below `SATED`."""
    return [bool(np.all(row < SATED)) for row in self.world.drives]
