"""Instructions per control step (valgrind's cachegrind), a measure the machine's load does
not move: the full loop (case B seed 0, `experiment.Run.step`) and bare `mj_step`.

Run: python benchmarks/bench_instructions.py [--first 20] [--last 620] [--split] [--tree DIR]

Each side runs twice under ``valgrind --tool=cachegrind --cache-sim=no`` (to step
`--first`, then to step `--last`); its instructions per control step are the difference
over the steps between. The bare side steps a copy of the run's data after `--first`
steps (docs/benchmarks.md); the replay side steps copies of the run's model and data
after `--first` steps through the same substeps as the run (its controls, welds and the
model entries the world switches, recorded beforehand by a run outside valgrind and
checked by the final `qpos`: `bench_world.Replay`). With `--split`, each side's
instructions are also counted by where they run: MuJoCo's functions, the Python
interpreter, and the rest (numpy, libc). Needs valgrind on PATH; a run takes minutes
(valgrind is about 50 times slower).
"""

import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: The program run under valgrind: argv is (side, first step, steps after it).
PROGRAM = '''
import copy, pickle, sys
import mujoco
sys.path.insert(0, sys.argv[5])
import bench_world
from vimaxson_mj.experiments import wall as experiment
side, first, more, recording = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
run = experiment.Run('B', 0)
substeps = run.task.physics_steps_per_control_step
for _ in range(first):
  run.step()
if side == 'loop':
  for _ in range(more):
    run.step()
elif side == 'record':
  replay = bench_world.Replay(run.env.physics)
  for _ in range(more):
    run.step()
    replay.record()
  with open(recording, 'wb') as f:
    pickle.dump((replay.changes(), run.env.physics.data.qpos.copy()), f)
elif side == 'replay':
  replay = bench_world.Replay(run.env.physics)
  with open(recording, 'rb') as f:
    changes, qpos = pickle.load(f)
  step = replay.stepper(substeps, changes)
  for _ in range(more):
    step()
  if more == len(changes):
    print('replay matches the run:', replay.matches(qpos))
else:
  model, data = run.env.physics.model.ptr, copy.copy(run.env.physics.data.ptr)
  for _ in range(more):
    mujoco.mj_step(model, data, nstep=substeps)
'''
HERE = os.path.dirname(os.path.abspath(__file__))
#: MuJoCo's function names (its library has no debugging information to name the file).
_MUJOCO = re.compile(r'^(mj|mju_|mjd_|mjc_|collide|filter|initOBB|stackalloc)')


def _costs(path):
  """Instructions by (file, function) of a cachegrind output file."""
  costs, where = collections.Counter(), [None, None]
  with open(path) as f:
    for line in f:
      if line.startswith('fl='):
        where[0] = line[3:].strip()
      elif line.startswith('fn='):
        where[1] = line[3:].strip()
      elif line[:1].isdigit():
        parts = line.split()
        if len(parts) > 1:
          costs[tuple(where)] += int(parts[1])
  return costs


def _part(file, function):
  """Where a function runs: 'mujoco', 'python' (the interpreter) or 'other'."""
  if function and _MUJOCO.match(function):
    return 'mujoco'
  if file and re.search(r'Python-3|/(Python|Objects|Modules|Parser)/', file):
    return 'python'
  return 'other'


def _program(side, first, more, folder, tree, prefix=()):
  """Runs `PROGRAM` for `side` to `first` + `more` steps on the source `tree`
  (PYTHONPATH), after the command `prefix`; returns its standard output."""
  script = os.path.join(folder, 'program.py')
  with open(script, 'w') as f:
    f.write(PROGRAM)
  recording = os.path.join(folder, 'recording.pickle')
  return subprocess.run(list(prefix) + [sys.executable, script, side, str(first),
                                        str(more), recording, HERE],
                        cwd=tree, env=dict(os.environ, PYTHONHASHSEED='0', PYTHONPATH=tree),
                        check=True, capture_output=True, text=True).stdout


def _measure(side, first, more, folder, tree):
  """Cachegrind's instructions by (file, function) of `side` run to `first` + `more` on
  the source `tree`."""
  out = os.path.join(folder, f'{side}-{more}.out')
  stdout = _program(side, first, more, folder, tree,
                    ('valgrind', '--tool=cachegrind', '--cache-sim=no',
                     f'--cachegrind-out-file={out}'))
  if 'matches the run: False' in stdout:
    raise RuntimeError('the replay did not redo the run\'s physics (its final qpos differs)')
  return _costs(out)


def per_step(side, first, last, folder, tree=ROOT):
  """Instructions per control step of `side` ('loop', 'bare' or 'replay') by part."""
  if side == 'replay':
    _program('record', first, last - first, folder, tree)
  start = _measure(side, first, 0, folder, tree)
  end = _measure(side, first, last - first, folder, tree)
  parts = collections.Counter()
  for key in set(start) | set(end):
    parts[_part(*key)] += end[key] - start[key]
  return {part: n / (last - first) for part, n in parts.items()}


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--first', type=int, default=20)
  parser.add_argument('--last', type=int, default=620)
  parser.add_argument('--split', action='store_true',
                      help='also count by part: MuJoCo, the interpreter, the rest')
  parser.add_argument('--tree', default=ROOT,
                      help='the source tree to measure (default: this one)')
  args = parser.parse_args()
  tree = os.path.abspath(args.tree)
  with tempfile.TemporaryDirectory() as folder:
    sides = {side: per_step(side, args.first, args.last, folder, tree)
             for side in ('loop', 'bare', 'replay')}
  for side, parts in sides.items():
    line = f'{side:5s} {sum(parts.values()) / 1e6:6.3f} M instructions per control step'
    if args.split:
      line += '  (' + ', '.join(f'{p} {parts.get(p, 0) / 1e6:.3f} M'
                                for p in ('mujoco', 'python', 'other')) + ')'
    print(line)
  loop, bare, replay = (sum(sides[s].values()) for s in ('loop', 'bare', 'replay'))
  print(f'ratio {loop / bare:.2f}x to bare with its controls frozen, {loop / replay:.2f}x '
        f'to bare replaying the run\'s substeps (steps {args.first}-{args.last}, case B '
        'seed 0)')


if __name__ == '__main__':
  main()
