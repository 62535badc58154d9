"""The innate wander behaviour of an agent with no active goal (docs/model.md).

Model choice: the agent *scans*: it creeps forward at ``WANDER_FORWARD`` (0.25 = 1 unit a
step) while turning by ``WANDER_SCAN`` (0.75 = 3 degrees) plus uniform noise in [0,
``WANDER_TURN``] on each of left and right (0.25 = up to 1 degree). The scan direction is
drawn at random when a bout of wandering begins and kept until it ends. It sweeps a circle
of about half a metre every ~120 steps, so anything anywhere in the arena comes into its
180-degree field within a quarter turn and no agent freezes or drives into a corner. It
also applies when a goal is active but the Policy Network's output is negligible (nothing
the goal cares about is in view). All randomness comes from the Generator passed in.
"""

WANDER_FORWARD = 0.25
WANDER_SCAN = 0.75
WANDER_TURN = 0.25


def wander(rng, out, direction, forward=WANDER_FORWARD, scan=WANDER_SCAN,
           turn=WANDER_TURN):
  """Writes [Turn_Left, Turn_Right, Move_Forward] in [0, 1] into `out` and returns it.

  `direction` is 0 to scan left, 1 to scan right.
  """
  out[:2] = turn * rng.random(2)
  out[direction] += scan
  out[2] = forward
  return out
