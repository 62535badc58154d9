"""tasks.report: the committed pages are what the records give, a hand edit is caught, and
results/INDEX.md lists every file in results/ with what its record says made it."""

import os
import pathlib
import re
import shutil
import subprocess

import pytest

from tasks import report

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _copy_pages(tmp_path):
  """README.md, docs/ and results/INDEX.md copied into tmp_path; the records linked."""
  shutil.copy(ROOT / 'README.md', tmp_path / 'README.md')
  shutil.copytree(ROOT / 'docs', tmp_path / 'docs')
  (tmp_path / 'tasks').mkdir()
  os.symlink(ROOT / 'tasks' / 'studies', tmp_path / 'tasks' / 'studies')   # study pages
  for path in (ROOT / 'results').rglob('*'):
    if path.is_file():
      copy = tmp_path / 'results' / path.relative_to(ROOT / 'results')
      copy.parent.mkdir(parents=True, exist_ok=True)
      if path.name == 'INDEX.md':
        shutil.copy(path, copy)          # generated: may be rewritten, so not a link
      else:
        os.symlink(path, copy)
  return tmp_path


def _snapshot(folder):
  return {p: p.read_bytes() for p in sorted(folder.rglob('*')) if p.is_file()}


def test_the_committed_pages_are_what_the_records_give(capsys):
  before = _snapshot(ROOT / 'results')
  assert report.main(['--check']) == 0, capsys.readouterr().err
  assert _snapshot(ROOT / 'results') == before         # reading a record changes nothing


def test_a_number_edited_by_hand_fails_the_check_naming_the_file(tmp_path, capsys):
  root = _copy_pages(tmp_path)
  readme = root / 'README.md'
  text = readme.read_text()
  headline = text.index('<!-- generated: wall-headline -->')
  m = re.compile(r'B/A: \*\*(\d\.\d\d)\*\*').search(text, headline)
  assert m is not None
  edited = f'{float(m.group(1)) + 0.01:.2f}'
  readme.write_text(text[:m.start(1)] + edited + text[m.end(1):])
  assert report.main(['--check', '--root', str(root)]) == 1
  err = capsys.readouterr().err
  assert 'README.md: differs from what the records give' in err
  assert 'docs/' not in err                 # only the edited file is named
  # Regenerating puts the records' number back, and the check passes again.
  assert report.main(['--root', str(root)]) == 0
  assert readme.read_text() == text
  assert report.main(['--check', '--root', str(root)]) == 0


def test_a_study_page_edited_by_hand_fails_the_check(tmp_path, capsys):
  root = _copy_pages(tmp_path)
  page = root / 'docs' / 'studies' / 'teacher.md'
  page.write_text(page.read_text().replace('| 5 |', '| 6 |', 1))
  assert report.main(['--check', '--root', str(root)]) == 1
  assert os.path.join('docs', 'studies', 'teacher.md') in capsys.readouterr().err


def test_an_unknown_block_is_refused_with_its_name(tmp_path, capsys):
  root = _copy_pages(tmp_path)
  (root / 'docs' / 'extra.md').write_text('<!-- generated: no-such-table -->\n<!-- end generated -->\n')
  with pytest.raises(SystemExit) as e:
    report.main(['--check', '--root', str(root)])
  assert e.value.code == 2
  assert "unknown generated block 'no-such-table'" in capsys.readouterr().err


def test_every_results_file_is_in_the_index():
  index = (ROOT / 'results' / 'INDEX.md').read_text()
  listed = set(re.findall(r'^\| `([^`]+)` \|', index, re.M))
  files = {str(p.relative_to(ROOT / 'results')) for p in (ROOT / 'results').rglob('*')
           if p.is_file()}
  assert files - listed == set(), 'results/ files missing from results/INDEX.md'
  assert listed - files == set(), 'results/INDEX.md lists files that are gone'
  for line in index.splitlines():
    if line.startswith('| `'):
      assert line.count('|') == 6, line     # file, command, code, platform, date


def test_every_committed_study_table_resumes_under_todays_columns():
  from vimaxson_mj.study import table
  folders = sorted(p.parent for p in (ROOT / 'results').rglob('results.csv'))
  assert folders
  for folder in folders:
    table.check_columns(str(folder))        # raises ValueError on other columns


def test_every_results_file_names_its_command_commit_platform_and_date():
  """Each row of results/INDEX.md is filled from a record: none says 'not recorded', and
  each commit is in the history of HEAD (in a full git checkout) with no uncommitted code
  in it."""
  index = (ROOT / 'results' / 'INDEX.md').read_text()
  rows = [line.split(' | ') for line in index.splitlines()
          if line.startswith('| `') and not line.startswith('| `INDEX.md`')]
  assert rows
  missing = [row[0] for row in rows if report.NOT_RECORDED in ' | '.join(row)]
  assert missing == [], f'{len(missing)} results/ files without a full record: {missing[:5]}'
  commits = {c for row in rows for c in re.findall(r'\b[0-9a-f]{40}\S*', row[2])}
  assert all(not c.endswith('+changes') for c in commits), commits
  shallow = subprocess.run(['git', 'rev-parse', '--is-shallow-repository'], cwd=ROOT,
                           capture_output=True, text=True).stdout.strip()
  if (ROOT / '.git').exists() and shallow == 'false':
    for c in commits:                # code this checkout's history holds
      known = subprocess.run(['git', 'merge-base', '--is-ancestor', c, 'HEAD'], cwd=ROOT)
      assert known.returncode == 0, f'{c}: not a commit in the history of HEAD'


def test_every_committed_study_resumes_under_todays_code():
  """The committed study rows were made by today's simulation code: started again, a
  study has nothing to run (no stale row, none missing)."""
  from vimaxson_mj import study
  for name in report.studies(str(ROOT)):
    spec, rows = report.study_record(str(ROOT), name)
    assert {r['run_id'] for r in rows} == {j.run_id for j in spec.jobs}, name
    stale = {r['code_version'] for r in rows} - {study.code_version()}
    assert stale == set(), f'{name}: rows of other simulation code {stale}'
