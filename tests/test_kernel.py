"""The numba kernel against the NumPy reference (the specification in code).

Random lighting states cover every switch of the equation: 1–8 lights, directional /
positional (w ≠ 1) / spot, attenuation, local viewer, two-sided back faces, separate
specular, colour material (every mode × face), shininess and spot exponents over [0, 128]
including both ends, non-unit normals and w ≠ 1 positions.  float64 must agree within
1e-9, float32 within 2e-5; a failure names the largest difference and where it is.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import fflight
from fflight import ColorMaterial, Light, Lighting, LightModel, Material
from fflight.lighting import _dispatch
from fflight.lighting.prepare import StateKey, prepare, state_key
from fflight.lighting.reference import shade_reference

try:
    from fflight.lighting.api import KERNEL_MIN_VERTICES
except ImportError:  # the module's earlier name
    from fflight.lighting.shade import KERNEL_MIN_VERTICES
from fflight.state.params import COLOR_MATERIAL_FACES, COLOR_MATERIAL_MODES

TOL = {np.float64: 1e-9, np.float32: 2e-5}


# --------------------------------------------------------------------------------------------
# random states and vertices

def _color(rng, lo=-0.2, hi=1.0):
    return tuple(float(c) for c in rng.uniform(lo, hi, 3)) + (float(rng.uniform(0.0, 1.0)),)


def _exponent(rng):
    """Over [0, 128], the ends included often."""
    return float(rng.choice([0.0, 128.0, rng.uniform(0, 4), rng.uniform(0, 128)]))


def random_light(rng) -> Light:
    kind = rng.choice(["directional", "positional", "spot", "directional_spot"])
    direction = rng.normal(size=3)
    if kind.startswith("directional"):
        position = tuple(direction.tolist()) + (0.0,)
    else:
        w = float(rng.choice([1.0, rng.uniform(0.5, 2.0), -rng.uniform(0.5, 2.0)]))
        xyz = np.array([rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-8, 3)])
        position = tuple((xyz * w).tolist()) + (w,)
    kw = {}
    if kind.endswith("spot"):
        kw["spot_cutoff"] = float(rng.choice([0.0, 90.0, rng.uniform(5, 90), rng.uniform(30, 90)]))
        kw["spot_exponent"] = _exponent(rng)
        kw["spot_direction"] = tuple(rng.normal(size=3).tolist())
    att = rng.choice(["none", "some", "all"])
    if att == "some":
        kw.update(constant_attenuation=float(rng.uniform(0.2, 2)), linear_attenuation=float(rng.uniform(0, 0.3)),
                  quadratic_attenuation=float(rng.uniform(0, 0.1)))
    elif att == "all":
        kw.update(constant_attenuation=float(rng.uniform(0.5, 1.5)), linear_attenuation=float(rng.uniform(0.01, 0.3)),
                  quadratic_attenuation=float(rng.uniform(0.01, 0.1)))
    return Light(position=position, ambient=_color(rng, -0.1, 0.3), diffuse=_color(rng), specular=_color(rng),
                 enabled=bool(rng.uniform() > 0.1), **kw)


def random_material(rng) -> Material:
    return Material(ambient=_color(rng), diffuse=_color(rng), specular=_color(rng), emission=_color(rng, 0, 0.3),
                    shininess=_exponent(rng))


def random_lighting(rng) -> Lighting:
    lights = [random_light(rng) for _ in range(int(rng.integers(1, 9)))]
    if not any(light.enabled for light in lights):
        lights[0] = Light(**{**lights[0].__dict__, "enabled": True})
    cm = None
    if rng.uniform() < 0.4:
        cm = ColorMaterial(face=str(rng.choice(COLOR_MATERIAL_FACES)), mode=str(rng.choice(COLOR_MATERIAL_MODES)))
    return Lighting(
        lights=lights, material=random_material(rng),
        back_material=random_material(rng) if rng.uniform() < 0.5 else None,
        light_model=LightModel(ambient=_color(rng, 0, 0.4), local_viewer=bool(rng.uniform() < 0.5),
                               two_side=bool(rng.uniform() < 0.5),
                               color_control=str(rng.choice(["single_color", "separate_specular_color"]))),
        color_material=cm)


def random_vertices(rng, N: int, dtype):
    """(V (N, 3|4), n (N, 3), colours (N, 4) or None), exactly representable in ``dtype``."""
    V = np.c_[rng.uniform(-4, 4, (N, 2)), rng.uniform(-10, -0.5, N)]
    if rng.uniform() < 0.5:                               # homogeneous, w ≠ 1
        w = rng.choice([-1.0, 1.0], N) * rng.uniform(0.5, 2.0, N)
        V = np.c_[V * w[:, None], w]
    n = rng.normal(size=(N, 3))
    # non-unit normals; longer than 1 only in float64: with |n| > 1, (n ⊙ ĥ)^s_rm reaches
    # 1.5^128 ≈ 1e22, and float32 cannot hold a sum of such terms (negative lights
    # cancelling them) to 2e-5 — nor can any float32 GL
    longest = 1.5 if dtype == np.float64 else 1.0
    n *= (rng.uniform(0.5, longest, N) / np.linalg.norm(n, axis=1))[:, None]
    C = rng.uniform(0, 1, (N, 4)) if rng.uniform() < 0.7 else None
    cast = lambda a: None if a is None else a.astype(dtype)  # noqa: E731
    return cast(V), cast(n), cast(C)


def reference(lighting, V, n, face, C):
    V = V.astype(np.float64)
    if V.shape[1] == 3:
        V = np.c_[V, np.ones(len(V))]
    return shade_reference(lighting, V, n.astype(np.float64), face=face,
                           colors=None if C is None else C.astype(np.float64))


def assert_close(got, want, tol, what=""):
    """Max |got − want| ≤ tol, else name the largest difference and where it is."""
    got, want = np.asarray(got, dtype=np.float64), np.asarray(want, dtype=np.float64)
    assert got.shape == want.shape, f"{what}: shape {got.shape} != {want.shape}"
    assert not np.isnan(got).any(), f"{what}: NaN at {np.argwhere(np.isnan(got))[:5].tolist()}"
    diff = np.abs(got - want)
    worst = np.unravel_index(np.argmax(diff), diff.shape)
    assert diff[worst] <= tol, (f"{what}: max |kernel - reference| = {diff[worst]:.3g} > {tol:g} at "
                                f"[vertex {worst[0]}, channel {worst[1]}]: kernel {got[worst]!r}, "
                                f"reference {want[worst]!r}")
    return float(diff[worst])


# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_kernel_matches_reference_on_random_states(dtype):
    rng = np.random.default_rng(20240601 if dtype == np.float64 else 424242)
    worst = 0.0
    for case in range(60):
        lighting = random_lighting(rng)
        N = int(rng.integers(1, 600))
        V, n, C = random_vertices(rng, N, dtype)
        face = str(rng.choice(["front", "back"]))
        got = fflight.shade(lighting, V, n, face=face, colors=C, backend="kernel")
        want = reference(lighting, V, n, face, C)
        assert got.primary.dtype == dtype and got.secondary.dtype == dtype
        what = f"case {case} ({np.dtype(dtype).name}, face={face}, key={state_key(lighting, face, C is not None)})"
        worst = max(worst, assert_close(got.primary, want.primary, TOL[dtype], what + " primary"),
                    assert_close(got.secondary, want.secondary, TOL[dtype], what + " secondary"))
    print(f"largest difference, {np.dtype(dtype).name}: {worst:.3g}")


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_kernel_benchmark_state(dtype):
    """The benchmark's shape of state (8 attenuated positional spots, local viewer, specular)."""
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "bench"))
    try:
        from shade_kernel import workload
    finally:
        sys.path.pop(0)
    lighting, V, n = workload(5000, 8, dtype, seed=3)
    got = fflight.shade(lighting, V, n, backend="kernel")
    want = reference(lighting, V, n, "front", None)
    assert_close(got.primary, want.primary, TOL[dtype], "primary")
    assert_close(got.secondary, want.secondary, TOL[dtype], "secondary")
    assert want.secondary[:, :3].max() > 0.5 and want.primary[:, :3].std() > 0.05   # the test sees light


def test_auto_backend_uses_kernel_from_threshold(monkeypatch):
    calls = []
    real = _dispatch.shade_kernel

    def spy(*args, **kw):
        calls.append(args[1].shape[0])
        return real(*args, **kw)

    monkeypatch.setattr(_dispatch, "shade_kernel", spy)
    rng = np.random.default_rng(7)
    lighting = random_lighting(rng)
    for N, kernel in ((KERNEL_MIN_VERTICES - 1, False), (KERNEL_MIN_VERTICES, True)):
        V, n, _ = random_vertices(rng, N, np.float32)
        calls.clear()
        got = fflight.shade(lighting, V, n, backend="auto")
        assert calls == ([N] if kernel else [])
        assert got.primary.dtype == (np.float32 if kernel else np.float64)
        want = reference(lighting, V, n, "front", None)
        assert_close(got.primary, want.primary, TOL[np.float32], f"auto, N={N}")
    calls.clear()
    fflight.shade(lighting, V, n, backend="auto", terms=True)      # terms come from the reference
    assert calls == []


def test_mixed_and_integer_dtypes_use_float64():
    rng = np.random.default_rng(11)
    lighting = random_lighting(rng)
    V, n, _ = random_vertices(rng, 50, np.float64)
    for V_, n_ in ((V.astype(np.float32), n), (V, n.astype(np.float32)), (np.round(V).astype(np.int64), n)):
        got = fflight.shade(lighting, V_, n_, backend="kernel")
        assert got.primary.dtype == np.float64
        assert_close(got.primary, reference(lighting, V_, n_, "front", None).primary, TOL[np.float64], "mixed")


def test_non_contiguous_input_and_rgb_colors():
    rng = np.random.default_rng(12)
    lighting = Lighting(lights=[Light.point((1, 2, 0), diffuse=(1, 0.5, 0.2, 1))],
                        color_material=ColorMaterial())
    V, n, _ = random_vertices(rng, 300, np.float64)
    big = np.zeros((300, 8))
    big[:, 1:4] = n
    C = rng.uniform(0, 1, (300, 3))
    got = fflight.shade(lighting, V, big[:, 1:4], colors=C, backend="kernel")
    want = reference(lighting, V, n, "front", np.c_[C, np.ones(300)])
    assert_close(got.primary, want.primary, TOL[np.float64], "non-contiguous")


def test_empty_and_no_lights():
    lighting = Lighting()                                  # no light enabled: the base colour
    V = np.zeros((0, 3), np.float32)
    got = fflight.shade(lighting, V, V, backend="kernel")
    assert got.primary.shape == (0, 4) and got.secondary.shape == (0, 4)
    V = np.array([[0, 0, -1]], np.float32)
    got = fflight.shade(lighting, V, np.array([[0, 0, 1]], np.float32), backend="kernel")
    np.testing.assert_allclose(got.primary, [[0.04, 0.04, 0.04, 1.0]], atol=1e-7)


def test_state_key_is_structure_only():
    a = Lighting(lights=[Light.spot((0, 0, 0), (0, 0, -1), 30, quadratic_attenuation=0.1), Light()],
                 light_model=LightModel(local_viewer=True))
    b = Lighting(lights=[Light.spot((5, 1, 0), (1, 0, -1), 60, exponent=3, linear_attenuation=2,
                                    diffuse=(0.1, 0.2, 0.3, 1)), Light(position=(1, 1, 1, 0))],
                 light_model=LightModel(local_viewer=True, ambient=(0, 0, 0, 1)))
    ka, kb = state_key(a), state_key(b)
    assert isinstance(ka, StateKey) and ka == kb and hash(ka) == hash(kb)
    assert ka.n_lights == 2 and ka.lights[0].spot and ka.lights[0].attenuated and not ka.lights[1].positional
    cm = Lighting(lights=[Light()], color_material=ColorMaterial(face="back", mode="specular"))
    assert state_key(cm, "front", True).color_material is None
    assert state_key(cm, "back", True).color_material == "specular"
    assert state_key(cm, "back", False).color_material is None
    p32, p64 = prepare(a, "front", np.float32), prepare(a, "front", np.float64)
    assert p32.lights.dtype == np.float32 and p64.material.dtype == np.float64
    assert prepare(a, "front", np.float32) is p32           # cached per state


def test_kernel_runs_without_jit():
    """NUMBA_DISABLE_JIT=1 runs the kernel bodies as plain Python, with the same numbers."""
    code = r"""
import numpy as np, fflight
from fflight.lighting.reference import shade_reference
rng = np.random.default_rng(5)
L = fflight.Lighting(lights=[fflight.Light.spot((1, 1, 0), (0, 0, -1), 60, exponent=10, linear_attenuation=0.2),
                             fflight.Light(position=(0, 1, 1, 0))],
                     material=fflight.Material(specular=(1, 1, 1, 1), shininess=30),
                     light_model=fflight.LightModel(local_viewer=True, color_control="separate_specular_color"))
V = np.c_[rng.uniform(-2, 2, (20, 2)), rng.uniform(-6, -1, 20)]
n = rng.normal(size=(20, 3))
for dt, tol in ((np.float64, 1e-9), (np.float32, 2e-5)):
    got = fflight.shade(L, V.astype(dt), n.astype(dt), backend="kernel")
    want = shade_reference(L, np.c_[V.astype(dt), np.ones(20)], n.astype(dt).astype(float))
    d = max(abs(got.primary - want.primary).max(), abs(got.secondary - want.secondary).max())
    assert d <= tol, (dt, d)
print("ok")
"""
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    src = os.path.join(os.path.dirname(__file__), "..", "src")
    env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")])
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and "ok" in out.stdout, out.stderr[-3000:]
