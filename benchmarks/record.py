"""Today's benchmark figures, one command: a fresh clone's install and first run, then the benches.

Run: python benchmarks/record.py --out results/current/benchmarks.json [--skip-fresh]

Times, on this machine, what a new user does (a fresh clone, a fresh venv, the README's
install, then its first command), then runs `bench_world.py --reps 3 --cpu`,
`bench_main.py --floor --reps 3` and `bench_brain.py` as subprocesses and keeps their
output verbatim. The record names its command, the code commit, the platform, the date
and the load average before and after, so the docs' benchmarks page is filled from it
(`python -m tasks.report`), never typed.
"""

import argparse
import datetime
import json
import os
import shlex
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: The benches run, as the docs' benchmarks page shows them.
BENCHES = (
    ('python benchmarks/bench_world.py --reps 3 --cpu',
     'environment control step and full loop against bare mj_step; renderer against bare Renderer'),
    ('python benchmarks/bench_main.py --floor --reps 3',
     'the main command against its floor (bare physics + bare rendering + encoding)'),
    ('python benchmarks/bench_brain.py', 'one brain step, imitate / observe / perform'),
)

#: A new user's two steps (the README's first command, split where the time goes).
INSTALL = 'python3 -m venv .venv && . .venv/bin/activate && pip install . -c constraints.txt'
FIRST_RUN = '. .venv/bin/activate && python -m tasks.wall --render out.mp4'


def _git(*args):
  return subprocess.run(['git', *args], cwd=ROOT, capture_output=True, text=True,
                        check=True).stdout.strip()


def _timed(command, cwd):
  """(seconds, exit status, last lines of output) of a shell command."""
  start = time.perf_counter()
  done = subprocess.run(['bash', '-c', command], cwd=cwd, capture_output=True, text=True)
  seconds = time.perf_counter() - start
  tail = (done.stdout + done.stderr).strip().splitlines()[-8:]
  return round(seconds, 1), done.returncode, tail


def fresh_clone():
  """The install and the first command, timed in a fresh clone of HEAD."""
  with tempfile.TemporaryDirectory() as folder:
    clone = os.path.join(folder, 'vimaxson-mj')
    subprocess.run(['git', 'clone', '-q', ROOT, clone], check=True)
    steps = {}
    for name, command in (('install', INSTALL), ('first_run', FIRST_RUN)):
      seconds, status, tail = _timed(command, clone)
      steps[name] = {'command': command, 'seconds': seconds, 'exit_status': status,
                     'output_tail': tail}
      if status:
        break
  return steps


def main(argv=None):
  p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  p.add_argument('--out', required=True, help='the record (JSON) to write')
  p.add_argument('--skip-fresh', action='store_true',
                 help='leave out the fresh clone (its install needs the package index)')
  args = p.parse_args(argv)
  if not args.out.endswith('.json'):
    p.error(f'--out {args.out!r}: must name a .json file')
  sys.path.insert(0, ROOT)
  from vimaxson_mj.infra import provenance
  record = {
      'command': 'python benchmarks/record.py ' + ' '.join(map(shlex.quote, argv or sys.argv[1:])),
      'commit': _git('rev-parse', 'HEAD'),
      'dirty': bool(_git('status', '--porcelain', '--untracked-files=no')),
      'platform': provenance.platform(),
      'cores': os.cpu_count(),
      'date': datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds'),
      'load_before': list(os.getloadavg()),
  }
  if not args.skip_fresh:
    record['fresh_clone'] = fresh_clone()
  record['benches'] = []
  for command, what in BENCHES:
    start = time.perf_counter()
    done = subprocess.run(shlex.split(command), cwd=ROOT, capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=ROOT))
    record['benches'].append({
        'command': command, 'what': what, 'exit_status': done.returncode,
        'seconds': round(time.perf_counter() - start, 1),
        'output': done.stdout.strip().splitlines(),
        'stderr_tail': done.stderr.strip().splitlines()[-5:] if done.returncode else []})
  record['load_after'] = list(os.getloadavg())
  with open(args.out, 'w') as f:
    json.dump(record, f, indent=1)
    f.write('\n')
  return 0


if __name__ == '__main__':
  sys.exit(main())
