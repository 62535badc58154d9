"""The MJCF is found after a non-editable install, run from another directory."""

import os
import subprocess
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.mark.slow
def test_non_editable_install_finds_the_mjcf(tmp_path):
  target = tmp_path / 'site'
  subprocess.run([sys.executable, '-m', 'pip', 'install', '-q', '--no-deps',
                  '--target', str(target), REPO],
                 check=True, timeout=300, cwd=tmp_path)
  script = ('import vimaxson_mj, os; from vimaxson_mj import suite; from vimaxson_mj.world.mjcf import files as mjcf_files; '
            'assert vimaxson_mj.__file__.startswith(os.environ["PYTHONPATH"]), '
            'vimaxson_mj.__file__; '
            'print(mjcf_files.xml_dir()); '
            'env = suite.load("discotech", "wall", task_kwargs={"random": 0}); '
            'print(env.reset().first())')
  env = dict(os.environ, PYTHONPATH=str(target))
  proc = subprocess.run([sys.executable, "-c", script], timeout=120,
                        cwd=tmp_path, env=env, capture_output=True, text=True)
  assert proc.returncode == 0, proc.stderr
  out = proc.stdout
  assert str(target) in out.splitlines()[0]
  assert out.splitlines()[1] == 'True'
