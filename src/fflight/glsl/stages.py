r"""The two shader stages for a key, a shading mode and a GLSL version.

* **smooth** (GL_SMOOTH): the vertex stage evaluates the equation for the front face and,
  under two-sided lighting, for the back face with −n and the back material — as GL does —
  and hands both colours on; the fragment stage picks one by ``gl_FrontFacing`` and adds
  the secondary colour (§3.9: after texturing), clamping the sum.
* **flat** (GL_FLAT): the same vertex stage with ``flat`` varyings, so each triangle takes
  the colours of its provoking vertex: the last one, GL's default
  (GL_LAST_VERTEX_CONVENTION; the only convention of OpenGL ES).  GLSL 1.20 has no ``flat``
  qualifier; there the vertex stage writes the built-in colour varyings ``gl_FrontColor``,
  ``gl_BackColor``, ``gl_FrontSecondaryColor`` and ``gl_BackSecondaryColor``, which the
  host's glShadeModel(GL_FLAT) flat-shades, and two-sided lighting needs the host's
  glEnable(GL_VERTEX_PROGRAM_TWO_SIDE) to give back faces the back colours.
* **phong** (per fragment): the vertex stage hands on the eye-space position, normal and
  vertex colour; the fragment stage renormalises the interpolated normal and evaluates the
  equation there; under two-sided lighting a back face (``!gl_FrontFacing``) negates the
  normal and uses the back material.

Every stage's source starts with a header comment that names the key and documents its
attributes, uniforms and varyings, so it can be pasted into a GL 3.3 or WebGL2 program.
"""

from __future__ import annotations

from .._version import __version__
from . import emit
from .dialect import Dialect
from .key import StateKey
from .uniforms import Uniform, geometry_declarations, lighting_declarations

__all__ = ["vertex_source", "fragment_source", "SHADINGS", "ATTRIBUTES"]

SHADINGS = ("smooth", "flat", "phong")

ATTRIBUTES = (
    ("position", "vec4", "object coordinates (a 3-component array gives w = 1)"),
    ("normal", "vec3", "object coordinates, used as given: its length matters"),
    ("color", "vec4", "the vertex colour GL_COLOR_MATERIAL reads; where a mesh has none, "
                      "set GL's current colour (1, 1, 1, 1) with glVertexAttrib4f"),
)

EQUATION = [
    "c = e_cm + a_cm*a_cs",
    "    + Σ_i att_i · spot_i · [ a_cm*a_cli + (n ⊙ VP_pli) · d_cm*d_cli",
    "                             + f_i · (n ⊙ ĥ_i)^s_rm · s_cm*s_cli ]",
    "u ⊙ v = max(u·v, 0); each colour clamped to [0, 1]; alpha = d_cm's alpha",
]


def _varyings(key: StateKey, shading: str) -> list[tuple[str, str, str]]:
    """(type, name, meaning) of what the vertex stage hands to the fragment stage."""
    if shading == "phong":
        out = [("vec4", "eye_position", "V, eye coordinates"),
               ("vec3", "eye_normal", "n, eye coordinates (after GL_RESCALE_NORMAL / GL_NORMALIZE)")]
        if key.uses_color:
            out.append(("vec4", "vertex_color", "the vertex colour (GL_COLOR_MATERIAL)"))
        return out
    out = []
    for face, _ in key.faces:
        out.append(("vec4", f"{face}_primary", f"the {face} face's primary colour, clamped"))
        if key.separate_specular:
            out.append(("vec3", f"{face}_secondary", f"the {face} face's secondary (specular) colour, clamped"))
    return out


def _builtin_flat(d: Dialect, shading: str) -> bool:
    return shading == "flat" and not d.has_flat


def _header(key: StateKey, shading: str, d: Dialect, stage: str, uniforms: list[Uniform],
            attributes=(), varyings=()) -> list[str]:
    lines = [f"fflight {__version__}: OpenGL 2.1 fixed-function lighting (§2.14.1) in GLSL {d.version},",
             f"{stage} stage, {shading} shading.  Generated for this structure (every value is a uniform):"]
    lines += ["  " + s for s in key.describe()]
    lines += ["The equation:"] + ["  " + s for s in EQUATION]
    if attributes:
        lines.append("Attributes:")
        lines += [f"  {name:<16} {type_:<6} {meaning}" for name, type_, meaning in attributes]
    if uniforms:
        lines.append("Uniforms (matrices column-major, as glUniformMatrix*fv(…, GL_FALSE, …) takes them):")
        lines += [f"  {u.name:<24} {u.type:<6} {u.meaning}" for u in uniforms]
    if varyings:
        lines.append("Varyings (vertex → fragment" + (", flat: the last vertex provokes" if shading == "flat" else "") + "):")
        lines += [f"  {name:<16} {type_:<6} {meaning}" for type_, name, meaning in varyings]
    if stage == "fragment" and d.modern:
        lines.append(f"Output: {d.fragment_output} (location 0), the fragment's colour.")
    if _builtin_flat(d, shading):
        lines += ["GLSL 1.20 has no `flat` qualifier: the colours go through the built-in varyings",
                  "gl_FrontColor / gl_BackColor / gl_Front|BackSecondaryColor, which the host must",
                  "flat-shade with glShadeModel(GL_FLAT) (provoking vertex: the last one)."]
        if key.two_side:
            lines.append("Two-sided lighting: the host must glEnable(GL_VERTEX_PROGRAM_TWO_SIDE).")
    lines.append("Host state as the fixed-function program: depth test, glCullFace, glFrontFace.")
    return ["// " + s if s else "//" for s in lines]


def _declare(d: Dialect, uniforms: list[Uniform]) -> list[str]:
    return [d.uniform(u.type, u.name) for u in uniforms]


def _faces_vertex(key: StateKey) -> list[emit.Face]:
    faces = [emit.Face("front", key.front, +1, ("front",))]
    if key.back is not None:
        faces.append(emit.Face("back", key.back, -1, ("back",)))
    return faces


def _main(body: list[str]) -> list[str]:
    return ["void main()", "{"] + [emit.INDENT + line if line else line for line in body] + ["}"]


def vertex_source(key: StateKey, shading: str, d: Dialect) -> str:
    """The vertex stage's GLSL source."""
    lights_here = shading != "phong"
    uniforms = geometry_declarations(key) + (lighting_declarations(key) if lights_here else [])
    attributes = [a for a in ATTRIBUTES if a[0] != "color" or key.uses_color]
    varyings = [] if _builtin_flat(d, shading) else _varyings(key, shading)
    flat = shading == "flat"
    lines = d.preamble()
    lines += _header(key, shading, d, "vertex", uniforms, attributes, varyings)
    lines.append("")
    lines += [d.attribute(type_, name) for name, type_, _ in attributes]
    lines += _declare(d, uniforms)
    lines += [d.varying("vertex", type_, name, flat) for type_, name, _ in varyings]
    lines.append("")
    lines += emit.helper_functions(key, lighting=lights_here)
    lines.append("")
    body = emit.eye_space(key)
    if shading == "phong":
        body += ["eye_position = V;", "eye_normal = n;"]
        if key.uses_color:
            body.append("vertex_color = color;")
    else:
        body.append("vec3 V3 = V.xyz / V.w;")
        if _builtin_flat(d, shading):
            body += [f"{type_} {name};" for type_, name, _ in _varyings(key, shading)]
        body += emit.lighting(key, _faces_vertex(key), "color")
        if _builtin_flat(d, shading):
            body += _builtin_color_outputs(key)
    lines += _main(body)
    return "\n".join(lines) + "\n"


def _builtin_color_outputs(key: StateKey) -> list[str]:
    out = []
    for face, _ in key.faces:
        gl = "Front" if face == "front" else "Back"
        out.append(f"gl_{gl}Color = {face}_primary;")
        if key.separate_specular:
            out.append(f"gl_{gl}SecondaryColor = vec4({face}_secondary, 0.0);")
    return out


def _combine(d: Dialect, primary: str, secondary: str | None) -> str:
    """The fragment's colour: primary + secondary, clamped (the secondary is added after
    texturing, §3.9); alpha the primary's."""
    if secondary is None:
        return f"{d.fragment_output} = {primary};"
    return f"{d.fragment_output} = vec4(clamp({primary}.rgb + {secondary}, 0.0, 1.0), {primary}.a);"


def fragment_source(key: StateKey, shading: str, d: Dialect) -> str:
    """The fragment stage's GLSL source."""
    uniforms = lighting_declarations(key) if shading == "phong" else []
    varyings = [] if _builtin_flat(d, shading) else _varyings(key, shading)
    lines = d.preamble()
    lines += _header(key, shading, d, "fragment", uniforms, varyings=varyings)
    lines.append("")
    lines += _declare(d, uniforms)
    lines += [d.varying("fragment", type_, name, shading == "flat") for type_, name, _ in varyings]
    lines += d.fragment_output_declaration()
    lines.append("")
    if shading == "phong":
        lines += emit.helper_functions(key) + [""]
        body = _phong_body(key, d)
    elif _builtin_flat(d, shading):
        secondary = "gl_SecondaryColor.rgb" if key.separate_specular else None
        body = [_combine(d, "gl_Color", secondary) + "   // glShadeModel(GL_FLAT) picked the colours"]
    else:
        sec = key.separate_specular
        if key.two_side:
            body = ["bool back_face = !gl_FrontFacing;   // two-sided lighting: back faces take the back colours",
                    "vec4 primary = back_face ? back_primary : front_primary;"]
            if sec:
                body.append("vec3 secondary = back_face ? back_secondary : front_secondary;")
            body.append(_combine(d, "primary", "secondary" if sec else None))
        else:
            body = [_combine(d, "front_primary", "front_secondary" if sec else None)]
    lines += _main(body)
    return "\n".join(lines) + "\n"


def _phong_body(key: StateKey, d: Dialect) -> list[str]:
    body = ["vec3 V3 = eye_position.xyz / eye_position.w;",
            "vec3 n = normalize0(eye_normal);            // the interpolated normal, renormalised"]
    color = "vertex_color"
    if not key.two_side:
        faces = [emit.Face("front", key.front, +1, ("front",))]
    else:
        body += ["bool back_face = !gl_FrontFacing;",
                 "n = back_face ? -n : n;                     // two-sided lighting: a back face is lit with −n"]
        if key.front == key.back:
            faces = [emit.Face("face", key.front, +1, ("front", "back"))]     # and the back material
        else:   # the faces differ in structure: both are evaluated with this n, one is kept
            faces = [emit.Face("front", key.front, +1, ("front",)),
                     emit.Face("back", key.back, +1, ("back",))]
    body += [f"vec4 {f.name}_primary;" for f in faces]
    if key.separate_specular:
        body += [f"vec3 {f.name}_secondary;" for f in faces]
    body += emit.lighting(key, faces, color)
    sec = key.separate_specular
    if len(faces) == 2:
        body.append("vec4 primary = back_face ? back_primary : front_primary;")
        if sec:
            body.append("vec3 secondary = back_face ? back_secondary : front_secondary;")
        body.append(_combine(d, "primary", "secondary" if sec else None))
    else:
        name = faces[0].name
        body.append(_combine(d, f"{name}_primary", f"{name}_secondary" if sec else None))
    return body
