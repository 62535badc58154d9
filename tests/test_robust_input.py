"""Bad input refused at parse time with one line, records and tables read with care
(issue 31, items 6, 7, 8, 9 and 11): no traceback, no run started."""

import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from tasks import fidelity
from tasks import imitate
from tasks import pool
from tasks import view
from tasks import wall
from vimaxson_mj import study
from vimaxson_mj.environments import suite
from vimaxson_mj.experiments import sequence_file
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.world import physics_params

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FETCH = os.path.join(ROOT, 'tasks', 'sequences', 'fetch.toml')
RECORD = os.path.join(ROOT, 'results', 'current', 'results.json')


def _one_line(capsys, parse, argv):
  """The last stderr line of parse(argv), which must exit with status 2, no traceback."""
  with pytest.raises(SystemExit) as e:
    parse(argv)
  err = capsys.readouterr().err
  assert e.value.code == 2 and 'Traceback' not in err, err
  return err.strip().splitlines()[-1]


def _sequence(tmp_path, old, new):
  """fetch.toml with `old` replaced by `new` (which must be there)."""
  with open(FETCH) as f:
    text = f.read()
  assert old in text
  path = tmp_path / 'changed.toml'
  path.write_text(text.replace(old, new))
  return str(path)


def _study(tmp_path, text, top=''):
  """A study file: top-level keys `top`, then the tiny wall of the small arena as its
  [settings], then `text` (its [grid] or [sample])."""
  path = tmp_path / 'study.toml'
  path.write_text(f'cases = ["A"]\n{top}[settings]\narena = "small"\nn_red = 8\n'
                  f'wall_length = 1\n{text}')
  return str(path)


# ---- item 6: what used to raise at parse time ---------------------------------------

@pytest.mark.parametrize('old, new, says', [
    ('max_steps = 30000', 'max_steps = inf', 'settings.max_steps: max_steps must '
                                             'be finite'),
    ('distance = 0.6', 'distance = inf', 'completion.distance: must be a number > 0'),
    ('distance = 0.6', 'distance = 1e300', 'completion.distance: must be a number > 0'),
])
def test_a_sequence_file_out_of_range_is_one_line(tmp_path, capsys, old, new, says):
  path = _sequence(tmp_path, old, new)
  assert says in _one_line(capsys, imitate.parse_args, [path, '--check'])


def test_huge_counts_and_an_infinite_sample_are_one_line(tmp_path, capsys):
  assert '--runs must be <=' in _one_line(capsys, wall.parse_args, ['--runs', '10000000000'])
  path = _study(tmp_path, '[grid]\nfloor_damping = [600.0]\n', top='seeds = 10000000000\n')
  assert 'seeds needs count >= 1 (at most 100000)' in _one_line(capsys, fidelity.parse_args, [path])
  path = _study(tmp_path, '[sample]\nn = 2\nfloor_damping = {low = 1.0, high = inf}\n')
  assert '[sample] floor_damping: parameter floor_damping must be finite' in \
      _one_line(capsys, fidelity.parse_args, [path])


# ---- item 7: what used to be accepted ------------------------------------------------

@pytest.mark.parametrize('old, new, says', [
    ('half_size = 1.5', 'half_size = inf', 'arena.half_size: must be a number > 0'),
    ('agent_region = [-1.2, -1.2, 1.2, -0.3]', 'agent_region = [-1.2, -1.2, inf, -0.3]',
     'arena.agent_region: must be [x_min, y_min, x_max, y_max], four finite numbers'),
    ('region = [-1.1, -1.2, 1.1, -0.3]', 'region = [-1.1, -inf, 1.1, -0.3]',
     'group[1].region: must be [x_min, y_min, x_max, y_max], four finite numbers'),
])
def test_infinite_lengths_in_a_sequence_file_are_refused(tmp_path, capsys, old, new, says):
  path = _sequence(tmp_path, old, new)
  assert says in _one_line(capsys, imitate.parse_args, [path, '--check'])


def test_a_layout_refuses_infinite_and_huge_values():
  wall_layout = layout_lib.wall_layout(n_red=8)
  for change, says in (({'arena_half_size': float('inf')}, 'arena_half_size must be > 0'),
                       ({'agent_region': (0, 0, float('inf'), 1)}, 'four finite numbers'),
                       ({'arena_half_size': 1e6}, 'arena_half_size must be > 0')):
    with pytest.raises(ValueError, match=says):
      dataclasses.replace(wall_layout, **change)


def test_a_study_refuses_a_disc_too_big_and_a_drive_of_1e300(tmp_path, capsys):
  path = _study(tmp_path, '[grid]\ndisc_radius = [5.0]\n')
  assert 'disc_radius must be at most' in _one_line(capsys, fidelity.parse_args, [path])
  path = _study(tmp_path, '[grid]\ndisc_radius = [0.5]\n')     # within the limit, yet
  assert 'to scatter' in _one_line(capsys, fidelity.parse_args, [path])  # no room for it
  with pytest.raises(ValueError, match='drive_force must be at most'):
    physics_params.PhysicsParams(drive_force=1e300)


# ---- item 11: small things -----------------------------------------------------------

def test_a_directory_and_a_palette_string_are_named(tmp_path, capsys):
  assert 'is a directory, not a sequence file' in _one_line(capsys, imitate.parse_args,
                                                             [str(tmp_path)])
  path = _sequence(tmp_path, 'palette = ["red", "blue"]', 'palette = "red"')
  assert 'palette: must be a list of colour names' in _one_line(capsys, imitate.parse_args,
                                                                 [path, '--check'])


def test_actions_must_be_real_numbers():
  env = suite.load('discotech', 'forage', task_kwargs={'random': 0})
  env.reset()
  n = env.action_spec().shape[0]
  for bad in (np.array(['1'] * n), ['0.5'] * n, np.full(n, 1 + 2j)):
    with pytest.raises(ValueError, match='actions must be real numbers'):
      env.step(bad)
  env.step(np.zeros(n))


def test_the_viewer_without_a_display_is_one_line():
  env = {k: v for k, v in os.environ.items() if k not in ('DISPLAY', 'WAYLAND_DISPLAY')}
  done = subprocess.run([sys.executable, '-m', 'tasks.view'], cwd=ROOT, env=env,
                        capture_output=True, text=True, timeout=120)
  assert done.returncode == 2 and 'Traceback' not in done.stderr, done.stderr
  assert done.stderr.strip().splitlines() == [f'error: {view.display_problem({})}']


# ---- item 8: tasks.pool --------------------------------------------------------------

def _pool(capsys, *docs, tmp_path):
  """(exit status, stdout, stderr) of tasks.pool over `docs` written as files."""
  paths = []
  for k, doc in enumerate(docs):
    path = doc if isinstance(doc, str) else tmp_path / f'r{k}.json'
    if not isinstance(doc, str):
      path.write_text(json.dumps(doc))
    paths.append(str(path))
  try:
    status = pool.main(paths)
  except SystemExit as e:
    status = e.code
  out, err = capsys.readouterr()
  assert 'Traceback' not in err
  return status, out, err


def test_pool_refuses_what_it_cannot_pool_with_one_line(tmp_path, capsys):
  with open(RECORD) as f:
    good = json.load(f)
  imitation = {'spec': 'fetch.toml', 'cases': {'B': {'runs_detail': []}}, 'settings': {}}
  no_seed = json.loads(json.dumps(good))
  del no_seed['cases']['A']['runs_detail'][0]['seed']
  bad_steps = json.loads(json.dumps(good))
  bad_steps['cases']['A']['runs_detail'][0]['steps'] = 'many'
  not_a_run = json.loads(json.dumps(good))
  not_a_run['cases']['A']['runs_detail'][0] = 7
  empty = dict(good, cases={})
  unknown = dict(good, cases={'D': good['cases']['A']})
  for doc, says in ((imitation, 'a tasks.imitate record, not a wall record'),
                    (no_seed, 'case A run 0 has no whole-number "seed"'),
                    (bad_steps, 'case A seed 0: "steps" must be a whole number'),
                    (not_a_run, 'case A run 0 is not a run'),
                    (empty, 'the record holds no runs'),
                    (unknown, "unknown case 'D'")):
    status, out, err = _pool(capsys, doc, tmp_path=tmp_path)
    assert status == 2 and out == '' and len(err.strip().splitlines()) == 1, err
    assert says in err and 'r0.json' in err


def test_pool_says_what_it_pooled_and_what_it_did_not(tmp_path, capsys):
  with open(RECORD) as f:
    good = json.load(f)
  part = json.loads(json.dumps(good))
  for entry in part['cases'].values():          # an interrupted record of seeds 10 and 11
    entry['runs_detail'] = [dict(r, seed=10 + k) for k, r in
                            enumerate(entry['runs_detail'][:2])]
  part['cases'] = {'A': part['cases']['A']}
  part['incomplete'] = {'runs_finished': 2, 'runs_planned': 3, 'missing': [['A', 12]]}
  part['errors'] = [{'case': 'A', 'seed': 12, 'error': 'ValueError: x', 'timed_out': False}]
  status, out, err = _pool(capsys, RECORD, part, tmp_path=tmp_path)
  assert status == 0
  assert out.splitlines()[0] == (f'pooled {30 + 2} runs of cases A, B, C from 2 record(s): '
                                 f'{RECORD} (30 runs), {tmp_path / "r1.json"} (2 runs)')
  assert 'A: seeds 0-11 (12 runs)' in out
  assert 'r1.json: incomplete (interrupted: 2 of 3 runs finished)' in err
  assert 'r1.json: 1 failed run(s) not pooled' in err


# ---- item 9: results.csv -------------------------------------------------------------

def _rows(tmp_path, error='line one\x0cform feed\u2028line sep'):
  """A tiny study's two jobs as table rows (their metrics empty, `error` each)."""
  s = study.load(_study(tmp_path, '[grid]\nfloor_damping = [600.0]\n', top='seeds = 2\n'))
  return s.output, [study.failed_row(job, f'{error} {k}') for k, job in enumerate(s.jobs)]


def test_results_csv_round_trips_every_cell(tmp_path):
  folder, rows = _rows(tmp_path)
  table = study.Table(folder)
  for row in rows:
    table.append(row)
  again = study.Table(folder)
  assert again.rows == rows
  assert study.Table(folder).rows == rows         # the rewrite kept them too


def test_a_corrupted_parameter_cell_is_not_a_done_run(tmp_path):
  folder, rows = _rows(tmp_path, 'plain error')
  table = study.Table(folder)
  for row in rows:
    table.append(row)
  path = os.path.join(folder, study.RESULTS_CSV)
  with open(path, newline='') as f:
    text = f.read()
  assert text.count(',600.0,') == 2
  with open(path, 'w', newline='') as f:
    f.write(text.replace(',600.0,', ',601.0,', 1))  # one run's floor_damping corrupted
  assert study.Table(folder).done_ids == {rows[1]['run_id']}


def test_binary_junk_in_results_csv_is_refused_naming_the_file(tmp_path, capsys):
  folder, _ = _rows(tmp_path)
  os.makedirs(folder)
  path = os.path.join(folder, study.RESULTS_CSV)
  with open(path, 'wb') as f:
    f.write(bytes(range(256)) * 4)
  with pytest.raises(ValueError, match=f'{path}: cannot read the study table'):
    study.Table(folder)
  message = _one_line(capsys, fidelity.parse_args, [os.path.join(str(tmp_path),
                                                                 'study.toml')])
  assert path in message
