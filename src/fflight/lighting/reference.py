r"""The lighting equation in NumPy, float64: the specification in code.

OpenGL 2.1 §2.14.1.  For a vertex V with eye-space normal n, the front colour is

    c = e_cm + a_cm*a_cs
        + Σ_i att_i · spot_i · [ a_cm*a_cli
                                 + (n ⊙ VP_pli) · d_cm*d_cli
                                 + f_i · (n ⊙ ĥ_i)^s_rm · s_cm*s_cli ]

with ``u ⊙ v = max(u·v, 0)`` and, per light i,

    VP_pli = normalize(P_pli.xyz/P_pli.w − V.xyz/V.w)      (positional, P_pli.w ≠ 0)
           = normalize(P_pli.xyz)                          (directional, w = 0)
    att_i  = 1 / (k_0i + k_1i·d + k_2i·d²),  d = |P_pli − V|  (positional), 1 (directional)
    spot_i = x^s_rli if x ≥ cos(c_rli), 0 otherwise, x = (−VP_pli) ⊙ ŝ_dli;  1 if c_rli = 180
    ĥ_i    = normalize(VP_pli + VP_e)  (local viewer; VP_e = normalize(−V))
           = normalize(VP_pli + (0, 0, 1))                  (infinite viewer)
    f_i    = 1 if n ⊙ VP_pli ≠ 0, else 0;   0⁰ = 1.

Each colour is clamped to [0, 1] after the sum; alpha is d_cm's alpha.  With
separate_specular_color the specular sum is the secondary colour.

``specular="phong"`` swaps Blinn's (n ⊙ ĥ_i)^s_rm for Phong's (R_i ⊙ VP_e)^s_rm with
R_i = 2(n·VP_pli)n − VP_pli, the model the notes derive first.  That is **not GL**; it is
there to compare the two.

Degenerate geometry is defined so that finite input never gives NaN (see
:mod:`fflight.lighting.degenerate`): normalize(0) = 0, and an attenuation denominator
below :data:`~fflight.lighting.degenerate.DEN_MIN` is taken as DEN_MIN.

This module is deliberately plain: one light at a time, whole arrays, the equation's
names.  The numba kernels in :mod:`fflight.lighting._kernels` are held to it by the tests.
"""

from __future__ import annotations

import numpy as np

from ..state import Lighting
from .degenerate import DEN_MIN, clamp01, cos_cutoff, normalize
from .materials import vertex_materials
from .result import ShadeResult, Terms

__all__ = ["shade_reference"]


def _dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.sum(u * v, axis=-1)


def _odot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """u ⊙ v = max(u·v, 0)."""
    return np.maximum(_dot(u, v), 0.0)


def shade_reference(lighting: Lighting, positions: np.ndarray, normals: np.ndarray, *,
                    face: str = "front", colors: np.ndarray | None = None,
                    terms: bool = False, specular: str = "blinn") -> ShadeResult:
    """Evaluate the lighting equation for N eye-space vertices, in float64.

    Parameters
    ----------
    lighting : Lighting
        Lights in eye coordinates (``space`` is ignored).
    positions : (N, 4) float64
        Eye-space vertex positions V (homogeneous, w ≠ 0).
    normals : (N, 3) float64
        Eye-space normals n, used as given (their length matters).
    face : 'front' or 'back'
        'back' lights with the back material and −n (two-sided lighting of back faces).
    colors : (N, 4) float64 or None
        Vertex colours for GL_COLOR_MATERIAL.
    terms : bool
        Also return every term (:class:`~fflight.lighting.result.Terms`).
    specular : 'blinn' or 'phong'
        GL's half-vector specular (the default), or Phong's reflection vector (not GL).

    The inputs are expected already checked (shape, finiteness) by :func:`fflight.shade`.
    """
    V = np.asarray(positions, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    if face == "back":
        n = -n
    N = V.shape[0]
    e_cm, a_cm, d_cm, s_cm, alpha, s_rm = vertex_materials(lighting, face, colors, N)
    a_cs = np.asarray(lighting.light_model.ambient[:3])

    V3 = V[:, :3] / V[:, 3:4]                       # V.xyz / V.w
    if lighting.light_model.local_viewer:
        VP_e = normalize(-V3)                       # the eye sits at the eye-space origin
    else:
        VP_e = np.broadcast_to(np.array([0.0, 0.0, 1.0]), V3.shape)

    base = e_cm + a_cm * a_cs                       # e_cm + a_cm*a_cs
    ambient_l, diffuse_l, specular_l = [], [], []
    att_l, spot_l, ndvp_l, ndh_l, f_l, spec_l = [], [], [], [], [], []
    index = []
    for i, light in enumerate(lighting.lights):
        if not light.enabled:
            continue
        index.append(i)
        P_pli = np.asarray(light.position)
        a_cli, d_cli, s_cli = (np.asarray(c[:3]) for c in (light.ambient, light.diffuse, light.specular))
        k_0i, k_1i, k_2i = light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation

        if P_pli[3] != 0.0:                         # positional light
            VP = P_pli[:3] / P_pli[3] - V3
            d = np.sqrt(_dot(VP, VP))
            VP_pli = normalize(VP)
            att_i = 1.0 / np.maximum(k_0i + k_1i * d + k_2i * d * d, DEN_MIN)
        else:                                       # directional light
            VP_pli = np.broadcast_to(normalize(P_pli[:3]), V3.shape)
            att_i = np.ones(N)

        if light.spot_cutoff != 180.0:
            s_dli = normalize(np.asarray(light.spot_direction))
            x = _odot(-VP_pli, s_dli)
            spot_i = np.where(x >= cos_cutoff(light.spot_cutoff), np.power(x, light.spot_exponent), 0.0)
        else:
            spot_i = np.ones(N)

        n_dot_VP = _odot(n, VP_pli)
        f_i = (n_dot_VP != 0.0).astype(np.float64)
        if specular == "phong":                     # not GL: R_i = 2(n·VP_pli)n − VP_pli
            R_i = 2.0 * _dot(n, VP_pli)[:, None] * n - VP_pli
            n_dot_h = _odot(R_i, VP_e)              # R_i ⊙ VP_e stands in for n ⊙ ĥ_i
        else:
            h_hat = normalize(VP_pli + VP_e)
            n_dot_h = _odot(n, h_hat)
        spec_i = f_i * np.power(n_dot_h, s_rm)      # f_i · (n ⊙ ĥ_i)^s_rm, 0⁰ = 1

        w = (att_i * spot_i)[:, None]
        ambient_l.append(w * a_cm * a_cli)
        diffuse_l.append(w * n_dot_VP[:, None] * d_cm * d_cli)
        specular_l.append(w * spec_i[:, None] * s_cm * s_cli)
        att_l.append(att_i), spot_l.append(spot_i), ndvp_l.append(n_dot_VP)
        ndh_l.append(n_dot_h), f_l.append(f_i), spec_l.append(spec_i)

    def stack(parts, shape):
        return np.stack(parts) if parts else np.zeros((0,) + shape)

    A, D, S = (stack(p, (N, 3)) for p in (ambient_l, diffuse_l, specular_l))
    c = base + A.sum(axis=0) + D.sum(axis=0)
    spec_sum = S.sum(axis=0)
    primary = np.empty((N, 4))
    secondary = np.zeros((N, 4))
    if lighting.light_model.separate_specular:
        primary[:, :3] = clamp01(c)
        secondary[:, :3] = clamp01(spec_sum)
    else:
        primary[:, :3] = clamp01(c + spec_sum)
    primary[:, 3] = clamp01(alpha)                  # the alpha of d_cm

    t = None
    if terms:
        t = Terms(e_cm=np.array(e_cm), a_cm_a_cs=a_cm * a_cs,
                  ambient=A, diffuse=D, specular=S,
                  att=stack(att_l, (N,)), spot=stack(spot_l, (N,)), n_dot_VP=stack(ndvp_l, (N,)),
                  n_dot_h=stack(ndh_l, (N,)), f=stack(f_l, (N,)), spec=stack(spec_l, (N,)),
                  light_index=tuple(index), specular_model=specular)
    return ShadeResult(primary=primary, secondary=secondary, terms=t)
