"""The lighting state: GL's initial values, GL's errors, and the scene-format keys."""

import math

import numpy as np
import pytest

import fflight
from fflight import ColorMaterial, Light, Lighting, LightingError, LightModel, Material


def test_initial_values_are_gl_ones():
    l0, l1 = Lighting(lights=[Light(), Light()]).lights
    assert l0.diffuse == l0.specular == (1.0, 1.0, 1.0, 1.0)
    assert l1.diffuse == l1.specular == (0.0, 0.0, 0.0, 1.0)
    for light in (l0, l1):
        assert light.ambient == (0.0, 0.0, 0.0, 1.0)
        assert light.position == (0.0, 0.0, 1.0, 0.0)
        assert light.spot_direction == (0.0, 0.0, -1.0)
        assert (light.spot_exponent, light.spot_cutoff) == (0.0, 180.0)
        assert (light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation) == (1, 0, 0)
    m = Material()
    assert (m.ambient, m.diffuse, m.specular, m.emission, m.shininess) == (
        (0.2, 0.2, 0.2, 1.0), (0.8, 0.8, 0.8, 1.0), (0, 0, 0, 1.0), (0, 0, 0, 1.0), 0.0)
    lm = LightModel()
    assert (lm.ambient, lm.local_viewer, lm.two_side, lm.color_control) == (
        (0.2, 0.2, 0.2, 1.0), False, False, "single_color")
    assert Lighting().lights == ()
    assert Light.initial(0).diffuse == (1, 1, 1, 1) and Light.initial(3).diffuse == (0, 0, 0, 1)


def test_initial_state_shades_like_gl():
    # light 0 from +z on a normal facing it: a_cm*a_cs + d_cm*d_cl0 = 0.04 + 0.8
    r = fflight.shade(Lighting(lights=[Light()]), [[0, 0, -1]], [[0, 0, 1]])
    np.testing.assert_allclose(r.primary, [[0.84, 0.84, 0.84, 1.0]], atol=1e-12)
    np.testing.assert_array_equal(r.secondary, 0)


@pytest.mark.parametrize("kw, path", [
    ({"spot_exponent": 128.5}, "spot_exponent"),
    ({"spot_exponent": -1}, "spot_exponent"),
    ({"spot_cutoff": 90.5}, "spot_cutoff"),
    ({"spot_cutoff": 179.9}, "spot_cutoff"),
    ({"spot_cutoff": -0.1}, "spot_cutoff"),
    ({"constant_attenuation": -1e-9}, "constant_attenuation"),
    ({"linear_attenuation": -1}, "linear_attenuation"),
    ({"quadratic_attenuation": -2}, "quadratic_attenuation"),
])
def test_gl_invalid_value(kw, path):
    with pytest.raises(LightingError) as e:
        Light(**kw)
    assert e.value.path == path
    assert "GL_INVALID_VALUE" in str(e.value)
    assert repr(list(kw.values())[0]) in str(e.value)
    assert isinstance(e.value, ValueError)


def test_boundaries_are_allowed():
    Light(spot_exponent=0), Light(spot_exponent=128), Light(spot_cutoff=0), Light(spot_cutoff=90)
    Light(spot_cutoff=180), Material(shininess=0), Material(shininess=128)
    with pytest.raises(LightingError, match=r"shininess = 128\.01.*\[0, 128\].*GL_INVALID_VALUE"):
        Material(shininess=128.01)


@pytest.mark.parametrize("value", [[1, 2], [1, 2, 3, 4, 5], [1, "a", 3], [1, math.nan, 0], "red", 3,
                                   [1, 2, math.inf, 1], [True, 0, 0]])
def test_bad_colours(value):
    with pytest.raises(LightingError, match="3 or 4 finite numbers"):
        Material(diffuse=value)


def test_colour_of_three_means_alpha_one_and_is_not_clamped():
    assert Material(diffuse=[0.5, 2, -1]).diffuse == (0.5, 2.0, -1.0, 1.0)


@pytest.mark.parametrize("value", [[0, 0, 1], [0, 0, 1, math.nan], [0, 0, 1, 0, 0]])
def test_bad_position_mentions_w(value):
    with pytest.raises(LightingError, match="w = 0 is a directional light, w = 1 a positional one"):
        Light(position=value)


def test_from_dict_paths_and_did_you_mean():
    with pytest.raises(LightingError) as e:
        Lighting.from_dict({"lights": [{}, {}, {"spot_cutoff": 95}]})
    assert e.value.path == "lights[2].spot_cutoff" and e.value.value == 95
    assert str(e.value).startswith("lights[2].spot_cutoff = 95: allowed values are [0, 90] or exactly 180")
    with pytest.raises(LightingError, match=r"lights\[0\]\.difuse: unknown key 'difuse' \(did you mean 'diffuse'\?\)"):
        Lighting.from_dict({"lights": [{"difuse": [1, 1, 1]}]})
    with pytest.raises(LightingError, match=r"metrial.*did you mean 'material'"):
        Lighting.from_dict({"metrial": {}})
    with pytest.raises(LightingError, match=r"material\.shininess = 200"):
        Lighting.from_dict({"material": {"shininess": 200}})
    with pytest.raises(LightingError, match=r"light_model\.color_control = 'separate'.*did you mean"):
        Lighting.from_dict({"light_model": {"color_control": "separate"}})
    with pytest.raises(LightingError, match=r"color_material\.mode"):
        Lighting.from_dict({"color_material": {"mode": "shiny"}})


def test_space_is_accepted_and_round_trip():
    d = {"light_model": {"ambient": [0.1, 0.2, 0.3, 1], "local_viewer": True, "two_side": True,
                         "color_control": "separate_specular_color"},
         "lights": [{"space": "eye", "position": [1, 2, 3, 1], "spot_cutoff": 30, "spot_exponent": 5},
                    {"diffuse": [0.5, 0.5, 0.5]}],
         "material": {"shininess": 10}, "back_material": {"diffuse": [1, 0, 0, 1]},
         "color_material": {"face": "front", "mode": "diffuse"}}
    lighting = Lighting.from_dict(d)
    assert lighting.lights[0].space == "eye" and lighting.lights[1].specular == (0, 0, 0, 1)
    assert Lighting.from_dict(lighting.to_dict()) == lighting
    assert lighting.back.diffuse == (1, 0, 0, 1) and lighting.material_for("front").shininess == 10
    assert lighting.color_material == ColorMaterial(face="front", mode="diffuse")


def test_convenience_constructors_are_one_light_class():
    d = Light.directional([0, 1, 0])
    p = Light.point([1, 2, 3], linear_attenuation=0.5)
    s = Light.spot([0, 5, 0], [0, -1, 0], cutoff=30, exponent=2)
    assert type(d) is type(p) is type(s) is Light
    assert d.position == (0, 1, 0, 0) and not d.is_positional
    assert p.position == (1, 2, 3, 1) and p.is_attenuated and not p.is_spot
    assert s.is_spot and s.spot_cutoff == 30 and s.spot_direction == (0, -1, 0)


def test_any_number_of_lights():
    lighting = Lighting(lights=[Light(diffuse=[0.01, 0.01, 0.01])] * 20)
    r = fflight.shade(lighting, [[0, 0, -1]], [[0, 0, 1]])
    np.testing.assert_allclose(r.primary[0, :3], 0.04 + 20 * 0.8 * 0.01)


def test_phong_specular_is_the_reflection_vector_and_blinn_the_half_vector():
    lighting = Lighting(lights=[Light(position=(0, 0, 1, 0))],
                        material=Material(specular=(1, 1, 1, 1), diffuse=(0, 0, 0, 1), ambient=(0, 0, 0, 1),
                                          shininess=8))
    n = [[0.6, 0.0, 0.8]]
    blinn = fflight.shade(lighting, [[0, 0, -1]], n, terms=True)
    phong = fflight.shade(lighting, [[0, 0, -1]], n, terms=True, specular="phong")
    # ĥ = normalize((0,0,1) + (0,0,1)) = (0,0,1): n⊙ĥ = 0.8.  R = 2(n·VP)n − VP = (0.96, 0, 0.28)
    assert blinn.terms.n_dot_h[0, 0] == pytest.approx(0.8) and phong.terms.n_dot_h[0, 0] == pytest.approx(0.28)
    np.testing.assert_allclose(blinn.primary[0, :3], 0.8 ** 8)
    np.testing.assert_allclose(phong.primary[0, :3], 0.28 ** 8)
    assert phong.terms.specular_model == "phong" and blinn.terms.specular_model == "blinn"
