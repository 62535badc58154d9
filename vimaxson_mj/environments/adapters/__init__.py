"""The DiscoTech tasks as Gymnasium (`gym_env`) and PettingZoo (`pettingzoo_env`)
environments; `wrapping` holds what the two share (spaces, observations, episode ends)."""
