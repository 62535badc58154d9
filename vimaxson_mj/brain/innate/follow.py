"""The hard-coded follow-the-teacher network (paper section 5, "not shown" there).

It reads the four vision sensors of the ``agent`` sense type (ADL, AAL, ADR, AAR: the
closest other agent in each half-field) and drives the movement outputs, in activation
units (1 = the full 4 degrees / 4 units):

* turn toward the side where the other agent is seen (the side whose angle activation is
  larger, i.e. nearer the heading): ``Turn = min(1, FOLLOW_TURN_GAIN * (1 - A))``, where
  1 - A is the bearing as a fraction of 90 degrees;
* move forward while farther than the kept distance: ``Move_Forward = clip((FOLLOW_DISTANCE
  - D) / FOLLOW_DISTANCE, 0, 1)`` scaled by how well the agent is ahead (A), with D the
  larger distance activation; it stops when at or closer than the kept distance, which
  leaves the teacher (and the disc it handles) in the learner's field of view;
* no agent in view: turn left on the spot (full turn) to look for it.

Model choice: ``FOLLOW_DISTANCE`` = 0.8 of distance activation (with a sensor range of R
the learner keeps a gap of 0.2 R: about 1.1 m, 4.7 agent diameters, with the world's
default range of 5.7 m), ``FOLLOW_TURN_GAIN`` = 3. With several other
agents the network follows the closest in view, which is the teacher in the paper's
two-agent experiments.
"""

FOLLOW_DISTANCE = 0.8
FOLLOW_TURN_GAIN = 3.0


def follow(agent_sensors, out, distance=FOLLOW_DISTANCE, gain=FOLLOW_TURN_GAIN):
  """Writes [Turn_Left, Turn_Right, Move_Forward] in [0, 1] into `out` and returns it."""
  dl, al, dr, ar = (float(x) for x in agent_sensors)
  out[:] = 0.0
  if al <= 0.0 and ar <= 0.0:
    out[0] = 1.0
    return out
  left = al >= ar
  angle, dist = (al, dl) if left else (ar, dr)
  out[0 if left else 1] = min(1.0, gain * (1.0 - angle))
  out[2] = min(1.0, max(0.0, (distance - dist) / distance)) * angle
  return out
