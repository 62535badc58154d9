"""World benchmark: control step vs bare physics, a later reset, renderer vs bare renderer.

Run: python benchmarks/bench_world.py [--reps 5] [--cpu]
     python benchmarks/bench_world.py --baseline REV [--rounds 3] [--reps 5] [--cpu]

With ``--baseline``, this script runs as a subprocess on this tree and on REV (a
temporary git worktree, on PYTHONPATH) alternately, ``--rounds`` times, and prints the
median of each ratio for both.
The step benchmark drives both agents with random motion and fires each interaction
trigger with probability 0.05 per step. Both sides of each ratio run on the same compiled model, interleaved in one process,
so machine noise hits them alike; the figure reported is the median over repetitions.

Each ratio has two bare sides. *Frozen*: `mj_step` over the substeps with the controls
and welds left as they were (on the environment's data, or a copy of the run's), which
rarely carries or pushes anything. *Replay*: `mj_step` over the same substeps as the
environment's, on copies of its model and data taken before the repetition, each control
step's controls, welds and the model entries the world switches (`REPLAYED_MODEL`) set
as they were after that step of the environment (`Replay`): the same physics, contacts,
carried discs and constraint solving, checked by the final `qpos` (printed). Recording
them costs the environment side eight array copies a step (`Replay.record`; what
changed is worked out after the timing).
"""

import argparse
import copy
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import vimaxson_mj  # noqa: F401  (GL backend before dm_control)
import mujoco
import numpy as np

from vimaxson_mj.world import layout
from vimaxson_mj.environments import render
from vimaxson_mj.environments import suite


#: The clock of `_time`: wall-clock, or with ``--cpu`` this process's CPU time (which a
#: loaded machine's waits for a core do not inflate).
CLOCK = [time.perf_counter]


def _time(fn, n):
  """Seconds per call of `fn`, over `n` calls (on `CLOCK`)."""
  clock = CLOCK[0]
  start = clock()
  for _ in range(n):
    fn()
  return (clock() - start) / n


def _actions(spec, steps, rng, trigger_rate=0.05):
  """Random motion; each interaction trigger fires with probability `trigger_rate`."""
  out = []
  for _ in range(steps):
    step = []
    for s in spec:
      a = rng.uniform(s.minimum, s.maximum)
      a[3:] = rng.random(s.shape[0] - 3) < trigger_rate
      step.append(a)
    out.append(step)
  return out


#: The model entries the world changes while it runs (`world.grasp`: welds, a carried
#: disc's floor and collision bits; `world.placement`: a fixed disc moved).
REPLAYED_MODEL = ('eq_data', 'dof_damping', 'dof_frictionloss', 'geom_contype',
                  'geom_conaffinity', 'body_pos')
#: The data entries the environment sets each control step besides the physics state.
REPLAYED_DATA = ('ctrl', 'eq_active')


class Replay:
  """One repetition's physics inputs, recorded step by step, for bare `mj_step` to redo."""

  def __init__(self, physics):
    """Copies `physics`' model and data as they are before the repetition."""
    self._model, self._data = physics.model.ptr, physics.data.ptr
    self.model = copy.copy(self._model)
    self.data = mujoco.MjData(self.model)
    mujoco.mj_copyData(self.data, self.model, self._data)
    self._sources = self._inputs(self._model, self._data)
    self._steps = []     # per control step, a copy of each replayed entry

  @staticmethod
  def _inputs(model, data):
    """The replayed entries of `model` and `data`, in `REPLAYED_MODEL + REPLAYED_DATA`
    order."""
    return ([getattr(model, f) for f in REPLAYED_MODEL]
            + [getattr(data, f) for f in REPLAYED_DATA])

  def record(self):
    """Copies this control step's replayed entries (the only work on the timed side)."""
    self._steps.append([a.copy() for a in self._sources])

  def changes(self):
    """Per recorded control step, the (name, value) of each entry that changed."""
    names = REPLAYED_MODEL + REPLAYED_DATA
    last, out = self._inputs(self.model, self.data), []
    for now in self._steps:
      out.append([(f, v) for f, v, was in zip(names, now, last)
                  if not np.array_equal(v, was)])
      last = now
    return out

  def stepper(self, substeps, changes=None):
    """A function that redoes the next control step of `changes` (default: the recorded
    ones) on the copies, by the MuJoCo calls of dm_control's legacy `Physics.step`
    (``mj_step2``, ``mj_step`` over the rest, ``mj_step1``): the same work as `mj_step`
    over the substeps."""
    targets = dict(zip(REPLAYED_MODEL + REPLAYED_DATA, self._inputs(self.model, self.data)))
    it = iter([[(targets[f], v) for f, v in step]
               for step in (self.changes() if changes is None else changes)])
    model, data = self.model, self.data

    def step():
      for target, value in next(it):
        np.copyto(target, value)
      mujoco.mj_step2(model, data)
      mujoco.mj_step(model, data, substeps - 1)
      mujoco.mj_step1(model, data)
    return step

  def matches(self, qpos=None):
    """Whether the replayed qpos equals the environment's (or `qpos`), bit for bit."""
    return bool(np.array_equal(self.data.qpos, self._data.qpos if qpos is None else qpos))


def bench_step(reps, steps, n_discs):
  """Median (env step, frozen bare, replayed bare) seconds per control step, whether every
  replay matched, and the scene's substeps, observables and discs: 2 agents, all
  observables."""
  task_kwargs = {'random': 0, 'layout': layout.wall_layout(n_red=n_discs - 2)}
  env = suite.load('discotech', 'wall', task_kwargs=task_kwargs,
                   environment_kwargs={'time_limit': float('inf')})
  env.reset()
  actions = _actions(env.action_spec(), steps, np.random.default_rng(0))
  substeps = env.task.physics_steps_per_control_step
  model, data = env.physics.model.ptr, env.physics.data.ptr
  it = iter(range(10 ** 9))
  env_s, bare_s, replay_s, same = _side_by_side(
      env.physics, lambda: env.step(actions[next(it) % steps]),
      lambda: (model, data), substeps, reps, steps)
  n_obs = sum(len(o) for o in env.observation_spec())
  return env_s, bare_s, replay_s, same, substeps, n_obs, env.task.world.n_discs


def bench_loop(reps, steps):
  """Median (experiment step, frozen bare, replayed bare) seconds per control step, and
  whether every replay matched: case B, both brains.

  The frozen bare side steps a copy of the run's data, taken before each repetition.
  """
  from vimaxson_mj.experiments import wall as experiment
  run = experiment.Run('B', 0)
  physics = run.env.physics
  return _side_by_side(physics, run.step,
                       lambda: (physics.model.ptr, copy.copy(physics.data.ptr)),
                       run.task.physics_steps_per_control_step, reps, steps)


def _side_by_side(physics, step, bare_pair, substeps, reps, steps):
  """Median (`step`, frozen bare, replayed bare) seconds per control step over `reps`
  repetitions, and whether every replay matched.

  `bare_pair()`, called before each repetition, gives the (model, data) the frozen bare
  side steps; the replay records what `step` did to `physics` and redoes it.
  """
  results, matches = [], []
  for _ in range(reps):
    model, data = bare_pair()
    replay = Replay(physics)

    def recorded_step():
      step()
      replay.record()
    step_s = _time(recorded_step, steps)
    replay_s = _time(replay.stepper(substeps), steps)
    matches.append(replay.matches())
    results.append((step_s, _time(lambda: mujoco.mj_step(model, data, nstep=substeps),
                                  steps), replay_s))
  step_s, bare_s, replay_s = np.median(np.array(results), axis=0)
  return step_s, bare_s, replay_s, all(matches)


def bench_reset(reps, resets):
  """Median seconds per later reset of the wall task: composer's recompiling reset, and
  this environment's default (the compiled model reused), alternating."""
  envs = [suite.load('discotech', 'wall', task_kwargs={'random': 0},
                     environment_kwargs=kwargs)
          for kwargs in ({'recompile_mjcf_every_episode': True}, {})]
  for env in envs:
    env.reset()
  results = [[_time(env.reset, resets) for env in envs] for _ in range(reps)]
  return tuple(np.median(np.array(results), axis=0))


def bench_render(reps, frames, width, height):
  """Median (project renderer, bare mujoco.Renderer) seconds per frame."""
  env = suite.load('discotech', 'wall', task_kwargs={'random': 0})
  env.reset()
  physics = env.physics
  ours = render.Renderer(physics, width, height)
  bare = mujoco.Renderer(physics.model.ptr, height=height, width=width)
  option = render.scene_option()
  camera = physics.model.name2id('top_down', 'camera')

  def bare_frame():
    bare.update_scene(physics.data.ptr, camera=camera, scene_option=option)
    bare.render()

  results = []
  for _ in range(reps):
    results.append((_time(lambda: ours.render(physics), frames), _time(bare_frame, frames)))
  ours.close()
  bare.close()
  return tuple(np.median(np.array(results), axis=0))


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _ratios(tree, argv):
  """The ratios this script prints when run on `tree` (PYTHONPATH) with `argv`."""
  out = subprocess.run([sys.executable, os.path.abspath(__file__)] + argv,
                       env=dict(os.environ, PYTHONPATH=tree), cwd=tree, check=True,
                       capture_output=True, text=True).stdout
  return [float(x) for x in re.findall(r'ratio(?: to replay)?\s+([0-9.]+)x', out)]


def against_baseline(revision, rounds, argv):
  """Prints the median ratios of this tree and of `revision`, run alternately."""
  labels = ('control step / bare', 'control step / replay', 'full loop / bare',
            'full loop / replay', 'renderer fps / bare')
  with tempfile.TemporaryDirectory() as folder:
    base = os.path.join(folder, 'baseline')
    subprocess.run(['git', 'worktree', 'add', '--detach', '-q', base, revision], cwd=ROOT,
                   check=True)
    try:
      runs = {'this tree': [], revision: []}
      for _ in range(rounds):
        runs['this tree'].append(_ratios(ROOT, argv))
        runs[revision].append(_ratios(base, argv))
    finally:
      subprocess.run(['git', 'worktree', 'remove', '--force', base], cwd=ROOT, check=False)
  for name, ratios in runs.items():
    medians = [statistics.median(r[i] for r in ratios) for i in range(len(ratios[0]))]
    print(f'{name}: ' + ', '.join(f'{label} {m:.2f}x' for label, m in zip(labels, medians)))


def _print_bare(substeps, ours, frozen, replayed, same, goal):
  """Prints both bare sides of a ratio and whether the replay redid the same physics."""
  print(f'  bare mj_step x{substeps:<3d}  {frozen * 1e6:8.1f} us   (controls and welds frozen)')
  print(f'  ratio              {ours / frozen:8.2f}x   (goal <= {goal}x)')
  print(f'  bare mj_step x{substeps:<3d}  {replayed * 1e6:8.1f} us   (replaying the same '
        f'substeps; same final qpos: {"yes" if same else "NO"})')
  print(f'  ratio to replay    {ours / replayed:8.2f}x')


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--reps', type=int, default=5)
  parser.add_argument('--steps', type=int, default=400)
  parser.add_argument('--frames', type=int, default=100)
  parser.add_argument('--discs', type=int, default=30, help='discs in the scene (>= 2)')
  parser.add_argument('--baseline', help='git revision to compare, run alternately')
  parser.add_argument('--rounds', type=int, default=3, help='alternations with --baseline')
  parser.add_argument('--cpu', action='store_true',
                      help="time on this process's CPU time instead of the wall clock")
  args = parser.parse_args()
  if args.baseline:
    against_baseline(args.baseline, args.rounds,
                     ['--reps', str(args.reps), '--steps', str(args.steps), '--frames',
                      str(args.frames), '--discs', str(args.discs)]
                     + ['--cpu'] * args.cpu)
    return
  if args.cpu:
    CLOCK[0] = time.process_time
  env_s, bare_s, replay_s, same, substeps, n_obs, n_discs = bench_step(
      args.reps, args.steps, args.discs)
  print(f'control step (2 agents, {n_discs} discs, {n_obs} observables, {substeps} substeps):')
  print(f'  environment step   {env_s * 1e6:8.1f} us')
  _print_bare(substeps, env_s, bare_s, replay_s, same, 1.5)
  loop_s, bare_l, replay_l, same = bench_loop(args.reps, args.steps)
  print('full loop, case B (teacher and learner brains, the experiment\'s Run.step):')
  print(f'  experiment step    {loop_s * 1e6:8.1f} us')
  _print_bare(substeps, loop_s, bare_l, replay_l, same, 2.0)
  recompiled, reused = bench_reset(args.reps, 3)
  print('a later reset of the wall task:')
  print(f'  recompiling (composer) {recompiled * 1e3:6.1f} ms')
  print(f'  reusing the model      {reused * 1e3:6.1f} ms')
  print(f'  speed-up             {recompiled / reused:8.2f}x')
  ours_s, bare_r = bench_render(args.reps, args.frames, 480, 480)
  print('rendering 480x480, top-down camera, same settings:')
  print(f'  project renderer   {1 / ours_s:8.1f} fps')
  print(f'  bare Renderer      {1 / bare_r:8.1f} fps')
  print(f'  ratio              {bare_r / ours_s:8.2f}x of bare   (goal >= 0.9x)')


if __name__ == '__main__':
  main()
