"""The protocol's phase machine: every transition, and a pass judged whole or missed."""

import types

import numpy as np
import pytest

from vimaxson_mj.experiments import protocol

P, S = protocol.Phase, protocol.Signal


@pytest.mark.parametrize('phase,signal,after', [
    (P.OBSERVE, S.DROP, P.DROPPED),
    (P.OBSERVE, S.NULL, P.OBSERVE),
    (P.MISSED, S.NULL, P.OBSERVE),
    (P.MISSED, S.DROP, P.MISSED_DROPPED),
    (P.DROPPED, S.WHOLE, P.BUILD),
    (P.DROPPED, S.PARTIAL, P.MISSED),
    (P.MISSED_DROPPED, S.WHOLE, P.BUILD),
    (P.MISSED_DROPPED, S.PARTIAL, P.MISSED),
    (P.BUILD, S.DROP, P.BUILD),
    (P.BUILD, S.NULL, P.BUILD),
])
def test_transition(phase, signal, after):
  assert protocol.transition(phase, signal) is after


class FakeLearner:
  """A learner whose detection and consumed learning goals the test sets."""

  def __init__(self):
    self.detection, self.learner, self.forgot = 'Holding_Red', types.SimpleNamespace(
        consumed=np.zeros(4, bool)), 0

  def state_summary(self):
    return {'detection': self.detection}

  def forget_sequence(self):
    self.forgot += 1


def test_a_missed_pass_is_shown_again_from_the_teachers_null():
  learner = FakeLearner()
  demo = protocol.Demonstration(learner, repeat=True, matches=lambda _: False)
  demo.after_step(teacher_events=4, teacher_dropped=True)
  assert demo.phase is P.DROPPED
  learner.learner.consumed[:3] = True                 # the learner saw 3 of the 4 events
  assert not demo.judge() and demo.phase is P.MISSED and demo.demonstrations == 1
  demo.after_step(teacher_events=1, teacher_dropped=True)   # a drop before Null: missed
  assert demo.phase is P.MISSED_DROPPED and not demo.judge()
  learner.detection = 'Null'
  demo.after_step(teacher_events=0, teacher_dropped=False)
  assert demo.phase is P.OBSERVE and learner.forgot == 1
  learner.learner.consumed[:] = True
  demo.after_step(teacher_events=4, teacher_dropped=True)
  assert demo.judge() and demo.phase is P.BUILD and demo.demonstrations == 3
  assert demo.figure7_first_pass is False


def test_without_repeat_the_first_pass_ends_observation():
  demo = protocol.Demonstration(FakeLearner(), repeat=False, matches=lambda _: True)
  demo.after_step(teacher_events=4, teacher_dropped=True)
  assert demo.judge() and demo.phase is P.BUILD and demo.figure7_first_pass


def test_case_a_builds_from_the_start():
  assert protocol.Demonstration(None, repeat=True, matches=None).phase is P.BUILD
