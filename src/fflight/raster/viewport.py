"""Viewport transform and facing (GL 2.1 §2.11.1 "Controlling the Viewport", §2.14.1).

Window coordinates follow GL: origin at the bottom-left corner of the viewport, y up,
pixel (i, j) covers [i, i+1] × [j, j+1] so its centre is (i + ½, j + ½).
"""

from __future__ import annotations

import numpy as np

from . import _kernels

__all__ = ["to_window", "signed_area", "front_facing"]


def to_window(clip, width: int, height: int, depth_range=(0.0, 1.0)) -> np.ndarray:
    """Clip coordinates (gl_Position) to window coordinates.

    Parameters
    ----------
    clip : (M, 4) array
        Clip-space positions (x_c, y_c, z_c, w_c).
    width, height : int
        Viewport size in pixels (the viewport is at (0, 0)).
    depth_range : (n, f)
        glDepthRange, each clamped to [0, 1] as GL does.

    Returns
    -------
    (M, 4) float64
        ``(x_w, y_w, z_w, 1/w_c)`` with the normalised device coordinates
        ``(x_d, y_d, z_d) = (x_c, y_c, z_c) / w_c`` and

        * x_w = (x_d + 1) · width / 2
        * y_w = (y_d + 1) · height / 2
        * z_w = (f - n)/2 · z_d + (n + f)/2

        A vertex with w_c = 0 gives non-finite values (the rasterizer skips its
        triangles).
    """
    clip = np.ascontiguousarray(clip, dtype=np.float64)
    if clip.ndim != 2 or clip.shape[1] != 4:
        raise ValueError(f"clip must have shape (M, 4), got {clip.shape}")
    n, f = (min(max(float(v), 0.0), 1.0) for v in depth_range)
    return _kernels.viewport(clip, width / 2.0, height / 2.0, (f - n) / 2.0, (n + f) / 2.0)


def signed_area(win, tris) -> np.ndarray:
    """Signed window-space area of each triangle (GL 2.1 eq. 2.6).

    ``a = ½ Σ_i (x_i · y_{i⊕1} − x_{i⊕1} · y_i)``, evaluated in the equivalent, better
    conditioned form ``½ ((x_1 − x_0)(y_2 − y_0) − (x_2 − x_0)(y_1 − y_0))``.

    Parameters
    ----------
    win : (M, >=2) array
        Window coordinates (only x_w, y_w are used).
    tris : (T, 3) int array
        Vertex indices.

    Returns
    -------
    (T,) float64
        Positive for counter-clockwise triangles in window coordinates (y up).
    """
    win = np.asarray(win, dtype=np.float64)
    tris = np.asarray(tris)
    x = win[:, 0][tris]
    y = win[:, 1][tris]
    return 0.5 * ((x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0])
                  - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0]))


def front_facing(area, front_face: str = "ccw") -> np.ndarray:
    """Which triangles are front-facing (glFrontFace).

    Parameters
    ----------
    area : (T,) array
        Signed areas from :func:`signed_area`.
    front_face : "ccw" | "cw"
        GL_CCW: front when a > 0; GL_CW: front when a < 0.

    Returns
    -------
    (T,) bool
        Zero-area (and NaN) triangles count as not front-facing (GL: "otherwise back";
        they produce no fragments anyway).
    """
    area = np.asarray(area)
    if front_face == "ccw":
        return area > 0
    if front_face == "cw":
        return area < 0
    raise ValueError(f"front_face = {front_face!r}: expected 'ccw' or 'cw'")
