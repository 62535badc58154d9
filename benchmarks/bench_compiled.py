"""Compiled-kernel probe: what compiling the senses with numba would give.

Run: pip install numba; python benchmarks/bench_compiled.py [--steps 1500] [--reps 5]
     python benchmarks/bench_compiled.py --profile [--steps 1000]   (numba not needed)

The measurement behind a decision, not a part of the package: numba is not one of its
dependencies. One kernel does the vision path of `world.sensing.Sensing` for the default
layout (no occlusion, linear distance, each half or the whole field): the objects'
positions and the agents' headings read from MuJoCo's arrays, centre distances, bearings,
surface gaps, who sees what (field of view, not itself, not what it holds, not an
inactive agent, not a disc held over it) and the vision sensors. It is run on the states
of a real run (case B, seed 0) beside the project's numpy code, which it must match bit
for bit on every state (gaps, bearings, what is seen and in view, the sensors; the
sensors, gaps and bearings also against the run's own `World.senses`). Printed:
whether it matches; the median time of one call of each side (the same states,
alternating which runs first); numba's import time and the kernel's first compile, which
every new process would pay (the import) or pay once per machine (the compile, when
cached on disk).

`--profile` prints where a control step of the full loop goes (case B, seed 0, CPU time
of the wrapped parts per control step, after 50 warm-up steps): the inputs of what
compiling each part could save, each part's time including what it calls.
"""

import argparse
import collections
import os
import statistics
import subprocess
import sys
import time

import numpy as np

PROFILE_ONLY = '--profile' in sys.argv[1:]
try:
  import numba
except ImportError:  # a clear error before any compute
  if not PROFILE_ONLY:
    sys.exit('bench_compiled.py needs numba (pip install numba); the package does not '
             '(--profile runs without it).')
  numba = None

HALF_FIELD = np.pi / 2


def _njit(f):
  """numba's `njit` (uncached), or `f` itself when only profiling without numba."""
  return f if numba is None else numba.njit(cache=False)(f)


@_njit
def _maximum(a, b):
  """numpy's `maximum` of two floats (NaN wins)."""
  return a if (a >= b or a != a) else b


@_njit
def _minimum(a, b):
  """numpy's `minimum` of two floats (NaN wins)."""
  return a if (a <= b or a != a) else b


@_njit
def vision_kernel(xpos, body_ids, xmat, agent_body_ids, gap_offset, not_self, active,
                  held, types, n_types, sensor_range, per_half, n_discs,
                  vision, gap, bearing, seen, in_view):
  """Fills vision (A, 4T), gap, bearing (A, M), seen, in_view (A, M) as `Sensing` does."""
  n_agents, n_objects = gap.shape
  for a in range(n_agents):
    ab = agent_body_ids[a]
    ax, ay = xpos[body_ids[n_discs + a], 0], xpos[body_ids[n_discs + a], 1]
    c, s = xmat[ab, 0], xmat[ab, 3]
    for j in range(n_objects):
      dx = xpos[body_ids[j], 0] - ax
      dy = xpos[body_ids[j], 1] - ay
      bearing[a, j] = np.arctan2(dy * c - dx * s, dx * c + dy * s)
      gap[a, j] = np.hypot(dx, dy) - gap_offset[a, j]
      in_view[a, j] = abs(bearing[a, j]) <= HALF_FIELD
      seen[a, j] = in_view[a, j] and not_self[a, j]
  for a in range(n_agents):
    if not active[a]:
      for o in range(n_agents):
        seen[o, n_discs + a] = False
        in_view[o, n_discs + a] = False
  for holder in range(n_agents):
    disc = held[holder]
    if disc >= 0:
      for o in range(n_agents):
        if not gap[o, disc] >= 0.0:
          seen[o, disc] = False
      seen[holder, disc] = False
  for a in range(n_agents):
    in_view[a, n_discs + a] = True
  n_bins = n_agents * n_types * 2
  closest = np.full(n_bins, np.inf)
  for a in range(n_agents):
    for j in range(n_objects):
      if seen[a, j]:
        k = (a * n_types + types[j]) * 2 + (1 if bearing[a, j] <= 0 else 0)
        closest[k] = _minimum(closest[k], gap[a, j])
  if not per_half:
    for k in range(0, n_bins, 2):
      both = _minimum(closest[k], closest[k + 1])
      closest[k] = both
      closest[k + 1] = both
  vision[:] = 0.0
  for a in range(n_agents):
    for j in range(n_objects):
      if seen[a, j]:
        k = (a * n_types + types[j]) * 2 + (1 if bearing[a, j] <= 0 else 0)
        if gap[a, j] == closest[k]:
          t, side = k // 2 - a * n_types, k % 2
          activation = _minimum(_maximum(1.0 - gap[a, j] / sensor_range, 0.0), 1.0)
          vision[a, 4 * t + 2 * side] = activation
          vision[a, 4 * t + 2 * side + 1] = _maximum(
              1.0 - abs(bearing[a, j]) / HALF_FIELD, 0.0)


class Compiled:
  """The kernel bound to one run's world: `__call__(physics)` gives the vision path."""

  def __init__(self, world):
    """Binds the arrays the kernel reads once (they do not change within an episode)."""
    sensing, b = world._sensing, world.binding
    self._world, self._sensing = world, sensing
    self._body_ids = np.asarray(b.body_ids, dtype=np.int64)
    self._agent_body_ids = np.asarray(b.agent_body_ids, dtype=np.int64)
    na, m = world.n_agents, world.n_objects
    self._out = (np.zeros((na, 4 * sensing._n_types)), np.zeros((na, m)),
                 np.zeros((na, m)), np.zeros((na, m), bool), np.zeros((na, m), bool))

  def __call__(self, physics):
    """(vision, gap, bearing, seen, in_view) of the current state."""
    s, sensing = self._world.state, self._sensing
    d = physics.data.ptr
    vision_kernel(d.xpos, self._body_ids, d.xmat, self._agent_body_ids,
                  sensing._gap_offset, sensing._not_self, s.active, s.held, s.types,
                  sensing._n_types, sensing._range, sensing._per_half,
                  self._world.n_discs, *self._out)
    return self._out


def numpy_path(world, physics):
  """The project's own code for the same values (`Sensing._compute`'s first half)."""
  from vimaxson_mj.world.senses import synthesis as senses_lib
  sensing, b, s = world._sensing, world.binding, world.state
  nd = world.n_discs
  xy = b.positions(physics)
  heading = b.heading_cos_sin(physics)
  distance, bearing = senses_lib.relative_geometry(xy[nd:], heading, xy)
  gap = distance - sensing._gap_offset
  seen, in_view = sensing._visibility(bearing, gap)
  activation = senses_lib.linear_distance(gap, sensing._range)
  vision = senses_lib.vision(gap, bearing, seen, s.types, sensing._n_types, activation,
                             sensing._per_half)
  return vision, gap, bearing, seen, in_view


@_njit
def _libm(x, y, out):
  """numba's float64 hypot, arctan2, cos, sin and arcsin of `x`, `y` into `out` (5, n)."""
  for i in range(x.size):
    out[0, i] = np.hypot(x[i], y[i])
    out[1, i] = np.arctan2(y[i], x[i])
    out[2, i] = np.cos(x[i])
    out[3, i] = np.sin(y[i])
    out[4, i] = np.arcsin(min(abs(y[i]) / 10.0, 1.0))


def libm_mismatches(n, seed=0):
  """How many of `n` random values each of the five functions numba and numpy round apart."""
  rng = np.random.default_rng(seed)
  x, y = 3.0 * rng.standard_normal(n), 3.0 * rng.standard_normal(n)
  ours = np.empty((5, n))
  _libm(x, y, ours)
  theirs = [np.hypot(x, y), np.arctan2(y, x), np.cos(x), np.sin(y),
            np.arcsin(np.minimum(np.abs(y) / 10.0, 1.0))]
  return [int(np.count_nonzero(o.view(np.int64) != t.view(np.int64)))
          for o, t in zip(ours, theirs)]


def _same(a, b):
  """Bit for bit: the same dtype, shape and bytes."""
  return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def _process_seconds(code):
  """Median wall seconds of 3 new processes running `code`."""
  times = []
  for _ in range(3):
    t = time.perf_counter()
    subprocess.run([sys.executable, '-c', code], check=True)
    times.append(time.perf_counter() - t)
  return statistics.median(times)


def _import_seconds():
  """Wall seconds of `import numba` in a new process, over `import numpy`."""
  return _process_seconds('import numba') - _process_seconds('import numpy')


def profile(steps):
  """CPU microseconds per control step of the full loop's parts (case B, seed 0)."""
  from vimaxson_mj.experiments import wall as experiment
  from vimaxson_mj.environments import stepping
  from vimaxson_mj.environments import suite
  from vimaxson_mj.environments import building
  from vimaxson_mj.brain import agent as agent_lib
  from vimaxson_mj.world import discotech
  from vimaxson_mj.world.senses import sensing
  parts = [  # (owner, function, label), outermost first
      (experiment.Run, 'step', 'Run.step (the full loop)'),
      (suite.Environment, '_control_step', '  environment control step'),
      (stepping, 'physics_step', '    physics.step(10)'),
      (stepping.Updater, 'read', '    reading the observables'),
      (sensing.Sensing, '_compute', '      the senses (computed there)'),
      (building.WallBuilding, 'after_step', "    the task's after_step (the wall search)"),
      (discotech.World, 'apply_actions', '    apply_actions'),
      (agent_lib.Agent, 'act', '  both brains'),
      (experiment.Run, '_after_step', "  the run's observers and checks"),
  ]
  spent = collections.Counter()
  originals = []
  for owner, name, label in parts:
    original = getattr(owner, name)
    originals.append((owner, name, original))

    def timed(*args, _f=original, _label=label, **kwargs):
      t = time.process_time()
      try:
        return _f(*args, **kwargs)
      finally:
        spent[_label] += time.process_time() - t
    setattr(owner, name, timed)
  try:
    run = experiment.Run('B', 0)
    for _ in range(50):
      run.step()
    spent.clear()
    for _ in range(steps):
      run.step()
  finally:
    for owner, name, original in originals:
      setattr(owner, name, original)
  return {label: spent[label] / steps * 1e6 for _, _, label in parts}


def main():
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--steps', type=int, default=1500, help='control steps of the run')
  parser.add_argument('--reps', type=int, default=5, help='timed passes over the states')
  parser.add_argument('--closest', choices=['each-half', 'whole-field'], default=None,
                      help="vision's closest rule (default: the experiment's)")
  parser.add_argument('--profile', action='store_true',
                      help="where the full loop's control step goes (numba not needed)")
  args = parser.parse_args()
  if args.steps < 1 or args.reps < 1:
    parser.error('--steps and --reps must be >= 1')
  import vimaxson_mj  # noqa: F401  (GL backend before dm_control)
  if args.profile:
    print(f'CPU time per control step, case B seed 0, {args.steps} steps '
          f'(load {os.getloadavg()[0]:.1f}):')
    for label, us in profile(args.steps).items():
      print(f'  {label:44s} {us:7.1f} us')
    return
  from vimaxson_mj.experiments import wall as experiment
  settings = {} if args.closest is None else {'closest': args.closest}
  run = experiment.Run('B', 0, experiment.Settings(**settings))
  world, physics = run.world, run.env.physics
  compiled = Compiled(world)
  t = time.perf_counter()
  compiled(physics)
  first_call = time.perf_counter() - t
  states, mismatches = [], 0
  for _ in range(args.steps):
    run.step()
    states.append(run.env.physics.get_state().copy())
    ours, theirs = compiled(physics), numpy_path(world, physics)
    # The project's own senses of this state too (its vision, gaps and bearings).
    senses = world.senses(physics)
    mismatches += not (all(_same(x, y) for x, y in zip(ours, theirs))
                       and all(_same(x, y) for x, y in
                               zip(ours, (senses.vision, senses.gap, senses.bearing))))
  print(f'states compared: {len(states)} (case B seed 0, closest='
        f'{world.layout.closest}); bit-identical on all: {"yes" if not mismatches else "no"}'
        f' ({mismatches} differ)')
  # Time each side over the same states; the world's logical state is the last step's.
  sides = {'numpy': lambda: numpy_path(world, physics), 'numba': lambda: compiled(physics)}
  per_call = {name: [] for name in sides}
  for rep in range(args.reps):
    order = list(sides) if rep % 2 == 0 else list(reversed(sides))
    for name in order:
      total = 0.0
      for state in states:
        physics.set_state(state)
        physics.forward()
        t = time.process_time()
        sides[name]()
        total += time.process_time() - t
      per_call[name].append(total / len(states) * 1e6)
  numpy_us, numba_us = (statistics.median(per_call[k]) for k in ('numpy', 'numba'))
  print(f'one call, median of {args.reps} passes (CPU time):')
  print(f'  numpy (the project)  {numpy_us:7.1f} us')
  print(f'  numba kernel         {numba_us:7.1f} us   ({numpy_us / numba_us:.1f}x faster,'
        f' {numpy_us - numba_us:.1f} us saved a control step)')
  print(f'first call (JIT compile, uncached): {first_call:.2f} s')
  names = ('hypot', 'arctan2', 'cos', 'sin', 'arcsin')
  differ = libm_mismatches(10**6)
  print('numba vs numpy on 10^6 random float64 values, bits that differ: '
        + ', '.join(f'{n} {d}' for n, d in zip(names, differ)))
  print(f'import numba in a new process: {_import_seconds():.2f} s over import numpy')


if __name__ == '__main__':
  main()
