"""The render pipeline, stage by stage, against independent computations."""

import os
import subprocess
import sys

import numpy as np
import pytest

import fflight
from fflight import Light, Material, Scene, SceneObject
from fflight.lighting import shade_reference
from fflight.output import quantize
from fflight.scene.document import Camera, RenderSettings
from fflight.transform import place_lights, transform_positions

ORTHO = Camera(projection="ortho", left=-1, right=1, bottom=-1, top=1, near=0.5, far=10,
               eye=(0, 0, 3), center=(0, 0, 0), up=(0, 1, 0))


def _quad_scene(**kw):
    """A plane facing the eye (rotated so its +y normal points to +z), filling the view."""
    obj = SceneObject(mesh="plane", mesh_options={"size": 2.0, "subdivisions": 1},
                      transform=({"rotate": [90, 1, 0, 0]},), material=kw.pop("material", Material()),
                      back_material=kw.pop("back_material", None))
    settings = RenderSettings(width=kw.pop("width", 16), height=kw.pop("height", 16),
                              background=kw.pop("background", (0, 0, 0, 1)), **kw.pop("render", {}))
    return Scene(render=settings, camera=kw.pop("camera", ORTHO), lights=kw.pop("lights", [Light()]),
                 objects=[obj], **kw)


def test_empty_scene_is_the_background():
    s = Scene(render=RenderSettings(width=8, height=4, background=(0.25, 0.5, 1.0, 0.5)))
    img = fflight.render(s)
    assert img.shape == (4, 8, 4) and img.alpha
    np.testing.assert_allclose(np.asarray(img), np.broadcast_to([0.25, 0.5, 1.0, 0.5], (4, 8, 4)))
    from PIL import Image
    import io
    png = Image.open(io.BytesIO(img.to_png()))
    assert png.mode == "RGBA" and png.getpixel((0, 0)) == (64, 128, 255, 128)


def test_quad_colour_is_the_equation_at_its_vertices():
    m = Material(diffuse=(0.3, 0.6, 0.9, 1), emission=(0.1, 0, 0, 1))
    s = _quad_scene(material=m, lights=[Light(position=(0, 0, 1, 0))])
    img = np.asarray(fflight.render(s))
    lighting = place_lights(s.lighting(0), s.camera.view_matrix())
    want = shade_reference(lighting, np.array([[0.0, 0, -3, 1]]), np.array([[0.0, 0, 1]])).primary[0]
    assert not np.isnan(img).any()
    np.testing.assert_array_equal(quantize(img), np.broadcast_to(quantize(want), img.shape))


def test_two_sided_back_face_gets_back_material_and_minus_n():
    s = _quad_scene(material=Material(diffuse=(1, 0, 0, 1)), back_material=Material(diffuse=(0, 1, 0, 1)),
                    camera=ORTHO.__class__(**{**ORTHO.__dict__, "eye": (0, 0, -3)}),
                    lights=[Light(space="eye", position=(0, 0, 1, 0))])
    one = fflight.render(s.replace(light_model=fflight.LightModel(two_side=True)))
    px = np.asarray(one)[8, 8]
    # back material (0,1,0) lit with -n, which faces the light: a_cm*a_cs + d_cm*d_cl
    np.testing.assert_allclose(px[:3], [0.04, min(0.04 + 1.0, 1.0), 0.04], atol=1e-6)
    off = np.asarray(fflight.render(s))[8, 8]
    # one-sided: front material with n pointing away from the light: ambient only
    np.testing.assert_allclose(off[:3], [0.04, 0.04, 0.04], atol=1e-6)


def test_culling_by_facing():
    s = _quad_scene()
    assert (np.asarray(fflight.render(s.replace(render=RenderSettings(width=8, height=8, cull_face="front"))))[..., :3] == 0).all()
    kept = np.asarray(fflight.render(s.replace(render=RenderSettings(width=8, height=8, cull_face="back"))))
    assert (kept[..., 0] > 0.5).all()
    cw = np.asarray(fflight.render(s.replace(render=RenderSettings(width=8, height=8, cull_face="back",
                                                                   front_face="cw"))))
    assert (cw[..., :3] == 0).all()


def test_flat_shading_takes_the_last_vertex():
    # a spot light so the four corners get different colours; flat: every pixel of a
    # triangle has the colour of the triangle's third vertex
    light = Light(space="eye", position=(0.9, 0.9, -2.0, 1), diffuse=(1, 1, 1, 1), linear_attenuation=2.0)
    s = _quad_scene(lights=[light], render={"shading": "flat"})
    frame = fflight.render(s).info["frame"]
    img = np.asarray(fflight.render(s))[::-1]          # GL orientation
    g = frame.objects[0]
    cols = g.front.primary
    tri = frame.fragments.tri
    for t in np.unique(tri[tri >= 0]):
        v = frame.input_tris[frame.tri_src[t], 2]
        np.testing.assert_allclose(img[tri == t], np.broadcast_to(cols[v], img[tri == t].shape), atol=1e-6)
    assert len(np.unique(img.reshape(-1, 4), axis=0)) == 2


def _ray_mesh_phong(scene, W, H):
    """Brute force: per pixel centre, intersect the eye ray with every triangle in eye space,
    interpolate position and normal there, renormalise, and evaluate the reference."""
    obj = scene.objects[0]
    mesh = fflight.scene.builtin.builtin_mesh(obj.mesh, **obj.mesh_options)
    mv = scene.camera.view_matrix() @ obj.model_matrix()
    P = transform_positions(mv, mesh.positions)[:, :3]
    Nrm = mesh.normals @ np.linalg.inv(mv[:3, :3])
    proj = scene.camera.projection_matrix(W / H)
    inv = np.linalg.inv(proj)
    xs, ys = np.meshgrid((np.arange(W) + 0.5) / W * 2 - 1, (np.arange(H) + 0.5) / H * 2 - 1)
    ndc = np.stack([xs.ravel(), ys.ravel(), -np.ones(W * H), np.ones(W * H)], 1)
    near = ndc @ inv.T
    d = near[:, :3] / near[:, 3:]                               # ray from the eye origin
    a, b, c = (P[mesh.faces[:, k]] for k in range(3))
    e1, e2 = b - a, c - a
    out = np.full((W * H, 4), np.nan)
    hits = []
    for i in range(W * H):                                       # Möller–Trumbore over all triangles
        pv = np.cross(d[i], e2)
        det = np.sum(e1 * pv, 1)
        ok = np.abs(det) > 1e-12
        inv_det = np.where(ok, 1 / np.where(ok, det, 1), 0)
        tv = -a
        u = np.sum(tv * pv, 1) * inv_det
        qv = np.cross(tv, e1)
        v = (qv @ d[i]) * inv_det
        t = np.sum(e2 * qv, 1) * inv_det
        good = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
        if not good.any():
            hits.append(None)
            continue
        k = np.flatnonzero(good)[np.argmin(t[good])]
        w = np.array([1 - u[k] - v[k], u[k], v[k]])
        f = mesh.faces[k]
        hits.append((w @ P[f], w @ Nrm[f]))
    idx = [i for i, h in enumerate(hits) if h is not None]
    pos = np.array([hits[i][0] for i in idx])
    nrm = np.array([hits[i][1] for i in idx])
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    lighting = place_lights(scene.lighting(0), scene.camera.view_matrix())
    r = shade_reference(lighting, np.c_[pos, np.ones(len(idx))], nrm)
    out[idx] = r.primary
    return out.reshape(H, W, 4)[::-1]                            # top row first


def test_phong_matches_brute_force_reference_at_pixel_centres():
    W, H = 40, 30
    scene = Scene(render=RenderSettings(width=W, height=H, shading="phong"),
                  camera=Camera(eye=(0, 0, 3.2), fovy=40),
                  lights=[Light.spot([1.5, 1.2, 2.0], [-0.5, -0.4, -1], cutoff=25, exponent=4, specular=(1, 1, 1, 1)),
                          Light(position=(-1, 0.3, 1, 0), diffuse=(0.2, 0.3, 0.6, 1))],
                  light_model=fflight.LightModel(local_viewer=True),
                  objects=[SceneObject(mesh="sphere", mesh_options={"subdivisions": 6},
                                       material=Material(specular=(0.8, 0.8, 0.8, 1), shininess=30))])
    want = _ray_mesh_phong(scene, W, H)
    got = np.asarray(fflight.render(scene))
    both = ~np.isnan(want[..., 0]) & (got[..., :3].sum(-1) > 0)
    assert both.sum() > 0.3 * W * H
    diff = np.abs(quantize(got[both]).astype(int) - quantize(want[both]).astype(int)).max(axis=1)
    assert np.mean(diff <= 1) >= 0.99, f"max diff {diff.max()} at {np.argmax(diff)}"


def test_size_limits():
    with pytest.raises(fflight.SceneError, match=r"render\.width = 16385.*GL_MAX_VIEWPORT_DIMS"):
        fflight.render(Scene(), width=16385)


def test_cli_render_demo_in_empty_dir_and_no_clobber(tmp_path):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([os.path.join(os.path.dirname(__file__), "..", "src"),
                                                        os.environ.get("PYTHONPATH", "")])}
    run = lambda *a: subprocess.run([sys.executable, "-m", "fflight.cli", *a], cwd=tmp_path, env=env,  # noqa: E731
                                    capture_output=True, text=True)
    r = run("render", "--width", "64", "--height", "48")
    assert r.returncode == 0, r.stderr
    from PIL import Image
    im = Image.open(tmp_path / "demo.png")
    assert im.size == (64, 48) and im.mode == "RGB"
    arr = np.asarray(im)
    assert arr.std() > 10                       # not a blank picture
    before = (tmp_path / "demo.png").read_bytes()
    (tmp_path / "bad.toml").write_text("[[lights]]\nspot_cutoff = 100\n")
    r = run("render", "bad.toml", "-o", "demo.png")
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert "bad.toml: lights[0].spot_cutoff = 100" in r.stderr
    assert (tmp_path / "demo.png").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml", "demo.png"]


def test_cli_bad_arguments_and_unwritable_output_exit_1(tmp_path, capsys):
    from fflight.cli import main
    with pytest.raises(SystemExit) as e:
        main(["render", "--width", "wide"])
    assert e.value.code == 1
    assert main(["render", "--width", "8", "--height", "8", "--backend", "cpu",
                 "-o", str(tmp_path / "no" / "such" / "dir.png")]) == 1
    err = capsys.readouterr().err
    assert f"cannot write {tmp_path / 'no' / 'such' / 'dir.png'}: No such file or directory" in err
    assert "Traceback" not in err
