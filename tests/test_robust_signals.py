"""SIGTERM handled as SIGINT, and a second signal during the save (issue 31, items 3, 4).

Real command lines in their own processes, real signals: each waits for the progress bar
to say how many runs finished, then signals the command while its next run is going.
"""

import json
import os
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEQUENCES = os.path.join(ROOT, 'tasks', 'sequences')
WAIT = 120


def _start(argv):
  """The command `argv` (a tasks module and its flags) started with its progress bar."""
  proc = subprocess.Popen([sys.executable, '-m', *argv], cwd=ROOT, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE)
  os.set_blocking(proc.stderr.fileno(), False)
  proc.err = b''
  return proc


def _wait_for(proc, text):
  """Reads `proc`'s stderr until it shows `text` (the progress bar's count)."""
  deadline = time.time() + WAIT
  while text.encode() not in proc.err:
    assert proc.poll() is None, proc.err.decode()
    assert time.time() < deadline, f'{text!r} not shown within {WAIT} s'
    proc.err += proc.stderr.read() or b''
    time.sleep(0.005)


def _finish(proc):
  """(exit status, stderr) once `proc` ends."""
  try:
    _, rest = proc.communicate(timeout=WAIT)
  finally:
    proc.kill()
  return proc.returncode, (proc.err + rest).decode()


def test_a_second_ctrl_c_during_the_save_keeps_the_finished_runs(tmp_path):
  record = tmp_path / 'r.json'
  # Five runs, stopped once one has finished: the rest are still to come however
  # loaded the machine is (and only the next is paid for).
  proc = _start(['tasks.wall', '--arena', 'small', '--wall-length', '1', '--case', 'A',
                 '--runs', '5', '--workers', '1', '--max-steps', '200', '--json', str(record)])
  _wait_for(proc, ' 1/5 ')
  proc.send_signal(signal.SIGINT)
  # Ctrl-C pressed again and again while the two finished runs are written.
  for _ in range(15):
    time.sleep(0.02)
    if proc.poll() is not None:
      break
    proc.send_signal(signal.SIGINT)
  status, err = _finish(proc)
  assert status == 130 and 'Traceback' not in err, err
  doc = json.loads(record.read_text())
  finished = doc['incomplete']['runs_finished']
  assert 1 <= finished < 5 and f'interrupted: {finished} of 5 runs finished' in err
  assert [r['seed'] for r in doc['cases']['A']['runs_detail']] == list(range(finished))
  assert [name for name in os.listdir(tmp_path)] == ['r.json']   # no partial file left


def test_sigterm_is_handled_as_ctrl_c(tmp_path):
  """tasks.imitate, stopped by SIGTERM (as `timeout` or a batch scheduler stops it)
  once a run of four has finished: exit 143 and the finished runs kept, marked
  incomplete."""
  record = tmp_path / 'r.json'
  proc = _start(['tasks.imitate', os.path.join(SEQUENCES, 'fetch.toml'), '--case', 'A',
                 '--runs', '4', '--workers', '1', '--max-steps', '300', '--json',
                 str(record)])
  _wait_for(proc, ' 1/4 ')
  proc.send_signal(signal.SIGTERM)
  time.sleep(0.03)
  if proc.poll() is None:
    proc.send_signal(signal.SIGTERM)          # a second one, as `timeout -k` might
  status, err = _finish(proc)
  assert status == 143 and 'Traceback' not in err, err
  doc = json.loads(record.read_text())
  finished = doc['incomplete']['runs_finished']
  assert 1 <= finished < 4 and f'terminated: {finished} of 4 runs finished' in err
  assert doc['incomplete'] == {'runs_finished': finished, 'runs_planned': 4,
                               'missing': [['A', s] for s in range(finished, 4)]}
  assert [r['seed'] for r in doc['cases']['A']['runs_detail']] == list(range(finished))


def test_a_study_stopped_by_ctrl_c_twice_keeps_its_rows_and_no_partial_file(tmp_path):
  study = tmp_path / 'tiny.toml'
  study.write_text('cases = ["A"]\nseeds = 6\nworkers = 1\n[settings]\narena = "small"\n'
                   'n_red = 8\nwall_length = 1\nmax_steps = 200\n[grid]\n'
                   'floor_damping = [600.0]\n')
  proc = _start(['tasks.fidelity', str(study), '--no-report'])
  _wait_for(proc, ' 1/6 ')
  for _ in range(10):                       # Ctrl-C, and again and again
    if proc.poll() is not None:
      break
    proc.send_signal(signal.SIGINT)
    time.sleep(0.02)
  status, err = _finish(proc)
  assert status == 130 and 'Traceback' not in err, err
  assert 'interrupted:' in err and 'start the study again to resume' in err
  folder = tmp_path / 'tiny'
  # No partial file, no lock; what made the rows kept is recorded beside them.
  assert sorted(os.listdir(folder)) == ['provenance.json', 'results.csv']
  with open(folder / 'results.csv') as f:
    rows = f.read().splitlines()[1:]
  made_by = json.loads((folder / 'provenance.json').read_text())['made_by']
  assert [m['rows_added'] for m in made_by] == [len(rows)], made_by
  assert made_by[0]['command'].startswith('python -m tasks.fidelity ')
  assert 1 <= len(rows) < 6 and all(',A,' in r for r in rows)
