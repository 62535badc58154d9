"""The Policy Network (paper sections 2.1 and 3): second-order, learned.

Forward pass (eq. 1): ``O_o = sum_{i,g} I_i G_g W[i, g, o]`` over sensor nodes i, goal
nodes g and movement outputs o (Turn_Left, Turn_Right, Move_Forward).

Learning (section 3), one step:

* the Value Network gives every sensor a reinforcement ``r_i = (I_i^t - I_i^{t-1}) *
  sign(V[g*, i])`` for the goal g* that was maximally active when the movement was chosen;
* every weight ``W[i, g*, o*]`` to the output o* that responded maximally is changed by
  ``rate * r_i`` (raised for positive, lowered for negative reinforcement) and clipped to
  [-1, 1].

Model choices (brain/README.md; measured both ways: docs/model.md):

* step size ``rate`` = ``POLICY_RATE`` = 1.5 per unit of activation change. A 4-degree
  turn changes an angle sensor by 4/90 = 0.044, so a turn onto a disc seen at bearing b
  adds about 1.5 x b / 90 to the angle weight. What this gives in the kinematic test
  world, for each exploration rule under today's learning and the earlier one, is
  measured by ``tests/brain/figures89.py`` (its record: the model page's table,
  docs/model.md, "The Policy learning rule alone").
* the change is proportional to the reinforcement (not a fixed step), so the small
  distance improvements made while turning make the distance weights rise slowly, as
  the paper describes.
* ``bilateral`` learning (``Params.bilateral``, on by default): the agent is
  bilateral (section 2: two sensors on each side), and a change learned for a
  connection is learned for its mirror image too (left and right sensors swapped,
  Turn_Left and Turn_Right swapped, Move_Forward its own mirror), as if each mirror pair
  were one connection. Off, the paper's rule updates the credited connections only.
* the ``value_gated`` forward pass (``Params.value_gated``, off unless chosen): a goal's
  connections carry only from the sensors it values (`value_gate`). Off, as the paper
  writes eq. 1, every connection carries, and the random start of the weights the rule
  never changes (sensors a goal does not value) pulls weakly toward whatever is seen.
* a sensor whose activation is 0 on either step gets no reinforcement: an object that
  appears in, leaves, or crosses between the half-fields (its angle activation jumps
  between ~1 and 0 at the midline) did not get nearer or farther, and counting those
  jumps would undo the learning of every approach.
"""

import numpy as np

from vimaxson_mj.brain import nodes as nodes_lib

POLICY_RATE = 1.5
#: Figure 8's connection order: k -> (sensor offset within the type, output index).
#: Sensor offsets in observation order DL=0, AL=1, DR=2, AR=3; outputs TL=0, TR=1, MF=2.
FIGURE8_SENSORS = (1, 0, 3, 2)        # BAL, BDL, BAR, BDR
FIGURE8_OUTPUTS = (0, 2, 1)           # TL, MF, TR
#: Mirror images (bilateral learning): output o <-> MIRROR_OUTPUT[o]; within each sense
#: type's four sensors, offset k <-> MIRROR_SENSOR[k] (DL <-> DR, AL <-> AR).
MIRROR_OUTPUT = (1, 0, 2)
MIRROR_SENSOR = (2, 3, 0, 1)


def value_gate(value_weights):
  """(goals, sensors) bool: the sensors each goal values (a non-zero Value weight).

  With the value gate (``Params.value_gated``) a goal's Policy connections carry only
  from the sensors it values: the weights of the others, which the learning rule never
  changes (their reinforcement is 0), keep their random start and would otherwise pull
  the agent toward every object of every colour it sees.
  """
  return value_weights != 0


def mirror_sensors(n_sensors):
  """The permutation of a vision bank of `n_sensors` (4 per sense type) that swaps sides."""
  if n_sensors % 4:
    raise ValueError(f'a vision bank has 4 sensors per sense type, got {n_sensors}')
  return np.array([4 * (i // 4) + MIRROR_SENSOR[i % 4] for i in range(n_sensors)])


class Policy:
  """Second-order Policy Network: weights W[sensor, goal, output]."""

  def __init__(self, nodes, weights=None):
    """Zero (or given) weights over the sensor, goal and output banks of `nodes`."""
    self.nodes = nodes
    self.rows, self.goals, self.cols = nodes.sensors, nodes.goals, nodes.outputs
    self.name = 'Policy'
    shape = (len(self.rows), len(self.goals), len(self.cols))
    self.weights = np.zeros(shape)
    if weights is not None:
      weights = np.asarray(weights, dtype=float)
      if weights.shape != shape:
        raise ValueError(f'Policy: weights have shape {weights.shape}, expected {shape}')
      self.weights[...] = weights

  def forward(self, sensors, goals, gate=None):
    """Output activations O (eq. 1) for sensor activations I and goal activations G.

    `gate`, if given, is (goals, sensors) bool: only the connections it marks carry
    (`value_gate`).
    """
    s, g, o = self.weights.shape
    w = self.weights if gate is None else self.weights * gate.T[:, :, None]
    return goals @ (sensors @ w.reshape(s, g * o)).reshape(g, o)

  def get(self, sensor, goal, output):
    """Weight W[sensor, goal, output] by node names."""
    return float(self.weights[self.nodes.sensor(sensor), self.nodes.goal(goal),
                              nodes_lib.index_of(self.cols, output, 'output')])

  def set(self, sensor, goal, output, value):
    """Sets W[sensor, goal, output] by node names."""
    self.weights[self.nodes.sensor(sensor), self.nodes.goal(goal),
                 nodes_lib.index_of(self.cols, output, 'output')] = value

  def nonzero(self, goal=None):
    """List of (sensor, goal, output, weight) for non-zero weights, optionally of one goal."""
    w = self.weights
    if goal is not None:
      g = self.nodes.goal(goal)
      i, o = np.nonzero(w[:, g, :])
      return [(self.rows[a], goal, self.cols[b], float(w[a, g, b])) for a, b in zip(i, o)]
    i, g, o = np.nonzero(w)
    return [(self.rows[a], self.goals[b], self.cols[c], float(w[a, b, c]))
            for a, b, c in zip(i, g, o)]

  def describe(self, goal=None, threshold=0.0):
    """Text listing of weights (of one goal) whose magnitude exceeds `threshold`."""
    lines = [f'Policy{"" if goal is None else " via " + goal}:']
    lines += [f'  {s} -> {o} (via {g}): {w:+.3f}' for s, g, o, w in self.nonzero(goal)
              if abs(w) > threshold] or ['  (none)']
    return '\n'.join(lines)

  def figure8(self, goal, sense_type='brown'):
    """The 12 weights of Figure 8: connection k = sensor k%4 (AL, DL, AR, DR) -> output
    k//4 (TL, MF, TR), from `sense_type`'s sensors through goal node `goal`."""
    g = self.nodes.goal(goal)
    base = self.nodes.sensors_of(sense_type).start
    return np.array([self.weights[base + FIGURE8_SENSORS[k % 4], g, FIGURE8_OUTPUTS[k // 4]]
                     for k in range(12)])

  @staticmethod
  def figure8_labels(code='B'):
    """Labels of Figure 8's connections, e.g. ``0: BAL->TL``."""
    s, o = ('AL', 'DL', 'AR', 'DR'), ('TL', 'MF', 'TR')
    return [f'{k}: {code}{s[k % 4]}->{o[k // 4]}' for k in range(12)]


def reinforcement(value_row, sensors_prev, sensors_now, out):
  """Per-sensor reinforcement r_i = dI_i * sign(V[g*, i]), 0 where a step saw nothing."""
  np.subtract(sensors_now, sensors_prev, out=out)
  out *= np.sign(value_row)
  out *= (sensors_prev != 0) & (sensors_now != 0)
  return out


def policy_learning(weights, reinf, goal, output, rate=POLICY_RATE, mirror=None):
  """Adds rate * r_i to W[i, goal, output] for every sensor i, keeping W in [-1, 1].

  With `mirror` (`mirror_sensors`), also adds rate * r_i to the mirror image
  W[mirror[i], goal, MIRROR_OUTPUT[output]] (bilateral learning).
  """
  col = weights[:, goal, output]
  col += rate * reinf
  changed = (output,)
  if mirror is not None:
    weights[mirror, goal, MIRROR_OUTPUT[output]] += rate * reinf
    changed = sorted({output, MIRROR_OUTPUT[output]})
  for o in changed:
    c = weights[:, goal, o]
    np.maximum(c, -1.0, out=c)
    np.minimum(c, 1.0, out=c)
  return col
