"""A scripted wall builder that reads only its own observation: the world's demo driver.

It follows the wall sequence of section 5 with hand-written rules instead of networks
(the VI-MAXSON teacher lives in ``vimaxson_mj.brain``): holding nothing it approaches
red and picks up on touch; holding red it approaches brown and colours the disc brown on
the bump; holding brown it approaches green and colours the disc green on the bump;
holding green it drops. Useful to exercise the world and to show it in a video.
"""

import numpy as np

from vimaxson_mj import motion


class ScriptedBuilder:
  """Hand-written wall-building policy over one agent's observation dict."""

  AIM_DEG = 20.0

  def __init__(self, vocabulary, rng=None):
    """`rng` (a numpy Generator) adds a little wander when nothing is in view."""
    self.vocabulary = vocabulary
    self._rng = rng or np.random.default_rng(0)
    v = vocabulary
    self._index = {t: v.sense_type_index(t) for t in ('red', 'brown', 'green')}

  def target(self, observation):
    """(colour to approach, interaction to trigger or None) for the current state."""
    t = self._index
    holding, bump, touching = (observation['holding'], observation['carry_bump'],
                               observation['touching'])
    if holding[t['green']]:
      return None, 'drop'
    if holding[t['brown']]:
      return 'green', 'colour_green' if bump[t['green']] else None
    if holding[t['red']]:
      return 'brown', 'colour_brown' if bump[t['brown']] else None
    return 'red', 'pick_up' if touching[t['red']] else None

  def steer(self, observation, colour):
    """[TL, TR, MF] that turns toward the closest `colour` in view, then drives at it.

    The heading error is read off the angle sensors (1 - activation is the bearing in
    units of 90 degrees); the agent turns at up to 4 degrees a step and drives forward
    only once the target lies within `AIM_DEG` of its heading.
    """
    dl, al, dr, ar = observation['vision'][self.vocabulary.vision_slice(colour)]
    if dl == 0 and dr == 0:
      return np.array([motion.MAX_TURN_DEG, 0.0, 0.5 * self._rng.random()])
    error = 90.0 * ((1 - al) if dl >= dr else -(1 - ar))   # degrees, + = to the left
    turn = np.clip(error, -motion.MAX_TURN_DEG, motion.MAX_TURN_DEG)
    forward = motion.MAX_FORWARD_UNITS * max(0.0, 1 - abs(error) / self.AIM_DEG)
    return np.array([max(turn, 0.0), max(-turn, 0.0), forward])

  def __call__(self, observation):
    """The action vector for `observation`."""
    action = np.zeros(len(self.vocabulary.actions))
    colour, interaction = self.target(observation)
    if colour is not None:
      action[:3] = self.steer(observation, colour)
    if interaction is not None:
      action[self.vocabulary.action_index(interaction)] = 1.0
    return action
