"""PettingZoo environment: forage with two agents, paid for what meals and drinks change."""

from vimaxson_mj.environments.adapters import discotech

env, parallel_env = discotech.factories('forage_dense', n_agents=2)
