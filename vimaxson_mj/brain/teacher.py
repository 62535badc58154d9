"""Teachers built from a goal sequence given as data (paper section 5, docs/model.md).

A ``GoalSequence`` is two tables over detection-node names: detection state -> the sense
type to approach (a goal), and detection state -> the interaction to perform (vocabulary
name, e.g. ``pick_up``, ``colour_brown``). ``make_teacher`` turns one into an agent in
``perform`` mode whose Sequence, Interaction and Value weights encode it and whose Policy
has hand-set weights for every approach goal; any sequence over the palette (or food,
water, sharp) needs no code change. Nothing of the learner knows these tables.

Hand-set approach weights (model choice) for goal ``Approach_X``, all others 0:

* ``XAL -> Turn_Left`` = ``XAR -> Turn_Right`` = 1 (turn toward the side the disc is on);
* ``XDL -> Turn_Left`` = ``XDR -> Turn_Right`` = 1 (turn harder when close, so a near disc
  seen at the side is not circled);
* by default (``forward_drive=False``) no ``Move_Forward`` weights: like the learner of
  Figures 8-9 the teacher approaches by turning back and forth (each degree turned moves
  it 0.1 unit forward). This is the pattern the paper's learner ends with (angle and
  distance weights to the same-side turn, Move_Forward not risen), so a trained learner
  can rival its teacher, as the paper's conclusion says it does.
* with ``make_teacher(..., forward_drive=True)`` also ``XAL -> Move_Forward`` = ``XAR ->
  Move_Forward`` = 0.5 and ``XDL -> Move_Forward`` = ``XDR -> Move_Forward`` = 0.25
  (drive forward, more when the disc is ahead and far). An earlier measurement (not
  repeated since exploration changed) found this teacher 2.6 times faster in case A than
  the default one, and no learner could catch up (case B took as long as case A).

Needs (``make_teacher(..., needs=...)``, model choice): a table drive -> sense type, e.g.
``SURVIVAL_NEEDS`` = Hunger -> food, Thirst -> water, gives the drive's goal node the same
hand-set approach weights and Value weight +1 for that type, so a teacher whose need takes
control (`arbitration`) walks to food or water and its innate reflex eats or drinks. By
default a teacher has none (the wall teacher of section 5).

The teacher explores as ``agent.Params`` says (default ``'all'``: U(0, 0.05) on each of
the three motion outputs). A teacher of either design in the kinematic test world
reaches a disc from any start in view. Value ``Approach_X <-> X sensors`` = +1.
"""

import dataclasses

import numpy as np

from vimaxson_mj.brain import agent as agent_lib
from vimaxson_mj.brain import nodes as nodes_lib

#: Hand-set approach weights: (sensor offset in DL, AL, DR, AR order, output index, w).
APPROACH_WEIGHTS = (
    (1, 0, 1.0), (3, 1, 1.0),        # angle -> same-side turn
    (0, 0, 1.0), (2, 1, 1.0),        # distance -> same-side turn
)
#: Added with ``forward_drive=True``: angle and distance -> Move_Forward (same order).
FORWARD_WEIGHTS = (
    (1, 2, 0.5), (3, 2, 0.5),        # angle -> Move_Forward
    (0, 2, 0.25), (2, 2, 0.25),      # distance -> Move_Forward
)


@dataclasses.dataclass(frozen=True)
class GoalSequence:
  """A goal sequence: (detection state, sense type to approach) and (state, interaction)."""

  goals: tuple
  interactions: tuple

  def __post_init__(self):
    object.__setattr__(self, 'goals', tuple(tuple(x) for x in self.goals))
    object.__setattr__(self, 'interactions', tuple(tuple(x) for x in self.interactions))
    states = [s for s, _ in self.goals]
    if len(set(states)) != len(states):
      raise ValueError(f'a detection state has two goals in {self.goals}')
    states = [s for s, _ in self.interactions]
    if len(set(states)) != len(states):
      raise ValueError(f'a detection state has two interactions in {self.interactions}')
    for state, action in self.interactions:
      check_learnable_colouring(state, action)

  def targets(self):
    """Distinct sense types approached, in order of first appearance."""
    return tuple(dict.fromkeys(t for _, t in self.goals))


def check_learnable_colouring(state, action):
  """ValueError if `action` in `state` colours a touched or bumped disc of type X with
  another colour: the learner's Value weights go to the colour *after* the event (the
  event carries it), so it would learn to approach the new colour instead of X."""
  if not action.startswith('colour_'):
    return
  colour = action[len('colour_'):]
  for kind in ('Touching_', 'Carry_Bump_'):
    if state.startswith(kind) and '_Holding_' not in state:
      about = state[len(kind):].lower()
      if about != colour:
        raise ValueError(
            f'{state} -> {action} cannot be learned from observation: a learner values '
            f'the colour a disc has after the event ({colour}), so it would learn to '
            f'approach {colour} instead of {about}; colour with {about}, or colour the '
            'held disc in a Holding_ state')


#: The wall sequence of section 5 (docs/model.md).
WALL_SEQUENCE = GoalSequence(
    goals=(('Null', 'red'), ('Holding_Red', 'brown'), ('Holding_Brown', 'green')),
    interactions=(('Touching_Red', 'pick_up'), ('Carry_Bump_Brown', 'colour_brown'),
                  ('Carry_Bump_Green', 'colour_green'), ('Holding_Green', 'drop')))


#: The needs of a surviving teacher: drive goal -> the sense type that relieves it.
SURVIVAL_NEEDS = (('Hunger', 'food'), ('Thirst', 'water'))


def set_approach_policy(policy, goal, sense_type, forward_drive=False):
  """Writes the hand-set approach weights (plus forward drive) for `sense_type` via `goal`."""
  g = policy.nodes.goal(goal)
  base = policy.nodes.sensors_of(sense_type).start
  weights = APPROACH_WEIGHTS + (FORWARD_WEIGHTS if forward_drive else ())
  for offset, out, w in weights:
    policy.weights[base + offset, g, out] = w


def conjunctive_names(sequence, nodes):
  """{``Carry_Bump_X`` state of `sequence`: its ``Carry_Bump_X_Holding_Y`` states}, one for
  every Y whose ``Holding_Y`` state approaches X (the disc held when X is bumped);
  ValueError if no goal approaches X while holding."""
  held_type = {nodes_lib.detection_node('Holding', t): t for t in nodes.tactile_types}
  bump_type = {nodes_lib.detection_node('Carry_Bump', t): t for t in nodes.tactile_types}
  holders = {}
  for state, target in sequence.goals:
    if state in held_type and held_type[state] != target:
      holders.setdefault(target, []).append(held_type[state])
  names = {}
  for state in dict.fromkeys(s for s, _ in sequence.goals + sequence.interactions):
    if state in bump_type:
      bumped = bump_type[state]
      if not holders.get(bumped):
        raise ValueError(f'{state}: no goal approaches {bumped} while holding a disc, so '
                         'conjunctive detection cannot tell what is held when it is bumped')
      names[state] = [nodes_lib.conjunction(bumped, h) for h in holders[bumped]]
  return names


def conjoin(sequence, nodes):
  """`sequence` for conjunctive detection: each ``Carry_Bump_X`` state replaced by its
  `conjunctive_names`."""
  names = conjunctive_names(sequence, nodes)
  split = lambda state: names.get(state, [state])
  return GoalSequence(
      goals=tuple((c, t) for s, t in sequence.goals for c in split(s)),
      interactions=tuple((c, a) for s, a in sequence.interactions for c in split(s)))


def make_teacher(sequence, vocabulary, rng, index=0, params=None, forward_drive=False,
                 needs=(), conjunctive=False):
  """A teacher agent (mode 'perform') whose networks encode `sequence`.

  `forward_drive` adds the Move_Forward approach weights, `needs` (drive, sense type)
  pairs the hand-set approach of each drive's relief (module docstring); `conjunctive`
  gives it conjunctive detection (`conjoin` rewrites the sequence).
  """
  if not isinstance(sequence, GoalSequence):
    raise ValueError(f'sequence must be a GoalSequence, got {type(sequence).__name__}')
  for name, flag in (('forward_drive', forward_drive), ('conjunctive', conjunctive)):
    if not isinstance(flag, (bool, np.bool_)):
      raise ValueError(f'{name} must be True or False, got {flag!r}')
  nodes = nodes_lib.Nodes(vocabulary, approach=sequence.targets(), n_unused=0,
                          conjunctive=bool(conjunctive))
  if conjunctive:
    sequence = conjoin(sequence, nodes)
  params = params or agent_lib.Params(noise=agent_lib.TEACHER_NOISE)
  teacher = agent_lib.Agent(nodes, index, rng, mode='perform', params=params)
  n = teacher.networks
  for target in sequence.targets():
    goal = nodes_lib.approach_goal(target)
    set_approach_policy(n.policy, goal, target, forward_drive)
    n.value.set_type(goal, target, 1.0)
  for drive, target in needs:
    if drive not in nodes_lib.DRIVES:
      raise ValueError(f'unknown drive {drive!r} in needs: drives are {list(nodes_lib.DRIVES)}')
    set_approach_policy(n.policy, drive, target, forward_drive)
    n.value.set_type(drive, target, 1.0)
  for state, target in sequence.goals:
    n.sequence.table.set(state, nodes_lib.approach_goal(target), 1.0)
  for state, action in sequence.interactions:
    if action not in vocabulary.interactions:
      raise ValueError(f'unknown interaction {action!r} for state {state!r}: valid are '
                       f'{list(vocabulary.interactions)}')
    n.interaction.table.set(state, nodes_lib.node_name(action), 1.0)
  return teacher
