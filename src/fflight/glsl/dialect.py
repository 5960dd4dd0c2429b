"""The GLSL versions fflight writes, and the words each spells differently.

* ``"120"``: GLSL 1.20 (OpenGL 2.1): ``attribute``/``varying``, ``gl_FragColor``; no
  ``flat`` qualifier (flat shading goes through the built-in colour varyings and
  glShadeModel(GL_FLAT), see :mod:`fflight.glsl.stages`).
* ``"330"``: GLSL 3.30 core (OpenGL 3.3): ``in``/``out``, ``flat``, a declared fragment output.
* ``"300 es"``: GLSL ES 3.00 (OpenGL ES 3.0, WebGL2): as 3.30, with ``precision highp float``.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Dialect", "dialect", "VERSIONS", "FRAGMENT_OUTPUT"]

VERSIONS = ("120", "330", "300 es")

FRAGMENT_OUTPUT = "frag_color"
"""The fragment shader's colour output (GLSL 3.30 and ES 3.00; ``gl_FragColor`` in 1.20)."""


@dataclass(frozen=True)
class Dialect:
    version: str

    @property
    def modern(self) -> bool:
        """``in``/``out`` and ``flat`` (3.30, ES 3.00), rather than ``attribute``/``varying``."""
        return self.version != "120"

    @property
    def has_flat(self) -> bool:
        return self.modern

    def preamble(self) -> list[str]:
        """``#version`` and, for ES, the default precision (both stages: uniforms shared by
        the stages must agree in precision)."""
        lines = [f"#version {self.version}"]
        if self.version == "300 es":
            lines += ["precision highp float;", "precision highp int;"]
        return lines

    def attribute(self, type_: str, name: str) -> str:
        return f"{'in' if self.modern else 'attribute'} {type_} {name};"

    def varying(self, stage: str, type_: str, name: str, flat: bool = False) -> str:
        """A varying declared in ``stage`` ('vertex': an output, 'fragment': an input)."""
        if not self.modern:
            return f"varying {type_} {name};"
        qualifier = "out" if stage == "vertex" else "in"
        return f"{'flat ' if flat else ''}{qualifier} {type_} {name};"

    def uniform(self, type_: str, name: str) -> str:
        return f"uniform {type_} {name};"

    def fragment_output_declaration(self) -> list[str]:
        return [f"out vec4 {FRAGMENT_OUTPUT};"] if self.modern else []

    @property
    def fragment_output(self) -> str:
        return FRAGMENT_OUTPUT if self.modern else "gl_FragColor"


def dialect(version: str) -> Dialect:
    """The :class:`Dialect` of ``version`` ('120', '330' or '300 es')."""
    if version not in VERSIONS:
        raise ValueError(f"GLSL version {version!r}: allowed are " + ", ".join(map(repr, VERSIONS)))
    return Dialect(version)
