"""The built-in meshes: ``sphere``, ``torus``, ``cube``, ``plane`` and ``teapot``.

``builtin_mesh(name, **options)`` builds one; ``BUILTIN_OPTIONS[name]`` lists its options
and their defaults (None: derived from ``subdivisions``).  Every mesh is counter-clockwise
seen from outside (the side its normals point to), with exact analytic unit normals, in
object coordinates centred on the origin and about [-1, 1] in size:

* sphere: radius r, a UV sphere with its poles on the y axis and a triangle fan at each pole.
  Vertex (θ polar angle from +y, φ azimuth from +z towards +x):
  p = r (sin θ sin φ, cos θ, sin θ cos φ), n = p / r.  ``stacks`` rings of θ (default
  ``subdivisions``), ``slices`` steps of φ (default 2 · ``subdivisions``).  ``open_angle`` α
  (degrees) removes the cap θ < α around +y: the rings with θ > α are kept as they are and
  a rim ring is put at θ = α, so the inside of the bowl can be seen (two-sided lighting).
* torus: around the z axis, like glutSolidTorus: φ around the z axis, θ around the tube,
  p = (R + r cos θ)(cos φ, sin φ, 0) + r sin θ (0, 0, 1), n = (cos θ cos φ, cos θ sin φ, sin θ).
* cube: edge ``size``, 24 vertices (4 per face, flat normals), 12 triangles.
* plane: the square [-size/2, size/2]² in the xz plane (y = 0), normal +y, front face up.
* teapot: Newell's Utah teapot, see ``fflight.scene.teapot``.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import MeshError, did_you_mean
from .mesh import Mesh, _quads
from .teapot import teapot

__all__ = ["builtin_mesh", "BUILTIN_OPTIONS", "BUILTIN_MESHES", "sphere", "torus", "cube",
           "plane", "teapot"]

BUILTIN_OPTIONS: dict[str, dict[str, object]] = {
    "sphere": {"radius": 1.0, "subdivisions": 32, "stacks": None, "slices": None, "open_angle": 0.0},
    "torus": {"major_radius": 1.0, "minor_radius": 0.35, "subdivisions": 32,
              "major_segments": None, "minor_segments": None},
    "cube": {"size": 2.0},
    "plane": {"size": 2.0, "subdivisions": 1},
    "teapot": {"subdivisions": 10},
}
"""Each built-in's options and their defaults; None means 'derived from subdivisions'."""

BUILTIN_MESHES = tuple(BUILTIN_OPTIONS)

# (kind, low, high) for every option, per mesh where the ranges differ
_MAX = 4096
_RANGES = {
    "radius": ("length", 0, None), "major_radius": ("length", 0, None),
    "minor_radius": ("length", 0, None), "size": ("length", 0, None),
    "open_angle": ("angle", 0, 180),
    ("sphere", "subdivisions"): ("int", 2, _MAX // 2), "stacks": ("int", 2, _MAX),
    "slices": ("int", 3, _MAX),
    ("torus", "subdivisions"): ("int", 3, _MAX // 2), "major_segments": ("int", 3, _MAX),
    "minor_segments": ("int", 3, _MAX),
    ("plane", "subdivisions"): ("int", 1, _MAX), ("teapot", "subdivisions"): ("int", 1, 256),
}


def _check(mesh: str, key: str, value):
    """``value`` for option ``key`` of ``mesh``, checked; MeshError at mesh_options.<key>."""
    kind, lo, hi = _RANGES.get((mesh, key)) or _RANGES[key]
    path = f"mesh_options.{key}"
    if kind == "int":
        allowed = f"an integer in [{lo}, {hi}]"
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
            raise MeshError(path, value, allowed)
        return int(value)
    allowed = "a number > 0" if kind == "length" else f"an angle in degrees in [{lo}, {hi})"
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise MeshError(path, value, allowed)
    x = float(value)
    if not math.isfinite(x) or (x <= 0 if kind == "length" else not lo <= x < hi):
        raise MeshError(path, value, allowed)
    return x


def builtin_mesh(name: str, **options) -> Mesh:
    """The built-in mesh ``name`` with ``options`` (see ``BUILTIN_OPTIONS``).

    Raises MeshError at ``mesh`` for an unknown name, and at ``mesh_options.<key>`` for an
    unknown option (with a "did you mean"), a value of the wrong type or out of range.
    """
    options = check_options(name, options)
    return _BUILDERS[name](**options)


def check_options(name: str, options: dict) -> dict:
    """The options of built-in ``name``, checked (the errors of :func:`builtin_mesh`)."""
    if not isinstance(name, str) or name not in BUILTIN_OPTIONS:
        raise MeshError("mesh", name, "one of " + ", ".join(map(repr, BUILTIN_MESHES))
                        + " or a mesh file" + did_you_mean(str(name), BUILTIN_MESHES))
    known = BUILTIN_OPTIONS[name]
    kw = {}
    for key, value in options.items():
        if key not in known:
            raise MeshError(f"mesh_options.{key}", value,
                            f"an option of {name!r}: " + ", ".join(known) + did_you_mean(key, known))
        if value is not None or known[key] is not None:
            kw[key] = _check(name, key, value)
    return kw


def sphere(radius: float = 1.0, subdivisions: int = 32, stacks: int | None = None,
           slices: int | None = None, open_angle: float = 0.0) -> Mesh:
    """UV sphere (see the module docstring); 2 + (stacks-1)·slices vertices when closed."""
    stacks = subdivisions if stacks is None else stacks
    slices = 2 * subdivisions if slices is None else slices
    alpha = math.radians(open_angle)
    theta = np.arange(1, stacks) * (math.pi / stacks)           # the inner rings
    closed = alpha == 0.0
    if not closed:
        theta = np.concatenate([[alpha], theta[theta > alpha + 1e-9 * math.pi / stacks]])
    phi = np.arange(slices) * (2 * math.pi / slices)
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    rings = np.stack(np.broadcast_arrays(st * np.sin(phi), ct, st * np.cos(phi)), axis=-1)
    unit = [rings.reshape(-1, 3), [[0.0, -1.0, 0.0]]]
    if closed:
        unit.insert(0, [[0.0, 1.0, 0.0]])
    n = np.concatenate(unit).astype(np.float64)
    n_rings, top = len(theta), 1 if closed else 0
    bottom = len(n) - 1
    j = np.arange(slices)
    jn = (j + 1) % slices
    ring = lambda i: top + i * slices                           # noqa: E731 (first index of ring i)
    # quad (i, j), (i+1, j), (i+1, j+1), (i, j+1): θ then φ is counter-clockwise from outside
    i = np.arange(n_rings - 1)[:, None]
    quads = _quads(ring(i) + j, ring(i + 1) + j, ring(i + 1) + jn, ring(i) + jn)
    last = ring(n_rings - 1)
    tris = [quads, np.stack([last + j, np.full(slices, bottom), last + jn], -1)]
    if closed:
        tris.insert(0, np.stack([np.zeros(slices, np.int64), j + top, jn + top], -1))
    p = radius * n
    for x in (p, n):
        x.flags.writeable = False
    return Mesh(p, n, np.concatenate(tris), None, name="sphere")


def torus(major_radius: float = 1.0, minor_radius: float = 0.35, subdivisions: int = 32,
          major_segments: int | None = None, minor_segments: int | None = None) -> Mesh:
    """Torus around the z axis (see the module docstring): M·m vertices, 2·M·m triangles."""
    M = 2 * subdivisions if major_segments is None else major_segments
    m = subdivisions if minor_segments is None else minor_segments
    phi = (np.arange(M) * (2 * math.pi / M))[:, None]
    theta = (np.arange(m) * (2 * math.pi / m))[None, :]
    n = np.stack(np.broadcast_arrays(np.cos(theta) * np.cos(phi), np.cos(theta) * np.sin(phi),
                                     np.sin(theta)), axis=-1).reshape(-1, 3)
    centre = np.stack(np.broadcast_arrays(np.cos(phi), np.sin(phi), 0 * phi), -1)
    p = (major_radius * np.broadcast_to(centre, (M, m, 3))).reshape(-1, 3) + minor_radius * n
    # quad (φj, θi), (φj+1, θi), (φj+1, θi+1), (φj, θi+1): φ then θ is counter-clockwise outside
    J, I = np.arange(M)[:, None], np.arange(m)[None, :]
    faces = _quads(J * m + I, (J + 1) % M * m + I, (J + 1) % M * m + (I + 1) % m, J * m + (I + 1) % m)
    return Mesh(p, n, faces, None, name="torus")


def cube(size: float = 2.0) -> Mesh:
    """Axis-aligned cube of edge ``size``: faces +x, -x, +y, -y, +z, -z, 4 vertices each."""
    h = size / 2
    pos, nrm, faces = [], [], []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.roll(n, 1) if sign > 0 else np.roll(-n, 1)   # u × v = n
            v = np.cross(n, u)
            k = len(pos)
            pos += [h * (n - u - v), h * (n + u - v), h * (n + u + v), h * (n - u + v)]
            nrm += [n] * 4
            faces += [(k, k + 1, k + 2), (k, k + 2, k + 3)]
    return Mesh(np.array(pos), np.array(nrm), np.array(faces), None, name="cube")


def plane(size: float = 2.0, subdivisions: int = 1) -> Mesh:
    """The square [-size/2, size/2]² at y = 0, (k+1)² vertices, 2k² triangles, normal +y."""
    k = subdivisions
    t = np.linspace(-size / 2, size / 2, k + 1)
    x, z = np.meshgrid(t, t, indexing="ij")                     # vertex (i, j) = (x_i, z_j)
    p = np.stack([x.ravel(), np.zeros(x.size), z.ravel()], -1)
    n = np.broadcast_to([0.0, 1.0, 0.0], p.shape)
    i, j = np.arange(k)[:, None], np.arange(k)[None, :]
    # a → b is +z, a → d is +x, and z × x = y: counter-clockwise seen from +y
    faces = _quads(i * (k + 1) + j, i * (k + 1) + j + 1, (i + 1) * (k + 1) + j + 1, (i + 1) * (k + 1) + j)
    return Mesh(p, n, faces, None, name="plane")


_BUILDERS = {"sphere": sphere, "torus": torus, "cube": cube, "plane": plane, "teapot": teapot}
