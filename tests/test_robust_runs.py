"""One bad run never costs the batch: error rows, and a per-run time limit that replaces a
stuck worker (issue 31, items 5 and 10). Real command lines, processes and signals."""

import json
import os
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEQUENCES = os.path.join(ROOT, 'tasks', 'sequences')


def _stuck_spec(tmp_path):
  """fetch.toml with the agents' start region inside a keep-out box: every run of it
  fails when its episode places the agents (a fault the file's checks do not foresee)."""
  with open(os.path.join(SEQUENCES, 'fetch.toml')) as f:
    text = f.read()
  text = text.replace('agent_region = [-1.2, -1.2, 1.2, -0.3]',
                      'agent_region = [0.5, 0.5, 1.2, 1.2]\nkeep_out = [[0.4, 0.4, 1.4, 1.4]]')
  path = tmp_path / 'stuck.toml'
  path.write_text(text)
  return path


def test_a_failing_run_is_an_error_row_and_the_batch_goes_on(tmp_path):
  record = tmp_path / 'r.json'
  done = subprocess.run([sys.executable, '-m', 'tasks.imitate', str(_stuck_spec(tmp_path)),
                         '--runs', '2', '--workers', '1', '--max-steps', '30', '--quiet',
                         '--json', str(record)], cwd=ROOT, capture_output=True, text=True,
                        timeout=300)
  assert done.returncode == 1 and 'Traceback' not in done.stderr, done.stderr
  assert done.stderr.strip().splitlines()[-1] == \
      '2 run(s) failed (the record lists them under "errors")'
  doc = json.loads(record.read_text())
  assert sorted(e['seed'] for e in doc['errors']) == [0, 1]       # both ran: none lost
  assert all(e['case'] == 'B' and 'cannot place' in e['error'] and not e['timed_out']
             for e in doc['errors'])
  assert doc['cases']['B']['runs'] == 0


def _children(pid):
  """The pids of process `pid`'s children (Linux /proc)."""
  found = []
  for task in os.listdir(f'/proc/{pid}/task'):
    with open(f'/proc/{pid}/task/{task}/children') as f:
      found += [int(p) for p in f.read().split()]
  return found


def _cpu_ticks(pid):
  """User and system CPU clock ticks process `pid` has used."""
  with open(f'/proc/{pid}/stat') as f:
    fields = f.read().rsplit(')', 1)[1].split()
  return int(fields[11]) + int(fields[12])


def test_a_stopped_worker_times_out_and_is_replaced(tmp_path):
  """A worker stopped (SIGSTOP) mid-run: the run is recorded as timed out after
  --time-limit, the other run is kept, and the command ends (it used to wait for good).
  The limit, 10 s, is some 10 times a run's time here (100 steps: most of a run's time
  is building its scene), so that on a loaded machine only the stopped run reaches it; a
  run's length is no part of what is checked."""
  record = tmp_path / 'r.json'
  proc = subprocess.Popen([sys.executable, '-m', 'tasks.wall', '--arena', 'small',
                           '--wall-length', '1', '--case', 'A', '--runs', '2', '--workers',
                           '2', '--max-steps', '100', '--time-limit', '10', '--quiet',
                           '--json', str(record)], cwd=ROOT, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True)
  stopped = None
  try:
    deadline = time.time() + 60
    while stopped is None:                    # a worker well into its run
      assert proc.poll() is None and time.time() < deadline, proc.stderr.read()
      busy = [p for p in _children(proc.pid) if _cpu_ticks(p) >= 10]
      if busy:
        stopped = busy[0]
        os.kill(stopped, signal.SIGSTOP)
      time.sleep(0.01)
    _, err = proc.communicate(timeout=120)
  finally:
    if stopped is not None and proc.poll() is None and stopped in _children(proc.pid):
      os.kill(stopped, signal.SIGKILL)        # still ours and stopped: the test failed
    proc.kill()
  assert proc.returncode == 1 and 'Traceback' not in err, err
  assert 'past the time limit of 10 s' in err
  doc = json.loads(record.read_text())
  [error] = doc['errors']
  assert error['timed_out'] and error['error'] == 'timed out after 10 s'
  kept = [r['seed'] for r in doc['cases']['A']['runs_detail']]
  assert sorted(kept + [error['seed']]) == [0, 1]
