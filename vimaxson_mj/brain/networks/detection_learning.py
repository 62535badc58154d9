"""A Detection Network learned from the agent's own touch (the paper's section 6.2).

The innate network (`detection`) is a fixed priority: Carry_Bump_X (X not the held
type) > Holding_X > Touching_X > Null, ties by sense-type order. The learned one keeps its
shape (one detection node per tactile input, exactly one node active, Null when nothing
is felt) and learns the weights that decide which node wins:

Rule (surprisal, winner-take-all): over the agent's own tactile experience of N control
steps, the weight of each kind of tactile input k (touching, holding, carry-bump; one
weight a kind, shared by its sense types as the innate rule's priority is) is its
surprisal ``w_k = -log((n_k + 1) / (N + 2))``, n_k the steps on which any input of kind
k was felt. On a step the active input of the kind of largest weight wins (ties, and
several types of one kind: the first in sense-type order, as the innate rule): the rarer
kind of two felt at once names the state. The rule needs no teacher and no goal;
it reads only the agent's own touching, holding and carry-bump.

`agreement` sets it against the innate rule over an experience, per kind of conflict.
"""

import collections

import numpy as np

from vimaxson_mj.brain.networks import detection as detection_lib
from vimaxson_mj.brain import nodes as nodes_lib


def inputs(nodes):
  """(positions in the observation's sense-type axis, detection node of each tactile
  input), inputs in kind-major order (touching, holding, carry-bump) as `detection`."""
  types = nodes.vocabulary.sense_types
  idx = [types.index(t) for t in nodes.tactile_types]
  t = len(types)
  cols, names = [], []
  for block, kind in enumerate(nodes_lib.DETECTION_KINDS):
    for k, sense in zip(idx, nodes.tactile_types):
      cols.append(block * t + k)
      names.append(nodes_lib.detection_node(kind, sense))
  return np.array(cols), tuple(names)


class LearnedDetection:
  """The learned Detection Network: surprisal weights over the tactile inputs."""

  def __init__(self, nodes, experience):
    """Weights from `experience`: (N, 3 T) bools, the agent's (touching, holding,
    carry_bump) > 0.5 on each step (T = the observation's sense types)."""
    self.nodes = nodes
    self._cols, self.names = inputs(nodes)
    felt = np.asarray(experience, dtype=bool).reshape(-1, 3 * len(
        nodes.vocabulary.sense_types))[:, self._cols]
    n, per = len(felt), len(nodes.tactile_types)
    kinds = felt.reshape(n, 3, per).any(axis=2).sum(axis=0)
    self.kind_weights = -np.log((kinds + 1.0) / (n + 2.0))
    self.weights = np.repeat(self.kind_weights, per)
    self._index = np.array([nodes.detection_index(name) for name in self.names])

  def detect_felt(self, felt_row):
    """Detection index for one (3 T,) bool row."""
    on = np.flatnonzero(np.asarray(felt_row, dtype=bool)[self._cols])
    if len(on) == 0:
      return 0
    return int(self._index[on[np.argmax(self.weights[on])]])

  def order(self):
    """The kinds of tactile input from the strongest weight to the weakest, with it."""
    k = np.argsort(-self.kind_weights, kind='stable')
    return [(nodes_lib.DETECTION_KINDS[j], float(self.kind_weights[j])) for j in k]


def conflict(nodes, felt_row):
  """What kind of situation a (3 T,) felt row is: 'nothing', 'one input', or which
  inputs are felt at once (e.g. 'touching+holding', 'carry_bump(held type)')."""
  cols, names = inputs(nodes)
  on = [names[j] for j in np.flatnonzero(np.asarray(felt_row, dtype=bool)[cols])]
  if not on:
    return 'nothing'
  if len(on) == 1:
    return 'one input'
  kinds = [n.rsplit('_', 1)[0] for n in on]
  held = {n.split('_', 1)[1] for n in on if n.startswith('Holding')}
  bumps = [n for n in on if n.startswith('Carry_Bump')]
  label = '+'.join(sorted(set(kinds), key=nodes_lib.DETECTION_KINDS.index))
  if any(n.rsplit('_', 1)[1] in held for n in bumps):
    label += ' (bump of the held type)'
  if kinds.count('Carry_Bump') > 1 or kinds.count('Touching') > 1:
    label += ' (two types)'
  return label


def agreement(experience, nodes):
  """The learned network against the innate rule over `experience` (N, 3 T): per kind
  of situation, steps and steps on which both give the same node; and the learned order."""
  experience = np.asarray(experience, dtype=bool)
  learned = LearnedDetection(nodes, experience)
  innate = detection_lib.Detection(nodes)
  t = len(nodes.vocabulary.sense_types)
  steps, same = collections.Counter(), collections.Counter()
  departs = collections.Counter()
  for row in experience:
    label = conflict(nodes, row)
    a = learned.detect_felt(row)
    b = innate.detect(row[:t].astype(float), row[t:2 * t].astype(float),
                      row[2 * t:].astype(float))
    steps[label] += 1
    same[label] += a == b
    if a != b:
      departs[f'{nodes.detection[b]} -> {nodes.detection[a]}'] += 1
  return {'steps': dict(steps), 'same': dict(same), 'departs': dict(departs),
          'order': [name for name, _ in learned.order()],
          'innate_order': list(reversed(nodes_lib.DETECTION_KINDS))}
