"""The state key: the *structure* of a lighting state, as Mesa's ``ffvertex_prog.c`` keys it.

Code is generated once per key (and shading mode and GLSL version) and cached; every
*value* — colours, positions, exponents, matrices — travels separately as a uniform
(:mod:`fflight.glsl.uniforms`).  Two lighting states that differ only in values share one
generated program.

The key holds exactly what changes the code:

* per enabled light (:class:`LightKey`): directional or positional (P_pli.w = 0 or not),
  spotlight or not (c_rli ≠ 180), attenuated or not (positional with (k_0, k_1, k_2) ≠
  (1, 0, 0); otherwise att_i = 1);
* local viewer (v_bs), separate specular (c_es), two-sided lighting (t_bs: a back face);
* per face (:class:`FaceKey`): the colour-material mode that applies to that face, and
  whether the shininess s_rm is zero (then the specular factor is f_i, no power);
* GL_NORMALIZE and GL_RESCALE_NORMAL.

The key is canonical: the back face is ``None`` unless two-sided lighting is on (with it
off, every polygon gets the front colour, so the back material is never read).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from ..state import Lighting

__all__ = ["LightKey", "FaceKey", "StateKey", "state_key"]


@dataclass(frozen=True)
class LightKey:
    """The structure of one enabled light."""

    positional: bool
    spot: bool
    attenuated: bool

    def describe(self) -> str:
        """E.g. 'positional, spot, attenuated'."""
        parts = ["positional" if self.positional else "directional"]
        if self.spot:
            parts.append("spot")
        if self.attenuated:
            parts.append("attenuated")
        return ", ".join(parts)


@dataclass(frozen=True)
class FaceKey:
    """The structure of one face's material."""

    color_material: Optional[str]
    """The GL_COLOR_MATERIAL mode that applies to this face ('emission', 'ambient',
    'diffuse', 'specular', 'ambient_and_diffuse'), or None."""
    shininess_zero: bool
    """s_rm = 0: the specular factor is f_i · (n ⊙ ĥ_i)^0 = f_i."""

    @property
    def replaced(self) -> frozenset[str]:
        """The material colours the vertex colour stands in for: a subset of
        {'emission', 'ambient', 'diffuse', 'specular'}."""
        if self.color_material is None:
            return frozenset()
        if self.color_material == "ambient_and_diffuse":
            return frozenset(("ambient", "diffuse"))
        return frozenset((self.color_material,))

    def describe(self) -> str:
        parts = [f"color material {self.color_material}" if self.color_material else "no color material"]
        parts.append("shininess 0" if self.shininess_zero else "shininess > 0")
        return ", ".join(parts)


@dataclass(frozen=True)
class StateKey:
    """The structure of a lighting state: small, hashable, the cache key of the generated code."""

    lights: tuple[LightKey, ...]
    local_viewer: bool
    separate_specular: bool
    front: FaceKey
    back: Optional[FaceKey]
    """The back face's key under two-sided lighting, else None."""
    normalize: bool = False
    rescale_normal: bool = False

    @property
    def n_lights(self) -> int:
        return len(self.lights)

    @property
    def two_side(self) -> bool:
        return self.back is not None

    @property
    def faces(self) -> tuple[tuple[str, FaceKey], ...]:
        """(name, key) of the faces lit: front, and back under two-sided lighting."""
        return (("front", self.front),) + ((("back", self.back),) if self.back is not None else ())

    @property
    def uses_color(self) -> bool:
        """Whether the program reads the vertex colour (GL_COLOR_MATERIAL on a lit face)."""
        return any(face.color_material is not None for _, face in self.faces)

    def describe(self) -> list[str]:
        """The key in words, one line per item (for the generated code's header)."""
        lines = [f"{self.n_lights} light{'s' if self.n_lights != 1 else ''}"]
        lines += [f"  light {i}: {light.describe()}" for i, light in enumerate(self.lights)]
        lines.append("local viewer" if self.local_viewer else "infinite viewer")
        lines.append("separate specular color" if self.separate_specular else "single color")
        lines.append("two-sided lighting" if self.two_side else "one-sided lighting")
        lines += [f"{name} face: {face.describe()}" for name, face in self.faces]
        if self.normalize:
            lines.append("GL_NORMALIZE")
        if self.rescale_normal:
            lines.append("GL_RESCALE_NORMAL")
        return lines


def _face_key(lighting: Lighting, face: str, has_colors: bool) -> FaceKey:
    cm = lighting.color_material
    mode = cm.mode if cm is not None and has_colors and cm.applies_to(face) else None
    return FaceKey(color_material=mode, shininess_zero=lighting.material_for(face).shininess == 0.0)


def state_key(lighting: Lighting, *, normalize: bool = False, rescale_normal: bool = False,
              has_colors: bool = True) -> StateKey:
    """The :class:`StateKey` of ``lighting``.

    ``has_colors``: whether vertex colours feed GL_COLOR_MATERIAL (a fixed-function program
    always has a current colour, so this is true unless the caller has no colours at all).
    """
    lm = lighting.light_model
    return StateKey(
        lights=tuple(LightKey(light.is_positional, light.is_spot, light.is_attenuated)
                     for light in lighting.enabled_lights),
        local_viewer=lm.local_viewer,
        separate_specular=lm.separate_specular,
        front=_face_key(lighting, "front", has_colors),
        back=_face_key(lighting, "back", has_colors) if lm.two_side else None,
        normalize=bool(normalize),
        rescale_normal=bool(rescale_normal))
