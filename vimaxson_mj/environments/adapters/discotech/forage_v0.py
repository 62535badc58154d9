"""Forage with two agents (suite task ``forage``; rewarded for low drives)."""

from vimaxson_mj.environments.adapters import discotech

env, parallel_env = discotech.factories('forage', n_agents=2)
