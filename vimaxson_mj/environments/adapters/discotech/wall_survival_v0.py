"""PettingZoo environment: the two-agent wall with food, water and drives (``wall_survival``)."""

from vimaxson_mj.environments.adapters import discotech

env, parallel_env = discotech.factories('wall_survival')
