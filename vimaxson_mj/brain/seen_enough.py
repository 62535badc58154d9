"""The learner's own judgement that it has seen the whole sequence (model choice).

The paper's experimenter ends observation after one pass; a learner that was interrupted
(it left to eat) must decide by itself when it has seen enough, from its own
senses and state, without knowing the sequence. The rule here:

* the learner remembers, for every step it has seen (`sequence.SequenceLearner.steps`:
  an event with the state it happened in), the step it saw *next*, when it kept the teacher in
  view from the one to the other; seeing the teacher in ``Null`` after a step records
  that the pass ended there, and seeing it in ``Null`` before one, that the pass begins
  with it. Losing the teacher from view, or seeing an event it cannot place (its last
  change of state unseen), breaks the link: whatever happened in between is unknown;
* a change of the teacher's state that only an interaction can make (it starts or stops
  holding, or what it holds changes colour) seen with no event means an event was missed
  (its disc was outside the learner's field while the teacher was inside: events are
  seen by the disc, states by the agent): the link breaks there too;
* it has seen enough when these links chain from ``Null`` through steps it has learned
  back to ``Null``: every goal the teacher began has ended in an event the learner
  observed, and the teacher was seen in ``Null`` again. The links may come from
  different passes and in any order (section 6's any-order learning), so a learner that
  missed the middle of one pass finishes when a later pass shows it that part.

A missed event that leaves the teacher's state as it would have been without it (none in
the wall sequence) would pass unnoticed.
"""

from vimaxson_mj.brain import nodes as nodes_lib

START = 'Null'   # the chain's node for "the teacher in Null": where a pass begins and ends


def held_colours(nodes):
  """Per detection node, what the teacher holds in it: None (nothing), ('is', X) or
  ('not', X) (a disc of another colour than X: ``Carry_Bump_X``)."""
  held = {nodes_lib.NULL: None}
  for t in nodes.tactile_types:
    held[nodes_lib.detection_node('Touching', t)] = None
    held[nodes_lib.detection_node('Holding', t)] = ('is', t)
    held[nodes_lib.detection_node('Carry_Bump', t)] = ('not', t)
  for bumped, holding in nodes.conjunction_pairs:
    held[nodes_lib.conjunction(bumped, holding)] = ('is', holding)
  return [held[name] for name in nodes.detection]


def takes_an_interaction(before, after):
  """Whether going from holding `before` to `after` (`held_colours` entries) needs an
  interaction: a pick-up, a drop or a colouring."""
  if (before is None) != (after is None):
    return True
  if before is None or before == after:
    return False
  (kind_a, a), (kind_b, b) = before, after
  if kind_a == kind_b == 'is':
    return a != b
  return kind_a != kind_b and a == b     # holding X <-> holding something other than X


class SeenEnough:
  """Links between the steps a learner saw in a row, and whether they close a pass."""

  def __init__(self, nodes):
    """No links yet, over the detection nodes of `nodes`."""
    self.null = nodes.detection_index(nodes_lib.NULL)
    self._held = held_colours(nodes)
    self.next = {}           # step (or START) -> the step seen next (or START)
    self._last = None        # the step (or START) last seen, while the view held
    self._state, self._event = -1, False

  def on_event(self, step):
    """A teacher's event this step: `step` (known or just learned), or None (unplaced)."""
    if step is not None and self._last is not None:
      self.next[self._last] = step
    self._last = step
    self._event = True

  def on_state(self, state):
    """The teacher's detection state this step (``sequence.UNKNOWN``: out of view), after
    its events (`on_event`)."""
    before, event = self._state, self._event
    self._state, self._event = state, False
    if state < 0:
      self._last = None
      return
    if (before >= 0 and not event
        and takes_an_interaction(self._held[before], self._held[state])):
      self._last = None                  # an event happened that the learner did not see
    if state == self.null:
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
