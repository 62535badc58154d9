"""How each drop meets the wall's tip: the geometry that makes a wall zigzag or drift.

Run: python -m tasks.drop_geometry [--case A] [--seed 0] [--runs 10]
     [--preset earlier-learning] [--set FIELD=VALUE ...]

For every drop that joins the wall it records the *contact angle* (the direction from
the disc it was dropped against to the dropped disc, against the end-to-end line's
direction from green to brown: 0 degrees extends the line, +-90 lays the disc beside
its neighbour), the dropping agent's heading against the line's direction from brown to
green (the way it travels to the tip: 0 degrees is along the line), and how many
of the 20 control steps before the drop had both turns at the 4-degree cap (the two
half-fields' nearest green discs pulling equally). It prints one line per case: the
mean absolute contact angle and heading, the share of drops whose contact angle has the
opposite sign of the agent's previous wall drop (1 for a strict zigzag, 0 for a steady
drift to one side), the share of capped steps and the walls' straightness. A diagnostic
of the replication report's Figure 10 row (docs/replication.md).
"""

import collections

import numpy as np

from tasks import diagnostics
from vimaxson_mj.experiments import wall as experiment

#: Control steps before a drop whose commands are looked at.
LOOK_BACK = 20
#: A turn command at least this large (degrees) is at the 4-degree cap.
CAPPED = 3.99


def _angle(v, u):
  """Signed angle (degrees) of 2-vector `v` against unit vector `u`."""
  return float(np.degrees(np.arctan2(u[0] * v[1] - u[1] * v[0], u @ v)))


class DropGeometry:
  """Watches a run (`on_step`) and records the geometry of each drop that joins the wall."""

  def __init__(self, run):
    """Empty records for the agents of `run`."""
    self.drops = []           # (actor, contact angle, heading, capped share)
    self._capped = [collections.deque(maxlen=LOOK_BACK) for _ in run.commands]

  def on_step(self, run):
    """Keeps the last commands' caps; records the step's wall drops."""
    for capped, c in zip(self._capped, run.commands):
      capped.append(c is not None and min(c[0], c[1]) >= CAPPED)
    names = run.world.vocabulary.interactions
    for e in run.world.events:
      if names[e.interaction] == 'drop' and e.disc in run.task.wall:
        self._record(run, e.actor, e.disc)

  def _record(self, run, actor, disc):
    """Appends the contact angle, heading and capped share of `actor`'s drop of `disc`."""
    physics = run.env.physics
    xy = run.world.positions(physics)[:run.world.n_discs]
    brown, green = run.task.ends_xy(physics)
    u = (brown - green) / np.linalg.norm(brown - green)
    others = np.delete(np.arange(len(xy)), disc)
    touched = others[np.argmin(np.linalg.norm(xy[others] - xy[disc], axis=1))]
    h = run.world.headings(physics)[actor]
    self.drops.append((actor, _angle(xy[disc] - xy[touched], u),
                       _angle(np.array([np.cos(h), np.sin(h)]), -u),
                       float(np.mean(self._capped[actor])) if self._capped[actor] else 0.0))


def alternation(angles):
  """Share of consecutive contact angles with opposite signs (nan for fewer than two)."""
  signs = np.sign(angles)
  if len(signs) < 2:
    return float('nan')
  return float(np.mean(signs[1:] != signs[:-1]))


def measure(case, seeds, settings):
  """(drops [(actor, contact, heading, capped)], alternations, straightness) of the runs."""
  drops, alternations, straightness = [], [], []
  for seed in seeds:
    run = experiment.Run(case, seed, settings)
    geometry = DropGeometry(run)
    result = run.run(on_step=geometry.on_step)
    drops += geometry.drops
    for actor in {d[0] for d in geometry.drops}:
      alternations.append(alternation([d[1] for d in geometry.drops if d[0] == actor]))
    if result.straightness is not None:
      straightness.append(result.straightness)
  return drops, alternations, straightness


def main(argv=None):
  """Parses the flags, runs the seeds of each case, prints one line a case."""
  p = diagnostics.parser('python -m tasks.drop_geometry', __doc__)
  diagnostics.add_case_flag(p, 'A')
  args, settings = diagnostics.parse(p, argv)
  cases, seeds = diagnostics.cases_and_seeds(p, args)
  print('case wall-drops |contact angle| |heading| alternation capped straightness')
  for case in cases:
    drops, alt, straight = measure(case, seeds, settings)
    d = np.array([x[1:] for x in drops]).reshape(-1, 3)
    print(case, len(d), f'{np.mean(np.abs(d[:, 0])):.0f}', f'{np.mean(np.abs(d[:, 1])):.0f}',
          f'{np.nanmean(alt):.2f}', f'{np.mean(d[:, 2]):.2f}', f'{np.mean(straight):.2f}',
          flush=True)


if __name__ == '__main__':
  main()
