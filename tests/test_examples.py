"""The examples run, for a few steps each, and print what they did."""

import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _run(script, *args):
  """The standard output of `examples/script` run with `args`."""
  return subprocess.run([sys.executable, os.path.join('examples', script), *args],
                        cwd=ROOT, capture_output=True, text=True, timeout=120,
                        check=True).stdout


@pytest.mark.parametrize('task', ['wall', 'wall_solo'])
def test_random_policy(task):
  out = _run('random_policy.py', '--task', task, '--steps', '25')
  assert re.fullmatch(rf'{task}: 25 steps, reward \d+ \(all agents\)\n', out), out


def test_gym_training_with_a_vector_env():
  out = _run('gym_training.py', '--iterations', '2', '--steps', '15', '--envs', '2')
  assert re.fullmatch(r'(iteration \d: return [\d.]+ \(best [\d.]+\)\n){2}', out), out


def test_pettingzoo_loop():
  out = _run('pettingzoo_loop.py', '--steps', '25')
  assert re.fullmatch(r"wall: 25 steps, returns \{'agent_0': [\d.]+, 'agent_1': [\d.]+\}\n",
                      out), out


def test_the_sb3_example_names_its_extra_in_one_line_when_it_is_missing():
  """Stable-Baselines3 made unimportable (as where the [rl] extra is not installed)."""
  code = ("import runpy, sys; sys.modules['stable_baselines3'] = None; "
          "runpy.run_path('examples/sb3_ppo.py', run_name='__main__')")
  out = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
  assert (out.returncode, out.stdout) == (1, '')
  assert out.stderr == ("examples/sb3_ppo.py needs Stable-Baselines3 and PyTorch: "
                        "pip install -e '.[rl]'\n")
