"""Per pixel: the fragment's colour from the rasteriser's record (GL's fragment work).

smooth: primary and secondary interpolated perspective-correct from the three vertices,
then summed (the secondary is added after texturing, and the sum clamped); flat: the
colours of the triangle's last vertex (the provoking vertex); phong: position, normal and
vertex colour interpolated, the normal renormalised, and the equation evaluated there.
Back-facing triangles take the back colours when two-sided lighting is on.
"""

from __future__ import annotations

import numpy as np

from .._math import normalize
from ..lighting import shade

__all__ = ["resolve_colors", "vertex_attributes", "CHUNK"]

CHUNK = 1 << 20
"""Pixels resolved at a time (bounds the temporaries for 4096² frames)."""


def vertex_attributes(frame, pick) -> np.ndarray:
    """(M, C) an attribute of every clipped vertex: ``pick(geometry)`` (N_k, C) per object,
    concatenated, then clipped vertices made as (1 − t)·a[src0] + t·a[src1]."""
    a = np.concatenate([np.asarray(pick(g), np.float64) for g in frame.objects])
    n = a.shape[0]
    new = frame.src[n:]
    if new.shape[0] == 0:
        return a
    t = frame.t[n:, None]
    return np.concatenate([a, (1.0 - t) * a[new[:, 0]] + t * a[new[:, 1]]])


def _lit(result) -> np.ndarray:
    """(N, 7): primary RGBA and secondary RGB."""
    return np.concatenate([result.primary[:, :4], result.secondary[:, :3]], axis=1)


def _combine(c: np.ndarray) -> np.ndarray:
    """(K, 7) interpolated primary + secondary → (K, 4) fragment colour, clamped."""
    out = np.empty((c.shape[0], 4), np.float32)
    out[:, :3] = np.clip(c[:, :3] + c[:, 4:7], 0.0, 1.0)
    out[:, 3] = np.clip(c[:, 3], 0.0, 1.0)
    return out


def resolve_colors(frame, mask: np.ndarray) -> np.ndarray:
    """(K, 4) float32 colours of the pixels where ``mask`` (GL window orientation) is set."""
    tri = frame.fragments.tri[mask]
    bary = frame.fragments.bary[mask].astype(np.float64)
    two_side = any(g.lighting.light_model.two_side for g in frame.objects)
    back = ~frame.front[tri] if two_side else np.zeros(tri.shape[0], bool)
    out = np.empty((tri.shape[0], 4), np.float32)
    if frame.shading == "phong":
        _phong(frame, tri, bary, back, out)
        return out
    front_c = _face_attributes(frame, "front")
    back_c = _face_attributes(frame, "back") if two_side else None
    for s in range(0, tri.shape[0], CHUNK):
        sl = slice(s, s + CHUNK)
        t, b, bk = tri[sl], bary[sl], back[sl]
        if frame.shading == "flat":
            v = frame.input_tris[frame.tri_src[t], 2]           # provoking vertex, before clipping
            c = front_c[v]
            if back_c is not None:
                c[bk] = back_c[v[bk]]
        else:
            vs = frame.tris[t]                                   # (k, 3) clipped vertices
            c = np.einsum("kj,kjc->kc", b, front_c[vs])
            if back_c is not None and bk.any():
                c[bk] = np.einsum("kj,kjc->kc", b[bk], back_c[vs[bk]])
        out[sl] = _combine(c)
    return out


def _face_attributes(frame, face: str) -> np.ndarray:
    """(M, 7) lit colours of every clipped vertex for ``face`` (flat shading reads only the
    first N, the unclipped ones)."""
    return vertex_attributes(frame, lambda g: _lit(g.front if face == "front" else g.back))


def _phong(frame, tri, bary, back, out) -> None:
    eye = vertex_attributes(frame, lambda g: g.eye)
    normal = vertex_attributes(frame, lambda g: g.normal)
    has_colors = any(g.colors is not None for g in frame.objects)
    colors = (vertex_attributes(frame, lambda g: g.colors if g.colors is not None
                                else np.ones((g.eye.shape[0], 4))) if has_colors else None)
    obj = frame.tri_object[tri]
    for s in range(0, tri.shape[0], CHUNK):
        sl = slice(s, s + CHUNK)
        vs = frame.tris[tri[sl]]
        b = bary[sl]
        p = np.einsum("kj,kjc->kc", b, eye[vs])
        n = normalize(np.einsum("kj,kjc->kc", b, normal[vs]))
        col = np.einsum("kj,kjc->kc", b, colors[vs]) if colors is not None else None
        o, bk = obj[sl], back[sl]
        res = np.empty((vs.shape[0], 7))
        for k, g in enumerate(frame.objects):
            for face, sel in (("front", (o == k) & ~bk), ("back", (o == k) & bk)):
                if not sel.any():
                    continue
                r = shade(g.lighting, p[sel].astype(np.float32), n[sel].astype(np.float32), face=face,
                          colors=None if col is None or g.colors is None else col[sel])
                res[sel] = _lit(r)
        out[sl] = _combine(res)
