"""Scripted observation streams of a teacher, as a learner would see them (no physics).

A *frame* is the learner's observation dict in which the teacher's tactile rows hold a
given state and ``events`` holds the teacher's events of that step. ``SymbolicWorld``
produces such frames by running a real teacher agent against a symbolic tactile world:
an approach goal is reached after a few steps, interactions change what is held or
touched exactly as the world's rules say.
"""

import numpy as np

from vimaxson_mj import contract
from vimaxson_mj.brain import adapter as adapter_lib


def frame(vocabulary, observer, actor, touching=(), holding=None, carry_bump=(),
          events=(), visible=True):
  """The observer's observation with agent `actor`'s tactile state and events.

  `events` is a sequence of (interaction, sense type of the object after it).
  """
  obs = adapter_lib.empty_observation(vocabulary, observer)
  ti = vocabulary.sense_type_index
  row = contract.agent_row(vocabulary.n_agents, observer, actor)
  if visible:
    obs['others_visible'][row] = 1.0
    for t in touching:
      obs['others_touching'][row, ti(t)] = 1.0
    if holding is not None:
      obs['others_holding'][row, ti(holding)] = 1.0
    for t in carry_bump:
      obs['others_carry_bump'][row, ti(t)] = 1.0
    for interaction, t in events:
      obs['events'][row, vocabulary.interactions.index(interaction), ti(t)] = 1.0
  return obs


def wall_pass(vocabulary, observer=1, teacher=0):
  """One pass of the wall sequence as the learner sees it, as four parts (lists of frames).

  Part k ends with the frame of the k-th event and starts with the state before the last
  change of state preceding that event, so every part can be learned on its own.
  """
  f = lambda **kw: frame(vocabulary, observer, teacher, **kw)
  part1 = ([f() for _ in range(3)] + [f(touching=('red',)) for _ in range(2)]
           + [f(holding='red', events=(('pick_up', 'red'),))])
  part2 = ([f(holding='red') for _ in range(3)]
           + [f(holding='red', carry_bump=('brown',)) for _ in range(2)]
           + [f(holding='brown', carry_bump=('brown',), events=(('colour_brown', 'brown'),))])
  part3 = ([f(holding='brown') for _ in range(3)]
           + [f(holding='brown', carry_bump=('green',))]
           + [f(holding='green', carry_bump=('green',), events=(('colour_green', 'green'),))])
  part4 = ([f(holding='brown', carry_bump=('green',))]
           + [f(holding='green', carry_bump=('green',), events=(('colour_green', 'green'),))]
           + [f(touching=('green',), events=(('drop', 'green'),))])
  return part1, part2, part3, part4


def wall_stream(vocabulary, observer=1, teacher=0):
  """The uninterrupted pass: parts 1-3, then part 4 without its repeated first frames."""
  p1, p2, p3, p4 = wall_pass(vocabulary, observer, teacher)
  tail = [frame(vocabulary, observer, teacher, touching=('green',)) for _ in range(2)]
  return p1 + p2 + p3 + p4[2:] + tail


class SymbolicWorld:
  """A teacher agent acting in a symbolic tactile world, observed by a learner."""

  APPROACH_STEPS = 3

  def __init__(self, vocabulary, teacher, observer=1):
    """Teacher agent `teacher` (its index is its agent row) holding and touching nothing."""
    self.vocabulary, self.teacher, self.observer = vocabulary, teacher, observer
    self.holding, self.contact = None, None
    self._approach = 0
    self.events = []

  def _tactile(self):
    """(touching, holding, carry_bump) sense-type tuples of the current state."""
    if self.holding is None:
      return ((self.contact,) if self.contact else ()), None, ()
    return (), self.holding, ((self.contact,) if self.contact else ())

  def teacher_observation(self):
    """The teacher's own observation dict."""
    v, i = self.vocabulary, self.teacher.index
    touching, holding, bump = self._tactile()
    own = frame(v, i, i, touching, holding, bump, self.events)
    for key in ('touching', 'holding', 'carry_bump'):
      own[key][:] = own[f'others_{key}'][0]        # its own row
    return own

  def learner_observation(self):
    """What the observer sees of the teacher this step."""
    touching, holding, bump = self._tactile()
    return frame(self.vocabulary, self.observer, self.teacher.index, touching, holding,
                 bump, self.events)

  def step(self):
    """Lets the teacher act once; returns the events it performed (interaction, type)."""
    action = self.teacher.act(self.teacher_observation())
    names = self.vocabulary.interactions
    fired = [names[k] for k in np.flatnonzero(action[3:3 + len(names)] > 0.5)]
    self.events = [e for e in (self._apply(a) for a in fired) if e is not None]
    goal = self.teacher.state_summary()['goal']
    if goal is None and not fired:
      self.contact = None                       # wandered off whatever it touched
    elif goal is not None and goal.startswith('Approach_'):
      self._approach += 1
      if self._approach >= self.APPROACH_STEPS:
        self.contact, self._approach = goal[len('Approach_'):].lower(), 0
    return self.events

  def _apply(self, interaction):
    """Applies one interaction; returns its event or None when it did not apply."""
    if interaction == 'pick_up' and self.holding is None and self.contact:
      self.holding, self.contact = self.contact, None
      return ('pick_up', self.holding)
    if interaction == 'drop' and self.holding is not None:
      self.holding, self.contact = None, self.holding
      return ('drop', self.contact)
    if interaction.startswith('colour_'):
      colour = interaction[len('colour_'):]
      if self.holding is not None:
        self.holding = colour
        return (interaction, colour)
      if self.contact:
        self.contact = colour
        return (interaction, colour)
    if interaction in ('eat', 'drink') and self.contact in ('food', 'water'):
      kind, self.contact = self.contact, None
      return (interaction, kind)
    return None
