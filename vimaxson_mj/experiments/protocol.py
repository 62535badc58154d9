"""The experimenter's protocol of cases B and C as a phase machine (docs/model.md).

The learner observes the teacher's pass (`Phase.OBSERVE`) until the teacher's drop
(`Signal.DROP`). The pass is judged one step later (`Phase.DROPPED`), once the learner
has seen the observation holding the drop: seen whole (`Signal.WHOLE`: every event of
the teacher made one of the learner's learning goals fall) it ends observation
(`Phase.BUILD`); missed (`Signal.PARTIAL`, with ``repeat_demonstration``) the
experimenter waits (`Phase.MISSED`) until the learner sees the teacher in Null
(`Signal.NULL`), clears its sequence learning and shows the next pass afresh. A drop
while waiting (`Phase.MISSED_DROPPED`) ends a pass that counts as missed too. Case A has
no learner and starts in `Phase.BUILD`.

With ``learner_decides`` there is no experimenter's judgement: the learner's own rule
(`brain.seen_enough`) ends observation by switching it to imitation (`Signal.ENOUGH`,
`Phase.ENOUGH`, ended one step later like a judged pass); drops only count the passes
it watched.

`transition` is the whole machine; `Demonstration` keeps the pass's accounting and
applies the learner's side of it (forgetting, the switch to imitation).
"""

import enum


class Phase(enum.Enum):
  """Where the protocol is between two control steps."""

  OBSERVE = 'observe'                # the learner watches the teacher's pass
  DROPPED = 'dropped'                # the pass ended in a drop; judged next step
  MISSED = 'missed'                  # a pass was missed: waiting for the teacher's Null
  MISSED_DROPPED = 'missed-dropped'  # a drop while waiting: that pass is missed too
  ENOUGH = 'enough'                  # the learner ended observation by itself
  BUILD = 'build'                    # observation is over: the agents build


class Signal(enum.Enum):
  """What the experimenter saw."""

  NULL = 'null'          # the learner detects the teacher in the Null state
  DROP = 'drop'          # the teacher dropped its disc
  WHOLE = 'whole'        # the judged pass was seen whole (or is not repeated)
  PARTIAL = 'partial'    # the judged pass was missed, and is shown again
  ENOUGH = 'enough'      # the learner has switched itself to imitation

_TRANSITIONS = {
    (Phase.OBSERVE, Signal.DROP): Phase.DROPPED,
    (Phase.MISSED, Signal.NULL): Phase.OBSERVE,
    (Phase.MISSED, Signal.DROP): Phase.MISSED_DROPPED,
    (Phase.DROPPED, Signal.WHOLE): Phase.BUILD,
    (Phase.DROPPED, Signal.PARTIAL): Phase.MISSED,
    (Phase.MISSED_DROPPED, Signal.WHOLE): Phase.BUILD,
    (Phase.MISSED_DROPPED, Signal.PARTIAL): Phase.MISSED,
    (Phase.OBSERVE, Signal.ENOUGH): Phase.ENOUGH,
    (Phase.ENOUGH, Signal.WHOLE): Phase.BUILD,
}
#: The phases in which the learner observes (and the teacher's events are counted).
OBSERVING = (Phase.OBSERVE, Phase.MISSED)
#: The phases whose pass is judged at the start of the next step.
JUDGED = (Phase.DROPPED, Phase.MISSED_DROPPED, Phase.ENOUGH)


def transition(phase, signal):
  """The phase after `signal` in `phase` (unchanged if the signal means nothing there)."""
  return _TRANSITIONS.get((phase, signal), phase)


class Demonstration:
  """The passes shown to one learner: the phase, the pass's events and their judgement."""

  def __init__(self, learner, repeat, matches, learner_decides=False):
    """`repeat`: show a missed pass again; `matches(learner)`: its networks are Figure 7;
    `learner_decides`: the learner ends observation itself (`repeat` must be off)."""
    if repeat and learner_decides:
      raise ValueError('repeat_demonstration (the oracle) and a learner that decides when '
                       'it has seen enough exclude each other')
    self.learner, self.repeat, self._matches = learner, repeat, matches
    self.learner_decides = learner_decides
    self._first_drop_seen = False
    self.phase = Phase.BUILD if learner is None else Phase.OBSERVE
    self.demonstrations = 0
    self.figure7_first_pass = None
    self._pass_events = 0

  def after_step(self, teacher_events, teacher_dropped):
    """Follows one step: a fresh pass at Null, the teacher's events, the pass's end."""
    if self.phase not in OBSERVING:
      return
    if self.learner_decides:
      self._watch(teacher_dropped)
      return
    if self.phase is Phase.MISSED and self.learner.state_summary()['detection'] == 'Null':
      self.phase = transition(self.phase, Signal.NULL)
      self.learner.forget_sequence()
      self._pass_events = 0
    self._pass_events += teacher_events
    if teacher_dropped:
      self.phase = transition(self.phase, Signal.DROP)

  def _watch(self, teacher_dropped):
    """`learner_decides`: counts the passes, notes the first pass's networks (the step
    after its drop, once seen), and follows the learner's own switch to imitation."""
    if self._first_drop_seen and self.figure7_first_pass is None:
      self.figure7_first_pass = self._matches(self.learner)
    self._first_drop_seen |= teacher_dropped
    self.demonstrations += teacher_dropped
    if self.learner.mode != 'observe':
      self.phase = transition(self.phase, Signal.ENOUGH)

  def judge(self):
    """Judges the pass that ended (the learner has seen the drop); True if it ends
    observation."""
    if self.phase is Phase.ENOUGH:
      self.phase = transition(self.phase, Signal.WHOLE)
      return True
    self.demonstrations += 1
    if self.figure7_first_pass is None:
      self.figure7_first_pass = self._matches(self.learner)
    learned = int(self.learner.learner.consumed.sum())
    missed = self.phase is Phase.MISSED_DROPPED or learned < self._pass_events
    self._pass_events = 0
    signal = Signal.PARTIAL if missed and self.repeat else Signal.WHOLE
    self.phase = transition(self.phase, signal)
    return self.phase is Phase.BUILD
