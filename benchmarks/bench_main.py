"""Main-command benchmark: `python -m tasks.wall --render out.mp4`, this tree against a baseline.

Run: python benchmarks/bench_main.py [--baseline REV] [--reps 1] [--max-steps 5000]

The baseline revision is checked out into a temporary git worktree and run with this
virtualenv (PYTHONPATH pointing at it); both commands run alternately in one process
tree, so machine load hits them alike. Two comparisons are printed:

* the main command as a user runs it (end to end; the runs may differ in length when the
  baseline's world or defaults differ);
* the same command cut at `--max-steps` control steps, so both simulate and draw the same
  number of steps and frames: the speed of the code alone.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: main when the issue "One home per concept" was taken up.
DEFAULT_BASELINE = '657c745'


def _seconds(tree, video, extra):
  """Wall-clock seconds of the main command run from `tree`."""
  env = dict(os.environ, PYTHONPATH=tree)
  command = [sys.executable, '-m', 'tasks.wall', '--render', video, '--quiet'] + extra
  start = time.perf_counter()
  subprocess.run(command, cwd=tree, env=env, check=True, stdout=subprocess.DEVNULL)
  return time.perf_counter() - start


def _compare(trees, reps, extra, folder):
  """Median seconds of each tree's command over `reps` alternating repetitions."""
  times = {name: [] for name in trees}
  for rep in range(reps):
    for name, tree in trees.items():
      video = os.path.join(folder, f'{name}-{rep}.mp4')
      times[name].append(_seconds(tree, video, extra))
  return {name: statistics.median(t) for name, t in times.items()}


def _report(label, medians):
  """Prints one comparison: both medians and the speedup."""
  base, this = medians['baseline'], medians['this tree']
  print(f'{label}: baseline {base:.1f} s, this tree {this:.1f} s, '
        f'{base / this:.2f}x faster')


def main(argv=None):
  p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  p.add_argument('--baseline', default=DEFAULT_BASELINE, help='git revision to compare')
  p.add_argument('--reps', type=int, default=1, help='alternating repetitions')
  p.add_argument('--max-steps', type=int, default=5000,
                 help='control steps of the equal-length comparison')
  args = p.parse_args(argv)
  if args.reps < 1 or args.max_steps < 1:
    p.error('--reps and --max-steps must be at least 1')
  with tempfile.TemporaryDirectory() as folder:
    base_tree = os.path.join(folder, 'baseline')
    subprocess.run(['git', 'worktree', 'add', '--detach', '-q', base_tree, args.baseline],
                   cwd=ROOT, check=True)
    try:
      trees = {'baseline': base_tree, 'this tree': ROOT}
      _report('main command, end to end', _compare(trees, args.reps, [], folder))
      _report(f'main command cut at {args.max_steps} steps',
              _compare(trees, args.reps, ['--max-steps', str(args.max_steps)], folder))
    finally:
      subprocess.run(['git', 'worktree', 'remove', '--force', base_tree], cwd=ROOT,
                     check=False)


if __name__ == '__main__':
  main()
