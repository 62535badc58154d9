"""The VI-MAXSON brain (Crabbe & Dyer, sections 2-4): pure numpy, no physics.

Public API (everything a world or experiment needs)::

    from vimaxson_mj import vocabulary
    from vimaxson_mj import brain

    V = vocabulary.Vocabulary(palette, n_agents=2)
    teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0), index=0)
    learner = brain.make_learner(V, np.random.default_rng(1), index=1, teacher=0)
    # options: make_teacher(..., forward_drive=True) adds Move_Forward approach weights;
    # params=brain.Params(exploration='all' | 'turns' | 'none') sets exploration noise;
    # params=brain.Params(judges_observation=True): the learner ends observation itself
    # when `seen_enough` says it has seen the whole pass (in any order)

    action = agent.act(observation_dict)   # np.ndarray, len(V.actions) (adapter.py contract)
    agent.mode = 'observe' | 'imitate' | 'perform'
    agent.networks.sequence.nonzero()      # [(row_name, col_name, weight)], also .interaction,
    agent.networks.value.nonzero()         #   .value; .policy.nonzero(goal) gives 4-tuples
    agent.networks.describe()              # Figure 7 as text
    agent.figure8('g2', 'brown')           # the 12 Policy weights of Figures 8-9
    agent.state_summary()                  # {'mode', 'detection', 'own_detection', 'goal',
                                           #  'learning_goal', 'motion'} for overlays
    agent.save(path); agent.load(path)     # one agent; brain.save(path, {name: agent, ...})
                                           # and brain.load(path, {...}) for several

``GoalSequence(goals=((state, sense_type), ...), interactions=((state, interaction), ...))``
describes any teacher; ``WALL_SEQUENCE`` is the one of section 5. Every random choice comes
from the Generator given to the agent, so a run is reproducible from its seed.
"""

from vimaxson_mj.brain.agent import MODES, Agent, Params, make_learner
from vimaxson_mj.brain.nodes import Nodes
from vimaxson_mj.brain.storage import load, save
from vimaxson_mj.brain.teacher import WALL_SEQUENCE, GoalSequence, make_teacher

__all__ = ['MODES', 'Agent', 'Params', 'make_learner', 'Nodes', 'load', 'save',
           'WALL_SEQUENCE', 'GoalSequence', 'make_teacher']
