"""The learner's own judgement that it has seen the whole sequence (model choice).

The paper's experimenter ends observation after one pass; a learner that was interrupted
(issue 10: it left to eat) must decide by itself when it has seen enough, from its own
senses and state, without knowing the sequence. The rule here:

* the learner remembers, for every step it has seen (`sequence.SequenceLearner.steps`:
  an event with its D^{t-1} and D^t), the step it saw *next*, when it kept the teacher in
  view from the one to the other; seeing the teacher in ``Null`` after a step records
  that the pass ended there, and seeing it in ``Null`` before one, that the pass begins
  with it. Losing the teacher from view, or seeing an event it cannot place (its last
  change of state unseen), breaks the link: whatever happened in between is unknown;
* it has seen enough when these links chain from ``Null`` through steps it has learned
  back to ``Null``: every goal the teacher began has ended in an event the learner
  observed, and the teacher was seen in ``Null`` again. The links may come from
  different passes and in any order (section 6's any-order learning), so a learner that
  missed the middle of one pass finishes when a later pass shows it that part.

An event that happens while the teacher itself stays in view but its disc lies just
outside the learner's field (events are seen by the disc, states by the agent) passes
unseen without breaking the link; the chain may then close over a missing step (README
"Survival", what falls short).
"""

START = 'Null'   # the chain's node for "the teacher in Null": where a pass begins and ends


class SeenEnough:
  """Links between the steps a learner saw in a row, and whether they close a pass."""

  def __init__(self, null_index):
    """No links yet; `null_index` is the index of the ``Null`` detection node."""
    self.null = null_index
    self.next = {}           # step (or START) -> the step seen next (or START)
    self._last = None        # the step (or START) last seen, while the view held

  def on_event(self, step):
    """A teacher's event this step: `step` (known or just learned), or None (unplaced)."""
    if step is not None and self._last is not None:
      self.next[self._last] = step
    self._last = step

  def on_state(self, state):
    """The teacher's detection state this step (``sequence.UNKNOWN``: out of view)."""
    if state < 0:
      self._last = None
    elif state == self.null:
      if self._last is not None and self._last != START:
        self.next[self._last] = START
      self._last = START

  def chain(self):
    """The steps from ``Null`` along the links, and whether they return to ``Null``."""
    steps, step = [], self.next.get(START)
    while step is not None and step != START and step not in steps:
      steps.append(step)
      step = self.next.get(step)
    return steps, bool(steps) and step == START

  def enough(self, learned):
    """Whether the chain closes and every step on it is in `learned` (the learned steps)."""
    steps, closed = self.chain()
    return closed and all(s in learned for s in steps)
