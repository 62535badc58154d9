"""python -m tasks.survival: bad input refused up front, short runs, JSON, the video."""

import vimaxson_mj  # noqa: F401

import json

import imageio
import numpy as np
import pytest

from tasks import survival as survival_cli
from vimaxson_mj import brain
from vimaxson_mj.world import drives
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.experiments.survival import interrupted as interrupted_experiment
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.experiments import protocol
from vimaxson_mj.reporting import video as video_lib
from vimaxson_mj import vocabulary
from vimaxson_mj.experiments.survival import vicarious as vicarious_experiment


@pytest.mark.parametrize('argv,message', [
    (['--experiment', 'build', '--hunger-rate', '-0.1'], '--hunger-rate must be a finite'),
    (['--experiment', 'vicarious', '--thirst-rate', 'nan'], '--thirst-rate must be a finite'),
    (['--experiment', 'forage'], "invalid choice: 'forage'"),
    (['--experiment', 'vicarious', '--watch-steps', '0'], '--watch-steps must be >= 1'),
    (['--experiment', 'build', '--render', 'v.avi'], '--render must end in .mp4'),
    (['--experiment', 'interrupted', '--learner-hunger', '1.5'],
     '--learner-hunger must be a finite'),
    (['--experiment', 'interrupted', '--learner-hunger', 'nan'],
     '--learner-hunger must be a finite'),
    (['--experiment', 'interrupted', '--set', 'n_red=400'], 'too many discs to scatter'),
    (['--experiment', 'interrupted', '--set', 'arena=moon'], "unknown arena 'moon'"),
    (['--experiment', 'build', '--set', 'felt_walls=glass'], "felt_walls"),
    (['--experiment', 'vicarious', '--set', 'exploration=sideways'], "sideways"),
    (['--experiment', 'build', '--set', 'closest=nearest'], "unknown closest 'nearest'"),
    # A field the experiment does not have is refused, naming it.
    (['--experiment', 'build', '--set', 'reinforcement=all-goals'],
     "unknown field 'reinforcement'"),
    (['--experiment', 'build', '--watch-steps', '5'],
     '--watch-steps is not an option of the build experiment'),
    (['--experiment', 'vicarious', '--set', 'reinforcement=max'], "unknown reinforcement 'max'"),
    (['--experiment', 'vicarious', '--preset', 'later'], "invalid choice: 'later'"),
])
def test_bad_flags_fail_before_simulating(capsys, argv, message):
  with pytest.raises(SystemExit) as e:
    survival_cli.parse_args(argv)
  assert e.value.code == 2 and message in capsys.readouterr().err


@pytest.mark.parametrize('make,message', [
    (lambda: drives.DriveParams(hunger_rate=-1e-4), 'hunger_rate'),
    (lambda: drives.DriveParams(thirst_rate=float('nan')), 'thirst_rate'),
    (lambda: layout_lib.DiscGroup('poison').check(()), "unknown object kind 'poison'"),
    (lambda: vicarious_experiment.Settings(n_sharp=-1), 'sharp group: count'),
    (lambda: vicarious_experiment.Run('hungry', 0), "unknown condition 'hungry'"),
    (lambda: vicarious_experiment.Settings(reinforcement='max'), "unknown reinforcement 'max'"),
    (lambda: brain.agent.Params(reinforcement='max'), "unknown reinforcement 'max'"),
    (lambda: interrupted_experiment.Run('hungry', 0), "unknown condition 'hungry'"),
    (lambda: interrupted_experiment.Settings(supply_region=(0.5, 0.5, 0.4, 0.6)),
     'region'),
    (lambda: interrupted_experiment.Settings(forager='yes'), 'forager must be True'),
    (lambda: drives.DriveParams(initial=((0.2, 0.2), (0.6, 0.2))), 'one such triple'),
    (lambda: protocol.Demonstration(None, True, None, learner_decides=True),
     'exclude each other'),
    (lambda: brain.make_teacher(brain.WALL_SEQUENCE, vocabulary.Vocabulary(),
                                np.random.default_rng(0),
                                needs=(('Greed', 'food'),)), "unknown drive 'Greed'"),
])
def test_bad_settings_are_refused_naming_them(make, message):
  with pytest.raises(ValueError, match=message):
    make()


def test_vicarious_short_run_writes_json_and_a_video_of_both_episodes(tmp_path, capsys):
  video, result = tmp_path / 'v.mp4', tmp_path / 'r.json'
  survival_cli.main(['--experiment', 'vicarious', '--runs', '1', '--watch-steps', '40',
                     '--trial-steps', '40', '--frame-every', '20', '--workers', '1',
                     '--quiet', '--json', str(result), '--render', str(video)])
  doc = json.loads(result.read_text())
  assert set(doc['groups']) == set(vicarious_experiment.CONDITIONS)
  for group in doc['groups'].values():
    assert group['runs'] == 1 and set(group['first_meal']) == {'mean', 'ci95', 'n'}
  assert 'steps to first meal' in capsys.readouterr().out
  frames = list(imageio.v3.imiter(str(video)))
  assert len(frames) >= 5                   # watch steps 0, 20, 40 and the trial's
  size = video_lib.VIDEO_SIZE
  assert frames[0].shape == (size, size + video_lib.PANEL_WIDTH, 3)


def test_impossible_rates_run_and_are_reported_as_starvations(tmp_path):
  result = tmp_path / 'r.json'
  doc = survival_cli.main(['--experiment', 'build', '--set', 'arena=small', '--set', 'n_red=8',
                           '--hunger-rate', '0.05', '--max-steps', '60', '--runs', '1',
                           '--workers', '1', '--quiet', '--json', str(result)])
  assert json.loads(result.read_text())['groups'] == doc['groups']
  starved = {case: g['starvations']['mean'] for case, g in doc['groups'].items()}
  assert starved == {'A': 1, 'B': 2, 'C': 2}    # every active agent's hunger reached 1
  assert all(g['steps']['n'] == 0 for g in doc['groups'].values())


def test_interrupted_short_run_writes_the_table_json_and_a_video(tmp_path, capsys):
  video, result = tmp_path / 'v.mp4', tmp_path / 'r.json'
  survival_cli.main(['--experiment', 'interrupted', '--runs', '1', '--max-steps', '300',
                     '--frame-every', '50', '--workers', '1', '--quiet',
                     '--json', str(result), '--render', str(video)])
  doc = json.loads(result.read_text())
  assert set(doc['groups']) == set(interrupted_experiment.CONDITIONS)
  for group in doc['groups'].values():
    assert group['runs'] == 1 and 0 <= group['figure7_count'] <= 1
    assert group['results'][0]['steps_run'] == 300
  out = capsys.readouterr().out
  assert 'saw the sequence out of order' in out and 'passes watched' in out
  assert len(list(imageio.v3.imiter(str(video)))) == 7      # steps 0, 50, ..., 300


def test_the_build_feels_immovable_discs_unless_told_otherwise():
  assert survival_cli.parse_args(['--experiment', 'build']).settings.felt_walls == 'immovable'
  args = survival_cli.parse_args(['--experiment', 'build', '--set', 'felt_walls=reach'])
  assert args.settings.felt_walls == 'reach'


def test_the_build_gates_the_learners_policy_only_when_asked():
  assert not survival_cli.parse_args(['--experiment', 'build']).settings.value_gated
  assert survival_cli.parse_args(['--experiment', 'build', '--set',
                                  'value_gated=true']).settings.value_gated


FIELDS = ('bilateral', 'turn_saturation', 'closest', 'exploration', 'noise_centred')
EARLIER_LEARNING = dict(bilateral=False, turn_saturation='clip')
EARLIER_VISION = dict(closest='each-half', exploration='turns', noise_centred=False)


def _learning(settings):
  """The learning, vision and exploration fields of `settings`."""
  return {k: getattr(settings, k) for k in FIELDS}


def test_the_survival_walls_take_the_wall_experiments_learning():
  wall = _learning(experiment.Settings())
  build = survival_cli.parse_args(['--experiment', 'build']).settings
  interrupted = survival_cli.parse_args(['--experiment', 'interrupted']).settings
  assert _learning(build) == wall and _learning(interrupted.wall_settings()) == wall


def test_the_vicarious_experiment_takes_the_models_vision_and_noise():
  wall = experiment.Settings()
  taken = survival_cli.parse_args(['--experiment', 'vicarious']).settings.wall
  assert (taken.closest, taken.exploration, taken.noise_centred) == (
      wall.closest, wall.exploration, wall.noise_centred)
  # ... with the learning it was measured with (its own default).
  assert {k: getattr(taken, k) for k in EARLIER_LEARNING} == EARLIER_LEARNING
  earlier = survival_cli.parse_args(['--experiment', 'vicarious', '--preset',
                                     'earlier-vision']).settings
  assert {k: getattr(earlier.wall, k) for k in EARLIER_VISION} == EARLIER_VISION
  assert earlier.layout().closest == 'each-half'


@pytest.mark.parametrize('name', ['build', 'interrupted', 'vicarious'])
def test_the_earlier_learning_on_request(name):
  """The settings the survival tables were first measured with, one preset away."""
  settings = survival_cli.parse_args(['--experiment', name, '--preset', 'earlier']).settings
  if name == 'interrupted':
    settings = settings.wall_settings()
  if name == 'vicarious':
    settings = settings.wall
  assert _learning(settings) == dict(EARLIER_LEARNING, **EARLIER_VISION)
