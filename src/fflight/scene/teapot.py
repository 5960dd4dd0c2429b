"""The Utah teapot, tessellated from Martin Newell's 32 bicubic Bézier patches (306 points).

The patch data (public domain, 1975) is ``data/teapot.txt`` in the classic "teaset" layout.
Each patch, with control points P_ij (i, j = 0..3, row-major in the file), is

    S(u, v) = Σ_i Σ_j B_i(u) B_j(v) P_ij,      B_i = the cubic Bernstein polynomials,

sampled on an (n+1) × (n+1) grid, u, v = 0, 1/n, .., 1 (n = ``subdivisions``).  The normal is
the analytic S_v × S_u (this order points out of the teapot for every patch of the data).
Where a whole patch edge collapses into one point (the lid's knob top, the bottom's centre)
one partial derivative vanishes, and the normal there is its limit from inside the patch:
at u = u0 with S_v ≡ 0, S_v ≈ (u - u0) S_uv, so n ∝ sign(u - u0) · S_uv × S_u (and likewise
in v); any normal still zero takes the patch's mean normal.  Triangles that collapse with
the edge are left out; nothing is welded (each patch keeps its own vertices).

Orientation and size, the same placement as glutSolidTeapot (GLUT rotates by 270° about x
and shifts by -1.5 in z), scaled to about [-1, 1]:

    p = (x, z - 1.5, -y) / 3.5          for the data's point (x, y, z) (z up),
    n = normalize(nx, nz, -ny)

so +y is up, the spout points to +x, the handle to -x, and the body's axis is the y axis;
the teapot spans x in [-0.857, 0.981], y in [-0.429, 0.471], z in [-0.571, 0.571].
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

import numpy as np

from .mesh import Mesh, _quads

__all__ = ["teapot", "teapot_patches", "TEAPOT_SCALE", "TEAPOT_OFFSET"]

TEAPOT_SCALE = 1 / 3.5
"""Uniform scale applied after the rotation and the offset."""
TEAPOT_OFFSET = 1.5
"""Subtracted from the data's z (its height) before the rotation, as in GLUT."""


@lru_cache(maxsize=1)
def teapot_patches() -> np.ndarray:
    """The 32 patches' control points, (32, 4, 4, 3) float64, in the data's z-up frame."""
    text = (resources.files(__package__) / "data" / "teapot.txt").read_text(encoding="ascii")
    lines = [l.strip() for l in text.splitlines() if l.strip() and not l.startswith("#")]
    n_patches = int(lines[0])
    index = np.array([[int(t) for t in l.split(",")] for l in lines[1:1 + n_patches]])
    n_points = int(lines[1 + n_patches])
    rows = lines[2 + n_patches:2 + n_patches + n_points]
    points = np.array([[float(t) for t in l.split(",")] for l in rows])
    if index.shape != (32, 16) or points.shape != (306, 3) or index.min() != 1 or index.max() != 306:
        raise RuntimeError("fflight's teapot data is damaged")            # pragma: no cover
    out = points[index - 1].reshape(32, 4, 4, 3)
    out.flags.writeable = False
    return out


def _bernstein(t: np.ndarray):
    """B_i(t) and B_i'(t), each (len(t), 4)."""
    s = 1 - t
    b = np.stack([s ** 3, 3 * s * s * t, 3 * s * t * t, t ** 3], axis=-1)
    db = np.stack([-3 * s * s, 3 * s * s - 6 * s * t, 6 * s * t - 3 * t * t, 3 * t * t], axis=-1)
    return b, db


def teapot(subdivisions: int = 10) -> Mesh:
    """The Utah teapot, 32·(n+1)² vertices and 64·n² - 8·n triangles for n = subdivisions."""
    n = subdivisions
    cp = teapot_patches()                                         # (32, 4, 4, 3)
    t = np.linspace(0.0, 1.0, n + 1)
    b, db = _bernstein(t)
    S = np.einsum("ui,vj,pijc->puvc", b, b, cp)                   # (32, n+1, n+1, 3)
    Su = np.einsum("ui,vj,pijc->puvc", db, b, cp)
    Sv = np.einsum("ui,vj,pijc->puvc", b, db, cp)
    Suv = np.einsum("ui,vj,pijc->puvc", db, db, cp)
    N = np.cross(Sv, Su)
    lim_u, lim_v = np.cross(Suv, Su), np.cross(Sv, Suv)
    for p in range(32):                  # edges whose four control points are one point
        for k, (row, sign) in enumerate(((0, 1.0), (n, -1.0))):
            if (cp[p, 3 * k] == cp[p, 3 * k, 0]).all():          # u = k collapses: S_v = 0
                N[p, row], S[p, row] = sign * lim_u[p, row], cp[p, 3 * k, 0]
            if (cp[p, :, 3 * k] == cp[p, 0, 3 * k]).all():       # v = k collapses: S_u = 0
                N[p, :, row], S[p, :, row] = sign * lim_v[p, :, row], cp[p, 0, 3 * k]
    length = np.linalg.norm(N, axis=-1, keepdims=True)
    zero = length <= 1e-9 * np.median(length)
    if zero.any():                                                # pragma: no cover
        mean = np.where(zero, 0.0, N / np.where(zero, 1.0, length)).sum(axis=(1, 2), keepdims=True)
        N = np.where(zero, np.broadcast_to(mean, N.shape), N)
    N = N / np.linalg.norm(N, axis=-1, keepdims=True)
    # z up -> y up: (x, y, z) -> (x, z, -y), a rotation by -90° about x
    pos = np.stack([S[..., 0], S[..., 2] - TEAPOT_OFFSET, 0.0 - S[..., 1]], axis=-1) * TEAPOT_SCALE
    nrm = np.stack([N[..., 0], N[..., 2], 0.0 - N[..., 1]], axis=-1)
    # per patch, quad (u_i, v_j), (u_i, v_j+1), (u_i+1, v_j+1), (u_i+1, v_j): v then u
    # follows S_v × S_u, i.e. counter-clockwise seen from outside
    i, j = np.arange(n)[:, None], np.arange(n)[None, :]
    quad = _quads(i * (n + 1) + j, i * (n + 1) + j + 1, (i + 1) * (n + 1) + j + 1, (i + 1) * (n + 1) + j)
    faces = (np.arange(32)[:, None, None] * (n + 1) ** 2 + quad[None]).reshape(-1, 3)
    pos = pos.reshape(-1, 3)
    p0, p1, p2 = (pos[faces[:, k]] for k in range(3))
    collapsed = (p0 == p1).all(1) | (p1 == p2).all(1) | (p2 == p0).all(1)
    return Mesh(pos, nrm.reshape(-1, 3), faces[~collapsed], None, name="teapot")
