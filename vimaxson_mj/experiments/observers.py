"""What a `experiment.Run` records while it happens, one observer per record.

Each observer reads the run's public state after every control step
(``after_step(run)``) without taking part in it, and gives the `RunResult` fields it
measured (``fields(run)``):

* `DropLog` - every drop: where it fell on the end-to-end line, whether it joined the
  wall, misplaced drops and those that landed linked to an earlier misplaced disc.
* `BrownLearning` - Figures 8-9: the brown goal's 12 Policy weights at each of its
  learning steps once the learner builds.
* `Figure7Networks` - Figure 7: the learner's Sequence and Interaction networks when it
  stops observing.
* `FinalFrame` - the wall's geometry and every disc at the end.
"""

import numpy as np

from vimaxson_mj.world import chain
from vimaxson_mj.experiments import protocol


def _round(x):
  """A coordinate for JSON: a float rounded to 0.1 mm."""
  return round(float(x), 4)


def _points(xy):
  """A list of [x, y] rounded for JSON."""
  return [[_round(a), _round(b)] for a, b in np.reshape(np.asarray(xy, dtype=float), (-1, 2))]


def line_coordinates(run, obj):
  """(along, across) of object `obj` on the end-to-end line: along as a fraction of the
  ends' distance from the green end, across (signed) in agent diameters."""
  ends = run.task.ends_xy(run.env.physics)[::-1]              # green, brown
  xy = run.world.positions(run.env.physics)[obj]
  axis = ends[1] - ends[0]
  along = float((xy - ends[0]) @ axis / (axis @ axis))
  across = float(chain.offsets(xy, ends)[0])
  return along, round(across / (2 * run.task.layout.agent_radius), 3)


def strays(run):
  """Indices of the resting green material discs that are not in the wall."""
  world, v = run.world, run.world.vocabulary
  green = v.sense_type_index('green')
  ok = world.objects.of_kind('material') & (world.types[:world.n_discs] == green)
  ok[run.task.wall] = False
  ok[world.held[world.held >= 0]] = False
  return np.flatnonzero(ok)


def linked(run, discs, of):
  """(len(discs),) bool: which of `discs` are linked (chain.links) to any disc of `of`."""
  xy = run.world.positions(run.env.physics)
  both = np.concatenate([discs, of]).astype(int)
  links = chain.links(xy[both], run.world.radius[both])
  return links[:len(discs), len(discs):].any(axis=1)


def largest_stray_chain(run):
  """The most misplaced green discs linked together now (a runaway chain if large)."""
  found = strays(run)
  if not len(found):
    return 0
  xy = run.world.positions(run.env.physics)[found]
  return max(chain.group_sizes(chain.links(xy, run.world.radius[found])))


class DropLog:
  """Every drop of the run, the wall drops per agent and the misplaced ones."""

  def __init__(self, n_agents):
    """An empty log for `n_agents` agents."""
    self.laid_by = [0] * n_agents
    self.misplaced_drops = 0
    self.attracted_drops = 0
    self.drops = []        # [step, actor, along, offset, joined, coloured-at offset]
    self.misplaced_xy = []
    self._coloured_at = [None] * n_agents

  def after_step(self, run):
    """Logs the step's colour_brown and drop events."""
    world = run.world
    names = world.vocabulary.interactions
    for e in world.events:
      if names[e.interaction] == 'colour_brown':
        self._coloured_at[e.actor] = line_coordinates(run, world.n_discs + e.actor)[1]
    for e in world.events:
      if names[e.interaction] == 'drop':
        self._drop(run, e)

  def _drop(self, run, event):
    """Logs one drop: joined the wall, or misplaced (and maybe next to a stray)."""
    along, off = line_coordinates(run, event.disc)
    joined = bool(event.disc in run.task.wall)
    self.drops.append([run.step_count, event.actor, round(along, 3), round(off, 3),
                       joined, self._coloured_at[event.actor]])
    if joined:
      self.laid_by[event.actor] += 1
      return
    self.misplaced_drops += 1
    self.misplaced_xy.append(run.world.positions(run.env.physics)[event.disc].copy())
    found = strays(run)
    self.attracted_drops += bool(linked(run, found, [event.disc])[found != event.disc].any())

  def fields(self, run):
    """The RunResult fields of the drops."""
    return dict(misplaced_drops=self.misplaced_drops, attracted_drops=self.attracted_drops,
                laid_by=list(self.laid_by), drops=[list(d) for d in self.drops],
                misplaced_xy=_points(self.misplaced_xy))


class BrownLearning:
  """Figures 8-9: the brown goal's 12 weights at each learning step (goal active, brown
  in view) once the learner builds, up to `steps` of them."""

  def __init__(self, learner_index, steps, goal_of):
    """`goal_of(learner)` names the learner's goal that learned to approach brown."""
    self._index, self._steps, self._goal_of = learner_index, steps, goal_of
    self.goal = None
    self.trace = []
    self._named = False

  def after_step(self, run):
    """Names the brown goal when observation ends; appends the weights of a learning step."""
    if run.learner is None or run.phase is not protocol.Phase.BUILD:
      return
    if not self._named:
      self.goal, self._named = self._goal_of(run.learner), True
    active = run.learner.active_goal
    if self.goal is None or active is None or run.learner.nodes.goals[active] != self.goal:
      return
    vocab = run.world.vocabulary         # the layout's, made once
    vision = run.timestep.observation[self._index]['vision']
    if len(self.trace) < self._steps and vision[vocab.vision_slice('brown')].any():
      self.trace.append(run.learner.figure8(self.goal, 'brown'))

  def fields(self, run):
    """The RunResult fields of Figures 8-9."""
    return dict(brown_goal=self.goal,
                brown_trace=np.round(self.trace[:self._steps], 5).tolist())


class Figure7Networks:
  """Figure 7: the learner's Sequence and Interaction networks when it stops observing."""

  def __init__(self):
    """Nothing recorded yet (`record` stays None until observation ends)."""
    self.record = None

  def after_step(self, run):
    """Records the networks in the first step the learner builds."""
    if self.record is not None or run.learner is None or run.phase is not protocol.Phase.BUILD:
      return
    net = run.learner.networks
    self.record = dict(case=run.case, seed=run.seed, steps=run.step_count,
                       demonstrations=run.protocol.demonstrations,
                       sequence=net.sequence.nonzero(), interaction=net.interaction.nonzero())

  def fields(self, run):
    """No RunResult fields (the result already has the networks as text)."""
    return {}


class FinalFrame:
  """The wall and every disc as they are when the result is taken."""

  def after_step(self, run):
    """Nothing to follow: the frame is read at the end."""

  def fields(self, run):
    """The RunResult fields of the wall's geometry and the discs."""
    physics, world, lay = run.env.physics, run.world, run.task.layout
    xy = world.positions(physics)
    ends = run.task.ends_xy(physics)
    wall_xy = xy[run.task.wall]
    final = [[_round(x), _round(y), lay.palette[t] if t < len(lay.palette) else None,
              d.kind] for d, (x, y), t in zip(world.discs, xy, world.types)]
    return dict(
        wall_discs=len(run.task.wall), complete=bool(run.task.complete),
        straightness=chain.straightness(wall_xy, ends, 2 * lay.agent_radius),
        largest_stray_chain=largest_stray_chain(run), wall_xy=_points(wall_xy),
        ends=_points(ends), final_discs=final, arena_half_size=lay.arena_half_size,
        disc_radius=lay.disc_radius, agent_radius=lay.agent_radius)
