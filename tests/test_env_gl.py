"""No GL library is loaded until something renders: importing the package and stepping
every task (and its Gymnasium or PettingZoo form) maps no libEGL, libOSMesa or libLLVM
(Mesa's LLVM clashes with PyTorch's triton), read from /proc/self/maps in a fresh
process without a display; the first frame then loads its backend and renders."""

import json
import os
import subprocess
import sys

import pytest

from vimaxson_mj.infra import gl

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

_SCRIPT = r'''
import json, sys
sys.path.insert(0, 'tests')
import numpy as np
import vimaxson_mj
from vimaxson_mj.infra import gl
from vimaxson_mj.environments import suite
from vimaxson_mj.experiments import wall
from vimaxson_mj.world import layout as layout_lib
from rl_scenes import small_forage, small_wall

small = wall.ARENAS['small']
layouts = {'wall': small_wall(2), 'wall_dense': small_wall(2), 'wall_solo': small_wall(1),
           'wall_solo_dense': small_wall(1), 'forage': small_forage(1),
           'forage_dense': small_forage(1),
           'wall_survival': layout_lib.wall_survival_layout(n_agents=2, n_red=6, **small)}
stepped = []
rng = np.random.default_rng(0)
for domain, task in suite.ALL_TASKS:
  env = suite.load(domain, task, task_kwargs={'random': 0, 'layout': layouts[task]})
  env.reset()
  for _ in range(5):
    env.step(env.task.in_form(rng.uniform(s.minimum, s.maximum)
                              for s in env.task.per_agent(env.action_spec())))
  stepped.append(task)
from vimaxson_mj.environments.adapters import gym_env, pettingzoo_env
g = gym_env.DiscoTechEnv('wall_solo_dense', task_kwargs={'layout': layouts['wall_solo']},
                         render_mode='rgb_array')
g.reset(seed=0)
g.step(g.action_space.sample())
p = pettingzoo_env.DiscoTechParallelEnv('wall', task_kwargs={'layout': layouts['wall']})
p.reset(seed=0)
p.step({a: p.action_space(a).sample() for a in p.agents})
before = gl.loaded_libraries()
frame = g.render() if '--render' in sys.argv else None
print(json.dumps({'stepped': stepped, 'before': before, 'after': gl.loaded_libraries(),
                  'frame_std': None if frame is None else float(frame.std())}))
'''


def _run(*args):
  env = {k: v for k, v in os.environ.items()
         if k not in ('DISPLAY', 'MUJOCO_GL', 'PYOPENGL_PLATFORM', gl.DEFERRED)}
  out = subprocess.run([sys.executable, '-c', _SCRIPT, *args], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=120)
  assert out.returncode == 0, out.stderr[-2000:]
  return json.loads(out.stdout.splitlines()[-1])


@pytest.mark.skipif(not os.path.exists('/proc/self/maps'), reason='no /proc here')
def test_importing_and_stepping_every_task_loads_no_gl_library_until_a_frame():
  from vimaxson_mj.environments import suite
  result = _run('--render' if gl.available('egl') else '--no-render')
  assert result['stepped'] == [t for _, t in suite.ALL_TASKS]
  assert result['before'] == []
  if gl.available('egl'):
    assert any(name.startswith('libEGL') for name in result['after'])
    assert result['frame_std'] > 0
