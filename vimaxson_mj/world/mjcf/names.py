"""Every MJCF name of the DiscoTech scene, in one place.

Entities are attached to the arena under their own namespace (``agent_0/``,
``disc_07/``); the names below are the local names inside each entity's model.
"""

# assets/xml files.
ARENA_XML = 'arena.xml'
AGENT_XML = 'agent.xml'
DISC_XML = 'disc.xml'

# Arena.
FLOOR = 'floor'
BOUNDARY_WALLS = ('wall_north', 'wall_south', 'wall_east', 'wall_west')
#: Invisible walls that only agents meet, inset from the boundary (see entities.Arena).
REACH_WALLS = ('reach_north', 'reach_south', 'reach_east', 'reach_west')
TOP_DOWN_CAMERA = 'top_down'
PERSPECTIVE_CAMERA = 'perspective'
CAMERAS = (TOP_DOWN_CAMERA, PERSPECTIVE_CAMERA)

# Inside an agent or a disc.
BODY = 'body'
JOINTS = ('slide_x', 'slide_y', 'hinge_z')
COLLISION_GEOM = 'collision'

# Agent parts.
AGENT_SHELL = 'shell'
AGENT_MARKER = 'marker'
AGENT_HEADING = 'heading'
DRIVE_SITE = 'drive'
THRUST = 'thrust'
GRIP = 'grip'
YAW = 'yaw'

# Disc parts.
DISC_VISUAL = 'visual'


def agent_name(index):
  """Namespace of agent `index`."""
  return f'agent_{index}'


def disc_name(index):
  """Namespace of disc `index`."""
  return f'disc_{index:02d}'


def weld_name(agent_index, disc_index):
  """Name of the grasp weld between an agent and a disc."""
  return f'grasp_{agent_index}_{disc_index:02d}'
