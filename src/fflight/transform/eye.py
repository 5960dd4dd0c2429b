"""Object → eye coordinates: vertices by the modelview M, normals by the normal matrix,
lights by the modelview current when they are specified (OpenGL 2.1 §2.11.3, §2.14.1)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .._math import normalize
from ..state import Light, Lighting

__all__ = ["normal_matrix", "rescale_factor", "normalize", "transform_positions",
           "transform_normals", "place_light", "place_lights"]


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
