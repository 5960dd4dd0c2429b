r"""The uniforms of a generated program: their names and types per key, and their values.

Mesa's ``ffvertex_prog.c`` keeps the values out of the code; so does fflight.  Names
follow the equation (OpenGL 2.1 §2.14.1); ``i`` counts the *enabled* lights, in order:

=================================  =====  ===================================================
name                               type   value
=================================  =====  ===================================================
``modelview``                      mat4   M, object → eye coordinates
``projection``                     mat4   the projection matrix
``normal_matrix``                  mat3   (M₃ₓ₃⁻¹)ᵀ, object → eye normals
``normal_scale``                   float  GL_RESCALE_NORMAL's f (only with it)
``light{i}_position``              vec3   P_pli.xyz / P_pli.w, eye coordinates (positional)
``light{i}_VPpli``                 vec3   VP_pli = normalize(P_pli.xyz) (directional)
``light{i}_h_hat``                 vec3   ĥ_i = normalize(VP_pli + (0, 0, 1)) (directional,
                                          infinite viewer)
``light{i}_k``                     vec3   (k_0i, k_1i, k_2i) (attenuated)
``light{i}_s_dli``                 vec3   ŝ_dli = normalize(s_dli), eye coordinates (spot)
``light{i}_s_rli``                 float  spot exponent s_rli (spot)
``light{i}_cos_c_rli``             float  cos(c_rli), exact at 0° and 90° (spot)
``light{i}_{face}_acm_acli``       vec3   a_cm*a_cli (``face`` = front | back)
``light{i}_{face}_dcm_dcli``       vec3   d_cm*d_cli
``light{i}_{face}_scm_scli``       vec3   s_cm*s_cli
``light{i}_a_cli`` …``_s_cli``     vec3   the light's colour alone, where GL_COLOR_MATERIAL
                                          makes the vertex colour stand in for a_cm, d_cm or s_cm
``{face}_base``                    vec3   e_cm + a_cm*a_cs
``{face}_acm_acs``                 vec3   a_cm*a_cs (colour material replaces e_cm)
``{face}_e_cm``, ``a_cs``          vec3   e_cm and a_cs (colour material replaces a_cm)
``{face}_alpha``                   float  the alpha of d_cm (unless colour material replaces d_cm)
``{face}_s_rm``                    float  shininess s_rm (unless it is 0)
=================================  =====  ===================================================

Values are plain Python floats and lists (JSON-serialisable), computed in float64;
matrices are flat lists in column-major order, as ``glUniformMatrix4fv(…, GL_FALSE, …)``
takes them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from ..lighting.degenerate import cos_cutoff, normalize
from ..state import Lighting
from .key import StateKey

__all__ = ["Uniform", "declarations", "lighting_declarations", "geometry_declarations",
           "uniform_values", "light_uniform", "face_uniform", "COLOR_TERMS"]

COLOR_TERMS = (("ambient", "a"), ("diffuse", "d"), ("specular", "s"))
"""The three per-light colour terms: (material colour name, the equation's letter)."""


@dataclass(frozen=True)
class Uniform:
    """One uniform: its GLSL ``name`` and ``type``, and what it holds, in the equation's words."""

    name: str
    type: str
    meaning: str


def light_uniform(i: int, field: str) -> str:
    """``light{i}_{field}``."""
    return f"light{i}_{field}"


def face_uniform(face: str, field: str) -> str:
    """``{face}_{field}``."""
    return f"{face}_{field}"


def product_uniform(i: int, face: str, letter: str, replaced: bool) -> str:
    """The uniform light i contributes to a face's ``letter`` ('a', 'd', 's') sum:
    x_cm*x_cli, or x_cli alone where colour material replaces x_cm."""
    if replaced:
        return light_uniform(i, f"{letter}_cli")
    return light_uniform(i, f"{face}_{letter}cm_{letter}cli")


def geometry_declarations(key: StateKey) -> list[Uniform]:
    """The transform's uniforms (read by the vertex stage)."""
    out = [Uniform("modelview", "mat4", "M: object → eye coordinates"),
           Uniform("projection", "mat4", "the projection matrix: eye → clip coordinates"),
           Uniform("normal_matrix", "mat3", "the inverse transpose of M's upper-left 3×3")]
    if key.rescale_normal:
        out.append(Uniform("normal_scale", "float", "GL_RESCALE_NORMAL: 1/sqrt(m31² + m32² + m33²) of M⁻¹"))
    return out


def lighting_declarations(key: StateKey) -> list[Uniform]:
    """The lighting equation's uniforms (read by the stage that evaluates it)."""
    out: list[Uniform] = []
    shared: dict[str, Uniform] = {}
    for i, light in enumerate(key.lights):
        if light.positional:
            out.append(Uniform(light_uniform(i, "position"), "vec3", "P_pli.xyz / P_pli.w, eye coordinates"))
        else:
            out.append(Uniform(light_uniform(i, "VPpli"), "vec3", "VP_pli = normalize(P_pli.xyz)"))
            if not key.local_viewer:
                out.append(Uniform(light_uniform(i, "h_hat"), "vec3", "ĥ_i = normalize(VP_pli + (0, 0, 1))"))
        if light.attenuated:
            out.append(Uniform(light_uniform(i, "k"), "vec3", "(k_0i, k_1i, k_2i), the attenuation factors"))
        if light.spot:
            out += [Uniform(light_uniform(i, "s_dli"), "vec3", "ŝ_dli = normalize(s_dli), eye coordinates"),
                    Uniform(light_uniform(i, "s_rli"), "float", "s_rli, the spot exponent"),
                    Uniform(light_uniform(i, "cos_c_rli"), "float", "cos(c_rli), the spot cutoff's cosine")]
        for face, fk in key.faces:
            for colour, letter in COLOR_TERMS:
                replaced = colour in fk.replaced
                name = product_uniform(i, face, letter, replaced)
                if replaced:
                    shared.setdefault(name, Uniform(name, "vec3", f"{letter}_cli (the vertex colour stands in "
                                                                  f"for {letter}_cm)"))
                else:
                    out.append(Uniform(name, "vec3", f"{letter}_cm*{letter}_cli, {face} material × light {i}"))
    out += shared.values()
    needs_a_cs = False
    for face, fk in key.faces:
        rep = fk.replaced
        if "emission" in rep:
            out.append(Uniform(face_uniform(face, "acm_acs"), "vec3", f"a_cm*a_cs, {face} material × scene ambient"))
        elif "ambient" in rep:
            out.append(Uniform(face_uniform(face, "e_cm"), "vec3", f"e_cm, {face} material emission"))
            needs_a_cs = True
        else:
            out.append(Uniform(face_uniform(face, "base"), "vec3", f"e_cm + a_cm*a_cs, {face} material"))
        if "diffuse" not in rep:
            out.append(Uniform(face_uniform(face, "alpha"), "float", f"the alpha of d_cm, {face} material"))
        if not fk.shininess_zero:
            out.append(Uniform(face_uniform(face, "s_rm"), "float", f"s_rm, {face} material shininess"))
    if needs_a_cs:
        out.append(Uniform("a_cs", "vec3", "a_cs, the scene ambient"))
    return out


def declarations(key: StateKey) -> list[Uniform]:
    """Every uniform of a program for ``key``."""
    return geometry_declarations(key) + lighting_declarations(key)


def _vec(v) -> list[float]:
    return [float(x) for x in v]


def _column_major(m: np.ndarray) -> list[float]:
    return [float(x) for x in np.asarray(m, dtype=np.float64).T.ravel()]


def uniform_values(key: StateKey, lighting: Lighting, *, modelview: Optional[np.ndarray] = None,
                   projection: Optional[np.ndarray] = None) -> dict[str, Any]:
    """name → value of every uniform of ``key`` for ``lighting`` (lights in eye coordinates).

    ``modelview`` and ``projection`` default to the identity.  The light × material
    products and the base colour are computed here, once per state, in float64.
    """
    lights = lighting.enabled_lights
    if len(lights) != key.n_lights:
        raise ValueError(f"uniform_values: the key has {key.n_lights} lights, the lighting {len(lights)} enabled")
    M = np.eye(4) if modelview is None else np.asarray(modelview, dtype=np.float64)
    P = np.eye(4) if projection is None else np.asarray(projection, dtype=np.float64)
    M3 = M[:3, :3]
    values: dict[str, Any] = {
        "modelview": _column_major(M),
        "projection": _column_major(P),
        "normal_matrix": _column_major(np.linalg.inv(M3).T),
        "normal_scale": float(1.0 / np.sqrt(np.sum(np.linalg.inv(M3)[2] ** 2))),
    }
    rgb = lambda c: np.asarray(c[:3], dtype=np.float64)  # noqa: E731
    a_cs = rgb(lighting.light_model.ambient)
    values["a_cs"] = _vec(a_cs)
    for face in ("front", "back"):
        m = lighting.material_for(face)
        e_cm, a_cm = rgb(m.emission), rgb(m.ambient)
        values[face_uniform(face, "base")] = _vec(e_cm + a_cm * a_cs)
        values[face_uniform(face, "acm_acs")] = _vec(a_cm * a_cs)
        values[face_uniform(face, "e_cm")] = _vec(e_cm)
        values[face_uniform(face, "alpha")] = float(m.diffuse[3])
        values[face_uniform(face, "s_rm")] = float(m.shininess)
    for i, light in enumerate(lights):
        P_pli = np.asarray(light.position, dtype=np.float64)
        if light.is_positional:
            values[light_uniform(i, "position")] = _vec(P_pli[:3] / P_pli[3])
        else:
            VP_pli = normalize(P_pli[:3])
            values[light_uniform(i, "VPpli")] = _vec(VP_pli)
            values[light_uniform(i, "h_hat")] = _vec(normalize(VP_pli + np.array([0.0, 0.0, 1.0])))
        values[light_uniform(i, "k")] = [light.constant_attenuation, light.linear_attenuation,
                                         light.quadratic_attenuation]
        values[light_uniform(i, "s_dli")] = _vec(normalize(np.asarray(light.spot_direction, dtype=np.float64)))
        values[light_uniform(i, "s_rli")] = float(light.spot_exponent)
        values[light_uniform(i, "cos_c_rli")] = float(cos_cutoff(light.spot_cutoff))
        for colour, letter in COLOR_TERMS:
            x_cli = rgb(getattr(light, colour))
            values[light_uniform(i, f"{letter}_cli")] = _vec(x_cli)
            for face in ("front", "back"):
                x_cm = rgb(getattr(lighting.material_for(face), colour))
                values[product_uniform(i, face, letter, False)] = _vec(x_cm * x_cli)
    return {u.name: values[u.name] for u in declarations(key)}


