"""Physical parameters of the rendition: checked when made, and reaching the model."""

import numpy as np
import pytest

from vimaxson_mj.environments import building
from vimaxson_mj import motion
from vimaxson_mj.world import physics_params
from world_scenes import small_layout


@pytest.mark.parametrize('kwargs,message', [
    ({'disc_mass': -1}, 'disc_mass must be > 0'),
    ({'physics_timestep': 0.003}, 'does not divide the 0.05 s control step'),
    ({'mode': 'magic'}, "unknown mode 'magic'"),
    ({'floor_damping': -5}, 'floor_damping must be >= 0'),
    ({'grip_time_constant': 0.001}, 'at least two physics timesteps'),
    ({'disc_radius': 0}, 'disc_radius must be > 0'),
])
def test_invalid_values_fail_with_the_name(kwargs, message):
  with pytest.raises(ValueError, match=message):
    physics_params.PhysicsParams(**kwargs)


def test_parameters_reach_the_compiled_model(make_scene):
  params = physics_params.PhysicsParams(disc_mass=0.8, drive_force=30.0, floor_damping=50.0,
                                        physics_timestep=0.01, disc_radius=0.1)
  s = make_scene(small_layout(), physics_params=params)
  m, w = s.physics.model, s.world
  red = s.disc_of('material', 'red')
  assert m.opt.timestep == 0.01
  assert s.task.physics_steps_per_control_step == 5
  assert m.body_mass[w.binding.body_ids[red]] == pytest.approx(0.8)
  assert m.dof_damping[w.binding.disc_dof[red][0]] == pytest.approx(50.0)
  assert m.actuator_forcerange[w.binding.thrust[0]][1] == pytest.approx(30.0)
  assert w.radius[red] == pytest.approx(0.1)


def test_ideal_mode_imposes_the_command_from_the_first_step(make_scene):
  s = make_scene(small_layout(), physics_params=physics_params.PhysicsParams(mode='ideal'))
  s.park_all()
  s.place_agent(0, 0.0, -0.5, 0.3)
  unit = motion.unit_length(s.task.layout.agent_radius)
  x0, h0 = s.world.positions(s.physics)[-1].copy(), s.world.headings(s.physics)[0]
  s.step(s.action(turn_left=3, move_forward=4))
  x1, h1 = s.world.positions(s.physics)[-1], s.world.headings(s.physics)[0]
  assert np.degrees(h1 - h0) == pytest.approx(3.0, rel=1e-6)
  assert np.linalg.norm(x1 - x0) / unit == pytest.approx(4.3, rel=2e-3)


def test_sensor_noise_is_seeded(make_scene):
  params = physics_params.PhysicsParams(sensor_noise=0.05)
  a = make_scene(small_layout(), seed=3, physics_params=params).obs()['vision']
  b = make_scene(small_layout(), seed=3, physics_params=params).obs()['vision']
  clean = make_scene(small_layout(), seed=3).obs()['vision']
  np.testing.assert_array_equal(a, b)
  assert np.abs(a - clean).max() > 0
  assert a.min() >= 0 and a.max() <= 1


def test_wall_task_takes_the_params_by_name():
  params = physics_params.PhysicsParams(physics_timestep=0.01, mode='ideal')
  task = building.WallBuilding(physics_params=params)
  assert task.scene.physics_params is params
  assert task.world.physics_params is params
  assert task.physics_steps_per_control_step == 5
