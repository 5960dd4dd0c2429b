"""Per object: its mesh, carried to eye and clip space, and its vertices lit (GL's per-vertex work)."""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from ..lighting import ShadeResult, shade
from ..scene.document import BUILTIN_MESHES, RenderSettings, SceneObject
from ..state import Lighting
from ..transform import vertex_stage

__all__ = ["ObjectGeometry", "object_mesh", "scene_meshes", "prepare_object"]


@functools.lru_cache(maxsize=32)
def _cached_mesh(mesh: str, options: tuple, file: Optional[str], mtime: float):
    from ..scene.builtin import builtin_mesh
    from ..scene.mesh import load_mesh
    if file is None:
        return builtin_mesh(mesh, **dict(options))
    return load_mesh(file)


def object_mesh(obj: SceneObject, base_dir: Path):
    """The object's :class:`~fflight.scene.mesh.Mesh`: a built-in, or a file relative to
    ``base_dir`` (cached on name, options and the file's mtime)."""
    from ..errors import FflightError
    if obj.mesh in BUILTIN_MESHES:
        try:
            return _cached_mesh(obj.mesh, tuple(sorted(obj.mesh_options.items())), None, 0.0)
        except TypeError as e:  # unhashable option values
            from ..errors import MeshError
            raise MeshError("mesh_options", obj.mesh_options, f"options must be numbers: {e}") from None
        except FflightError:
            raise
    path = Path(base_dir) / obj.mesh
    try:
        mtime = os.stat(path).st_mtime
    except OSError:
        mtime = -1.0
    return _cached_mesh(obj.mesh, (), str(path), mtime)


def scene_meshes(scene, meshes=None) -> list:
    """One mesh per object: ``meshes`` when given, else loaded; a mesh error names the
    mesh file and the object (``objects[k]``)."""
    from ..errors import FflightError
    if meshes is not None:
        return list(meshes)
    out = []
    for k, obj in enumerate(scene.objects):
        try:
            out.append(object_mesh(obj, scene.base_dir))
        except FflightError as e:
            raise e.with_prefix(f"objects[{k}]") from None
    return out


@dataclass(frozen=True)
class ObjectGeometry:
    """One object after the per-vertex stages.

    ``eye`` (N, 4) and ``normal`` (N, 3) are eye space (after the normal matrix and
    GL_RESCALE_NORMAL / GL_NORMALIZE), ``clip`` (N, 4) is gl_Position, ``faces`` (T, 3).
    ``front``/``back`` are the lit colours (``None`` where not needed: phong shading, or no
    two-sided lighting); ``colors`` (N, 4) the vertex colours fed to colour material.
    """

    eye: np.ndarray
    normal: np.ndarray
    clip: np.ndarray
    faces: np.ndarray
    lighting: Lighting
    colors: Optional[np.ndarray]
    front: Optional[ShadeResult]
    back: Optional[ShadeResult]
    specular: str = "blinn"


def prepare_object(mesh, modelview: np.ndarray, projection: np.ndarray, lighting: Lighting,
                   settings: RenderSettings, shading: str, specular: str = "blinn") -> ObjectGeometry:
    """Transform and (for smooth and flat shading) light one mesh's vertices.

    ``lighting`` has its lights in eye coordinates already.  ``specular="phong"`` uses
    Phong's reflection-vector specular (not GL; the reference evaluates it).
    """
    eye, e32, n32, clip = vertex_stage(modelview, projection, mesh.positions, mesh.normals,
                                       normalize_=settings.normalize, rescale=settings.rescale_normal)
    colors = None
    if lighting.color_material is not None:
        # GL's current colour is (1, 1, 1, 1) when the mesh has no vertex colours
        colors = mesh.colors if mesh.colors is not None else np.ones((eye.shape[0], 4), np.float32)
    front = back = None
    if shading != "phong":
        # float32 in the kernel: far inside the 1/255 of the picture (the kernel agrees
        # with the float64 reference to 2e-5).
        front = shade(lighting, e32, n32, face="front", colors=colors, specular=specular)
        if lighting.light_model.two_side:
            back = shade(lighting, e32, n32, face="back", colors=colors, specular=specular)
    return ObjectGeometry(eye=eye, normal=n32, clip=clip, faces=np.asarray(mesh.faces, np.int64),
                          lighting=lighting, colors=colors, front=front, back=back, specular=specular)
