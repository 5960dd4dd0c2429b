"""The tutor's server-side state: the current scene, the meshes it may use, cached frames.

The server never reads a path taken from a request.  A scene posted by the page names its
meshes by string; each must be a built-in or a mesh the tutor already holds in memory (one
the user uploaded, or one of the scene given on the command line, read at start-up).  The
scene is then checked by :meth:`fflight.Scene.from_dict` with those objects' meshes stood
in for by a built-in, so the check itself touches no file either, and rendered with
``meshes=`` so nothing is loaded.

Every render-like request (render, explain) goes through :meth:`Workspace.frame`, which
caches the rasterised frame per (scene, shading) and runs fflight's numba kernels one call
at a time (a lock): concurrent requests for the same picture share one computation.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import tempfile
import threading
from collections import OrderedDict
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Optional

from ..errors import FflightError, MeshError, SceneError
from ..scene import Scene
from ..scene.builtin import BUILTIN_MESHES
from ..scene.mesh import MESH_EXTENSIONS, Mesh, load_mesh

__all__ = ["Workspace", "MAX_SCENE_BYTES", "MAX_MESH_BYTES", "MAX_MESH_VERTICES", "error_dict"]

MAX_SCENE_BYTES = 256 * 1024
"""The largest scene document (TOML or JSON) the tutor accepts."""

MAX_MESH_BYTES = 16 * 1024 * 1024
"""The largest mesh file the tutor accepts."""

MAX_MESH_VERTICES = 1_000_000
MAX_UPLOADS = 32
MAX_PIXELS = 2048 * 2048
"""The largest picture (width × height) the tutor draws: the page shows it at its own size."""

_SAFE = re.compile(r"[^A-Za-z0-9_.-]+")


def error_dict(e: Exception) -> dict[str, Any]:
    """An error as the API reports it: message, path, value, allowed, and GL's error name."""
    if isinstance(e, FflightError):
        allowed = e.allowed or e.detail or ""
        gl = "GL_INVALID_VALUE" if "GL_INVALID_VALUE" in str(e) else None
        return {"message": str(e), "path": e.path, "value": _jsonable(e.value), "allowed": allowed,
                "file": e.file, "gl_error": gl}
    return {"message": str(e), "path": "", "value": None, "allowed": "", "file": None, "gl_error": None}


def _jsonable(x):
    try:
        json.dumps(x, allow_nan=False)
        return x
    except (TypeError, ValueError):
        return repr(x)


def safe_mesh_name(filename: str) -> str:
    """A display name for an uploaded file: its last path part, with only [A-Za-z0-9_.-]."""
    base = re.split(r"[\\/]", str(filename or ""))[-1]
    base = _SAFE.sub("_", base).lstrip(".") or "mesh"
    stem, dot, ext = base.rpartition(".")
    if not dot or "." + ext.lower() not in MESH_EXTENSIONS:
        raise MeshError("", filename, "", detail=(
            f"unsupported mesh file {filename!r}; allowed: a file ending in " + ", ".join(MESH_EXTENSIONS)))
    return f"{stem[:64] or 'mesh'}.{ext.lower()}"


class Workspace:
    """The tutor's state, shared by every request (thread-safe)."""

    def __init__(self, scene: Scene, meshes: Optional[Mapping[str, Mesh]] = None):
        self._lock = threading.RLock()
        self._render_lock = threading.Lock()
        self._meshes: dict[str, Mesh] = dict(meshes or {})
        self._frames: OrderedDict = OrderedDict()
        self._tmp = tempfile.TemporaryDirectory(prefix="fflight-tutor-")
        self.name = scene.name
        self._scene = self.parse(scene.to_dict())

    # -- scenes ------------------------------------------------------------------------------
    def parse(self, doc: Any) -> Scene:
        """A scene document from a request, checked (SceneError / LightingError as fflight
        gives them), with every file mesh one the tutor holds."""
        if not isinstance(doc, Mapping):
            raise SceneError("", doc, "a scene is a table (a JSON object) of keys")
        doc = dict(doc)
        objects = doc.get("objects")
        files: dict[int, tuple[str, Any]] = {}
        if isinstance(objects, list):
            stand_ins = []
            for i, obj in enumerate(objects):
                if isinstance(obj, Mapping) and isinstance(obj.get("mesh"), str) and obj["mesh"] not in BUILTIN_MESHES:
                    name = obj["mesh"]
                    with self._lock:
                        known = name in self._meshes
                    if not known:
                        raise SceneError(f"objects[{i}].mesh", name, (
                            "a built-in mesh (" + ", ".join(BUILTIN_MESHES) + ") or a mesh file uploaded "
                            "to this tutor (" + ", ".join(MESH_EXTENSIONS) + "); the tutor never reads "
                            "files named in a request: upload the file first"))
                    options = obj.get("mesh_options", {})
                    if not isinstance(options, Mapping):
                        raise SceneError(f"objects[{i}].mesh_options", options, "expected a table of mesh options")
                    files[i] = (name, dict(options))
                    obj = {**obj, "mesh": "cube", "mesh_options": {}}
                stand_ins.append(obj)
            doc["objects"] = stand_ins
        scene = Scene.from_dict(doc, base_dir=self._tmp.name, name=self.name)
        r = scene.render
        if r.width * r.height > MAX_PIXELS:
            raise SceneError("render.width", r.width, "", detail=(
                f"the tutor draws at most {MAX_PIXELS} pixels (2048×2048); {r.width}×{r.height} is "
                f"{r.width * r.height}: use fflight render for larger pictures"))
        if files:
            objs = list(scene.objects)
            for i, (name, options) in files.items():
                objs[i] = dataclasses.replace(objs[i], mesh=name, mesh_options=options)
            scene = scene.replace(objects=tuple(objs))
        return scene

    @property
    def scene(self) -> Scene:
        with self._lock:
            return self._scene

    def set_scene(self, scene: Scene) -> None:
        with self._lock:
            self._scene = scene

    # -- meshes ------------------------------------------------------------------------------
    def mesh_names(self) -> list[str]:
        with self._lock:
            return sorted(self._meshes)

    def mesh(self, name: str, options: Optional[Mapping] = None) -> Mesh:
        """A built-in (with ``options``, checked) or a held mesh; MeshError otherwise."""
        from ..render.geometry import object_mesh
        from ..scene import SceneObject
        if name in BUILTIN_MESHES:
            from ..scene.builtin import check_options
            check_options(name, dict(options or {}))
            return object_mesh(SceneObject(mesh=name, mesh_options=dict(options or {})), Path(self._tmp.name))
        with self._lock:
            mesh = self._meshes.get(name)
        if mesh is None:
            raise MeshError("mesh", name, "a built-in (" + ", ".join(BUILTIN_MESHES) + ") or an uploaded mesh: "
                            + (", ".join(self.mesh_names()) or "none uploaded yet"))
        return mesh

    def meshes_of(self, scene: Scene) -> list[Mesh]:
        out = []
        for k, obj in enumerate(scene.objects):
            try:
                out.append(self.mesh(obj.mesh, obj.mesh_options))
            except FflightError as e:
                raise e.with_prefix(f"objects[{k}]") from None
        return out

    def add_mesh(self, filename: str, data: bytes) -> Mesh:
        """Check an uploaded mesh file as ``load_mesh`` checks files, and hold it under a
        safe name (a second file of the same name replaces the first)."""
        name = safe_mesh_name(filename)
        if len(data) > MAX_MESH_BYTES:
            raise MeshError("", len(data), "", file=name, detail=(
                f"the file is {len(data)} bytes; allowed: at most {MAX_MESH_BYTES} bytes"))
        if not data:
            raise MeshError("", 0, "", file=name, detail="the file is empty; allowed: a mesh file")
        digest = hashlib.sha256(data).hexdigest()[:16]
        path = Path(self._tmp.name) / f"upload-{digest}.{name.rsplit('.', 1)[1]}"   # our own name
        path.write_bytes(data)
        try:
            mesh = load_mesh(path)
        except FflightError as e:
            raise e.with_file(name) from None
        finally:
            path.unlink(missing_ok=True)
        if mesh.n_vertices > MAX_MESH_VERTICES:
            raise MeshError("", mesh.n_vertices, "", file=name, detail=(
                f"{mesh.n_vertices} vertices; allowed: at most {MAX_MESH_VERTICES}"))
        mesh = Mesh(mesh.positions, mesh.normals, mesh.faces, mesh.colors, name=name)
        with self._lock:
            if name not in self._meshes and len(self._meshes) >= MAX_UPLOADS:
                raise MeshError("", name, "", detail=f"the tutor holds {MAX_UPLOADS} meshes at most")
            self._meshes[name] = mesh
            self._frames.clear()
        return mesh

    # -- frames ------------------------------------------------------------------------------
    def _key(self, scene: Scene, shading: Optional[str]):
        doc = json.dumps(scene.to_dict(), sort_keys=True)
        ids = tuple(id(m) for m in self.meshes_of(scene))
        return (doc, shading or scene.render.shading, ids)

    def frame(self, scene: Scene, shading: Optional[str] = None):
        """(frame, image) of ``scene``: :func:`fflight.render.rasterize_scene`'s Frame and the
        rendered :class:`fflight.Image`, cached (a few) per scene and shading."""
        from ..render import render
        key = self._key(scene, shading)
        with self._lock:
            hit = self._frames.get(key)
            if hit is not None:
                self._frames.move_to_end(key)
                return hit
        with self._render_lock:             # one render at a time; a waiting twin finds the cache
            with self._lock:
                hit = self._frames.get(key)
            if hit is None:
                image = render(scene, shading=shading, meshes=self.meshes_of(scene))
                hit = (image.info["frame"], image)
                with self._lock:
                    self._frames[key] = hit
                    while len(self._frames) > 4:
                        self._frames.popitem(last=False)
        return hit

    def run_exclusive(self, fn, *args, **kw):
        """Run ``fn`` while no render runs (fflight's kernels are run one call at a time)."""
        with self._render_lock:
            return fn(*args, **kw)

    def close(self) -> None:
        self._tmp.cleanup()
