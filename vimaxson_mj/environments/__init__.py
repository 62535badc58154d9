"""The dm_control tasks over the DiscoTech world, their suite-style registry and the
Gymnasium and PettingZoo adapters.

* `suite`: the registry (``suite.load('discotech', 'wall')``), as ``dm_control.suite``;
* `base_task`: what every DiscoTech task shares (the scene, per-agent specs, the hooks);
* `building`: the wall-building task of section 5 (its wall's geometry: `world.chain`);
* `forage`: keep hunger, thirst and pain low; `gathering`, `completion`: imitation tasks;
* `stepping`: one control step in composer's order, without composer's per-substep costs;
* `render`: offscreen frames of a task's world with ``mujoco.Renderer`` (apart from stepping);
* `adapters`: the tasks as Gymnasium and PettingZoo environments.
"""
