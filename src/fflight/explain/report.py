"""Explanations as reading matter: sections of rows, printed as plain text, rich tables or HTML.

A section is ``(title, rows)``; a row is ``(symbol, formula, value, note)`` and reads
``symbol = formula = value`` (the formula with the numbers substituted), ``note`` a few
words of what it is.  Everything is built from the explanation's ``to_dict()`` content.
"""

from __future__ import annotations

import html
import json
import re

__all__ = ["vertex_sections", "pixel_sections", "to_text", "rich_renderables", "to_html", "dumps"]

_FLAT_LIST = re.compile(r"\[\s+((?:[-+\w.]+,\s+)*[-+\w.]+)\s+\]")


def dumps(d: dict) -> str:
    """JSON with two-space indents and lists of numbers on one line."""
    text = json.dumps(d, indent=2, ensure_ascii=False)
    return _FLAT_LIST.sub(lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]", text)

NOT_GL = "Phong's reflection vector: NOT GL"
SHADING_NOTES = {"smooth": "the vertices' colours, mixed", "flat": "the provoking vertex's colour",
                 "phong": "the equation per fragment (not fixed-function GL)"}


def n(x: float) -> str:
    """A number as it reads in a hand computation: 6 significant digits."""
    return f"{x:.6g}"


def vec(a) -> str:
    return "(" + ", ".join(n(x) for x in a) + ")"


def _vertex_rows(d: dict, brief: bool = False) -> list:
    m = d["material"]
    w = d["position"][3]
    rows = [("V", "", vec(d["V"]), "eye-space position" + (f" V.xyz/V.w, w = {n(w)}" if w != 1.0 else "")),
            ("n", "−(the given normal)" if d["face"] == "back" else "", vec(d["n"]),
             f"eye-space normal, |n| = {n(d['normal_length'])}" + (", back face: back material"
                                                                   if d["face"] == "back" else ""))]
    came = set(m["from_color"])
    if brief:
        rows.append(("material", "", "as vertex 0", "e_cm, a_cm, d_cm, s_cm, s_rm, a_cs and e_cm + a_cm∗a_cs"))
        if d["local_viewer"]:
            rows.append(("VP_e", "normalize(−V)", vec(d["VP_e"]), "local viewer"))
        return rows
    for key, what in (("e_cm", "emission"), ("a_cm", "ambient"), ("d_cm", "diffuse"), ("s_cm", "specular")):
        gl = {"e_cm": "emission", "a_cm": "ambient", "d_cm": "diffuse", "s_cm": "specular"}[key]
        rows.append((key, "", vec(m[key]), f"material {what}" + (" (the vertex colour)" if gl in came else "")))
    rows += [("s_rm", "", n(m["s_rm"]), "material shininess"),
             ("a_cs", "", vec(d["a_cs"]), "scene ambient"),
             ("VP_e", "normalize(−V)" if d["local_viewer"] else "", vec(d["VP_e"]),
              "local viewer" if d["local_viewer"] else "infinite viewer")]
    return rows


def _light_rows(d: dict, e: dict) -> list:
    i = e["index"]
    phong = d["specular_model"] == "phong"
    s_rm = d["material"]["s_rm"]
    rows = [(f"P_pl{i}", "", vec(e["P_pli"]), "light position, eye coordinates")]
    if e["positional"]:
        rows.append((f"VP_pl{i}", f"normalize(P_pl{i}.xyz/P_pl{i}.w − V)", vec(e["VP_pli"]), "to the light"))
        rows.append(("d", f"|P_pl{i} − V|", n(e["d"]), "distance to the light"))
        k0, k1, k2 = e["k"]
        d_ = n(e["d"])
        rows.append((f"att_{i}", f"1/(k0 + k1·d + k2·d²) = 1/({n(k0)} + {n(k1)}·{d_} + {n(k2)}·{d_}²)",
                     n(e["att"]), "attenuation" + (" (denominator capped)" if "denominator_capped" in e else "")))
    else:
        rows.append((f"VP_pl{i}", f"normalize(P_pl{i}.xyz)", vec(e["VP_pli"]), "directional light"))
        rows.append((f"att_{i}", "", "1", "directional: no attenuation"))
    if e["is_spot"]:
        rows.append(("x", f"(−VP_pl{i}) ⊙ ŝ_dl{i}", n(e["x"]), f"ŝ_dl{i} = {vec(e['s_dli'])}"))
        rows.append((f"cos(c_rl{i})", f"cos({n(e['cutoff'])}°)", n(e["cos_cutoff"]), "the cone's edge"))
        if e["inside"]:
            rows.append((f"spot_{i}", f"x^s_rl{i} = {n(e['x'])}^{n(e['s_rli'])}", n(e["spot"]),
                         "x ≥ cos(c_rl): inside the cone"))
        else:
            rows.append((f"spot_{i}", "", "0", "x < cos(c_rl): outside the cone"))
    else:
        rows.append((f"spot_{i}", "", "1", "c_rl = 180: not a spotlight"))
    rows.append((f"n⊙VP_pl{i}", f"max(n·VP_pl{i}, 0)", n(e["n_dot_VP"]), "diffuse factor"))
    rows.append((f"f_{i}", "", n(e["f"]), "1: the light is in front of the surface" if e["f"] else
                 "0: n⊙VP = 0, no specular"))
    if phong:
        rows.append((f"R_{i}", f"2(n·VP_pl{i})n − VP_pl{i}", vec(e["R"]), NOT_GL))
        dot, pw = f"R_{i}⊙VP_e", f"(R_{i}⊙VP_e)^s_rm"
    else:
        rows.append((f"ĥ_{i}", f"normalize(VP_pl{i} + VP_e)", vec(e["h_hat"]), "the half vector (Blinn, as GL)"))
        dot, pw = f"n⊙ĥ_{i}", f"(n⊙ĥ_{i})^s_rm"
    rows.append((dot, "", n(e["n_dot_h"]), NOT_GL if phong else ""))
    rows.append((pw, f"{n(e['n_dot_h'])}^{n(s_rm)}", n(e["n_dot_h_pow"]), "specular lobe"))
    m = d["material"]
    b = e["bracket"]
    rows += [(f"a_cm∗a_cl{i}", f"{vec(m['a_cm'])}∗{vec(e['a_cli'])}", vec(b["ambient"]), "bracket: ambient"),
             (f"(n⊙VP_pl{i})·d_cm∗d_cl{i}", f"{n(e['n_dot_VP'])}·{vec(m['d_cm'])}∗{vec(e['d_cli'])}",
              vec(b["diffuse"]), "bracket: diffuse"),
             (f"f_{i}·{pw}·s_cm∗s_cl{i}",
              f"{n(e['f'])}·{n(e['n_dot_h_pow'])}·{vec(m['s_cm'])}∗{vec(e['s_cli'])}", vec(b["specular"]),
              "bracket: specular" + (" (not GL)" if phong else "")),
             (f"att_{i}·spot_{i}", f"{n(e['att'])}·{n(e['spot'])}", n(e["att_spot"]), "scales the bracket"),
             (f"light {i} adds", f"att_{i}·spot_{i}·[…]", vec(e["total"]),
              "= " + " + ".join(vec(e["contribution"][k]) for k in ("ambient", "diffuse", "specular")))]
    return rows


def vertex_sections(d: dict, prefix: str = "", brief: bool = False) -> list:
    """The sections of a vertex explanation (``prefix`` goes before every title; ``brief``
    leaves out the material and scene ambient, given with an earlier vertex)."""
    phong = d["specular_model"] == "phong"
    head = f"{prefix}the equation at V, {d['face']} face" + (" — specular: " + NOT_GL if phong else "")
    out = [(head, _vertex_rows(d, brief))]
    if not brief:
        out.append((f"{prefix}e_cm + a_cm∗a_cs", [
               ("e_cm", "", vec(d["e_cm"]), "emission"),
               ("a_cm∗a_cs", f"{vec(d['material']['a_cm'])}∗{vec(d['a_cs'])}", vec(d["a_cm_a_cs"]),
                "scene ambient")]))
    for e in d["lights"]:
        kind = "positional" if e["positional"] else "directional"
        out.append((f"{prefix}light {e['index']}: {kind}" + (", spotlight" if e["is_spot"] else ""),
                    _light_rows(d, e)))
    rows = [("c", "e_cm + a_cm∗a_cs + Σ_i (light i adds)", vec(d["sum"]), "the sum, unclamped")]
    if d["separate_specular"]:
        rows += [("primary", "e_cm + a_cm∗a_cs + Σ_i att_i·spot_i·(ambient + diffuse)", vec(d["primary_sum"]),
                  "separate_specular_color"),
                 ("secondary", "Σ_i att_i·spot_i·specular", vec(d["secondary_sum"]), "separate_specular_color")]
    sep = d["separate_specular"]
    rows += [("primary", "clamp(primary)" if sep else "clamp(c)", vec(d["primary"]),
              "clamped to [0, 1]; alpha is d_cm's alpha")]
    if sep:
        rows.append(("secondary", "clamp(secondary)", vec(d["secondary"][:3]), "clamped to [0, 1]"))
    rows.append(("colour", "primary + secondary, clamped" if d["separate_specular"] else "", vec(d["color"]),
                 "the lit colour"))
    if d["disabled_lights"]:
        rows.append(("disabled", "", ", ".join(map(str, d["disabled_lights"])), "lights left out"))
    out.append((f"{prefix}sum and clamp", rows))
    return out


def pixel_sections(d: dict) -> list:
    """The sections of a pixel explanation."""
    p, w = d["pixel"], d["window"]
    size = f"{d['width']}×{d['height']}"
    rows = [("pixel", "", f"({p['x']}, {p['y']})", f"x right, y down from the top-left of the {size} picture"),
            ("window", "", f"({w['x']}, {w['y']}), centre {vec(w['centre'])}", "GL window coordinates, y up")]
    if d["background"]:
        rows.append(("background", "", vec(d["rendered"]), d["message"]))
        return [("pixel", rows)]
    rows += [("object", "", f"{d['object']} ({d['mesh']})", ""),
             ("triangle", "", str(d["triangle"]), f"of the object's mesh (clipped triangle {d['clipped_triangle']})"),
             ("facing", "", "front" if d["front_facing"] else "back",
              "lit with the back material and −n" if d["face"] == "back" else
              ("" if d["front_facing"] else "one-sided lighting: the front colour")),
             ("z_w", "", n(d["z_w"]), "window depth"),
             ("position", "Σ_k b_k·V_k", vec(d["position"]), "eye space, at the pixel centre"),
             ("normal", "Σ_k b_k·n_k", vec(d["normal"]), "eye space, interpolated"),
             ("shading", "", d["shading"], SHADING_NOTES[d["shading"]])]
    if not d["gl"]:
        rows.append(("specular", "", "phong", NOT_GL))
    out = [(f"pixel ({p['x']}, {p['y']})", rows)]
    if d["shading"] == "smooth":
        for j, v in enumerate(d["vertices"]):
            if v["explanation"] is not None:
                ex = v["explanation"]
                brief = j > 0 and not ex["material"]["from_color"] and d["vertices"][0]["explanation"] is not None
                out += vertex_sections(ex, f"vertex {j} (object vertex {v['vertex']}): ", brief)
            else:
                (a, b), t = v["clipped"]["from"], v["clipped"]["t"]
                out.append((f"vertex {j}: made by clipping", [
                    ("V_" + str(j), f"(1 − t)·v{a} + t·v{b}", f"t = {n(t)}", "its colour: the same mix of theirs"),
                    ("primary", "", vec(v["primary"]), ""), ("secondary", "", vec(v["secondary"][:3]), "")]))
                for src, ex in zip((a, b), v["sources"]):
                    out += vertex_sections(ex, f"vertex {j}, source {src}: ")
        mix = d["mix"]
        out.append(("mixing the three vertices", [
            ("b_0, b_1, b_2", "", vec(d["weights"]), "perspective-correct weights, Σ b_k = 1"),
            ("primary", "Σ_k b_k·primary_k", vec(mix["primary"]), "the vertices' clamped colours, mixed"),
            ("secondary", "Σ_k b_k·secondary_k", vec(mix["secondary"][:3]), ""),
            ("colour", "clamp(primary + secondary)", vec(d["color"]), "")]))
    elif d["shading"] == "flat":
        v = d["provoking_vertex"]
        out += vertex_sections(v["explanation"], f"provoking vertex (object vertex {v['vertex']}, the last): ")
    else:
        out += vertex_sections(d["fragment"]["explanation"], "fragment: ")
    out.append(("the pixel", [
        ("colour", "", vec(d["color"]), "the equation's colour for this pixel"),
        ("render", "", vec(d["rendered"]) + " = " + str(tuple(d["rendered_8bit"])) + "/255", "in the picture"),
        ("difference", "", n(d["difference"]), "max over RGBA (float32 kernels vs this float64 account)")]))
    return out


def to_text(sections) -> str:
    lines = []
    for title, rows in sections:
        lines.append(f"── {title}")
        width = max((len(r[0]) for r in rows), default=0)
        for sym, formula, value, note in rows:
            text = f"  {sym:<{width}} = " + (f"{formula} = " if formula else "") + value
            lines.append(text + (f"   ({note})" if note else ""))
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def rich_renderables(sections):
    from rich import box
    from rich.table import Table
    from rich.text import Text
    for title, rows in sections:
        red = "NOT GL" in title
        t = Table(title=title, title_justify="left", title_style="bold red" if red else "bold",
                  box=box.SIMPLE_HEAD, show_header=False, pad_edge=False)
        t.add_column("symbol", style="bold cyan", no_wrap=True)
        t.add_column("formula")
        t.add_column("value", style="bold")
        t.add_column("note", style="dim")
        for sym, formula, value, note in rows:
            t.add_row(Text(sym), Text(formula), Text(value), Text(note, style="red" if note == NOT_GL else ""))
        yield t


def to_html(sections) -> str:
    parts = ["<div class='fflight-explain'>"]
    for title, rows in sections:
        parts.append(f"<h4>{html.escape(title)}</h4><table>")
        for sym, formula, value, note in rows:
            parts.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in
                                          (sym, formula, value, note)) + "</tr>")
        parts.append("</table>")
    parts.append("</div>")
    return "".join(parts)
