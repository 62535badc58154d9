"""Motor babbling: the innate behaviour of a learner that fills its Model Networks.

Model choice (the paper has no such phase): before any demonstration the learner creeps
forward at ``FORWARD`` (half a unit a step) with a random turn of up to ``TURN`` (2 degrees)
each way every step, and now and then (probability ``P_BOUT`` a step) turns on the spot
at 4 degrees a step for a bout of ``BOUT`` steps (20-72 degrees), to the left and the
right in turn, which takes it off what it touches while it keeps roughly the way it
faced (a partner behind it stays behind it); it tries one interaction drawn uniformly from all of its
interaction outputs with probability ``P_TOUCH`` on a step on which it feels anything
(touching, holding, carry-bump) and ``P_IDLE`` otherwise, so that its own detection state
and events change by its own doing. Meanwhile it logs what it senses for
`model_learning` (its own state and events, the partner's seen state and events) and
its own tactile vectors for `detection_learning`. Nothing here knows a goal sequence or
the innate Model Networks. All randomness comes from the Generator passed in.
"""

import numpy as np

from vimaxson_mj.brain import adapter as adapter_lib
from vimaxson_mj.brain.networks import detection as detection_lib
from vimaxson_mj.brain.networks import model_learning

FORWARD = 0.125
TURN = 0.5
P_TOUCH = 0.2
P_IDLE = 0.02
P_BOUT = 0.01
BOUT = (5, 18)


class Babbler:
  """A babbling learner (agent `index`) watching agent `partner`."""

  def __init__(self, nodes, index, partner, rng, rule=model_learning.ContingencyRule()):
    """Fresh logs over `nodes`; `rule` is the contingency rule of its Model Networks."""
    self.nodes, self.index, self.partner, self.rng = nodes, index, partner, rng
    self.adapter = adapter_lib.Adapter(nodes.vocabulary, index)
    self.detection = detection_lib.Detection(nodes)
    self.models = model_learning.ModelLearner(nodes, rule)
    self.tactile = []          # own (touching, holding, carry_bump) > 0.5 per step
    self._motion = np.zeros(3)
    self._inter = np.zeros(len(nodes.interactions))
    self._bout, self._side = 0, int(rng.integers(2))

  def act(self, observation):
    """Logs this step's senses and returns the babbling action vector."""
    p = self.adapter.percept(observation)
    own = self.detection.detect(p.touching, p.holding, p.carry_bump)
    k = self.partner
    self.models.observe(own, p.events[self.index],
                        (p.others_touching[k], p.others_holding[k], p.others_carry_bump[k]),
                        p.events[k], p.others_visible[k] > 0.5)
    felt = np.concatenate([p.touching, p.holding, p.carry_bump]) > 0.5
    self.tactile.append(felt)
    m = self._motion
    m[:2] = TURN * self.rng.random(2)
    m[2] = FORWARD
    if self._bout == 0 and self.rng.random() < P_BOUT:
      self._bout = int(self.rng.integers(BOUT[0], BOUT[1] + 1))
      self._side = 1 - self._side
    if self._bout > 0:
      self._bout -= 1
      m[:] = 0.0
      m[self._side] = 1.0
    inter = self._inter
    inter[:] = 0.0
    if self.rng.random() < (P_TOUCH if felt.any() else P_IDLE):
      inter[self.rng.integers(len(inter))] = 1.0
    return self.adapter.action(m, inter, False, False)
