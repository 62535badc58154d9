"""python -m tasks.wall: flag errors, short runs per case, the JSON schema, the video."""

import vimaxson_mj  # noqa: F401

import json
import os

import imageio
import numpy as np
import pytest

from tasks import wall
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.infra import provenance
from vimaxson_mj.reporting import video as video_lib
from vimaxson_mj.reporting import wall_report

#: The tests of the loopback Dask cluster and the study's reference run share one worker
#: under pytest-xdist, so each fixture is built once.
SHARED_CLUSTER = pytest.mark.xdist_group('dask-cluster-and-study-reference')


def _error(capsys, argv):
  with pytest.raises(SystemExit) as e:
    wall.parse_args(argv)
  assert e.value.code == 2
  return capsys.readouterr().err


@pytest.mark.parametrize('argv,message', [
    (['--case', 'D'], "invalid choice: 'D'"),
    (['--runs', '-2'], '--runs must be >= 1, got -2'),
    (['--runs', 'many'], "--runs must be an integer, got 'many'"),
    (['--set', 'max_steps=0'], 'max_steps must be from 1 to 5000000, got 0'),
    (['--seed', '-1'], '--seed must be >= 0'),
    (['--render', 'out.avi'], '--render must end in .mp4'),
    (['--render', '/no/such/dir/out.mp4'], 'folder /no/such/dir does not exist'),
    (['--json', '/no/such/dir/r.json'], 'does not exist'),
    (['--set', 'scenario=chaos'], "unknown scenario 'chaos'"),
    (['--set', 'distance_sense=sonar'], "unknown distance_sense 'sonar'"),
    (['--set', 'closest=nearest'], "unknown closest 'nearest'"),
    (['--set', 'untaught_conjunction=ignore'], "ignore"),
])
def test_bad_flags_fail_before_simulating(capsys, argv, message):
  assert message in _error(capsys, argv)


def test_out_that_is_a_file_fails(capsys, tmp_path):
  f = tmp_path / 'file'
  f.write_text('x')
  assert 'is not a directory' in _error(capsys, ['--out', str(f)])


def test_defaults_are_case_b_seed_0():
  args = wall.parse_args([])
  assert args.cases == ['B'] and args.seeds == [0]
  assert wall.parse_args(['--case', 'all', '--runs', '3', '--seed', '5']).seeds == [5, 6, 7]
  # The learning of the table: bilateral, scaled turns; the previous release's on request.
  assert args.settings.bilateral and args.settings.turn_saturation == 'scale'
  previous = wall.parse_args(['--preset', 'earlier-learning']).settings
  assert not previous.bilateral and previous.turn_saturation == 'clip'
  # Vision as the paper's world has it; occlusion and apparent size on request.
  assert not args.settings.occlusion and args.settings.distance_sense == 'linear'
  vision = wall.parse_args(['--set', 'occlusion=true', '--set',
                            'distance_sense=apparent-size']).settings
  assert vision.occlusion and vision.distance_sense == 'apparent-size'
  layout = experiment.scene_layout(vision, 2)
  assert layout.occlusion and layout.distance_sense == 'apparent-size'
  # The eyes read the closest of a colour in the whole field; noise on all three
  # outputs, centred. The releases before (each half, turn-only, uncentred) on request.
  assert args.settings.closest == 'whole-field'
  assert experiment.scene_layout(args.settings, 2).closest == 'whole-field'
  assert args.settings.exploration == 'all' and args.settings.noise_centred
  before = wall.parse_args(['--preset', 'earlier-vision']).settings
  earlier_vision = dict(closest='each-half', exploration='turns', noise_centred=False)
  assert {k: getattr(before, k) for k in earlier_vision} == earlier_vision
  assert experiment.scene_layout(before, 2).closest == 'each-half'
  # An untaught conjunction does nothing; acting as its Holding_Y state on request.
  assert args.settings.untaught_conjunction == 'nothing'
  holding = wall.parse_args(['--set', 'conjunctive=all', '--set',
                             'untaught_conjunction=holding'])
  assert holding.settings.untaught_conjunction == 'holding'
  assert experiment.agent_params(holding.settings, 0.0).untaught_conjunction == 'holding'


@pytest.mark.parametrize('case', ['A', 'B', 'C'])
def test_short_run_per_case_and_json_schema(tmp_path, case, capsys):
  path = tmp_path / 'r.json'
  wall.main(['--case', case, '--wall-length', '2', '--max-steps', '2500', '--quiet',
             '--json', str(path), '--workers', '1'])
  doc = json.loads(path.read_text())
  assert set(doc) >= {'cases', 'seeds', 'settings'}
  assert doc['seeds'] == [0]
  entry = doc['cases'][case]
  assert len(entry['steps']) == 1
  steps = entry['steps'][0]
  assert steps is None or 0 < steps <= 2500
  assert doc['settings']['wall_length'] == 2 and doc['settings']['max_steps'] == 2500
  assert doc['platform'] == provenance.platform()     # the versions and CPU it was made with
  out = capsys.readouterr().out
  assert f'| {case} |' in out
  if steps is None:
    assert 'within --max-steps 2500' in out


def test_cut_short_run_still_writes_video_and_results(tmp_path, capsys):
  video, result = tmp_path / 'v.mp4', tmp_path / 'r.json'
  wall.main(['--render', str(video), '--max-steps', '60', '--frame-every', '10',
             '--json', str(result), '--quiet'])
  frames = list(imageio.v3.imiter(str(video)))
  assert len(frames) == 7                       # steps 0, 10, ..., 60
  size = video_lib.VIDEO_SIZE
  assert frames[0].shape == (size, size + video_lib.PANEL_WIDTH, 3)
  assert all(f.std() > 10 for f in frames)
  doc = json.loads(result.read_text())
  assert doc['cases']['B']['steps'] == [None]
  assert 'the wall was not complete' in capsys.readouterr().out


def test_runs_in_workers_match_runs_in_process(tmp_path):
  a, b = tmp_path / 'a.json', tmp_path / 'b.json'
  argv = ['--case', 'A', '--runs', '2', '--wall-length', '1', '--max-steps', '1500',
          '--quiet']
  wall.main(argv + ['--workers', '1', '--json', str(a)])
  wall.main(argv + ['--workers', '2', '--json', str(b)])
  assert json.loads(a.read_text())['cases'] == json.loads(b.read_text())['cases']


def test_out_draws_from_the_runs_without_simulating_again(tmp_path, monkeypatch):
  made = []

  class CountedRun(experiment.Run):
    def __init__(self, *args, **kwargs):
      made.append(args[:2])
      super().__init__(*args, **kwargs)
  monkeypatch.setattr(experiment, 'Run', CountedRun)
  out = tmp_path / 'out'
  wall.main(['--case', 'C', '--max-steps', '1500', '--quiet', '--workers', '1',
             '--out', str(out)])
  assert made == [('C', 0)]
  assert (out / 'figure7.png').exists() and (out / 'figure10.png').exists()
  assert 'after 1 observed pass(es)' in (out / 'figure7.txt').read_text()


def test_json_is_strict_for_a_single_run(tmp_path):
  path = tmp_path / 'r.json'
  wall.main(['--case', 'A', '--wall-length', '1', '--quiet', '--json', str(path)])
  doc = json.loads(path.read_text(), parse_constant=lambda c: pytest.fail(f'JSON has {c}'))
  assert doc['cases']['A']['ci95'] == [None, None]


def test_figure8_summary_counts_the_paper_claims():
  ramp = np.linspace(0.05, 1.0, 1800)
  trace = np.full((1800, 12), 0.05)
  trace[:, 0] = trace[:, 10] = np.minimum(1.0, 4 * ramp)        # BAL->TL, BAR->TR fast
  trace[:, 1] = trace[:, 11] = ramp                               # BDL->TL, BDR->TR slow
  flat_mf = trace.copy()
  rising_mf = trace.copy()
  rising_mf[:, 5] = ramp                                          # BDL->MF rises
  lines = wall_report.figure8_summary([flat_mf, rising_mf, trace[:100]])
  assert lines[0].startswith('Figures 8-9 over 3 seeds (2 reach learning step 250, 2 reach')
  assert 'two largest of the 12 in 2 of 2' in lines[1]
  assert 'both above 0.9 in 2 of 2' in lines[2]
  assert 'a weight above 0.5 at the end in 1 of 3 seeds' in lines[3]


@SHARED_CLUSTER
def test_a_dask_cluster_gives_the_same_results(tmp_path, dask_cluster):
  argv = ['--case', 'A', '--runs', '2', '--wall-length', '1', '--max-steps', '600',
          '--quiet']
  here, there = tmp_path / 'here.json', tmp_path / 'there.json'
  wall.main(argv + ['--workers', '1', '--json', str(here)])
  wall.main(argv + ['--scheduler', dask_cluster, '--json', str(there)])
  runs = [json.loads(p.read_text())['cases']['A']['runs_detail'] for p in (here, there)]
  assert runs[0] == runs[1]


def test_a_bad_scheduler_address_is_refused_before_running(capsys):
  with pytest.raises(SystemExit) as e:
    wall.parse_args(['--scheduler', 'localhost:8786'])
  assert e.value.code == 2
  assert 'like tcp://HOST:PORT' in capsys.readouterr().err


def test_the_table_says_when_the_repeat_oracle_was_on(tmp_path, capsys):
  argv = ['--case', 'B', '--runs', '1', '--wall-length', '1', '--max-steps', '600',
          '--quiet', '--workers', '1']
  assert not experiment.Settings().repeat_demonstration      # off by default
  wall.main(argv)
  assert 'repeat oracle' not in capsys.readouterr().out
  wall.main(argv + ['--set', 'repeat_demonstration=true', '--json', str(tmp_path / 'r.json')])
  assert "The experimenter's repeat oracle was on" in capsys.readouterr().out
  assert json.loads((tmp_path / 'r.json').read_text())['settings']['repeat_demonstration']


def test_the_green_weights_diagnostic_refuses_bad_flags_before_running(capsys):
  from tasks import green_weights
  with pytest.raises(SystemExit) as e:
    green_weights.main(['--runs', '0'])
  assert e.value.code == 2 and '--runs >= 1' in capsys.readouterr().err


def test_the_drop_geometry_diagnostic_refuses_bad_flags_before_running(capsys):
  from tasks import drop_geometry
  for argv, message in ((['--case', 'D'], '--case must be one of'),
                        (['--runs', '0'], '--runs >= 1')):
    with pytest.raises(SystemExit):
      drop_geometry.main(argv)
    assert message in capsys.readouterr().err


def test_drop_geometry_measures_the_teachers_wall_drops():
  from tasks import drop_geometry
  drops, alternations, straightness = drop_geometry.measure(
      'A', [0], experiment.Settings(wall_length=4))
  assert len(drops) == 4 and all(d[0] == experiment.TEACHER for d in drops)
  for _, contact, heading, capped in drops:
    assert -180 <= contact <= 180 and -180 <= heading <= 180 and 0 <= capped <= 1
  # The first drop extends the green end along the line; later ones zigzag off it.
  assert abs(drops[0][1]) < 45 and 0 <= alternations[0] <= 1 and straightness[0] > 0
  assert drop_geometry.alternation([10, -20, 30, -5]) == 1.0
  assert drop_geometry.alternation([10, 20, 30]) == 0.0
