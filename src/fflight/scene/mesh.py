"""Triangle meshes: the ``Mesh`` record, smooth normals, and mesh files (scene-format.md, Meshes).

A ``Mesh`` holds object-space vertex arrays exactly as they will be fed to the vertex stage:

* ``positions`` (N, 3) float64, ``normals`` (N, 3) float64 (not necessarily unit: a file's
  normals are used exactly as given, as glNormal would pass them on),
* ``faces`` (T, 3) int64 vertex indices, counter-clockwise = front (glFrontFace(GL_CCW)),
* ``colors`` (N, 4) float32 RGBA in [0, 1] (the glColor per vertex, for color_material) or None.

``load_mesh`` reads .obj, .ply, .stl, .off and .glb files.  The format says a file's vertex
order, triangle order and winding are kept, polygons are fanned from their first vertex, file
normals are used exactly, and colours feed color_material.  trimesh (5.2, ``process=False``)
does not do that for every format, so:

* OBJ, PLY, OFF are parsed here (``_read_obj``, ``_read_ply``, ``_read_off``).  With trimesh,
  OBJ loses unreferenced vertices, is also split on texture coordinates, and its vertex colours
  are quantised to 8 bits; PLY and OFF get their triangles put before their quads, quads fanned
  from another vertex (which changes GL_FLAT's provoking vertex), float colours quantised, and
  OFF colours dropped.
* STL goes through ``trimesh.load(..., process=False)``: three unshared vertices per facet in
  file order.  STL has facet normals only, so vertex normals are computed (each vertex then
  gets its own facet's geometric normal).
* GLB goes through ``trimesh.exchange.gltf.load_glb``, which gives the accessors' raw arrays
  (NORMAL exactly; COLOR_0 unquantised).  Triangle primitives are concatenated in file order
  (meshes, then primitives), each placed by the world transform of every node that uses it;
  points and lines are skipped.

Where a file has no normals they are ``smooth_normals``: the area-weighted average of the
adjacent faces' normals.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MeshError
from . import meshfile
from .normals import smooth_normals

__all__ = ["Mesh", "load_mesh", "smooth_normals", "MESH_EXTENSIONS"]

MESH_EXTENSIONS = (".obj", ".ply", ".stl", ".off", ".glb")
"""The mesh file types ``load_mesh`` reads (case-insensitive)."""


@dataclass(frozen=True, eq=False, repr=False)
class Mesh:
    """A triangle mesh in object coordinates.

    Attributes
    ----------
    positions : (N, 3) float64
    normals : (N, 3) float64, one per vertex (as given; GL_NORMALIZE decides about unit length)
    faces : (T, 3) int64, indices into the vertex arrays, counter-clockwise = front
    colors : (N, 4) float32 RGBA in [0, 1], or None
    name : str, the built-in's name or the file it came from; errors name it as the file

    The arrays are converted to these dtypes and made read-only: copied, unless an array is
    already read-only, C-contiguous and of the right dtype (then it is used as it is).  Degenerate
    (zero-area) triangles are allowed; the rasterizer skips them.
    """

    positions: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    colors: np.ndarray | None = None
    name: str = "mesh"

    def __post_init__(self):
        name = str(self.name)
        object.__setattr__(self, "name", name)
        pos = _array(self.positions, "positions", np.float64, 3, name)
        nrm = _array(self.normals, "normals", np.float64, 3, name)
        n = len(pos)
        if len(nrm) != n:
            raise MeshError("normals", nrm.shape, f"one normal per vertex: shape ({n}, 3)", file=name)
        faces = _array(self.faces, "faces", np.int64, 3, name)
        if len(faces) and (faces.min() < 0 or faces.max() >= n):
            bad = int(faces.min() if faces.min() < 0 else faces.max())
            raise MeshError("faces", bad, f"vertex indices in 0..{n - 1}", file=name,
                            detail=f"vertex index {bad} is out of range; allowed: 0..{n - 1}")
        colors = self.colors
        if colors is not None:
            colors = _array(colors, "colors", np.float32, 4, name)
            if len(colors) != n:
                raise MeshError("colors", colors.shape, f"one RGBA colour per vertex: shape ({n}, 4)",
                                file=name)
            if colors.size and (colors.min() < 0 or colors.max() > 1):
                raise MeshError("colors", float(colors.min() if colors.min() < 0 else colors.max()),
                                "colour components in [0, 1]", file=name)
        for key, a in (("positions", pos), ("normals", nrm), ("faces", faces), ("colors", colors)):
            if a is not None:
                a.flags.writeable = False
                object.__setattr__(self, key, a)

    @property
    def n_vertices(self) -> int:
        return len(self.positions)

    @property
    def n_faces(self) -> int:
        return len(self.faces)

    def __repr__(self) -> str:
        c = "" if self.colors is None else ", colors"
        return f"Mesh({self.name!r}, {self.n_vertices} vertices, {self.n_faces} triangles{c})"


def _array(a, key: str, dtype, width: int, name: str) -> np.ndarray:
    """``a`` as a C-contiguous (K, width) copy of ``dtype``, or a MeshError naming ``name``."""
    allowed = (f"an (N, {width}) array of integers" if dtype is np.int64
               else f"an (N, {width}) array of finite numbers ({np.dtype(dtype).name})")
    try:
        arr = np.asarray(a)
    except Exception:
        raise MeshError(key, type(a).__name__, allowed, file=name) from None
    kind_ok = arr.dtype.kind in "iu" if dtype is np.int64 else arr.dtype.kind in "fiu"
    if arr.size == 0 and arr.dtype.kind in "fiub":          # empty lists come as float64
        arr = arr.reshape(0, width) if arr.ndim < 2 else arr
        kind_ok = True
    if not kind_ok or arr.ndim != 2 or arr.shape[1] != width:
        raise MeshError(key, f"{arr.dtype} array of shape {arr.shape}", allowed, file=name)
    if arr.flags.writeable or arr.dtype != dtype or not arr.flags.c_contiguous:
        arr = np.array(arr, dtype=dtype, order="C", copy=True)
    if arr.dtype.kind == "f" and not np.isfinite(arr).all():
        row = int(np.flatnonzero(~np.isfinite(arr).all(axis=1))[0])
        raise MeshError(key, arr[row].tolist(), "finite numbers (no NaN or inf) in every row",
                        file=name, detail=f"row {row} is {arr[row].tolist()}: NaN or inf; "
                        "allowed: finite numbers")
    return arr


def _quads(a, b, c, d) -> np.ndarray:
    """Quads a, b, c, d (index arrays of one shape, counter-clockwise) as triangles (a, b, c),
    (a, c, d): (2·size, 3) int64, read-only, in the arrays' order."""
    a, b, c, d = np.broadcast_arrays(a, b, c, d)
    out = np.empty(a.shape + (2, 3), dtype=np.int64)
    out[..., 0, 0] = out[..., 1, 0] = a
    out[..., 0, 1], out[..., 0, 2] = b, c
    out[..., 1, 1], out[..., 1, 2] = c, d
    out = out.reshape(-1, 3)
    out.flags.writeable = False
    return out


def load_mesh(path: str | os.PathLike) -> Mesh:
    """Read a mesh file (.obj, .ply, .stl, .off, .glb) into a ``Mesh`` named ``str(path)``.

    Raises ``MeshError`` naming the file for a missing file, an unsupported extension, a file
    that cannot be parsed, indices out of range, NaN or infinite numbers, or no faces.
    """
    file = str(path)
    ext = Path(file).suffix.lower()
    if ext not in MESH_EXTENSIONS:
        raise meshfile.mesh_error(file, f"unsupported mesh file type {ext or '(none)'!r}",
                   "a file ending in " + ", ".join(MESH_EXTENSIONS), value=ext)
    p = Path(file)
    if not p.is_file():
        what = "is a directory, not a file" if p.is_dir() else "file not found"
        raise meshfile.mesh_error(file, what, "an existing " + ext + " file", value=file)
    try:
        data = p.read_bytes()
        if ext == ".obj":
            arrays = meshfile.read_obj(data.decode("utf-8", "replace"), file)
        elif ext == ".ply":
            arrays = meshfile.read_ply(data, file)
        elif ext == ".off":
            arrays = meshfile.read_off(data.decode("utf-8", "replace"), file)
        elif ext == ".stl":
            arrays = meshfile.read_stl(data, p)
        else:
            arrays = meshfile.read_glb(data, file)
    except MeshError:
        raise
    except Exception as e:                     # parser failures of any kind
        raise meshfile.mesh_error(file, f"cannot parse the {ext} file ({type(e).__name__}: {e})",
                   f"a valid {ext} mesh file") from e
    positions, normals, faces, colors = arrays
    positions = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(faces) == 0:
        raise meshfile.mesh_error(file, "the file has no faces", "at least one triangle (or polygon)", value=0)
    if faces.min() < 0 or faces.max() >= len(positions):
        bad = int(faces.min() if faces.min() < 0 else faces.max())
        raise meshfile.mesh_error(file, f"vertex index {bad} is out of range",
                   f"0..{len(positions) - 1} (the file has {len(positions)} vertices)", value=bad)
    if not np.isfinite(positions).all():
        row = int(np.flatnonzero(~np.isfinite(positions).all(axis=1))[0])
        raise meshfile.mesh_error(file, f"vertex {row} has NaN or infinite coordinates {positions[row].tolist()}",
                   "finite numbers", value=positions[row].tolist())
    if normals is None:
        normals = smooth_normals(positions, faces)
    return Mesh(positions, normals, faces, colors, name=file)
