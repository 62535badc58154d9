"""Survival while building: what the drives did in a wall run with the drives on.

`Survival` watches an `experiment.Run` whose ``Settings.drives`` is set (the survival
wall: food and water in the arena, hunger and thirst rising) and records, per agent:
meals and drinks, control steps with a drive above ``HIGH`` (0.8), starvations (hunger
or thirst reaching 1, counted once per drive and agent), and interruptions (a drive taking
control, `arbitration`, while the agent holds a disc). Like `observers`, it reads the
run's public state after each step and takes no part in it.
"""

import numpy as np

from vimaxson_mj.world import drives as drives_lib
from vimaxson_mj.brain.innate import arbitration
from vimaxson_mj.brain import nodes as nodes_lib

HIGH = 0.8
AGENT_NAMES = ('teacher', 'learner')


def build_settings(drives, **changes):
  """The survival wall's `experiment.Settings` (the model, drives on with `drives`): the
  agents cross the arena for food and water with their wall in the way, so the body
  feels the discs it cannot push as walls (measured both ways, docs/experiments/survival.md)."""
  from vimaxson_mj.experiments import wall as experiment
  return experiment.Settings(felt_walls='immovable', drives=drives, **changes)


class Survival:
  """Meals, drinks, steps above HIGH, starvations and interruptions of each agent."""

  def __init__(self, n_agents):
    """Nothing recorded yet for `n_agents` agents."""
    self.meals = [0] * n_agents
    self.drinks = [0] * n_agents
    self.high_steps = [0] * n_agents
    self.interruptions = [0] * n_agents
    self.interrupted_holding = [[] for _ in range(n_agents)]   # colour of the held disc
    self._starved = np.zeros((n_agents, 3), dtype=bool)
    self._in_control = [False] * n_agents

  def after_step(self, run):
    """Records the last step's meals, drinks, drive levels and interruptions."""
    world = run.world
    names = world.vocabulary.interactions
    for e in world.events:
      if names[e.interaction] == 'eat':
        self.meals[e.actor] += 1
      elif names[e.interaction] == 'drink':
        self.drinks[e.actor] += 1
    levels = world.drives
    for a, agent in enumerate(run.agents):
      if not world.active[a]:
        continue
      self.high_steps[a] += bool((levels[a] > HIGH).any())
      self._starved[a] |= levels[a] >= 1.0
      drive = agent is not None and arbitration.urgent_need(
          agent.goals, agent.active_goal, len(nodes_lib.DRIVES))
      if drive and not self._in_control[a] and world.held[a] >= 0:
        self.interruptions[a] += 1
        self.interrupted_holding[a].append(
            world.vocabulary.sense_types[world.types[world.held[a]]])
      self._in_control[a] = drive

  @property
  def starvations(self):
    """Per agent, how many of its needs (hunger, thirst) reached 1."""
    return [int(row[[drives_lib.HUNGER, drives_lib.THIRST]].sum()) for row in self._starved]

  def fields(self):
    """The record as a dict of per-agent lists (agent order: teacher, learner)."""
    return {'meals': self.meals, 'drinks': self.drinks, 'high_drive_steps': self.high_steps,
            'starvations': self.starvations, 'interruptions': self.interruptions,
            'interrupted_holding': self.interrupted_holding}


def run_build(case, seed, settings, on_step=None):
  """One survival-wall run of `case`: (the RunResult dict, the Survival record)."""
  from vimaxson_mj.experiments import wall as experiment
  if settings.drives is None:
    raise ValueError('a survival build needs Settings(drives=drives.DriveParams(...))')
  run = experiment.Run(case, seed, settings)
  survival = Survival(len(run.agents))

  def step(r):
    survival.after_step(r)
    if on_step is not None:
      on_step(r)
  result = run.run(on_step=step).as_dict()
  return result, survival.fields()
