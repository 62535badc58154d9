"""Step-by-step traces of the drops that join the wall: how each agent approached the tip.

Run: python -m tasks.drop_trace [--case C] [--seed 0] [--runs 10] [--json PATH]
     [the learning and vision flags of tasks.diagnostics]

For every wall drop it keeps the dropping agent's last `LOOK_BACK` control steps (the
tip's bearing from its heading, its net turn and forward move, its distance from the tip
and offset from the end-to-end line, in agent diameters, and whether the Policy or the
innate wander moved it) and its path since it coloured its disc brown. It prints, per
case and half of the wall (near green, near brown): the RMS offset of the dropped discs,
the share more than half a diameter off the line, the share dropped against a disc other
than the tip, the share following a tip already half a diameter off, the mean forward
move over the last 20 steps and the share of the brown-to-drop path spent wandering.
A diagnostic of the replication report's Figure 10 row (docs/replication.md).
"""

import collections
import json

import numpy as np

from tasks import diagnostics
from vimaxson_mj.experiments import wall as experiment

#: Control steps before a drop that are kept.
LOOK_BACK = 40


def _angle(v, u):
  """Signed angle (degrees) of 2-vector `v` against unit vector `u`."""
  return float(np.degrees(np.arctan2(u[0] * v[1] - u[1] * v[0], u @ v)))


class DropTrace:
  """Watches a run (`on_step`) and records each wall drop with its approach."""

  def __init__(self, run):
    """Empty records for the agents of `run`."""
    self.drops = []
    self._hist = [collections.deque(maxlen=LOOK_BACK) for _ in run.commands]
    self._path = [[] for _ in run.commands]
    self._wall = np.zeros(0, dtype=int)

  def on_step(self, run):
    """Keeps each agent's step; records the step's wall drops."""
    physics, world = run.env.physics, run.world
    nd = world.n_discs
    xy, headings = world.positions(physics), world.headings(physics)
    brown, green = run.task.ends_xy(physics)
    u = (brown - green) / np.linalg.norm(brown - green)
    normal = np.array([-u[1], u[0]])
    diameter = 2 * world.radius[nd]
    tip = self._wall[-1] if len(self._wall) else run.task.ends[1]
    for a, c in enumerate(run.commands):
      if c is None:
        continue
      p, h = xy[nd + a], headings[a]
      hv = np.array([np.cos(h), np.sin(h)])
      agent = run.agents[a]
      step = dict(bearing=_angle(xy[tip] - p, hv), turn=float(c[0] - c[1]),
                  forward=float(c[2] + 0.1 * (c[0] + c[1])),
                  to_tip=float(np.linalg.norm(xy[tip] - p) / diameter),
                  offset=float((p - green) @ normal / diameter),
                  along=float((p - green) @ u / diameter), heading=_angle(hv, -u),
                  source=getattr(agent, 'motion_source', None))
      self._hist[a].append(step)
      self._path[a].append(step['source'])
    names = world.vocabulary.interactions
    for e in world.events:
      name = names[e.interaction]
      if name == 'colour_brown':
        self._path[e.actor] = []
      elif name == 'drop' and e.disc in run.task.wall:
        d = xy[e.disc]
        others = np.delete(np.arange(nd), e.disc)
        touched = others[np.argmin(np.linalg.norm(xy[others] - d, axis=1))]
        self.drops.append(dict(
            actor=int(e.actor), step=run.step_count, touched_tip=bool(touched == tip),
            tip_is_green=bool(tip == run.task.ends[1]),
            offset=float((d - green) @ normal / diameter),
            tip_offset=float((xy[tip] - green) @ normal / diameter),
            along=float((d - green) @ u / np.linalg.norm(brown - green)),
            wander_share=(float(np.mean([s == 'wander' for s in self._path[e.actor]]))
                          if self._path[e.actor] else 0.0),
            steps=list(self._hist[e.actor])))
    self._wall = np.array(run.task.wall)


def summary(drops):
  """{half: figures} of `drops` (module docstring), halves 'green' and 'brown'."""
  out = {}
  for half in ('green', 'brown'):
    ds = [d for d in drops if (d['along'] < 0.5) == (half == 'green')]
    if not ds:
      continue
    off = np.abs([d['offset'] for d in ds])
    out[half] = dict(
        drops=len(ds), rms=float(np.sqrt(np.mean(off ** 2))),
        beyond_half=float(np.mean(off > 0.5)),
        not_tip=float(np.mean([not d['touched_tip'] for d in ds])),
        after_off_tip=float(np.mean([abs(d['tip_offset']) > 0.5 for d in ds])),
        forward=float(np.mean([np.mean([s['forward'] for s in d['steps'][-20:]])
                               for d in ds if d['steps']])),
        wander=float(np.mean([d['wander_share'] for d in ds])))
  return out


def trace(case, seeds, settings):
  """The wall drops of `case` over `seeds` (each with its seed)."""
  drops = []
  for seed in seeds:
    run = experiment.Run(case, seed, settings)
    t = DropTrace(run)
    run.run(on_step=t.on_step)
    drops += [dict(d, seed=seed, case=case) for d in t.drops]
  return drops


def main(argv=None):
  """Parses the flags, traces the seeds of each case, prints one line a case and half."""
  p = diagnostics.parser('python -m tasks.drop_trace', __doc__)
  diagnostics.add_case_flag(p, 'C')
  p.add_argument('--json', metavar='PATH', help='write every drop and its steps here')
  args, settings = diagnostics.parse(p, argv)
  cases, seeds = diagnostics.cases_and_seeds(p, args)
  print('case half drops rms >0.5 not-tip after-off-tip forward wander')
  everything = []
  for case in cases:
    drops = trace(case, seeds, settings)
    everything += drops
    for half, s in summary(drops).items():
      print(case, half, s['drops'], f"{s['rms']:.2f}", f"{s['beyond_half']:.2f}",
            f"{s['not_tip']:.2f}", f"{s['after_off_tip']:.2f}", f"{s['forward']:.2f}",
            f"{s['wander']:.2f}", flush=True)
  if args.json:
    with open(args.json, 'w') as f:
      json.dump(everything, f)


if __name__ == '__main__':
  main()
