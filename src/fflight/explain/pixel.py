"""One pixel of a render, explained: what it shows and how the equation made its colour.

Pixels are counted as image viewers count them: x to the right and y *down* from the
top-left corner.  GL's window coordinates (y up from the bottom-left) are given too.

* smooth: the equation at the triangle's three vertices, then the perspective-correct
  weights that mix their (clamped) colours;
* flat: the equation at the provoking vertex (the triangle's last);
* phong: the equation at the fragment (interpolated position, renormalised normal).

A vertex that near/far clipping made is a mix of two of the object's vertices; its colour
is their colours mixed with the clipping parameter t, as GL clips colours.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..output import quantize
from .vertex import VertexExplanation, explain_vertex
from .sections import Report

__all__ = ["PixelExplanation", "explain_pixel"]


def _v(a) -> list[float]:
    return [float(x) for x in np.ravel(a)]


@dataclass(frozen=True, eq=False)
class PixelExplanation(Report):
    """One pixel, explained.  ``to_dict()`` gives the content under stable keys; ``str()``
    is plain text; rich (a terminal, Jupyter) shows tables.  ``background`` is True where
    no triangle covers the pixel's centre."""

    data: dict
    vertices: tuple[VertexExplanation, ...] = ()

    @property
    def background(self) -> bool:
        return bool(self.data["background"])

    @property
    def color(self) -> np.ndarray:
        """(4,) the colour the equation gives this pixel (clamped)."""
        return np.array(self.data["color"])

    @property
    def rendered(self) -> np.ndarray:
        """(4,) the pixel's value in the render."""
        return np.array(self.data["rendered"])

    def to_dict(self) -> dict:
        import copy
        return copy.deepcopy(self.data)

    def sections(self):
        from .report import pixel_sections
        return pixel_sections(self.data)

    def __repr__(self) -> str:
        d = self.data
        where = f"pixel ({d['pixel']['x']}, {d['pixel']['y']})"
        if d["background"]:
            return f"PixelExplanation({where}: background)"
        return (f"PixelExplanation({where}: object {d['object']} triangle {d['triangle']}, {d['shading']}, "
                f"color=({', '.join(f'{x:.6f}' for x in d['color'])}))")


def _clipped_vertex(frame, m: int, off: int) -> dict:
    """Where clipped vertex m comes from: the object's vertex, or a mix of two."""
    n_in = int(frame.vertex_offset[-1])
    if m < n_in:
        return {"vertex": m - off, "clipped": None}
    a, b = (int(i) for i in frame.src[m])
    return {"vertex": None, "clipped": {"from": [a - off, b - off], "t": float(frame.t[m])}}


def _attr_at(g, info: dict, pick) -> np.ndarray:
    if info["clipped"] is None:
        return np.asarray(pick(g, info["vertex"]), np.float64)
    (a, b), t = info["clipped"]["from"], info["clipped"]["t"]
    return (1.0 - t) * np.asarray(pick(g, a), np.float64) + t * np.asarray(pick(g, b), np.float64)


def explain_pixel(scene, x: int, y: int, *, width: Optional[int] = None, height: Optional[int] = None,
                  shading: Optional[str] = None, specular: str = "blinn", meshes=None,
                  image=None) -> PixelExplanation:
    """Explain pixel (x, y) of ``scene``'s render, x right and y down from the top-left.

    ``width``, ``height``, ``shading``, ``specular`` and ``meshes`` are those of
    :func:`fflight.render`; pass ``image`` (a render with the same settings) to reuse it.
    Raises ``ValueError`` for a pixel outside the picture.
    """
    from ..render import render
    if image is None:
        image = render(scene, width=width, height=height, shading=shading, specular=specular, meshes=meshes)
    frame = image.info["frame"]
    W, H = frame.width, frame.height
    for name, value, size in (("x", x, W), ("y", y, H)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value < size:
            raise ValueError(f"explain: pixel {name} = {value!r} is outside the {W}×{H} picture; "
                             f"x must be in [0, {W - 1}] and y in [0, {H - 1}] (y counts down from the top)")
    x, y = int(x), int(y)
    gy = H - 1 - y
    rendered = image.rgba[y, x].astype(np.float64)
    specular = frame.objects[0].specular if frame.objects else specular
    data = {"pixel": {"x": x, "y": y}, "window": {"x": x, "y": gy, "centre": [x + 0.5, gy + 0.5]},
            "width": W, "height": H, "shading": frame.shading, "specular_model": specular,
            "gl": specular == "blinn", "rendered": _v(rendered), "rendered_8bit": [int(c) for c in quantize(rendered)]}
    t = int(frame.fragments.tri[gy, x])
    if t < 0:
        data.update(background=True, color=_v(rendered), message=(
            f"pixel ({x}, {y}) shows the background: no triangle covers its centre "
            f"(window {x + 0.5}, {gy + 0.5}); its colour is the clear colour"))
        return PixelExplanation(data)
    k = int(frame.tri_object[t])
    g = frame.objects[k]
    off = int(frame.vertex_offset[k])
    two_side = g.lighting.light_model.two_side
    front = bool(frame.front[t])
    face = "back" if two_side and not front else "front"
    bary = frame.fragments.bary[gy, x].astype(np.float64)
    infos = [_clipped_vertex(frame, int(m), off) for m in frame.tris[t]]
    V3 = [_attr_at(g, i, lambda g, v: g.eye[v, :3] / g.eye[v, 3]) for i in infos]
    nrm = [_attr_at(g, i, lambda g, v: g.normal[v]) for i in infos]
    position = sum(b * p for b, p in zip(bary, V3))
    normal = sum(b * q for b, q in zip(bary, nrm))
    data.update(background=False, object=k, mesh=scene.objects[k].mesh, triangle=int(frame.tri_index[t]),
                clipped_triangle=t, front_facing=front, face=face, two_side=bool(two_side),
                z_w=float(frame.fragments.depth[gy, x]), weights=_v(bary),
                position=_v(position), normal=_v(normal))

    def explain_at(v):
        color = None if g.colors is None else g.colors[v]
        return explain_vertex(g.lighting, g.eye[v], g.normal[v], face=face, color=color, specular=g.specular)

    used: list[VertexExplanation] = []
    if frame.shading == "smooth":
        verts = []
        for info in infos:
            if info["clipped"] is None:
                ex = explain_at(info["vertex"])
                used.append(ex)
                verts.append({**info, "explanation": ex.to_dict(), "primary": ex.data["primary"],
                              "secondary": ex.data["secondary"]})
            else:
                (a, b), tc = info["clipped"]["from"], info["clipped"]["t"]
                ea, eb = explain_at(a), explain_at(b)
                used += [ea, eb]
                pri, sec = (_v((1 - tc) * np.array(ea.data[key]) + tc * np.array(eb.data[key]))
                            for key in ("primary", "secondary"))
                verts.append({**info, "explanation": None, "sources": [ea.to_dict(), eb.to_dict()],
                              "primary": pri, "secondary": sec})
        P = sum(b * np.array(v["primary"]) for b, v in zip(bary, verts))
        S = sum(b * np.array(v["secondary"]) for b, v in zip(bary, verts))
        color = np.clip(np.append(P[:3] + S[:3], P[3]), 0.0, 1.0)
        data.update(vertices=verts, mix={"primary": _v(P), "secondary": _v(S)}, color=_v(color))
    elif frame.shading == "flat":
        v = int(frame.input_tris[frame.tri_src[t], 2]) - off
        ex = explain_at(v)
        used.append(ex)
        data.update(provoking_vertex={"vertex": v, "explanation": ex.to_dict()}, color=ex.data["color"])
    else:
        color_in = None
        if g.colors is not None:
            color_in = sum(b * c for b, c in zip(bary, (_attr_at(g, i, lambda g, v: g.colors[v]) for i in infos)))
        length = float(np.sqrt(normal @ normal))
        n_hat = normal / length if length > 0 else normal
        ex = explain_vertex(g.lighting, position, n_hat, face=face, color=color_in, specular=g.specular)
        used.append(ex)
        data.update(fragment={"normal_length": length, "explanation": ex.to_dict()}, color=ex.data["color"])
    data["difference"] = float(np.max(np.abs(np.array(data["color"]) - rendered)))
    return PixelExplanation(data, tuple(used))
