"""tasks.drop_trace in real physics: a small-arena teacher's wall drops are traced."""

from tasks import drop_trace
from vimaxson_mj.experiments import wall as experiment

SMALL = experiment.Settings(arena='small', n_red=8, max_steps=3000)


def test_teacher_drops_are_traced_with_their_approach():
  drops = drop_trace.trace('A', [0], SMALL)
  assert drops, 'the small-arena teacher laid no wall disc'
  first = drops[0]
  assert first['tip_is_green'] and first['touched_tip']
  assert 0 < len(first['steps']) <= drop_trace.LOOK_BACK
  assert {'bearing', 'turn', 'forward', 'to_tip', 'offset', 'source'} <= set(first['steps'][-1])
  assert abs(first['offset']) < 1.0
  s = drop_trace.summary(drops)
  assert s['green']['drops'] >= 1 and 0 <= s['green']['beyond_half'] <= 1


def test_a_bad_case_is_refused(capsys):
  import pytest
  with pytest.raises(SystemExit):
    drop_trace.main(['--case', 'D'])
  assert '--case must be one of' in capsys.readouterr().err
