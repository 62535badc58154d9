"""Learned Model Networks in the physical world: the mirror rig, the small wall, blinding.

Margins (docs/learned-networks.md has the 10-seed records): with a phase of 2000 steps
the learned wall rows equalled the innate ones in 10 of 10 seeds of the record, so 2 of
3 here leave a seed's room; a wrong connection was never learned, so none is allowed.
"""

import numpy as np
import pytest

from vimaxson_mj.experiments import learned_networks as ln
from vimaxson_mj.experiments import wall
from tasks import learned_networks as cli

SEEDS = (0, 1, 2)
PHASE = ln.Settings(model_networks='learned', phase_steps=2000)
SMALL = wall.Settings(arena='small', n_red=8, wall_length=1)
#: The tests of the mirror phases take one worker under pytest-xdist (`babblers` is made
#: once, not once on each worker).
BABBLERS = pytest.mark.xdist_group('learned-networks-babblers')


@pytest.fixture(scope='module')
def babblers():
  """One 2000-step mirror phase per seed (the costly part, shared)."""
  return {seed: ln.model_phase(PHASE, seed) for seed in SEEDS}


@BABBLERS
def test_learned_tables_reach_the_innate_mapping(babblers):
  """The wall's rows of both Model Networks equal the innate one-to-one tables in at
  least 2 of 3 seeds; no row anywhere holds a wrong connection."""
  summaries = [ln.summary(b) for b in babblers.values()]
  assert sum(s['wall_rows_right'] for s in summaries) >= 2, [
      {k: v for k, v in s['rows'].items() if v != 'right'} for s in summaries]
  assert all(s['no_wrong_row'] for s in summaries)
  assert all(s['seen_steps'] > 0.5 * s['steps'] for s in summaries)


@BABBLERS
def test_a_learner_with_learned_networks_learns_the_wall_in_one_pass(babblers):
  """Case B on the small arena: with its learned Model Networks the learner has the
  Figure 7 networks after one pass in at least 2 of 3 seeds, and wherever its learned
  wall rows equal the innate ones it learns exactly what the innate learner learns."""
  got = []
  for seed, babbler in babblers.items():
    learned = ln.first_pass(seed, SMALL, babbler)
    innate = ln.first_pass(seed, SMALL)
    got.append(learned['figure7_first_pass'])
    if ln.summary(babbler)['wall_rows_right']:
      assert learned == innate
  assert sum(bool(g) for g in got) >= 2, got


def test_blinded_partner_teaches_nothing():
  """The partner behind the learner (out of view): it is never seen, and both learned
  Model Networks stay empty, over two seeds."""
  blind = ln.Settings(model_networks='learned', phase_steps=600, partner_view='hidden')
  for seed in (0, 1):
    b = ln.model_phase(blind, seed)
    inter, det = b.models.tables()
    assert not b.models.seen.any()
    assert inter.weights.sum() == 0 and det.weights.sum() == 0
    assert sum(len(t) for t in b.models.own_events.times) > 0   # it did babble


def test_mirror_never_does_what_it_is_told_not_to():
  """The partner mirrors the learner's action except the interactions it never does,
  and recolours through its palette."""
  vocab = ln.rig_layout(ln.Settings()).vocabulary
  names = vocab.actions
  act = np.zeros(len(names))
  act[names.index('colour_green')] = act[names.index('pick_up')] = 1.0
  act[:3] = (1.0, 2.0, 3.0)
  never = ln.Mirror(vocab, ln.Settings(partner_never=('colour_green',))).action(act)
  assert never[names.index('colour_green')] == 0 and never[names.index('pick_up')] == 1
  assert never[:3].tolist() == [1.0, 2.0, 3.0]
  other = ln.Mirror(vocab, ln.Settings(partner_palette='other')).action(act)
  assert other[names.index('colour_red')] == 1 and other[names.index('colour_green')] == 0


@pytest.mark.parametrize('fields, match', [
    (dict(phase_steps=0), 'phase_steps'), (dict(phase_steps=-5), 'phase_steps'),
    (dict(reset_every=0), 'reset_every'), (dict(window=-1), 'window'),
    (dict(window=500), 'window'), (dict(threshold=0), 'threshold'),
    (dict(threshold=1.01), 'threshold'), (dict(partner_distance=9.0), 'cannot be placed'),
    (dict(partner_distance=0.5), 'cannot be placed'),
    (dict(partner_view='hidden', partner_distance=2.4), 'cannot be placed'),
    (dict(partner_never=('fly',)), 'partner_never'), (dict(model_networks='x'), 'model'),
    (dict(partner_palette='x'), 'partner_palette')])
def test_bad_settings_are_refused(fields, match):
  """Each bad value: a ValueError naming it and what is allowed."""
  with pytest.raises(ValueError, match=match):
    ln.Settings(**fields)


@pytest.mark.parametrize('argv', [['phases', '--phase-steps', '0'],
                                  ['wall', '--window', '-3'],
                                  ['robustness', '--variants', 'nope'],
                                  ['wall', '--partner-distance', '7']])
def test_command_line_bad_input_exits_2(argv, capsys):
  """The command line: one line on stderr and exit status 2, before any simulation."""
  with pytest.raises(SystemExit) as e:
    cli.main(argv)
  assert e.value.code == 2
  err = capsys.readouterr().err.strip().splitlines()
  assert err[-1].startswith('python -m tasks.learned_networks')
