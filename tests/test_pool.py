"""tasks.pool: the committed wall records pooled, and bad records refused by name."""

import json
import pathlib

import numpy as np
import pytest

from tasks import pool
from vimaxson_mj.infra import provenance
from vimaxson_mj.reporting import stats

ROOT = pathlib.Path(__file__).resolve().parents[1]
RECORDS = [str(ROOT / 'results' / 'current' / f) for f in ('results.json', 'seeds-10-19.json')]


def test_pooled_runs_are_the_records_runs_and_their_statistics():
  docs = [pool.load(p) for p in RECORDS]
  runs = pool.pool(docs, RECORDS)
  for case in 'ABC':
    steps = docs[0]['cases'][case]['steps'] + docs[1]['cases'][case]['steps']
    assert pool.steps(runs[case]) == steps
    assert sorted(r['seed'] for r in runs[case]) == list(range(20))
  text = '\n'.join(pool.lines(runs))
  ratio, low, high = stats.ratio_ci(pool.steps(runs['C']), pool.steps(runs['A']))
  assert f'C/A: {ratio:.2f} (95% CI {low:.2f}-{high:.2f})' in text
  finished_b = sum(s is not None for s in pool.steps(runs['B']))
  assert f'B: seeds 0-19 (20 runs), finished {finished_b}/20' in text


def test_a_seed_pooled_twice_is_refused():
  docs = [pool.load(RECORDS[0])] * 2
  with pytest.raises(ValueError, match=r'case A seeds \[0, 1, .*already pooled'):
    pool.pool(docs, [RECORDS[0]] * 2)


def test_records_of_other_settings_are_refused(tmp_path):
  doc = pool.load(RECORDS[1])
  doc['settings']['closest'] = 'each-half'
  other = tmp_path / 'other.json'
  other.write_text(json.dumps(doc))
  with pytest.raises(ValueError, match='other.json: its settings differ'):
    pool.pool([pool.load(RECORDS[0]), pool.load(other)], [RECORDS[0], str(other)])


def test_a_file_that_is_not_a_record_is_refused_by_the_command(tmp_path, capsys):
  bad = tmp_path / 'bad.json'
  bad.write_text('[1, 2]')
  with pytest.raises(SystemExit) as e:
    pool.main([RECORDS[0], str(bad)])
  assert e.value.code == 2
  assert 'bad.json: not a wall record' in capsys.readouterr().err
  with pytest.raises(SystemExit):
    pool.main([str(tmp_path / 'missing.json')])
  assert 'missing.json: cannot read' in capsys.readouterr().err


def test_records_of_two_platforms_are_pooled_and_named(tmp_path, capsys):
  here = pool.load(RECORDS[0])
  here['platform'] = provenance.platform()
  there = pool.load(RECORDS[1])
  there['platform'] = dict(here['platform'], cpu='another CPU', simd=['SSE2'])
  paths = []
  for name, doc in (('here.json', here), ('there.json', there)):
    paths.append(str(tmp_path / name))
    (tmp_path / name).write_text(json.dumps(doc))
  assert pool.main(paths) == 0
  out = capsys.readouterr().out
  assert 'pooled over more than one platform' in out
  assert "'cpu': 'another CPU'" in out and 'there.json' in out and 'here.json' in out
  assert pool.platforms([here, here], paths) == []


def test_the_platform_names_the_versions_and_cpu_in_use():
  import mujoco
  info = provenance.platform()
  assert info['numpy'] == np.__version__ and info['mujoco'] == mujoco.__version__
  assert info['cpu'] and info['simd'] and all(isinstance(f, str) for f in info['simd'])
