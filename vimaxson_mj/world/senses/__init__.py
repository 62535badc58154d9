"""The agents' senses (paper sections 2 and 2.3): vision, touch and what is seen of others.

* `synthesis`: the pure numpy functions that turn geometry into sense activations
  (vision's distance and angle sensors, touch, carry-bump, the felt wall);
* `sensing`: `Senses`, every agent's senses synthesised once per control step from the
  MuJoCo state with those functions;
* `observations`: every agent's observation of one control step, read from the senses in
  one batch (what the environment's observables give a brain).
"""
