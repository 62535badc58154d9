"""The vicarious-learning experiment (paper section 3) in the forage arena.

The paper's claim: an observer that sees another agent grin after eating and grimace
after touching a sharp object learns, through its Vicarious node and Value Network, to
approach food and avoid sharp objects without having eaten or been hurt itself.

Protocol (model choices, docs/experiments/survival.md):

* **Watch** (conditions ``vicarious`` and ``observed``): a forage arena with the teacher
  and the learner, the learner starting ``experiment.LEARNER_START_BEHIND`` behind the
  teacher and following it in ``observe`` mode (section 5's follow-the-teacher network
  keeps it in view). The teacher is a demonstrator: its need Hunger approaches food
  (`teacher.SURVIVAL_NEEDS`) and its goal sequence (``DEMONSTRATION``) approaches a sharp
  disc and picks it up, then drops it. It starts hungry (``watch_drives``: hunger 0.65,
  above `arbitration.DRIVE_URGENT`), so it eats first (hunger falls by 0.5: it grins),
  then picks up sharp discs (pain rises by 0.5: it grimaces). The learner starts fed
  (hunger 0.2): an urgent need would make it leave the demonstrator (`brain.agent`),
  which a 1500-step watch does not reach. The watch lasts
  ``watch_steps`` control steps. The learner eats nothing and picks up nothing while
  watching (observe mode emits no interactions), so its drives' own Value rows stay 0.
* After the watch, ``vicarious`` keeps only what vicarious learning set (the Vicarious
  node's Value row): the Sequence and Interaction Networks and the un-used goals' Value
  rows, which Algorithm 1 set from the teacher's eat, pick-up and drop events, are
  cleared. ``observed`` keeps everything the watch set (vicarious and sequence
  learning together). ``naive`` does not watch.
* **Trial**: a fresh forage arena (the same one for every condition of a seed), the
  teacher removed, the learner alone in ``imitate`` mode for ``trial_steps`` steps with
  ``trial_drives`` (the task's defaults). Measured: steps until its first meal (None if
  none) and from the first step its hunger was felt (`arbitration.DRIVE_FELT`; before
  that the eating reflex waits, so no learner can eat: with the defaults, step 1000)
  to it, the steps it touched food before its hunger was felt (approach while sated),
  its meals, the sum of its pain rises, the steps it touched a sharp object, and its
  sharp pick-ups.
* ``reinforcement`` (`brain.networks.value.REINFORCEMENT`): which Value rows reinforce the
  learner's Policy. With 'in-control' the Vicarious row teaches only while the
  Vicarious node is the goal in control, i.e. until a drive is felt; the drive then in
  control has an empty Value row (the learner never ate) and learns nothing. With
  'all-goals' (the Value Network as section 2.2's first-order network) the Vicarious
  node at rest keeps reinforcing whichever goal is in control.
"""

import dataclasses

import numpy as np

from vimaxson_mj import brain
from vimaxson_mj import contract
from vimaxson_mj.world import drives as drives_lib
from vimaxson_mj.experiments import presets
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.environments import suite
from vimaxson_mj.brain import nodes as nodes_lib

CONDITIONS = ('naive', 'vicarious', 'observed')
TEACHER, LEARNER = experiment.TEACHER, experiment.LEARNER
#: The demonstrator's goal sequence: approach a sharp disc, pick it up, drop it.
DEMONSTRATION = brain.GoalSequence(goals=(('Null', 'sharp'),),
                                   interactions=(('Touching_Sharp', 'pick_up'),
                                                 ('Holding_Sharp', 'drop')))
#: The teacher starts above the urgency threshold so that it eats before the sequence;
#: the learner (second row) starts fed.
WATCH_DRIVES = drives_lib.DriveParams(initial=((0.65, 0.2, 0.0), (0.2, 0.2, 0.0)))


#: This experiment's model: the project's, with the one-sided, clipped Policy learning it
#: was measured with (preset 'earlier-learning'; docs/experiments/survival.md).
WALL = presets.build(experiment.Settings(), 'earlier-learning')


@dataclasses.dataclass(frozen=True)
class Settings:
  """Everything a vicarious run depends on besides its condition and seed."""

  watch_steps: int = 1500
  trial_steps: int = 3000
  watch_drives: drives_lib.DriveParams = WATCH_DRIVES
  trial_drives: drives_lib.DriveParams = drives_lib.DriveParams()
  n_food: int = layout_lib.FORAGE_FOOD
  n_water: int = layout_lib.FORAGE_WATER
  n_sharp: int = layout_lib.FORAGE_SHARP
  #: The learner's `brain.agent.Params.reinforcement` (`brain.networks.value.REINFORCEMENT`).
  reinforcement: str = brain.agent.Params.reinforcement
  #: The model of both agents and their eyes (`experiment.Settings`; its scene fields do
  #: not apply here): by default the model with the learning this experiment was
  #: measured with (``WALL``).
  wall: experiment.Settings = WALL

  def __post_init__(self):
    for name in ('watch_steps', 'trial_steps'):
      value = getattr(self, name)
      if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f'{name} must be a whole number >= 1, got {value!r}')
    for name in ('watch_drives', 'trial_drives'):
      if not isinstance(getattr(self, name), drives_lib.DriveParams):
        raise ValueError(f'{name} must be a drives.DriveParams, got '
                         f'{type(getattr(self, name)).__name__}')
    brain.networks.value.check_reinforcement(self.reinforcement)
    if not isinstance(self.wall, experiment.Settings):
      raise ValueError(f'wall must be an experiment.Settings, got {type(self.wall).__name__}')
    self.layout()   # refuses bad counts now, naming them

  def layout(self):
    """The forage arena of both episodes: two agents, the learner behind the teacher."""
    return layout_lib.forage_layout(self.n_food, self.n_water, self.n_sharp, n_agents=2,
                                    follow_distance=experiment.LEARNER_START_BEHIND,
                                    **experiment.layout_settings(self.wall))


def _environment(settings, drive_params, seed):
  """A forage environment of `settings`' arena (no time limit) seeded with `seed`."""
  return suite.load('discotech', 'forage',
                    task_kwargs={'random': seed, 'layout': settings.layout(),
                                 'drive_params': drive_params},
                    environment_kwargs={'time_limit': float('inf')})


class Episode:
  """One episode: an environment and the brains acting in it (None: not acting)."""

  def __init__(self, env, brains, phase):
    """Resets `env`; agents with no brain are removed from the arena."""
    self.env, self.brains, self.phase = env, brains, phase
    self.task, self.world = env.task, env.task.world
    self.timestep = env.reset()
    for a, b in enumerate(brains):
      if b is None:
        self.world.deactivate(env.physics, a)
    self.step_count = 0

  def step(self):
    """One control step of every acting brain."""
    n_actions = len(self.task.layout.vocabulary.actions)
    obs = self.task.per_agent(self.timestep.observation)
    actions = [np.zeros(n_actions) if b is None else b.act(o)
               for b, o in zip(self.brains, obs)]
    self.timestep = self.env.step(self.task.in_form(actions))
    self.step_count += 1


class TrialRecord:
  """What the learner did in the trial: meals, pain, sharp contacts."""

  def __init__(self, vocabulary):
    """Nothing yet."""
    self.first_meal, self.meals, self.pain_taken = None, 0, 0.0
    self.sharp_steps, self.sharp_pick_ups = 0, 0
    self.hunger_felt, self.sated_food_steps = None, 0
    self._sharp = vocabulary.sense_type_index('sharp')
    self._food = vocabulary.sense_type_index('food')
    self._eat = vocabulary.interactions.index('eat')
    self._pick_up = vocabulary.interactions.index('pick_up')
    self._pain = None

  @property
  def felt_to_meal(self):
    """Steps from the first step with hunger felt to the first meal; None when it did not
    eat, never felt hungry, or ate first (through a learned Interaction weight)."""
    if self.first_meal is None or self.hunger_felt is None \
        or self.first_meal < self.hunger_felt:
      return None
    return self.first_meal - self.hunger_felt

  def after_step(self, episode):
    """Records the learner's events, pain rise, sharp and food contact of the last step."""
    w = episode.world
    hunger = float(w.drives[LEARNER, drives_lib.HUNGER])
    if self.hunger_felt is None and hunger >= brain.innate.arbitration.DRIVE_FELT:
      self.hunger_felt = episode.step_count
    sharp = w.types == self._sharp
    for e in w.events:
      if e.actor != LEARNER:
        continue
      if e.interaction == self._eat:
        self.meals += 1
        if self.first_meal is None:
          self.first_meal = episode.step_count
      elif e.interaction == self._pick_up and sharp[e.disc]:
        self.sharp_pick_ups += 1
    pain = float(w.drives[LEARNER, drives_lib.PAIN])
    if self._pain is not None:
      self.pain_taken += max(0.0, pain - self._pain)
    self._pain = pain
    obs = episode.task.per_agent(episode.timestep.observation)[LEARNER]
    self.sharp_steps += bool(obs['touching'][self._sharp] > 0.5)
    if self.hunger_felt is None:          # before hunger is first felt: approach alone
      self.sated_food_steps += bool(obs['touching'][self._food] > 0.5)


def vicarious_only(learner):
  """Clears what Algorithm 1 set (Sequence, Interaction, un-used goals' Value rows)."""
  n = learner.networks
  n.sequence.weights[:] = 0.0
  n.interaction.weights[:] = 0.0
  n.value.weights[learner.nodes.unused_slice] = 0.0


def vicarious_values(learner, sense_type):
  """The sign of the learner's Vicarious Value weights for `sense_type` (-1, 0 or 1)."""
  v = learner.networks.value.weights[learner.nodes.goal(nodes_lib.VICARIOUS)]
  return int(np.sign(v[learner.nodes.sensors_of(sense_type)].sum()))


class Run:
  """One run of a condition and seed: the watch (unless naive), then the trial."""

  def __init__(self, condition, seed, settings=Settings()):
    """Builds the brains and the first episode from `seed`."""
    if condition not in CONDITIONS:
      raise ValueError(f'unknown condition {condition!r}: valid are {list(CONDITIONS)}')
    self.condition, self.seed, self.settings = condition, seed, settings
    rngs = np.random.default_rng(seed).spawn(4)
    self._trial_seed = int(rngs[0].integers(2 ** 31))
    self._watch_seed = int(rngs[1].integers(2 ** 31))
    vocab = settings.layout().vocabulary
    self.teacher = brain.make_teacher(
        DEMONSTRATION, vocab, rngs[2], index=TEACHER, needs=brain.teacher.SURVIVAL_NEEDS,
        params=experiment.agent_params(settings.wall, brain.agent.TEACHER_NOISE))
    watching = condition != 'naive'
    self.learner = brain.make_learner(
        vocab, rngs[3], index=LEARNER, teacher=TEACHER,
        mode='observe' if watching else 'imitate',
        params=experiment.agent_params(settings.wall, settings.wall.learner_noise,
                                       bilateral=settings.wall.bilateral,
                                       value_gated=settings.wall.value_gated,
                                       reinforcement=settings.reinforcement))
    self.seen = {'grins': 0, 'grimaces': 0}
    self.record = None
    if watching:
      self.episode = Episode(_environment(settings, settings.watch_drives, self._watch_seed),
                             [self.teacher, self.learner], 'watch')
    else:
      self._start_trial()

  @property
  def env(self):
    """The environment of the episode now (a video recorder renders it)."""
    return self.episode.env

  @property
  def world(self):
    """The world of the episode now."""
    return self.episode.world

  @property
  def task(self):
    """The task of the episode now."""
    return self.episode.task

  @property
  def step_count(self):
    """Control steps of the episode now."""
    return self.episode.step_count

  @property
  def done(self):
    """Whether the trial is over."""
    return self.episode.phase == 'trial' and self.episode.step_count >= \
        self.settings.trial_steps

  def _start_trial(self):
    """Ends the watch: the learner imitates, alone, in a fresh arena."""
    if self.condition == 'vicarious':
      vicarious_only(self.learner)
    self.learner.mode = 'imitate'
    self.values = {t: vicarious_values(self.learner, t) for t in ('food', 'sharp')}
    self.episode = Episode(_environment(self.settings, self.settings.trial_drives,
                                        self._trial_seed),
                           [None, self.learner], 'trial')
    self.record = TrialRecord(self.episode.task.layout.vocabulary)

  def step(self):
    """One control step of the phase now."""
    e = self.episode
    e.step()
    if e.phase == 'watch':
      obs = e.task.per_agent(e.timestep.observation)[LEARNER]
      seen = obs['emotes'][contract.agent_row(len(e.brains), LEARNER, TEACHER)]
      self.seen['grins'] += int(seen[0] > 0.5)
      self.seen['grimaces'] += int(seen[1] > 0.5)
      if e.step_count >= self.settings.watch_steps:
        self._start_trial()
    else:
      self.record.after_step(e)

  def run(self, on_step=None):
    """Steps until the trial is over; returns the result dict."""
    while not self.done:
      self.step()
      if on_step is not None:
        on_step(self)
    return self.result()

  def result(self):
    """The run's measurements as a dict."""
    r = self.record
    return {'condition': self.condition, 'seed': self.seed,
            'grins_seen': self.seen['grins'], 'grimaces_seen': self.seen['grimaces'],
            'vicarious_food': self.values['food'] if r else None,
            'vicarious_sharp': self.values['sharp'] if r else None,
            'first_meal': r.first_meal if r else None,
            'hunger_felt': r.hunger_felt if r else None,
            'felt_to_meal': r.felt_to_meal if r else None,
            'sated_food_steps': r.sated_food_steps if r else None,
            'meals': r.meals if r else None,
            'pain_taken': r.pain_taken if r else None,
            'sharp_steps': r.sharp_steps if r else None,
            'sharp_pick_ups': r.sharp_pick_ups if r else None}
