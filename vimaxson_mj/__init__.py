"""vimaxson-mj: the VI-MAXSON animats of Crabbe & Dyer in a physical MuJoCo DiscoTech.

The package reads as the design:

* `brain`: the seven networks and their learning rules (pure numpy, no physics);
* `world`: the physical DiscoTech (MJCF scene, layout, senses, motion, drives);
* `environments`: the dm_control tasks, their `suite` registry, Gymnasium and PettingZoo
  (importing the package registers the Gymnasium ids when Gymnasium is installed);
* `experiments`: the paper's protocol (cases A, B and C), runs, observers and records;
* `reporting`: tables, figures, plots and video;
* `study`: physics-fidelity studies; `infra`: executor, outputs, provenance, GL.

`vocabulary` (colours, sense types, actions), `contract` (one agent's observation and
action), `motion` (what a motion command means) and `ufuncs` are the language the brain
and the world share.
"""

import importlib.util as _util

from vimaxson_mj.infra import gl as _gl

# Before dm_control or MuJoCo pick an OpenGL backend (and load its library) themselves:
# without a display, none is loaded until the first frame (`infra.gl`).
_gl.choose_backend()

if _util.find_spec('gymnasium') is not None:
  # Gymnasium's documented way for a package of environments (it reads no entry points
  # since 1.0): the ids registered on import (`environments.adapters.registration`).
  from vimaxson_mj.environments.adapters import registration as _registration
  _registration.register()


def __getattr__(name):
  """``from vimaxson_mj import suite``: the registry, imported when first asked for."""
  if name == 'suite':
    from vimaxson_mj.environments import suite
    return suite
  raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
