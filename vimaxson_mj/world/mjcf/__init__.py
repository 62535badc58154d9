"""The DiscoTech scene as MJCF: the files, the names in them, the entities, the scene built
from a layout.

* `files`: where the MJCF files live (a source checkout or an installed package);
* `names`: every MJCF name of the scene, in one place;
* `entities`: the composer entities (arena, agents, discs);
* `scene`: builds a scene from a `layout.Layout`: arena, agents, discs, grasp welds.
"""
