"""Presets and --set: one model, its variants by name, bad input refused before any run."""

import vimaxson_mj  # noqa: F401

import dataclasses
import glob
import inspect
import json
import os
import re
import tomllib

import pytest

from tasks import fidelity
from tasks import imitate
from tasks import survival as survival_cli
from tasks import wall
from vimaxson_mj import brain
from vimaxson_mj import study
from vimaxson_mj.experiments.survival import interrupted
from vimaxson_mj.experiments import presets
from vimaxson_mj.experiments import sequence_file
from vimaxson_mj.experiments.survival import building as survival
from vimaxson_mj.experiments.survival import vicarious
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import drives
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.world.senses import synthesis

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PACKAGE = os.path.join(ROOT, 'vimaxson_mj')
SMALL = ['--set', 'arena=small', '--set', 'n_red=8', '--wall-length', '1']
#: Every experiment's settings before a preset (what --preset and --set apply to).
BASES = {'wall': experiment.Settings(), 'interrupted': interrupted.Settings(),
         'vicarious': vicarious.Settings(),
         'build': survival.build_settings(drives.DriveParams())}


def test_wall_help_fits_one_screen():
  text = wall.build_parser().format_help()
  options = re.findall(r'^  (-[-\w]+)', text, re.M)      # one per option, -h included
  assert len(options) <= 16, options
  assert {'--preset', '--set'} <= set(options)


# ---- bad input: one line naming the field and what is allowed, exit 2, nothing written

BAD_SETS = [
    (['--preset', 'hopper-v5'], "invalid choice: 'hopper-v5'"),
    (['--set', 'eyes=2'], "unknown field 'eyes': valid are ["),
    (['--set', 'bilateral=maybe'], "bilateral must be true or false, got 'maybe'"),
    (['--set', 'max_steps=many'], "max_steps must be an integer, got 'many'"),
    (['--set', 'learner_noise=inf'], 'learner_noise must be finite'),
    (['--set', 'max_steps=0'], 'max_steps must be from 1 to 5000000, got 0'),
    (['--set', 'closest=nearest'], "unknown closest 'nearest': valid values are ["),
    (['--set', 'floor_friction=-1'], 'floor_friction must be >= 0, got -1.0'),
    (['--set', 'closest'], "--set takes FIELD=VALUE, got 'closest'"),
]


def _refused(capsys, main, argv, written):
  """Runs `main(argv)`; asserts exit 2, one error line, nothing at `written`; the line."""
  with pytest.raises(SystemExit) as e:
    main(argv)
  assert e.value.code == 2
  errors = [l for l in capsys.readouterr().err.splitlines() if 'error' in l]
  assert len(errors) == 1, errors
  assert not os.path.exists(written)
  return errors[0]


@pytest.mark.parametrize('argv,message', BAD_SETS)
def test_bad_preset_or_field_on_the_wall_command_line(capsys, tmp_path, argv, message):
  out = tmp_path / 'r.json'
  assert message in _refused(capsys, wall.main, argv + ['--json', str(out)], out)


@pytest.mark.parametrize('argv,message', BAD_SETS[:4])
def test_bad_preset_or_field_on_the_survival_command_line(capsys, tmp_path, argv, message):
  out = tmp_path / 'r.json'
  line = _refused(capsys, survival_cli.main,
                  ['--experiment', 'interrupted', '--json', str(out)] + argv, out)
  assert message in line


@pytest.mark.parametrize('argv,message', BAD_SETS[:4])
def test_bad_preset_or_field_on_the_imitate_command_line(capsys, tmp_path, argv, message):
  out = tmp_path / 'r.json'
  line = _refused(capsys, imitate.main, [os.path.join(ROOT, 'tasks/sequences/fetch.toml'),
                                         '--json', str(out)] + argv, out)
  assert message in line


STUDY = """
name = "probe"
cases = ["A"]
seeds = 1
{top}
[settings]
arena = "small"
n_red = 8
wall_length = 1
{settings}
[grid]
max_steps = [2000]
"""


@pytest.mark.parametrize('top,settings,message', [
    ('preset = "hopper-v5"', '', "unknown preset 'hopper-v5': valid are ["),
    ('', 'eyes = 2', "unknown parameter 'eyes' in [settings]: valid are ["),
    ('', 'bilateral = "maybe"', 'parameter bilateral must be true or false'),
    ('', 'floor_friction = -1.0', 'floor_friction must be >= 0'),
    ('', 'closest = "nearest"', "unknown closest 'nearest'"),
])
def test_bad_preset_or_field_in_a_study_is_refused_before_any_run(capsys, tmp_path, top,
                                                                  settings, message):
  path = tmp_path / 'probe.toml'
  path.write_text(STUDY.format(top=top, settings=settings))
  line = _refused(capsys, fidelity.main, [str(path), '--quiet'], tmp_path / 'probe')
  assert message in line and str(path) in line


def test_bad_preset_in_a_sequence_file_is_named(tmp_path):
  text = open(os.path.join(ROOT, 'tasks/sequences/fetch.toml')).read()
  path = tmp_path / 'seq.toml'
  path.write_text(text.replace('preset = "earlier-vision"', 'preset = "hopper-v5"'))
  with pytest.raises(ValueError, match="settings.preset: unknown preset 'hopper-v5'"):
    sequence_file.load(str(path))


# ---- the registry --------------------------------------------------------------------

def _named_presets():
  """(file, preset) of every preset a committed study or sequence file names."""
  named = []
  for path in sorted(glob.glob(os.path.join(ROOT, 'tasks/studies/*.toml'))):
    with open(path, 'rb') as f:
      named.append((path, tomllib.load(f).get('preset', presets.DEFAULT)))
  for path in sorted(glob.glob(os.path.join(ROOT, 'tasks/sequences/*.toml'))):
    with open(path, 'rb') as f:
      named.append((path, tomllib.load(f).get('settings', {}).get('preset',
                                                                  presets.DEFAULT)))
  return named


def test_every_preset_the_studies_and_sequence_files_name_exists_and_loads():
  named = _named_presets()
  assert {p for _, p in named} >= {presets.DEFAULT, 'earlier-vision'}
  for path, name in named:
    assert name in presets.PRESETS, path
    loaded = (study.load(path) if '/studies/' in path else sequence_file.load(path))
    assert loaded.preset == name


@pytest.mark.parametrize('name', list(presets.PRESETS))
@pytest.mark.parametrize('base', list(BASES))
def test_every_preset_builds_valid_settings_for_every_experiment(name, base):
  settings = presets.build(BASES[base], name)
  values = presets.values(settings)
  for field, value in presets.PRESETS[name].changes:
    assert values[field] == value
  assert type(settings)(**{f.name: getattr(settings, f.name)
                           for f in dataclasses.fields(settings)}) == settings


def test_the_model_is_the_default_at_every_layer():
  params, layout, settings = brain.agent.Params(), layout_lib.forage_layout(), \
      experiment.Settings()
  for name in ('exploration', 'noise_centred', 'turn_saturation', 'bilateral',
               'value_gated', 'wall_reflex', 'untaught_conjunction'):
    assert getattr(settings, name) == getattr(params, name), name
  assert settings.learner_noise == params.noise
  for name in ('closest', 'felt_walls', 'occlusion', 'distance_sense'):
    assert getattr(settings, name) == getattr(layout, name), name
  assert (settings.closest, settings.exploration, settings.noise_centred,
          settings.bilateral, settings.turn_saturation) == (
              'whole-field', 'all', True, True, 'scale')
  per_half = inspect.signature(synthesis.vision).parameters['per_half'].default
  assert per_half is (layout.closest == 'each-half')
  # The survival experiments: the model, but for their own scene and measured learning.
  assert presets.values(BASES['build'])['closest'] == 'whole-field'
  assert presets.values(BASES['interrupted'])['bilateral'] is True


def test_each_settings_default_is_written_once():
  """A grep over the package: no field of the settings tree has its default value written
  as a literal in two dataclasses (one takes it from the other)."""
  names = set()
  for base in BASES.values():
    names |= set(presets.fields(base))
  literal = {}
  for path in glob.glob(os.path.join(PACKAGE, '**', '*.py'), recursive=True):
    for line in open(path):
      m = re.match(r'\s+(\w+): [\w.\[\], ]+ = (.+?)\s*(#.*)?$', line)
      if m and m.group(1) in names and not re.search(r'[A-Za-z_]\.\w+$', m.group(2)):
        literal.setdefault(m.group(1), []).append((os.path.relpath(path, ROOT),
                                                   m.group(2)))
  twice = {k: v for k, v in literal.items() if len(v) > 1}
  # Names that mean different things in different classes (not one setting):
  # PhysicsParams.disc_radius None keeps the layout's; brain.nodes' conjunctive is one
  # agent's bool, Settings.conjunctive says which agents.
  for homonym in ('disc_radius', 'conjunctive'):
    twice.pop(homonym, None)
  assert not twice, twice


def test_the_wall_sequence_has_one_home():
  loaded = sequence_file.load(os.path.join(ROOT, 'tasks/sequences/wall.toml'))
  assert loaded.sequence == brain.WALL_SEQUENCE
  assert experiment.WallConstruction.sequence is brain.WALL_SEQUENCE


def test_the_presets_page_is_the_registry():
  with open(os.path.join(ROOT, 'docs', 'presets.md')) as f:
    assert f.read() == presets.describe()


# ---- records name their preset and every field ---------------------------------------

def test_the_wall_record_names_its_preset_and_every_field(tmp_path):
  out = tmp_path / 'r.json'
  wall.main(['--case', 'A', '--preset', 'earlier-learning', '--quiet', '--workers', '1',
             '--json', str(out)] + SMALL)
  doc = json.loads(out.read_text())
  assert doc['preset'] == 'earlier-learning'
  flat = dict(doc['settings'], **doc['settings']['physics_params'])
  settings = presets.build(experiment.Settings(), 'earlier-learning',
                           {'arena': 'small', 'n_red': 8, 'wall_length': 1})
  for name, value in presets.values(settings).items():
    assert flat[name] == value, name


def test_the_survival_record_names_its_preset_and_every_field(tmp_path):
  out = tmp_path / 'r.json'
  survival_cli.main(['--experiment', 'vicarious', '--runs', '1', '--watch-steps', '5',
                     '--trial-steps', '5', '--preset', 'earlier', '--quiet', '--workers',
                     '1', '--json', str(out)])
  doc = json.loads(out.read_text())
  assert doc['preset'] == 'earlier'
  want = presets.values(presets.build(BASES['vicarious'], 'earlier',
                                      {'watch_steps': 5, 'trial_steps': 5}))
  assert doc['fields'] == want


def test_the_imitate_record_names_its_preset_and_every_field(tmp_path):
  out = tmp_path / 'r.json'
  imitate.main([os.path.join(ROOT, 'tasks/sequences/fetch.toml'), '--case', 'A',
                '--max-steps', '20', '--quiet', '--workers', '1', '--json', str(out)])
  doc = json.loads(out.read_text())
  assert doc['preset'] == 'earlier-vision'
  flat = dict(doc['settings'], **doc['settings']['physics_params'])
  assert set(flat) >= set(presets.fields(experiment.Settings()))
  assert (flat['closest'], flat['max_steps']) == ('each-half', 20)


def test_a_study_row_names_its_preset_and_keeps_its_run_id(tmp_path):
  doc = tomllib.loads(STUDY.format(top='preset = "earlier-learning"', settings=''))
  job, = study.parse(doc, str(tmp_path)).jobs
  assert job.preset == 'earlier-learning' and job.settings().turn_saturation == 'clip'
  # The run's identity is a hash of the values, not of the preset that chose them.
  same = tomllib.loads(STUDY.format(top='', settings='bilateral = false\n'
                                    'turn_saturation = "clip"'))
  assert study.parse(same, str(tmp_path)).jobs[0].run_id == job.run_id
  row = study.run_job(job)
  assert row['preset'] == 'earlier-learning' and row['error'] is None
  assert set(row) == set(study.COLUMNS)


def test_the_retired_flags_still_read_as_their_fields(capsys):
  """The README's commands of earlier releases keep working: each retired flag is its
  field's --set, with a note saying so."""
  args = wall.parse_args(['--scenario', 'stray-green', '--no-bilateral', '--turn-saturation',
                          'clip', '--value-gated', '--closest=each-half'])
  s = args.settings
  assert (s.scenario, s.bilateral, s.turn_saturation, s.value_gated, s.closest) == (
      'stray-green', False, 'clip', True, 'each-half')
  assert 'is --set bilateral=false now' in capsys.readouterr().err
  build = survival_cli.parse_args(['--experiment', 'build', '--arena', 'small', '--n-red',
                                   '10']).settings
  assert (build.arena, build.n_red) == ('small', 10)
  for argv, message in ((['--bogus'], 'unrecognized arguments: --bogus'),
                        (['--scenario'], '--scenario needs a value')):
    with pytest.raises(SystemExit) as e:
      wall.parse_args(argv)
    assert e.value.code == 2 and message in capsys.readouterr().err


def test_every_study_run_keeps_its_run_id():
  """A study's run_id is a hash of the same values as before presets (these two are
  the ids of today's files, so results.csv rows of the same values are found again)."""
  ids = [study.load(os.path.join(ROOT, 'tasks/studies', f)).jobs[0].run_id
         for f in ('closest.toml', 'friction.toml')]
  assert ids == ['98bde1fca74e27d3', 'a8a8a96fb20703d2']
  # A length given, the red discs not: derived from the length, as before.
  assert study.load(os.path.join(ROOT, 'tasks/studies/friction.toml')).jobs[0].settings(
      ).n_red == experiment.derived_n_red(5)
