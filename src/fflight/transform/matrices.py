"""GL's and GLU's matrices, as OpenGL 2.1 and GLU 1.3 define them.

All matrices are (4, 4) float64 NumPy arrays in the column-vector convention GL's
documentation uses: a point p transforms as ``M @ p``.  (GL stores them column-major;
``M.T.ravel()`` is what glLoadMatrixd takes.)
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["identity", "translate", "rotate", "scale", "look_at", "perspective", "frustum", "ortho"]


def identity() -> np.ndarray:
    return np.eye(4)


def translate(x: float, y: float, z: float) -> np.ndarray:
    """glTranslate(x, y, z)."""
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def scale(x: float, y: float, z: float) -> np.ndarray:
    """glScale(x, y, z)."""
    return np.diag([float(x), float(y), float(z), 1.0])


def rotate(angle: float, x: float, y: float, z: float) -> np.ndarray:
    """glRotate(angle, x, y, z): ``angle`` degrees counter-clockwise about the axis (x, y, z).

    The axis is normalised, as GL does; a zero axis gives the identity.
    """
    axis = np.array([x, y, z], dtype=float)
    length = np.linalg.norm(axis)
    if length == 0.0:
        return np.eye(4)
    x, y, z = axis / length
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    m = np.eye(4)
    m[:3, :3] = [
        [x * x * (1 - c) + c, x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
        [y * x * (1 - c) + z * s, y * y * (1 - c) + c, y * z * (1 - c) - x * s],
        [x * z * (1 - c) - y * s, y * z * (1 - c) + x * s, z * z * (1 - c) + c],
    ]
    return m


def look_at(eye, center, up) -> np.ndarray:
    """gluLookAt(eye, center, up): the view matrix that puts the eye at the origin looking down −z.

    f = normalize(center − eye), s = normalize(f × up), u = s × f; rows s, u, −f, then a
    translation by −eye (GLU 1.3).  Raises ``ValueError`` when eye = center or up ∥ f.
    """
    eye, center, up = (np.asarray(a, dtype=float) for a in (eye, center, up))
    f = center - eye
    if not np.linalg.norm(f) > 0:
        raise ValueError("look_at: eye and center are the same point")
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    if not np.linalg.norm(s) > 0:
        raise ValueError("look_at: up is parallel to the viewing direction (center - eye)")
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    return m @ translate(*(-eye))


def frustum(left: float, right: float, bottom: float, top: float, near: float, far: float) -> np.ndarray:
    """glFrustum: a perspective projection. GL_INVALID_VALUE cases raise ``ValueError``."""
    if near <= 0 or far <= 0 or left == right or bottom == top or near == far:
        raise ValueError("frustum: needs near > 0, far > 0, near != far, left != right, bottom != top")
    m = np.zeros((4, 4))
    m[0, 0] = 2 * near / (right - left)
    m[1, 1] = 2 * near / (top - bottom)
    m[0, 2] = (right + left) / (right - left)
    m[1, 2] = (top + bottom) / (top - bottom)
    m[2, 2] = -(far + near) / (far - near)
    m[2, 3] = -2 * far * near / (far - near)
    m[3, 2] = -1.0
    return m


def perspective(fovy: float, aspect: float, near: float, far: float) -> np.ndarray:
    """gluPerspective(fovy, aspect, near, far), fovy in degrees (GLU 1.3's matrix)."""
    if not (0 < fovy < 180) or aspect <= 0 or near <= 0 or far <= 0 or near == far:
        raise ValueError("perspective: needs 0 < fovy < 180, aspect > 0, near > 0, far > 0, near != far")
    f = 1.0 / math.tan(math.radians(fovy) / 2)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def ortho(left: float, right: float, bottom: float, top: float, near: float, far: float) -> np.ndarray:
    """glOrtho: a parallel projection."""
    if left == right or bottom == top or near == far:
        raise ValueError("ortho: needs left != right, bottom != top, near != far")
    m = np.eye(4)
    m[0, 0] = 2 / (right - left)
    m[1, 1] = 2 / (top - bottom)
    m[2, 2] = -2 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m
