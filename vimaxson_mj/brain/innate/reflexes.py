"""Innate consummatory reflexes (model choice; the paper does not say how eating starts).

* An agent eats food and drinks water that its body touches once the need is felt (at
  least `arbitration.DRIVE_FELT`, 0.3), whatever its goals: the
  *what to approach* of a need is learned (the Value and Policy Networks, from its own
  meals or vicariously from another's grin), the act of eating is not. A sated agent
  that bumps food leaves it.
* When an urgent need has taken control (`arbitration.urgent_need`) and the agent holds
  a disc, it puts the disc down, so that its body can reach the food or water;
  construction resumes from whatever state its Detection Network then reports (``Null``
  after the drop). While the need is in control it picks nothing up (the Interaction
  Network's Pick_Up is held back), or the disc it just put down, still touched, would be
  picked up again at the next step.

The reflexes act on the interaction outputs after the Interaction Network, so the learned
networks (Figure 7) hold nothing innate.
"""

import numpy as np

from vimaxson_mj.brain.innate import arbitration
from vimaxson_mj.brain import nodes as nodes_lib


class Reflexes:
  """Adds the innate eat, drink and drop-for-a-need triggers to an agent's interactions."""

  def __init__(self, vocabulary, interaction_nodes):
    """Indices of food and water among the sense types and of the three interactions."""
    needs = (('food', 'Eat', 'Hunger'), ('water', 'Drink', 'Thirst'))
    self._consume = [(vocabulary.sense_type_index(t), interaction_nodes.index(act),
                      nodes_lib.DRIVES.index(drive))
                     for t, act, drive in needs
                     if t in vocabulary.sense_types and act in interaction_nodes]
    self._drop = interaction_nodes.index('Drop')
    self._pick_up = interaction_nodes.index('Pick_Up')
    self._out = np.zeros(len(interaction_nodes))

  def apply(self, interactions, touching, holding, body, urgent):
    """The interaction activations with the reflexes added (a buffer reused each step);
    `body` the drive levels, `urgent` whether an urgent need is in control."""
    out = self._out
    np.copyto(out, interactions)
    for sense_type, act, drive in self._consume:
      if touching[sense_type] > 0.5 and body[drive] >= arbitration.DRIVE_FELT:
        out[act] = 1.0
    if urgent:
      out[self._pick_up] = 0.0
      if holding.any():
        out[self._drop] = 1.0
    return out
