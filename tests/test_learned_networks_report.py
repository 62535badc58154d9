"""The page generator of docs/learned-networks.md: tables from records, prose untouched."""

import json
import os
import shutil

from vimaxson_mj.reporting import learned_networks as report

HERE = os.path.dirname(os.path.abspath(__file__))
RECORDS = os.path.join(HERE, '..', 'results', 'learned-networks')


def test_blocks_are_filled_from_the_record_and_prose_kept(tmp_path):
  """The phases record fills its blocks (numbers from the record), a block with no record
  stays as it was, the prose stays, and writing twice gives the same page."""
  folder = tmp_path / 'records'
  folder.mkdir()
  shutil.copy(os.path.join(RECORDS, 'phases.json'), folder / 'phases.json')
  page = tmp_path / 'docs' / 'page.md'
  page.parent.mkdir()
  page.write_text('Prose before.\n<!-- generated: learned-networks phases-summary -->\nold\n'
                  '<!-- end generated -->\nmiddle\n<!-- generated: learned-networks wall -->\n'
                  'kept\n<!-- end generated -->\nProse after.\n')
  report.write(str(folder), str(page))
  text = page.read_text()
  assert text.startswith('Prose before.\n') and text.endswith('Prose after.\n')
  assert 'old' not in text and '<!-- generated: learned-networks wall -->\nkept\n' in text
  doc = json.loads((folder / 'phases.json').read_text())
  n = len(doc['runs'])
  for length in doc['settings']['lengths']:
    k = sum(r['lengths'][str(length)]['wall_rows_right'] for r in doc['runs'])
    assert f'| {length} | {k}/{n} [' in text
  assert doc['command'] in text
  assert (page.parent / 'learned-networks' / 'phase-length.png').stat().st_size > 10000
  report.write(str(folder), str(page))
  assert page.read_text() == text


def test_wilson_interval():
  """k of n with its Wilson 95% interval (scipy), the known value for 9 of 10."""
  assert report.wilson(9, 10) == '9/10 [0.60, 0.98]'
  assert report.wilson(0, 0) == '-'
