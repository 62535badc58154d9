"""The innate turn away from the arena's wall (a model choice of the physical rendition).

The paper's agents meet no walls; ours live in a bounded arena, and a learner whose
Policy drives it into a wall slides along it for thousands of steps (a disc at the edge
of its field gives its angle sensors nothing to steer by, and the wander that follows
brings the disc back to the same edge). So, like the wander, a reflex no network learns:
while the body feels a wall in front (`touching_wall`, the front-left or front-right
quarter), the agent turns away from it at the full rate without moving forward, and the
step is not credited to the Policy. A wall felt on both sides (a corner) turns it the
way of its current scan. ``Params.wall_reflex`` switches it off (measured both ways in
README "Walls and the reflex").
"""

WALL_TURN = 1.0


def turn_away(touching_wall, out, scan, turn=WALL_TURN):
  """Writes [Turn_Left, Turn_Right, Move_Forward] turning away from a felt wall into `out`.

  `touching_wall`: [left, right] from the observation; `scan`: 0 (left) or 1 (right),
  the way to turn when both are felt. Returns `out`, or None when no wall is felt.
  """
  left, right = touching_wall[0] > 0.5, touching_wall[1] > 0.5
  if not (left or right):
    return None
  out[:] = 0.0
  out[scan if left and right else (1 if left else 0)] = turn
  return out
