"""PettingZoo environment: the two-agent wall, densely rewarded (suite task ``wall_dense``)."""

from vimaxson_mj.environments.adapters import discotech

env, parallel_env = discotech.factories('wall_dense')
