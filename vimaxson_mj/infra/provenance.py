"""What a record was made with: the versions and the CPU that decide its last bits.

A run's trajectory diverges with the last bit of a floating-point result, and numpy's and
MuJoCo's results depend on the CPU's vector extensions (docs/getting-started.md, "Reproducing the records"),
so a record names them; records of different platforms are samples of the same model, not
the same runs.
"""

import datetime
import importlib.metadata
import os
import platform as platform_lib
import subprocess

PACKAGES = ('numpy', 'mujoco', 'dm_control')


def cpu_model():
  """The CPU's model name (Linux /proc/cpuinfo), or the platform's processor string."""
  try:
    with open('/proc/cpuinfo') as f:
      for line in f:
        if line.startswith('model name'):
          return line.split(':', 1)[1].strip()
  except OSError:
    pass
  return platform_lib.processor() or 'unknown'


def simd_found():
  """The CPU features numpy found and dispatches to (e.g. 'AVX2', 'AVX512_SKX')."""
  try:
    from numpy._core._multiarray_umath import __cpu_features__ as features
  except ImportError:                       # numpy < 2
    from numpy.core._multiarray_umath import __cpu_features__ as features
  return sorted(k for k, v in features.items() if v)


def platform():
  """{python, numpy, mujoco, dm_control, cpu, simd}: what this process computes with."""
  info = {'python': platform_lib.python_version()}
  info.update({name: importlib.metadata.version(name) for name in PACKAGES})
  info.update(cpu=cpu_model(), simd=simd_found())
  return info


_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def commit():
  """The git commit of this checkout ('+changes' appended when a tracked file outside
  results/ differs from it: records being remade are not a change of code), or None when
  the code is not a git checkout (an installed wheel, say)."""
  if not os.path.exists(os.path.join(_ROOT, '.git')):
    return None
  try:
    rev = subprocess.run(['git', 'rev-parse', 'HEAD'], cwd=_ROOT, capture_output=True,
                         text=True, check=True).stdout.strip()
    dirty = subprocess.run(['git', 'status', '--porcelain', '--untracked-files=no', '--', '.',
                            ':(exclude)results'],
                           cwd=_ROOT, capture_output=True, text=True).stdout.strip()
  except (OSError, subprocess.CalledProcessError):
    return None
  return rev + ('+changes' if dirty else '')


def now():
  """The current UTC time, ISO 8601 to the second."""
  return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')


def stamp(command_line):
  """{command, commit, date, platform}: what a record says made it (taken when the command
  starts, so a long run names the code it loaded)."""
  return {'command': command_line, 'commit': commit(), 'date': now(),
          'platform': platform()}
