r"""Per-term images: every term of the lighting equation, per pixel.

    c = e_cm + a_cm*a_cs
        + Σ_i att_i · spot_i · [ a_cm*a_cli + (n ⊙ VP_pli) · d_cm*d_cli + f_i · (n ⊙ ĥ_i)^s_rm · s_cm*s_cli ]

The terms are the float64 reference's (:func:`fflight.lighting.shade_reference` with
``terms=True``), taken to the pixels the way the picture takes its colours:

* **smooth**: evaluated at the object's vertices (front or back by the triangle's facing,
  as two-sided lighting picks the colour), carried through clipping like any vertex
  attribute, and mixed with the fragment's perspective-correct weights;
* **flat**: the provoking (last) vertex's terms;
* **phong**: evaluated at the fragment (interpolated position, renormalised normal).

So the colour terms add up, pixel by pixel, to the *unclamped* picture: the picture is the
same sum with GL's clamps (per vertex, then per fragment, for smooth; once for flat and
phong).  The scalar factors (att_i, spot_i, n⊙VP_pli, f_i·(n⊙ĥ_i)^s_rm) are carried the same
way, so in smooth shading they are the Gouraud mix of the vertices' factors.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._math import normalize
from ..lighting import shade
from . import _kernels
from .resolve import resolve_image, vertex_attributes

__all__ = ["TermImages", "term_images", "COLOR_TERMS", "FACTORS"]

COLOR_TERMS = ("ambient", "diffuse", "specular")
FACTORS = ("att", "spot", "n_dot_VP", "n_dot_h", "f", "spec")
_PER_LIGHT = 3 * len(COLOR_TERMS) + len(FACTORS)          # columns per light


def _columns(t) -> np.ndarray:
    """(N, 6 + 15·L) float64: e_cm, a_cm*a_cs, then per light its colour terms and factors."""
    parts = [t.e_cm, t.a_cm_a_cs]
    for l in range(len(t.light_index)):
        parts += [getattr(t, name)[l] for name in COLOR_TERMS]
        parts += [getattr(t, name)[l][:, None] for name in FACTORS]
    return np.concatenate([np.asarray(p, np.float64) for p in parts], axis=1)


def _vertex_terms(g, face: str) -> np.ndarray:
    r = shade(g.lighting, g.eye, g.normal, face=face, colors=g.colors, terms=True,
              backend="reference", specular=g.specular)
    return _columns(r.terms)


def _back_face(frame) -> np.ndarray:
    """(T,) bool: clipped triangles lit with the back material (two-sided lighting)."""
    two_side = any(g.lighting.light_model.two_side for g in frame.objects)
    return ~frame.front if two_side else np.zeros(frame.front.shape[0], bool)


def _interpolate(frame, tri_k, bary_k, attr) -> np.ndarray:
    out = np.empty((tri_k.shape[0], attr.shape[1]), np.float64)
    if tri_k.shape[0]:
        _kernels.interpolate(tri_k, bary_k, frame.tris, np.ascontiguousarray(attr), out)
    return out


def _fragment_terms(frame, tri_k, bary_k, back) -> np.ndarray:
    """(K, C) the terms of K fragments (GL row-major order of the covered pixels)."""
    faces = [("front", ~back), ("back", back)]
    if frame.shading == "phong":
        has_colors = any(g.colors is not None for g in frame.objects)

        def pick(g):
            parts = [g.eye[:, :3] / g.eye[:, 3:4], g.normal]
            if has_colors:
                parts.append(g.colors if g.colors is not None else np.ones((g.eye.shape[0], 4)))
            return np.concatenate(parts, axis=1)

        frag = _interpolate(frame, tri_k, bary_k, vertex_attributes(frame, pick, np.float64))
        obj = frame.tri_object[tri_k]
        out = None
        for k, g in enumerate(frame.objects):
            for face, sel in faces:
                sel = sel & (obj == k)
                if not sel.any():
                    continue
                colors = frag[sel, 6:10] if has_colors and g.colors is not None else None
                r = shade(g.lighting, frag[sel, :3], normalize(frag[sel, 3:6]), face=face, colors=colors,
                          terms=True, backend="reference", specular=g.specular)
                cols = _columns(r.terms)
                if out is None:
                    out = np.zeros((tri_k.shape[0], cols.shape[1]))
                out[sel] = cols
        return out
    per_face = {face: [_vertex_terms(g, face) for g in frame.objects] for face, sel in faces if sel.any()}
    C = next(iter(per_face.values()))[0].shape[1]
    out = np.zeros((tri_k.shape[0], C))
    for face, sel in faces:
        if not sel.any():
            continue
        if frame.shading == "flat":
            provoking = frame.input_tris[frame.tri_src, 2]      # the last vertex, before clipping
            out[sel] = np.concatenate(per_face[face])[provoking[tri_k[sel]]]
        else:
            it = iter(per_face[face])
            attr = vertex_attributes(frame, lambda g, it=it: next(it), np.float64)
            out[sel] = _interpolate(frame, tri_k[sel], bary_k[sel], attr)
    return out


def _describe(light) -> str:
    """'directional', 'positional, attenuated', 'spot, c_rl = 24°, s_rl = 6', … (eye space)."""
    parts = ["directional" if light.position[3] == 0 else "positional"]
    k = (light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation)
    if light.position[3] != 0 and k != (1.0, 0.0, 0.0):
        parts.append("k_{0}, k_{1}, k_{2} = " + ", ".join(f"{x:g}" for x in k))
    if light.spot_cutoff != 180.0:
        parts.append(f"spot: c_{{rl}} = {light.spot_cutoff:g}°, s_{{rl}} = {light.spot_exponent:g}")
    return ", ".join(parts)


@dataclass(frozen=True, eq=False)
class TermImages:
    """The equation's terms as pictures, top row first, for the L enabled lights.

    ========================  ============  =============================================
    ``e_cm``, ``a_cm_a_cs``   (H, W, 3)     emission, scene ambient a_cm*a_cs
    ``ambient``               (L, H, W, 3)  att_i·spot_i·a_cm*a_cli
    ``diffuse``               (L, H, W, 3)  att_i·spot_i·(n⊙VP_pli)·d_cm*d_cli
    ``specular``              (L, H, W, 3)  att_i·spot_i·f_i·(n⊙ĥ_i)^s_rm·s_cm*s_cli
    ``att``, ``spot``         (L, H, W)     att_i, spot_i
    ``n_dot_VP``, ``n_dot_h`` (L, H, W)     n⊙VP_pli, n⊙ĥ_i (R_i⊙VP_e under phong specular)
    ``f``, ``spec``           (L, H, W)     f_i, f_i·(n⊙ĥ_i)^s_rm
    ``mask``                  (H, W) bool   pixels a fragment covers (terms are 0 elsewhere)
    ``picture``               (H, W, 4)     the rendered picture
    ========================  ============  =============================================

    All float64, unclamped.  ``light_index[l]`` is light l's index in the scene.
    """

    shading: str
    specular_model: str
    light_index: tuple[int, ...]
    light_kinds: tuple[str, ...]
    mask: np.ndarray
    e_cm: np.ndarray
    a_cm_a_cs: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    att: np.ndarray
    spot: np.ndarray
    n_dot_VP: np.ndarray
    n_dot_h: np.ndarray
    f: np.ndarray
    spec: np.ndarray
    picture: np.ndarray
    name: str = "scene"
    info: dict = field(default_factory=dict)

    @property
    def unclamped(self) -> np.ndarray:
        """(H, W, 3) the sum of every colour term: the picture before GL's clamps."""
        return self.e_cm + self.a_cm_a_cs + (self.ambient + self.diffuse + self.specular).sum(axis=0)

    @property
    def primary(self) -> np.ndarray:
        """(H, W, 3) e_cm + a_cm*a_cs + Σ (ambient + diffuse): the primary colour under
        separate_specular_color, unclamped."""
        return self.e_cm + self.a_cm_a_cs + (self.ambient + self.diffuse).sum(axis=0)

    @property
    def secondary(self) -> np.ndarray:
        """(H, W, 3) Σ specular: the secondary colour under separate_specular_color, unclamped."""
        return self.specular.sum(axis=0)

    def entries(self) -> list[dict]:
        """Every picture, in sheet order: dicts with ``name`` (file stem), ``label`` (markup
        of the equation's symbols), ``kind`` ('color' or 'gray'), ``light`` and ``array``."""
        return _entries(self)

    def sheet(self, *, tile_width: int | None = None):
        """The labelled grid of every term and the final picture, as a PIL image."""
        return _sheet(self, tile_width=tile_width)

    def save(self, directory, *, sheet: bool = True) -> list[Path]:
        """Write one PNG per term (RGBA: transparent where no fragment), ``sheet.png`` and
        ``terms.json`` (each file's label and the scale of grey images) into ``directory``."""
        from ..output.files import atomic_write_bytes
        from ..output.png import png_bytes
        from ..output.sheet import plain_label, sheet_png
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        paths, index = [], []
        for e in self.entries():
            rgba, scale = _entry_pixels(self, e)
            p = d / f"{e['name']}.png"
            atomic_write_bytes(p, png_bytes(rgba, alpha=True))
            paths.append(p)
            index.append({"file": p.name, "label": plain_label(e["label"]), "kind": e["kind"],
                          "light": e["light"], "shown_scaled_by": scale})
        if sheet:
            p = d / "sheet.png"
            atomic_write_bytes(p, sheet_png(self.sheet()))
            paths.append(p)
        p = d / "terms.json"
        atomic_write_bytes(p, (json.dumps({"shading": self.shading, "specular": self.specular_model,
                                           "lights": list(self.light_index), "files": index},
                                          indent=1, ensure_ascii=False) + "\n").encode("utf-8"))
        paths.append(p)
        return paths

    def _repr_png_(self) -> bytes:
        from ..output.sheet import sheet_png
        return sheet_png(self.sheet())

    def __repr__(self) -> str:
        h, w = self.mask.shape
        from ..output.sheet import plain_label
        lights = "; ".join(f"{i}: {plain_label(k)}" for i, k in zip(self.light_index, self.light_kinds))
        model = "Blinn (GL)" if self.specular_model == "blinn" else "Phong (not GL)"
        return (f"TermImages({w}×{h}, {self.shading}, specular {model}, {int(self.mask.sum())} pixels covered, "
                f"lights [{lights}])")


def _entries(t: TermImages) -> list[dict]:
    phong = t.specular_model == "phong"
    out = [dict(name="picture", label="c, the picture", note="clamped to [0, 1], as rendered", kind="color",
                light=None, array=t.picture[..., :3], masked=False),
           dict(name="e_cm", label="e_{cm}", note="emission", kind="color", light=None, array=t.e_cm),
           dict(name="a_cm_a_cs", label="a_{cm}∗a_{cs}", note="scene ambient", kind="color", light=None,
                array=t.a_cm_a_cs),
           dict(name="sum", label="e_{cm} + a_{cm}∗a_{cs} + Σ_{i} (…)", note="the colour terms added",
                kind="color", light=None, array=t.unclamped)]
    for l, i in enumerate(t.light_index):
        w = f"att_{{{i}}}·spot_{{{i}}}·"
        lobe = f"(R_{{{i}}}⊙VP_{{e}})^{{s_{{rm}}}}" if phong else f"(n⊙ĥ_{{{i}}})^{{s_{{rm}}}}"
        kind = t.light_kinds[l]
        att_note = "directional: 1" if kind.startswith("directional") else "1/(k_{0} + k_{1}·d + k_{2}·d^{2})"
        spot_note = "x^{s_{rl}} in the cone, 0 outside" if "spot" in kind else "c_{rl} = 180: no spot, 1"
        out += [dict(name=f"light{i}_ambient", label=w + f"a_{{cm}}∗a_{{cl{i}}}", note="ambient", kind="color",
                     light=i, array=t.ambient[l]),
                dict(name=f"light{i}_diffuse", label=w + f"(n⊙VP_{{pl{i}}})·d_{{cm}}∗d_{{cl{i}}}", note="diffuse",
                     kind="color", light=i, array=t.diffuse[l]),
                dict(name=f"light{i}_specular", label=w + f"f_{{{i}}}·{lobe}·s_{{cm}}∗s_{{cl{i}}}",
                     note="specular, Phong: not GL" if phong else "specular (Blinn)", kind="color", light=i,
                     array=t.specular[l], not_gl=phong),
                dict(name=f"light{i}_att", label=f"att_{{{i}}}", note=att_note, kind="gray", light=i,
                     array=t.att[l]),
                dict(name=f"light{i}_spot", label=f"spot_{{{i}}}", note=spot_note, kind="gray", light=i,
                     array=t.spot[l]),
                dict(name=f"light{i}_n_dot_VP", label=f"n⊙VP_{{pl{i}}}", note="max(n·VP_{pl}, 0)", kind="gray",
                     light=i, array=t.n_dot_VP[l]),
                dict(name=f"light{i}_spec", label=f"f_{{{i}}}·{lobe}", note="Phong: not GL" if phong else
                     "f = 1 where n⊙VP > 0", kind="gray", light=i, array=t.spec[l], not_gl=phong)]
    return out


def _entry_pixels(t: TermImages, e: dict):
    """(H, W, 4) float RGBA of an entry (alpha 0 where no fragment) and the factor grey
    values were multiplied by to fit [0, 1] (1.0 unless the maximum is above 1)."""
    a = np.asarray(e["array"], np.float64)
    scale = 1.0
    if e["kind"] == "gray":
        top = float(a[t.mask].max()) if t.mask.any() else 0.0
        if top > 1.0 + 1e-6:
            scale = 1.0 / top
        a = np.repeat((a * scale)[..., None], 3, axis=2)
    alpha = np.ones(a.shape[:2]) if not e.get("masked", True) else t.mask.astype(np.float64)
    return np.concatenate([np.clip(a, 0.0, 1.0), alpha[..., None]], axis=2), scale


def _sheet(t: TermImages, *, tile_width=None):
    from ..output.sheet import Tile, grid
    tiles = []
    for e in t.entries():
        rgba, scale = _entry_pixels(t, e)
        note = e["note"] + (f"; shown ÷ {1 / scale:.3g}" if scale != 1.0 else "")
        tiles.append((e["light"], Tile(rgb=rgba[..., :3], mask=rgba[..., 3] > 0, label=e["label"], note=note,
                                       not_gl=e.get("not_gl", False))))
    rows = [("", [tile for light, tile in tiles if light is None])]
    for l, i in enumerate(t.light_index):
        rows.append((f"light {i}: {t.light_kinds[l]}", [tile for light, tile in tiles if light == i]))
    model = ("specular: Phong's (R⊙VP_{e})^{s_{rm}}, not GL" if t.specular_model == "phong"
             else "specular: Blinn's (n⊙ĥ)^{s_{rm}}, as GL")
    h, w = t.mask.shape
    return grid(rows, title=f"{t.name}: the lighting equation term by term",
                subtitle=f"{w}×{h}, {t.shading} shading, {model}.  c = e_{{cm}} + a_{{cm}}∗a_{{cs}} + Σ_{{i}} "
                         "att_{i}·spot_{i}·[a_{cm}∗a_{cli} + (n⊙VP_{pli})·d_{cm}∗d_{cli} + "
                         "f_{i}·(n⊙ĥ_{i})^{s_{rm}}·s_{cm}∗s_{cli}]",
                footer="Checkerboard: no fragment.  Colours above 1 show as 1; grey factors above 1 are scaled "
                       "down (see the note).", tile_width=tile_width)


def term_images(frame, scene) -> TermImages:
    """Every term of the equation at every pixel of ``frame`` (see the module docstring)."""
    H, W = frame.height, frame.width
    tri = frame.fragments.tri
    mask_gl = tri >= 0
    lights = frame.objects[0].lighting.lights if frame.objects else scene.lights
    enabled = [(i, light) for i, light in enumerate(lights) if light.enabled]
    L = len(enabled)
    C = 6 + _PER_LIGHT * L
    full = np.zeros((H, W, C))
    specular = frame.objects[0].specular if frame.objects else "blinn"
    if frame.objects and mask_gl.any():
        tri_k = tri[mask_gl]
        back = _back_face(frame)[tri_k]
        full[mask_gl] = _fragment_terms(frame, tri_k, frame.fragments.bary[mask_gl], back)
    full = full[::-1]                                           # top row first
    kw = {"e_cm": full[..., 0:3], "a_cm_a_cs": full[..., 3:6]}
    per = full[..., 6:].reshape(H, W, L, _PER_LIGHT)
    col = 0
    for name in COLOR_TERMS:
        kw[name] = np.ascontiguousarray(np.moveaxis(per[..., col:col + 3], 2, 0))
        col += 3
    for name in FACTORS:
        kw[name] = np.ascontiguousarray(np.moveaxis(per[..., col], 2, 0))
        col += 1
    picture = resolve_image(frame, np.clip(scene.render.background, 0.0, 1.0))
    return TermImages(shading=frame.shading, specular_model=specular,
                      light_index=tuple(i for i, _ in enabled),
                      light_kinds=tuple(_describe(light) for _, light in enabled),
                      mask=mask_gl[::-1].copy(), picture=picture, name=scene.name,
                      info={"background": tuple(scene.render.background)}, **kw)
