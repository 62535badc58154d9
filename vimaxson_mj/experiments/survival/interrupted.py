"""The interrupted-demonstration experiment (paper section 6, any-order learning).

The paper's claim: "If the learner misses some part of a sequence, it can pick it up later
by observing that part out of order", for instance when "it becomes hungry or thirsty and
stops for food or drink".

Protocol (model choices, docs/experiments/survival.md):

* **Scene**: case B of the survival wall (`experiment.Settings(drives=...)`: the drives
  on, a teacher with `teacher.SURVIVAL_NEEDS`), by default on the small arena with 10 red
  discs (``WALL``: the model otherwise) and its 3 food and 3 water discs in ``supply_region``, a band along the north
  wall beyond the green end (the survival wall scatters them over the arena), so that a
  hungry learner has to leave the teacher, who works between the red discs in the south
  and the brown end. The teacher starts at the task's drives (0.2, 0.2, 0); the learner
  arrives hungry (``learner_hunger``, default 0.58, just below
  `arbitration.DRIVE_URGENT`; a per-agent `DriveParams.initial`), so its hunger becomes
  urgent about 200 steps into the first pass, which takes about 200-900 steps.
* **The learner** follows the teacher in ``observe`` mode. When its hunger (or thirst)
  becomes urgent it leaves (`brain.agent`), eats by its reflex and follows again; the
  teacher's events it does not see are missed. It judges its own observation
  (`agent.Params.judges_observation`): a step it has learned teaches nothing again, and
  when its own rule `brain.seen_enough` says the whole pass has been seen, in any order,
  it switches itself to ``imitate`` and builds beside the teacher. No experimenter's
  oracle: ``repeat_demonstration`` is off and nothing compares with the teacher's events.
* **Foraging** (``forager``, default True): the learner comes knowing where food and
  water are, as the teacher does (`teacher.SURVIVAL_NEEDS`: Value +1 and the hand-set
  approach weights for Hunger -> food and Thirst -> water), so that the experiment is
  about the interrupted sequence rather than about finding food. With ``forager=False``
  it has only the innate search (wander) and its eating reflex.

Measured per run: whether its networks end equal to the Figure 7 table
(`experiment.matches_figure7`, when it ends observation) and whether the first pass alone
gave them; the passes it watched (the teacher's drops while it observed); whether it saw
the sequence out of order (it learned an event that comes before, in Figure 7's order,
an event it had learned already); how often it left the teacher; the steps until it
ended observation; time to build the wall (``max_steps`` 12000 at most); its meals and
starvations. `experiment.Run` does the rest (the `protocol` with ``learner_decides``),
built by the `Interrupted` construction.
"""

import dataclasses
from typing import Optional

import numpy as np

from vimaxson_mj import brain
from vimaxson_mj.world import drives as drives_lib
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.experiments import protocol as protocol_lib
from vimaxson_mj.experiments.survival import building as survival
from vimaxson_mj.brain.innate import arbitration

TEACHER, LEARNER = experiment.TEACHER, experiment.LEARNER
CONDITIONS = ('forager', 'searcher')
#: Food and water along the small arena's north wall (beyond the green end at y 0.6).
SUPPLY_REGION = (-1.1, 0.65, 1.1, 1.1)
#: Figure 7's events in the order of the sequence, by (interaction state, node).
SEQUENCE_ORDER = tuple(inter for _, _, inter, _ in experiment.FIGURE7)


#: The wall run's own defaults in this experiment (the model otherwise): the small arena
#: with 10 red discs, 12000 steps at most.
WALL = experiment.Settings(arena='small', n_red=10, max_steps=12000)


@dataclasses.dataclass(frozen=True)
class Settings:
  """Everything an interrupted run depends on besides its seed: the wall run's
  `experiment.Settings` (``wall``: its model, arena and length; drives and oracle are this
  experiment's) and what makes the demonstration interrupted."""

  wall: experiment.Settings = WALL
  #: Where food and water lie (x0, y0, x1, y1); None: over the whole arena, as in the
  #: survival wall. Default: a band along the small arena's north wall, beyond the green
  #: end, away from the red discs and the brown end where the teacher works.
  supply_region: Optional[tuple] = SUPPLY_REGION
  n_food: int = 3
  n_water: int = 3
  learner_hunger: float = 0.58
  hunger_rate: float = drives_lib.DriveParams.hunger_rate
  thirst_rate: float = drives_lib.DriveParams.thirst_rate
  forager: bool = True

  def __post_init__(self):
    if not isinstance(self.wall, experiment.Settings):
      raise ValueError(f'wall must be an experiment.Settings, got {type(self.wall).__name__}')
    if not isinstance(self.forager, (bool, np.bool_)):
      raise ValueError(f'forager must be True or False, got {self.forager!r}')
    self.layout(experiment.scene_layout(self.wall_settings(), 2))   # refuses bad input

  @property
  def max_steps(self):
    """The wall run's step budget."""
    return self.wall.max_steps

  def layout(self, wall_layout):
    """`wall_layout` (the survival wall's) with food and water in ``supply_region``."""
    others = tuple(g for g in wall_layout.groups if g.kind not in ('food', 'water'))
    supply = (layout_lib.DiscGroup('food', count=self.n_food, region=self.supply_region),
              layout_lib.DiscGroup('water', count=self.n_water, region=self.supply_region))
    return dataclasses.replace(wall_layout, groups=others + supply)

  def drives(self):
    """The drive parameters: the teacher at the task's start, the learner hungry."""
    teacher = drives_lib.DriveParams.initial
    learner = (self.learner_hunger,) + tuple(teacher[1:])
    return drives_lib.DriveParams(initial=(teacher, learner), hunger_rate=self.hunger_rate,
                                  thirst_rate=self.thirst_rate)

  def wall_settings(self):
    """The `experiment.Settings` of the wall run (case B, drives on, no oracle)."""
    return dataclasses.replace(self.wall, drives=self.drives())


def give_foraging(learner):
  """Writes `teacher.SURVIVAL_NEEDS` into the learner: Value +1 and the teacher's Policy
  for each need (hand-set approach, every other weight through the need's goal 0)."""
  n = learner.networks
  for drive, target in brain.teacher.SURVIVAL_NEEDS:
    n.policy.weights[:, learner.nodes.goal(drive), :] = 0.0
    brain.teacher.set_approach_policy(n.policy, drive, target)
    n.value.set_type(drive, target, 1.0)


def sequence_position(nodes, step):
  """The place in Figure 7's order of a learned `step` (None: not a Figure 7 event)."""
  state, acts = step
  if len(acts) != 1:
    return None
  key = (nodes.detection[state], nodes.interactions[acts[0]])
  return SEQUENCE_ORDER.index(key) if key in SEQUENCE_ORDER else None


def is_away(learner):
  """Whether an observing learner has left the teacher: a need is in control."""
  return arbitration.is_drive(learner.active_goal, len(brain.nodes.DRIVES))


class Watch:
  """What the learner did while observing: departures, what it learned and in what order."""

  def __init__(self):
    """Nothing yet."""
    self.departures, self.away_steps = 0, 0
    self.learned = []          # Figure 7 positions of the learned steps, in order learned
    self.out_of_order = False
    self._n_steps, self._away = 0, False

  def after_step(self, run):
    """Records the last step's departure and newly learned steps."""
    learner = run.learner
    away = learner.mode == 'observe' and is_away(learner)
    self.departures += away and not self._away
    self.away_steps += away
    self._away = away
    steps = list(learner.learner.steps)      # grows only while it observes
    for step in steps[self._n_steps:]:
      k = sequence_position(learner.nodes, step)
      self.out_of_order |= k is not None and any(j > k for j in self.learned if j is not None)
      self.learned.append(k)
    self._n_steps = len(steps)

  def fields(self):
    """The record as a dict."""
    names = [None if k is None else experiment.FIGURE7[k][0] for k in self.learned]
    return {'departures': self.departures, 'away_steps': self.away_steps,
            'out_of_order': self.out_of_order, 'learned_order': names}


class _Recorded:
  """An observer of `experiment.Run` around a record whose ``after_step(run)`` it calls
  (its fields go into the construction's result, not the wall's)."""

  def __init__(self, record):
    self.record = record

  def after_step(self, run):
    self.record.after_step(run)

  def fields(self, run):
    return {}


class Interrupted(experiment.WallConstruction):
  """The survival wall as `experiment.Run` builds it for this experiment: food and water
  in ``supply_region``, a hungry learner that judges its own observation (and, as a
  ``forager``, knows where food and water are); records the `Watch` and `survival`."""

  def __init__(self, condition, settings):
    """The construction of `condition` ('forager' or 'searcher') and `settings`."""
    if condition not in CONDITIONS:
      raise ValueError(f'unknown condition {condition!r}: valid are {list(CONDITIONS)}')
    super().__init__(settings.wall_settings())
    self.condition, self.interrupted = condition, settings
    self.watch, self.survival = Watch(), survival.Survival(2)

  def layout(self, n_agents):
    """The survival wall with food and water in the settings' ``supply_region``."""
    return self.interrupted.layout(super().layout(n_agents))

  def observers(self, run):
    """The wall's observers, then the watch's and survival's (also ``run.watch`` and
    ``run.survival``)."""
    run.watch, run.survival = self.watch, self.survival
    return super().observers(run) + [_Recorded(self.watch), _Recorded(self.survival)]

  def prepare(self, run):
    """The learner judges itself (no oracle) and forages if the condition says so."""
    learner = run.learner
    learner.params = dataclasses.replace(learner.params, judges_observation=True)
    if self.condition == 'forager':
      give_foraging(learner)
    run.protocol = protocol_lib.Demonstration(learner, False, experiment.matches_figure7,
                                              learner_decides=True)

  def result(self, fields):
    """The run's measurements as a dict (the wall run's, the watch's, the learner's drives)."""
    r = super().result(fields)
    record = self.survival.fields()
    return dict(condition=self.condition, seed=r.seed, figure7=r.figure7,
                figure7_first_pass=r.figure7_first_pass, passes=r.demonstrations,
                observe_steps=r.observe_steps, steps=r.steps, steps_run=r.steps_run,
                meals=record['meals'][LEARNER], drinks=record['drinks'][LEARNER],
                starvations=record['starvations'][LEARNER], **self.watch.fields())


def Run(condition, seed, settings=Settings()):  # pylint: disable=invalid-name
  """Case B of the survival wall with a hungry learner that judges its own observation:
  the one `experiment.Run`, built by `Interrupted` (composition, not a subclass)."""
  return experiment.Run('B', seed, settings.wall_settings(),
                        construction=Interrupted(condition, settings))
