"""Innate consummatory reflexes (model choice; the paper does not say how eating starts).

* An agent eats food and drinks water that its body touches, whatever its goals: the
  *what to approach* of a need is learned (the Value and Policy Networks, from its own
  meals or vicariously from another's grin), the act of eating is not.
* When a drive is in control (`arbitration`) and the agent holds a disc, it puts the
  disc down, so that its body can reach the food or water; construction resumes from
  whatever state its Detection Network then reports (``Null`` after the drop).

The reflexes act on the interaction outputs after the Interaction Network, so the learned
networks (Figure 7) hold nothing innate.
"""

import numpy as np


class Reflexes:
  """Adds the innate eat, drink and drop-for-a-need triggers to an agent's interactions."""

  def __init__(self, vocabulary, interaction_nodes):
    """Indices of food and water among the sense types and of the three interactions."""
    self._consume = [(vocabulary.sense_type_index(t), interaction_nodes.index(act))
                     for t, act in (('food', 'Eat'), ('water', 'Drink'))
                     if t in vocabulary.sense_types and act in interaction_nodes]
    self._drop = interaction_nodes.index('Drop')
    self._out = np.zeros(len(interaction_nodes))

  def apply(self, interactions, touching, holding, drive_in_control):
    """The interaction activations with the reflexes added (a buffer reused each step)."""
    out = self._out
    np.copyto(out, interactions)
    for sense_type, act in self._consume:
      if touching[sense_type] > 0.5:
        out[act] = 1.0
    if drive_in_control and holding.any():
      out[self._drop] = 1.0
    return out
