"""Object → eye coordinates: vertices by the modelview M, normals by the normal matrix,
lights by the modelview current when they are specified (OpenGL 2.1 §2.11.3, §2.14.1)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .._math import normalize
from ..state import Light, Lighting

__all__ = ["normal_matrix", "rescale_factor", "normalize", "transform_positions",
           "transform_normals", "place_light", "place_lights", "vertex_stage"]


def normal_matrix(modelview: np.ndarray) -> np.ndarray:
    """(3, 3) inverse transpose of M's upper-left 3×3: n_eye = N @ n (column vectors).

    GL writes this as the row vector n·M⁻¹; it is the same product.
    """
    return np.linalg.inv(np.asarray(modelview, dtype=float)[:3, :3]).T


def rescale_factor(modelview: np.ndarray) -> float:
    """GL_RESCALE_NORMAL's f = 1/sqrt(m31² + m32² + m33²), (m3j) the third row of M⁻¹ (3×3).

    Exact only for uniform scaling, as the specification says.
    """
    inv = np.linalg.inv(np.asarray(modelview, dtype=float)[:3, :3])
    return float(1.0 / np.sqrt(np.sum(inv[2] ** 2)))


def transform_positions(modelview: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """(N, 4) eye coordinates of (N, 3) or (N, 4) object-space positions (w = 1 when absent)."""
    p = np.asarray(positions, dtype=float)
    if p.shape[-1] == 3:
        p = np.concatenate([p, np.ones(p.shape[:-1] + (1,))], axis=-1)
    return p @ np.asarray(modelview, dtype=float).T


def transform_normals(modelview: np.ndarray, normals: np.ndarray, *, normalize_: bool = False,
                      rescale: bool = False) -> np.ndarray:
    """(N, 3) eye-space normals: N @ n, then GL_RESCALE_NORMAL's f, then GL_NORMALIZE.

    Without either flag the result keeps the length the matrix gives it: a non-unit
    normal changes the lighting, exactly as in GL.
    """
    n = np.asarray(normals, dtype=float) @ normal_matrix(modelview).T
    if rescale:
        n = n * rescale_factor(modelview)
    if normalize_:
        n = normalize(n)
    return n


def place_light(light: Light, modelview: np.ndarray) -> Light:
    """The light as glLight stores it: P_pli = M·P, s_dli = M₃ₓ₃·s (eye coordinates)."""
    m = np.asarray(modelview, dtype=float)
    position = m @ np.asarray(light.position)
    direction = m[:3, :3] @ np.asarray(light.spot_direction)
    return dataclasses.replace(light, position=tuple(position.tolist()),
                               spot_direction=tuple(direction.tolist()), space="eye")


def place_lights(lighting: Lighting, view: np.ndarray) -> Lighting:
    """Lighting with every ``space = "world"`` light placed by the view matrix (glLight after
    gluLookAt) and every ``space = "eye"`` light left as it is (glLight under identity)."""
    eye = np.eye(4)
    lights = tuple(place_light(light, view if light.space == "world" else eye) for light in lighting.lights)
    return dataclasses.replace(lighting, lights=lights)


def vertex_stage(modelview: np.ndarray, projection: np.ndarray, positions: np.ndarray,
                 normals: np.ndarray, *, normalize_: bool = False, rescale: bool = False):
    """The whole per-vertex transform in one parallel pass (the renderer's fast path).

    Returns ``(eye, eye32, normal32, clip)``: eye (N, 4) float64 = M·p, eye32 (N, 3)
    float32 = eye.xyz/eye.w, normal32 (N, 3) float32 as :func:`transform_normals`, and
    clip (N, 4) float64 = P·eye (gl_Position).  Equal to the NumPy functions above up to
    rounding (tested).
    """
    from . import _kernels
    p = np.ascontiguousarray(positions, dtype=np.float64)
    nrm = np.ascontiguousarray(normals, dtype=np.float64)
    N = p.shape[0]
    eye, clip = np.empty((N, 4)), np.empty((N, 4))
    eye32, normal32 = np.empty((N, 3), np.float32), np.empty((N, 3), np.float32)
    m = np.ascontiguousarray(modelview, dtype=np.float64)
    _kernels.vertex_stage(p, nrm, m, np.ascontiguousarray(normal_matrix(m)),
                          np.ascontiguousarray(projection, dtype=np.float64),
                          rescale_factor(m) if rescale else 1.0, bool(normalize_),
                          eye, eye32, normal32, clip)
    return eye, eye32, normal32, clip
