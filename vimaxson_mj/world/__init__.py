"""The DiscoTech world over a compiled MuJoCo model: colours, grasps, drives and events.

The MJCF gives the physics; this package keeps what the physics does not know and
animates it, one concept a module:

* `binding`: the compile-time ids (bodies, geoms, qpos and dof addresses, actuators, welds);
* `state`: each object's build-time facts, and the logical state (colours as sense
  types, who holds what, drives, the last step's events);
* `placement`: spawning an episode, respawning eaten food, teleporting (scene helpers);
* `actuation`: checking actions, the motion model, actuator noise, ideal-mode substeps;
* `grasp`: the agent-disc welds, lifted and laid discs, the grasp's swing;
* `interactions`: pick up, drop, colour, eat, drink and the emotes;
* `senses/`: every agent's senses, computed once per control step;
* `layout`, `physics_params`: what a world holds and where (arena, discs, agents), and
  the physical rendition's parameters;
* `drives`: hunger, thirst and pain;
* `chain`: the completed wall of section 5 as geometry (a chain of discs joining the ends);
* `mjcf/`: the scene's MJCF files, names and composer entities;
* `discotech`: `World`, which composes them for the composer task.

Objects are numbered discs first (layout order), then agents; "M" is their count.
"""

