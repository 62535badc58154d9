"""The innate wander behaviour of an agent with no active goal (design.md).

Model choice: the agent moves forward at ``WANDER_FORWARD`` (0.5 = 2 units a step) and
turns left and right by independent uniform random amounts in [0, ``WANDER_TURN``] (0.5 =
up to 2 degrees each way), so its heading performs a random walk and it covers the arena
instead of freezing. It also applies when a goal is active but the Policy Network's
output is negligible (nothing the goal cares about is in view). All randomness comes from
the Generator passed in.
"""

WANDER_FORWARD = 0.5
WANDER_TURN = 0.5


def wander(rng, out, forward=WANDER_FORWARD, turn=WANDER_TURN):
  """Writes [Turn_Left, Turn_Right, Move_Forward] in [0, 1] into `out` and returns it."""
  out[:2] = turn * rng.random(2)
  out[2] = forward
  return out
