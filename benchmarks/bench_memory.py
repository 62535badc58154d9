"""Memory benchmark: one run's resident memory, and a study's parent process as runs grow.

Run: python benchmarks/bench_memory.py [--runs 200 1000] [--workers 2]

One run: the peak resident set (``ru_maxrss``) of a child process running case B, seed
0, to the end of its wall. The study: one study of tiny runs (cases A and B, wall length
1, 30 control steps) for each of ``--runs`` counts, local workers; the parent's resident
set (``VmRSS``) is printed after each, so growth with the number of runs shows.
"""

import argparse
import os
import resource
import subprocess
import sys
import tempfile

import vimaxson_mj  # noqa: F401  (GL backend before dm_control)

from vimaxson_mj import study

STUDY = """
name = "memory"
cases = ["A", "B"]
seeds = {{start = 0, count = {seeds}}}
[settings]
wall_length = 1
max_steps = 30
[grid]
floor_damping = [600.0]
"""
ONE_RUN = "from vimaxson_mj.experiments import wall as experiment; experiment.Run('B', 0).run()"


def rss_mb():
  """This process's resident set now, in MB (Linux /proc)."""
  with open('/proc/self/status') as f:
    kb = next(int(line.split()[1]) for line in f if line.startswith('VmRSS:'))
  return kb / 1024


def one_run_mb():
  """Peak resident set (MB) of a child process that runs case B, seed 0."""
  subprocess.run([sys.executable, '-c', ONE_RUN], check=True, stderr=subprocess.DEVNULL)
  return resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024


def study_rss_mb(runs, workers, folder):
  """This process's resident set (MB) after a study of `runs` tiny runs."""
  path = os.path.join(folder, f'memory-{runs}.toml')
  with open(path, 'w') as f:
    f.write(STUDY.format(seeds=runs // 2))
  study.run(study.load(path), workers=workers)
  return rss_mb()


def main():
  """Prints one run's peak memory and the study parent's memory after each run count."""
  p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
  p.add_argument('--runs', type=int, nargs='+', default=[200, 1000])
  p.add_argument('--workers', type=int, default=2)
  args = p.parse_args()
  print(f'one run (case B, seed 0, to its wall): peak {one_run_mb():.0f} MB resident')
  print(f'study parent before any study: {rss_mb():.0f} MB')
  with tempfile.TemporaryDirectory() as folder:
    for runs in args.runs:
      print(f'study parent after {runs} runs ({args.workers} workers): '
            f'{study_rss_mb(runs, args.workers, folder):.0f} MB', flush=True)


if __name__ == '__main__':
  main()
