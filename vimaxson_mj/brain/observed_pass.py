"""One observed pass of a goal sequence, followed on paper: what Algorithm 1 should learn.

`trace` follows a teacher's detection states from ``Null`` to its first drop (where the
demonstration ends, `protocol`) without physics: in a state with an interaction the
teacher performs it, else it approaches its goal's sense type, which makes the state
``Touching_X`` (holding nothing) or ``Carry_Bump_X`` (holding a disc of another type).
Every interaction and every approach must change the state: the teacher is memoryless, so
a state seen twice in one pass is a pass that never ends. What the layout holds is given
as sense types (``present``: any disc of that type; ``movable``: material that can be
picked up or coloured).

`predicted` turns the pass into the networks Algorithm 1 builds from it
(docs/model.md): each event's goal gets the Sequence weight from the state before the
last change (D^{t-1}), the Interaction row of the state at the event (D^t) is the
event's interaction (a later event in that state would overwrite it), and the goal's Value
weights point at the disc's type *after* the event. For the wall sequence this is the
Figure 7 table. `check_learnable` follows the learned networks as a learner would and
raises when its pass differs from the teacher's: the learner approaches what it valued,
the colour of a disc after the event, which is not always what the teacher approached (a
disc dropped against a marker of another colour is the classic case).
"""

import dataclasses
from typing import Optional

from vimaxson_mj.brain import nodes as nodes_lib

#: A pass longer than this many state changes is refused (no sequence needs as many).
MAX_CHANGES = 64


@dataclasses.dataclass(frozen=True)
class State:
  """A detection state on paper: what the body touches, what is held, what that bumps."""

  touched: Optional[str] = None
  held: Optional[str] = None
  bumped: Optional[str] = None

  @property
  def name(self):
    """The detection node's name, by the rule of `detection`."""
    if self.held is not None and self.bumped not in (None, self.held):
      return nodes_lib.detection_node('Carry_Bump', self.bumped)
    if self.held is not None:
      return nodes_lib.detection_node('Holding', self.held)
    if self.touched is not None:
      return nodes_lib.detection_node('Touching', self.touched)
    return nodes_lib.NULL

  def node(self, conjunctive=False):
    """The node's name, ``Carry_Bump_X_Holding_Y`` for a carry bump with `conjunctive`."""
    if conjunctive and self.name.startswith('Carry_Bump_'):
      return nodes_lib.conjunction(self.bumped, self.held)
    return self.name


@dataclasses.dataclass(frozen=True)
class Event:
  """One interaction of the pass: D^{t-1}, D^t, the interaction and the disc's type after."""

  previous: State
  state: State
  interaction: str
  disc_type: str


class PassError(ValueError):
  """A sequence whose pass cannot be followed to a drop (the message says where)."""


def trace(sequence, present, movable, seen=None):
  """The events of one pass of the GoalSequence `sequence` from Null to its first drop;
  the states it passes through are appended to the list `seen` if given."""
  goals, actions = dict(sequence.goals), dict(sequence.interactions)
  state, events = State(), []
  seen = [] if seen is None else seen
  previous = None
  for _ in range(MAX_CHANGES):
    if state.name in [s.name for s in seen]:
      raise PassError(f'the pass comes back to {state.name} without a drop: '
                      f'{" -> ".join(s.name for s in seen + [state])} repeats for ever')
    seen.append(state)
    if state.name in actions:
      action = actions[state.name]
      after, disc_type = _interact(state, action, movable)
      events.append(Event(previous, state, action, disc_type))
      if action == 'drop':
        return events
    elif state.name in goals:
      after = _approach(state, goals[state.name], present)
    else:
      raise PassError(f'the pass stops at {state.name}: no goal and no interaction there, '
                      'so the teacher never drops (a pass ends with the first drop)')
    previous, state = state, after
  raise PassError(f'the pass takes more than {MAX_CHANGES} changes of state')


def _approach(state, target, present):
  """The state reached by approaching `target` from `state`."""
  if target not in present:
    raise PassError(f'{state.name} approaches {target}, but the layout has no {target} '
                    f'disc (it has {sorted(present)})')
  if state.held is None:
    return State(touched=target)
  if state.held == target:
    raise PassError(f'{state.name} approaches {target} while holding a {target} disc: '
                    f'that never changes the state (a {target} disc bumping {target} is '
                    f'still {state.name})')
  return State(held=state.held, bumped=target)


def _interact(state, action, movable):
  """(the state after `action` in `state`, the disc's type after the event)."""
  where = f'{state.name} -> {action}'
  if action == 'pick_up':
    if state.held is not None or state.touched not in movable:
      raise PassError(f'{where}: nothing to pick up (only {sorted(movable)} material '
                      'discs move, and only when holding nothing)')
    return State(held=state.touched), state.touched
  if action == 'drop':
    if state.held is None:
      raise PassError(f'{where}: nothing is held')
    return State(touched=state.held), state.held
  if action.startswith('colour_'):
    colour = action[len('colour_'):]
    if state.held is not None:
      after = State(held=colour, bumped=state.bumped)
    elif state.touched in movable:
      after = State(touched=colour)
    else:
      raise PassError(f'{where}: nothing to colour (the held disc, else touched material)')
    if after.name == state.name:
      raise PassError(f'{where} leaves the state {state.name} as it is: the teacher would '
                      'colour the disc again at every step')
    return after, colour
  if action == 'eat' and state.touched == 'food':
    return State(), 'food'          # the food is eaten and reappears elsewhere
  raise PassError(f'{where}: the pass cannot follow this interaction here (drinking leaves '
                  'the water touched; eating needs Touching_Food)')


def untaught(sequence, seen):
  """The (table, index) of each entry of `sequence` that one pass through the states
  `seen` never uses: its state is not passed, or (a goal) its state interacts at once."""
  names = [s.name for s in seen]
  acting = dict(sequence.interactions)
  found = [('goals', k) for k, (state, _) in enumerate(sequence.goals)
           if state not in names or state in acting]
  return found + [('interactions', k) for k, (state, _) in enumerate(sequence.interactions)
                  if state not in names]


def learned(events):
  """The goal sequence a learner's networks encode after the pass (in the teacher's form)."""
  from vimaxson_mj.brain import teacher
  rows = {}
  for e in events:
    rows[e.state.name] = e.interaction
  return teacher.GoalSequence(goals=tuple((e.previous.name, e.disc_type) for e in events),
                              interactions=tuple(rows.items()))


def predicted(events, conjunctive=False):
  """The networks Algorithm 1 builds from `events`, in `experiment.canonical_networks`'s
  form: (sorted (Sequence rows, valued types) per goal, sorted Interaction pairs)."""
  per_goal = sorted(((e.previous.node(conjunctive),), (e.disc_type,)) for e in events)
  rows = {}
  for e in events:
    rows[e.state.node(conjunctive)] = nodes_lib.node_name(e.interaction)
  return per_goal, sorted(rows.items())


def check_learnable(events, present, movable):
  """PassError unless the networks learned from `events` perform the teacher's pass."""
  acted = {e.state.name for e in events}
  for e in events:
    if e.previous is None:
      raise PassError(f'{e.state.name} -> {e.interaction} happens before any change of '
                      'state, so Algorithm 1 has no D^{t-1} to learn it from')
    target = e.state.bumped or e.state.touched
    if e.previous.name not in acted and target != e.disc_type:
      raise PassError(
          f'{e.previous.name} approaches {target}, but a learner cannot learn that from '
          f'one pass: the goal that falls at {e.state.name} -> {e.interaction} values the '
          f'type the disc has after it ({e.disc_type}), so the learner would approach '
          f'{e.disc_type}; colour the held disc {target} on the bump before that')
  again = [(e.state.name, e.interaction) for e in trace(learned(events), present, movable)]
  if again != [(e.state.name, e.interaction) for e in events]:
    raise PassError(f'the learned networks perform another pass: {again}')
