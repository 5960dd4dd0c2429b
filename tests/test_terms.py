"""Per-term images: the colour terms add up to the unclamped picture, in every shading mode.

The reconstruction here is independent of ``render/terms.py``: per-vertex sums from the
float64 reference, carried through clipping and mixed with NumPy (smooth), picked at the
provoking vertex (flat), or evaluated at NumPy-interpolated fragments (phong).
"""

import io
import json

import numpy as np
import pytest
from PIL import Image as PILImage

import fflight
from fflight import Light, LightModel, Material, Scene, SceneObject
from fflight.lighting import shade_reference
from fflight.scene.document import Camera, RenderSettings
from fflight.state import ColorMaterial

SHADINGS = ("smooth", "flat", "phong")


def random_scene(seed: int, size=(64, 48)) -> Scene:
    """A small random scene: spheres, a torus, a cube, an open bowl; random lights of every
    kind; two-sided lighting, local viewer, separate specular and colour material at random."""
    rng = np.random.default_rng(seed)
    col = lambda lo=0.0: [*rng.uniform(lo, 1, 3), 1.0]  # noqa: E731

    def light():
        kind = rng.integers(3)
        if kind == 0:
            return Light(position=[*rng.normal(size=3), 0.0], diffuse=col(), specular=col(),
                         ambient=col() if rng.random() < 0.4 else [0, 0, 0, 1])
        pos = [*rng.uniform(-3, 3, 2), rng.uniform(0.5, 4), 1.0]
        kw = dict(position=pos, diffuse=col(0.3), specular=col(), ambient=col() if rng.random() < 0.3 else [0, 0, 0, 1],
                  constant_attenuation=rng.uniform(0.3, 1.5), linear_attenuation=rng.uniform(0, 0.3),
                  quadratic_attenuation=rng.uniform(0, 0.1))
        if kind == 2:
            kw.update(spot_direction=list(-np.array(pos[:3]) + rng.normal(scale=0.3, size=3)),
                      spot_cutoff=rng.uniform(15, 60), spot_exponent=rng.uniform(0, 40))
        return Light(**kw)

    def material():
        return Material(ambient=[*rng.uniform(0, 0.3, 3), 1], diffuse=[*rng.uniform(0, 0.8, 3), 1],
                        specular=[*rng.uniform(0, 0.8, 3), 1], emission=[*rng.uniform(0, 0.1, 3), 1],
                        shininess=rng.uniform(0, 128))

    meshes = [("sphere", {"subdivisions": 10}), ("torus", {"subdivisions": 10}), ("cube", {}),
              ("sphere", {"subdivisions": 10, "open_angle": 70.0})]
    objects = []
    for k in rng.choice(len(meshes), size=3, replace=False):
        mesh, opts = meshes[k]
        t = ({"translate": list(rng.uniform(-1.2, 1.2, 3))},
             {"rotate": [float(rng.uniform(0, 360)), *rng.normal(size=3)]})
        objects.append(SceneObject(mesh=mesh, mesh_options=opts, transform=t, material=material(),
                                   back_material=material() if rng.random() < 0.5 else None,
                                   color_material=ColorMaterial() if rng.random() < 0.3 else None))
    model = LightModel(two_side=bool(rng.random() < 0.6), local_viewer=bool(rng.random() < 0.5),
                       ambient=[*rng.uniform(0, 0.3, 3), 1],
                       color_control="separate_specular_color" if rng.random() < 0.5 else "single_color")
    cam = Camera(eye=tuple(rng.normal(size=3) * 0.5 + [0, 0, 4.0]), fovy=50.0, near=float(rng.uniform(0.5, 3.0)),
                 far=30)
    return Scene(render=RenderSettings(width=size[0], height=size[1], background=(0.1, 0.1, 0.15, 1)),
                 camera=cam, objects=objects, light_model=model,
                 lights=[light() for _ in range(int(rng.integers(1, 5)))])


def scenes():
    return [("demo", fflight.demo_scene().replace(render=RenderSettings(width=80, height=60))),
            *((f"random{s}", random_scene(s)) for s in (2, 7, 11))]


def _clipped(frame, per_vertex: np.ndarray) -> np.ndarray:
    """A per-input-vertex attribute at every clipped vertex: (1 − t)·a[src0] + t·a[src1]."""
    t = frame.t[:, None]
    return (1.0 - t) * per_vertex[frame.src[:, 0]] + t * per_vertex[frame.src[:, 1]]


def _vertex_sums(frame, face):
    """(N, 3) unclamped sums, (N, 3) primary and (N, 3) secondary sums per input vertex."""
    out = []
    for g in frame.objects:
        t = shade_reference(g.lighting, g.eye, g.normal, face=face, colors=g.colors, terms=True).terms
        out.append(np.concatenate([t.unclamped, t.e_cm + t.a_cm_a_cs + (t.ambient + t.diffuse).sum(0),
                                   t.specular.sum(0)], axis=1))
    return np.concatenate(out)


def reconstruct(image):
    """(mask, unclamped (K, 3), fits (K,) bool) in GL row-major pixel order: the sum of the
    terms, and where no clamp of the picture's applies."""
    frame = image.info["frame"]
    tri = frame.fragments.tri
    mask = tri >= 0
    t = tri[mask]
    bary = frame.fragments.bary[mask].astype(np.float64)
    two = frame.objects[0].lighting.light_model.two_side
    back = ~frame.front[t] if two else np.zeros(t.shape, bool)
    sep = frame.objects[0].lighting.light_model.separate_specular
    inside = lambda a: np.all((a >= 0) & (a <= 1), axis=-1)  # noqa: E731
    out = np.zeros((t.shape[0], 9))
    fits = np.zeros(t.shape[0], bool)
    if frame.shading == "phong":
        V = np.concatenate([g.eye[:, :3] / g.eye[:, 3:] for g in frame.objects])
        Nn = np.concatenate([g.normal for g in frame.objects])
        C = np.concatenate([g.colors if g.colors is not None else np.ones((g.eye.shape[0], 4)) for g in frame.objects])
        at = lambda a: np.einsum("kj,kjc->kc", bary, _clipped(frame, a)[frame.tris[t]])  # noqa: E731
        P, Nf, Cf = at(V), at(Nn), at(C)
        Nf = Nf / np.linalg.norm(Nf, axis=1, keepdims=True)
        obj = frame.tri_object[t]
        for k, g in enumerate(frame.objects):
            for face, sel in (("front", ~back), ("back", back)):
                sel = sel & (obj == k)
                if sel.any():
                    r = shade_reference(g.lighting, np.c_[P[sel], np.ones(sel.sum())], Nf[sel], face=face,
                                        colors=Cf[sel] if g.colors is not None else None, terms=True).terms
                    out[sel] = np.c_[r.unclamped, r.e_cm + r.a_cm_a_cs + (r.ambient + r.diffuse).sum(0),
                                     r.specular.sum(0)]
        fits = inside(out[:, 3:6]) & inside(out[:, 6:9]) & inside(out[:, :3]) if sep else inside(out[:, :3])
        return mask, out[:, :3], fits
    for face, sel in (("front", ~back), ("back", back)):
        if not sel.any():
            continue
        sums = _vertex_sums(frame, face)
        ok = (inside(sums[:, 3:6]) & inside(sums[:, 6:9])) if sep else inside(sums[:, :3])
        if frame.shading == "flat":
            v = frame.input_tris[frame.tri_src[t[sel]], 2]
            out[sel] = sums[v]
            fits[sel] = ok[v]
        else:
            cv = frame.tris[t[sel]]
            out[sel] = np.einsum("kj,kjc->kc", bary[sel], _clipped(frame, sums)[cv])
            # a clipped vertex mixes two clamped colours: both must be unclamped
            okc = ok[frame.src[:, 0]] & ok[frame.src[:, 1]]
            fits[sel] = okc[cv].all(axis=1)
    fits &= inside(out[:, :3])
    return mask, out[:, :3], fits


@pytest.mark.parametrize("shading", SHADINGS)
@pytest.mark.parametrize("name,scene", scenes(), ids=[n for n, _ in scenes()])
def test_colour_terms_add_up_to_the_unclamped_picture(name, scene, shading):
    image = fflight.render(scene, shading=shading, terms=True)
    T = image.terms
    mask, want, fits = reconstruct(image)
    total = T.e_cm + T.a_cm_a_cs + T.ambient.sum(0) + T.diffuse.sum(0) + T.specular.sum(0)
    got = total[::-1][mask]                                    # GL row order, like the reconstruction
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(T.mask[::-1], mask)
    assert np.all(total[~T.mask] == 0)
    # where no clamp applies, the sum is the picture itself (float32 kernels: 2e-5)
    picture = np.asarray(image)[::-1][mask][:, :3]
    assert fits.mean() > 0.2, f"only {fits.mean():.0%} of the pixels are unclamped"
    np.testing.assert_allclose(got[fits], picture[fits], rtol=0, atol=5e-5)
    np.testing.assert_array_equal(T.picture, np.asarray(image))


@pytest.mark.parametrize("shading", ("flat", "phong"))
def test_factors_multiply_to_the_colour_terms_at_one_point(shading):
    # one object, no colour material: every pixel's terms come from one evaluation, so
    # diffuse = att·spot·(n⊙VP)·d_cm*d_cl and specular = att·spot·spec·s_cm*s_cl exactly
    s = random_scene(7)
    s = s.replace(objects=s.objects[:1], lights=[*s.lights, Light(position=(0.3, 0.2, 2.0, 1.0), spot_cutoff=30,
                                                                  spot_direction=(0, 0, -1), diffuse=(1, 1, 1, 1),
                                                                  specular=(1, 1, 1, 1), linear_attenuation=0.2)])
    s = s.replace(objects=(s.objects[0].__class__(**{**s.objects[0].__dict__, "color_material": None}),),
                  light_model=LightModel(two_side=False, local_viewer=True))
    T = fflight.render(s, shading=shading, terms=True).terms
    m = s.objects[0].material
    lights = s.lights
    for l, i in enumerate(T.light_index):
        w = (T.att[l] * T.spot[l])[..., None]
        dd = np.asarray(m.diffuse[:3]) * np.asarray(lights[i].diffuse[:3])
        ss = np.asarray(m.specular[:3]) * np.asarray(lights[i].specular[:3])
        np.testing.assert_allclose(T.diffuse[l], w * T.n_dot_VP[l][..., None] * dd, atol=1e-12)
        np.testing.assert_allclose(T.specular[l], w * T.spec[l][..., None] * ss, atol=1e-12)
        np.testing.assert_allclose(T.spec[l], T.f[l] * T.n_dot_h[l] ** m.shininess, atol=1e-12)
        np.testing.assert_allclose(T.ambient[l], w * np.asarray(m.ambient[:3]) * np.asarray(lights[i].ambient[:3]),
                                   atol=1e-12)
    assert T.spot[-1][T.mask].min() == 0.0 and T.spot[-1].max() > 0.5     # the cone's edge is in view


def test_save_writes_every_term_and_the_sheet(tmp_path):
    import dataclasses
    demo = fflight.demo_scene()
    bright = dataclasses.replace(demo.lights[1], constant_attenuation=0.02, linear_attenuation=0.0,
                                 quadratic_attenuation=0.05)               # att_1 well above 1 on the objects
    image = fflight.render(demo.replace(lights=(demo.lights[0], bright, demo.lights[2])), width=48, height=36,
                           terms=True)
    T = image.terms
    paths = T.save(tmp_path)
    names = {p.name for p in paths}
    assert {"sheet.png", "terms.json", "e_cm.png", "a_cm_a_cs.png", "picture.png"} <= names
    for i in T.light_index:
        kinds = ("ambient", "diffuse", "specular", "att", "spot", "n_dot_VP", "spec")
        assert {f"light{i}_{k}.png" for k in kinds} <= names
    png = PILImage.open(tmp_path / "light0_diffuse.png")
    assert png.size == (48, 36) and png.mode == "RGBA"
    rgba = np.asarray(png)
    np.testing.assert_array_equal(rgba[..., 3] == 255, T.mask)
    want = np.rint(np.clip(T.diffuse[0], 0, 1) * 255)
    np.testing.assert_array_equal(rgba[..., :3][T.mask], want[T.mask])
    index = json.loads((tmp_path / "terms.json").read_text("utf-8"))
    att1 = next(f for f in index["files"] if f["file"] == "light1_att.png")
    assert T.att[1][T.mask].max() > 2
    assert att1["shown_scaled_by"] == pytest.approx(1 / T.att[1][T.mask].max())
    gray = np.asarray(PILImage.open(tmp_path / "light1_att.png"))[..., 0]
    np.testing.assert_array_equal(gray[T.mask], np.rint(T.att[1][T.mask] * att1["shown_scaled_by"] * 255))
    sheet = PILImage.open(tmp_path / "sheet.png")
    assert sheet.width > 7 * 48 and sheet.height > 4 * 36
    assert PILImage.open(io.BytesIO(T._repr_png_())).size == sheet.size
    assert "TermImages(48×36, smooth" in repr(T) and "Blinn (GL)" in repr(T)


def test_cli_render_terms(tmp_path):
    from fflight.cli import main
    out = tmp_path / "t"
    assert main(["render", "--width", "32", "--height", "24", "-o", str(tmp_path / "r.png"), "--terms", str(out),
                 "--shading", "flat"]) == 0
    assert (out / "sheet.png").is_file() and (out / "light2_spot.png").is_file()
    assert json.loads((out / "terms.json").read_text("utf-8"))["shading"] == "flat"


def test_empty_scene_has_empty_terms():
    T = fflight.render(Scene(render=RenderSettings(width=8, height=6), lights=[Light()]), terms=True).terms
    assert T.ambient.shape == (1, 6, 8, 3) and not T.mask.any() and np.all(T.unclamped == 0)
