"""The GL backend: :func:`fflight.render`'s contract, drawn by a real GL with the generated shaders.

One standalone moderngl context per process (headless EGL first — Mesa's llvmpipe
without a GPU, the GPU's own driver where there is one — then the platform's default),
created on first use and cached with the reason when it cannot be made.  A frame is

    clear to the background, depth 1.0 → per object, in order: its generated program
    (GLSL 3.30, cached per key), its uniforms, its vertex buffers, one glDrawElements
    of GL_TRIANGLES → read back, top row first

with GL doing what the CPU renderer does: clipping, facing (glFrontFace), culling
(glCullFace), the depth test GL_LESS into a 24-bit depth buffer, perspective-correct
interpolation, flat shading from the last vertex (GL_LAST_VERTEX_CONVENTION).  The colour
buffer is RGBA8 (what a window would hold) or, for exact comparisons, RGBA32F.
"""

from __future__ import annotations

import contextlib
from typing import Callable, Optional

import numpy as np

from ..errors import FflightError, SceneError
from ..output import Image
from ..scene.document import MAX_VIEWPORT, SHADINGS, Scene
from .generate import ShaderCode, object_state, shader_code
from .key import state_key
from .uniforms import uniform_values

__all__ = ["GLUnavailable", "gl_available", "context", "current", "render_gl", "render_backend", "GLFrame",
           "FRAMEBUFFERS", "BACKENDS"]

FRAMEBUFFERS = {"rgba8": "f1", "rgba32f": "f4"}
"""Colour-buffer formats: name → moderngl dtype."""

GL_VERSION = "330"
"""The GLSL version the backend draws with (GL 3.3 core)."""


class GLUnavailable(FflightError, RuntimeError):
    """No OpenGL 3.3 context can be made here.  Both a :class:`fflight.FflightError` (so
    the CLI reports it as an error, not a traceback) and a ``RuntimeError``."""

    def __init__(self, reason: str):
        self.reason = reason
        super().__init__("backend", "gl", "", detail=(
            f"the GL backend needs an OpenGL 3.3 context, and none could be made here: {reason}. "
            "Use --backend cpu (fflight.render) instead."))


_ctx = None
_error: Optional[str] = None
_programs: dict = {}


def _create():
    try:
        import moderngl
    except ImportError as e:
        raise GLUnavailable(f"moderngl is not installed ({e}); pip install 'fflight[gl]'") from None
    errors = []
    for backend in ("egl", None):
        try:
            kw = {"backend": backend} if backend else {}
            return moderngl.create_standalone_context(require=330, **kw)
        except Exception as e:  # noqa: BLE001 - glcontext raises plain Exceptions
            errors.append(f"{backend or 'default'}: {type(e).__name__}: {e}")
    raise GLUnavailable("; ".join(errors) + " (headless: Debian/Ubuntu apt-get install libegl1 "
                        "libegl-mesa0 libgl1-mesa-dri gives Mesa's llvmpipe through EGL)")


def context():
    """The process's moderngl context (created on first use; GLUnavailable, with the reason,
    when it cannot be made — every time after the first failure too)."""
    global _ctx, _error
    if _ctx is not None:
        return _ctx
    if _error is not None:
        raise GLUnavailable(_error)
    try:
        _ctx = _create()
    except GLUnavailable as e:
        _error = e.reason
        raise
    return _ctx


_depth = 0


@contextlib.contextmanager
def current():
    """``with current() as ctx``: the context made current, and the caller's restored after.

    Nested uses do nothing more (moderngl's own ``with ctx`` keeps one previous context, so
    it must not nest)."""
    global _depth
    ctx = context()
    if _depth:
        yield ctx
        return
    _depth += 1
    try:
        with ctx:
            yield ctx
    finally:
        _depth -= 1


def gl_available() -> tuple[bool, str]:
    """(True, the renderer, e.g. 'llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa
    22.3.6'), or (False, why no context can be made)."""
    try:
        ctx = context()
    except GLUnavailable as e:
        return False, e.reason
    return True, f"{ctx.info['GL_RENDERER']} / {ctx.info['GL_VERSION']}"


def program(code: ShaderCode):
    """The linked moderngl program of ``code`` (cached per code object)."""
    prog = _programs.get(code)
    if prog is None:
        with current() as ctx:
            prog = ctx.program(vertex_shader=code.vertex, fragment_shader=code.fragment)
        _programs[code] = prog
    return prog


def set_uniforms(prog, values: dict) -> None:
    """Write every uniform of ``values`` that the linked program kept (as float32); the
    program's context must be current."""
    for name, value in values.items():
        member = prog.get(name, None)
        if member is not None:
            member.write(np.asarray(value, dtype=np.float32).tobytes())


def _check_size(name: str, value: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 1 <= value <= MAX_VIEWPORT:
        raise SceneError(f"render.{name}", value, f"allowed range is [1, {MAX_VIEWPORT}] (like GL_MAX_VIEWPORT_DIMS)")
    return int(value)


class GLFrame:
    """A scene uploaded to the GL context — programs, uniforms, buffers — ready to draw.

    ``draw()`` clears and draws every object (``finish()`` waits for GL); ``read()``
    returns the (H, W, 4) float32 picture, top row first; ``release()`` frees the buffers.
    Each makes the context current for its own duration (:func:`current`) and restores
    the caller's after.
    """

    def __init__(self, scene: Scene, *, width: Optional[int] = None, height: Optional[int] = None,
                 shading: Optional[str] = None, meshes=None, framebuffer: str = "rgba8"):
        settings = scene.render
        self.scene = scene
        self.width = _check_size("width", settings.width if width is None else width)
        self.height = _check_size("height", settings.height if height is None else height)
        self.shading = settings.shading if shading is None else shading
        if self.shading not in SHADINGS:
            raise SceneError("render.shading", self.shading, "allowed values are " + ", ".join(map(repr, SHADINGS)))
        if framebuffer not in FRAMEBUFFERS:
            raise ValueError(f"framebuffer {framebuffer!r}: allowed are " + ", ".join(FRAMEBUFFERS))
        self.dtype = FRAMEBUFFERS[framebuffer]
        self.ctx = context()
        with current():
            self._upload(scene, meshes)

    def _upload(self, scene: Scene, meshes) -> None:
        import moderngl

        from ..render.geometry import scene_meshes
        ctx, settings = self.ctx, scene.render
        meshes = scene_meshes(scene, meshes)
        size = (self.width, self.height)
        self._color = ctx.renderbuffer(size, 4, dtype=self.dtype)
        self._depth = ctx.depth_renderbuffer(size)
        self.fbo = ctx.framebuffer(color_attachments=[self._color], depth_attachment=self._depth)
        self._buffers, self.draws = [], []
        aspect = self.width / self.height
        for k, obj in enumerate(scene.objects):
            mesh = meshes[k]
            lighting, modelview, projection = object_state(scene, k, aspect=aspect)
            key = state_key(lighting, normalize=settings.normalize, rescale_normal=settings.rescale_normal)
            prog = program(shader_code(key, self.shading, GL_VERSION))
            values = uniform_values(key, lighting, modelview=modelview, projection=projection)
            arrays = [("position", np.asarray(mesh.positions, np.float32), "3f"),
                      ("normal", np.asarray(mesh.normals, np.float32), "3f")]
            if key.uses_color:
                # GL's current colour is (1, 1, 1, 1) when the mesh has no vertex colours
                colors = mesh.colors if mesh.colors is not None else np.ones((len(mesh.positions), 4))
                arrays.append(("color", np.asarray(colors, np.float32), "4f"))
            content = []
            for name, data, fmt in arrays:
                if prog.get(name, None) is None:
                    continue                              # optimised away by the linker
                buf = ctx.buffer(np.ascontiguousarray(data).tobytes())
                self._buffers.append(buf)
                content.append((buf, fmt, name))
            faces = np.ascontiguousarray(mesh.faces, dtype=np.uint32)
            if faces.size == 0:
                continue
            ibo = ctx.buffer(faces.tobytes())
            self._buffers.append(ibo)
            vao = ctx.vertex_array(prog, content, index_buffer=ibo, index_element_size=4,
                                   mode=moderngl.TRIANGLES)
            self.draws.append((prog, values, vao))

    def draw(self) -> None:
        """Clear to the background (depth 1.0) and draw every object in order."""
        with current():
            self._draw()

    def _draw(self) -> None:
        import moderngl
        ctx, settings = self.ctx, self.scene.render
        self.fbo.use()
        ctx.viewport = (0, 0, self.width, self.height)
        self.fbo.clear(*settings.background, depth=1.0)
        ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION
        ctx.front_face = settings.front_face
        flags = moderngl.NOTHING
        if settings.depth_test:
            flags |= moderngl.DEPTH_TEST
            ctx.depth_func = "<"
        if settings.cull_face != "none":
            flags |= moderngl.CULL_FACE
            ctx.cull_face = settings.cull_face
        ctx.enable_only(flags)
        for prog, values, vao in self.draws:
            set_uniforms(prog, values)
            vao.render()

    def finish(self) -> None:
        """Wait until GL has drawn everything (glFinish)."""
        with current():
            self.ctx.finish()

    def read(self) -> np.ndarray:
        """(H, W, 4) float32 in [0, 1], top row first."""
        with current():
            data = self.fbo.read(components=4, dtype=self.dtype)
        if self.dtype == "f1":
            rgba = np.frombuffer(data, np.uint8).reshape(self.height, self.width, 4).astype(np.float32) / 255.0
        else:
            rgba = np.frombuffer(data, np.float32).reshape(self.height, self.width, 4)
        return rgba[::-1].copy()

    def release(self) -> None:
        with current():
            for _, _, vao in self.draws:
                vao.release()
            for obj in [*self._buffers, self.fbo, self._color, self._depth]:
                obj.release()
        self.draws, self._buffers = [], []


def render_gl(scene: Scene, *, width: Optional[int] = None, height: Optional[int] = None,
              shading: Optional[str] = None, meshes=None, framebuffer: str = "rgba8",
              progress: Optional[Callable[[str], None]] = None) -> Image:
    """Render ``scene`` with the generated shaders in a GL context.

    Same contract as :func:`fflight.render`: ``width``, ``height`` and ``shading`` override
    the scene's ``[render]`` values, ``meshes`` (one per object) skips loading them,
    ``progress`` is called with a short message per step; returns an
    :class:`~fflight.Image` whose ``rgba`` is (H, W, 4) float32, top row first.
    ``framebuffer`` is 'rgba8' (the default: 8-bit, as a window) or 'rgba32f'.  Raises
    :class:`GLUnavailable` when no context can be made.
    """
    step = progress or (lambda _msg: None)
    step("uploading to GL")
    frame = GLFrame(scene, width=width, height=height, shading=shading, meshes=meshes,
                    framebuffer=framebuffer)
    try:
        step("drawing with GL")
        frame.draw()
        rgba = frame.read()
    finally:
        frame.release()
    return Image(rgba=rgba, alpha=scene.render.background[3] < 1.0, info={"backend": "gl"})


BACKENDS = ("auto", "gl", "cpu")


def render_backend(scene: Scene, backend: str = "auto", **kw) -> Image:
    """``fflight render --backend``: 'gl' (:func:`render_gl`; GLUnavailable when no context
    can be made), 'cpu' (:func:`fflight.render`) or 'auto' (gl where a context can be
    made, else cpu).  ``kw`` are those of :func:`fflight.render` (width, height, shading,
    meshes, progress)."""
    if backend not in BACKENDS:
        raise ValueError(f"backend {backend!r}: allowed are " + ", ".join(map(repr, BACKENDS)))
    if backend == "gl" or (backend == "auto" and gl_available()[0]):
        return render_gl(scene, **kw)
    from ..render import render
    return render(scene, **kw)
