"""Main-command benchmark: `python -m tasks.wall --render out.mp4`, against its floor or a baseline.

Run: python benchmarks/bench_main.py --floor [--reps 3]
     python benchmarks/bench_main.py [--baseline REV] [--reps 1] [--max-steps 5000]

With ``--floor``: the main command (a subprocess, end to end) against its floor, measured
alternately in one run: bare ``mj_step`` over the run's control steps (its substeps, the
run's compiled model), bare ``mujoco.Renderer`` over its frames (480x480, the video's
camera and scene options) and encoding as many frames of the video's size with the same
writer (each bare frame beside the video's first panel); medians over ``--reps``.

Otherwise:
The baseline revision is checked out into a temporary git worktree and run with this
virtualenv (PYTHONPATH pointing at it); both commands run alternately in one process
tree, so machine load hits them alike. Two comparisons are printed:

* the main command as a user runs it (end to end; the runs may differ in length when the
  baseline's world or defaults differ);
* the same command cut at `--max-steps` control steps, so both simulate and draw the same
  number of steps and frames: the speed of the code alone.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: main before the release that gave each concept one home.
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


def _floor_seconds(steps, video, folder):
  """Seconds of the floor of a command that ran `steps` and wrote `video`: bare physics,
  bare renderer and encoding (and the frame count)."""
  import vimaxson_mj  # noqa: F401  (GL backend before dm_control)
  import imageio
  import mujoco
  import numpy as np
  from vimaxson_mj.experiments import wall as experiment
  from vimaxson_mj.environments import render
  from vimaxson_mj.reporting import video as video_lib
  run = experiment.Run('B', 0)
  reader = imageio.get_reader(video)
  frames, panel = reader.count_frames(), reader.get_data(0)[:, video_lib.VIDEO_SIZE:]
  reader.close()
  model, data = run.env.physics.model.ptr, run.env.physics.data.ptr
  substeps = run.task.physics_steps_per_control_step
  start = time.perf_counter()
  for _ in range(steps):
    mujoco.mj_step(model, data, nstep=substeps)
  physics_s = time.perf_counter() - start
  size = video_lib.VIDEO_SIZE
  renderer = mujoco.Renderer(model, height=size, width=size)
  option, camera = render.scene_option(), run.env.physics.model.name2id('top_down', 'camera')
  render_s = encode_s = 0.0
  with render.VideoWriter(os.path.join(folder, 'floor.mp4'), fps=25) as writer:
    for _ in range(frames):
      start = time.perf_counter()
      renderer.update_scene(data, camera=camera, scene_option=option)
      image = renderer.render()
      middle = time.perf_counter()
      writer.add(np.concatenate([image, panel], axis=1))
      render_s, encode_s = render_s + middle - start, encode_s + time.perf_counter() - middle
  renderer.close()
  return physics_s, render_s, encode_s, frames


def _against_floor(reps, folder, trees):
  """Prints each tree's median seconds of the main command, the floor's, and the ratios."""
  command, floor = {name: [] for name in trees}, []
  for rep in range(reps):
    for name, tree in trees.items():
      video = os.path.join(folder, f'main-{rep}.mp4')
      doc = os.path.join(folder, 'run.json')
      command[name].append(_seconds(tree, video, ['--json', doc]))
    with open(doc) as f:
      steps = json.load(f)['cases']['B']['runs_detail'][0]['steps_run']
    floor.append(_floor_seconds(steps, video, folder))
  physics_s, render_s, encode_s, frames = (statistics.median(p[i] for p in floor)
                                           for i in range(4))
  total = physics_s + render_s + encode_s
  print(f'floor: {total:.1f} s = bare mj_step {physics_s:.1f} s + bare Renderer '
        f'{render_s:.1f} s + encoding {encode_s:.1f} s ({steps} control steps, '
        f'{frames:.0f} frames)')
  for name, seconds in command.items():
    main_s = statistics.median(seconds)
    print(f'main command, {name}: {main_s:.1f} s end to end, {main_s / total:.2f}x the '
          f'floor   (goal <= 2x)')


def _baseline_tree(revision, folder):
  """A detached git worktree of `revision` in `folder` (removed by `_remove_tree`)."""
  tree = os.path.join(folder, 'baseline')
  subprocess.run(['git', 'worktree', 'add', '--detach', '-q', tree, revision],
                 cwd=ROOT, check=True)
  return tree


def _remove_tree(tree):
  """Removes a worktree made by `_baseline_tree`."""
  subprocess.run(['git', 'worktree', 'remove', '--force', tree], cwd=ROOT, check=False)


def _report(label, medians):
  """Prints one comparison: both medians and the speedup."""
  base, this = medians['baseline'], medians['this tree']
  print(f'{label}: baseline {base:.1f} s, this tree {this:.1f} s, '
        f'{base / this:.2f}x faster')


def main(argv=None):
  p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  p.add_argument('--baseline', help=f'git revision to compare (default {DEFAULT_BASELINE}; '
                 'with --floor none unless given)')
  p.add_argument('--floor', action='store_true',
                 help='the main command against its floor instead of a baseline')
  p.add_argument('--reps', type=int, default=1, help='alternating repetitions')
  p.add_argument('--max-steps', type=int, default=5000,
                 help='control steps of the equal-length comparison')
  args = p.parse_args(argv)
  if args.reps < 1 or args.max_steps < 1:
    p.error('--reps and --max-steps must be at least 1')
  with tempfile.TemporaryDirectory() as folder:
    if args.floor:
      trees = {'this tree': ROOT}
      base_tree = args.baseline and _baseline_tree(args.baseline, folder)
      if base_tree:
        trees['baseline ' + args.baseline] = base_tree
      try:
        _against_floor(args.reps, folder, trees)
      finally:
        if base_tree:
          _remove_tree(base_tree)
      return
    base_tree = _baseline_tree(args.baseline or DEFAULT_BASELINE, folder)
    try:
      trees = {'baseline': base_tree, 'this tree': ROOT}
      _report('main command, end to end', _compare(trees, args.reps, [], folder))
      _report(f'main command cut at {args.max_steps} steps',
              _compare(trees, args.reps, ['--max-steps', str(args.max_steps)], folder))
    finally:
      _remove_tree(base_tree)


if __name__ == '__main__':
  main()
