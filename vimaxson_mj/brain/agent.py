"""A VI-MAXSON agent: the seven networks of Figure 1, its modes, and one control step.

Modes (paper section 5):

* ``observe``: the follow-the-teacher network moves the agent; the Detection-Model makes
  the teacher's detection state the agent's D; every seen event of the teacher runs
  Algorithm 1 (through the Interaction-Model) on the selected un-used goal; no own
  interactions are emitted (the Interaction-Model's activation of the interaction output
  nodes serves learning only); Policy off. An urgent need interrupts observation
  (``_leave_for_need``): the agent stops following and goes for food or water
  as in building, then follows again. ``seen_enough`` tracks, from what the agent saw,
  whether the teacher's whole pass has been seen (in any order); with
  ``Params.judges_observation`` the agent then switches itself to ``imitate``.
* ``imitate``: own detection state; goals from the Sequence Network; movement from the
  Policy Network, which learns (section 3); interactions from the Interaction Network;
  sequence learning off.
* ``perform``: as imitate with every weight fixed (no learning at all): the teacher.

Value learning from drives and vicarious learning run in ``observe`` and ``imitate``.

One step (``act``): detect own state -> drive/vicarious Value learning and emotes ->
(observe) teacher state and Algorithm 1 | (imitate/perform) the state d acted on
(``untaught``: an untaught conjunction may act as its Holding_Y), goals G = S[d] + drive goals (+
Vicarious), Policy learning on the last step's reinforcement, the goal in control
(``arbitration``), Policy forward pass, wander when idle, interactions plus the innate
``reflexes`` -> the innate turn from a wall felt in front (``wall_reflex``, every mode)
-> action vector.

Model choices (see brain/README.md): a goal node is *active* when its activation exceeds
``GOAL_ACTIVE`` = 0.05; with no active goal, or when the Policy output is below
``IDLE_OUTPUT`` = 0.01 on every movement node, the agent wanders (``wander``) and the step
is not credited to the Policy. The goal in control is the one credited by Policy
learning: a drive takes control from a sequence goal once its level reaches
``arbitration.DRIVE_URGENT`` (0.6) and gives it back after a meal or a drink. An urgent
need in control while the agent holds a disc wanders until the drop reflex has put it
down.

Exploration noise (model choice; the paper describes none): ``exploration``.
"""

import dataclasses

import numpy as np

from vimaxson_mj import ufuncs
from vimaxson_mj.brain import adapter as adapter_lib
from vimaxson_mj.brain.innate import arbitration
from vimaxson_mj.brain.innate import exploration as exploration_lib
from vimaxson_mj.brain.innate import follow as follow_lib
from vimaxson_mj.brain import networks as networks_lib
from vimaxson_mj.brain import nodes as nodes_lib
from vimaxson_mj.brain.networks import policy as policy_lib
from vimaxson_mj.brain.innate import reflexes as reflexes_lib
from vimaxson_mj.brain import seen_enough as seen_enough_lib
from vimaxson_mj.brain.networks import sequence as sequence_lib
from vimaxson_mj.brain.innate import untaught as untaught_lib
from vimaxson_mj.brain.networks import value as value_lib
from vimaxson_mj.brain import vicarious as vicarious_lib
from vimaxson_mj.brain.innate import wall_reflex as wall_reflex_lib
from vimaxson_mj.brain.innate import wander as wander_lib

MODES = ('observe', 'imitate', 'perform')
GOAL_ACTIVE = 0.05
IDLE_OUTPUT = 0.01
LEARNER_NOISE = exploration_lib.LEARNER_NOISE
TEACHER_NOISE = exploration_lib.TEACHER_NOISE
INITIAL_POLICY_MAX = 0.1
#: The needs for which an observing agent leaves the teacher: those a consummatory reflex
#: relieves (eating, drinking). Pain fades by itself; a hurt observer keeps following.
LEAVES_FOR = ('Hunger', 'Thirst')
EXPLORATION = exploration_lib.EXPLORATION
explored_outputs = exploration_lib.explored_outputs
explore = exploration_lib.explore
Networks = networks_lib.Networks


@dataclasses.dataclass
class Params:
  """Tunable constants of one agent's step (defaults are the documented model choices)."""

  policy_rate: float = policy_lib.POLICY_RATE
  noise: float = LEARNER_NOISE
  exploration: str = 'all'
  #: Exploration noise drawn from U(-0.5, 0.5) rather than U(0, 1): the same credit,
  #: no push of the body (`exploration`). The model's choice; U(0, 1) is the earlier one.
  noise_centred: bool = True
  large_change: float = value_lib.LARGE_CHANGE
  goal_active: float = GOAL_ACTIVE
  idle_output: float = IDLE_OUTPUT
  follow_distance: float = follow_lib.FOLLOW_DISTANCE
  drive_urgent: float = arbitration.DRIVE_URGENT
  wall_reflex: bool = True
  #: How turn activations above 1 meet the 4-degree cap (`adapter`): 'scale' (both by
  #: the larger: the model's choice) or 'clip' (each on its own: the earlier one).
  turn_saturation: str = 'scale'
  #: Bilateral Policy learning (`policy.policy_learning`): each learned change is made
  #: to the connection's mirror image too (the model's choice; one-sided is the earlier).
  bilateral: bool = True
  #: The value-gated Policy forward pass (`policy.value_gate`): a goal's connections
  #: carry only from the sensors it values.
  value_gated: bool = False
  #: Observe mode, the learner judges its own observation: a step it knows already
  #: teaches nothing again (`sequence`), so that passes seen in parts add up, and it
  #: switches to imitate once `seen_enough` says the whole pass has been seen. False
  #: (default): Algorithm 1 learns every event, the experimenter ends observation.
  judges_observation: bool = False
  #: Which Value rows give the Policy its reinforcement (`value.REINFORCEMENT`):
  #: 'in-control', the row of the goal in control (the credited goal); 'all-goals', the
  #: Value Network's first-order output over every goal, R = sum_g G_g V[g].
  reinforcement: str = 'in-control'
  #: What the agent acts on in a conjunction nothing was taught to (`untaught`):
  #: 'nothing' (it wanders) or 'holding' (the Holding_Y state the conjunction replaced).
  untaught_conjunction: str = 'nothing'

  def __post_init__(self):
    explored_outputs(self.exploration)
    adapter_lib.check_saturation(self.turn_saturation)
    value_lib.check_reinforcement(self.reinforcement)
    untaught_lib.check_untaught(self.untaught_conjunction)


class Agent:
  """One agent's brain: networks, mode, and the per-step state of its learning rules."""

  def __init__(self, nodes, index, rng, mode='perform', teacher=None, params=None,
               policy=None):
    """An agent with zero learned weights (Policy `policy` if given) in `mode`."""
    check_rng(rng)
    self.nodes, self.index, self.rng = nodes, index, rng
    self.vocabulary = nodes.vocabulary
    self.params = params or Params()
    self.networks = networks_lib.Networks(nodes, policy)
    self.adapter = adapter_lib.Adapter(self.vocabulary, index, self.params.turn_saturation)
    if teacher is not None and not (0 <= teacher < self.vocabulary.n_agents
                                    and teacher != index):
      raise ValueError(f'teacher index {teacher} must be another of the '
                       f'{self.vocabulary.n_agents} agents (this agent is {index})')
    self.teacher = teacher
    self.learner = sequence_lib.SequenceLearner(nodes)
    self.seen_enough = seen_enough_lib.SeenEnough(nodes)
    n_types = len(self.vocabulary.sense_types)
    self.vicarious = vicarious_lib.VicariousNode(self.vocabulary.n_agents, n_types)
    n_sensors, n_goals = len(nodes.sensors), len(nodes.goals)
    self.goals = np.zeros(n_goals)
    self._vic = nodes.goal(nodes_lib.VICARIOUS)
    self._agent_sensors = self.vocabulary.vision_slice('agent')
    self._prev_sensors = np.zeros(n_sensors)
    self._prev_drives = None
    self._drive_delta = np.zeros(len(nodes_lib.DRIVES))
    self._reinf = np.zeros(n_sensors)
    self._mirror = policy_lib.mirror_sensors(n_sensors) if self.params.bilateral else None
    self._motion = np.zeros(3)
    self._no_interaction = np.zeros(len(nodes.interactions))
    self.reflexes = reflexes_lib.Reflexes(self.vocabulary, nodes.interactions)
    self._acting = untaught_lib.ActingState(nodes, self.params.untaught_conjunction)
    self._drive_goals = np.zeros(len(nodes_lib.DRIVES))
    self._leaves_for = [nodes_lib.DRIVES.index(d) for d in LEAVES_FOR]
    self._need_alone = np.zeros(n_goals)
    self._credit = None          # (goal, output) of the last policy-driven movement
    self._credit_goals = np.zeros(n_goals)   # and G then ('all-goals' reinforcement)
    self._value_row = np.zeros(n_sensors)
    self.detection = 0           # the agent's D (teacher's state while observing)
    self.own_detection = 0
    self.active_goal = None
    self.motion_source = 'none'
    self._scan = 0
    self._wall_way = None        # the way of the current bout of turning from a wall
    self._wall_steps = 0         # and how many steps it has lasted
    self._mode = None
    self.mode = mode

  @property
  def credit(self):
    """(goal, output) of the last policy-driven movement, which the next reinforcement
    credits; None when the last step moved no output by the Policy."""
    return self._credit

  # -- modes ---------------------------------------------------------------------------

  @property
  def mode(self):
    """Current mode: 'observe', 'imitate' or 'perform'."""
    return self._mode

  @mode.setter
  def mode(self, mode):
    """Switches mode; entering 'observe' selects a random un-used goal (Algorithm 1 step 1)."""
    if mode not in MODES:
      raise ValueError(f'unknown mode {mode!r}: modes are {list(MODES)}')
    if mode == 'observe' and self.teacher is None:
      raise ValueError('observe mode needs a teacher index (Agent(..., teacher=k))')
    if mode == self._mode:
      return
    self._mode = mode
    self._credit = None
    if mode == 'observe':
      n = self.networks
      self.learner.select(self.rng, n.sequence.weights, n.value.weights)
    else:
      self.learner.stop()

  # -- one step ------------------------------------------------------------------------

  def act(self, observation):
    """Reads this agent's observation dict and returns its action vector."""
    p = self.adapter.percept(observation)
    n, nodes = self.networks, self.nodes
    learning = self._mode != 'perform'
    self.own_detection = n.detection.detect(p.touching, p.holding, p.carry_bump)
    grin, grimace = self._drives_and_vicarious(p, learning)
    if self._mode == 'observe':
      motion, inter = self._observe(p)
    else:
      motion, inter = self._pursue(p)
    if self.params.wall_reflex:
      motion = self._turn_from_wall(p, motion)
    self._prev_sensors[:] = p.vision
    return self.adapter.action(motion, inter, grin, grimace)

  def _drives_and_vicarious(self, p, learning):
    """Drive goals from the body, event-based and vicarious Value learning, emotes."""
    drives, delta = p.body, self._drive_delta
    if self._prev_drives is None:
      self._prev_drives = drives.copy()
    np.subtract(drives, self._prev_drives, out=delta)
    self._prev_drives[:] = drives
    own = p.events[self.index]
    own_event = ufuncs.any_of(own)
    v = self.networks.value.weights
    thr = self.params.large_change
    if learning and own_event:
      mask = value_lib.sensor_mask((own > 0.5).any(axis=0))
      for k in range(len(nodes_lib.DRIVES)):
        value_lib.value_learning(v, k, delta[k], mask, thr)
    grin, grimace = vicarious_lib.emotes(delta, own_event, thr)
    vic_delta, types = self.vicarious.update(p.events, p.emotes, self.index)
    if learning and types is not None:
      value_lib.value_learning(v, self._vic, vic_delta, value_lib.sensor_mask(types), thr)
    return grin, grimace

  def _observe(self, p):
    """Observe mode: Detection-Model, Algorithm 1 on the teacher's events, follow; an
    urgent need leaves to be relieved (`_leave_for_need`). Returns (motion, interactions)."""
    n, t = self.networks, self.teacher
    state = n.detection_model.forward(p.others_touching[t], p.others_holding[t],
                                      p.others_carry_bump[t], p.others_visible[t] > 0.5)
    events = p.events[t]
    if ufuncs.any_of(events):
      a = n.interaction_model.forward(events)
      mask = value_lib.sensor_mask((events > 0.5).any(axis=0))
      self.learner.on_event(self.rng, n.sequence, n.interaction, n.value, a, mask,
                            skip_known=self.params.judges_observation)
      self.seen_enough.on_event(self.learner.last_step)
    self.learner.history.update(state)
    self.seen_enough.on_state(state)
    self.detection = state
    g, nd = self.goals, len(nodes_lib.DRIVES)
    g[:] = 0.0
    g[:nd] = arbitration.drive_goals(p.body, self.params.drive_urgent, self._drive_goals)
    if self.learner.goal is not None:
      g[self.learner.goal] = 1.0
    need = arbitration.in_control(g, nd)
    if need in self._leaves_for and arbitration.urgent_need(g, need, nd):
      return self._leave_for_need(p, need)
    self.active_goal = self.learner.goal
    self.motion_source = 'follow'
    if self.params.judges_observation and self.seen_enough.enough(self.learner.steps):
      self.mode = 'imitate'
    return (follow_lib.follow(p.vision[self._agent_sensors], self._motion,
                              self.params.follow_distance), self._no_interaction)

  def _leave_for_need(self, p, need):
    """Observe mode with urgent need `need` in control: (motion, interactions).

    Model choice (section 6's interrupted learner): the agent stops following.
    Where the need values something in view (its Value row, from its own meals or
    innate), the Policy Network steers to it with the need as its only active goal (the
    un-used goal being learned has no place in the Policy yet; no Policy learning: it is
    off while observing); otherwise it searches with the innate wander. Its only
    interactions are the innate reflexes (eat, drink); the Interaction Network does not
    act while observing. The un-used goal selected when it left stays selected: it loses
    control to the need (`arbitration`: ties go to a drive) and learned nothing, and it
    falls at the next event the agent can learn from, after it is back or while it eats
    with the teacher in view. Events it does see while away are learned as always (an
    event is learned only when the teacher's last change of state was seen too).
    """
    self.active_goal = need
    nothing = self._no_interaction
    inter = self.reflexes.apply(nothing, p.touching, p.holding, p.body, True)
    n = self.networks
    valued = n.value.weights[need] != 0
    if not ufuncs.any_of(p.vision[valued]):
      return self._wander(), inter
    alone = self._need_alone
    alone[:] = 0.0
    alone[need] = self.goals[need]
    out = n.policy.forward(p.vision, alone, self._gate())
    if ufuncs.max_of(out) < self.params.idle_output:
      return self._wander(), inter
    motion = self._motion
    motion[:] = out
    explore(self.rng, motion, self.params)
    self.motion_source = 'policy'
    return motion, inter

  def _pursue(self, p):
    """Imitate/perform: goals from the Sequence Network, Policy (learning), interactions."""
    n = self.networks
    d = self._acting.of(self.own_detection, n.sequence.weights, n.interaction.weights)
    self.detection = d
    g = self.goals
    np.copyto(g, n.sequence.forward(d))
    nd = len(nodes_lib.DRIVES)
    g[:nd] += arbitration.drive_goals(p.body, self.params.drive_urgent, self._drive_goals)
    if ufuncs.any_of(n.value.weights[self._vic]):
      g[self._vic] += self.vicarious.level
    if self._mode == 'imitate' and self._credit is not None:
      goal, out = self._credit
      if self.params.reinforcement == 'all-goals':
        row = value_lib.reinforcement_row(n.value.weights, self._credit_goals,
                                          self._value_row)
      else:
        row = n.value.weights[goal]
      policy_lib.reinforcement(row, self._prev_sensors, p.vision, self._reinf)
      policy_lib.policy_learning(n.policy.weights, self._reinf, goal, out,
                                 self.params.policy_rate, self._mirror)
    self._credit = None
    best = arbitration.in_control(g, nd)
    urgent = arbitration.urgent_need(g, best, nd)
    if g[best] <= self.params.goal_active:
      self.active_goal = None
      return self._wander(), self._interactions(p, d, urgent)
    self.active_goal = best
    if urgent and ufuncs.any_of(p.holding):
      # A need in control puts the held disc down first (`reflexes`), searching until
      # the drop is allowed: approaching food with a disc in front pushes the food away
      # and, at the reach walls, where no disc may be dropped, never ends.
      return self._wander(), self._interactions(p, d, urgent)
    valued = n.value.weights[best] != 0
    if ufuncs.any_of(valued) and not ufuncs.any_of(p.vision[valued]):
      # Nothing this goal cares about is in view: search instead of obeying the random
      # weights of sensors the goal does not value.
      return self._wander(), self._interactions(p, d, urgent)
    out = n.policy.forward(p.vision, g, self._gate())
    if ufuncs.max_of(out) < self.params.idle_output:
      return self._wander(), self._interactions(p, d, urgent)
    motion = self._motion
    motion[:] = out
    explore(self.rng, motion, self.params)
    self._credit = (best, int(motion.argmax()))
    if self.params.reinforcement == 'all-goals':
      self._credit_goals[:] = g
    self.motion_source = 'policy'
    return motion, self._interactions(p, d, urgent)

  def _gate(self):
    """The Policy's value gate this step (None when `Params.value_gated` is off)."""
    if not self.params.value_gated:
      return None
    return policy_lib.value_gate(self.networks.value.weights)

  def _interactions(self, p, d, urgent):
    """The Interaction Network's outputs for state `d` plus the innate reflexes (`urgent`:
    an urgent need is in control)."""
    return self.reflexes.apply(self.networks.interaction.forward(d), p.touching,
                               p.holding, p.body, urgent)

  def _turn_from_wall(self, p, motion):
    """The innate turn away from a wall felt in front (`wall_reflex`), uncredited."""
    if not wall_reflex_lib.felt(p.touching_wall):
      self._wall_way = None
      return motion
    if self._wall_way is None:                    # a bout of turning away begins
      self._wall_way = wall_reflex_lib.direction(p.touching_wall, self._scan)
      self._wall_steps = 0
    way = wall_reflex_lib.way_now(self._wall_way, self._wall_steps)
    self._wall_steps += 1
    if way is None:
      return motion
    self._credit = None
    self.motion_source = 'wall'
    return wall_reflex_lib.turn_away(self._motion, way)

  def _wander(self):
    """Innate wander movement (no credit to the Policy); bouts alternate their direction."""
    if self.motion_source != 'wander':
      self._scan = 1 - self._scan
    self.motion_source = 'wander'
    return wander_lib.wander(self.rng, self._motion, self._scan)

  def forget_sequence(self):
    """Clears what sequence learning set (Sequence, Interaction, Value) and starts over.

    For an experimenter who repeats a demonstration the learner did not see whole; the
    Policy Network (which observation does not change) is kept.
    """
    n = self.networks
    for net in (n.sequence, n.interaction, n.value):
      net.weights[:] = 0.0
    self.learner = sequence_lib.SequenceLearner(self.nodes)
    self.seen_enough = seen_enough_lib.SeenEnough(self.nodes)
    if self._mode == 'observe':
      self.learner.select(self.rng, n.sequence.weights, n.value.weights)

  # -- inspection and storage ------------------------------------------------------------

  def state_summary(self):
    """Dict for overlays: mode, detection state, own detection, active and learning goal."""
    nodes = self.nodes
    name = lambda i: None if i is None or i < 0 else nodes.detection[i]
    goal = lambda i: None if i is None else nodes.goals[i]
    return {'mode': self._mode, 'detection': name(self.detection),
            'own_detection': name(self.own_detection), 'goal': goal(self.active_goal),
            'learning_goal': goal(self.learner.goal), 'motion': self.motion_source}

  def figure8(self, goal, sense_type='brown'):
    """The 12 Policy weights of Figures 8-9 from `sense_type`'s sensors through `goal`."""
    return self.networks.policy.figure8(goal, sense_type)

  def save(self, path):
    """Saves this agent's weights (with node names) to the .npz file `path`."""
    from vimaxson_mj.brain import storage
    storage.save(path, {'agent': self})

  def load(self, path):
    """Loads weights saved by `save`; ValueError says which names or shapes differ."""
    from vimaxson_mj.brain import storage
    storage.load(path, {'agent': self})


def check_rng(rng):
  """Raises ValueError unless `rng` is a numpy.random.Generator."""
  if not isinstance(rng, np.random.Generator):
    raise ValueError(f'rng must be a numpy.random.Generator, got {type(rng).__name__}')


def make_learner(vocabulary, rng, index=1, teacher=0, n_unused=nodes_lib.MIN_UNUSED_GOALS,
                 mode='observe', params=None, conjunctive=False):
  """A learner as in section 5: Policy weights uniform in [0, 0.1), all else 0;
  `conjunctive` gives it conjunctive detection (section 6.2)."""
  if n_unused < nodes_lib.MIN_UNUSED_GOALS:
    raise ValueError(f'a learner needs at least {nodes_lib.MIN_UNUSED_GOALS} un-used goal '
                     f'nodes, got {n_unused}')
  check_rng(rng)
  nodes = nodes_lib.Nodes(vocabulary, n_unused=n_unused, conjunctive=bool(conjunctive))
  shape = (len(nodes.sensors), len(nodes.goals), len(nodes.outputs))
  policy = rng.uniform(0.0, INITIAL_POLICY_MAX, shape)
  return Agent(nodes, index, rng, mode=mode, teacher=teacher, params=params, policy=policy)
