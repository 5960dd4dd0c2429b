"""Whole pictures against Mesa's own fixed-function pipeline on the same scene.

A scene passes when >= 99% of pixels are within 2/255 on every channel and every pixel
outside that lies on an edge (a pixel whose 3×3 neighbourhood, in fflight's frame, shows
another triangle or the background).
"""

import numpy as np
import pytest

import fflight
from fflight import Light, LightModel, Material, Scene, SceneObject
from fflight.output import quantize
from fflight.scene.document import Camera, RenderSettings

pytestmark = [pytest.mark.mesa, pytest.mark.osmesa_draw]   # osmesa_draw: run after the EGL tests


def edge_pixels(frame) -> np.ndarray:
    """(H, W) bool, top row first: pixels next to a change of triangle (or to background)."""
    tri = frame.fragments.tri[::-1]
    pad = np.pad(tri, 1, mode="edge")
    edge = np.zeros(tri.shape, bool)
    H, W = tri.shape
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            edge |= pad[1 + dy:1 + dy + H, 1 + dx:1 + dx + W] != tri
    return edge


def compare_with_mesa(scene, **kw):
    from fflight.oracle.mesa_render import render_fixed_function
    img = fflight.render(scene, **kw)
    ours = quantize(np.asarray(img)).astype(int)
    theirs = quantize(render_fixed_function(scene, **kw)).astype(int)
    diff = np.abs(ours - theirs).max(axis=-1)
    bad = diff > 2
    edge = edge_pixels(img.info["frame"])
    frac = 1 - bad.mean()
    off_edge = bad & ~edge
    where = np.argwhere(off_edge)[:5].tolist()
    assert frac >= 0.99 and not off_edge.any(), (
        f"{frac:.4%} of pixels within 2/255; {off_edge.sum()} bad pixels off edges, e.g. {where}; "
        f"max diff {diff.max()}")
    assert ours.std() > 1          # the picture is not blank
    return frac


def test_demo_scene():
    compare_with_mesa(fflight.demo_scene(), width=320, height=240)


@pytest.mark.parametrize("shading", ["smooth", "flat"])
def test_demo_scene_shading(shading):
    compare_with_mesa(fflight.demo_scene(), width=200, height=150, shading=shading)


def _random_light(rng, i):
    kind = rng.integers(3)
    col = lambda lo=0.0: [*rng.uniform(lo, 1, 3), 1.0]  # noqa: E731
    if kind == 0:
        return Light(position=[*rng.normal(size=3), 0.0], diffuse=col(), specular=col(),
                     ambient=col() if rng.random() < 0.3 else [0, 0, 0, 1])
    pos = [*rng.uniform(-3, 3, 2), rng.uniform(0.5, 4), 1.0]
    kw = dict(position=pos, diffuse=col(0.3), specular=col(),
              constant_attenuation=rng.uniform(0.5, 1.5), linear_attenuation=rng.uniform(0, 0.3),
              quadratic_attenuation=rng.uniform(0, 0.1), space="world" if rng.random() < 0.7 else "eye")
    if kind == 2:
        kw.update(spot_direction=list(-np.array(pos[:3]) + rng.normal(scale=0.3, size=3)),
                  spot_cutoff=rng.uniform(15, 60), spot_exponent=rng.uniform(0, 40))
    return Light(**kw)


def _random_material(rng):
    return Material(ambient=[*rng.uniform(0, 0.3, 3), 1], diffuse=[*rng.uniform(0, 1, 3), 1],
                    specular=[*rng.uniform(0, 1, 3), 1], emission=[*rng.uniform(0, 0.1, 3), 1],
                    shininess=rng.uniform(0, 128))


def _write_ply_with_normals(path, rng):
    """A bumpy open grid whose file normals are deliberately non-unit."""
    n = 24
    u, v = np.meshgrid(np.linspace(-1.5, 1.5, n), np.linspace(-1.5, 1.5, n))
    z = 0.25 * np.sin(2 * u) * np.cos(3 * v)
    pos = np.stack([u, v, z], -1).reshape(-1, 3)
    normal = np.stack([-0.5 * np.cos(2 * u) * np.cos(3 * v), 0.75 * np.sin(2 * u) * np.sin(3 * v),
                       np.ones_like(u)], -1).reshape(-1, 3) * rng.uniform(0.5, 2.0)
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    faces = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    with open(path, "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(pos)}\nproperty float x\nproperty float y\n"
                f"property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
        for p, q in zip(pos, normal):
            f.write(" ".join(f"{x:.6f}" for x in (*p, *q)) + "\n")
        for t in faces:
            f.write(f"3 {t[0]} {t[1]} {t[2]}\n")


@pytest.mark.parametrize("seed", range(12))
def test_random_scenes(seed, tmp_path):
    rng = np.random.default_rng(1000 + seed)
    _write_ply_with_normals(tmp_path / "grid.ply", rng)
    meshes = [("sphere", {"subdivisions": int(rng.integers(6, 20))}),
              ("torus", {"subdivisions": int(rng.integers(8, 20))}),
              ("sphere", {"subdivisions": 12, "open_angle": float(rng.uniform(40, 100))}),
              ("grid.ply", {}), ("cube", {}), ("teapot", {"subdivisions": 4})]
    objects = []
    for k in rng.choice(len(meshes), size=int(rng.integers(1, 4)), replace=False):
        mesh, opts = meshes[k]
        t = [{"translate": list(rng.uniform(-1.2, 1.2, 3))}, {"rotate": [float(rng.uniform(0, 360)), *rng.normal(size=3)]}]
        if rng.random() < 0.5:
            t.append({"scale": list(rng.uniform(0.5, 1.3, 3))})
        objects.append(SceneObject(mesh=mesh, mesh_options=opts, transform=tuple(t),
                                   material=_random_material(rng),
                                   back_material=_random_material(rng) if rng.random() < 0.5 else None))
    two_side = bool(rng.random() < 0.5)
    cam = Camera(eye=tuple(rng.normal(size=3) * 0.5 + [0, 0, 5.5]), fovy=float(rng.uniform(35, 60)),
                 projection="perspective" if seed % 4 else "ortho", left=-3, right=3, bottom=-2.5, top=2.5,
                 near=0.5, far=30)
    settings = RenderSettings(width=96, height=72, shading="flat" if seed % 3 == 0 else "smooth",
                              cull_face=["none", "back", "none", "front"][seed % 4] if not two_side else "none",
                              front_face="cw" if seed % 5 == 4 else "ccw", normalize=bool(rng.random() < 0.6),
                              background=(0.1, 0.1, 0.15, 1))
    scene = Scene(render=settings, camera=cam, objects=objects, base_dir=tmp_path,
                  light_model=LightModel(two_side=two_side, local_viewer=bool(rng.random() < 0.5),
                                         ambient=[*rng.uniform(0, 0.3, 3), 1],
                                         color_control="separate_specular_color" if rng.random() < 0.4
                                         else "single_color"),
                  lights=[_random_light(rng, i) for i in range(int(rng.integers(1, 9)))])
    compare_with_mesa(scene)


def test_near_plane_clipping_matches():
    """The near plane cuts the front cap off a sphere, whose inside shows through."""
    scene = Scene(render=RenderSettings(width=80, height=60, background=(0, 0, 0, 1)),
                  camera=Camera(eye=(0, 0, 3.0), center=(0, 0, 0), fovy=90, near=1.2, far=10),
                  lights=[Light(position=(0.3, 0.5, 1, 0), specular=(1, 1, 1, 1))],
                  light_model=LightModel(two_side=True),
                  objects=[SceneObject(mesh="sphere", mesh_options={"radius": 2.0, "subdivisions": 24},
                                       material=Material(specular=(0.5, 0.5, 0.5, 1), shininess=20),
                                       back_material=Material(diffuse=(0.2, 0.8, 0.3, 1)))])
    frame = fflight.render(scene).info["frame"]
    assert frame.src.shape[0] > sum(g.eye.shape[0] for g in frame.objects)   # some vertices were made by clipping
    compare_with_mesa(scene)


def test_non_unit_normals_without_normalize_and_rescale():
    base = Scene(render=RenderSettings(width=64, height=64),
                 lights=[Light(position=(0.5, 1, 1, 0), specular=(1, 1, 1, 1))],
                 objects=[SceneObject(mesh="sphere", mesh_options={"subdivisions": 16},
                                      transform=({"scale": [1.4, 1.4, 1.4]},),
                                      material=Material(specular=(1, 1, 1, 1), shininess=10))])
    for settings in (RenderSettings(width=64, height=64), RenderSettings(width=64, height=64, rescale_normal=True),
                     RenderSettings(width=64, height=64, normalize=True)):
        compare_with_mesa(base.replace(render=settings))


@pytest.mark.parametrize("mode", ["ambient_and_diffuse", "diffuse", "emission", "specular"])
def test_color_material_with_vertex_colours_and_without(mode, tmp_path):
    """Vertex colours from a PLY feed color_material; without them GL's current colour (1,1,1,1)."""
    n = 16
    u, v = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    pos = np.stack([u, v, 0.3 * np.sin(2 * u)], -1).reshape(-1, 3)
    col = np.stack([(u + 1) / 2, (v + 1) / 2, 0.5 + 0 * u, 1 + 0 * u], -1).reshape(-1, 4)
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    faces = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    with open(tmp_path / "c.ply", "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(pos)}\nproperty float x\nproperty float y\n"
                "property float z\nproperty float red\nproperty float green\nproperty float blue\n"
                f"property float alpha\nelement face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
        for p, q in zip(pos, col):
            f.write(" ".join(f"{x:.6f}" for x in (*p, *q)) + "\n")
        for t in faces:
            f.write(f"3 {t[0]} {t[1]} {t[2]}\n")
    for mesh in ("c.ply", "sphere"):
        scene = Scene(render=RenderSettings(width=64, height=64), base_dir=tmp_path,
                      lights=[Light(position=(0.3, 0.4, 1, 0), specular=(1, 1, 1, 1))],
                      objects=[SceneObject(mesh=mesh, material=Material(diffuse=(0.6, 0.1, 0.1, 1),
                                                                        specular=(0.3, 0.3, 0.3, 1),
                                                                        shininess=20),
                                           color_material=fflight.ColorMaterial(mode=mode))])
        compare_with_mesa(scene)
