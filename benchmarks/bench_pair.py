"""Pair benchmark: how much slower one loop runs with another like it beside it.

Run: python benchmarks/bench_pair.py [--steps 1500] [--rounds 3]

Each of `--rounds` rounds runs, for the bare physics (`mujoco.mj_step` over the 10
substeps of a control step, case B's scene) and for the full loop (`experiment.Run.step`,
case B, seed 0), one process alone and then two processes at once, each timing its own
loop in CPU time and wall-clock time per control step. The slowdown printed is the pair's
time per step over the single's (medians over the rounds): when the bare physics slows
as much as the full loop, two studies' runs slow each other through the machine (shared
caches and memory), not through this project's code. On a shared machine, other
processes load both sides alike; the load average is printed.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time

WORK = {'bare': 'bare mj_step x10', 'loop': 'Run.step, case B'}


def _child(kind, steps):
  """Times `steps` control steps of `kind` in this process; prints CPU and wall us/step."""
  import copy
  import mujoco
  import vimaxson_mj  # noqa: F401  (GL backend before dm_control)
  from vimaxson_mj.experiments import wall as experiment
  run = experiment.Run('B', 0)
  for _ in range(50):
    run.step()
  model = run.env.physics.model.ptr
  data = copy.copy(run.env.physics.data.ptr)
  substeps = run.task.physics_steps_per_control_step
  step = run.step if kind == 'loop' else lambda: mujoco.mj_step(model, data, nstep=substeps)
  cpu, wall = time.process_time(), time.perf_counter()
  for _ in range(steps):
    step()
  print((time.process_time() - cpu) / steps * 1e6, (time.perf_counter() - wall) / steps * 1e6)


def _together(kind, steps, n):
  """(CPU, wall) us per step of each of `n` processes started at once."""
  procs = [subprocess.Popen([sys.executable, os.path.abspath(__file__), '--child', kind,
                             '--steps', str(steps)], stdout=subprocess.PIPE, text=True)
           for _ in range(n)]
  return [tuple(float(x) for x in p.communicate()[0].split()) for p in procs]


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--steps', type=int, default=1500)
  parser.add_argument('--rounds', type=int, default=3)
  parser.add_argument('--child', choices=sorted(WORK))
  args = parser.parse_args()
  if args.child:
    _child(args.child, args.steps)
    return
  times = {(kind, n): [] for kind in WORK for n in (1, 2)}
  loads = []
  for _ in range(args.rounds):
    for kind in WORK:
      for n in (1, 2):
        loads.append(os.getloadavg()[0])
        times[kind, n].extend(_together(kind, args.steps, n))
  print(f'{os.cpu_count()} cores, load average {min(loads):.1f}-{max(loads):.1f}; '
        f'medians over {args.rounds} rounds, {args.steps} control steps each')
  for kind, label in WORK.items():
    one, two = times[kind, 1], times[kind, 2]
    cpu = [statistics.median(t[0] for t in ts) for ts in (one, two)]
    wall = [statistics.median(t[1] for t in ts) for ts in (one, two)]
    print(f'  {label:18s} alone {cpu[0]:7.1f} us CPU {wall[0]:7.1f} us wall; two at once '
          f'{cpu[1]:7.1f} us CPU {wall[1]:7.1f} us wall: slowdown {cpu[1] / cpu[0]:.2f}x '
          f'CPU, {wall[1] / wall[0]:.2f}x wall')


if __name__ == '__main__':
  main()
