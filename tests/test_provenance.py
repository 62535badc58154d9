"""Records say what made them: every record-writing command heads its JSON with its
command line, the code's git commit, the date and the platform; the files made beside a
record are listed in it; a study folder's provenance.json names each start of the study."""

import datetime
import json
import pathlib
import shlex
import subprocess

from tasks import fidelity
from tasks import imitate
from tasks import report
from tasks import stray_trace
from tasks import survival
from tasks import wall
from vimaxson_mj.infra import provenance

ROOT = pathlib.Path(__file__).resolve().parents[1]
SMALL = ['--set', 'arena=small', '--set', 'n_red=8']


def _git_head():
  if not (ROOT / '.git').exists():
    return None
  return subprocess.run(['git', 'rev-parse', 'HEAD'], cwd=ROOT, capture_output=True,
                        text=True, check=True).stdout.strip()


def _check_stamp(doc, prog, argv):
  """`doc` names the command line, this checkout's commit, a date of today and the platform."""
  assert shlex.split(doc['command']) == shlex.split(prog) + argv
  head = _git_head()
  if head is None:
    assert doc['commit'] is None
  else:
    assert doc['commit'] in (head, head + '+changes')
  when = datetime.datetime.fromisoformat(doc['date'])
  assert abs(datetime.datetime.now(datetime.timezone.utc) - when) < datetime.timedelta(hours=1)
  assert doc['platform'] == provenance.platform()


def test_a_wall_record_names_its_command_and_lists_the_files_made_beside_it(tmp_path):
  folder = tmp_path / 'results' / 'run'
  folder.mkdir(parents=True)
  record = folder / 'r.json'
  argv = ['--case', 'B', '--runs', '1', '--wall-length', '1', *SMALL, '--set', 'max_steps=400',
          '--quiet', '--workers', '1', '--json', str(record), '--out', str(folder)]
  wall.main(argv)
  doc = json.loads(record.read_text())
  _check_stamp(doc, 'python -m tasks.wall', argv)
  assert {'figure10.png', 'table.md'} <= set(doc['outputs'])
  assert 'r.json' not in doc['outputs']
  for name in doc['outputs']:
    assert (folder / name).is_file(), name
  # The index takes a listed figure's provenance from the record that lists it.
  made_by = report.made_by(str(tmp_path))
  assert made_by['run/figure10.png']['command'] == doc['command']
  assert made_by['run/r.json']['commit'] == doc['commit']


def test_imitate_and_survival_records_name_their_commands(tmp_path):
  path = tmp_path / 'i.json'
  argv = ['tasks/sequences/fetch.toml', '--case', 'B', '--runs', '1', *SMALL,
          '--set', 'max_steps=200', '--quiet', '--workers', '1', '--json', str(path)]
  imitate.main(argv)
  _check_stamp(json.loads(path.read_text()), 'python -m tasks.imitate', argv)
  path = tmp_path / 's.json'
  argv = ['--experiment', 'build', *SMALL, '--max-steps', '60', '--runs', '1',
          '--workers', '1', '--quiet', '--json', str(path)]
  survival.main(argv)
  _check_stamp(json.loads(path.read_text()), 'python -m tasks.survival', argv)


def test_a_stray_trace_record_names_its_command(tmp_path, capsys):
  path = tmp_path / 't.json'
  argv = ['--case', 'A', '--runs', '1', '--max-steps', '100', '--json', str(path)]
  stray_trace.main(argv)
  doc = json.loads(path.read_text())
  _check_stamp(doc, 'python -m tasks.stray_trace', argv)
  assert [r['case'] for r in doc['runs']] == ['A'] and doc['settings']['max_steps'] == 100


def test_a_resumed_study_names_each_start_and_the_rows_it_added(tmp_path, capsys):
  spec = tmp_path / 'tiny.toml'
  out = tmp_path / 'tiny'
  spec.write_text('seeds = 2\ncases = ["A"]\nworkers = 1\n[settings]\narena = "small"\n'
                  'n_red = 8\nwall_length = 1\nmax_steps = 200\n[grid]\n'
                  'floor_damping = [600.0]\n')
  first = [str(spec), '--quiet', '--no-report']
  fidelity.main(first)
  spec.write_text(spec.read_text().replace('seeds = 2', 'seeds = 3'))
  second = [str(spec), '--quiet']
  fidelity.main(second)
  doc = json.loads((out / fidelity.PROVENANCE).read_text())
  assert [m['rows_added'] for m in doc['made_by']] == [2, 1]
  _check_stamp(doc['made_by'][0], 'python -m tasks.fidelity', first)
  _check_stamp(doc['made_by'][1], 'python -m tasks.fidelity', second)
  assert {'results.csv', 'report.md'} <= set(doc['outputs'])
  assert fidelity.PROVENANCE not in doc['outputs']


def test_a_study_row_goes_stale_with_the_code_not_with_its_words(tmp_path):
  """code_version hashes a source's code: a docstring or a comment changes nothing, a
  changed value does."""
  from vimaxson_mj.study import runner
  source = 'def f(x):\n  """Doubles."""\n  return 2 * x  # twice\n'
  files = {'same.py': source,
           'words.py': source.replace('Doubles.', 'Twice x.').replace('# twice', '# 2x'),
           'code.py': source.replace('2 * x', '3 * x')}
  for name, text in files.items():
    (tmp_path / name).write_text(text)
  code = {name: runner.code_of(str(tmp_path / name)) for name in files}
  assert code['same.py'] == code['words.py']
  assert code['same.py'] != code['code.py']
