"""Vertex normals where a mesh file has none."""

from __future__ import annotations

import numpy as np

__all__ = ["smooth_normals"]


def smooth_normals(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals, (N, 3) float64 unit vectors.

    n_v = normalize(sum over faces f using v of (p1 - p0) x (p2 - p0)), the unnormalised cross
    product being twice the face's area times its unit normal.  A vertex whose sum is zero
    (cancelling or degenerate faces) gets the unit normal of its first non-degenerate face;
    with none, or in no face at all, it gets (0, 0, 1).  Never NaN.
    """
    pos = np.asarray(positions, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    cross = np.cross(pos[f[:, 1]] - pos[f[:, 0]], pos[f[:, 2]] - pos[f[:, 0]])   # (T, 3)
    acc = np.zeros((len(pos), 3))
    flat = f.ravel()
    for c in range(3):
        acc[:, c] = np.bincount(flat, weights=np.repeat(cross[:, c], 3), minlength=len(pos))
    length = np.linalg.norm(acc, axis=1)
    out = np.zeros_like(acc)
    good = length > 0
    out[good] = acc[good] / length[good, None]
    bad = np.flatnonzero(~good)
    if len(bad):
        out[bad] = (0.0, 0.0, 1.0)
        clen = np.linalg.norm(cross, axis=1)
        corner = np.flatnonzero(np.repeat(clen > 0, 3))           # corners of real faces
        vert = flat[corner]
        mask = np.isin(vert, bad)
        vert, corner = vert[mask], corner[mask]
        first_v, first_at = np.unique(vert, return_index=True)    # first face of each vertex
        tri = corner[first_at] // 3
        out[first_v] = cross[tri] / clen[tri, None]
    return out
