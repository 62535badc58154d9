"""Emotive signals and vicarious learning (paper section 3).

* Emotes: an agent grins when an act of its own makes one of its goal nodes drop, and
  grimaces when one rises. Model choice: the goal nodes that count are the drives
  (Hunger, Thirst, Pain, read from the body), "an act of its own" is an own event seen on
  the same step, and "drop"/"rise" is a change of at least ``value.LARGE_CHANGE``. The
  falls of un-used goal nodes during sequence learning are a procedural mechanism, not an
  internal state, and raise no emote (otherwise every observed teacher step would make the
  observer's Vicarious node learn too, which Figure 7 does not show).
* Vicarious node: rests at ``VIC_REST`` = 0.5; on a step where a grin of another agent is
  seen it falls to 0, on a seen grimace it rises to 1 (both: stays at rest), and it
  returns to rest on the next step. The fall/rise triggers Value learning for the
  Vicarious goal on the object(s) of the interaction the emoting agent performed on the
  same or the previous step (the emote follows the act by one control step).
* Model choice: the Vicarious node drives the Policy Network only once it values something
  (a non-zero Value weight); before that it is inert, so an agent with nothing to do
  wanders instead of following the random initial weights of the Vicarious sub-network.
"""

import numpy as np

from vimaxson_mj import ufuncs
from vimaxson_mj.brain.networks import value as value_lib

VIC_REST = 0.5


def emotes(drive_delta, own_event, threshold=value_lib.LARGE_CHANGE):
  """(grin, grimace) for one step: a drive fell / rose by >= threshold with an own event."""
  if not own_event:
    return False, False
  return bool((drive_delta <= -threshold).any()), bool((drive_delta >= threshold).any())


def vicarious_level(grin_seen, grimace_seen, rest=VIC_REST):
  """Activation of the Vicarious node on a step with the given seen emotes."""
  if grin_seen and not grimace_seen:
    return 0.0
  if grimace_seen and not grin_seen:
    return 1.0
  return rest


class VicariousNode:
  """The Vicarious goal node and the memory of each agent's last seen objects."""

  def __init__(self, n_agents, n_types, rest=VIC_REST):
    """A node at rest, with no remembered events."""
    self.rest = rest
    self.level = rest
    self._none = np.zeros((n_agents, n_types), dtype=bool)
    self._last = self._none

  def update(self, events, emotes_seen, self_index):
    """Updates the level from other agents' seen emotes.

    Returns (change of level, mask over sense types of the objects the emoting agents
    interacted with on this or the previous step, or None when no emote was seen).
    """
    if not ufuncs.any_of(events):
      if not ufuncs.any_of(emotes_seen):
        delta, self.level, self._last = self.rest - self.level, self.rest, self._none
        return delta, None
      now = self._none
    else:
      now = (events > 0.5).any(axis=1)
    seen = emotes_seen > 0.5
    seen[self_index] = False
    types = None
    if seen.any():
      emoters = seen.any(axis=1)
      level = vicarious_level(seen[:, 0].any(), seen[:, 1].any(), self.rest)
      types = (now[emoters] | self._last[emoters]).any(axis=0)
    else:
      level = self.rest
    delta = level - self.level
    self.level = level
    self._last = now
    return delta, types
