"""Primitive clipping against the near and far planes (GL 2.1 §2.12 "Clipping").

GL clips a triangle against the six planes ``-w <= x, y, z <= w``.  Like llvmpipe, fflight
only clips against near (``z = -w``) and far (``z = w``): x and y are left to a guard band
and the rasterizer scissors to the viewport, which draws the same pixels.  Clipping
against near and far also guarantees w >= |z| >= 0 for every vertex that reaches the
viewport transform.

A clipped triangle becomes a convex polygon of up to five vertices (Sutherland–Hodgman),
fanned from its first vertex into triangles with the original winding.  New vertices lie
on the original triangle's edges and are recorded as ``(1-t)·v[src0] + t·v[src1]``, so any
per-vertex attribute (colours, texture coordinates, eye positions) can be clipped by the
caller with :func:`interpolate_clipped` exactly as GL interpolates it (linearly in clip
space).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from . import _kernels

__all__ = ["ClippedMesh", "clip_triangles", "interpolate_clipped"]


@dataclass(frozen=True)
class ClippedMesh:
    """Triangles after near/far clipping.

    Attributes
    ----------
    clip : (M, 4) float64
        Clip-space positions of the output vertices; the first N are the input vertices
        (unchanged), the new ones follow.
    src : (M, 2) int64
        Input vertices each output vertex is made from (``(i, i)`` for input vertex i).
    t : (M,) float64
        Vertex m = ``(1 - t[m]) · v[src[m, 0]] + t[m] · v[src[m, 1]]`` (t = 0 for input
        vertices); ``src[m, 0]`` is the endpoint inside the clipping plane.
    tris : (T', 3) int64
        Output triangles, indices into the output vertices, in input order and with the
        input winding.  A triangle that needs no clipping keeps its three original
        indices.
    tri_src : (T',) int64
        The input triangle each output triangle comes from (for the flat-shading provoking
        vertex, facing and per-triangle ids); non-decreasing.
    """

    clip: np.ndarray
    src: np.ndarray
    t: np.ndarray
    tris: np.ndarray
    tri_src: np.ndarray

    @property
    def n_input(self) -> int:
        """N, the number of input vertices (the new vertices start there).

        Input vertices have ``src[m, 0] == src[m, 1]``; new ones never do (they lie on an
        edge between two distinct vertices).
        """
        return int(np.count_nonzero(self.src[:, 0] == self.src[:, 1]))


def vertices_and_triangles(name: str, verts, tris):
    """``verts`` as contiguous (M, 4) float64 and ``tris`` as (T, 3) int64, or a ValueError."""
    verts = np.ascontiguousarray(verts, dtype=np.float64)
    tris = np.ascontiguousarray(tris, dtype=np.int64)
    if verts.ndim != 2 or verts.shape[1] != 4:
        raise ValueError(f"{name} must have shape (M, 4), got {verts.shape}")
    if tris.ndim != 2 or tris.shape[1] != 3:
        raise ValueError(f"tris must have shape (T, 3), got {tris.shape}")
    return verts, tris


def clip_triangles(clip, tris) -> ClippedMesh:
    """Clip triangles against the near and far planes in homogeneous clip space.

    Parameters
    ----------
    clip : (N, 4) array
        Clip-space vertex positions (gl_Position).
    tris : (T, 3) int array
        Vertex indices of each triangle.

    Returns
    -------
    ClippedMesh
        A triangle inside both planes passes unchanged; one crossing a plane is replaced by
        the fan of its clipped polygon; one entirely outside near or far, or with all three
        vertices outside the same x or y plane (trivial reject), is dropped.  Vertices
        exactly on a plane count as inside.

    Notes
    -----
    Cost: one parallel pass computing out codes; triangles that need no clipping are
    passed through without per-triangle Python work, crossing triangles are clipped in a
    compiled loop.  A crossing triangle whose clipped region would reach z = w = 0 (only
    possible for input with w <= 0 that no finite eye-space point gives) is dropped.
    """
    clip, tris = vertices_and_triangles("clip", clip, tris)
    n = clip.shape[0]
    n_tris = tris.shape[0]
    cls, counts = _kernels.classify_triangles(clip, tris, 4 * numba.get_num_threads())
    n_inside, n_cross, n_rej, n_bad = counts.sum(axis=0)
    if n_bad:
        bad = int(np.flatnonzero(cls == 3)[0])
        raise ValueError(f"tris[{bad}] = {tris[bad].tolist()}: vertex indices must be in "
                         f"[0, {n})")
    base_src, all_tris = _kernels.identity_sources(n, n_tris if n_inside == n_tris else 0)
    base_t = np.zeros(n, dtype=np.float64)
    if n_inside == n_tris:                               # fast path: nothing to do
        return ClippedMesh(clip, base_src, base_t, tris, all_tris)
    if n_cross == 0:
        keep = np.flatnonzero(cls == 0)
        return ClippedMesh(clip, base_src, base_t, tris[keep], keep)

    cross = np.flatnonzero(cls == 1)
    new_src, new_t, new_pos, out_tris, out_owner, n_out = _kernels.clip_crossing(
        clip, tris, cross)
    # output triangle count of every input triangle, then its first output slot
    count = (cls == 0).astype(np.int64)
    count[cross] = n_out
    start = np.cumsum(count) - count
    out = np.empty((int(count.sum()), 3), dtype=np.int64)
    tri_src = np.empty(out.shape[0], dtype=np.int64)
    inside = np.flatnonzero(cls == 0)
    out[start[inside]] = tris[inside]
    tri_src[start[inside]] = inside
    # j-th output triangle of crossing triangle k goes to start[cross[k]] + j
    first = np.cumsum(n_out) - n_out
    j = np.arange(out_tris.shape[0], dtype=np.int64) - first[out_owner]
    slot = start[cross[out_owner]] + j
    out[slot] = out_tris
    tri_src[slot] = cross[out_owner]
    return ClippedMesh(
        clip=np.concatenate([clip, new_pos]),
        src=np.concatenate([base_src, new_src]),
        t=np.concatenate([base_t, new_t]),
        tris=out,
        tri_src=tri_src,
    )


def interpolate_clipped(cm: ClippedMesh, attr) -> np.ndarray:
    """Per-vertex attributes of the clipped mesh.

    Parameters
    ----------
    cm : ClippedMesh
    attr : (N, K) or (N,) array
        One row per *input* vertex (colours, normals, texture coordinates...).

    Returns
    -------
    (M, K) or (M,) float64
        ``out[m] = (1 - t[m]) · attr[src[m, 0]] + t[m] · attr[src[m, 1]]``; the first N
        rows are ``attr`` itself.  ``interpolate_clipped(cm, clip)`` reproduces
        ``cm.clip`` exactly.
    """
    attr = np.asarray(attr, dtype=np.float64)
    n = cm.n_input
    if attr.shape[0] != n:
        raise ValueError(f"attr has {attr.shape[0]} rows; the mesh had {n} input vertices")
    if cm.src.shape[0] == n:
        return attr.copy()
    src = cm.src[n:]
    t = cm.t[n:]
    if attr.ndim > 1:
        t = t.reshape((-1,) + (1,) * (attr.ndim - 1))
    new = (1.0 - t) * attr[src[:, 0]] + t * attr[src[:, 1]]
    return np.concatenate([attr, new])

