r"""Small emitting functions, one per part of the lighting equation (OpenGL 2.1 §2.14.1).

Each returns GLSL lines (no indentation; :func:`block` indents).  Together they write

    c = e_cm + a_cm*a_cs
        + Σ_i att_i · spot_i · [ a_cm*a_cli + (n ⊙ VP_pli) · d_cm*d_cli
                                 + f_i · (n ⊙ ĥ_i)^s_rm · s_cm*s_cli ]

unrolled over the key's lights, each light in its own block with the equation's names
(``VP_pli``, ``att_i``, ``spot_i``, ``h``, ``n_dot_VP``, ``n_dot_h``), and with the
degenerate cases of :mod:`fflight.lighting.degenerate`, so finite input never gives NaN:
normalize(0) = 0, the attenuation denominator at least ``DEN_MIN``, 0⁰ = 1 (GLSL's
``pow(0, y)`` is undefined; :func:`power_functions` writes the powers fflight uses,
accurate near 1, the specular one capped at ``POW_MAX``).

A :class:`Face` says which material a set of sums belongs to: the front (n), the back (−n,
two-sided lighting), or — in the fragment stage of phong shading — the face being drawn,
whose uniforms are picked by ``back_face``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..lighting.degenerate import DEN_MIN
from .key import FaceKey, LightKey, StateKey
from .uniforms import COLOR_TERMS, face_uniform, light_uniform, product_uniform

__all__ = ["Face", "block", "helper_functions", "eye_space", "lighting", "light_block",
           "face_color", "glsl_float"]

INDENT = "    "


def block(comment: str, body: list[str]) -> list[str]:
    """``{   // comment`` … ``}`` around ``body``, indented."""
    return [f"{{   // {comment}"] + [INDENT + line if line else line for line in body] + ["}"]


def glsl_float(x: float) -> str:
    """A GLSL float literal that reads back as the float32 nearest ``x``."""
    s = repr(float(x))
    return s if ("." in s or "e" in s) else s + ".0"


@dataclass(frozen=True)
class Face:
    """The material a set of sums is lit with.

    ``name`` prefixes its sums and colours (``front_primary``); ``key`` is its structure;
    ``sign`` is +1 when the code's ``n`` is already this face's normal, −1 for the back
    face lit beside the front one (−n, sharing the light's dot products); ``sources`` is
    ('front',), ('back',) or ('front', 'back'), the last meaning the uniforms are picked
    at run time by the boolean ``back_face``.
    """

    name: str
    key: FaceKey
    sign: int
    sources: tuple[str, ...]

    def pick(self, make) -> str:
        """The uniform expression ``make(face)`` for this face."""
        if len(self.sources) == 1:
            return make(self.sources[0])
        front, back = make("front"), make("back")
        return front if front == back else f"(back_face ? {back} : {front})"

    def signed(self, expr: str) -> str:
        return expr if self.sign > 0 else f"-{expr}"


def helper_functions(key: StateKey, lighting: bool = True) -> list[str]:
    """normalize0 (normalize(0) = 0) and, where the stage evaluates the equation
    (``lighting``), DEN_MIN for attenuated lights and powz (0⁰ = 1) where a power is taken."""
    lines = ["vec3 normalize0(vec3 v)   // normalize, with normalize(0) = 0",
             "{",
             "    float l = length(v);",
             "    return l > 0.0 ? v / l : vec3(0.0);",
             "}"]
    if not lighting:
        return lines
    if any(light.attenuated for light in key.lights):
        lines += ["", f"const float DEN_MIN = {glsl_float(DEN_MIN)};   // att_i = 1 / max(k_0 + k_1·d + k_2·d², DEN_MIN)"]
    if any(light.spot for light in key.lights) or any(not f.shininess_zero for _, f in key.faces):
        lines += [""] + power_functions(key)
    return lines


POW_MAX = 2.0 ** 64
"""The largest specular power: (n ⊙ ĥ_i)^s_rm exceeds 1 only for a normal longer
than 1, and capping it keeps att_i·spot_i·f_i·(n ⊙ ĥ_i)^s_rm finite in float32 (att_i ≤
1/DEN_MIN = 2^60), so no 0·∞ makes a NaN; the colour clamps to 1 (or 0) there anyway."""


SERIES_RANGE = 0.03
"""Where |x − 1| < this, log2z takes log x from its series (see :func:`power_functions`)."""


def power_functions(key: StateKey) -> list[str]:
    """``log2z(x)``, and ``powz(x, s)`` for spotlights: x^s for x ≥ 0, s ≥ 0, 0⁰ = 1.

    GLSL's ``pow`` is undefined at x = 0, and llvmpipe's is exp2(s·log2 x) with a log2
    whose absolute error reaches 1.7e-7 just below x = 1, which a power of 128 turns into
    errors of 1.2e-5 — right where highlights and spot centres are.  ``log2z`` takes
    log x = log(1 + y), y = x − 1 (exact), from its series y − y²/2 + y³/3 − y⁴/4 + y⁵/5
    where |y| < SERIES_RANGE (truncation below 2e-10); elsewhere from ``log2``, whose error
    there adds at most s·x^s·ln 2·1.7e-7 ≤ 1.1e-6 to x^s below 1, or a relative 2e-7
    above.  The specular power is written inline (:func:`face_terms`): its base is > 0
    where it is taken, its exponent > 0 by the key, and it is capped at POW_MAX.
    """
    c = glsl_float
    lines = [f"const float POW_MAX = {c(POW_MAX)};   // 2^64: keeps att_i·spot_i·(…)^s_rm finite",
             "",
             "float log2z(float x)   // log2 x for x > 0, accurate near 1",
             "{",
             "    float y = x - 1.0;                          // exact for x in [0.5, 2]",
             f"    float log1p_y = y * (1.0 + y * (-0.5 + y * ({c(1 / 3)} + y * (-0.25 + y * 0.2))));",
             f"    return abs(y) < {c(SERIES_RANGE)} ? {c(1 / math.log(2.0))} * log1p_y : log2(x);",
             "}"]
    if any(light.spot for light in key.lights):
        lines += ["",
                  "float powz(float x, float s)   // x^s for x in [0, 1], s >= 0, with 0^0 = 1",
                  "{",
                  "    return x > 0.0 ? exp2(s * log2z(x)) : (s == 0.0 ? 1.0 : 0.0);",
                  "}"]
    return lines


def eye_space(key: StateKey) -> list[str]:
    """Vertex → eye coordinates (§2.11.3): V = M·position, n = N·normal, then
    GL_RESCALE_NORMAL and GL_NORMALIZE (§2.11.3, in that order); gl_Position."""
    lines = ["vec4 V = modelview * position;              // eye coordinates",
             "vec3 n = normal_matrix * normal;            // used as it comes out: its length matters"]
    if key.rescale_normal:
        lines.append("n *= normal_scale;                           // GL_RESCALE_NORMAL")
    if key.normalize:
        lines.append("n = normalize0(n);                           // GL_NORMALIZE")
    lines.append("gl_Position = projection * V;")
    return lines


def viewer(key: StateKey) -> list[str]:
    """VP_e, the unit vector from the vertex to the eye (at the eye-space origin) with a local
    viewer, else (0, 0, 1); declared only where a half vector needs it."""
    if key.local_viewer:
        return ["vec3 VP_e = normalize0(-V3);                 // local viewer: from V to the eye"]
    if any(light.positional for light in key.lights):
        return ["const vec3 VP_e = vec3(0.0, 0.0, 1.0);       // infinite viewer"]
    return []


def _sums(face: Face) -> list[tuple[str, str]]:
    return [(f"{face.name}_{colour}", f"Σ att_i·spot_i·{term}") for colour, term in (
        ("ambient", "a_cm*a_cli"), ("diffuse", "(n ⊙ VP_pli)·d_cm*d_cli"),
        ("specular", "f_i·(n ⊙ ĥ_i)^s_rm·s_cm*s_cli"))]


def sum_declarations(faces: list[Face]) -> list[str]:
    return [f"vec3 {name} = vec3(0.0);".ljust(40) + f"  // {meaning}"
            for face in faces for name, meaning in _sums(face)]


def light_geometry(i: int, light: LightKey, key: StateKey) -> list[str]:
    """VP_pli, att_i, spot_i and ĥ_i of light i, and its dot products with n."""
    lines: list[str] = []
    if light.positional:
        lines += [f"vec3 VP_pli = {light_uniform(i, 'position')} - V3;",
                  "float d = length(VP_pli);                   // the distance from V to the light",
                  "VP_pli = d > 0.0 ? VP_pli / d : vec3(0.0);   // normalize, with normalize(0) = 0"]
    else:
        lines.append(f"vec3 VP_pli = {light_uniform(i, 'VPpli')};   // directional: normalize(P_pli.xyz)")
    if light.attenuated:
        k = light_uniform(i, "k")
        lines.append(f"float att_i = 1.0 / max({k}.x + {k}.y * d + {k}.z * (d * d), DEN_MIN);")
    if light.spot:
        lines += [f"float x = max(dot(-VP_pli, {light_uniform(i, 's_dli')}), 0.0);   // (−VP_pli) ⊙ ŝ_dli",
                  f"float spot_i = x >= {light_uniform(i, 'cos_c_rli')} ? powz(x, {light_uniform(i, 's_rli')}) : 0.0;"]
    lines.append("float n_VP = dot(n, VP_pli);")
    if light.positional or key.local_viewer:
        # only n·ĥ_i is needed: n·h / |h|, with ĥ_i = 0 (so n·ĥ_i = 0) where h = 0
        lines += ["vec3 h = VP_pli + VP_e;                      // ĥ_i = normalize(h)",
                  "float hh = dot(h, h);",
                  "float n_h = hh > 0.0 ? dot(n, h) / sqrt(hh) : 0.0;"]
    else:
        lines.append(f"float n_h = dot(n, {light_uniform(i, 'h_hat')});   // ĥ_i = normalize(VP_pli + (0, 0, 1))")
    return lines


def _weight(light: LightKey) -> str:
    """att_i · spot_i as an expression ('' when both are 1 by structure)."""
    factors = (["att_i"] if light.attenuated else []) + (["spot_i"] if light.spot else [])
    return " * ".join(factors)


def face_terms(i: int, light: LightKey, face: Face, w: str) -> list[str]:
    """Light i's ambient, diffuse and specular terms added to ``face``'s sums."""
    s_rm = face.pick(lambda f: face_uniform(f, "s_rm"))
    lines = [f"float n_dot_VP = max({face.signed('n_VP')}, 0.0);   // n ⊙ VP_pli"]
    if face.key.shininess_zero:
        lines.append("float spec = n_dot_VP > 0.0 ? 1.0 : 0.0;    // f_i · (n ⊙ ĥ_i)^0 = f_i")
    else:
        lines += [f"float n_dot_h = max({face.signed('n_h')}, 0.0);   // n ⊙ ĥ_i",
                  f"float spec = (n_dot_VP > 0.0 && n_dot_h > 0.0) ? min(exp2({s_rm} * log2z(n_dot_h)), POW_MAX)"
                  " : 0.0;   // f_i · (n ⊙ ĥ_i)^s_rm"]
    for (colour, letter), (name, _) in zip(COLOR_TERMS, _sums(face)):
        u = face.pick(lambda f: product_uniform(i, f, letter, colour in face.key.replaced))
        scalar = {"ambient": [], "diffuse": ["n_dot_VP"], "specular": ["spec"]}[colour]
        factors = ([w] if w else []) + scalar
        if not factors:
            lines.append(f"{name} += {u};")
        elif len(factors) == 1:
            lines.append(f"{name} += {factors[0]} * {u};")
        else:
            lines.append(f"{name} += ({' * '.join(factors)}) * {u};")
    return lines


def light_block(i: int, light: LightKey, key: StateKey, faces: list[Face]) -> list[str]:
    """The whole contribution of light i, in a block of its own."""
    body = light_geometry(i, light, key)
    w = _weight(light)
    if light.attenuated and light.spot:
        body.append("float w = att_i * spot_i;")
        w = "w"
    for face in faces:
        terms = face_terms(i, light, face, w)
        if len(faces) == 1:
            body += terms
        else:
            body += block(f"{face.name} face: {'n' if face.sign > 0 else '−n'}", terms)
    return block(f"light {i}: {light.describe()}", body)


def face_color(face: Face, separate_specular: bool, color: str) -> list[str]:
    """``{face}_primary`` (and ``_secondary``): base + the sums times the material, clamped.

    With GL_COLOR_MATERIAL the sums of the replaced colours hold the lights' colours alone
    and are multiplied by the vertex colour ``color`` here, once.
    """
    rep = face.key.replaced
    u = lambda field: face.pick(lambda f: face_uniform(f, field))  # noqa: E731
    if "emission" in rep:
        base = f"{color}.rgb + {u('acm_acs')}"                       # e_cm = the colour
    elif "ambient" in rep:
        base = f"{u('e_cm')} + {color}.rgb * a_cs"                    # a_cm = the colour
    else:
        base = u("base")
    sums = {colour: (f"{color}.rgb * {name}" if colour in rep else name)
            for (colour, _), (name, _) in zip(COLOR_TERMS, _sums(face))}
    alpha = f"{color}.a" if "diffuse" in rep else u("alpha")
    p = f"{face.name}_primary"
    lines = [f"vec3 {face.name}_c = {base} + {sums['ambient']} + {sums['diffuse']};"]
    if separate_specular:
        lines += [f"{p} = vec4(clamp({face.name}_c, 0.0, 1.0), clamp({alpha}, 0.0, 1.0));",
                  f"{face.name}_secondary = clamp({sums['specular']}, 0.0, 1.0);   // the secondary colour"]
    else:
        lines.append(f"{p} = vec4(clamp({face.name}_c + {sums['specular']}, 0.0, 1.0), clamp({alpha}, 0.0, 1.0));")
    return lines


def lighting(key: StateKey, faces: list[Face], color: str) -> list[str]:
    """The equation for ``faces`` at ``V3`` (V.xyz/V.w) with normal ``n``; ``color`` is the
    vertex colour's expression (GL_COLOR_MATERIAL)."""
    lines = viewer(key) + sum_declarations(faces)
    for i, light in enumerate(key.lights):
        lines += light_block(i, light, key, faces)
    for face in faces:
        lines.append(f"// {face.name} colour: c = e_cm + a_cm*a_cs + the sums, clamped to [0, 1]")
        lines += face_color(face, key.separate_specular, color)
    return lines
