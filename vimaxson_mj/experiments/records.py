"""The record of one run of the experiment: what it measured, ready for JSON.

`experiment.Run.result` builds it from the run's own counts and its `observers`'
fields; ``tasks.wall`` writes it per run into results.json.
"""

import dataclasses
from typing import Optional


@dataclasses.dataclass
class RunResult:
  """What one run measured."""

  case: str
  seed: int
  steps: Optional[int]            # time to build; None when not finished in max_steps
  steps_run: int
  exhausted_at: Optional[int]     # the step after which nothing was left to build with
  wall_discs: int
  complete: bool                  # the wall joins the two ends
  straightness: Optional[float]   # RMS distance of wall discs from the line, agent diameters
  misplaced_drops: int            # drops of a disc that did not join the wall
  attracted_drops: int            # misplaced drops that landed linked to a misplaced disc
  laid_by: list                   # drops that joined the wall, per agent (teacher, learner)
  #: Every drop: [step, actor, along the line from green (fraction), across it (agent
  #: diameters, signed), joined the wall, the actor's offset from the line when it last
  #: coloured its disc brown (agent diameters; None if it never did)].
  drops: list
  largest_stray_chain: int        # most misplaced green discs linked together at the end
  figure7: Optional[bool]         # learner's networks after observation == Figure 7 table
  networks: Optional[str]         # the learner's Sequence/Interaction/Value, as text
  observe_steps: Optional[int]    # steps until the learner stopped observing
  demonstrations: Optional[int]   # passes shown until one was seen whole
  figure7_first_pass: Optional[bool]  # the first pass alone gave the Figure 7 table
  wall_xy: list = dataclasses.field(default_factory=list)    # chain order, green end first
  ends: list = dataclasses.field(default_factory=list)       # brown, green (x, y)
  misplaced_xy: list = dataclasses.field(default_factory=list)  # where misplaced drops fell
  final_discs: list = dataclasses.field(default_factory=list)   # [x, y, colour, kind]
  arena_half_size: float = 0.0
  disc_radius: float = 0.0
  agent_radius: float = 0.0
  brown_goal: Optional[str] = None   # the learner's goal that learned to approach brown
  #: Figures 8-9: the 12 weights at each of its first `experiment.FIGURE8_STEPS` learning
  #: steps.
  brown_trace: list = dataclasses.field(default_factory=list)

  def as_dict(self):
    """A JSON-ready dict."""
    return dataclasses.asdict(self)
