"""The degenerate cases of fflight.lighting.degenerate give the documented numbers in the
reference and in both kernel dtypes, and never NaN; bad input raises a clear ValueError.

Every case uses the material a_cm = 0.2, d_cm = 0.8, s_cm = 0.5, e_cm = 0 and the scene
ambient a_cs = 0.2, so base = e_cm + a_cm*a_cs = 0.04.
"""

from __future__ import annotations

import numpy as np
import pytest

import fflight
from fflight import Light, Lighting, LightModel, Material
from fflight.lighting.degenerate import DEN_MIN
from fflight.lighting.reference import shade_reference

MATERIAL = Material(ambient=(0.2, 0.2, 0.2, 1), diffuse=(0.8, 0.8, 0.8, 1), specular=(0.5, 0.5, 0.5, 1))
BASE = 0.04
TOL = {"reference": 1e-12, "kernel float64": 1e-12, "kernel float32": 1e-6}


def lit(lights, shininess=0.0, **model) -> Lighting:
    return Lighting(lights=lights, material=Material(**{**MATERIAL.__dict__, "shininess": shininess}),
                    light_model=LightModel(**model))


def every_backend(lighting, V, n, **kw):
    """{name: ShadeResult} of the reference and of the kernel in float64 and float32."""
    V = np.asarray(V, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(n, dtype=np.float64).reshape(-1, 3)
    out = {"reference": shade_reference(lighting, np.c_[V, np.ones(len(V))], n, **kw)}
    for dt in (np.float64, np.float32):
        out[f"kernel {np.dtype(dt).name}"] = fflight.shade(lighting, V.astype(dt), n.astype(dt),
                                                           backend="kernel", **kw)
    return out


def check(lighting, V, n, primary_rgb, secondary_rgb=(0.0, 0.0, 0.0), **kw):
    for name, r in every_backend(lighting, V, n, **kw).items():
        for what, got, want in (("primary", r.primary[0], list(primary_rgb) + [1.0]),
                                ("secondary", r.secondary[0], list(secondary_rgb) + [0.0])):
            assert not np.isnan(got).any(), f"{name} {what} is NaN: {got}"
            np.testing.assert_allclose(got, want, atol=TOL[name], rtol=0, err_msg=f"{name} {what}")


# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("shininess", [0.0, 30.0])
def test_zero_normal_gets_ambient_only(shininess):
    # n = 0: n ⊙ VP = 0, so f = 0: no diffuse and no specular, even with 0⁰ = 1
    light = Light.point((0, 0, 0), ambient=(0.1, 0.2, 0.3, 1), diffuse=(1, 1, 1, 1), specular=(1, 1, 1, 1))
    check(lit([light], shininess, local_viewer=True), [0, 0, -2], [0, 0, 0],
          [BASE + 0.2 * 0.1, BASE + 0.2 * 0.2, BASE + 0.2 * 0.3])


def test_vertex_on_positional_light():
    # VP_pli = normalize(0) = 0: d = 0, att = 1/k0, x = 0, no diffuse or specular
    amb = (0.1, 0.0, -0.1, 1)
    on = dict(ambient=amb, diffuse=(1, 1, 1, 1), specular=(1, 1, 1, 1))
    V, n = [1, 2, -3], [0, 0, 1]
    check(lit([Light.point((1, 2, -3), constant_attenuation=2.0, **on)]), V, n,
          [BASE + 0.2 * 0.1 / 2, BASE, BASE - 0.2 * 0.1 / 2])
    # a spotlight there: x = 0 < cos(45°), so spot = 0
    check(lit([Light.spot((1, 2, -3), (0, 0, -1), 45, **on)]), V, n, [BASE, BASE, BASE])
    # k0 = 0 and d = 0: the denominator is 0, att = 1/DEN_MIN: clamps to the light's sign
    check(lit([Light.point((1, 2, -3), constant_attenuation=0.0, linear_attenuation=1.0,
                           quadratic_attenuation=1.0, **on)]), V, n, [1.0, BASE, 0.0])


def test_all_zero_attenuation():
    light = Light.point((0, 0, 0), ambient=(0.1, 0.0, -0.1, 1), diffuse=(0, 0, 0, 1), specular=(0, 0, 0, 1),
                        constant_attenuation=0.0, linear_attenuation=0.0, quadratic_attenuation=0.0)
    check(lit([light]), [0, 0, -2], [0, 0, 1], [1.0, BASE, 0.0])
    assert 1.0 / DEN_MIN == 2.0 ** 60 and np.isfinite(np.float32(1.0 / DEN_MIN))


@pytest.mark.parametrize("local_viewer", [False, True])
@pytest.mark.parametrize("shininess, spec", [(0.0, 0.5), (10.0, 0.0)])
def test_zero_half_vector(local_viewer, shininess, spec):
    # VP_pli = (0, 0, -1) = −VP_e: h = 0, ĥ = 0, n ⊙ ĥ = 0 and the specular factor is 0^s_rm
    # (1 when s_rm = 0); n = (0, 0, -1) faces the light, so f = 1 and diffuse = 0.8·0.5
    colors = dict(diffuse=(0.5, 0.5, 0.5, 1), specular=(1, 1, 1, 1))
    if local_viewer:                       # VP_e = normalize(−V) = (0, 0, 1); light behind V
        light = Light.point((0, 0, -4), **colors)
    else:                                  # VP_e = (0, 0, 1); a directional light from −z
        light = Light.directional((0, 0, -1), **colors)
    V, n = [0, 0, -2], [0, 0, -1]
    check(lit([light], shininess, local_viewer=local_viewer), V, n, [BASE + 0.4 + spec] * 3)
    check(lit([light], shininess, local_viewer=local_viewer, color_control="separate_specular_color"),
          V, n, [BASE + 0.4] * 3, [spec] * 3)


@pytest.mark.parametrize("cutoff, exponent, on", [(30.0, 0.0, False), (90.0, 0.0, True), (90.0, 5.0, False)])
def test_zero_spot_direction(cutoff, exponent, on):
    # ŝ = normalize(0) = 0, so x = 0: outside a cone narrower than 90°; at 90°, spot = 0^s_rli
    light = Light.spot((0, 0, 0), (0, 0, 0), cutoff, exponent, ambient=(0.1, 0.1, 0.1, 1),
                       diffuse=(0.5, 0.5, 0.5, 1), specular=(0, 0, 0, 1))
    expected = BASE + (0.2 * 0.1 + 0.8 * 0.5 if on else 0.0)
    check(lit([light]), [0, 0, -2], [0, 0, 1], [expected] * 3)


@pytest.mark.parametrize("exponent, on", [(0.0, True), (3.0, False)])
def test_cutoff_90_on_the_boundary_plane(exponent, on):
    # light at the origin pointing down −z, vertex on the x axis: x = (1, 0, 0)·(0, 0, −1) = 0
    # ≥ cos 90° = 0, so the vertex is inside and spot = 0^s_rli (exact in both dtypes)
    light = Light.spot((0, 0, 0), (0, 0, -1), 90.0, exponent, ambient=(0, 0, 0, 1), diffuse=(0.5, 0.5, 0.5, 1),
                       specular=(1, 1, 1, 1))
    # n = (−1, 0, 0) faces the light: n ⊙ VP = 1; infinite viewer: n ⊙ ĥ = 1/√2, s_rm = 0
    expected = BASE + (0.8 * 0.5 + 0.5 * 1.0 if on else 0.0)
    check(lit([light]), [2, 0, 0], [-1, 0, 0], [expected] * 3)


def test_overflow_clamps_to_zero_not_nan():
    # +∞ and −∞ light sums give NaN before clamping, and clamping maps NaN to 0.  Which of
    # ∞ − ∞ (NaN → 0) or ∞ (→ 1) an overflowing sum meets depends on the order and fusing
    # of the operations, so the kernels are only held to a finite colour in [0, 1] there.
    big = dict(diffuse=(0, 0, 0, 1), specular=(0, 0, 0, 1), constant_attenuation=0.0)
    lights = [Light.point((0, 0, -2), ambient=(1e300, 0.1, 0, 1), **big),
              Light.point((0, 0, -2), ambient=(-1e300, 0.1, 0, 1), **big)]
    with np.errstate(over="ignore", invalid="ignore"):
        results = every_backend(lit(lights), [0, 0, -2], [0, 0, 1])
    np.testing.assert_allclose(results["reference"].primary[0], [0.0, 1.0, BASE, 1.0], atol=1e-12)
    for name, r in results.items():
        assert np.isfinite(r.primary).all() and np.isfinite(r.secondary).all(), name
        assert 0.0 <= r.primary[0, 0] <= 1.0, name
        np.testing.assert_allclose(r.primary[0, 1:], [1.0, BASE, 1.0], atol=TOL[name], err_msg=name)


def test_degenerate_batch_never_nan():
    """Every degenerate geometry at once, over many vertices, gives no NaN anywhere."""
    lights = [Light.point((0, 0, -2), constant_attenuation=0, linear_attenuation=0, quadratic_attenuation=0),
              Light.spot((0, 0, -2), (0, 0, 0), 90, 0, specular=(1, 1, 1, 1)),
              Light.directional((0, 0, -1), specular=(1, 1, 1, 1)),
              Light.directional((0, 0, 0), specular=(1, 1, 1, 1))]
    V = np.array([[0, 0, -2], [0, 0, 0], [1, 0, -2], [0, 0, -4]] * 1500, dtype=np.float64)
    n = np.array([[0, 0, 0], [0, 0, -1], [1, 0, 0], [0, 0, 1]] * 1500, dtype=np.float64)
    for shininess in (0.0, 128.0):
        for lv in (False, True):
            for r in every_backend(lit(lights, shininess, local_viewer=lv, color_control="separate_specular_color"),
                                   V, n).values():
                assert np.isfinite(r.primary).all() and np.isfinite(r.secondary).all()


# --------------------------------------------------------------------------------------------
# bad input through fflight.shade

@pytest.mark.parametrize("backend", ["kernel", "auto", "reference"])
def test_bad_input_raises_clear_value_error(backend):
    L = lit([Light()])
    V = np.zeros((5, 3))
    V[:, 2] = -1
    n = np.tile([0.0, 0.0, 1.0], (5, 1))
    cases = [
        ((V, n[:4]), {}, "rows"),
        ((V, np.zeros((5, 4))), {}, "normals"),
        ((np.zeros((5, 2)), n), {}, "positions"),
        ((V[0], n), {}, "positions"),
        ((V, n), {"colors": np.ones((4, 4))}, "colors"),
        ((np.where(np.arange(15).reshape(5, 3) == 4, np.nan, V), n), {}, "not finite"),
        ((V, np.where(np.arange(15).reshape(5, 3) == 7, np.inf, n)), {}, "not finite"),
        ((V, n), {"colors": np.full((5, 4), np.nan)}, "not finite"),
        ((np.c_[V, [1, 1, 0, 1, 1]], n), {}, "w = 0"),
        ((V, n), {"face": "side"}, "face"),
    ]
    for args, kw, words in cases:
        with pytest.raises(ValueError, match=words):
            fflight.shade(L, *args, backend=backend, **kw)
    with pytest.raises(ValueError, match="backend"):
        fflight.shade(L, V, n, backend="gpu")
