"""numba kernels of the per-pixel stage (fragment colours), plain Python bodies.

Each writes the final top-row-first picture: GL window row y goes to image row H-1-y.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def resolve_smooth(tri, bary, tris, fp, fs, bp, bs, back_face, background, out):
    """Gouraud: out = clamp(Σ_k bary_k·primary_k + Σ_k bary_k·secondary_k) per covered pixel.

    tri (H, W) int32, bary (H, W, 3) float32, tris (T, 3) int64 clipped triangles;
    fp, fs / bp, bs (M, 4) float32 front / back primary and secondary colours per clipped
    vertex (the back ones may have 0 rows); back_face (T,) bool; background (4,) float32;
    out (H, W, 4).
    """
    H, W = tri.shape
    use_back = bp.shape[0] > 0
    for y in prange(H):
        row = H - 1 - y
        for x in range(W):
            t = tri[y, x]
            if t < 0:
                for c in range(4):
                    out[row, x, c] = background[c]
                continue
            back = use_back and back_face[t]
            p = bp if back else fp
            s = bs if back else fs
            i0, i1, i2 = tris[t, 0], tris[t, 1], tris[t, 2]
            b0, b1, b2 = bary[y, x, 0], bary[y, x, 1], bary[y, x, 2]
            for c in range(3):
                v = (b0 * p[i0, c] + b1 * p[i1, c] + b2 * p[i2, c]
                     + b0 * s[i0, c] + b1 * s[i1, c] + b2 * s[i2, c])
                out[row, x, c] = min(max(v, 0.0), 1.0)
            a = b0 * p[i0, 3] + b1 * p[i1, 3] + b2 * p[i2, 3]
            out[row, x, 3] = min(max(a, 0.0), 1.0)


@njit(cache=True, parallel=True)
def resolve_flat(tri, provoking, fp, fs, bp, bs, back_face, background, out):
    """Flat: every pixel of triangle t takes vertex provoking[t]'s colours (front or back)."""
    H, W = tri.shape
    use_back = bp.shape[0] > 0
    for y in prange(H):
        row = H - 1 - y
        for x in range(W):
            t = tri[y, x]
            if t < 0:
                for c in range(4):
                    out[row, x, c] = background[c]
                continue
            back = use_back and back_face[t]
            p = bp if back else fp
            s = bs if back else fs
            v = provoking[t]
            for c in range(3):
                out[row, x, c] = min(max(p[v, c] + s[v, c], 0.0), 1.0)
            out[row, x, 3] = min(max(p[v, 3], 0.0), 1.0)


@njit(cache=True, parallel=True)
def interpolate(tri_k, bary_k, tris, attr, out):
    """out[k] = Σ_j bary_k[k, j] · attr[tris[tri_k[k], j]] for K fragments (perspective-correct
    weights already).  tri_k (K,) int32, bary_k (K, 3) float32, attr (M, C), out (K, C)."""
    K = tri_k.shape[0]
    C = attr.shape[1]
    for k in prange(K):
        t = tri_k[k]
        i0, i1, i2 = tris[t, 0], tris[t, 1], tris[t, 2]
        b0, b1, b2 = bary_k[k, 0], bary_k[k, 1], bary_k[k, 2]
        for c in range(C):
            out[k, c] = b0 * attr[i0, c] + b1 * attr[i1, c] + b2 * attr[i2, c]


@njit(cache=True, parallel=True)
def scatter(tri, values, background, out):
    """Write K fragment colours (K, 7: primary RGBA, secondary RGB), in row-major order of the
    covered pixels of ``tri``, and the background elsewhere, into the top-down ``out``."""
    H, W = tri.shape
    # prefix count of covered pixels per row, so rows can be filled in parallel
    start = np.zeros(H + 1, np.int64)
    for y in range(H):
        n = 0
        for x in range(W):
            if tri[y, x] >= 0:
                n += 1
        start[y + 1] = start[y] + n
    for y in prange(H):
        row = H - 1 - y
        k = start[y]
        for x in range(W):
            if tri[y, x] < 0:
                for c in range(4):
                    out[row, x, c] = background[c]
                continue
            for c in range(3):
                out[row, x, c] = min(max(values[k, c] + values[k, 4 + c], 0.0), 1.0)
            out[row, x, 3] = min(max(values[k, 3], 0.0), 1.0)
            k += 1


