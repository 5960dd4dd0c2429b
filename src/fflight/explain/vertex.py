r"""The lighting equation at one eye-space vertex, every symbol's value substituted.

    c = e_cm + a_cm*a_cs
        + Σ_i att_i · spot_i · [ a_cm*a_cli + (n ⊙ VP_pli) · d_cm*d_cli + f_i · (n ⊙ ĥ_i)^s_rm · s_cm*s_cli ]

The values of att_i, spot_i, n⊙VP_pli, f_i, (n⊙ĥ_i)^s_rm and the colour terms are the float64
reference's (:func:`fflight.lighting.shade_reference`); the intermediate quantities shown
beside them (d, VP_pli, x, cos(c_rli), ĥ_i or R_i) are computed here the same way, and the
tests hold the two together.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..lighting import shade
from ..lighting.degenerate import DEN_MIN, cos_cutoff, normalize
from ..lighting.materials import vertex_materials
from ..state import Lighting
from .sections import Report

__all__ = ["VertexExplanation", "explain_vertex"]


def _v(a) -> list[float]:
    return [float(x) for x in np.ravel(a)]


@dataclass(frozen=True, eq=False)
class VertexExplanation(Report):
    """The equation at one vertex.  ``to_dict()`` gives every value under stable keys;
    ``str()`` is plain text, and rich (a terminal, Jupyter) shows tables."""

    data: dict

    def to_dict(self) -> dict:
        import copy
        return copy.deepcopy(self.data)

    @property
    def color(self) -> np.ndarray:
        """(4,) the clamped colour, primary + secondary."""
        return np.array(self.data["color"])

    @property
    def primary(self) -> np.ndarray:
        return np.array(self.data["primary"])

    @property
    def secondary(self) -> np.ndarray:
        return np.array(self.data["secondary"])

    @property
    def sum(self) -> np.ndarray:
        """(3,) the unclamped sum of every term."""
        return np.array(self.data["sum"])

    def sections(self):
        from .report import vertex_sections
        return vertex_sections(self.data)

    def __repr__(self) -> str:
        d = self.data
        c = ", ".join(f"{x:.6f}" for x in d["color"])
        return f"VertexExplanation({d['face']} face, {len(d['lights'])} lights, {d['specular_model']}, color=({c}))"


def explain_vertex(lighting: Lighting, position, normal, *, face: str = "front", color=None,
                   specular: str = "blinn") -> VertexExplanation:
    """Explain the equation at one eye-space vertex.

    ``position`` (3,) or (4,) eye coordinates V; ``normal`` (3,) the eye-space n, used as
    given; ``face='back'`` lights with the back material and −n (two-sided lighting);
    ``color`` (4,) the vertex colour for GL_COLOR_MATERIAL; ``specular='phong'`` uses
    Phong's (R_i ⊙ VP_e)^s_rm, which is not GL.  Light positions are eye coordinates.
    """
    pos = np.asarray(position, np.float64).ravel()
    nrm = np.asarray(normal, np.float64).ravel()
    colors = None if color is None else [list(np.ravel(color))]
    r = shade(lighting, [pos], [nrm], face=face, colors=colors, terms=True, backend="reference",
              specular=specular)
    t = r.terms
    V = np.append(pos, 1.0) if pos.shape[0] == 3 else pos
    V3 = V[:3] / V[3]
    n = -nrm if face == "back" else nrm
    cm = None if colors is None else np.asarray(colors, np.float64)
    if cm is not None and cm.shape[1] == 3:
        cm = np.concatenate([cm, [[1.0]]], axis=1)
    e_cm, a_cm, d_cm, s_cm, alpha, s_rm = vertex_materials(lighting, face, cm, 1)
    e_cm, a_cm, d_cm, s_cm = (np.asarray(c[0]) for c in (e_cm, a_cm, d_cm, s_cm))
    model = lighting.light_model
    a_cs = np.asarray(model.ambient[:3])
    VP_e = normalize(-V3) if model.local_viewer else np.array([0.0, 0.0, 1.0])
    lights = []
    for l, i in enumerate(t.light_index):
        light = lighting.lights[i]
        P = np.asarray(light.position)
        k = [light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation]
        e = {"index": i, "positional": bool(P[3] != 0.0), "is_spot": light.spot_cutoff != 180.0,
             "P_pli": _v(P), "a_cli": _v(light.ambient[:3]), "d_cli": _v(light.diffuse[:3]),
             "s_cli": _v(light.specular[:3]), "k": k, "d": None, "denominator": None}
        if P[3] != 0.0:
            VP = P[:3] / P[3] - V3
            d = float(np.sqrt(VP @ VP))
            e.update(d=d, denominator=k[0] + k[1] * d + k[2] * d * d)
            VP_pli = normalize(VP)
            if e["denominator"] < DEN_MIN:
                e["denominator_capped"] = DEN_MIN
        else:
            VP_pli = normalize(P[:3])
        e["VP_pli"] = _v(VP_pli)
        e["att"] = float(t.att[l, 0])
        if e["is_spot"]:
            s_dli = normalize(np.asarray(light.spot_direction))
            x = max(float(-VP_pli @ s_dli), 0.0)
            e.update(s_dli=_v(s_dli), x=x, cutoff=light.spot_cutoff, cos_cutoff=cos_cutoff(light.spot_cutoff),
                     s_rli=light.spot_exponent, inside=x >= cos_cutoff(light.spot_cutoff))
        e["spot"] = float(t.spot[l, 0])
        e["n_dot_VP"] = float(t.n_dot_VP[l, 0])
        e["f"] = float(t.f[l, 0])
        if specular == "phong":
            e["R"] = _v(2.0 * float(n @ VP_pli) * n - VP_pli)
        else:
            e["h"] = _v(VP_pli + VP_e)
            e["h_hat"] = _v(normalize(VP_pli + VP_e))
        e["n_dot_h"] = float(t.n_dot_h[l, 0])
        e["n_dot_h_pow"] = float(np.power(e["n_dot_h"], s_rm))
        e["spec"] = float(t.spec[l, 0])
        e["bracket"] = {"ambient": _v(a_cm * np.asarray(light.ambient[:3])),
                        "diffuse": _v(e["n_dot_VP"] * d_cm * np.asarray(light.diffuse[:3])),
                        "specular": _v(e["spec"] * s_cm * np.asarray(light.specular[:3]))}
        e["att_spot"] = e["att"] * e["spot"]
        e["contribution"] = {name: _v(getattr(t, name)[l, 0]) for name in ("ambient", "diffuse", "specular")}
        e["total"] = _v(sum(getattr(t, name)[l, 0] for name in ("ambient", "diffuse", "specular")))
        lights.append(e)
    primary_sum = t.e_cm[0] + t.a_cm_a_cs[0] + (t.ambient + t.diffuse).sum(axis=0)[0]
    data = {
        "specular_model": specular, "gl": specular == "blinn", "face": face,
        "position": _v(V), "V": _v(V3), "normal": _v(nrm), "n": _v(n),
        "normal_length": float(math.sqrt(float(n @ n))),
        "material": {"e_cm": _v(e_cm), "a_cm": _v(a_cm), "d_cm": _v(d_cm), "s_cm": _v(s_cm),
                     "s_rm": float(s_rm), "alpha": float(np.ravel(alpha)[0]),
                     "from_color": list(lighting.color_material.colors)
                     if lighting.color_material is not None and cm is not None
                     and lighting.color_material.applies_to(face) else []},
        "a_cs": _v(a_cs), "local_viewer": bool(model.local_viewer), "VP_e": _v(VP_e),
        "separate_specular": bool(model.separate_specular),
        "disabled_lights": [i for i, light in enumerate(lighting.lights) if not light.enabled],
        "e_cm": _v(t.e_cm[0]), "a_cm_a_cs": _v(t.a_cm_a_cs[0]),
        "lights": lights,
        "sum": _v(t.unclamped[0]),
        "primary_sum": _v(primary_sum), "secondary_sum": _v(t.specular.sum(axis=0)[0]),
        "primary": _v(r.primary[0]), "secondary": _v(r.secondary[0]), "color": _v(r.color[0]),
    }
    return VertexExplanation(data)
