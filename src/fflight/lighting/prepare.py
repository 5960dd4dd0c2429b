"""The lighting state turned into what the kernels read, as Mesa's ffvertex_prog.c does.

Two parts, kept apart as Mesa keeps its generated program apart from its uniforms:

* :class:`StateKey` holds only the *structure* of the state: how many lights are on and,
  per light, whether it is positional, a spotlight, attenuated; local viewer, two-sided,
  separate specular; the colour-material mode that applies to the face being lit; whether
  the shininess is zero.  It is small and hashable (a cache key).
* :class:`Prepared` holds the *values*, precomputed once per state in the working dtype:
  per enabled light a row of :data:`LIGHT_COLUMNS`, and one row of :data:`MATERIAL_COLUMNS`.

Per light (OpenGL 2.1 §2.14.1; see :mod:`fflight.lighting.reference`):

* ``P`` — for a positional light P_pli.xyz / P_pli.w (divided here, in float64), for a
  directional one P_pli.xyz; ``POS`` is 1 or 0, so the kernel's one branch-free formula
  ``VP = P − POS·V`` gives P_pli − V or P_pli.xyz, both normalised per vertex.
* ``K0, K1, K2`` — k_0i, k_1i, k_2i; (1, 0, 0) for a directional light, for which
  att_i = 1 / (1 + 0·d + 0·d²) = 1 exactly.
* ``S`` — ŝ_dli = normalize(s_dli) (normalize(0) = 0), ``SEXP`` = s_rli, ``COS`` =
  :func:`~fflight.lighting.degenerate.cos_cutoff` (computed in float64, then cast).  A
  light with c_rli = 180 gets ŝ = 0, s_rli = 0, cos = 0: then x = 0 ≥ 0 and
  spot_i = 0⁰ = 1 exactly, so no light needs a separate code path.
* ``AMB, DIF, SPC`` — the light × material products a_cm*a_cli, d_cm*d_cli, s_cm*s_cli.
  Where GL_COLOR_MATERIAL replaces a material colour by the vertex colour, the column
  holds the light's colour alone (a_cli, d_cli or s_cli): the kernel sums
  Σ att·spot·a_cli (and the diffuse and specular sums) and multiplies the sum by the
  vertex colour once at the end, instead of once per light.

The material row holds ``BASE`` = e_cm + a_cm*a_cs (used when neither emission nor ambient
is a vertex colour), a_cs and the material colours (for the vertex-colour case), the alpha
of d_cm, the shininess s_rm and the normal's sign (−1 for the back face).  ``flags`` are
the structural switches the kernel reads: local viewer, separate specular, and which
material colours the vertex colour replaces.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..state import Lighting
from .degenerate import cos_cutoff, normalize

__all__ = ["LightKey", "StateKey", "Prepared", "state_key", "prepare",
           "LIGHT_COLUMNS", "MATERIAL_COLUMNS", "FLAG_NAMES"]

LIGHT_COLUMNS = ("PX", "PY", "PZ", "POS", "SX", "SY", "SZ", "SEXP", "COS", "K0", "K1", "K2",
                 "AMB_R", "AMB_G", "AMB_B", "DIF_R", "DIF_G", "DIF_B", "SPC_R", "SPC_G", "SPC_B")
(L_PX, L_PY, L_PZ, L_POS, L_SX, L_SY, L_SZ, L_SEXP, L_COS, L_K0, L_K1, L_K2,
 L_AMB, _, _, L_DIF, _, _, L_SPC, _, _) = range(len(LIGHT_COLUMNS))

MATERIAL_COLUMNS = ("BASE_R", "BASE_G", "BASE_B", "ACS_R", "ACS_G", "ACS_B",
                    "E_R", "E_G", "E_B", "A_R", "A_G", "A_B", "D_R", "D_G", "D_B",
                    "S_R", "S_G", "S_B", "ALPHA", "SRM", "NSIGN")
(M_BASE, _, _, M_ACS, _, _, M_E, _, _, M_A, _, _, M_D, _, _, M_S, _, _,
 M_ALPHA, M_SRM, M_NSIGN) = range(len(MATERIAL_COLUMNS))

FLAG_NAMES = ("LOCAL_VIEWER", "SEPARATE_SPECULAR", "CM_EMISSION", "CM_AMBIENT", "CM_DIFFUSE",
              "CM_SPECULAR")
F_LOCAL_VIEWER, F_SEPARATE, F_CM_E, F_CM_A, F_CM_D, F_CM_S = range(len(FLAG_NAMES))


@dataclass(frozen=True)
class LightKey:
    """The structure of one enabled light."""

    positional: bool
    spot: bool
    attenuated: bool


@dataclass(frozen=True)
class StateKey:
    """The structure of a lighting state for one face (no colour or position values)."""

    lights: tuple[LightKey, ...]
    local_viewer: bool
    two_side: bool
    separate_specular: bool
    color_material: Optional[str]
    """The colour-material mode that applies to the face lit (and has vertex colours), or None."""
    shininess_zero: bool

    @property
    def n_lights(self) -> int:
        return len(self.lights)


def state_key(lighting: Lighting, face: str = "front", has_colors: bool = False) -> StateKey:
    """The :class:`StateKey` of ``lighting`` when lighting ``face`` (with or without vertex colours)."""
    lm = lighting.light_model
    cm = lighting.color_material
    mode = cm.mode if cm is not None and has_colors and cm.applies_to(face) else None
    return StateKey(
        lights=tuple(LightKey(l.is_positional, l.is_spot, l.is_attenuated) for l in lighting.enabled_lights),
        local_viewer=lm.local_viewer, two_side=lm.two_side, separate_specular=lm.separate_specular,
        color_material=mode, shininess_zero=lighting.material_for(face).shininess == 0.0)


@dataclass(frozen=True, eq=False)
class Prepared:
    """Per-state values in the working dtype.

    ``lights`` (L, len(LIGHT_COLUMNS)), ``material`` (len(MATERIAL_COLUMNS),) and
    ``flags`` (len(FLAG_NAMES),) int64.  Read-only: they are cached and shared.
    """

    key: StateKey
    lights: np.ndarray
    material: np.ndarray
    flags: np.ndarray


def prepare(lighting: Lighting, face: str = "front", dtype=np.float64, has_colors: bool = False) -> Prepared:
    """The :class:`Prepared` values of ``lighting`` for ``face`` in ``dtype`` (float32 or float64).

    Cached on the (hashable, immutable) lighting state, so a scene lit many times
    prepares once.
    """
    return _prepare(lighting, face, np.dtype(dtype).str, bool(has_colors))


@functools.lru_cache(maxsize=128)
def _prepare(lighting: Lighting, face: str, dtype: str, has_colors: bool) -> Prepared:
    key = state_key(lighting, face, has_colors)
    replaced = set(lighting.color_material.colors) if key.color_material is not None else set()
    m = lighting.material_for(face)
    rgb = lambda c: np.asarray(c[:3], dtype=np.float64)  # noqa: E731
    e_cm, a_cm, d_cm, s_cm = rgb(m.emission), rgb(m.ambient), rgb(m.diffuse), rgb(m.specular)
    a_cs = rgb(lighting.light_model.ambient)
    one = np.ones(3)

    rows = []
    for light in lighting.enabled_lights:
        row = np.zeros(len(LIGHT_COLUMNS))
        P_pli = np.asarray(light.position, dtype=np.float64)
        if light.is_positional:
            row[L_PX:L_PX + 3] = P_pli[:3] / P_pli[3]
            row[L_POS] = 1.0
            row[L_K0:L_K0 + 3] = (light.constant_attenuation, light.linear_attenuation,
                                  light.quadratic_attenuation)
        else:
            row[L_PX:L_PX + 3] = P_pli[:3]
            row[L_K0:L_K0 + 3] = (1.0, 0.0, 0.0)          # att_i = 1 exactly
        if light.is_spot:
            row[L_SX:L_SX + 3] = normalize(np.asarray(light.spot_direction, dtype=np.float64))
            row[L_SEXP] = light.spot_exponent
            row[L_COS] = cos_cutoff(light.spot_cutoff)
        # else: ŝ = 0, s_rli = 0, cos = 0, so spot_i = 0⁰ = 1 (see the module docstring)
        row[L_AMB:L_AMB + 3] = rgb(light.ambient) * (one if "ambient" in replaced else a_cm)
        row[L_DIF:L_DIF + 3] = rgb(light.diffuse) * (one if "diffuse" in replaced else d_cm)
        row[L_SPC:L_SPC + 3] = rgb(light.specular) * (one if "specular" in replaced else s_cm)
        rows.append(row)

    mat = np.zeros(len(MATERIAL_COLUMNS))
    mat[M_BASE:M_BASE + 3] = e_cm + a_cm * a_cs
    mat[M_ACS:M_ACS + 3] = a_cs
    mat[M_E:M_E + 3], mat[M_A:M_A + 3], mat[M_D:M_D + 3], mat[M_S:M_S + 3] = e_cm, a_cm, d_cm, s_cm
    mat[M_ALPHA] = m.diffuse[3]
    mat[M_SRM] = m.shininess
    mat[M_NSIGN] = -1.0 if face == "back" else 1.0

    flags = np.zeros(len(FLAG_NAMES), dtype=np.int64)
    flags[F_LOCAL_VIEWER] = key.local_viewer
    flags[F_SEPARATE] = key.separate_specular
    flags[F_CM_E] = "emission" in replaced
    flags[F_CM_A] = "ambient" in replaced
    flags[F_CM_D] = "diffuse" in replaced
    flags[F_CM_S] = "specular" in replaced

    dt = np.dtype(dtype)
    lights = np.ascontiguousarray(np.array(rows).reshape(len(rows), len(LIGHT_COLUMNS)), dtype=dt)
    material = np.ascontiguousarray(mat, dtype=dt)
    for a in (lights, material, flags):
        a.setflags(write=False)
    return Prepared(key=key, lights=lights, material=material, flags=flags)
