"""The innate turn away from the arena's wall (a model choice of the physical rendition).

The paper's agents meet no walls; ours live in a bounded arena, and a learner whose
Policy drives it into a wall slides along it for thousands of steps (a disc at the edge
of its field gives its angle sensors nothing to steer by, and the wander that follows
brings the disc back to the same edge). So, like the wander, a reflex no network learns:
while the body feels a wall in front (`touching_wall`, the front-left or front-right
quarter), the agent turns away from it at the full rate without moving forward, and the
step is not credited to the Policy. The way it turns is chosen when a bout of turning
begins (away from the side felt; in a corner, where both are felt, the way of its
current scan) and kept until no wall is felt in front, so a corner cannot make it
turn back and forth. A bout that has not freed the agent after ``BOUT_STEPS`` steps is
blocked (its held disc against a marker, say: unblocked, 280 degrees of turning free it
from any corner) and turns the other way; blocked that way too (the held disc wedged
among resting discs), the reflex habituates: the agent moves as it otherwise would
until it no longer feels the wall, and the next bout starts afresh. What the body feels
as a wall is the world's choice (`Layout.felt_walls`): the reach walls, or also the
discs it cannot push, such as the wall it has built.
``Params.wall_reflex`` switches it off (measured both ways in an earlier
release; docs/model.md, "Goal learning").
"""

WALL_TURN = 1.0
#: Steps of one way of turning (280 degrees) before a bout that still feels a wall turns
#: the other way.
BOUT_STEPS = 70


def felt(touching_wall):
  """Whether a wall is felt in front."""
  return touching_wall[0] > 0.5 or touching_wall[1] > 0.5


def direction(touching_wall, scan):
  """The way a bout of turning away begins: 0 left, 1 right (`scan` when both are felt)."""
  left, right = touching_wall[0] > 0.5, touching_wall[1] > 0.5
  return scan if left and right else int(left)


def way_now(first_way, bout_steps, blocked_after=BOUT_STEPS):
  """The way (0 left, 1 right) a bout that began `first_way` turns after `bout_steps`;
  None once both ways have been blocked (the reflex has habituated)."""
  if bout_steps < blocked_after:
    return first_way
  return 1 - first_way if bout_steps < 2 * blocked_after else None


def turn_away(out, way, turn=WALL_TURN):
  """Writes [Turn_Left, Turn_Right, Move_Forward] turning `way` (0 left, 1 right) into
  `out` and returns it."""
  out[:] = 0.0
  out[way] = turn
  return out
