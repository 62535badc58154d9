"""Learned Model Networks (and a learned Detection Network) before the wall, both ways.

The situation (docs/learned-networks.md): a *mirror rig*. Before any demonstration the
learner and a partner stand face to face in a scene of their own, each before the same
small set of discs (a movable red disc 0.3 m ahead, a fixed brown and a fixed green
marker beyond it), the partner's scene the learner's turned half a circle about the
point between them. The learner babbles (`brain.innate.babble`); the partner mirrors it: on
each control step it performs the learner's action of that step (its motion and its
interactions), so in its own copy of the scene it goes through the same states. The
scene is set again every ``reset_every`` steps (agents and discs back in place, colours
restored) for ``phase_steps`` steps in all. The learner's `brain.networks.model_learning` rule
builds its Model Networks from what it senses; `install` puts them into a wall learner.

The partner is another agent than the wall's teacher (a mirror, in a scene of its own):
every learned result here is a learner whose networks come from a partner other than
its teacher. ``partner='teacher'`` puts the wall's hand-set teacher in the partner's
place instead, acting on its own sequence (not mirroring): the contrast. Variants of the partner (robustness): ``partner_palette='other'`` colours
its scene and its colourings with another palette (red -> blue, brown -> yellow, green
-> red, blue -> brown, yellow -> green); ``partner_never`` names interactions it never
mirrors; ``partner_view='hidden'`` places it behind the learner, out of view (blinding).

`Settings` holds the choice of Model Networks (``model_networks``: 'innate', the paper's
one-to-one tables, or 'learned') and the phase's parameters, validated before any
simulation; the wall's own settings stay `wall.Settings`.
"""

import dataclasses
from typing import Optional, Tuple

import numpy as np

from vimaxson_mj import brain
from vimaxson_mj.brain.innate import babble as babble_lib
from vimaxson_mj.brain.networks import detection_learning
from vimaxson_mj.brain.networks import model_learning
from vimaxson_mj.brain.networks import models as models_lib
from vimaxson_mj.brain import nodes as nodes_lib
from vimaxson_mj.environments import base_task
from vimaxson_mj.environments import building
from vimaxson_mj.environments import suite
from vimaxson_mj.experiments import wall
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.world import physics_params as physics_params_lib
from vimaxson_mj import vocabulary as vocab_lib

MODEL_NETWORKS = ('innate', 'learned')
#: Who the partner is: the mirror, or the wall's hand-set teacher acting on its own
#: sequence in its scene (it does not mirror: the contrast).
PARTNERS = ('mirror', 'teacher')
PALETTES = ('same', 'other')
VIEWS = ('in-view', 'hidden')
#: The partner's palette under ``partner_palette='other'`` (a permutation of the default).
OTHER_PALETTE = {'red': 'blue', 'brown': 'yellow', 'green': 'red', 'blue': 'brown',
                 'yellow': 'green'}
PARTNER, LEARNER = wall.TEACHER, wall.LEARNER
RIG_HALF_SIZE = 2.0
#: The learner's scene in its own frame (x to its right, y ahead, metres from its centre).
RIG_SCENE = (('material', 'red', (0.0, 0.3)), ('marker', 'brown', (-0.1, 0.55)),
             ('marker', 'green', (0.15, 0.8)))
#: The partner's default distance (m): across the two scenes in view, back to back hidden.
DISTANCE = {'in-view': 2.4, 'hidden': 1.0}
#: The nodes of the wall (Figure 7): the rows of the Model Networks the wall needs.
WALL_STATES = ('Null', 'Touching_Red', 'Holding_Red', 'Carry_Bump_Brown', 'Holding_Brown',
               'Carry_Bump_Green', 'Holding_Green')
WALL_INTERACTIONS = ('Pick_Up', 'Colour_Brown', 'Colour_Green', 'Drop')


@dataclasses.dataclass(frozen=True)
class Settings:
  """Which Model Networks the wall's learner has, and the phase that learns them."""

  model_networks: str = 'innate'
  phase_steps: int = 3000
  reset_every: int = 100
  window: int = model_learning.WINDOW
  threshold: float = model_learning.THRESHOLD
  partner: str = 'mirror'
  partner_palette: str = 'same'
  partner_never: Tuple[str, ...] = ()
  partner_view: str = 'in-view'
  #: Centre to centre, learner to partner (m); both must fit in the rig's arena (None:
  #: `DISTANCE` of the view).
  partner_distance: Optional[float] = None

  def __post_init__(self):
    if self.model_networks not in MODEL_NETWORKS:
      raise ValueError(f'unknown model_networks {self.model_networks!r}: valid are '
                       f'{list(MODEL_NETWORKS)}')
    for name in ('phase_steps', 'reset_every'):
      value = getattr(self, name)
      if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f'{name} must be a whole number of control steps >= 1, got '
                         f'{value!r}')
    self.rule()                                      # window, threshold
    if self.partner not in PARTNERS:
      raise ValueError(f'unknown partner {self.partner!r}: valid are {list(PARTNERS)}')
    if self.partner_palette not in PALETTES:
      raise ValueError(f'unknown partner_palette {self.partner_palette!r}: valid are '
                       f'{list(PALETTES)}')
    if self.partner_view not in VIEWS:
      raise ValueError(f'unknown partner_view {self.partner_view!r}: valid are '
                       f'{list(VIEWS)}')
    if self.partner_distance is None:
      object.__setattr__(self, 'partner_distance', DISTANCE[self.partner_view])
    object.__setattr__(self, 'partner_never', tuple(self.partner_never))
    known = vocab_lib.Vocabulary(vocab_lib.DEFAULT_PALETTE, 2).interactions
    for name in self.partner_never:
      if name not in known:
        raise ValueError(f'partner_never: unknown interaction {name!r}: valid are '
                         f'{list(known)}')
    rig_poses(self)                                  # the partner can be placed

  def rule(self):
    """The `model_learning.ContingencyRule` of these settings."""
    return model_learning.ContingencyRule(self.window, self.threshold)


def rig_poses(settings):
  """((x, y, heading) of the learner, of the partner); ValueError when an agent or its
  scene does not fit in the rig's arena, or the two scenes would overlap.

  In view the two face each other across the centre, their scenes between them; hidden,
  they stand back to back, each scene ahead of its agent, so neither sees the other.
  """
  d = settings.partner_distance
  if isinstance(d, bool) or not (isinstance(d, (int, float)) and np.isfinite(d) and d > 0):
    raise ValueError(f'partner_distance must be a finite distance > 0 (m), got {d!r}')
  inward = settings.partner_view == 'in-view'
  sign = 1.0 if inward else -1.0
  learner, partner = (0.0, -sign * d / 2), (0.0, sign * d / 2)
  reach = RIG_HALF_SIZE - 0.16 - 0.12          # the reach inset and an agent's radius
  far = max(xy[1] for _, _, xy in RIG_SCENE) + 0.08
  most = 2 * reach if inward else 2 * (reach - far)
  least = 2 * (far + 0.12 + 0.05) if inward else 2 * 0.12 + 0.05
  if not least <= d <= most:
    raise ValueError(f'partner_distance {d:g} m cannot be placed {settings.partner_view} '
                     f'in the rig ({2 * RIG_HALF_SIZE:g} m square, scenes {far:.2f} m '
                     f'deep): allowed {least:.2f} to {most:.2f} m')
  # The learner faces +y: toward the partner in view, away from it when hidden.
  return (learner + (np.pi / 2,), partner + (-np.pi / 2,))


def partner_colour(settings, colour):
  """The colour the partner's scene and colourings use for the learner's `colour`."""
  return OTHER_PALETTE[colour] if settings.partner_palette == 'other' else colour


def rig_layout(settings):
  """The rig's `layout.Layout`: both scenes, the partner's turned half a circle."""
  (lx, ly, _), (px, py, _) = rig_poses(settings)
  groups = []
  for kind, colour, (x, y) in RIG_SCENE:
    groups.append(layout_lib.DiscGroup(kind, colour=colour, positions=((lx + x, ly + y),),
                                       fixed=kind == 'marker'))
    groups.append(layout_lib.DiscGroup(kind, colour=partner_colour(settings, colour),
                                       positions=((px - x, py - y),),
                                       fixed=kind == 'marker'))
  return layout_lib.Layout(groups=tuple(groups), n_agents=2, arena_half_size=RIG_HALF_SIZE,
                           agent_region=(1.2, -1.7, 1.7, 1.7))


class Rig(base_task.DiscoTechTask):
  """The mirror rig as a task (no reward: it only stages the phase)."""

  def __init__(self, layout):
    super().__init__(layout, physics_params_lib.PhysicsParams(), building.WALL_DRIVES,
                     None)

  def agent_rewards(self, physics):
    return [np.float64(0.0)] * self.layout.n_agents


class Mirror:
  """The partner: each step, the learner's action of that step (less what it never does,
  its colourings in its own palette)."""

  def __init__(self, vocabulary, settings):
    """Index maps from the learner's action vector to the partner's."""
    names = vocabulary.actions
    self._order = np.arange(len(names))
    for k, name in enumerate(names):
      if name.startswith('colour_'):
        self._order[k] = names.index('colour_' + partner_colour(settings, name[7:]))
    self._never = [names.index(n) for n in settings.partner_never]

  def action(self, learner_action):
    """The partner's action vector for the learner's `learner_action`."""
    out = np.zeros_like(learner_action)
    out[self._order] = learner_action
    out[self._never] = 0.0
    return out


class Phase:
  """One mirror phase: the rig's environment, the babbling learner, the mirror; `step`
  advances one control step (a video recorder watches between steps, as a wall `Run`)."""

  def __init__(self, settings, seed):
    """Builds the rig of `settings`, seeded from `seed` (apart from the wall's seeds)."""
    self.settings, self.seed = settings, seed
    lay = rig_layout(settings)
    rngs = np.random.SeedSequence([int(seed), 32]).spawn(2)
    self.env = suite.Environment(
        Rig(lay), random_state=int(np.random.default_rng(rngs[0]).integers(2 ** 31)),
        time_limit=float('inf'))
    self.world, self.task = self.env.task.world, self.env.task
    self.vocabulary = lay.vocabulary
    self.nodes = nodes_lib.Nodes(self.vocabulary)
    self.babbler = babble_lib.Babbler(self.nodes, LEARNER, PARTNER,
                                      np.random.default_rng(rngs[1]), settings.rule())
    self.mirror = Mirror(self.vocabulary, settings)
    self.teacher_brain = None
    if settings.partner == 'teacher':
      self.teacher_brain = brain.make_teacher(
          brain.WALL_SEQUENCE, self.vocabulary, np.random.default_rng(rngs[0]),
          index=PARTNER, params=wall.agent_params(wall.Settings(),
                                                  brain.agent.TEACHER_NOISE))
    self.poses = rig_poses(settings)
    self.step_count = 0
    self.timestep = None
    self.learner = self.teacher = None       # (a wall Run's names, for the recorder)

  @property
  def done(self):
    """Whether the phase's steps are spent."""
    return self.step_count >= self.settings.phase_steps

  def _set_scene(self):
    """Agents and discs back in place, colours restored; no onset spans the break."""
    self.env.reset()
    for agent, pose in ((LEARNER, self.poses[0]), (PARTNER, self.poses[1])):
      self.world.place_agent(self.env.physics, agent, *pose)
    n_actions = len(self.vocabulary.actions)
    self.timestep = self.env.step([np.zeros(n_actions)] * 2)   # senses of the placed scene
    self.babbler.models.cut()

  def step(self):
    """One control step of both agents (the scene set again at each trial's start)."""
    if self.step_count % self.settings.reset_every == 0:
      self._set_scene()
    obs = self.task.per_agent(self.timestep.observation)
    act = self.babbler.act(obs[LEARNER])
    actions = [None, None]
    actions[LEARNER] = act
    actions[PARTNER] = (self.mirror.action(act) if self.teacher_brain is None
                        else self.teacher_brain.act(obs[PARTNER]))
    self.timestep = self.env.step(actions)
    self.step_count += 1

  def run(self, on_step=None):
    """Steps to the phase's end (`on_step(self)` after each); returns the babbler."""
    while not self.done:
      self.step()
      if on_step is not None:
        on_step(self)
    return self.babbler


class _Tables:
  """A learned table as the video's networks panel reads a network (`nonzero`)."""

  def __init__(self, table):
    self._table = table

  def nonzero(self):
    return self._table.nonzero()


class PhaseView:
  """A `Phase` in the form `reporting.video.Recorder` watches: its physics, world and
  step, and (as the learner's networks) the Model Networks learned so far."""

  def __init__(self, phase):
    self.phase, self.env, self.world = phase, phase.env, phase.world
    self.step_count, self.done = phase.step_count, phase.done
    inter, det = phase.babbler.models.tables()
    self.learner = self.teacher = self
    self.networks = self
    self.sequence, self.interaction = _Tables(det), _Tables(inter)


def phase_lines(view):
  """The video's status text of a phase: step, both agents' states, rows learned."""
  phase = view.phase
  b, nodes = phase.babbler, phase.nodes
  own = nodes.detection[b.detection.detect(*_tactile(phase, LEARNER))]
  seen = 'out of view'
  obs = phase.task.per_agent(phase.timestep.observation)[LEARNER]
  if obs['others_visible'][1] > 0.5:       # the learner's row 1 is its partner
    seen = nodes.detection[b.models.partner_detection.detect(
        obs['others_touching'][1], obs['others_holding'][1], obs['others_carry_bump'][1])]
  n_det, n_int = len(view.sequence.nonzero()), len(view.interaction.nonzero())
  return [f'mirror phase  seed {phase.seed}  step {phase.step_count}',
          f'learner: {own}   partner seen as: {seen}',
          f'learned so far: {n_det} Detection-Model, {n_int} Interaction-Model rows',
          'panel: Detection-Model (top), Interaction-Model']


def _tactile(phase, agent):
  """(touching, holding, carry_bump) of `agent` in the phase's last observation."""
  obs = phase.task.per_agent(phase.timestep.observation)[agent]
  return obs['touching'], obs['holding'], obs['carry_bump']


def model_phase(settings, seed):
  """Runs the phase of `settings` from `seed`; returns the learner's `babble.Babbler`."""
  return Phase(settings, seed).run()


def innate_tables(nodes):
  """(Interaction-Model, Detection-Model) WeightTables of the innate variant."""
  return (models_lib.InteractionModel(nodes).table, models_lib.DetectionModel(nodes).table)


def compare(learned, innate):
  """{row: 'right' | 'empty' | 'wrong:<column>'} of a learned table against the innate."""
  out = {}
  for k, row in enumerate(learned.rows):
    cols = [learned.cols[j] for j in np.flatnonzero(learned.weights[k])]
    want = [innate.cols[j] for j in np.flatnonzero(innate.weights[k])]
    out[row] = ('right' if cols == want else 'empty' if not cols
                else 'wrong:' + ','.join(cols))
  return out


def summary(babbler, steps=None):
  """What a phase learned (its first `steps` steps; default all), ready for JSON: both
  tables against the innate, per row."""
  nodes = babbler.nodes
  inter, det = babbler.models.tables(steps)
  inter0, det0 = innate_tables(nodes)
  rows = {**compare(inter, inter0), **compare(det, det0)}
  wall_rows = ([f'Seen_{a}' for a in WALL_INTERACTIONS]
               + [f'Teacher_{d}' for d in WALL_STATES])
  c = babbler.models.contingencies(steps)
  return {
      'rows': rows,
      'wall_rows_right': all(rows[r] == 'right' for r in wall_rows),
      'no_wrong_row': not any(v.startswith('wrong') for v in rows.values()),
      'rows_right': sum(v == 'right' for v in rows.values()),
      'rows_empty': sum(v == 'empty' for v in rows.values()),
      'rows_wrong': sum(v.startswith('wrong') for v in rows.values()),
      'seen_steps': int(np.sum(babbler.models.seen[:steps])),
      'steps': len(babbler.models.seen[:steps]),
      'onsets': {'partner_states': int(c['detection'][1].sum()),
                 'partner_events': int(c['interaction'][1].sum())},
      'interaction_model': [list(r) for r in inter.nonzero()],
      'detection_model': [list(r) for r in det.nonzero()],
      'detection': detection_learning.agreement(babbler.tactile[:steps], nodes),
  }


def install(learner, babbler):
  """Gives `learner` the Model Networks `babbler` learned (the learned variant)."""
  inter, det = babbler.models.tables()
  n = learner.networks
  n.interaction_model = models_lib.InteractionModel(learner.nodes, inter)
  n.detection_model = models_lib.DetectionModel(learner.nodes, det)


def run(case, seed, wall_settings, settings):
  """One wall run of `case` with the Model Networks of `settings`: (RunResult dict,
  phase summary or None for the innate variant)."""
  if settings.model_networks == 'innate' or case == 'A':
    return wall.Run(case, seed, wall_settings).run().as_dict(), None
  babbler = model_phase(settings, seed)
  result = wall.Run(case, seed, wall_settings,
                    learner_setup=lambda learner: install(learner, babbler)).run()
  return result.as_dict(), summary(babbler)


def run_job(job):
  """Worker: `run(*job)`."""
  return run(*job)


def phase_job(job):
  """Worker: (settings, seed) -> the phase's summary alone (no wall run)."""
  settings, seed = job
  return summary(model_phase(settings, seed))


#: Phase lengths (control steps) of the phase-length experiment: one phase of the
#: longest, its tables read after each (a shorter phase is that phase's first steps).
PHASE_LENGTHS = (250, 500, 1000, 1500, 2000, 3000, 4000, 6000)
#: The robustness variants: name -> the Settings fields that differ from the default.
VARIANTS = {
    'default': {},
    'short phase': dict(phase_steps=500),
    'other palette': dict(partner_palette='other'),
    'never colours green': dict(partner_never=('colour_green',)),
    'never drops': dict(partner_never=('drop',)),
    'hidden partner': dict(partner_view='hidden'),
    'teacher as partner': dict(partner='teacher'),
}


def phase_lengths_job(job):
  """Worker: (settings, seed, lengths) -> {length: summary} of one phase read at each."""
  settings, seed, lengths = job
  babbler = model_phase(dataclasses.replace(settings, phase_steps=max(lengths)), seed)
  return {int(n): summary(babbler, n) for n in lengths}


def first_pass(seed, wall_settings, babbler=None):
  """Case B until the learner's observation of one pass ends: {figure7_first_pass,
  networks, observe_steps}; the learner has `babbler`'s Model Networks (None: innate)."""
  setup = None if babbler is None else (lambda learner: install(learner, babbler))
  run = wall.Run('B', seed, wall_settings, learner_setup=setup)
  while run.observe_steps is None and run.step_count < wall_settings.max_steps:
    run.step()
  return {'figure7_first_pass': run.protocol.figure7_first_pass,
          'networks': run.networks_text, 'observe_steps': run.observe_steps}


def variant_job(job):
  """Worker: (variant name, settings, seed, wall settings) -> the phase's summary and
  the first pass a learner with its networks sees (case B)."""
  name, settings, seed, wall_settings = job
  babbler = model_phase(settings, seed)
  return {'variant': name, 'seed': seed, 'phase': summary(babbler),
          'first_pass': first_pass(seed, wall_settings, babbler)}
