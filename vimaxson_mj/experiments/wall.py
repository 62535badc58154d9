"""The wall-building experiment of section 5: cases A, B and C, one run at a time.

Protocol (docs/model.md, "The experiment"):

* **A** - the teacher alone builds the wall with its hand-set networks.
* **B** - the learner follows the teacher and observes one pass (until the teacher's
  drop); then its follow-the-teacher network and sequence learning are switched off and
  its Policy Network on (``imitate``), and both build until the wall is done.
* **C** - as B, but when the observed pass ends the teacher is removed and the learner
  finishes the wall alone.

A physical follower cannot always keep the teacher in view; with
``Settings.repeat_demonstration`` (an experimenter's oracle, off by default) a pass the
learner did not see whole is shown again (`protocol`: the phase machine and its reading of "seen whole").
``RunResult.demonstrations`` counts the passes shown; ``figure7_first_pass`` says
whether the first pass alone gave the Figure 7 table of docs/model.md.

Time to build counts control steps from the episode's start until the wall is complete:
its discs join the green end to the brown one (`chain.Wall`), or, with
``Settings.wall_length``, until it holds that many discs (short runs). The run also
measures the wall's geometry (straightness, chain order), misplaced drops (a drop that
did not join the wall), how many of them landed linked to an earlier misplaced disc (a
stray chain growing: section 6.1's second failure feeding itself), and the wall drops of
each agent, through `observers`. A `Run` owns one environment and the brains;
`Run.step` advances one control step, so a recorder (``tasks.wall``'s video) can watch
between steps without taking part in them.

Model choices: every field of `Settings` that a lower layer also has takes that layer's
default (`brain.agent.Params`, `layout.Layout`, `PhysicsParams`), so each is written once
and the model is the default everywhere: the eyes read the one closest object of a colour
in the whole field, exploration noise goes on all three motion outputs alike, centred on
zero, the learner's Policy learns bilaterally with scaled turns (docs/replication.md,
docs/model.md "Goal learning"), the teacher has no forward drive
(``teacher_forward``, measured both ways in ``tasks/studies/teacher.toml``). The earlier
choices are named presets (`presets.PRESETS`: 'earlier-learning', 'earlier-vision',
'earlier'), not flags.
"""

import dataclasses
from typing import Optional

import numpy as np

from vimaxson_mj import brain
from vimaxson_mj.world import chain
from vimaxson_mj.world import drives as drives_lib
from vimaxson_mj.experiments import exhaustion
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.experiments import observers
from vimaxson_mj.world import physics_params
from vimaxson_mj.world.physics_params import PhysicsParams
from vimaxson_mj.experiments import protocol as protocol_lib
from vimaxson_mj.experiments import records
from vimaxson_mj.environments import suite

CASES = ('A', 'B', 'C')
#: Which agents detect conjunctively (Settings.conjunctive).
CONJUNCTIVE = ('none', 'learner', 'all')
#: The scenes (`scene_layout`): 'stray-green' puts one loose green disc `STRAY_GAP` south
#: of brown (section 6.1's stray, where a holder of brown at brown faces it);
#: 'stray-green-band' puts it on the wall's axis deep in the red band (`band_stray_xy`),
#: on the red carriers' way to brown but behind a holder of brown that came from the band.
SCENARIOS = ('default', 'stray-green', 'stray-green-band')
#: How far (m) south of brown 'stray-green' lays its stray disc.
STRAY_GAP = 0.45
#: Arenas (wall_layout arguments). 'north-south' (default): the ends on a north-south
#: line, red discs in a band behind the brown end, agents anywhere in the south. 'east-west': the ends
#: near the north wall, red discs and agents anywhere outside the corridor (the arena of
#: the project's earlier releases).
ARENAS = {
    'north-south': {},
    # The same with the red discs across the whole south (the previous release's default).
    'north-south-wide': dict(material_region=layout_lib.WALL_AGENT_REGION),
    'east-west': dict(brown=(-0.9, 1.2), green=(0.9, 1.2), material_region=None,
                      agent_region=None),
    # A 2.4 m square with the north-south plan, ends 0.8 m apart (3 discs at least): for
    # tests and quick looks; give it n_red of about 8-12.
    'small': dict(arena_half_size=1.2, brown=(0.0, -0.2), green=(0.0, 0.6),
                  material_region=(-1.1, -1.1, 1.1, -0.55), agent_region=None),
}
TEACHER, LEARNER = 0, 1
#: The learner starts this far (m) behind the teacher, facing the same way, so that it
#: watches the teacher's first pass from the first step (Figure 7's opening shot).
LEARNER_START_BEHIND = 0.6

#: docs/model.md's table: event -> (Sequence row, Interaction pair, valued colour).
FIGURE7 = (
    ('pick_up', 'Null', ('Touching_Red', 'Pick_Up'), 'red'),
    ('colour_brown', 'Holding_Red', ('Carry_Bump_Brown', 'Colour_Brown'), 'brown'),
    ('colour_green', 'Holding_Brown', ('Carry_Bump_Green', 'Colour_Green'), 'green'),
    ('drop', 'Carry_Bump_Green', ('Holding_Green', 'Drop'), 'green'),
)
FIGURE8_STEPS = 1800  # learning steps of the brown goal that Figures 8 and 9 span
#: Red discs in the default (complete-wall) arena: a complete wall takes at least 8 of
#: them, in practice 15-25 (two staggered rows near the brown end).
WALL_RED = 32


#: The longest run (control steps): 500 times the paper's mean time to build, 14 hours of
#: simulated time; a run's records grow with it.
MAX_STEPS = 5_000_000


@dataclasses.dataclass(frozen=True)
class Settings:
  """Everything a run depends on besides its case and seed."""

  wall_length: Optional[int] = None   # None: a complete wall (the ends joined)
  max_steps: int = 40000
  n_red: Optional[int] = None    # default: WALL_RED; 4 per disc + 4 with wall_length
  scenario: str = 'default'
  arena: str = 'north-south'
  n_unused_goals: int = 8
  #: The experimenter's oracle (off by default): show the pass again when the learner
  #: did not see it whole (judged against the teacher's ground-truth events).
  repeat_demonstration: bool = False
  #: Exploration noise (brain.agent.Params): which motion outputs get it, and how much
  #: (learner; the teacher keeps brain.agent.TEACHER_NOISE under the same rule).
  exploration: str = brain.agent.Params.exploration
  learner_noise: float = brain.agent.Params.noise
  #: The noise centred on zero (brain.innate.exploration): it chooses the credited output as
  #: U(0, 1) does but does not push the body forward. Both agents.
  noise_centred: bool = brain.agent.Params.noise_centred
  #: The teacher's hand-set Policy: with Move_Forward approach weights, or turning only.
  teacher_forward: bool = False
  #: The innate turn away from a wall felt in front (brain.innate.wall_reflex), both agents.
  wall_reflex: bool = brain.agent.Params.wall_reflex
  #: How turn activations above 1 meet the 4-degree cap (brain.adapter), both agents:
  #: scaled by the larger (the model), or each clipped (preset 'earlier-learning';
  #: docs/model.md, "Goal learning").
  turn_saturation: str = brain.agent.Params.turn_saturation
  #: Bilateral Policy learning for the learner (brain.agent.Params.bilateral): measured
  #: both ways, docs/model.md, "Goal learning".
  bilateral: bool = brain.agent.Params.bilateral
  #: The learner's value-gated Policy (brain.agent.Params.value_gated): a goal's
  #: connections carry only from the sensors it values. Measured both ways in earlier
  #: releases (their records are in git's history).
  value_gated: bool = brain.agent.Params.value_gated
  #: What the body feels as a wall (layout.FELT_WALLS): the reach walls only ('reach') or
  #: also the discs it cannot push ('immovable'); the wall reflex turns away from both.
  felt_walls: str = layout_lib.Layout.felt_walls
  #: Whether a nearer object hides what lies behind it from vision (layout.Layout.occlusion).
  occlusion: bool = layout_lib.Layout.occlusion
  #: How vision reads distance (layout.DISTANCE_SENSES).
  distance_sense: str = layout_lib.Layout.distance_sense
  #: Which closest object a vision sensor pair reads (layout.CLOSEST): the one closest
  #: of a colour in the whole field (the model), or in each half (preset 'earlier-vision').
  closest: str = layout_lib.Layout.closest
  #: Conjunctive detection (section 6.2): for no agent, the learner only, or all agents.
  conjunctive: str = 'none'
  #: What an agent acts on in a conjunction nothing was taught to (brain.innate.untaught), both
  #: agents: 'nothing' (it wanders) or 'holding' (the Holding_Y state it replaced).
  untaught_conjunction: str = brain.agent.Params.untaught_conjunction
  physics_params: PhysicsParams = PhysicsParams()
  #: None: the wall scene, drives off (section 5). A drives.DriveParams: the survival
  #: wall (food and water scattered as in `layout.wall_survival_layout`, the drives on
  #: with these rates) and a teacher with `brain.teacher.SURVIVAL_NEEDS`.
  drives: Optional[drives_lib.DriveParams] = None

  def __post_init__(self):
    if self.wall_length is not None and self.wall_length < 1:
      raise ValueError(f'wall_length must be >= 1 (or None: a complete wall), got '
                       f'{self.wall_length}')
    if not 1 <= self.max_steps <= MAX_STEPS:
      raise ValueError(f'max_steps must be from 1 to {MAX_STEPS}, got {self.max_steps}')
    brain.adapter.check_saturation(self.turn_saturation)
    layout_lib.check_choice('felt_walls', self.felt_walls, layout_lib.FELT_WALLS)
    derived = self.n_red is None and self.wall_length is not None
    if self.n_red is None:
      object.__setattr__(self, 'n_red', derived_n_red(self.wall_length))
    if self.n_red < 0:
      raise ValueError(f'n_red must be >= 0, got {self.n_red}')
    if self.n_unused_goals < 0:
      raise ValueError(f'n_unused_goals must be >= 0, got {self.n_unused_goals}')
    if self.scenario not in SCENARIOS:
      raise ValueError(f'unknown scenario {self.scenario!r}: valid are {list(SCENARIOS)}')
    if self.arena not in ARENAS:
      raise ValueError(f'unknown arena {self.arena!r}: valid are {list(ARENAS)}')
    brain.agent.explored_outputs(self.exploration)
    if self.conjunctive not in CONJUNCTIVE:
      raise ValueError(f'unknown conjunctive {self.conjunctive!r}: valid are '
                       f'{list(CONJUNCTIVE)}')
    brain.innate.untaught.check_untaught(self.untaught_conjunction)
    if self.drives is not None and not isinstance(self.drives, drives_lib.DriveParams):
      raise ValueError(f'drives must be None or a drives.DriveParams, got '
                       f'{type(self.drives).__name__}')
    if not 0 <= self.learner_noise < float('inf'):
      raise ValueError(f'learner_noise must be >= 0 and finite, got {self.learner_noise}')
    try:
      lay = scene_layout(self, 1)
      if self.physics_params.disc_radius is not None:     # as the scene will build it
        lay = dataclasses.replace(lay, disc_radius=self.physics_params.disc_radius)
      layout_lib.check_wall(lay, self.wall_length)
    except ValueError as e:
      if not derived:
        raise
      raise ValueError(f'wall_length {self.wall_length} brings {self.n_red} red discs (4 '
                       f'per wall disc + 4; set n_red to choose): {e}') from None


  def replace(self, **changes):
    """These settings with `changes`; a red-disc count that was derived from the wall's
    length (not given) is derived again from the new length."""
    if 'n_red' not in changes and self.n_red == derived_n_red(self.wall_length):
      changes['n_red'] = None
    return dataclasses.replace(self, **changes)


def derived_n_red(wall_length):
  """The red discs of a wall of `wall_length` discs (None: complete) when not given."""
  return WALL_RED if wall_length is None else 4 * wall_length + 4


def layout_settings(settings):
  """The `layout.Layout` keywords `settings` decides: what the body feels and how it sees."""
  return dict(felt_walls=settings.felt_walls, occlusion=settings.occlusion,
              distance_sense=settings.distance_sense, closest=settings.closest)


def band_stray_xy(lay):
  """Where 'stray-green-band' lays its stray: on the wall's axis (green end to brown, past
  brown) at the middle of the stretch of it inside the red band.

  Chosen from geometry (docs/studies/conjunctive.md): a holder of brown bumps brown
  with its agent's centre about d = 0.36 m from it (the carried disc between), facing it,
  so a disc D behind brown on the axis is in its 180-degree field only when it came from
  more than acos(d / D) off the axis. From the default band the widest bearing is 63
  degrees (its corners nearest brown), which needs D > 0.81 m; the band's middle on the
  axis is 1.05 m from brown (acos 70 degrees), with half the band's depth behind it, whose
  carriers pass it on their way to brown. (Measured, that holds at the first brown bump,
  not for later carriers that reach brown from the side: results/stray-band.)
  """
  brown, green, band = _wall_ends_and_band(lay)
  axis = (brown - green) / np.linalg.norm(brown - green)
  near, far = _axis_span(brown, axis, band)
  return tuple(float(v) for v in brown + 0.5 * (near + far) * axis)


def _wall_ends_and_band(lay):
  """The brown and green ends' positions and the red discs' region of wall layout `lay`."""
  markers = {g.colour: g for g in lay.groups if g.kind == 'marker'}
  band = next(g for g in lay.groups if g.kind == 'material' and g.colour == 'red').region
  if band is None:
    raise ValueError("scenario 'stray-green-band' needs an arena whose red discs lie in a "
                     "region (not scattered over the whole arena)")
  return (np.asarray(markers['brown'].positions[0], dtype=float),
          np.asarray(markers['green'].positions[0], dtype=float), band)


def _axis_span(origin, axis, box):
  """The (near, far) distances from `origin` along `axis` (t > 0) inside the (x0, y0,
  x1, y1) `box`; ValueError when the ray past `origin` misses it."""
  near, far = 0.0, np.inf
  for k in range(2):
    lo, hi = box[k] - origin[k], box[k + 2] - origin[k]
    if abs(axis[k]) < 1e-12:
      if not lo <= 0 <= hi:
        far = -1.0
      continue
    t0, t1 = sorted((lo / axis[k], hi / axis[k]))
    near, far = max(near, t0), min(far, t1)
  if not near < far:
    raise ValueError(f"scenario 'stray-green-band': the wall's axis past brown does not "
                     f"cross the red discs' region {tuple(box)}")
  return near, far


def stray_xy(lay, scenario):
  """The stray green disc's (x, y) of `scenario` in wall layout `lay`, None for 'default'."""
  if scenario == 'stray-green':
    brown = next(g for g in lay.groups if g.kind == 'marker' and g.colour == 'brown'
                 ).positions[0]
    return (brown[0], brown[1] - STRAY_GAP)
  if scenario == 'stray-green-band':
    return band_stray_xy(lay)
  return None


def scene_layout(settings, n_agents):
  """The wall layout of `settings`, with the stray green disc of its scenario (`stray_xy`)."""
  follow = LEARNER_START_BEHIND if n_agents > 1 else None
  lay = layout_lib.wall_layout(n_red=settings.n_red, n_agents=n_agents,
                               **ARENAS[settings.arena], follow_distance=follow,
                               **layout_settings(settings))
  stray = stray_xy(lay, settings.scenario)
  if stray is not None:
    group = layout_lib.DiscGroup('material', colour='green', positions=(stray,))
    lay = dataclasses.replace(lay, groups=lay.groups + (group,))
  if settings.drives is not None:
    survival = layout_lib.survival_groups(layout_lib.SURVIVAL_FOOD,
                                          layout_lib.SURVIVAL_WATER)
    lay = dataclasses.replace(lay, groups=lay.groups + survival)
  return lay


def agent_params(settings, noise, **kwargs):
  """The brain.agent.Params both agents take from `settings`, with exploration `noise`."""
  return brain.agent.Params(noise=noise, exploration=settings.exploration,
                            noise_centred=settings.noise_centred,
                            wall_reflex=settings.wall_reflex,
                            turn_saturation=settings.turn_saturation,
                            untaught_conjunction=settings.untaught_conjunction, **kwargs)


#: What one run measured (its fields are filled by the Run and its observers).
RunResult = records.RunResult


def canonical_networks(learner):
  """The learner's Sequence, Interaction and Value networks up to goal names.

  Of the Value Network only the un-used goals' rows count (what sequence learning sets):
  a learner with its drives on also values food for Hunger after a meal and whatever it
  saw another agent grin or grimace at for its Vicarious node, which Figure 7 does not show.
  """
  n = learner.networks
  unused = set(learner.nodes.unused)
  seq, inter = n.sequence.nonzero(), n.interaction.nonzero()
  val = [row for row in n.value.nonzero() if row[0] in unused]
  goals = sorted({g for _, g, _ in seq} | {g for g, _, _ in val})
  per_goal = sorted((tuple(sorted(r for r, gg, _ in seq if gg == g)),
                     tuple(n.value.valued_types(g))) for g in goals)
  return per_goal, sorted((r, c) for r, c, _ in inter)


def figure7_networks(nodes=None):
  """docs/model.md's table in the form of `canonical_networks`; for `nodes` with
  conjunctive detection its carry-bump states are the conjunctions (teacher.conjoin)."""
  rename = {}
  if nodes is not None and nodes.conjunctive:
    rename = {k: v[0] for k, v in
              brain.teacher.conjunctive_names(brain.WALL_SEQUENCE, nodes).items()}
  name = lambda state: rename.get(state, state)
  per_goal = sorted(((name(row),), (colour,)) for _, row, _, colour in FIGURE7)
  return per_goal, sorted((name(a), b) for _, _, (a, b), _ in FIGURE7)


def matches_figure7(learner):
  """Whether the learner's networks are exactly the Figure 7 table (up to goal names)."""
  return canonical_networks(learner) == figure7_networks(learner.nodes)


def goal_valuing(learner, sense_type):
  """The name of the learner's un-used goal whose Value weights point at `sense_type`."""
  n = learner.networks
  for g in dict.fromkeys(g for g, _, _ in n.value.nonzero()):
    if g.startswith('g') and n.value.valued_types(g) == (sense_type,):
      return g
  return None


class WallConstruction:
  """Section 5's wall as a `Run` builds it: the scene of `Settings`, the wall sequence,
  the Figure 7 table and the wall's records (`observers`)."""

  sequence = brain.WALL_SEQUENCE

  def __init__(self, settings):
    """The wall of `settings` (its arena, scenario, length and drives)."""
    self.settings = settings

  def layout(self, n_agents):
    """The wall scene's layout for `n_agents` agents."""
    return scene_layout(self.settings, n_agents)

  def environment(self, layout, random):
    """The wall environment on `layout`, seeded with the int `random`."""
    settings = self.settings
    return suite.load(
        'discotech', 'wall' if layout.n_agents == 2 else 'wall_solo',
        task_kwargs={'random': random,
                     'layout': layout,
                     'wall_length': settings.wall_length,
                     'physics_params': settings.physics_params,
                     **({} if settings.drives is None
                        else {'drive_params': settings.drives})},
        environment_kwargs={'time_limit': float('inf')})

  def matches(self, learner):
    """Whether the learner's networks are the Figure 7 table."""
    return matches_figure7(learner)

  def observers(self, run):
    """The wall's observers of `run` (also its ``drop_log`` and ``brown_learning``)."""
    run.drop_log = observers.DropLog(len(run.commands))
    run.brown_learning = observers.BrownLearning(
        LEARNER, FIGURE8_STEPS, lambda learner: goal_valuing(learner, 'brown'))
    return [run.drop_log, run.brown_learning, run.figure7_networks, observers.FinalFrame()]

  def prepare(self, run):
    """Anything the construction sets in `run` once its brains and protocol are made
    (nothing for the wall)."""

  def result(self, fields):
    """The RunResult of a run's `fields`."""
    return RunResult(**fields)


class Run:
  """One episode of one case: the environment, the teacher and (B, C) the learner.

  The protocol is `protocol.Demonstration`'s phase machine (``run.protocol``); what the
  run measures is recorded by `observers` watching it (``run.observers``).
  """

  def __init__(self, case, seed, settings=Settings(), construction=None, teacher=None,
               learner_setup=None):
    """Builds the scene and brains for `case` ('A', 'B' or 'C') from `seed`.

    `construction` is what is built and by which sequence (default: the wall of
    `settings`, `WallConstruction`; `imitation.Construction` for a sequence file).
    `teacher(rng)`, if given, makes the teacher's brain instead of the hand-set one of
    the construction's sequence (`generations`: a learner of an earlier generation).
    `learner_setup(learner)`, if given, changes the learner's brain before the episode
    (`learned_networks`: its learned Model Networks).
    """
    if case not in CASES:
      raise ValueError(f'unknown case {case!r}: valid cases are {list(CASES)}')
    self.case, self.seed, self.settings = case, seed, settings
    self.construction = construction or WallConstruction(settings)
    n_agents = 1 if case == 'A' else 2
    rngs = np.random.default_rng(seed).spawn(3)
    self.env = self.construction.environment(self.scene_layout(n_agents),
                                             int(rngs[0].integers(2 ** 31)))
    self.task = self.env.task
    self.world = self.task.world
    vocab = self.task.layout.vocabulary
    self.teacher = teacher(rngs[1]) if teacher is not None else brain.make_teacher(
        self.construction.sequence, vocab, rngs[1], index=TEACHER,
        params=agent_params(settings, brain.agent.TEACHER_NOISE),
        forward_drive=settings.teacher_forward, conjunctive=settings.conjunctive == 'all',
        needs=() if settings.drives is None else brain.teacher.SURVIVAL_NEEDS)
    self.learner = None
    if n_agents == 2:
      self.learner = brain.make_learner(vocab, rngs[2], index=LEARNER, teacher=TEACHER,
                                        params=agent_params(settings,
                                                            settings.learner_noise,
                                                            bilateral=settings.bilateral,
                                                            value_gated=settings.value_gated),
                                        n_unused=settings.n_unused_goals, mode='observe',
                                        conjunctive=settings.conjunctive != 'none')
      if learner_setup is not None:
        learner_setup(self.learner)
    self.timestep = self.env.reset()
    self.step_count = 0
    self.finished_at = None
    self.exhausted_at = None   # the step after which nothing was left to build with
    self.commands = [None] * n_agents   # what each brain commanded at the last step
    self.protocol = protocol_lib.Demonstration(
        self.learner, settings.repeat_demonstration, self.construction.matches)
    self.observe_steps = None
    self.figure7 = None
    self.networks_text = None
    self.figure7_networks = observers.Figure7Networks()
    self.observers = self.construction.observers(self)
    self.construction.prepare(self)

  def scene_layout(self, n_agents):
    """The layout of this run's scene: its construction's."""
    return self.construction.layout(n_agents)

  @property
  def agents(self):
    """The brains acting, in agent order (None for a removed agent)."""
    if self.learner is None:
      return [self.teacher]
    return [self.teacher if self.world.active[TEACHER] else None, self.learner]

  @property
  def phase(self):
    """The protocol's `protocol.Phase` now."""
    return self.protocol.phase

  @property
  def done(self):
    """Whether the wall is complete, nothing is left to build with (`exhaustion`) or
    the step budget is spent."""
    return (self.finished_at is not None or self.exhausted_at is not None
            or self.step_count >= self.settings.max_steps)

  def step(self):
    """One control step of every agent, the protocol's phase changes and the records."""
    n_actions = len(self.world.vocabulary.actions)
    self.commands = [agent.act(o) if agent is not None else None
                     for agent, o in zip(self.agents,
                                         self.task.per_agent(self.timestep.observation))]
    actions = [np.zeros(n_actions) if c is None else c for c in self.commands]
    if self.phase in protocol_lib.JUDGED:
      # The learner has now seen the observation holding the teacher's drop.
      if self.protocol.judge():
        self._end_observation()
      if not self.world.active[TEACHER]:
        actions[TEACHER] = np.zeros(n_actions)
    self.timestep = self.env.step(self.task.in_form(actions))
    self.step_count += 1
    self._after_step()

  def _after_step(self):
    """Follows the protocol, lets the observers record, checks the wall."""
    names = self.world.vocabulary.interactions
    teacher = [e for e in self.world.events if e.actor == TEACHER]
    self.protocol.after_step(len(teacher),
                             any(names[e.interaction] == 'drop' for e in teacher))
    for observer in self.observers:
      observer.after_step(self)
    if self.finished_at is None and self.task.done():
      self.finished_at = self.step_count
    elif (self.exhausted_at is None and self.settings.drives is None
          and exhaustion.exhausted(self.world, self.agents)):
      # With the drives on, survival goes on mattering after the building is decided.
      self.exhausted_at = self.step_count

  def _end_observation(self):
    """The learner stops following and starts imitating; in case C the teacher leaves."""
    self.observe_steps = self.step_count
    self.figure7 = self.construction.matches(self.learner)
    self.networks_text = self.learner.networks.describe()
    self.learner.mode = 'imitate'
    if self.case == 'C':
      self.world.deactivate(self.env.physics, TEACHER)

  def run(self, on_step=None, stop_at_wall=True):
    """Steps until done (or, with `stop_at_wall` false, until max_steps); returns the result.

    A run whose material is used up (`exhaustion`) stops there, unfinished; with the
    drives on (the survival wall) it goes on, since survival still counts.

    `on_step(run)` is called after every step (a progress bar or a video recorder).
    """
    while self.step_count < self.settings.max_steps:
      if stop_at_wall and (self.finished_at is not None or self.exhausted_at is not None):
        break
      self.step()
      if on_step is not None:
        on_step(self)
    return self.result()

  def result(self):
    """The RunResult of the run so far."""
    fields = dict(case=self.case, seed=self.seed, steps=self.finished_at,
                  steps_run=self.step_count, exhausted_at=self.exhausted_at,
                  figure7=self.figure7,
                  networks=self.networks_text, observe_steps=self.observe_steps,
                  demonstrations=self.protocol.demonstrations or None,
                  figure7_first_pass=self.protocol.figure7_first_pass)
    for observer in self.observers:
      fields.update(observer.fields(self))
    return self.construction.result(fields)
