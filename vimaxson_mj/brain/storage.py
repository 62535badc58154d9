"""Saving and loading agents' learned weights, with their node names, in one .npz file.

Layout: for every agent name A and learned network N (policy, value, interaction,
sequence) the file holds ``A.N`` (the weight array) and ``A.N.<axis>`` (the node names of
each axis, as a string array: policy has ``sensors``, ``goals``, ``outputs``; the others
``rows`` and ``cols``), plus ``A.palette``. The innate networks (Detection, the two Model
Networks, follow-the-teacher) are rebuilt from the vocabulary and not stored.

Loading checks every name list and shape against the receiving agent and raises a
ValueError that names the agent, network, axis and the first differing node.
"""

import numpy as np

LEARNED = ('policy', 'value', 'interaction', 'sequence')


def _axes(agent, network):
  """{axis name: node names} and the weight array of one learned network of `agent`."""
  net = getattr(agent.networks, network)
  if network == 'policy':
    return {'sensors': net.rows, 'goals': net.goals, 'outputs': net.cols}, net.weights
  return {'rows': net.table.rows, 'cols': net.table.cols}, net.table.weights


def _as_dict(agents):
  """`agents` as a {name: agent} dict (a single agent is called 'agent')."""
  return agents if isinstance(agents, dict) else {'agent': agents}


def save(path, agents):
  """Writes the learned weights of `agents` ({name: Agent} or one Agent) to `path`."""
  arrays = {}
  for name, agent in _as_dict(agents).items():
    if '.' in name:
      raise ValueError(f'agent name {name!r} must not contain a dot')
    arrays[f'{name}.palette'] = np.array(agent.vocabulary.palette)
    for network in LEARNED:
      axes, weights = _axes(agent, network)
      arrays[f'{name}.{network}'] = weights
      for axis, names in axes.items():
        arrays[f'{name}.{network}.{axis}'] = np.array(names)
  np.savez(path, **arrays)


def _check_names(label, expected, got):
  """Raises ValueError naming the first difference between two node-name lists."""
  got = [str(x) for x in got]
  if list(expected) == got:
    return
  if len(expected) != len(got):
    raise ValueError(f'{label}: the file has {len(got)} nodes, the agent {len(expected)} '
                     f'(file {got}, agent {list(expected)})')
  k = next(i for i, (a, b) in enumerate(zip(expected, got)) if a != b)
  raise ValueError(f'{label}: node {k} is {got[k]!r} in the file but {expected[k]!r} in '
                   f'the agent')


def load(path, agents):
  """Reads weights saved by `save` into `agents` after checking every name and shape."""
  with np.load(path, allow_pickle=False) as data:
    staged = []
    for name, agent in _as_dict(agents).items():
      for network in LEARNED:
        key = f'{name}.{network}'
        if key not in data:
          present = sorted({k.split('.')[0] for k in data.files})
          raise ValueError(f'{path}: no {network} weights for agent {name!r} (agents in '
                           f'the file: {present})')
        axes, weights = _axes(agent, network)
        for axis, names in axes.items():
          _check_names(f'{path}: agent {name!r} {network} {axis}', names,
                       data[f'{key}.{axis}'])
        stored = data[key]
        if stored.shape != weights.shape:
          raise ValueError(f'{path}: agent {name!r} {network} weights have shape '
                           f'{stored.shape}, the agent expects {weights.shape}')
        staged.append((weights, stored))
    for weights, stored in staged:
      weights[...] = stored
