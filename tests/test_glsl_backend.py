"""The generated GLSL run by a real GL (moderngl, standalone EGL; llvmpipe in CI).

* **The equation at 1e-5.**  Over random states (1–8 lights of every kind, local viewer,
  two-sided, separate specular, colour material, shininess 0..128, GL_NORMALIZE /
  GL_RESCALE_NORMAL, random modelviews), the generated shaders draw into an RGBA32F
  framebuffer and every pixel is compared with ``fflight.shade(…, backend="reference")``
  (float64) at the same vertex or fragment:

  - smooth: one GL_POINT per vertex at a pixel centre (the vertex stage's front colour,
    no interpolation);
  - flat: per pixel a small triangle, counter-clockwise (front) and clockwise (back), whose
    last vertex — the provoking one — is the vertex lit (both faces of the vertex stage);
  - phong: the same triangles with one normal at all three corners, in a plane of constant
    eye z; the reference is evaluated at the pixel centre's eye position.

  The worst difference is reported in the failure message and printed with ``-s``.
* **Whole pictures**: :func:`fflight.glsl.render_gl` against :func:`fflight.render` (the
  CPU renderer) — the demo scene and random scenes, each shading mode — and against Mesa's
  own fixed-function pipeline (smooth and flat): ≥ 99 % of the covered pixels within 2/255
  in every channel.

Without an EGL context every test here is skipped, unless ``FFLIGHT_REQUIRE_MESA=1``: then
they fail (a CI job meant to run them must not pass by skipping).
"""

from __future__ import annotations

import os

import numpy as np
import pytest

import fflight
from fflight import ColorMaterial, Light, Lighting, LightModel, Material, Scene, SceneObject
from fflight.scene.document import Camera, RenderSettings
from fflight.state.params import COLOR_MATERIAL_FACES, COLOR_MATERIAL_MODES
from fflight.transform import rotate, scale, transform_normals, translate

REQUIRE = os.environ.get("FFLIGHT_REQUIRE_MESA", "") == "1"
TOL = 1e-5
N_STATES = 100
SEED = 20240904


@pytest.fixture(scope="module")
def gl():
    """The backend module with a live context (skip, or fail under FFLIGHT_REQUIRE_MESA=1)."""
    from fflight.glsl import backend
    ok, reason = backend.gl_available()
    if not ok:
        if REQUIRE:
            pytest.fail(f"FFLIGHT_REQUIRE_MESA=1 but no GL context: {reason}", pytrace=False)
        pytest.skip(f"no GL context: {reason}")
    return backend


# -- random states -------------------------------------------------------------------------

def _color(rng, lo=0.0, hi=1.0):
    return tuple(rng.uniform(lo, hi, 3).tolist()) + (float(rng.uniform(0.2, 1.0)),)


def random_light(rng, kind: str) -> Light:
    """A light of ``kind``: 'directional', 'positional', 'spot' or 'directional_spot'."""
    negative = rng.random() < 0.1                      # negative lights are legal
    kw = dict(ambient=_color(rng, -0.3 if negative else 0.0, 0.3),
              diffuse=_color(rng, -0.3 if negative else 0.0, 1.0),
              specular=_color(rng, 0.0, 1.0))
    if kind.startswith("directional"):
        kw["position"] = tuple(rng.normal(size=3).tolist()) + (0.0,)
    else:
        w = 1.0 if rng.random() < 0.7 else float(rng.uniform(0.5, 2.0))
        kw["position"] = tuple((rng.uniform(-6, 6, 3) * w).tolist()) + (w,)
        if rng.random() < 0.6:
            k = rng.uniform(0.0, 1.0, 3) * [1.5, 0.5, 0.2]
            kw.update(constant_attenuation=float(max(k[0], 0.05)), linear_attenuation=float(k[1]),
                      quadratic_attenuation=float(k[2]))
    if kind.endswith("spot"):
        kw["spot_direction"] = tuple(rng.normal(size=3).tolist())
        kw["spot_cutoff"] = float(rng.choice([90.0, rng.uniform(10, 90), rng.uniform(40, 85)]))
        kw["spot_exponent"] = float(rng.choice([0.0, rng.uniform(0, 128), rng.uniform(0, 10)]))
    return Light(**kw)


def random_material(rng) -> Material:
    s_rm = float(rng.choice([0.0, 128.0, rng.uniform(0, 128), rng.uniform(1, 20)]))
    return Material(ambient=_color(rng), diffuse=_color(rng), specular=_color(rng),
                    emission=_color(rng, 0.0, 0.3), shininess=s_rm)


def random_lighting(rng) -> Lighting:
    n = int(rng.integers(1, 9))
    kinds = ("directional", "positional", "spot", "directional_spot")
    lights = [random_light(rng, kinds[int(rng.integers(0, 4))]) for _ in range(n)]
    if n > 1 and rng.random() < 0.15:
        lights[int(rng.integers(0, n))] = Light(enabled=False)     # not in the key
    lm = LightModel(ambient=_color(rng, 0.0, 0.4), local_viewer=bool(rng.random() < 0.5),
                    two_side=bool(rng.random() < 0.5),
                    color_control="separate_specular_color" if rng.random() < 0.5 else "single_color")
    cm = None
    if rng.random() < 0.35:
        cm = ColorMaterial(face=str(rng.choice(COLOR_MATERIAL_FACES)), mode=str(rng.choice(COLOR_MATERIAL_MODES)))
    back = random_material(rng) if rng.random() < 0.6 else None
    return Lighting(lights=lights, material=random_material(rng), back_material=back, light_model=lm,
                    color_material=cm)


def random_modelview(rng) -> np.ndarray:
    if rng.random() < 0.4:
        return np.eye(4)
    axis = rng.normal(size=3)
    s = rng.uniform(0.5, 2.0, 3) if rng.random() < 0.5 else np.full(3, rng.uniform(0.5, 2.0))
    return translate(*rng.uniform(-1, 1, 3)) @ rotate(rng.uniform(0, 360), *axis) @ scale(*s)


# -- drawing into RGBA32F ------------------------------------------------------------------

W = H = 16
S, ZS = 4.0, 8.0
PROJECTION = np.diag([1 / S, 1 / S, -1 / ZS, 1.0])       # glOrtho(-S, S, -S, S, -ZS, ZS)


def window_to_eye(xw, yw):
    """Eye x, y of window coordinates under PROJECTION (pixel centres are exact)."""
    return S * (2.0 * xw / W - 1.0), S * (2.0 * yw / H - 1.0)


def draw(backend, code, uniforms, pos4, normals, colors, mode):
    """(H, W, 4) float32, window orientation (row 0 at the bottom); -1 where nothing drew."""
    prog = backend.program(code)
    with backend.current() as ctx:
        return _draw(ctx, backend, prog, uniforms, pos4, normals, colors, mode)


def _draw(ctx, backend, prog, uniforms, pos4, normals, colors, mode):
    import moderngl
    fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer((W, H), 4, dtype="f4")])
    fbo.use()
    ctx.viewport = (0, 0, W, H)
    fbo.clear(-1.0, -1.0, -1.0, -1.0)
    ctx.enable_only(moderngl.NOTHING)
    ctx.front_face = "ccw"
    ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION
    backend.set_uniforms(prog, uniforms)
    content, bufs = [], []
    for name, data, fmt in (("position", pos4, "4f"), ("normal", normals, "3f"), ("color", colors, "4f")):
        if prog.get(name, None) is not None:
            bufs.append(ctx.buffer(np.ascontiguousarray(data, np.float32).tobytes()))
            content.append((bufs[-1], fmt, name))
    vao = ctx.vertex_array(prog, content)
    vao.render(mode)
    out = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(H, W, 4).copy()
    for obj in [vao, fbo, *bufs, *fbo.color_attachments]:
        obj.release()
    return out


MAX_MAGNITUDE = 6.0
"""Σ|terms| per channel up to which float32's rounding stays far below TOL."""


def expected(lighting, V, n, colors, face):
    """(want, slack): clamp(primary + secondary) and alpha, what the fragment writes, from
    the float64 reference; and per channel how much float32 rounding may add to TOL.

    The slack is 0 for every well-conditioned vertex.  It is 2⁻²² (two float32 ulps)
    times (a) s_rm·|specular_i| for each light whose n ⊙ ĥ_i exceeds 1 — a normal longer
    than 1, whose power amplifies the dot product's rounding s_rm times and is not bounded
    by 1 — and (b) Σ|terms| where that exceeds MAX_MAGNITUDE.
    """
    r = fflight.shade(lighting, V, n, face=face, colors=colors, terms=True, backend="reference")
    want = np.empty((V.shape[0], 4))
    want[:, :3] = np.clip(r.primary[:, :3] + r.secondary[:, :3], 0.0, 1.0)
    want[:, 3] = r.primary[:, 3]
    t = r.terms
    s_rm = lighting.material_for(face).shininess
    amplified = (s_rm * np.abs(t.specular) * (t.n_dot_h > 1.0)[:, :, None]).sum(axis=0)
    size = np.abs(t.e_cm) + np.abs(t.a_cm_a_cs) + (np.abs(t.ambient) + np.abs(t.diffuse)
                                                   + np.abs(t.specular)).sum(axis=0)
    slack = np.zeros_like(want)
    slack[:, :3] = 2.0 ** -22 * (amplified + np.where(size > MAX_MAGNITUDE, size, 0.0))
    return want, slack


class Case:
    """One random state's geometry: a pixel grid of vertices in eye space."""

    def __init__(self, rng, lighting):
        self.lighting = lighting
        self.M = random_modelview(rng)
        self.flags = dict(normalize=bool(rng.random() < 0.3), rescale_normal=bool(rng.random() < 0.3))
        self.Minv = np.linalg.inv(self.M)
        jj, ii = np.mgrid[0:H, 0:W]
        self.i, self.j = ii.ravel(), jj.ravel()
        N = W * H
        self.z = rng.uniform(-7.0, 7.0, N)
        self.w = np.where(rng.random(N) < 0.7, 1.0, rng.uniform(0.5, 2.0, N))
        d = rng.normal(size=(N, 3))
        self.n_obj = (d / np.linalg.norm(d, axis=1, keepdims=True) * rng.uniform(0.3, 1.7, (N, 1))).astype(np.float32)
        self.colors = rng.uniform(0.0, 1.0, (N, 4)).astype(np.float32)

    def pos4(self, xw, yw):
        """(N, 4) float32 object positions, times a random w, whose eye positions sit at
        window (xw, yw) and eye z."""
        x, y = window_to_eye(xw, yw)
        p = np.stack([x, y, self.z, np.ones_like(x)], axis=1) @ self.Minv.T
        return np.concatenate([p[:, :3] / p[:, 3:] * self.w[:, None], self.w[:, None]], axis=1).astype(np.float32)

    def eye(self, pos4):
        """(N, 4) float64 eye positions of float32 object positions (what GL computes)."""
        return pos4.astype(np.float64) @ self.M.T

    def eye_normals(self):
        return transform_normals(self.M, self.n_obj.astype(np.float64), normalize_=self.flags["normalize"],
                                 rescale=self.flags["rescale_normal"])


def _program(case, shading):
    from fflight.glsl import generate
    return generate(case.lighting, shading=shading, modelview=case.M, projection=PROJECTION, **case.flags)


def run_smooth(backend, case):
    """Points at the pixel centres: the vertex stage's front colour."""
    import moderngl
    p = _program(case, "smooth")
    pos4 = case.pos4(case.i + 0.5, case.j + 0.5)
    img = draw(backend, p.code, p.uniforms, pos4, case.n_obj, case.colors, moderngl.POINTS)
    got = img[case.j, case.i]
    want, slack = expected(case.lighting, case.eye(pos4), case.eye_normals(), case.colors, "front")
    return [("smooth front", got, want, slack)]


# Per pixel (i, j) a triangle over its centre, corners at window (i, j) + these offsets;
# the last corner is the provoking vertex.  Only the pixel's own centre is inside.
CORNERS_CCW = ((1.6, 0.1), (0.1, 1.6), (0.1, 0.1))
CORNERS_CW = ((0.1, 1.6), (1.6, 0.1), (0.1, 0.1))


def _triangles(case, corners):
    """(3N, 4) positions, (3N, 3) normals, (3N, 4) colours: vertex k's triangle at 3k…3k+2."""
    N = W * H
    pos = np.stack([case.pos4(case.i + dx, case.j + dy) for dx, dy in corners], axis=1)
    rep = lambda a: np.repeat(a[:, None], 3, axis=1).reshape(3 * N, -1)  # noqa: E731
    return pos, pos.reshape(3 * N, 4), rep(case.n_obj), rep(case.colors)


def run_flat(backend, case):
    """Front and back triangles; the colour is the last vertex's."""
    import moderngl
    p = _program(case, "flat")
    out = []
    for name, corners in (("front", CORNERS_CCW), ("back", CORNERS_CW)):
        pos, pos4, nrm, col = _triangles(case, corners)
        img = draw(backend, p.code, p.uniforms, pos4, nrm, col, moderngl.TRIANGLES)
        face = "back" if name == "back" and case.lighting.light_model.two_side else "front"
        want, slack = expected(case.lighting, case.eye(pos[:, 2]), case.eye_normals(), case.colors, face)
        out.append((f"flat {name}", img[case.j, case.i], want, slack))
    return out


def run_phong(backend, case):
    """Front and back triangles, one normal per triangle; the equation at the pixel centre's
    eye position (barycentric in window space: the projection is orthographic) and the
    renormalised normal."""
    import moderngl
    p = _program(case, "phong")
    out = []
    n_eye = case.eye_normals()
    n_hat = n_eye / np.maximum(np.linalg.norm(n_eye, axis=1, keepdims=True), 1e-300)
    for name, corners in (("front", CORNERS_CCW), ("back", CORNERS_CW)):
        pos, pos4, nrm, col = _triangles(case, corners)
        img = draw(backend, p.code, p.uniforms, pos4, nrm, col, moderngl.TRIANGLES)
        b = _barycentrics(np.array(corners), np.array([0.5, 0.5]))
        V = sum(b[k] * case.eye(pos[:, k]) for k in range(3))
        face = "back" if name == "back" and case.lighting.light_model.two_side else "front"
        want, slack = expected(case.lighting, V, n_hat, case.colors, face)
        out.append((f"phong {name}", img[case.j, case.i], want, slack))
    return out


def _barycentrics(tri, p):
    (x0, y0), (x1, y1), (x2, y2) = tri
    det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    b1 = ((p[0] - x0) * (y2 - y0) - (x2 - x0) * (p[1] - y0)) / det
    b2 = ((x1 - x0) * (p[1] - y0) - (p[0] - x0) * (y1 - y0)) / det
    return np.array([1.0 - b1 - b2, b1, b2])


def _states():
    rng = np.random.default_rng(SEED)
    return [(k, random_lighting(rng), np.random.default_rng([SEED, k])) for k in range(N_STATES)]


@pytest.mark.parametrize("runner", [run_smooth, run_flat, run_phong], ids=["smooth", "flat", "phong"])
def test_equation_matches_reference_at_1e5(gl, runner):
    worst, worst_slack = (0.0, None), (0.0, None)
    failures, n_strict, n_all = [], 0, 0
    for k, lighting, rng in _states():
        case = Case(rng, lighting)
        for name, got, want, slack in runner(gl, case):
            assert np.all(got[:, 0] >= 0.0), f"state {k} {name}: a pixel was not drawn"
            assert np.all(np.isfinite(got)), f"state {k} {name}: not finite"
            diff = np.abs(got - want)
            strict = np.all(slack == 0.0, axis=1)
            n_strict += int(strict.sum())
            n_all += len(strict)
            for mask, (d0, _), label in ((strict, worst, "strict"), (~strict, worst_slack, "slack")):
                d = np.where(mask[:, None], diff, 0.0)
                if d.max() > d0:
                    v, c = np.unravel_index(int(np.argmax(d)), d.shape)
                    entry = (float(d.max()), f"state {k} {name}, vertex {v} channel {c}: GL {got[v, c]:.7f}, "
                                             f"reference {want[v, c]:.7f}, allowed {TOL + slack[v, c]:.2e}")
                    if label == "strict":
                        worst = entry
                    else:
                        worst_slack = entry
            if np.any(diff > TOL + slack):
                failures.append((k, name, float((diff - slack).max())))
    print(f"\n{runner.__name__}: worst |GL − reference| = {worst[0]:.2e} over {n_strict} of {n_all} "
          f"vertices ({worst[1]}); the other {n_all - n_strict} (float32-amplified): {worst_slack[0]:.2e} "
          f"({worst_slack[1]})")
    assert n_strict >= 0.9 * n_all
    assert not failures, (f"{len(failures)} draws over {TOL:g}; worst {worst[0]:.3e} at {worst[1]}; "
                          f"first: {failures[:5]}")


def test_degenerate_geometry_gives_no_nan(gl):
    """A vertex on a positional light, a zero normal, k = (0, 0, 0), a light straight
    behind the vertex, and a long normal whose (n ⊙ ĥ)^128 overflows float32 under a spot
    that excludes the vertex (0·∞): finite, and equal to the reference."""
    import moderngl
    from fflight.glsl import generate
    lights = [Light.point((0, 0, -2), constant_attenuation=0.0),             # V exactly on the light
              Light.point((0, 0, -2), constant_attenuation=0.0, linear_attenuation=0.0,
                          quadratic_attenuation=0.0, diffuse=(0.2, 0.1, 0.0, 1)),
              Light.spot((0, 0, 0), (0, 0, -1), 90.0, 0.0, specular=(0.5, 0.5, 0.5, 1)),
              Light(position=(0, 0, -1, 0)),                                 # behind: ĥ = 0
              Light.spot((0, 0, 0), (0, 0, 1), 10.0, 2.0, constant_attenuation=0.0)]   # spot_i = 0
    for s_rm in (0.0, 10.0, 128.0):
        lighting = Lighting(lights=lights, material=Material(specular=(1, 1, 1, 1), shininess=s_rm),
                            light_model=LightModel(local_viewer=True))
        V = np.array([[0.0, 0, -2, 1], [0.0, 0, -1, 1], [0.5, 0.5, -2, 1], [0.0, 0, -3, 1]])
        n = np.array([[0.0, 0, 1], [0.0, 0, 0], [0.0, 0, 1], [0.0, 0, 3.0]])
        for k in range(len(V)):
            # a projection that puts this vertex at the centre of pixel (0, 0)
            proj = np.zeros((4, 4))
            proj[0, 3], proj[1, 3], proj[3, 3] = 1.0 / W - 1.0, 1.0 / H - 1.0, 1.0
            p = generate(lighting, shading="smooth", projection=proj)
            img = draw(gl, p.code, p.uniforms, V[k:k + 1], n[k:k + 1], np.ones((1, 4)), moderngl.POINTS)
            got = img[0, 0]
            assert np.all(np.isfinite(got)), (s_rm, k, got)
            want = expected(lighting, V[k:k + 1], n[k:k + 1], None, "front")[0][0]
            np.testing.assert_allclose(got, want, atol=TOL, err_msg=f"s_rm={s_rm}, vertex {k}")


# -- whole pictures --------------------------------------------------------------------------

def _agreement(a, b):
    """Fraction of the *covered* pixels (not the background in either picture) whose every
    channel is within 2/255 (8-bit values), and the worst difference anywhere."""
    qa = np.rint(np.clip(np.asarray(a, np.float64), 0, 1) * 255).astype(int)
    qb = np.rint(np.clip(np.asarray(b, np.float64), 0, 1) * 255).astype(int)
    d = np.abs(qa - qb).max(axis=-1)
    covered = np.any(qa != qa[0, 0], axis=-1) | np.any(qb != qb[0, 0], axis=-1)
    assert covered.mean() > 0.05, "the picture is (nearly) blank"
    return float((d[covered] <= 2).mean()), int(d.max())


def random_scene(rng) -> Scene:
    lighting = random_lighting(rng)
    objects = []
    for _ in range(int(rng.integers(1, 4))):
        mesh = str(rng.choice(["sphere", "torus", "teapot", "cube", "plane"]))
        opts = {"sphere": {"subdivisions": 24, "open_angle": float(rng.choice([0.0, 60.0]))},
                "torus": {"subdivisions": 24}, "teapot": {"subdivisions": 6}, "cube": {},
                "plane": {"subdivisions": 8}}[mesh]
        objects.append(SceneObject(
            mesh=mesh, mesh_options=opts,
            transform=({"translate": rng.uniform(-1.2, 1.2, 3).tolist()},
                       {"rotate": [float(rng.uniform(0, 360))] + rng.normal(size=3).tolist()},
                       {"scale": [float(rng.uniform(0.7, 1.2))] * 3}),
            material=random_material(rng), back_material=lighting.back_material,
            color_material=lighting.color_material))
    render = RenderSettings(width=96, height=72, background=_color(rng, 0, 0.3),
                            front_face=str(rng.choice(["ccw", "cw"])),
                            cull_face=str(rng.choice(["none", "none", "back", "front"])),
                            normalize=bool(rng.random() < 0.5))
    camera = Camera(fovy=50.0, near=1.0, far=20.0, eye=tuple(rng.uniform(-1, 1, 2).tolist()) + (4.0,))
    return Scene(render=render, camera=camera, light_model=lighting.light_model,
                 lights=lighting.lights, objects=objects, name="random")


SCENES = ["demo"] + [f"random{k}" for k in range(4)]


def _scene(name):
    if name == "demo":
        return fflight.demo_scene(), dict(width=160, height=120)
    return random_scene(np.random.default_rng([SEED, 7, int(name[6:])])), {}


@pytest.mark.parametrize("shading", ["smooth", "flat", "phong"])
@pytest.mark.parametrize("name", SCENES)
def test_pictures_match_the_cpu_renderer(gl, name, shading):
    scene, size = _scene(name)
    cpu = fflight.render(scene, shading=shading, **size)
    img = gl.render_gl(scene, shading=shading, **size)
    assert img.shape == cpu.shape and img.rgba.dtype == np.float32
    assert img.alpha == cpu.alpha
    frac, worst = _agreement(img, cpu)
    print(f"\n{name} {shading}: {frac:.5%} of pixels within 2/255 (worst {worst}/255)")
    assert frac >= 0.99, f"{name} {shading}: only {frac:.4%} of pixels within 2/255 (worst {worst}/255)"


def test_rgba32f_framebuffer_and_background(gl):
    scene = Scene(render=RenderSettings(width=8, height=4, background=(0.25, 0.5, 1.0, 0.5)))
    img = gl.render_gl(scene, framebuffer="rgba32f")
    assert img.alpha and img.shape == (4, 8, 4)
    np.testing.assert_array_equal(np.asarray(img), np.broadcast_to(np.float32([0.25, 0.5, 1.0, 0.5]), (4, 8, 4)))


def test_orientation_top_row_first(gl):
    """A quad in the top half of the view comes out in the first rows, as the CPU's."""
    obj = SceneObject(mesh="plane", mesh_options={"size": 1.0}, transform=(
        {"translate": [0, 0.5, 0]}, {"rotate": [90, 1, 0, 0]}), material=Material(emission=(1, 1, 1, 1)))
    cam = Camera(projection="ortho", near=0.5, far=10, eye=(0, 0, 3))
    scene = Scene(render=RenderSettings(width=16, height=16), camera=cam, lights=[Light()], objects=[obj])
    img = np.asarray(gl.render_gl(scene))
    np.testing.assert_array_equal(img, np.asarray(fflight.render(scene)))
    assert img[2, 8, 0] == 1.0 and img[13, 8, 0] == 0.0


def test_no_context_error_names_what_is_missing(monkeypatch):
    from fflight.glsl import backend
    monkeypatch.setattr(backend, "_ctx", None)
    monkeypatch.setattr(backend, "_error", "egl: Exception: libEGL.so.1 not found")
    with pytest.raises(backend.GLUnavailable) as e:
        backend.render_gl(fflight.demo_scene())
    msg = str(e.value)
    assert "libEGL" in msg and "--backend cpu" in msg
    assert isinstance(e.value, fflight.FflightError) and isinstance(e.value, RuntimeError)
    assert backend.gl_available() == (False, "egl: Exception: libEGL.so.1 not found")


# -- whole pictures against Mesa's fixed-function pipeline (a child process) -----------------------

MESA_SCRIPT = r'''
import json, sys
import numpy as np
import fflight
from fflight.oracle import mesa
if not mesa.available():
    print(json.dumps({"unavailable": mesa.unavailable_reason()})); sys.exit(0)
from fflight.oracle.mesa_render import render_fixed_function
from fflight.render.geometry import object_mesh
from fflight.scene.mesh import Mesh
jobs = json.loads(open(sys.argv[1]).read())
for k, job in enumerate(jobs):
    scene = fflight.Scene.from_dict(job["scene"])
    meshes = []
    for o in scene.objects:
        m = object_mesh(o, scene.base_dir)
        if o.color_material is not None and m.colors is None:
            # GL's current colour (1, 1, 1, 1) as a colour array: with the current colour
            # alone, Mesa's fixed-function draw keeps the material colours instead
            m = Mesh(positions=m.positions, normals=m.normals, faces=m.faces,
                     colors=np.ones((len(m.positions), 4), np.float32))
        meshes.append(m)
    img = render_fixed_function(scene, shading=job["shading"], meshes=meshes, **job["size"])
    np.save(f"{sys.argv[2]}/{k}.npy", img)
print(json.dumps({"done": len(jobs)}))
'''

def _mesa_scene(name):
    """The scene, with glColorMaterial(GL_BACK, …) under two-sided lighting made
    GL_FRONT_AND_BACK: there Mesa's back colours are wrong (test_conformance's Mesa bugs)."""
    import dataclasses
    scene, size = _scene(name)
    if scene.light_model.two_side:
        objects = tuple(dataclasses.replace(o, color_material=dataclasses.replace(o.color_material, face="front_and_back"))
                        if o.color_material is not None and o.color_material.face == "back" else o
                        for o in scene.objects)
        scene = scene.replace(objects=objects)
    return scene, size


@pytest.fixture(scope="module")
def mesa_pictures(tmp_path_factory):
    """{(scene, shading): Mesa's picture}, drawn by OSMesa in one child process (OSMesa and
    EGL in one process corrupt each other's heap)."""
    import json
    import subprocess
    import sys
    tmp = tmp_path_factory.mktemp("mesa")
    jobs, keys = [], []
    for name in SCENES:
        scene, size = _mesa_scene(name)
        for shading in ("smooth", "flat"):
            jobs.append({"scene": scene.to_dict(), "shading": shading, "size": size})
            keys.append((name, shading))
    (tmp / "jobs.json").write_text(json.dumps(jobs))
    src = os.path.dirname(os.path.dirname(fflight.__file__))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([src, os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-c", MESA_SCRIPT, str(tmp / "jobs.json"), str(tmp)],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    res = json.loads(r.stdout.strip().splitlines()[-1])
    if "unavailable" in res:
        if REQUIRE:
            pytest.fail(f"FFLIGHT_REQUIRE_MESA=1 but Mesa is unavailable: {res['unavailable']}", pytrace=False)
        pytest.skip(f"Mesa is unavailable: {res['unavailable']}")
    return {key: np.load(tmp / f"{k}.npy") for k, key in enumerate(keys)}


@pytest.mark.parametrize("shading", ["smooth", "flat"])
@pytest.mark.parametrize("name", SCENES)
def test_pictures_match_mesa_fixed_function(gl, mesa_pictures, name, shading):
    scene, size = _mesa_scene(name)
    img = gl.render_gl(scene, shading=shading, **size)
    theirs = mesa_pictures[(name, shading)]
    frac, worst = _agreement(img, theirs)
    print(f"\n{name} {shading} vs Mesa: {frac:.5%} of pixels within 2/255 (worst {worst}/255)")
    assert frac >= 0.99, f"{name} {shading}: only {frac:.4%} of pixels within 2/255 of Mesa (worst {worst}/255)"


def test_render_backend_picks(gl, monkeypatch):
    from fflight.glsl import backend
    scene = Scene(render=RenderSettings(width=4, height=4, background=(0.5, 0.5, 0.5, 1)))
    assert backend.render_backend(scene, "gl").info == {"backend": "gl"}
    assert "frame" in backend.render_backend(scene, "cpu").info
    assert backend.render_backend(scene).info == {"backend": "gl"}          # auto, with a context
    steps = []
    backend.render_backend(scene, "gl", progress=steps.append)
    assert steps
    monkeypatch.setattr(backend, "_ctx", None)
    monkeypatch.setattr(backend, "_error", "no EGL here")
    assert "frame" in backend.render_backend(scene, "auto").info            # auto, without: cpu
    with pytest.raises(backend.GLUnavailable, match="--backend cpu"):
        backend.render_backend(scene, "gl")
    with pytest.raises(ValueError):
        backend.render_backend(scene, "vulkan")


def test_powers_are_accurate_near_one(gl):
    """The generated powers against float64 x^s, where llvmpipe's own pow errs by up to
    1.2e-5: x in [0.5, 1.05] (denser near 1), s in [0, 128] — the spot's powz (x ≤ 1, with
    0⁰ = 1 and 0^s = 0) and the specular power as face_terms writes it (capped at POW_MAX)."""
    import moderngl
    from fflight.glsl.emit import POW_MAX, power_functions
    from fflight.glsl.key import FaceKey, LightKey, StateKey
    key = StateKey(lights=(LightKey(True, True, False),), local_viewer=False, separate_specular=False,
                   front=FaceKey(None, False), back=None)
    size = 128
    rng = np.random.default_rng(5)
    N = size * size
    x = np.concatenate([rng.uniform(0.5, 1.05, N // 2), 1 - rng.uniform(0, 0.05, N // 2) ** 2]).astype(np.float32)
    s = np.where(rng.random(N) < 0.5, 128.0, rng.uniform(0, 128, N)).astype(np.float32)
    x[:4], s[:4] = [0, 0, 0, 3], [0, 5, 128, 128]          # 0^0, 0^s, 0^128, 3^128 > POW_MAX
    jj, ii = np.divmod(np.arange(N), size)
    pix = np.stack([(ii + 0.5) / size * 2 - 1, (jj + 0.5) / size * 2 - 1], 1)
    spec = "xs.x > 0.0 ? min(exp2(xs.y * log2z(xs.x)), POW_MAX) : 0.0"   # as face_terms, s_rm > 0
    vs = "\n".join(["#version 330", "in vec2 xs; in vec2 pix; out vec2 r;"] + power_functions(key)
                   + [f"void main() {{ gl_Position = vec4(pix, 0.0, 1.0); r = vec2(powz(xs.x, xs.y), {spec}); }}"])
    fs = "#version 330\nin vec2 r; out vec4 c;\nvoid main() { c = vec4(r, 0.0, 1.0); }"
    with gl.current() as ctx:
        prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
        buf = ctx.buffer(np.concatenate([np.stack([x, s], 1), pix], 1).astype(np.float32).tobytes())
        vao = ctx.vertex_array(prog, [(buf, "2f 2f", "xs", "pix")])
        fbo = ctx.framebuffer([ctx.renderbuffer((size, size), 4, dtype="f4")])
        fbo.use()
        ctx.viewport = (0, 0, size, size)
        fbo.clear()
        vao.render(moderngl.POINTS)
        got = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(size, size, 4)[jj, ii]
        for obj in (vao, buf, fbo, *fbo.color_attachments, prog):
            obj.release()
    want = x.astype(np.float64) ** s.astype(np.float64)
    assert got[:3, 0].tolist() == [1.0, 0.0, 0.0]                     # powz: 0^0 = 1, 0^s = 0
    assert got[1:4, 1].tolist() == [0.0, 0.0, POW_MAX]                # specular: 0^s = 0, capped
    rest = np.arange(N) >= 4
    unit = rest & (want <= 1.0) & (x <= 1.0)
    above = rest & ~unit
    err_spot = np.abs(got[:, 0] - want)[unit]
    err_spec = np.abs(got[:, 1] - want)
    rel = err_spec[above] / want[above]
    print(f"\npowers: worst |powz − x^s| = {err_spot.max():.2e}, specular {err_spec[unit].max():.2e} "
          f"where x^s <= 1, relative {rel.max():.2e} above")
    assert err_spot.max() <= 2e-6 and err_spec[unit].max() <= 2e-6
    assert rel.max() <= 4e-6
