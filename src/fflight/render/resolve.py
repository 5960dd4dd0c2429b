"""Per pixel: the fragment's colour from the rasteriser's record (GL's fragment work).

smooth: primary and secondary interpolated perspective-correct from the three vertices,
then summed (the secondary is added after texturing, and the sum clamped); flat: the
colours of the triangle's last vertex (the provoking vertex); phong: position, normal and
vertex colour interpolated, the normal renormalised, and the equation evaluated there.
Back-facing triangles take the back colours when two-sided lighting is on.  The kernels
are in :mod:`._kernels`; this module gathers their inputs.
"""

from __future__ import annotations

import numpy as np

from .._math import normalize
from ..lighting import shade
from . import _kernels

__all__ = ["resolve_image", "vertex_attributes", "fragment_attributes"]


def vertex_attributes(frame, pick, dtype=np.float32) -> np.ndarray:
    """(M, C) an attribute of every clipped vertex: ``pick(geometry)`` (N_k, C) per object,
    concatenated, then the vertices clipping made as (1 − t)·a[src0] + t·a[src1]."""
    parts = [np.asarray(pick(g), dtype) for g in frame.objects]
    a = parts[0] if len(parts) == 1 else np.concatenate(parts)
    n = a.shape[0]
    new = frame.src[n:]
    if new.shape[0] == 0:
        return a
    t = frame.t[n:, None]
    return np.concatenate([a, ((1.0 - t) * a[new[:, 0]] + t * a[new[:, 1]]).astype(dtype)])


def _lit(result) -> np.ndarray:
    """(N, 7): primary RGBA and secondary RGB."""
    return np.concatenate([result.primary[:, :4], result.secondary[:, :3]], axis=1)


def _back_face(frame) -> np.ndarray:
    """(T,) bool: the clipped triangles lit with the back material (two-sided lighting)."""
    two_side = any(g.lighting.light_model.two_side for g in frame.objects)
    return ~frame.front if two_side else np.zeros(frame.front.shape[0], bool)


def fragment_attributes(frame, attr: np.ndarray):
    """Interpolate a per-clipped-vertex attribute (M, C) at every covered pixel.

    Returns ``(mask, values)``: mask (H, W) bool in GL orientation, values (K, C) in the
    row-major order of the covered pixels.
    """
    tri = frame.fragments.tri
    mask = tri >= 0
    out = np.empty((int(mask.sum()), attr.shape[1]), attr.dtype)
    _kernels.interpolate(tri[mask], frame.fragments.bary[mask], frame.tris, attr, out)
    return mask, out


def resolve_image(frame, background) -> np.ndarray:
    """(H, W, 4) float32, top row first: the fragments' colours over the background."""
    bg = np.asarray(background, np.float32)
    tri = frame.fragments.tri
    out = np.empty((frame.height, frame.width, 4), np.float32)
    if not frame.objects:
        out[...] = bg
        return out
    back_face = _back_face(frame)
    two_side = bool(back_face.any())
    if frame.shading == "phong":
        _kernels.scatter(tri, _phong(frame, back_face), bg, out)
        return out
    colours = []
    for face in ("front", "back"):
        if face == "back" and not two_side:
            colours += [np.zeros((0, 4), np.float32)] * 2
            continue
        for part in ("primary", "secondary"):
            pick = lambda g: getattr(g.front if face == "front" else g.back, part)  # noqa: E731
            if frame.shading == "flat":           # the provoking vertices are never made by clipping
                arrays = [np.asarray(pick(g), np.float32) for g in frame.objects]
                colours.append(arrays[0] if len(arrays) == 1 else np.concatenate(arrays))
            else:
                colours.append(vertex_attributes(frame, pick))
    if frame.shading == "flat":
        provoking = frame.input_tris[frame.tri_src, 2]          # the last vertex, before clipping
        _kernels.resolve_flat(tri, provoking, *colours, back_face, bg, out)
    else:
        _kernels.resolve_smooth(tri, frame.fragments.bary, frame.tris, *colours, back_face, bg, out)
    return out


def _phong(frame, back_face) -> np.ndarray:
    """(K, 7) the equation evaluated at every covered pixel, per object and face."""
    has_colors = any(g.colors is not None for g in frame.objects)
    attr = vertex_attributes(frame, lambda g: np.concatenate(
        [g.eye[:, :3] / g.eye[:, 3:4], g.normal]
        + ([g.colors if g.colors is not None else np.ones((g.eye.shape[0], 4))] if has_colors else []), axis=1))
    mask, frag = fragment_attributes(frame, attr)
    tri_k = frame.fragments.tri[mask]
    obj, back = frame.tri_object[tri_k], back_face[tri_k]
    position = np.ascontiguousarray(frag[:, :3])
    normal = normalize(frag[:, 3:6]).astype(np.float32)
    colors = frag[:, 6:10] if has_colors else None
    values = np.empty((frag.shape[0], 7), np.float32)
    for k, g in enumerate(frame.objects):
        for face, sel in (("front", (obj == k) & ~back), ("back", (obj == k) & back)):
            if not sel.any():
                continue
            r = shade(g.lighting, position[sel], normal[sel], face=face, specular=g.specular,
                      colors=None if colors is None or g.colors is None else colors[sel])
            values[sel] = _lit(r)
    return values
