"""Every agent's observation of one control step, read from the world's senses in one batch.

Each of the scene's observables (one per agent and `contract.OBSERVATION_KEYS` key) reads
one entry of `World.senses`; `Batch.read` gives the same values for every agent at once,
one copy per key instead of one call and one copy per observable. The observation
updater (`stepping`) reads an observable from its batch when it carries one
(``observable.batch``, set by the scene) and nothing else (a corruptor) acts on it.
"""

import numpy as np

from vimaxson_mj import contract

#: For each key of `contract.OBSERVATION_KEYS`, whether its rows are agents in the
#: observer's order.
_IN_OBSERVER_ORDER = tuple(key in contract.AGENT_KEYS for key in contract.OBSERVATION_KEYS)


class Batch:
  """Reads every agent's observation from one `World.senses`."""

  def __init__(self, world):
    n = world.n_agents
    # Row j of observer o is agent orders[o, j]: in an (A, A, ...) array flattened over
    # its first two axes, row o * A + orders[o, j].
    orders = np.array([contract.agent_order(n, o) for o in range(n)])
    self._flat = (np.arange(n)[:, None] * n + orders).ravel()
    self._pairs = n * n
    self._world = world

  def read(self, physics):
    """Per agent, a tuple of fresh float arrays in `contract.OBSERVATION_KEYS` order."""
    senses = self._world.senses(physics)
    per_key = [self._reordered(getattr(senses, key)) if reordered
               else getattr(senses, key).copy()
               for key, reordered in zip(contract.OBSERVATION_KEYS, _IN_OBSERVER_ORDER)]
    return list(zip(*per_key))

  def _reordered(self, value):
    """A fresh copy of the (A, A, ...) `value` with each observer's rows in its order."""
    return value.reshape(self._pairs, -1).take(self._flat, axis=0).reshape(value.shape)
