"""Mesa's own fixed-function pipeline drawing a whole scene: the image oracle.

The calls are those of a GL 1.x program: glViewport, glClearColor, the projection by
glLoadMatrix (the gluPerspective / glFrustum / glOrtho matrix), the gluLookAt matrix, glLight
for world-space lights *after* the view matrix (eye-space lights under the identity), then
per object glMultMatrix(T·R·S), glMaterial, glShadeModel, glFrontFace, glCullFace,
GL_DEPTH_TEST with GL_LESS, GL_NORMALIZE / GL_RESCALE_NORMAL, GL_COLOR_MATERIAL, and
glDrawElements with vertex, normal (and colour) arrays.  glReadPixels reads the result.
Phong shading is not fixed-function and is not drawn here.
"""

from __future__ import annotations

import ctypes
from typing import Optional

import numpy as np

from ..scene.document import Scene
from ..state import Lighting
from . import mesa
from .mesa import (GL_BACK, GL_COLOR_MATERIAL, GL_CULL_FACE, GL_DEPTH_TEST, GL_FRONT, GL_FRONT_AND_BACK,
                   GL_LIGHT0, GL_MODELVIEW, GL_NORMALIZE, GL_POSITION, GL_PROJECTION, GL_RESCALE_NORMAL,
                   GL_SMOOTH, GL_SPOT_DIRECTION, GL_TRIANGLES, MesaContext)

__all__ = ["render_fixed_function", "FixedFunctionScene"]

GL_FLAT, GL_CW, GL_CCW, GL_LESS = 0x1D00, 0x0900, 0x0901, 0x0201
GL_COLOR_BUFFER_BIT, GL_DEPTH_BUFFER_BIT = 0x4000, 0x0100
GL_VERTEX_ARRAY, GL_NORMAL_ARRAY, GL_COLOR_ARRAY = 0x8074, 0x8075, 0x8076
GL_FLOAT, GL_DOUBLE, GL_UNSIGNED_INT, GL_UNSIGNED_BYTE, GL_RGBA = 0x1406, 0x140A, 0x1405, 0x1401, 0x1908
_CULL = {"back": GL_BACK, "front": GL_FRONT, "front_and_back": GL_FRONT_AND_BACK}


def _matrix(m: np.ndarray) -> ctypes.Array:
    """A (4, 4) matrix in GL's column-major order."""
    return (ctypes.c_double * 16)(*np.asarray(m, dtype=np.float64).T.ravel().tolist())


class FixedFunctionScene:
    """A scene prepared for repeated drawing by Mesa (meshes as contiguous arrays)."""

    def __init__(self, scene: Scene, width: int, height: int, meshes, *, dtype=np.float32):
        self.scene, self.width, self.height = scene, int(width), int(height)
        self.arrays = []
        for mesh in meshes:
            colors = None if mesh.colors is None else np.ascontiguousarray(mesh.colors, np.float32)
            self.arrays.append((np.ascontiguousarray(mesh.positions, dtype),
                                np.ascontiguousarray(mesh.normals, dtype),
                                colors, np.ascontiguousarray(mesh.faces, np.uint32)))
        self.context = MesaContext(self.width, self.height)

    def draw(self, shading: Optional[str] = None) -> None:
        """Clear and draw every object; returns after glFinish."""
        gl = mesa.load()
        r = gl.raw10
        s = self.scene
        shading = shading or s.render.shading
        if shading == "phong":
            raise ValueError("Mesa's fixed-function pipeline has no per-fragment (phong) shading")
        self.context.make_current()
        r.glViewport(0, 0, self.width, self.height)
        r.glClearColor(*[float(c) for c in s.render.background])
        r.glClearDepth(1.0)
        r.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
        view = s.camera.view_matrix()
        gltype = None
        for k, obj in enumerate(s.objects):
            lighting: Lighting = s.lighting(k)
            # materials, light model, colours and every light's other parameters
            self.context.apply_lighting(lighting, color_material=True)
            r.glMatrixMode(GL_PROJECTION)
            r.glLoadMatrixd(_matrix(s.camera.projection_matrix(self.width / self.height)))
            r.glMatrixMode(GL_MODELVIEW)
            for i, light in enumerate(lighting.lights):       # glLight after gluLookAt
                r.glLoadMatrixd(_matrix(view if light.space == "world" else np.eye(4)))
                r.glLightfv(GL_LIGHT0 + i, GL_POSITION, mesa._floats(light.position))
                r.glLightfv(GL_LIGHT0 + i, GL_SPOT_DIRECTION, mesa._floats(light.spot_direction))
            r.glLoadMatrixd(_matrix(view))
            r.glMultMatrixd(_matrix(obj.model_matrix()))
            r.glShadeModel(GL_FLAT if shading == "flat" else GL_SMOOTH)
            r.glFrontFace(GL_CW if s.render.front_face == "cw" else GL_CCW)
            if s.render.cull_face == "none":
                r.glDisable(GL_CULL_FACE)
            else:
                r.glEnable(GL_CULL_FACE)
                r.glCullFace(_CULL[s.render.cull_face])
            if s.render.depth_test:
                r.glEnable(GL_DEPTH_TEST)
                r.glDepthFunc(GL_LESS)
            else:
                r.glDisable(GL_DEPTH_TEST)
            (r.glEnable if s.render.normalize else r.glDisable)(GL_NORMALIZE)
            (r.glEnable if s.render.rescale_normal else r.glDisable)(GL_RESCALE_NORMAL)
            pos, nrm, col, faces = self.arrays[k]
            gltype = GL_DOUBLE if pos.dtype == np.float64 else GL_FLOAT
            r11 = gl.raw11
            r11.glEnableClientState(GL_VERTEX_ARRAY)
            r11.glEnableClientState(GL_NORMAL_ARRAY)
            r11.glVertexPointer(3, gltype, 0, pos.ctypes.data_as(ctypes.c_void_p))
            r11.glNormalPointer(gltype, 0, nrm.ctypes.data_as(ctypes.c_void_p))
            if lighting.color_material is not None:
                if col is None:
                    # GL's current colour (1, 1, 1, 1) stands in for the material.  Mesa 22.3
                    # keeps the material colours when only glColor set it, so pass it as an
                    # array: the same GL state, spelled so that Mesa follows it.
                    col = np.ones((pos.shape[0], 4), np.float32)
                    self.arrays[k] = (pos, nrm, col, faces)
                r11.glEnableClientState(GL_COLOR_ARRAY)
                r11.glColorPointer(4, GL_FLOAT, 0, col.ctypes.data_as(ctypes.c_void_p))
            else:
                r11.glDisableClientState(GL_COLOR_ARRAY)
                r.glColor4d(1.0, 1.0, 1.0, 1.0)
            r11.glDrawElements(GL_TRIANGLES, faces.size, GL_UNSIGNED_INT, faces.ctypes.data_as(ctypes.c_void_p))
            r11.glDisableClientState(GL_COLOR_ARRAY)
            r.glDisable(GL_COLOR_MATERIAL)
        r.glFinish()
        self.context.check_error("draw")

    def read(self) -> np.ndarray:
        """(H, W, 4) float32 in [0, 1], top row first (glReadPixels, GL_RGBA/GL_UNSIGNED_BYTE)."""
        gl = mesa.load()
        self.context.make_current()
        buf = np.empty((self.height, self.width, 4), np.uint8)
        gl.raw10.glReadPixels(0, 0, self.width, self.height, GL_RGBA, GL_UNSIGNED_BYTE,
                              buf.ctypes.data_as(ctypes.c_void_p))
        return (buf[::-1].astype(np.float32) / 255.0)


def render_fixed_function(scene: Scene, *, width: Optional[int] = None, height: Optional[int] = None,
                          shading: Optional[str] = None, meshes=None) -> np.ndarray:
    """(H, W, 4) float32: ``scene`` drawn by Mesa's fixed-function pipeline, top row first."""
    from ..render.geometry import scene_meshes
    W = scene.render.width if width is None else width
    H = scene.render.height if height is None else height
    meshes = scene_meshes(scene, meshes)
    ff = FixedFunctionScene(scene, W, H, meshes, dtype=np.float64)
    ff.draw(shading)
    return ff.read()
