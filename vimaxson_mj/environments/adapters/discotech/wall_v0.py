"""The two-agent wall of section 5 (suite task ``wall``; 1 per disc joining the wall)."""

from vimaxson_mj.environments.adapters import discotech

env, parallel_env = discotech.factories('wall')
