"""Sequence imitation: cases A, B and C (section 5) for the goal sequence of a sequence file.

`Construction` gives `experiment.Run` what a `sequence_spec.Spec` builds: its scene (the
layout and the completion rule's task), the teacher's sequence and the networks one
observed pass should give the learner (`brain.observed_pass.predicted`, checked when the
pass ends instead of the wall's Figure 7). The protocol, the brains and the seeding are
the wall's own, so the wall's sequence file gives the wall's times to build. What a run
measured is an `ImitationResult`.
"""

import dataclasses
from typing import Optional

from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.environments import suite


@dataclasses.dataclass
class ImitationResult:
  """What one run of a sequence measured."""

  case: str
  seed: int
  steps: Optional[int]            # time to complete; None when not within max_steps
  steps_run: int
  complete: bool                  # the completion rule holds at the end
  counted: int                    # discs the rule counts at the end (gathered, or wall)
  as_predicted: Optional[bool]    # the learner's networks equal the predicted ones
  as_predicted_first_pass: Optional[bool]
  networks: Optional[str]         # the learner's Sequence/Interaction/Value, as text
  observe_steps: Optional[int]
  demonstrations: Optional[int]
  laid_by: list = dataclasses.field(default_factory=list)   # counted drops per agent

  def as_dict(self):
    """A JSON-ready dict."""
    return dataclasses.asdict(self)


def counted_discs(task):
  """The discs the completion rule counts now (a gathering's, or the wall's)."""
  return task.gathered if hasattr(task, 'gathered') else task.wall


class Counted:
  """Which agent dropped each disc that the rule counts at the moment of its drop."""

  def __init__(self, n_agents):
    """No drops yet, for `n_agents` agents."""
    self.laid_by = [0] * n_agents
    self._pending = []

  def after_step(self, run):
    """Credits last step's drops that the rule counts now."""
    counted = set(int(d) for d in counted_discs(run.task))
    self.laid_by = [n + sum(1 for a, d in self._pending if a == k and d in counted)
                    for k, n in enumerate(self.laid_by)]
    names = run.world.vocabulary.interactions
    self._pending = [(e.actor, e.disc) for e in run.world.events
                     if names[e.interaction] == 'drop']

  def fields(self, run):
    """The result fields of the rule's state now."""
    return dict(complete=bool(run.task.done()), counted=len(counted_discs(run.task)),
                laid_by=list(self.laid_by))


class Construction:
  """A sequence file's task as `experiment.Run` builds it."""

  def __init__(self, spec):
    """The task of the loaded `sequence_spec.Spec` `spec`."""
    self.spec = spec
    self.sequence = spec.sequence

  def layout(self, n_agents):
    """The spec's layout for `n_agents` agents."""
    return self.spec.layout(n_agents)

  def environment(self, layout, random):
    """The environment on `layout`, seeded with the int `random`."""
    task = self.spec.rule.task(layout, self.spec.settings.physics_params)
    return suite.Environment(task, random_state=random, time_limit=float('inf'))

  def matches(self, learner):
    """Whether the learner's networks are the predicted ones (up to goal names)."""
    return (experiment.canonical_networks(learner)
            == self.spec.predicted(learner.nodes.conjunctive))

  def observers(self, run):
    """The records of `run`: the learner's networks after the pass, the rule's state."""
    return [run.figure7_networks, Counted(len(run.commands))]

  def prepare(self, run):
    """Nothing to set once the run's brains are made."""

  def result(self, fields):
    """The ImitationResult of a run's `fields`."""
    return ImitationResult(
        case=fields['case'], seed=fields['seed'], steps=fields['steps'],
        steps_run=fields['steps_run'], complete=fields['complete'],
        counted=fields['counted'], as_predicted=fields['figure7'],
        as_predicted_first_pass=fields['figure7_first_pass'],
        networks=fields['networks'], observe_steps=fields['observe_steps'],
        demonstrations=fields['demonstrations'], laid_by=fields['laid_by'])


def run(spec, case, seed, settings=None, on_step=None):
  """One run of `spec`'s `case` from `seed` (Settings: the file's unless given)."""
  r = experiment.Run(case, seed, settings or spec.settings, Construction(spec))
  return r.run(on_step=on_step)


def describe_predicted(spec, conjunctive=False):
  """The teacher's pass and the networks it should give the learner, as text lines."""
  return ([f'one pass of {spec.name}: '
           + ' -> '.join(f'{e.state.name} [{e.interaction}]' for e in spec.events),
           'predicted networks (Algorithm 1, one pass; goal names up to renaming):']
          + [f'  {line}' for line in network_lines(spec, conjunctive)])


def network_lines(spec, conjunctive=False):
  """The networks one pass of `spec` should give the learner, one weight a line."""
  lines = [f'g{k}: Sequence {e.previous.node(conjunctive)} -> g{k}; '
           f'Value g{k} <-> {e.disc_type} sensors' for k, e in enumerate(spec.events, 1)]
  _, interactions = spec.predicted(conjunctive)
  return lines + [f'Interaction {row} -> {col}' for row, col in interactions]
