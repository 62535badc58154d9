"""tasks.report: the committed pages are what the records give, a hand edit is caught, and
results/INDEX.md lists every file in results/."""

import os
import pathlib
import re
import shutil

import pytest

from tasks import report

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _copy_pages(tmp_path):
  """README.md, docs/ and results/INDEX.md copied into tmp_path; the records linked."""
  shutil.copy(ROOT / 'README.md', tmp_path / 'README.md')
  shutil.copytree(ROOT / 'docs', tmp_path / 'docs')
  for path in (ROOT / 'results').rglob('*'):
    if path.is_file():
      copy = tmp_path / 'results' / path.relative_to(ROOT / 'results')
      copy.parent.mkdir(parents=True, exist_ok=True)
      if path.name == 'INDEX.md':
        shutil.copy(path, copy)          # generated: may be rewritten, so not a link
      else:
        os.symlink(path, copy)
  return tmp_path


def test_the_committed_pages_are_what_the_records_give(capsys):
  assert report.main(['--check']) == 0, capsys.readouterr().err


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
