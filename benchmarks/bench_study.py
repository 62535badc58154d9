"""Study benchmark: throughput (runs per minute) of a fixed study with 1 and 2 workers.

Run: python benchmarks/bench_study.py [--seeds 8] [--reps 1]
The study is cases A and B at wall_length 3 over `--seeds` seeds and two floor
dampings (4 * seeds runs), each run into a fresh folder; the figure reported is the
best of `--reps` repetitions per worker count. The rows of every repetition are checked
to be identical, so the speed-up is of the same work. The speed-up is split in two: how
much longer each run takes when two run at once (the runs' own wall clocks, summed),
and how close the workers come to that (the sum over the worker count against the
elapsed time): the first is the machine's, the second the scheduler's.
"""

import argparse
import os
import tempfile
import time

import vimaxson_mj  # noqa: F401  (GL backend before dm_control)

from vimaxson_mj import study

STUDY = """
name = "bench"
cases = ["A", "B"]
seeds = {{start = 0, count = {seeds}}}
[settings]
wall_length = 3
max_steps = 6000
[grid]
floor_damping = [300.0, 600.0]
"""


def throughput(text, workers, folder):
  """(seconds, rows) of running the study `text` with `workers` local workers."""
  path = os.path.join(folder, 'bench.toml')
  with open(path, 'w') as f:
    f.write(text)
  s = study.load(path)
  start = time.perf_counter()
  _, rows = study.run(s, workers=workers)
  return time.perf_counter() - start, rows


def main():
  """Times the study with 1 and 2 workers and prints runs per minute and the speed-up."""
  p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
  p.add_argument('--seeds', type=int, default=8)
  p.add_argument('--reps', type=int, default=1)
  p.add_argument('--workers', type=int, nargs='+', default=[1, 2])
  args = p.parse_args()
  text = STUDY.format(seeds=args.seeds)
  best, busy, reference = {}, {}, None
  for _ in range(args.reps):
    for workers in args.workers:
      with tempfile.TemporaryDirectory() as folder:
        seconds, rows = throughput(text, workers, folder)
      run_seconds = sum(r['wall_clock_s'] for r in rows)
      rows = study.comparable(rows)
      if reference is None:
        reference = rows
      assert rows == reference, 'rows differ between worker counts'
      if seconds < best.get(workers, float('inf')):
        best[workers], busy[workers] = seconds, run_seconds
  n = len(reference)
  print(f'study: {n} runs (cases A, B; wall_length 3; {args.seeds} seeds; 2 dampings), '
        f'{os.cpu_count()} cores')
  for workers, seconds in best.items():
    print(f'  {workers} worker(s): {seconds:6.1f} s  {60 * n / seconds:6.1f} runs/minute; '
          f'the runs took {busy[workers]:.1f} s in all, {busy[workers] / workers / seconds:.0%} '
          f'of the workers\' time')
  if 1 in best and 2 in best:
    print(f'  speed-up 1 -> 2 workers: {best[1] / best[2]:.2f}x (goal >= 1.9x); '
          f'each run {busy[2] / busy[1]:.2f}x as long beside another, so at most '
          f'{2 * best[1] / busy[2]:.2f}x with perfect scheduling')


if __name__ == '__main__':
  main()
