"""The mesh stage: built-in meshes, the Mesh record, smooth normals and mesh files."""

from __future__ import annotations

import json
import math
import struct
from importlib import resources

import numpy as np
import pytest

from fflight.errors import MeshError, SceneError
from fflight.scene.builtin import BUILTIN_MESHES, BUILTIN_OPTIONS, builtin_mesh
from fflight.scene.mesh import MESH_EXTENSIONS, Mesh, load_mesh, smooth_normals
from fflight.scene.teapot import TEAPOT_OFFSET, TEAPOT_SCALE, teapot_patches


# ------------------------------------------------------------------------------ helpers

def signed_volume(m: Mesh) -> float:
    """Σ p0 · (p1 × p2) / 6: the enclosed volume, > 0 when triangles are CCW from outside."""
    p = m.positions[m.faces]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6)


def face_agreement(m: Mesh) -> np.ndarray:
    """Per non-degenerate face: does the geometric (CCW) normal agree with its vertex normals?"""
    p = m.positions[m.faces]
    g = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    keep = np.linalg.norm(g, axis=1) > 0
    return np.einsum("ij,ij->i", g, m.normals[m.faces].sum(axis=1))[keep] > 0


def polar_deg(p: np.ndarray) -> np.ndarray:
    """Angle from +y in degrees of unit-sphere points (N, 3)."""
    return np.degrees(np.arccos(np.clip(p[:, 1] / np.linalg.norm(p, axis=1), -1, 1)))


# ------------------------------------------------------------------------------ built-ins

def test_sphere_counts_positions_normals():
    m = builtin_mesh("sphere", radius=2.5)
    S, L = 32, 64
    assert (m.n_vertices, m.n_faces) == (2 + (S - 1) * L, 2 * L * (S - 1))
    np.testing.assert_allclose(np.linalg.norm(m.positions, axis=1), 2.5, rtol=1e-15)
    np.testing.assert_allclose(m.normals, m.positions / 2.5, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1, rtol=1e-15)
    assert m.positions[0].tolist() == [0, 2.5, 0] and m.positions[-1].tolist() == [0, -2.5, 0]
    rings = np.unique(np.round(polar_deg(m.positions), 9))
    np.testing.assert_allclose(rings, np.arange(S + 1) * 180 / S, atol=1e-9)
    assert signed_volume(m) > 0
    assert face_agreement(m).all()
    assert signed_volume(m) == pytest.approx(4 / 3 * math.pi * 2.5 ** 3, rel=0.01)


def test_sphere_explicit_stacks_slices_and_large():
    m = builtin_mesh("sphere", subdivisions=4, stacks=3, slices=5)
    assert (m.n_vertices, m.n_faces) == (2 + 2 * 5, 2 * 5 * 2)
    big = builtin_mesh("sphere", stacks=1000, slices=1000)     # the benchmark's mesh
    assert big.n_vertices == 2 + 999 * 1000 and big.n_faces == 2 * 1000 * 999


@pytest.mark.parametrize("angle", [30.0, 45.0, 100.0, 170.0])
def test_sphere_open_angle_removes_the_cap(angle):
    closed = builtin_mesh("sphere", subdivisions=8)
    m = builtin_mesh("sphere", subdivisions=8, open_angle=angle)
    th = polar_deg(m.positions)
    assert th.min() == pytest.approx(angle, abs=1e-9)                 # the rim is at α
    rim = np.isclose(th, angle, atol=1e-9)
    assert rim.sum() == 16                                            # one ring of `slices`
    kept = closed.positions[polar_deg(closed.positions) > angle + 1e-9]
    np.testing.assert_array_equal(m.positions[~rim], kept)            # the rest as before
    np.testing.assert_allclose(m.normals, m.positions, atol=1e-15)    # still outward
    assert [0, -1, 0] in m.positions.tolist() and [0, 1, 0] not in m.positions.tolist()
    assert face_agreement(m).all()
    assert np.unique(m.faces).size == m.n_vertices


def test_sphere_open_angle_zero_is_the_closed_sphere():
    a, b = builtin_mesh("sphere", open_angle=0), builtin_mesh("sphere")
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.faces, b.faces)


def test_torus():
    R, r = 1.0, 0.35
    m = builtin_mesh("torus")
    assert (m.n_vertices, m.n_faces) == (64 * 32, 2 * 64 * 32)
    c = m.positions.copy()
    c[:, 2] = 0
    c = R * c / np.linalg.norm(c, axis=1, keepdims=True)              # the tube's centre
    np.testing.assert_allclose(np.linalg.norm(m.positions - c, axis=1), r, rtol=1e-14)
    np.testing.assert_allclose(m.normals, (m.positions - c) / r, atol=1e-14)
    assert signed_volume(m) > 0 and face_agreement(m).all()
    assert signed_volume(m) == pytest.approx(2 * math.pi ** 2 * R * r ** 2, rel=0.02)
    m = builtin_mesh("torus", major_radius=2, minor_radius=0.5, major_segments=5, minor_segments=3)
    assert (m.n_vertices, m.n_faces) == (15, 30) and signed_volume(m) > 0


def test_cube():
    m = builtin_mesh("cube", size=3)
    assert (m.n_vertices, m.n_faces) == (24, 12)
    assert np.abs(m.positions).max() == 1.5
    assert signed_volume(m) == pytest.approx(27)
    p = m.positions[m.faces]
    g = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    g /= np.linalg.norm(g, axis=1, keepdims=True)
    for k in range(3):                                                # flat: the face normal
        np.testing.assert_array_equal(m.normals[m.faces[:, k]], g)
    assert sorted(map(tuple, np.unique(m.normals, axis=0))) == sorted(
        map(tuple, np.vstack([np.eye(3), -np.eye(3)])))


def test_plane():
    m = builtin_mesh("plane", size=4, subdivisions=3)
    assert (m.n_vertices, m.n_faces) == (16, 18)
    assert (m.positions[:, 1] == 0).all() and np.abs(m.positions).max() == 2
    assert (m.normals == [0, 1, 0]).all()
    p = m.positions[m.faces]
    g = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    assert (g[:, 1] > 0).all() and (g[:, [0, 2]] == 0).all()          # CCW seen from +y
    assert np.sum(np.linalg.norm(g, axis=1)) / 2 == pytest.approx(16)


def test_teapot_data_counts():
    text = (resources.files("fflight.scene") / "data" / "teapot.txt").read_text()
    lines = [l for l in text.splitlines() if l.strip() and not l.startswith("#")]
    assert lines[0] == "32" and lines[33] == "306" and len(lines) == 1 + 32 + 1 + 306
    assert all(len(l.split(",")) == 16 for l in lines[1:33])
    cp = teapot_patches()
    assert cp.shape == (32, 4, 4, 3)
    assert cp[0, 0, 0].tolist() == [1.4, 0.0, 2.4] and cp[31, 3, 3].tolist() == [1.5, 0.0, 0.15]
    used = {int(i) for l in lines[1:33] for i in l.split(",")}
    assert set(range(1, 307)) - used == {205, 206, 216, 223}          # as in Newell's data
    pts = np.unique(cp.reshape(-1, 3), axis=0)
    assert {tuple(p) for p in pts} == {(x, -y, z) for x, y, z in pts}  # mirror symmetric in y


@pytest.mark.parametrize("n", [2, 4, 10])
def test_teapot_geometry(n):
    m = builtin_mesh("teapot", subdivisions=n)
    assert m.n_vertices == 32 * (n + 1) ** 2
    assert m.n_faces == 64 * n * n - 8 * n                            # cusps' slivers left out
    assert np.isfinite(m.normals).all()
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1, rtol=1e-14)
    c = m.positions.mean(axis=0)
    assert np.einsum("ij,ij->i", m.normals, m.positions - c).mean() > 0
    assert face_agreement(m).mean() > 0.99
    assert signed_volume(m) > 0
    lo, hi = m.positions.min(axis=0), m.positions.max(axis=0)
    assert (lo >= -1).all() and (hi <= 1).all()
    assert lo[1] == pytest.approx(-TEAPOT_OFFSET * TEAPOT_SCALE)      # bottom at data z = 0
    assert hi[1] == pytest.approx((3.15 - TEAPOT_OFFSET) * TEAPOT_SCALE)  # knob at z = 3.15
    assert lo[0] == pytest.approx(-3 * TEAPOT_SCALE)                  # handle at -x


def test_teapot_cusp_normals():
    m = builtin_mesh("teapot", subdivisions=6)
    top = m.positions[:, 1] == m.positions[:, 1].max()
    bottom = m.positions[:, 1] == m.positions[:, 1].min()
    np.testing.assert_allclose(m.normals[top], [[0, 1, 0]] * top.sum(), atol=1e-12)
    np.testing.assert_allclose(m.normals[bottom], [[0, -1, 0]] * bottom.sum(), atol=1e-12)
    assert top.sum() == 4 * 7                                          # not welded


def test_default_options_are_the_defaults():
    for name in BUILTIN_MESHES:
        a = builtin_mesh(name, **BUILTIN_OPTIONS[name])
        b = builtin_mesh(name)
        np.testing.assert_array_equal(a.positions, b.positions)
        np.testing.assert_array_equal(a.faces, b.faces)
        assert b.name == name and b.colors is None
    assert set(BUILTIN_MESHES) == {"sphere", "torus", "cube", "plane", "teapot"}


@pytest.mark.parametrize("name, options, path, words", [
    ("sphere", {"radus": 1}, "mesh_options.radus", ["did you mean 'radius'", "subdivisions"]),
    ("sphere", {"radius": 0}, "mesh_options.radius", ["> 0"]),
    ("sphere", {"radius": "1"}, "mesh_options.radius", ["a number"]),
    ("sphere", {"radius": float("nan")}, "mesh_options.radius", ["a number"]),
    ("sphere", {"subdivisions": 8.0}, "mesh_options.subdivisions", ["an integer"]),
    ("sphere", {"subdivisions": True}, "mesh_options.subdivisions", ["an integer"]),
    ("sphere", {"stacks": 1}, "mesh_options.stacks", ["[2, "]),
    ("sphere", {"open_angle": 180}, "mesh_options.open_angle", ["[0, 180)"]),
    ("sphere", {"open_angle": -1}, "mesh_options.open_angle", ["[0, 180)"]),
    ("torus", {"minor_radius": -0.1}, "mesh_options.minor_radius", ["> 0"]),
    ("torus", {"major_segments": 2}, "mesh_options.major_segments", ["[3, "]),
    ("cube", {"subdivisions": 2}, "mesh_options.subdivisions", ["an option of 'cube'", "size"]),
    ("plane", {"subdivisions": 0}, "mesh_options.subdivisions", ["[1, "]),
    ("teapot", {"subdivisons": 4}, "mesh_options.subdivisons", ["did you mean 'subdivisions'"]),
])
def test_option_errors(name, options, path, words):
    with pytest.raises(MeshError) as e:
        builtin_mesh(name, **options)
    assert isinstance(e.value, SceneError) and isinstance(e.value, ValueError)
    assert e.value.path == path and str(e.value).startswith(path)
    for w in words:
        assert w in str(e.value)


def test_unknown_builtin():
    with pytest.raises(MeshError, match=r"did you mean 'sphere'.*") as e:
        builtin_mesh("sphre")
    assert e.value.path == "mesh" and "'teapot'" in str(e.value)


# ------------------------------------------------------------------------------ Mesh, normals

def tri_mesh(**kw):
    base = dict(positions=[[0, 0, 0], [1, 0, 0], [0, 1, 0]], normals=[[0, 0, 1]] * 3,
                faces=[[0, 1, 2]], name="tri.obj")
    base.update(kw)
    return Mesh(**base)


def test_mesh_record():
    m = tri_mesh(colors=[[1, 0, 0, 1], [0, 1, 0, 0.5], [0, 0, 1, 1]])
    assert m.positions.dtype == np.float64 and m.faces.dtype == np.int64
    assert m.colors.dtype == np.float32 and m.colors.shape == (3, 4)
    with pytest.raises(ValueError):
        m.positions[0, 0] = 5                                          # read-only
    with pytest.raises(AttributeError):
        m.name = "x"                                                   # frozen
    assert repr(m) == "Mesh('tri.obj', 3 vertices, 1 triangles, colors)"


@pytest.mark.parametrize("kw, words", [
    ({"positions": [[0, 0], [1, 0], [0, 1]]}, ["positions", "(N, 3)"]),
    ({"positions": [[0, 0, 0], [1, np.nan, 0], [0, 1, 0]]}, ["positions", "row 1", "NaN"]),
    ({"normals": [[0, 0, 1]] * 2}, ["normals", "one normal per vertex"]),
    ({"normals": [[0, 0, 1], [0, 0, np.inf], [0, 0, 1]]}, ["normals", "NaN or inf"]),
    ({"faces": [[0, 1, 3]]}, ["faces", "3", "0..2"]),
    ({"faces": [[0, 1, -1]]}, ["faces", "-1", "0..2"]),
    ({"faces": [[0.0, 1.0, 2.0]]}, ["faces", "integers"]),
    ({"colors": [[1, 0, 0, 1]] * 3 + [[1, 1, 1, 1]]}, ["colors", "one RGBA colour per vertex"]),
    ({"colors": [[2, 0, 0, 1]] * 3}, ["colors", "[0, 1]"]),
])
def test_mesh_validation(kw, words):
    with pytest.raises(MeshError) as e:
        tri_mesh(**kw)
    assert e.value.file == "tri.obj" and str(e.value).startswith("tri.obj: ")
    for w in words:
        assert w in str(e.value)


def test_smooth_normals_area_weighted():
    p = np.array([[0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 1], [5, 5, 5]], float)
    f = np.array([[0, 1, 2], [0, 3, 1]])          # areas 2 (normal +z) and 1 (normal +y)
    n = smooth_normals(p, f)
    np.testing.assert_allclose(n[0], np.array([0, 2, 4]) / math.hypot(2, 4), rtol=1e-15)
    np.testing.assert_allclose(n[2], [0, 0, 1])
    np.testing.assert_array_equal(n[4], [0, 0, 1])                   # in no face


def test_smooth_normals_zero_sum():
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [3, 3, 3]], float)
    f = np.array([[0, 0, 0], [0, 2, 1], [0, 1, 2]])  # degenerate, then cancelling faces
    n = smooth_normals(p, f)
    np.testing.assert_array_equal(n[:3], [[0, 0, -1]] * 3)           # first real face's
    np.testing.assert_array_equal(smooth_normals(p, np.array([[3, 3, 3]])), [[0, 0, 1]] * 4)
    assert np.isfinite(n).all()


# ------------------------------------------------------------------------------ files

OBJ = """# a test file
v 0 0 0 1 0 0
v 1 0 0 0 0.5 0
v 1 1 0 0 0 0.25
v 0 1 0 0.125 0.125 0.125
v 0.5 2 0 1 1 1
v 9 9 9 0 0 0
vn 0 0 3
vn 0.1 0.2 0.3
vt 0 0
f 1//1 2//1 3//2 5//1 4//2
f -6/1/-1 -2/1/-2 -1/1/-1
"""


def test_obj_round_trip(tmp_path):
    (tmp_path / "m.obj").write_text(OBJ)
    m = load_mesh(tmp_path / "m.obj")
    assert m.name == str(tmp_path / "m.obj")
    np.testing.assert_array_equal(m.positions[:6], [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                                                    [0.5, 2, 0], [9, 9, 9]])
    # polygon fanned from its first corner, then the split vertex 1//2 (appended as vertex 6)
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 4], [0, 4, 3], [6, 4, 5]])
    np.testing.assert_array_equal(m.positions[6], [0, 0, 0])
    np.testing.assert_array_equal(m.normals[[0, 1, 2, 3, 4, 5, 6]],
                                  [[0, 0, 3], [0, 0, 3], [0.1, 0.2, 0.3], [0.1, 0.2, 0.3],
                                   [0, 0, 3], [0.1, 0.2, 0.3], [0.1, 0.2, 0.3]])
    np.testing.assert_array_equal(m.colors[:, :3], [[1, 0, 0], [0, 0.5, 0], [0, 0, 0.25],
                                                    [0.125] * 3, [1, 1, 1], [0, 0, 0], [1, 0, 0]])
    assert (m.colors[:, 3] == 1).all() and m.colors.dtype == np.float32


def test_obj_split_vertex(tmp_path):
    (tmp_path / "s.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                    "vn 0 0 1\nvn 0 0 2\nvn 0.6 0 0.8\n"
                                    "f 1//1 2//1 3//1\nf 2//2 4//3 3//1\n")
    m = load_mesh(tmp_path / "s.obj")
    assert m.n_vertices == 5
    np.testing.assert_array_equal(m.positions, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]])
    np.testing.assert_array_equal(m.normals, [[0, 0, 1], [0, 0, 1], [0, 0, 1], [0.6, 0, 0.8], [0, 0, 2]])
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [4, 3, 2]])


def test_obj_without_normals_gets_smooth_normals(tmp_path):
    (tmp_path / "n.obj").write_text("v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\n")
    m = load_mesh(tmp_path / "n.obj")
    np.testing.assert_array_equal(m.normals, smooth_normals(m.positions, m.faces))
    np.testing.assert_allclose(m.normals[0], np.array([0, 2, 4]) / math.hypot(2, 4))
    assert m.colors is None


PLY_ASCII = """ply
format ascii 1.0
comment hand written
element vertex 5
property float x
property float y
property float z
property float nx
property float ny
property float nz
property uchar red
property uchar green
property uchar blue
element face 2
property list uchar int vertex_indices
end_header
0 0 0 0 0 2 255 0 0
1 0 0 0.5 0 0 0 51 0
1 1 0 0 0 1 0 0 102
0 1 0 0 1 1 1 2 3
0.5 2 0 0 0 1 10 20 30
4 0 1 2 3
3 4 3 2
"""


def test_ply_ascii(tmp_path):
    (tmp_path / "a.ply").write_text(PLY_ASCII)
    m = load_mesh(tmp_path / "a.ply")
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 3], [4, 3, 2]])   # order, fan
    np.testing.assert_array_equal(m.normals, [[0, 0, 2], [0.5, 0, 0], [0, 0, 1], [0, 1, 1], [0, 0, 1]])
    np.testing.assert_array_equal(m.positions[4], [0.5, 2, 0])
    expect = np.array([[255, 0, 0], [0, 51, 0], [0, 0, 102], [1, 2, 3], [10, 20, 30]]) / 255
    np.testing.assert_array_equal(m.colors[:, :3], expect.astype(np.float32))
    assert (m.colors[:, 3] == 1).all()


def _ply_binary(order: str, v, n, rgba, polys) -> bytes:
    head = (f"ply\nformat binary_{'little' if order == '<' else 'big'}_endian 1.0\n"
            f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
            "property double nx\nproperty double ny\nproperty double nz\n"
            "property float red\nproperty float green\nproperty float blue\nproperty float alpha\n"
            f"element face {len(polys)}\nproperty list uchar uint vertex_indices\nend_header\n")
    body = b"".join(struct.pack(order + "3f3d4f", *a, *b, *c) for a, b, c in zip(v, n, rgba))
    body += b"".join(struct.pack(order + "B%dI" % len(p), len(p), *p) for p in polys)
    return head.encode() + body


@pytest.mark.parametrize("order, polys", [("<", [[0, 1, 2], [2, 1, 3]]),
                                          (">", [[0, 1, 3, 2], [3, 1, 0]])])
def test_ply_binary(tmp_path, order, polys):
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.25]]
    n = [[0, 0, 1], [0.1, 0.2, 0.3], [0, 3, 0], [0, 0, 1]]
    rgba = [[0.5, 0.25, 0.1, 1], [0.3, 0.2, 0.1, 0.5], [1, 0, 0, 0], [0, 0, 0, 1]]
    (tmp_path / "b.ply").write_bytes(_ply_binary(order, v, n, rgba, polys))
    m = load_mesh(tmp_path / "b.ply")
    np.testing.assert_array_equal(m.positions, np.float32(v))
    np.testing.assert_array_equal(m.normals, n)                       # doubles, exactly
    np.testing.assert_array_equal(m.colors, np.float32(rgba))         # float colours unquantised
    fan = [(p[0], p[i], p[i + 1]) for p in polys for i in range(1, len(p) - 1)]
    np.testing.assert_array_equal(m.faces, fan)


def test_ply_written_by_trimesh(tmp_path):
    import trimesh
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [4, 4, 4]], float)
    t = trimesh.Trimesh(v, [[0, 1, 2], [2, 1, 0]], process=False,
                        vertex_colors=[[255, 0, 0, 255], [0, 128, 0, 255], [0, 0, 255, 7], [1, 2, 3, 4]])
    t.export(tmp_path / "t.ply")
    m = load_mesh(tmp_path / "t.ply")
    np.testing.assert_array_equal(m.positions, v)                     # unreferenced vertex kept
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [2, 1, 0]])
    np.testing.assert_array_equal(m.colors, np.float32(t.visual.vertex_colors / 255))
    np.testing.assert_array_equal(m.normals[3], [0, 0, 1])            # in no face
    np.testing.assert_array_equal(m.normals[:3], [[0, 0, 1]] * 3)     # cancelling: first face's


def test_off(tmp_path):
    (tmp_path / "a.off").write_text("COFF\n# comment\n5 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 128\n"
                                    "1 1 0 0 0 255 255\n0 1 0 10 20 30 40\n9 9 9 0 0 0 0\n"
                                    "4 0 1 2 3\n3 3 2 1 0.5 0.5 0.5\n")
    m = load_mesh(tmp_path / "a.off")
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 3], [3, 2, 1]])
    np.testing.assert_array_equal(m.positions[4], [9, 9, 9])
    np.testing.assert_array_equal(m.colors[1], np.float32([0, 1, 0, 128 / 255]))
    np.testing.assert_array_equal(m.colors[3], np.float32(np.array([10, 20, 30, 40]) / 255))
    (tmp_path / "b.off").write_text("NOFF 3 1 0\n0 0 0 0 0 5\n1 0 0 0 1 0\n0 1 0 1 0 0\n3 0 1 2\n")
    m = load_mesh(tmp_path / "b.off")
    np.testing.assert_array_equal(m.normals, [[0, 0, 5], [0, 1, 0], [1, 0, 0]])
    assert m.colors is None


def test_stl(tmp_path):
    import trimesh
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 1]], float)
    t = trimesh.Trimesh(v, [[0, 1, 2], [1, 3, 2]], process=False)
    for kind in ("binary", "ascii"):
        (tmp_path / f"{kind}.stl").write_bytes(trimesh.exchange.stl.export_stl(t) if kind == "binary"
                                               else trimesh.exchange.stl.export_stl_ascii(t).encode())
        m = load_mesh(tmp_path / f"{kind}.stl")
        np.testing.assert_array_equal(m.positions, v[[0, 1, 2, 1, 3, 2]])   # 3 per facet, in order
        np.testing.assert_array_equal(m.faces, [[0, 1, 2], [3, 4, 5]])
        np.testing.assert_allclose(m.normals[:3], [[0, 0, 1]] * 3)
        np.testing.assert_allclose(m.normals[3:], [np.array([-1, -1, 1]) / math.sqrt(3)] * 3)


def _glb(path, prims, nodes, roots):
    """A minimal GLB: prims = [dict(POSITION=.., NORMAL=.., COLOR_0=.., indices=..)]."""
    blob, views, accs, meshes = b"", [], [], []
    ctype = {np.dtype("float32"): 5126, np.dtype("uint32"): 5125, np.dtype("uint8"): 5121}
    for prim in prims:
        attrs = {}
        for key, arr in prim.items():
            arr = np.ascontiguousarray(arr)
            views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": arr.nbytes})
            acc = {"bufferView": len(views) - 1, "componentType": ctype[arr.dtype],
                   "count": arr.size if key == "indices" else len(arr),
                   "type": "SCALAR" if key == "indices" else f"VEC{arr.shape[1]}"}
            if arr.dtype == np.uint8:
                acc["normalized"] = True
            if key == "POSITION":
                acc["min"], acc["max"] = arr.min(0).tolist(), arr.max(0).tolist()
            accs.append(acc)
            blob += arr.tobytes() + b"\0" * (-arr.nbytes % 4)
            attrs[key] = len(accs) - 1
        ind = attrs.pop("indices")
        meshes.append({"primitives": [{"attributes": attrs, "indices": ind}]})
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": roots}], "nodes": nodes,
           "meshes": meshes, "accessors": accs, "bufferViews": views,
           "buffers": [{"byteLength": len(blob)}]}
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    data = (struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(blob), b"BIN\0") + blob)
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(data)) + data)


def test_glb(tmp_path):
    v = np.float32([[0, 0, 0], [1, 0, 0], [0, 1, 0], [7, 7, 7]])
    odd = np.float32([[0, 0, 3], [0.1, 0.2, 0.3], [1, 1, 1], [0, 0, 1]])    # not unit, as given
    a = dict(POSITION=v, NORMAL=odd, COLOR_0=np.float32([[0.5, 0.25, 0.1, 1]] * 4),
             indices=np.uint32([0, 1, 2]))
    b = dict(POSITION=v[:3], COLOR_0=np.uint8([[255, 0, 0], [0, 51, 0], [0, 0, 102]]),
             indices=np.uint32([2, 1, 0]))
    nodes = [{"mesh": 0}, {"children": [2], "translation": [0, 0, 5]}, {"mesh": 1, "scale": [2, 2, 2]}]
    _glb(tmp_path / "s.glb", [a, b], nodes, [0, 1])
    m = load_mesh(tmp_path / "s.glb")
    assert (m.n_vertices, m.n_faces) == (7, 2)
    np.testing.assert_array_equal(m.positions[:4], v)
    np.testing.assert_array_equal(m.positions[4:], 2 * v[:3] + [0, 0, 5])   # node transforms
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [6, 5, 4]])
    np.testing.assert_array_equal(m.normals[:4], odd)
    np.testing.assert_allclose(m.normals[4:], [[0, 0, -1]] * 3)             # computed (CW here)
    np.testing.assert_array_equal(m.colors[:4], np.float32([[0.5, 0.25, 0.1, 1]] * 4))
    np.testing.assert_array_equal(m.colors[4:, :3], np.float32(np.array([[255, 0, 0], [0, 51, 0],
                                                                         [0, 0, 102]]) / 255))


# ------------------------------------------------------------------------------ file errors

@pytest.mark.parametrize("name, content, words", [
    ("gone.obj", None, ["file not found"]),
    ("mesh.xyz", "1 2 3", ["unsupported", ".obj, .ply, .stl, .off, .glb"]),
    ("noext", "1 2 3", ["unsupported", ".obj, .ply, .stl, .off, .glb"]),
    ("bad.ply", "this is not a ply file", ["not a PLY file", "a valid .ply file"]),
    ("bad.ply", PLY_ASCII.replace("3 4 3 2", "3 4 3"), ["cannot parse", "a valid .ply"]),
    ("bad.glb", "garbage, not glTF", ["cannot parse", "a valid .glb"]),
    ("bad.stl", "garbage, not an stl", ["cannot parse", "a valid .stl"]),
    ("bad.off", "OFX\n3 1 0\n", ["header", "OFF, COFF"]),
    ("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", ["line 4", "vertex index 4", "1..3"]),
    ("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", ["line 4", "-3..-1"]),
    ("bad.obj", "v 0 0 0\nv 1 0 0\nvn 0 0 1\nf 1//1 2//1 1//2\n", ["normal index 2", "1..1"]),
    ("bad.obj", "v 0 0 x\n", ["line 1", "not a number"]),
    ("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/1\n", ["line 4", "'x' is not an integer"]),
    ("bad.obj", "v 0 0 0 1 1\n", ["line 1", "5 numbers", "x y z [w] or x y z r g b [a]"]),
    ("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", ["line 3", "at least 3 corners"]),
    ("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", ["vertex 1", "NaN or infinite", "finite"]),
    ("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 inf\nf 1//1 2//1 3//1\n", ["normals", "NaN or inf"]),
    ("empty.obj", "v 0 0 0\nv 1 0 0\n", ["no faces", "at least one triangle"]),
    ("inf.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", ["NaN or infinite"]),
    ("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ["vertex index 3", "0..2"]),
    ("range.ply", PLY_ASCII.replace("3 4 3 2", "3 9 3 2"), ["vertex index 9", "0..4"]),
    ("color.obj", "v 0 0 0 2 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ["colours", "[0, 1]"]),
])
def test_file_errors(tmp_path, name, content, words):
    path = tmp_path / name
    if content is not None:
        path.write_text(content)
    with pytest.raises(MeshError) as e:
        load_mesh(path)
    msg = str(e.value)
    assert e.value.file == str(path) and msg.startswith(str(path))
    for w in words:
        assert w in msg, msg


def test_directory_and_extensions(tmp_path):
    (tmp_path / "dir.obj").mkdir()
    with pytest.raises(MeshError, match="a directory"):
        load_mesh(tmp_path / "dir.obj")
    assert MESH_EXTENSIONS == (".obj", ".ply", ".stl", ".off", ".glb")
    (tmp_path / "UP.OBJ").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert load_mesh(str(tmp_path / "UP.OBJ")).n_faces == 1


def test_degenerate_triangles_are_kept(tmp_path):
    (tmp_path / "d.obj").write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n")
    m = load_mesh(tmp_path / "d.obj")
    assert m.n_faces == 2 and np.isfinite(m.normals).all()
    np.testing.assert_array_equal(m.normals, [[0, 0, 1]] * 4)


def test_glb_written_by_trimesh(tmp_path):
    import trimesh
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.Trimesh(v + 5, [[0, 1, 2]], process=False), geom_name="first")
    scene.add_geometry(trimesh.Trimesh(v, [[0, 2, 1]], process=False, vertex_colors=[[255, 0, 0, 255]] * 3),
                       geom_name="second", transform=trimesh.transformations.translation_matrix([0, 0, 3]))
    scene.export(tmp_path / "t.glb")
    m = load_mesh(tmp_path / "t.glb")
    np.testing.assert_array_equal(m.positions, np.vstack([v + 5, v + [0, 0, 3]]))   # file order
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [3, 5, 4]])
    np.testing.assert_array_equal(m.colors, [[1, 1, 1, 1]] * 3 + [[1, 0, 0, 1]] * 3)
    np.testing.assert_allclose(m.normals, [[0, 0, 1]] * 3 + [[0, 0, -1]] * 3)


def test_obj_numbers_exact(tmp_path):
    rng = np.random.default_rng(1)
    p, n = rng.normal(size=(50, 3)) * 10.0 ** rng.integers(-8, 8, (50, 1)), rng.normal(size=(50, 3))
    f = rng.integers(0, 50, (80, 3))
    text = "".join(f"v {a!r} {b!r} {c!r}\n" for a, b, c in p.tolist()) + "".join(
        f"vn {a!r} {b!r} {c!r}\n" for a, b, c in n.tolist()) + "".join(
        f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}\n" for a, b, c in f)
    (tmp_path / "r.obj").write_text(text)
    m = load_mesh(tmp_path / "r.obj")
    np.testing.assert_array_equal(m.positions, p)
    np.testing.assert_array_equal(m.normals[np.unique(f)], n[np.unique(f)])
    np.testing.assert_array_equal(m.faces, f)


def test_teapot_coarsest():
    m = builtin_mesh("teapot", subdivisions=1)
    assert (m.n_vertices, m.n_faces) == (128, 56) and np.isfinite(m.normals).all()


def test_obj_mixed_vertex_lines(tmp_path):
    (tmp_path / "x.obj").write_text("v 0 0 0 1\nv 1 0 0 0.5 0.25 0 0.75\nv 0 1 0 0 0 1\nv 1 1 0\n"
                                    "vn 0 0 1\nf 1//1 2//1 3\nf 2 4 3\n")
    m = load_mesh(tmp_path / "x.obj")
    # vertex 2 is used with normal 1 and without a normal: two (position, normal) pairs
    np.testing.assert_array_equal(m.positions, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]])
    np.testing.assert_array_equal(m.colors, np.float32([[1, 1, 1, 1], [0.5, 0.25, 0, 0.75],
                                                        [0, 0, 1, 1], [1, 1, 1, 1], [0.5, 0.25, 0, 0.75]]))
    assert m.faces.tolist() == [[0, 1, 2], [4, 3, 2]]
    np.testing.assert_array_equal(m.normals[:2], [[0, 0, 1]] * 2)    # as given
    np.testing.assert_allclose(m.normals[2:], [[0, 0, 1]] * 3)        # computed: no vn there
