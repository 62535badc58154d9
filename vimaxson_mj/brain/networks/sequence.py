"""The Sequence Network and goal-sequence learning (paper sections 2.5 and 4.4, Algorithm 1).

The Sequence Network ``S[d, g]`` activates goal node g while detection node d is active.

Algorithm 1 (one event at time t, vectors over the goal and detection banks):

* step 2: the selected un-used goal node falls, ``G_g^t <- 0``;
* step 3: ``S[d, g] <- G_g^{t-1} - G_g^t`` for every goal g that fell and every detection
  node d whose activation fell (``D_d^t - D_d^{t-1} < 0``);
* step 4: ``WA[d, a] <- A_a`` for every detection node d that rose and every interaction
  output a (A = the interaction output vector, given by the Interaction-Model from the
  teacher's seen event);
* steps 1 and 5: a goal node is selected at random from the pool of un-used goal nodes
  and set to 1.

Reading of D (docs/model.md): D^t is the detection state at the moment of the event,
before the interaction changes it (the state last seen before the event's observation);
D^{t-1} is the state before the last *change* of detection state. ``DetectionHistory`` tracks both.

Model choices:

* the learner's view of the teacher's state is *unknown* while the teacher is out of view;
  an event is learned only when both D^t and D^{t-1} were seen (the learner watched the
  teacher's last change of state). Otherwise it is ignored and the selected goal stays.
  This is what makes any-order learning (section 6) safe: a part of the sequence seen
  after a gap cannot be paired with a state seen before the gap.
* the pool of un-used goal nodes is the un-used bank ``g1 .. gN`` minus every node that
  sequence learning has already consumed or that has any non-zero Sequence or Value weight;
  when it is empty, sequence learning stops (events are ignored) and ``exhausted`` is set.
* step 4 assigns the whole row ``WA[d, :] <- A`` literally as Algorithm 1 writes it.
* a *step* is an event as the learner places it: the state it happened in (D^t) and its
  interactions; ``steps`` maps the learned ones, in the order learned, to (D^{t-1}, the
  goal that fell). With ``skip_known`` (a learner that judges its own observation,
  `agent.Params.judges_observation`) a step seen again (a later pass, or a part watched
  twice) is *known*, whatever state preceded it this time: it teaches nothing and the
  selected goal stays selected. Without it, Algorithm 1 as written gives a second goal
  node to a state that has one each time the learner watches that part again, and a
  learner that pieces a sequence together from several passes (any-order learning,
  section 6) could never end with Figure 7's networks; a teacher that touched another
  disc on its way would also add a second goal for the same event. What the first
  sighting paired stays (a wrong pairing is not corrected). Off by default: the paper's
  learner sees one pass.
"""

import numpy as np

from vimaxson_mj.brain.networks import value as value_lib
from vimaxson_mj.brain import weights as weights_lib

UNKNOWN = -1


class Sequence(weights_lib.DetectionNetwork):
  """First-order Sequence Network: weights S[detection node, goal node]."""

  COLUMNS = 'goals'
  NAME = 'Sequence'


class DetectionHistory:
  """D^t and D^{t-1} of Algorithm 1: the current state and the one before its last change."""

  def __init__(self):
    """Starts with both states unknown."""
    self.current = UNKNOWN
    self.previous = UNKNOWN

  def update(self, state):
    """Records the state seen this step (UNKNOWN forgets both: the view was lost)."""
    if state == UNKNOWN:
      self.current = self.previous = UNKNOWN
    elif state != self.current:
      self.previous, self.current = self.current, state

  def complete(self):
    """True when both D^t and D^{t-1} are known."""
    return self.current != UNKNOWN and self.previous != UNKNOWN


def one_hot(index, size):
  """A float vector of `size` zeros with a 1 at `index`."""
  v = np.zeros(size)
  v[index] = 1.0
  return v


def sequence_learning(seq_weights, int_weights, g_prev, g_now, d_prev, d_now, a):
  """Algorithm 1 steps 3 and 4 on goal, detection and interaction-output vectors."""
  g_fell = (g_now - g_prev) < 0
  d_delta = d_now - d_prev
  d_fell, d_rose = d_delta < 0, d_delta > 0
  if g_fell.any() and d_fell.any():
    seq_weights[np.ix_(d_fell, g_fell)] = (g_prev - g_now)[g_fell]
  if d_rose.any():
    int_weights[d_rose, :] = a


def select_unused_goal(rng, pool):
  """Step 1/5: a goal index drawn uniformly from `pool`, or None when it is empty."""
  if len(pool) == 0:
    return None
  return int(pool[rng.integers(len(pool))])


class SequenceLearner:
  """The procedural part of Algorithm 1: the selected goal and the D history."""

  def __init__(self, nodes):
    """A learner over the un-used goal bank of `nodes`, with no goal selected yet."""
    self.nodes = nodes
    self.bank = np.arange(len(nodes.goals))[nodes.unused_slice]
    self.consumed = np.zeros(len(nodes.goals), dtype=bool)
    self.goal = None
    self.exhausted = False
    self.history = DetectionHistory()
    self.steps = {}          # (D^t, interactions) -> (D^{t-1}, the goal that learned it)
    self.last_step = None    # the step of the last event seen (None: not placeable)

  def pool(self, seq_weights, value_weights):
    """Indices of un-used goal nodes: unconsumed and with all weights in and out zero."""
    b = self.bank
    free = ~self.consumed[b] & ~seq_weights[:, b].any(axis=0) & ~value_weights[b].any(axis=1)
    return b[free]

  def select(self, rng, seq_weights, value_weights):
    """Selects and returns a new random un-used goal (None when the pool is empty)."""
    self.goal = select_unused_goal(rng, self.pool(seq_weights, value_weights))
    self.exhausted = self.goal is None
    return self.goal

  def stop(self):
    """Deselects the goal and forgets the history (sequence learning switched off)."""
    self.goal = None
    self.history = DetectionHistory()

  def on_event(self, rng, sequence, interaction, value, a, mask, skip_known=False):
    """Runs Algorithm 1 steps 2-5 for one seen event; returns the goal that fell or None.

    `a` is the interaction output vector of the event, `mask` the sensors of its objects;
    `skip_known`: a step already learned teaches nothing again. ``last_step`` becomes
    the event's step (learned now or known) or None (not learned: the teacher's last
    change of state was not seen, or no un-used goal is left).
    """
    g, h = self.goal, self.history
    self.last_step = None
    if g is None or not h.complete():
      return None
    step = (h.current, tuple(int(i) for i in np.flatnonzero(a)))
    self.last_step = step
    if skip_known and step in self.steps:
      return None                                                   # a known step
    self.steps.setdefault(step, (h.previous, g))
    n_goals, n_det = len(self.nodes.goals), len(self.nodes.detection)
    g_prev = one_hot(g, n_goals)
    g_now = np.zeros(n_goals)                                        # step 2
    sequence_learning(sequence.weights, interaction.weights, g_prev, g_now,
                      one_hot(h.previous, n_det), one_hot(h.current, n_det), a)  # 3, 4
    value_lib.value_learning(value.weights, g, -1.0, mask)   # the goal fell by 1
    self.consumed[g] = True
    self.select(rng, sequence.weights, value.weights)               # step 5
    return g
