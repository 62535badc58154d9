"""vimaxson-mj: the VI-MAXSON animats of Crabbe & Dyer in a physical MuJoCo DiscoTech."""

from vimaxson_mj import gl as _gl

_gl.choose_backend()  # before dm_control or mujoco pick an OpenGL backend themselves.
