"""GLSL that reproduces OpenGL's fixed-function lighting, and a GL backend that renders with it.

* :func:`generate` — a lighting state or a scene's object → vertex and fragment shaders
  (GLSL 1.20, 3.30 or ES 3.00; smooth, flat or phong shading) and their uniform values.
  The code is built by small emitting functions (:mod:`.emit`) from a hashable
  :class:`StateKey` (:mod:`.key`) and cached per key, as Mesa's ``ffvertex_prog.c`` does;
  every value is a uniform (:mod:`.uniforms`).
* :func:`render_gl` — :func:`fflight.render`'s contract, drawn by a GL context (moderngl,
  standalone EGL) with the generated shaders; :func:`gl_available` says whether one can be
  made here; :func:`render_backend` picks gl, cpu or auto (``fflight render --backend``).
* :func:`cli_glsl` — the ``fflight glsl`` command.

Importing this package imports no GL library; :func:`render_gl` and :func:`gl_available` do.
"""

from .backend import GLUnavailable, gl_available, render_backend, render_gl
from .cli import cli_glsl, write_program
from .generate import Program, ShaderCode, generate, shader_code
from .key import FaceKey, LightKey, StateKey, state_key

__all__ = ["generate", "Program", "ShaderCode", "shader_code", "StateKey", "LightKey", "FaceKey",
           "state_key", "render_gl", "render_backend", "gl_available", "GLUnavailable", "cli_glsl", "write_program"]
