"""Model Networks learned from correlations (the paper's future work, section 6.2).

The learner starts with empty Interaction-Model and Detection-Model tables and fills them
from what it senses while it and a partner act (`experiments.learned_networks` stages the
situation). Per control step it records, from its own senses only:

* its own detection state (its Detection Network on its own touch) and its own events
  (row ``self`` of ``events``);
* the partner's state as its Teacher Detection Nodes read it (the innate Detection rule on
  the partner's ``others_*`` rows) and the partner's events it sees (the partner's row of
  ``events``), or nothing when the partner is out of view.

Never the partner's internal state, never the innate one-to-one tables.

The rule (`ContingencyRule`): a contingency over onsets. An *onset* of a node is a step
at which it becomes active (a detection node the agent now detects and did not on the
step before; an interaction it performs, or sees the partner perform). For a partner
node p (``Teacher_<d>`` or ``Seen_<a>``) and an own node o:

    dP(o | p) = P(an onset of o within +-window steps | an onset of p)
                - P(an onset of o within +-window steps | any step the partner was seen)

The first term counts over p's seen onsets, the second is o's base rate over the steps
on which the partner was in view. p -> o is connected (weight 1) when o has the largest
dP of p's row, dP >= threshold and p had at least ``MIN_ONSETS`` seen onsets; a row with
none stays empty (the learner has no model of that node). Onsets, not occupancy: a
state held for long (Null, Holding_Red) would otherwise dominate by its duration.

Model choice: the tables are computed from the counts at the end of the phase (`tables`);
the counts grow online, one `observe` call a step.
"""

import dataclasses

import numpy as np

from vimaxson_mj.brain.networks import detection as detection_lib
from vimaxson_mj.brain.networks import sequence as sequence_lib
from vimaxson_mj.brain import weights as weights_lib

#: A partner node needs this many seen onsets before it may be connected at all.
MIN_ONSETS = 3
#: Defaults of the rule: onsets within 2 control steps of each other; a contingency of 0.5.
WINDOW = 2
THRESHOLD = 0.5
#: The largest window a rule accepts (steps): beyond it every onset co-occurs with all.
MAX_WINDOW = 200


@dataclasses.dataclass(frozen=True)
class ContingencyRule:
  """The stated rule: onsets within `window` steps, contingency at least `threshold`."""

  window: int = WINDOW
  threshold: float = THRESHOLD

  def __post_init__(self):
    if (isinstance(self.window, bool) or not isinstance(self.window, (int, np.integer))
        or not 0 <= self.window <= MAX_WINDOW):
      raise ValueError(f'window must be a whole number of control steps in [0, '
                       f'{MAX_WINDOW}], got {self.window!r}')
    if not (isinstance(self.threshold, (int, float)) and 0 < self.threshold <= 1):
      raise ValueError(f'threshold must be a contingency in (0, 1], got {self.threshold!r}')


class OnsetLog:
  """Onset times of the nodes of one bank, and the steps on which they could be seen."""

  def __init__(self, n):
    """An empty log over `n` nodes."""
    self.times = [[] for _ in range(n)]

  def add(self, step, active):
    """Records an onset at `step` for every index in `active`."""
    for k in active:
      self.times[k].append(step)

  def counts(self):
    """(n,) onsets of each node."""
    return np.array([len(t) for t in self.times])

  def before(self, step):
    """The log of the onsets before `step` (the same phase, cut short)."""
    out = OnsetLog(0)
    out.times = [[t for t in times if t < step] for times in self.times]
    return out

  def near(self, n_steps, window):
    """(n, n_steps) bool: an onset of the node lies within `window` steps of the step."""
    out = np.zeros((len(self.times), n_steps + 2 * window + 1), dtype=bool)
    for k, times in enumerate(self.times):
      for t in times:
        out[k, t:t + 2 * window + 1] = True
    return out[:, window:window + n_steps]


def contingency(partner, own, seen, n_steps, window):
  """(P, O) dP(o | p) of the module docstring, and (P,) seen onsets of each p.

  `partner`, `own`: OnsetLog of the partner's and the own nodes; `seen`: (n_steps,) bool,
  the partner in view.
  """
  near = own.near(n_steps, window)
  n_seen = max(int(seen.sum()), 1)
  base = near[:, seen].sum(axis=1) / n_seen
  onsets = partner.counts()
  hits = np.zeros((len(partner.times), len(own.times)))
  for p, times in enumerate(partner.times):
    for t in times:
      hits[p] += near[:, t]
  with np.errstate(invalid='ignore', divide='ignore'):
    given = np.where(onsets[:, None] > 0, hits / np.maximum(onsets[:, None], 1), 0.0)
  return given - base[None, :], onsets


def connections(dp, onsets, threshold):
  """(P, O) 0/1 table: each partner row's best own column, where the rule allows it."""
  table = np.zeros_like(dp)
  for p in range(dp.shape[0]):
    if onsets[p] < MIN_ONSETS:
      continue
    o = int(np.argmax(dp[p]))
    if dp[p, o] >= threshold:
      table[p, o] = 1.0
  return table


class ModelLearner:
  """Accumulates one learner's onsets over a phase and builds its two Model Networks."""

  def __init__(self, nodes, rule=ContingencyRule()):
    """Empty logs over `nodes`' detection and interaction banks."""
    if not isinstance(rule, ContingencyRule):
      raise ValueError(f'rule must be a ContingencyRule, got {type(rule).__name__}')
    self.nodes, self.rule = nodes, rule
    self.partner_detection = detection_lib.Detection(nodes)
    nd, ni = len(nodes.detection), len(nodes.interactions)
    self.own_states, self.partner_states = OnsetLog(nd), OnsetLog(nd)
    self.own_events, self.partner_events = OnsetLog(ni), OnsetLog(ni)
    self._own_prev = sequence_lib.UNKNOWN
    self._partner_prev = sequence_lib.UNKNOWN
    self._seen = []

  @property
  def seen(self):
    """(steps,) bool: the partner in view on each step."""
    return np.array(self._seen, dtype=bool)

  def cut(self):
    """A break in what is sensed (the scene set again): no onset spans it."""
    self._own_prev = self._partner_prev = sequence_lib.UNKNOWN

  @property
  def steps(self):
    """Steps observed so far."""
    return len(self._seen)

  def observe(self, own_state, own_events, partner_rows, partner_events, visible):
    """One step: the own detection index, the own events (I, T), the partner's tactile
    rows (touching, holding, carry_bump), its events (I, T) and whether it is in view."""
    t = len(self._seen)
    if self._own_prev != sequence_lib.UNKNOWN and own_state != self._own_prev:
      self.own_states.add(t, (own_state,))
    self._own_prev = own_state
    self.own_events.add(t, np.flatnonzero((own_events > 0.5).any(axis=1)))
    self._seen.append(bool(visible))
    if not visible:
      self._partner_prev = sequence_lib.UNKNOWN   # what it became out of view is unknown
      return
    state = self.partner_detection.detect(*partner_rows)
    if self._partner_prev != sequence_lib.UNKNOWN and state != self._partner_prev:
      self.partner_states.add(t, (state,))
    self._partner_prev = state
    self.partner_events.add(t, np.flatnonzero((partner_events > 0.5).any(axis=1)))

  def contingencies(self, steps=None):
    """{'detection': (dP, onsets), 'interaction': (dP, onsets)} over the first `steps`
    steps (default: all so far): what a phase of that length would have learned."""
    n = self.steps if steps is None else min(int(steps), self.steps)
    seen, w = np.array(self._seen[:n], dtype=bool), self.rule.window
    logs = [log.before(n) for log in (self.partner_states, self.own_states,
                                      self.partner_events, self.own_events)]
    return {'detection': contingency(logs[0], logs[1], seen, n, w),
            'interaction': contingency(logs[2], logs[3], seen, n, w)}

  def tables(self, steps=None):
    """(Interaction-Model, Detection-Model) WeightTables learned over the first `steps`
    steps (default: all so far)."""
    c, nodes = self.contingencies(steps), self.nodes
    inter = connections(*c['interaction'], self.rule.threshold)
    det = connections(*c['detection'], self.rule.threshold)
    return (weights_lib.WeightTable(tuple(f'Seen_{a}' for a in nodes.interactions),
                                    nodes.interactions, inter, 'Interaction-Model'),
            weights_lib.WeightTable(tuple(f'Teacher_{d}' for d in nodes.detection),
                                    nodes.detection, det, 'Detection-Model'))
