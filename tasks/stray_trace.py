"""Why a wall is not completed: what the eyes read at each brown bump, when the brown end
was shut in, and where each agent spent its steps.

Run: python -m tasks.stray_trace [--case all] [--seed 0] [--runs 5]
     [--scenario stray-green|stray-green-band|default] [--conjunctive all]
     [--set untaught_conjunction=holding] [--max-steps N] [--json PATH]
     [the learning and vision flags of tasks.diagnostics]

At each ``colour_brown`` (an agent's disc bumped brown: it now holds brown and its goal
approaches green) it notes which green disc is closest in the agent's 180-degree field
(what the whole-field eyes read): the green end, a disc of the wall (laid in the corridor
between the ends), an earlier misplaced drop, the stray green disc of a stray scenario,
another green disc (a wall disc pushed out of the corridor), or none in view. Every
`ENCLOSED_EVERY` steps it checks whether the brown end is shut in: no disc of the
material's size could touch it without overlapping another (`free_degrees`); a red
carrier can then never bump brown again. It prints one line a run (time to build,
misplaced drops, wall discs, red discs left, the step brown was shut in, the eyes' counts,
what each disc coloured green was before (held red: the red carrier's bump of section
6.1; held brown: the wall's step), each agent's three commonest detection state and
motion source) and the eyes' and colourings' counts of each case; ``--json`` also keeps
the eyes' readings in order (a record headed by its command, commit, date and platform), the agent's bearing from brown at each brown bump (degrees
off the wall's axis past brown) and where each misplaced drop lay. A diagnostic of the
conjunctive study (docs/studies/conjunctive.md).
"""

import collections
import dataclasses
import json

import numpy as np

from tasks import diagnostics
from tasks import wall as wall_cli
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.infra import command
from vimaxson_mj.infra import outputs
from vimaxson_mj.infra import provenance
from vimaxson_mj.reporting import stats

#: How often (control steps) the brown end is checked for being shut in.
ENCLOSED_EVERY = 100
#: Directions round the end tried by `free_degrees`.
DIRECTIONS = 120
#: What the closest green in view can be (`GreenSeen.kind`).
KINDS = ('end', 'wall', 'misplaced', 'stray', 'other', 'none in view')


def free_degrees(world, xy, disc, radius, ignore=()):
  """Degrees of the directions round `disc` in which a disc of `radius` could touch it
  without overlapping any other disc (those in `ignore`, e.g. held ones, aside)."""
  n = world.n_discs
  others = np.array([i for i in range(n) if i != disc and i not in set(ignore)], dtype=int)
  angles = np.linspace(0.0, 2 * np.pi, DIRECTIONS, endpoint=False)
  ring = xy[disc] + (world.radius[disc] + radius) * np.stack([np.cos(angles),
                                                               np.sin(angles)], axis=1)
  gaps = (np.linalg.norm(ring[:, None] - xy[others][None], axis=2)
          - world.radius[others][None] - radius)
  return float(np.sum((gaps >= -1e-3).all(axis=1)) * 360.0 / DIRECTIONS)


def closest_in_view(xy, heading, agent_xy, candidates):
  """The candidate disc closest to the agent in its 180-degree field, or None."""
  ahead = np.array([np.cos(heading), np.sin(heading)])
  seen = [i for i in candidates if (xy[i] - agent_xy) @ ahead > 0]
  if not seen:
    return None
  return min(seen, key=lambda i: np.linalg.norm(xy[i] - agent_xy))


class StrayTrace:
  """Watches a run (`on_step`): the eyes at each brown bump, the end shut in, the states."""

  def __init__(self, run):
    """Empty records for `run`."""
    world = run.world
    self._green = world.vocabulary.sense_type_index('green')
    self._brown_end, self._green_end = run.task.ends
    material = world.objects.of_kind('material')[:world.n_discs]
    self._radius = float(world.radius[np.flatnonzero(material)].max())
    self._misplaced = set()
    self._stray = set(np.flatnonzero(world.movable & (world.types[:world.n_discs]
                                                      == self._green)).tolist())
    self.misplaced_xy = []
    self.brown_bearings = []
    self.eyes_order = []
    self._held_colour = [None] * len(run.commands)
    self.eyes = collections.Counter()
    self.greened = collections.Counter()
    self.states = [collections.Counter() for _ in run.commands]
    self.enclosed_at = None

  def on_step(self, run):
    """Records this step's states, brown bumps and drops, and checks the brown end."""
    for k, agent in enumerate(run.agents):
      if agent is not None:
        self.states[k][(agent.nodes.detection[agent.own_detection],
                        agent.motion_source)] += 1
    world, names = run.world, run.world.vocabulary.interactions
    for e in world.events:
      name = names[e.interaction]
      if name == 'colour_brown':
        self.eyes_order.append(self.kind(run, e.actor))
        self.eyes[self.eyes_order[-1]] += 1
        self.brown_bearings.append(self.bearing(run, e.actor))
      elif name == 'colour_green':
        self.greened[self._held_colour[e.actor]] += 1
      elif name == 'drop' and e.disc not in run.task.wall:
        self._misplaced.add(int(e.disc))
        xy = world.positions(run.env.physics)[e.disc]
        self.misplaced_xy.append((round(float(xy[0]), 3), round(float(xy[1]), 3)))
    self._held_colour = [None if d < 0 else world.vocabulary.sense_types[world.types[d]]
                         for d in world.held.tolist()]
    if self.enclosed_at is None and run.step_count % ENCLOSED_EVERY == 0:
      xy = world.positions(run.env.physics)
      if free_degrees(world, xy, self._brown_end, self._radius, world.held.tolist()) == 0:
        self.enclosed_at = run.step_count

  def kind(self, run, actor):
    """What the closest green in `actor`'s field is (one of `KINDS`)."""
    world, physics = run.world, run.env.physics
    xy = world.positions(physics)
    greens = [i for i in range(world.n_discs)
              if world.types[i] == self._green and i not in world.held.tolist()]
    i = closest_in_view(xy, world.headings(physics)[actor], xy[world.n_discs + actor],
                        greens)
    if i is None:
      return 'none in view'
    if i == self._green_end:
      return 'end'
    if i in run.task.wall:
      return 'wall'
    if i in self._misplaced:
      return 'misplaced'
    if i in self._stray:
      return 'stray'
    return 'other'

  def bearing(self, run, actor):
    """Degrees off the wall's axis past brown (green end to brown, on) at which `actor`
    stands from brown: 0 straight behind brown, 180 on the green end's side."""
    xy = run.world.positions(run.env.physics)
    brown = xy[self._brown_end]
    axis, to_agent = brown - xy[self._green_end], xy[run.world.n_discs + actor] - brown
    cos = axis @ to_agent / (np.linalg.norm(axis) * np.linalg.norm(to_agent))
    return round(float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))), 1)

  def top_states(self, k, n=3):
    """Agent `k`'s `n` commonest (detection state, motion source) with their shares."""
    total = sum(self.states[k].values())
    return [(d, m, c / total) for (d, m), c in self.states[k].most_common(n)] if total else []


def trace(case, seed, settings):
  """One run of `case` and `seed` traced: a dict of its figures."""
  run = experiment.Run(case, seed, settings)
  t = StrayTrace(run)
  result = run.run(on_step=t.on_step)
  world = run.world
  red = world.vocabulary.sense_type_index('red')
  return dict(case=case, seed=seed, steps=result.steps, steps_run=result.steps_run,
              misplaced=result.misplaced_drops, wall_discs=int(len(run.task.wall)),
              red_left=int(np.sum(world.movable & (world.types[:world.n_discs] == red))),
              enclosed_at=t.enclosed_at, eyes=dict(t.eyes), greened=dict(t.greened),
              misplaced_xy=t.misplaced_xy, brown_bearings=t.brown_bearings,
              eyes_order=t.eyes_order,
              states=[t.top_states(k) for k in range(len(run.commands))])


def line(r):
  """One printed line of a traced run."""
  states = ' | '.join(', '.join(f'{d}/{m} {s:.0%}' for d, m, s in agent)
                      for agent in r['states'])
  return (f"{r['case']}{r['seed']}: steps {r['steps']} of {r['steps_run']}, misplaced "
          f"{r['misplaced']}, wall {r['wall_discs']}, red left {r['red_left']}, brown shut "
          f"in at {r['enclosed_at']}; eyes at colour_brown {r['eyes']}; coloured green "
          f"holding {r['greened']}; {states}")


def summary(runs):
  """One case's line: complete walls, mean steps of those, misplaced drops (mean, 95% t
  interval), brown shut in, and what the eyes read and each green disc was held as."""
  eyes, greened = collections.Counter(), collections.Counter()
  for r in runs:
    eyes.update(r['eyes'])
    greened.update(r['greened'])
  steps = [r['steps'] for r in runs]
  done = stats.finished(steps)
  m, lo, hi = stats.mean_ci([r['misplaced'] for r in runs])
  shut = sum(r['enclosed_at'] is not None for r in runs)
  interval = '' if np.isnan(lo) else f' ({lo:.1f}-{hi:.1f})'
  return (f"{runs[0]['case']}: complete {len(done)}/{len(runs)}, mean steps "
          f"{stats.fmt(stats.mean(steps))}, misplaced drops {m:.1f}{interval}, "
          f"brown shut in {shut}/{len(runs)}; eyes at colour_brown {dict(eyes)}; coloured "
          f"green holding {dict(greened)}")


def main(argv=None):
  """Parses the flags, traces each case's seeds, prints a line a run and the totals."""
  p = diagnostics.parser('python -m tasks.stray_trace', __doc__)
  p.set_defaults(runs=5)
  diagnostics.add_case_flag(p, 'all')
  p.add_argument('--scenario', default='stray-green', choices=experiment.SCENARIOS,
                 help="the scene: 'stray-green' (a green disc 0.45 m south of brown), "
                      "'stray-green-band' (one on the axis in the middle of the red band) or "
                      "'default' (default %(default)s)")
  p.add_argument('--conjunctive', default='all', choices=experiment.CONJUNCTIVE,
                 help='conjunctive detection for none, the learner or all (default %(default)s)')
  p.add_argument('--max-steps', type=wall_cli._positive('--max-steps'),
                 default=experiment.Settings.max_steps, help='step budget of a run')
  p.add_argument('--json', metavar='PATH', help='write every run traced here')
  args, settings = diagnostics.parse(
      p, argv, lambda a: [f'scenario={a.scenario}', f'conjunctive={a.conjunctive}',
                          f'max_steps={a.max_steps}'])
  cases, seeds = diagnostics.cases_and_seeds(p, args)
  started = provenance.stamp(command.line('python -m tasks.stray_trace', argv))
  runs = []
  for case in cases:
    traced = []
    for seed in seeds:
      traced.append(trace(case, seed, settings))
      print(line(traced[-1]), flush=True)
    print(summary(traced), flush=True)
    runs += traced
  if args.json:
    with outputs.atomic(args.json, what='--json') as f:
      json.dump({**started, 'settings': dataclasses.asdict(settings), 'runs': runs}, f)
      f.write('\n')


if __name__ == '__main__':
  main()
