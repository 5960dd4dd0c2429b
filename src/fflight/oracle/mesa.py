"""Mesa as the oracle: the same lighting state set in a real GL, the lit colours read back.

Mesa (PyOpenGL on OSMesa, llvmpipe) runs GL's fixed-function lighting; feedback mode
(glRenderMode(GL_FEEDBACK), GL_3D_COLOR) hands back each vertex's lit, clamped primary
colour before rasterization, so the comparison is per vertex, in floats, with no
framebuffer quantization.

>>> from fflight.oracle import mesa
>>> if mesa.available():                                               # doctest: +SKIP
...     mesa.feedback_colors(fflight.Lighting(lights=[fflight.Light()]), [[0, 0, -1]], [[0, 0, 1]])
array([[0.84, 0.84, 0.84, 1.  ]])

How each colour is obtained:

* **front** colours: one GL_POINT per vertex; points always take the front colour.
* **back** colours: GL_LIGHT_MODEL_TWO_SIDE on, and per vertex a tiny *clockwise*
  triangle (back-facing under the default glFrontFace(GL_CCW)) whose first corner is the
  vertex itself and whose two others are nudged ~1e-4 pixel up and right in window space.
  Polygon feedback lists the corners' colours; the oracle takes the un-nudged corner's and
  checks from the window coordinates that the triangle really was clockwise.
* The primary only: GL_3D_COLOR has no secondary colour.  Under separate specular the
  secondary is (single-colour primary) − (separate-specular primary) where nothing clamps;
  see ``tests/test_conformance.py``.

Lighting happens in eye space, which the projection does not touch; but clipping drops
vertices, so each batch gets an orthographic box that holds all its vertices:
diag(1/S, 1/S, −1/S, ±1) with S = 2·max |V.xyz/V.w| + 1 (the −1 for w < 0 makes the
clip w positive).  The modelview is the identity, so light positions, spot directions,
vertices and normals are all taken as eye coordinates.

The answers are Mesa's, departures from the specification included: Mesa 22.3 ignores a
vertex's w in lighting, mishandles shininess 0 beside attenuation or beside a non-zero
shininess on the other face, and gets GL_BACK colour material wrong; ``MESA_BUGS`` in
``tests/test_conformance.py`` says exactly how.
"""

from __future__ import annotations

import ctypes
from typing import ClassVar, Optional

import numpy as np

from ..state import Light, Lighting
from ._gl import MesaUnavailable, load, load_error, shared_context

__all__ = ["MesaUnavailable", "available", "unavailable_reason", "MesaContext", "current",
           "apply_lighting", "feedback_colors"]

# Tokens and enums (GL 2.1); kept as ints so this module imports without OpenGL.
GL_POINT_TOKEN = 0x0701
GL_POLYGON_TOKEN = 0x0703
GL_3D_COLOR = 0x0602
GL_FEEDBACK, GL_RENDER = 0x1C01, 0x1C00
GL_POINTS, GL_TRIANGLES = 0x0000, 0x0004
GL_LIGHT0 = 0x4000
GL_FRONT, GL_BACK, GL_FRONT_AND_BACK = 0x0404, 0x0405, 0x0408
GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_POSITION = 0x1200, 0x1201, 0x1202, 0x1203
GL_SPOT_DIRECTION, GL_SPOT_EXPONENT, GL_SPOT_CUTOFF = 0x1204, 0x1205, 0x1206
GL_CONSTANT_ATTENUATION, GL_LINEAR_ATTENUATION, GL_QUADRATIC_ATTENUATION = 0x1207, 0x1208, 0x1209
GL_EMISSION, GL_SHININESS, GL_AMBIENT_AND_DIFFUSE = 0x1600, 0x1601, 0x1602
GL_LIGHT_MODEL_LOCAL_VIEWER, GL_LIGHT_MODEL_TWO_SIDE, GL_LIGHT_MODEL_AMBIENT = 0x0B51, 0x0B52, 0x0B53
GL_LIGHT_MODEL_COLOR_CONTROL = 0x81F8
GL_SINGLE_COLOR, GL_SEPARATE_SPECULAR_COLOR = 0x81F9, 0x81FA
GL_LIGHTING, GL_COLOR_MATERIAL, GL_NORMALIZE, GL_RESCALE_NORMAL = 0x0B50, 0x0B57, 0x0BA1, 0x803A
GL_CULL_FACE, GL_DEPTH_TEST, GL_FILL, GL_CCW, GL_SMOOTH = 0x0B44, 0x0B71, 0x1B02, 0x0901, 0x1D01
GL_MODELVIEW, GL_PROJECTION = 0x1700, 0x1701

_FACES = {"front": GL_FRONT, "back": GL_BACK, "front_and_back": GL_FRONT_AND_BACK}
_MODES = {"emission": GL_EMISSION, "ambient": GL_AMBIENT, "diffuse": GL_DIFFUSE,
          "specular": GL_SPECULAR, "ambient_and_diffuse": GL_AMBIENT_AND_DIFFUSE}

NUDGE = 1e-4
"""How far (pixels, window space) the two helper corners of a back-face triangle sit."""

BATCH = 4096
"""Vertices per glBegin/glEnd (and per feedback buffer)."""


def available() -> bool:
    """Whether PyOpenGL + OSMesa can make a context here (imports OpenGL on first call)."""
    return load_error() is None


def unavailable_reason() -> Optional[str]:
    """Why :func:`available` is false (``None`` when it is true)."""
    return load_error()


def _floats(values) -> ctypes.Array:
    values = [float(x) for x in values]
    return (ctypes.c_float * len(values))(*values)


class MesaContext:
    """An OSMesa RGBA context with a 24-bit depth buffer, made current on ``with``.

    The process has one OSMesa context (created the first time one is needed); each
    MesaContext is a colour buffer of ``width`` × ``height`` for it, and entering makes the
    pair current.  Re-entering, and reusing across tests, is cheap.  Leaving restores the
    MesaContext that was current before, if any.
    """

    _stack: ClassVar[list["MesaContext"]] = []

    def __init__(self, width: int = 64, height: int = 64):
        self.width, self.height = int(width), int(height)
        self._gl = load()
        self._ctx = shared_context()
        self._buffer = self._gl.arrays.GLubyteArray.zeros((self.height, self.width, 4))
        self._feedback: Optional[ctypes.Array] = None

    # -- context management -------------------------------------------------------------
    def make_current(self) -> "MesaContext":
        gl = self._gl
        if not gl.osmesa.OSMesaMakeCurrent(self._ctx, self._buffer, gl.GL.GL_UNSIGNED_BYTE,
                                           self.width, self.height):
            raise MesaUnavailable("OSMesaMakeCurrent failed")
        gl.raw10.glViewport(0, 0, self.width, self.height)
        return self

    def __enter__(self) -> "MesaContext":
        self.make_current()
        MesaContext._stack.append(self)
        return self

    def __exit__(self, *exc) -> None:
        MesaContext._stack.remove(self)
        if MesaContext._stack:
            MesaContext._stack[-1].make_current()

    # -- queries ------------------------------------------------------------------------
    @property
    def GL(self):
        """PyOpenGL's ``OpenGL.GL`` module, for drawing with this context yourself."""
        return self._gl.GL

    @property
    def renderer(self) -> str:
        """E.g. 'llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Compatibility Profile) Mesa 22.3.6'."""
        GL = self._gl.GL
        return f"{GL.glGetString(GL.GL_RENDERER).decode()} / {GL.glGetString(GL.GL_VERSION).decode()}"

    @property
    def max_lights(self) -> int:
        return int(self._gl.GL.glGetIntegerv(self._gl.GL.GL_MAX_LIGHTS))

    def check_error(self, where: str) -> None:
        err = self._gl.raw10.glGetError()
        if err:
            raise RuntimeError(f"Mesa oracle: GL error 0x{err:04X} after {where}")

    # -- state ----------------------------------------------------------------------------
    def apply_lighting(self, lighting: Lighting, *, two_side: Optional[bool] = None,
                       color_material: bool = True) -> None:
        """Set *every* light, material and light-model parameter from ``lighting``.

        GL state persists between calls, so nothing is left over from the last one: each
        GL_LIGHTi up to GL_MAX_LIGHTS gets all ten parameters (GL's initial values and
        disabled where ``lighting`` has no light i), both faces get all five material
        parameters (the back one from ``lighting.back``), and the light model all four.
        Positions and spot directions are given under an identity modelview, so they are
        eye coordinates.  ``two_side`` overrides the light model's (feedback of back faces
        needs it on); ``color_material=False`` leaves GL_COLOR_MATERIAL off even where
        ``lighting`` has one (there are no vertex colours to track).
        """
        r = self._gl.raw10
        lights = lighting.lights
        max_lights = self.max_lights
        if len(lights) > max_lights:
            raise ValueError(f"Mesa oracle: {len(lights)} lights, but GL_MAX_LIGHTS is {max_lights}")
        r.glMatrixMode(GL_MODELVIEW)
        r.glLoadIdentity()
        r.glEnable(GL_LIGHTING)
        for cap in (GL_NORMALIZE, GL_RESCALE_NORMAL, GL_CULL_FACE, GL_DEPTH_TEST, GL_COLOR_MATERIAL):
            r.glDisable(cap)
        r.glShadeModel(GL_SMOOTH)
        r.glFrontFace(GL_CCW)
        r.glPolygonMode(GL_FRONT_AND_BACK, GL_FILL)

        for i in range(max_lights):
            light = lights[i] if i < len(lights) else Light.initial(i)
            gl_light = GL_LIGHT0 + i
            for pname, value in ((GL_AMBIENT, light.ambient), (GL_DIFFUSE, light.diffuse),
                                 (GL_SPECULAR, light.specular), (GL_POSITION, light.position),
                                 (GL_SPOT_DIRECTION, light.spot_direction)):
                r.glLightfv(gl_light, pname, _floats(value))
            for pname, value in ((GL_SPOT_EXPONENT, light.spot_exponent),
                                 (GL_SPOT_CUTOFF, light.spot_cutoff),
                                 (GL_CONSTANT_ATTENUATION, light.constant_attenuation),
                                 (GL_LINEAR_ATTENUATION, light.linear_attenuation),
                                 (GL_QUADRATIC_ATTENUATION, light.quadratic_attenuation)):
                r.glLightf(gl_light, pname, float(value))
            (r.glEnable if i < len(lights) and light.enabled else r.glDisable)(gl_light)

        for face, material in ((GL_FRONT, lighting.material), (GL_BACK, lighting.back)):
            for pname, value in ((GL_AMBIENT, material.ambient), (GL_DIFFUSE, material.diffuse),
                                 (GL_SPECULAR, material.specular), (GL_EMISSION, material.emission)):
                r.glMaterialfv(face, pname, _floats(value))
            r.glMaterialf(face, GL_SHININESS, float(material.shininess))

        lm = lighting.light_model
        r.glLightModelfv(GL_LIGHT_MODEL_AMBIENT, _floats(lm.ambient))
        r.glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, int(lm.local_viewer))
        r.glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, int(lm.two_side if two_side is None else two_side))
        r.glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL,
                        GL_SEPARATE_SPECULAR_COLOR if lm.separate_specular else GL_SINGLE_COLOR)

        cm = lighting.color_material
        r.glColor4d(1.0, 1.0, 1.0, 1.0)
        if cm is None:
            r.glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE)   # GL's initial value
        else:
            r.glColorMaterial(_FACES[cm.face], _MODES[cm.mode])
            if color_material:
                # Enabling copies the current colour into the tracked material at once;
                # every vertex then sets its own with glColor.
                r.glEnable(GL_COLOR_MATERIAL)
        self.check_error("apply_lighting")

    # -- feedback ---------------------------------------------------------------------------
    def feedback_colors(self, lighting: Lighting, positions, normals, face: str = "front",
                        colors=None) -> np.ndarray:
        """(N, 4) float64: the lit primary colours Mesa gives N eye-space vertices.

        ``positions`` (N, 3) or (N, 4) (w ≠ 0, drawn with glVertex4d), ``normals`` (N, 3)
        (glNormal3d, used as given), ``colors`` (N, 3|4) or None (glColor4d, for
        GL_COLOR_MATERIAL; without colours colour material stays off, matching
        :func:`fflight.shade`, where the material then stands).  ``face='front'`` draws
        points; ``'back'`` turns on two-sided lighting and draws clockwise triangles.
        """
        if face not in ("front", "back"):
            raise ValueError(f"feedback_colors: face must be 'front' or 'back', not {face!r}")
        V = np.array(positions, dtype=np.float64, ndmin=2)
        if V.shape[1] == 3:
            V = np.concatenate([V, np.ones((len(V), 1))], axis=1)
        n = np.array(normals, dtype=np.float64, ndmin=2)
        if V.ndim != 2 or V.shape[1] != 4 or n.shape != (len(V), 3):
            raise ValueError(f"feedback_colors: positions (N, 3|4) and normals (N, 3), got {V.shape}, {n.shape}")
        C = None
        if colors is not None:
            C = np.array(colors, dtype=np.float64, ndmin=2)
            if C.shape[1] == 3:
                C = np.concatenate([C, np.ones((len(C), 1))], axis=1)
            if C.shape != (len(V), 4):
                raise ValueError(f"feedback_colors: colors must be (N, 3|4), got {C.shape}")
        if not (np.all(np.isfinite(V)) and np.all(np.isfinite(n)) and (C is None or np.all(np.isfinite(C)))):
            raise ValueError("feedback_colors: every value must be finite")
        if np.any(V[:, 3] == 0):
            raise ValueError("feedback_colors: a vertex needs w != 0")

        self.apply_lighting(lighting, two_side=True if face == "back" else None,
                            color_material=C is not None)
        out = np.empty((len(V), 4))
        for sign in (1.0, -1.0):
            rows = np.flatnonzero(np.sign(V[:, 3]) == sign)
            for start in range(0, len(rows), BATCH):
                idx = rows[start:start + BATCH]
                out[idx] = self._feedback_batch(V[idx], n[idx], None if C is None else C[idx],
                                                face, sign)
        return out

    def _projection(self, V: np.ndarray, sign: float) -> float:
        """Load an orthographic box holding every vertex of the batch; return its S."""
        S = 2.0 * float(np.max(np.abs(V[:, :3] / V[:, 3:4]))) + 1.0
        r = self._gl.raw10
        r.glMatrixMode(GL_PROJECTION)
        r.glLoadMatrixd((ctypes.c_double * 16)(1 / S, 0, 0, 0, 0, 1 / S, 0, 0, 0, 0, -1 / S, 0, 0, 0, 0, sign))
        r.glMatrixMode(GL_MODELVIEW)
        return S

    def _feedback_buffer(self, size: int) -> ctypes.Array:
        if self._feedback is None or len(self._feedback) < size:
            self._feedback = (ctypes.c_float * size)()
        return self._feedback

    def _feedback_batch(self, V, n, C, face, sign) -> np.ndarray:
        gl, r = self._gl, self._gl.raw10
        k = len(V)
        S = self._projection(V, sign)
        back = face == "back"
        per = 2 + 3 * 7 if back else 1 + 7
        buf = self._feedback_buffer(per * k + 16)
        r.glFeedbackBuffer(len(buf), GL_3D_COLOR, buf)
        r.glRenderMode(GL_FEEDBACK)
        glVertex4d, glNormal3d, glColor4d = r.glVertex4d, r.glNormal3d, r.glColor4d
        gl.GL.glBegin(GL_TRIANGLES if back else GL_POINTS)   # the wrapped one pauses error checks
        try:
            if back:
                # clip → window: x_w = (x_c/w_c + 1)·width/2, and x_c = x/S, |w_c| = |w|
                dx = NUDGE * 2.0 * S / self.width
                dy = NUDGE * 2.0 * S / self.height
                for (x, y, z, w), (nx, ny, nz), c in zip(V.tolist(), n.tolist(),
                                                         [None] * k if C is None else C.tolist()):
                    if c is not None:
                        glColor4d(*c)
                    glNormal3d(nx, ny, nz)
                    aw = abs(w)
                    glVertex4d(x, y, z, w)                  # the vertex itself
                    glVertex4d(x, y + dy * aw, z, w)        # up, then right: clockwise
                    glVertex4d(x + dx * aw, y, z, w)
            else:
                for (x, y, z, w), (nx, ny, nz), c in zip(V.tolist(), n.tolist(),
                                                         [None] * k if C is None else C.tolist()):
                    if c is not None:
                        glColor4d(*c)
                    glNormal3d(nx, ny, nz)
                    glVertex4d(x, y, z, w)
        finally:
            gl.GL.glEnd()
        count = r.glRenderMode(GL_RENDER)
        self.check_error("feedback")
        if count < 0:
            raise RuntimeError("Mesa oracle: feedback buffer overflow")
        data = np.frombuffer(buf, dtype=np.float32, count=count).astype(np.float64)
        if count != per * k:
            raise RuntimeError(f"Mesa oracle: feedback gave {count} values for {k} "
                               f"{'triangles' if back else 'points'} (expected {per * k}); "
                               "a vertex was clipped or a triangle culled")
        rec = data.reshape(k, per)
        if not back:
            if np.any(rec[:, 0] != GL_POINT_TOKEN):
                raise RuntimeError("Mesa oracle: unexpected token in point feedback")
            return rec[:, 4:8]
        if np.any(rec[:, 0] != GL_POLYGON_TOKEN) or np.any(rec[:, 1] != 3):
            raise RuntimeError("Mesa oracle: unexpected token in polygon feedback")
        corners = rec[:, 2:].reshape(k, 3, 7)            # x, y, z, r, g, b, a per corner
        xy = corners[:, :, :2]
        area = ((xy[:, 1, 0] - xy[:, 0, 0]) * (xy[:, 2, 1] - xy[:, 0, 1])
                - (xy[:, 2, 0] - xy[:, 0, 0]) * (xy[:, 1, 1] - xy[:, 0, 1]))
        if np.any(area >= 0):
            raise RuntimeError("Mesa oracle: a back-face triangle came back counter-clockwise")
        own = np.argmin(xy[:, :, 0] + xy[:, :, 1], axis=1)   # the un-nudged corner
        return corners[np.arange(k), own, 3:7]


def current() -> MesaContext:
    """The MesaContext in use: the innermost ``with`` one, else a default 64×64 one."""
    global _default
    if MesaContext._stack:
        return MesaContext._stack[-1]
    if _default is None:
        _default = MesaContext()
    return _default.make_current()


_default: Optional[MesaContext] = None


def apply_lighting(lighting: Lighting, **kw) -> None:
    """:meth:`MesaContext.apply_lighting` on :func:`current`."""
    current().apply_lighting(lighting, **kw)


def feedback_colors(lighting: Lighting, positions, normals, face: str = "front", colors=None) -> np.ndarray:
    """:meth:`MesaContext.feedback_colors` on :func:`current`: (N, 4) float64 lit primaries."""
    return current().feedback_colors(lighting, positions, normals, face=face, colors=colors)
