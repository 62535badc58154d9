"""A tiny kinematic test world without physics: point agents and discs on a plane.

Units are the paper's (agent diameter 12 units). Vision follows the observation contract
(distance = clip(1 - gap / range, 0, 1), angle = 1 - |bearing| / 90 deg, closest object per
type and half-field, left = bearing > 0). Motion follows the paper's model (net turn TL -
TR degrees, forward MF + 0.1 (TL + TR) units). A disc that the agent touches, or that
it has left far behind, is moved to a fresh random place (``respawn``), so one episode
holds many approaches; it is unseen for the one observation after the move, as if taken
away and a new one put down (a jump of the sensors is not a movement of the agent).
"""

import numpy as np

from vimaxson_mj.brain import adapter as adapter_lib

AGENT_RADIUS = 6.0
DISC_RADIUS = 4.0
SENSOR_RANGE = 280.0   # the world's default: the diagonal of a 4 m arena, 1 unit = 2 cm


class KinematicWorld:
  """One agent (index `index` of the vocabulary's agents) and discs of given sense types."""

  def __init__(self, vocabulary, rng, disc_types=('brown',), index=0,
               spawn=(20.0, 120.0), sensor_range=SENSOR_RANGE):
    """Agent at the origin facing +x; each disc at a random place `spawn` units away."""
    self.vocabulary, self.rng, self.index = vocabulary, rng, index
    self.types = np.array([vocabulary.sense_type_index(t) for t in disc_types])
    self.spawn, self.range = spawn, sensor_range
    self.pos = np.zeros(2)
    self.heading = 0.0                       # degrees, counter-clockwise
    self.discs = np.zeros((len(self.types), 2))
    self.touches = 0
    self.types.flags.writeable = False       # read as a list below (`_type_list`)
    self._type_list = self.types.tolist()
    self._type_index = {}                    # sense type name -> index, as asked
    self._hidden = [False] * len(self.types)
    self._empty = adapter_lib.empty_observation(vocabulary, index)   # copied each step
    self._geometry_key = None
    for k in range(len(self.types)):
      self.respawn(k)

  def respawn(self, k):
    """Moves disc k to a uniformly random direction and distance in `spawn`."""
    r = self.rng.uniform(*self.spawn)
    a = self.rng.uniform(0, 2 * np.pi)
    self.discs[k] = self.pos + r * np.array([np.cos(a), np.sin(a)])
    self._hidden[k] = True

  def geometry(self):
    """Gaps (surface to surface) and bearings (degrees, wrapped) of every disc, worked out
    again only when the agent or a disc has moved since the last call."""
    return self._measured()[0]

  def _measured(self):
    """(geometry(), the same gaps and bearings as lists of floats): the per-disc loops
    below read floats, which compare and combine exactly as the arrays' elements do."""
    key = (self.pos.tobytes(), self.heading, self.discs.tobytes())
    if key != self._geometry_key:
      gap, bearing = self._measure()
      self._geometry_key = key
      self._geometry = (gap, bearing), (gap.tolist(), bearing.tolist())
    return self._geometry

  def _measure(self):
    """Gaps and bearings of every disc from where the agent and the discs are now."""
    rel = self.discs - self.pos
    gap = np.hypot(rel[:, 0], rel[:, 1]) - AGENT_RADIUS - DISC_RADIUS
    bearing = np.degrees(np.arctan2(rel[:, 1], rel[:, 0])) - self.heading
    bearing = (bearing + 180.0) % 360.0 - 180.0
    return gap, bearing

  def observation(self):
    """The agent's observation dict (contract of brain/adapter.py)."""
    obs = {k: v.copy() for k, v in self._empty.items()}
    vision = obs['vision']
    gap, bearing = self._measured()[1]
    best = {}
    for k, t in enumerate(self._type_list):
      if abs(bearing[k]) > 90.0 or self._hidden[k]:
        continue
      side = 0 if bearing[k] > 0 else 1
      if (t, side) not in best or gap[k] < gap[best[(t, side)]]:
        best[(t, side)] = k
    for (t, side), k in best.items():
      # min/max: np.clip's value for every number (and NaN) without its call.
      vision[4 * t + 2 * side] = min(max(1.0 - max(gap[k], 0.0) / self.range, 0.0), 1.0)
      vision[4 * t + 2 * side + 1] = 1.0 - abs(bearing[k]) / 90.0
    return obs

  def sees(self, sense_type):
    """True when a disc of `sense_type` is in the agent's field of view."""
    i = self._type_index.get(sense_type)
    if i is None:
      i = self._type_index[sense_type] = self.vocabulary.sense_type_index(sense_type)
    _, bearing = self._measured()[1]
    return any(t == i and abs(b) <= 90.0 for t, b in zip(self._type_list, bearing))

  def step(self, action):
    """Applies the action's motion; respawns touched discs. Returns how many were touched."""
    self._hidden = [False] * len(self._type_list)
    # min/max: np.clip's value for every number (and NaN) without its call.
    tl, tr, mf = (min(max(a, 0.0), 4.0) for a in action[:3].tolist())
    self.heading += tl - tr
    forward = mf + 0.1 * (tl + tr)
    h = np.radians(self.heading)
    self.pos = self.pos + forward * np.array([np.cos(h), np.sin(h)])
    gap, _ = self._measured()[1]
    far = self.spawn[1] + 60.0
    touched = sum(g <= 0.0 for g in gap)
    for k in [k for k, g in enumerate(gap) if g <= 0.0 or g > far]:
      self.respawn(k)
    self.touches += touched
    return touched
