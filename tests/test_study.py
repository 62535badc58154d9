"""Fidelity studies: TOML checks, metrics, determinism, resume after a kill, Dask, report."""

import vimaxson_mj  # noqa: F401

import os
import signal
import subprocess
import sys
import time

import pytest

import results_csv
from tasks import fidelity
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.study import metrics
from vimaxson_mj.world import physics_params
from vimaxson_mj import study

#: The tests of the loopback Dask cluster and the study's reference run share one worker
#: under pytest-xdist, so each fixture is built once.
SHARED_CLUSTER = pytest.mark.xdist_group('dask-cluster-and-study-reference')

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.dirname(sys.executable)

TINY = """
name = "tiny"
cases = ["A", "B"]
seeds = {{start = 0, count = {count}}}
output = "out"
[settings]
wall_length = 1
max_steps = 1000
[grid]
floor_damping = [300, 600.0]
"""


def _write(tmp_path, text, name='study.toml'):
  path = tmp_path / name
  path.write_text(text)
  return str(path)


def _tiny(tmp_path, count=1, name='study.toml'):
  return study.load(_write(tmp_path, TINY.format(count=count), name))


# ---- the study file -----------------------------------------------------------------

@pytest.mark.parametrize('text,message', [
    ('[grid]\nfloor_slipperiness = [1.0]', "unknown parameter 'floor_slipperiness' in [grid]"),
    ('cases = ["A", "D"]\n[grid]\nmode = ["ideal"]', "unknown case 'D'"),
    ('[grid]', '[grid] is empty'),
    ('[grid]\ndisc_mass = []', '[grid] disc_mass has no values'),
    ('[grid]\ndisc_mass = [0.5, -1.0]', 'disc_mass must be > 0, got -1.0'),
    ('[grid]\nmode = ["ideal", "exact"]', "unknown mode 'exact'"),
    ('[grid]\nphysics_timestep = [0.003]', 'does not divide'),
    ('[settings]\nwall_length = 0\n[grid]\nmode = ["ideal"]', 'wall_length must be >= 1'),
    ('[settings]\nspeed = 1\n[grid]\nmode = ["ideal"]', "unknown parameter 'speed' in [settings]"),
    ('cases = ["A"]', 'exactly one of [grid] and [sample]'),
    ('seeds = 0\n[grid]\nmode = ["ideal"]', 'seeds needs count >= 1'),
    ('colour = 1\n[grid]\nmode = ["ideal"]', "unknown key(s) ['colour']"),
    ('[grid]\nmax_steps = [1.5]', 'max_steps must be an integer'),
    ('[sample]\nn = 3', '[sample] is empty'),
    ('[sample]\nn = 2\ndisc_mass = {low = 1.0, high = 0.5}', 'low < high'),
    ('[grid\n', 'not valid TOML'),
])
def test_bad_study_fails_before_running(tmp_path, text, message):
  with pytest.raises(ValueError) as e:
    study.load(_write(tmp_path, text))
  assert message in str(e.value)


def test_cli_reports_a_bad_study_and_exits(tmp_path, capsys):
  path = _write(tmp_path, '[grid]\ndrive_force = [0.0]')
  with pytest.raises(SystemExit) as e:
    fidelity.parse_args([path])
  assert e.value.code == 2
  assert 'drive_force must be > 0, got 0.0' in capsys.readouterr().err
  with pytest.raises(SystemExit):
    fidelity.parse_args([str(tmp_path / 'missing.toml')])
  assert 'does not exist' in capsys.readouterr().err


def test_cli_refuses_a_table_of_other_columns_before_running(tmp_path, capsys):
  path = _write(tmp_path, TINY.format(count=1))
  (tmp_path / 'out').mkdir()
  (tmp_path / 'out' / study.RESULTS_CSV).write_text('run_id,case,seed,old_column\n')
  with pytest.raises(SystemExit) as e:
    fidelity.parse_args([path])
  assert e.value.code == 2
  err = capsys.readouterr().err
  assert 'other columns' in err and "extra ['old_column']" in err


def test_grid_expands_every_combination_with_stable_ids(tmp_path):
  s = study.load(_write(tmp_path, 'cases = ["A", "C"]\nseeds = [3, 5]\n[grid]\n'
                        'mode = ["ideal", "dynamic"]\ndisc_mass = [0.25, 1]'))
  assert len(s.points) == 4 and len(s.jobs) == 16
  assert s.swept == ['mode', 'disc_mass']
  assert s.output == str(tmp_path / 'study')
  assert len({j.run_id for j in s.jobs}) == 16
  # An int written for a float parameter is the same run as the float.
  again = study.load(_write(tmp_path, 'cases = ["A", "C"]\nseeds = [3, 5]\n[grid]\n'
                            'mode = ["ideal", "dynamic"]\ndisc_mass = [0.25, 1.0]', 'b.toml'))
  assert [j.run_id for j in s.jobs] == [j.run_id for j in again.jobs]
  job = s.jobs[0]
  assert job.settings().physics_params == physics_params.PhysicsParams(mode='ideal', disc_mass=0.25)


def test_sample_is_seeded_and_in_range(tmp_path):
  text = ('[sample]\nn = 5\nseed = 7\nfloor_damping = {low = 100, high = 1000, log = true}'
          '\nmode = ["ideal", "dynamic"]')
  a = study.load(_write(tmp_path, text))
  b = study.load(_write(tmp_path, text, 'b.toml'))
  assert a.points == b.points and len(a.points) == 5
  assert all(100 <= p['floor_damping'] <= 1000 for p in a.points)


# ---- metrics ------------------------------------------------------------------------

def test_metrics_of_a_run():
  settings = experiment.Settings(wall_length=2, max_steps=1500)
  run = experiment.Run('B', 0, settings)
  result, m = metrics.measure(run)
  plain = experiment.Run('B', 0, settings).run()
  assert result.steps == plain.steps and result.wall_xy == plain.wall_xy  # observing is free
  assert m['wall_damage'] >= 0 and m['grip_failures'] >= 0 and m['physics_warnings'] >= 0
  assert 0 <= m['tracking_turn_deg'] < 4 and 0 <= m['tracking_forward_units'] < 4.8


def test_ideal_mode_tracks_commands_better_than_dynamic():
  errors = {}
  for mode in physics_params.MODES:
    settings = experiment.Settings(wall_length=1, max_steps=400,
                                   physics_params=physics_params.PhysicsParams(mode=mode))
    _, m = metrics.measure(experiment.Run('A', 1, settings))
    errors[mode] = m['tracking_turn_deg']
  assert errors['ideal'] < errors['dynamic']


def test_a_crashing_run_is_recorded_and_the_study_goes_on(tmp_path, monkeypatch):
  s = _tiny(tmp_path, count=1)
  real = metrics.measure

  def crash_case_b(run):
    if run.case == 'B':
      raise FloatingPointError('physics diverged (test)')
    return real(run)
  monkeypatch.setattr(metrics, 'measure', crash_case_b)
  _, rows = study.run(s, workers=1)
  assert len(rows) == 4
  failed = [r for r in rows if r['error']]
  assert len(failed) == 2 and all(r['case'] == 'B' for r in failed)
  assert 'FloatingPointError: physics diverged (test)' in failed[0]['error']
  assert all(r['steps'] is not None for r in rows if r['case'] == 'A')
  # Started again, crashed runs stay recorded unless retried.
  monkeypatch.setattr(metrics, 'measure', real)
  _, rows = study.run(s, workers=1)
  assert sum(bool(r['error']) for r in rows) == 2
  _, rows = study.run(s, workers=1, retry_failed=True)
  assert len(rows) == 4 and not any(r['error'] for r in rows)


# ---- determinism, resume ------------------------------------------------------------

@pytest.fixture(scope='module')
def reference_run(tmp_path_factory):
  """The tiny study (2 seeds) and its rows, run in this process."""
  s = _tiny(tmp_path_factory.mktemp('ref'), count=2)
  _, rows = study.run(s, workers=1)
  return s, rows


@pytest.fixture
def reference(reference_run):
  """The comparable rows of the tiny study."""
  return study.comparable(reference_run[1])


@pytest.fixture
def finished_tiny(tmp_path, reference_run):
  """The tiny study (1 seed) in `tmp_path`, its table holding the reference run's rows of
  its runs (seed 0's: the rows a run of it writes, without running them again)."""
  s = _tiny(tmp_path, count=1)
  ids = {j.run_id for j in s.jobs}
  table = study.Table(s.output)
  for row in reference_run[1]:
    if row['run_id'] in ids:
      table.append(row)
  assert table.done_ids == ids
  return s


@SHARED_CLUSTER
def test_rows_are_identical_with_two_local_workers(tmp_path, reference):
  _, rows = study.run(_tiny(tmp_path, count=2), workers=2)
  assert study.comparable(rows) == reference
  table = study.Table(str(tmp_path / 'out'))     # read back from the CSV, typed
  assert study.comparable(table.rows) == reference


@SHARED_CLUSTER
def test_a_row_cut_short_and_duplicates_are_repaired(tmp_path, finished_tiny):
  s = finished_tiny
  _, first = study.run(s, workers=1)
  path = tmp_path / 'out' / study.RESULTS_CSV
  lines = path.read_text().splitlines(keepends=True)
  path.write_text(''.join(lines[:3] + lines[2:3]) + lines[3][:20])   # dup + cut
  assert len(study.Table(str(tmp_path / 'out')).rows) == 2
  _, rows = study.run(s, workers=1)
  assert study.comparable(rows) == study.comparable(first)


def test_killed_study_resumes_with_one_row_per_run(tmp_path):
  path = _write(tmp_path, TINY.format(count=3))
  csv_path = tmp_path / 'out' / study.RESULTS_CSV
  cmd = [sys.executable, '-m', 'tasks.fidelity', path, '--workers', '1', '--quiet',
         '--no-report']
  proc = subprocess.Popen(cmd, cwd=ROOT, start_new_session=True,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
  deadline = time.time() + 60
  while time.time() < deadline:
    if csv_path.exists() and len(csv_path.read_text().splitlines()) >= 3:   # 2 rows
      break
    assert proc.poll() is None, proc.stderr.read().decode()
    time.sleep(0.02)
  os.killpg(proc.pid, signal.SIGKILL)
  proc.wait()
  n_killed = len(study.Table(str(tmp_path / 'out')).rows)
  assert 2 <= n_killed < 12
  done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=120)
  assert done.returncode == 0, done.stderr
  rows = study.Table(str(tmp_path / 'out')).rows
  ids = [r['run_id'] for r in rows]
  assert len(ids) == len(set(ids)) == 12
  assert {j.run_id for j in study.load(path).jobs} == set(ids)


# ---- Dask ---------------------------------------------------------------------------

@SHARED_CLUSTER
def test_dask_cluster_gives_the_same_table(tmp_path, reference, dask_cluster):
  _, rows = study.run(_tiny(tmp_path, count=2), scheduler=dask_cluster)
  assert study.comparable(rows) == reference


# ---- report -------------------------------------------------------------------------

@SHARED_CLUSTER
def test_report_plots_and_parquet(reference_run):
  s, rows = reference_run
  text = fidelity.finish(s, rows)
  assert '# Study: tiny' in text and 'B/A = ' in text
  out = s.output
  assert open(os.path.join(out, 'report.md')).read() == text
  assert os.path.getsize(os.path.join(out, 'floor_damping-steps.png')) > 1000
  assert os.path.exists(os.path.join(out, 'floor_damping-wall_damage.png'))
  pq = pytest.importorskip('pyarrow.parquet')
  table = pq.read_table(os.path.join(out, 'results.parquet')).to_pylist()
  assert study.comparable(table) == study.comparable(rows)


@SHARED_CLUSTER
def test_prune_drops_runs_no_longer_in_the_study(tmp_path, finished_tiny):
  s = finished_tiny
  table, _ = study.run(s, workers=1)
  # A run of another grid: another seed, under its own run_id (a row whose run_id does
  # not hash its case, seed and parameters is a corrupted one and is left out on reading).
  other = study.Job(table.rows[0]['case'], 99,
                    tuple((k, table.rows[0][k]) for k in study.PARAMETERS))
  table.append(dict(table.rows[0], seed=99, run_id=other.run_id))
  table, rows = study.run(s, workers=1)
  assert len(rows) == 4 and len(table.rows) == 5
  table, rows = study.run(s, workers=1, prune=True)
  assert len(rows) == 4 and len(study.Table(s.output).rows) == 4


@SHARED_CLUSTER
def test_rows_of_other_code_are_seen_and_rerun(tmp_path, finished_tiny):
  s = finished_tiny
  table, _ = study.run(s, workers=1)
  assert {r['code_version'] for r in table.rows} == {study.code_version()}
  results_csv.set_cell(table.path, 0, 'code_version', 'old')
  _, rows = study.run(s, workers=1)
  assert sum(r['code_version'] == 'old' for r in rows) == 1    # kept unless asked
  _, rows = study.run(s, workers=1, rerun_stale=True)
  assert len(rows) == 4 and {r['code_version'] for r in rows} == {study.code_version()}
