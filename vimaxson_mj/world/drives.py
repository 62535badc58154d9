"""The agents' drives: hunger, thirst and pain, each in [0, 1] (the paper's body signals).

Hunger and thirst rise a little every control step and fall when the agent eats or
drinks; pain rises while the agent touches a sharp object and when it picks one up,
and fades by itself. The goal nodes Hunger, Thirst and Pain read these values (the
observation key ``body``).
"""

import dataclasses

import numpy as np

from vimaxson_mj import ufuncs

HUNGER, THIRST, PAIN = 0, 1, 2
NAMES = ('hunger', 'thirst', 'pain')


@dataclasses.dataclass(frozen=True)
class DriveParams:
  """Rates and amounts per control step; all in [0, 1] units of the drive.

  `initial` is one (hunger, thirst, pain) for every agent, or one such triple per agent
  (e.g. a learner that arrives hungry).
  """

  initial: tuple = (0.2, 0.2, 0.0)
  hunger_rate: float = 1e-4
  thirst_rate: float = 1e-4
  eat_relief: float = 0.5
  drink_relief: float = 0.5
  touch_sharp_pain: float = 0.05
  pick_up_sharp_pain: float = 0.5
  pain_decay: float = 0.02

  def __post_init__(self):
    for field in dataclasses.fields(self):
      try:
        value = np.asarray(getattr(self, field.name), dtype=float)
      except (TypeError, ValueError):
        raise ValueError(f'drive parameter {field.name} must be a number in [0, 1], '
                         f'got {getattr(self, field.name)!r}') from None
      if not np.all(np.isfinite(value)) or np.any(value < 0) or np.any(value > 1):
        raise ValueError(f'drive parameter {field.name} must lie in [0, 1], '
                         f'got {getattr(self, field.name)}')
    shape = np.shape(self.initial)
    if shape != (3,) and not (len(shape) == 2 and shape[1] == 3):
      raise ValueError(f'initial drives need (hunger, thirst, pain), or one such triple '
                       f'per agent, got {self.initial}')

  def initial_levels(self, n_agents):
    """The (n_agents, 3) drive levels at the start of an episode."""
    levels = np.asarray(self.initial, dtype=float)
    if levels.ndim == 1:
      return np.tile(levels, (n_agents, 1))
    if len(levels) != n_agents:
      raise ValueError(f'initial drives give {len(levels)} agents, the scene has '
                       f'{n_agents}: {self.initial}')
    return levels.copy()


def drift(state, params, touching_sharp):
  """One step of the drives' own change: needs grow, pain from sharp touch, pain fades."""
  state[:, HUNGER] += params.hunger_rate
  state[:, THIRST] += params.thirst_rate
  state[:, PAIN] *= 1.0 - params.pain_decay
  state[:, PAIN] += params.touch_sharp_pain * touching_sharp
  ufuncs.clip(state, 0.0, 1.0, out=state)


def relieve(state, agent, drive, amount):
  """Lowers `agent`'s `drive` by `amount`, not below 0 (eating, drinking)."""
  state[agent, drive] = max(0.0, state[agent, drive] - amount)


def hurt(state, agent, amount):
  """Raises `agent`'s pain by `amount`, not above 1 (picking up a sharp disc)."""
  state[agent, PAIN] = min(1.0, state[agent, PAIN] + amount)
