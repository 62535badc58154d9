"""The value-gated Policy (brain Params.value_gated), in physics: a learner's goal steers
by the sensors it values, not by the random start of the weights of the others."""

import numpy as np
import pytest

from vimaxson_mj import brain
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.brain import nodes as nodes_lib
from vimaxson_mj.brain.networks import policy as policy_lib
from world_scenes import small_layout

FOOD = layout_lib.DiscGroup('food', count=1, region=(1.0, 1.0, 1.8, 1.8))


def _learner(scene, gated):
  """An imitating learner whose goal g1 (active in Null) values brown; its Policy weights
  from the left food sensors to Turn_Left are as large as a random start gives (0.1),
  those from the right brown sensors to Turn_Right small (0.02): ungated, food on the
  left pulls harder than brown on the right."""
  learner = brain.make_learner(scene.vocabulary, np.random.default_rng(0), index=0,
                               teacher=None, mode='imitate',
                               params=brain.agent.Params(value_gated=gated, noise=0.0,
                                                         wall_reflex=False))
  n, nodes = learner.networks, learner.nodes
  g1 = nodes.goal('g1')
  n.sequence.weights[nodes.detection_index(nodes_lib.NULL), g1] = 1.0
  n.value.weights[g1, nodes.sensors_of('brown')] = 1.0
  w = n.policy.weights
  w[:] = 0.0
  food, brown = (np.arange(len(nodes.sensors))[nodes.sensors_of(t)]   # DL, AL, DR, AR
                 for t in ('food', 'brown'))
  turn_left, turn_right = 0, 1
  w[food[:2], g1, turn_left] = 0.1          # food on the left pulls left
  w[brown[2:], g1, turn_right] = 0.02       # brown on the right pulls right
  return learner


@pytest.mark.parametrize('gated', [False, True])
def test_a_gated_goal_turns_to_what_it_values(make_scene, gated):
  s = make_scene(small_layout(n_red=2, extra=(FOOD,)))
  s.park_all()
  s.place_agent(0, 0.0, 0.0, 0.0)                  # facing east
  brown, food = s.disc_of('marker', 'brown'), s.disc_of('food')
  s.place_disc(brown, 0.6, -0.6)                   # 45 degrees to the right
  s.place_disc(food, 0.5, 0.45)                    # about 42 degrees to the left, nearer
  learner = _learner(s, gated)
  for _ in range(40):
    s.step(learner.act(s.obs()))
  assert learner.motion_source == 'policy'
  heading = np.degrees(s.world.headings(s.physics)[0])
  # Gated, it turns right toward brown; ungated, the food's weights win and it turns left.
  assert (heading < -3) if gated else (heading > 3), heading


def test_the_gate_marks_the_valued_sensors_only():
  v = np.zeros((3, 8))
  v[1, 4:8] = 1.0
  v[2, 0] = -0.5
  gate = policy_lib.value_gate(v)
  assert gate.dtype == bool and gate[1, 4:8].all() and gate[2, 0]
  assert gate.sum() == 5
