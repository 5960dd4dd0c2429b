"""``fflight explain``: the numbers it prints are the picture's, and a hand computation's."""

import json
import math

import numpy as np
import pytest
from test_terms import random_scene

import fflight
from fflight import Light, Lighting, LightModel, Material
from fflight.cli import main
from fflight.explain import explain_pixel, explain_vertex
from fflight.scene import save_scene
from fflight.scene.document import RenderSettings

def _scenes():
    demo = fflight.demo_scene().replace(render=RenderSettings(width=80, height=60))
    return [("demo", demo), ("random2", random_scene(2)), ("random11", random_scene(11))]


@pytest.mark.parametrize("shading", ("smooth", "flat", "phong"))
@pytest.mark.parametrize("name,scene", _scenes(), ids=[n for n, _ in _scenes()])
def test_explained_colour_is_the_rendered_pixel(name, scene, shading):
    image = fflight.render(scene, shading=shading)
    frame = image.info["frame"]
    covered = np.argwhere(frame.fragments.tri[::-1] >= 0)          # (y, x), y down
    rng = np.random.default_rng(5)
    picks = covered[rng.choice(len(covered), size=min(40, len(covered)), replace=False)]
    worst = 0.0
    for y, x in picks:
        ex = explain_pixel(scene, int(x), int(y), image=image)
        d = ex.to_dict()
        assert not d["background"] and d["shading"] == shading
        assert d["window"]["y"] == frame.height - 1 - y
        np.testing.assert_allclose(d["rendered"], np.asarray(image)[y, x])
        diff = np.abs(ex.color - np.asarray(image)[y, x]).max()
        assert diff <= 1 / 255, (x, y, ex.color, np.asarray(image)[y, x])
        assert d["difference"] == pytest.approx(diff)
        worst = max(worst, diff)
        if shading == "smooth":
            np.testing.assert_allclose(sum(d["weights"]), 1.0, atol=1e-6)
            assert len(d["vertices"]) == 3
        elif shading == "flat":
            v = d["provoking_vertex"]["vertex"]
            g = frame.objects[d["object"]]
            np.testing.assert_allclose(d["provoking_vertex"]["explanation"]["position"], g.eye[v])
        else:
            assert d["fragment"]["explanation"]["normal_length"] == pytest.approx(1.0)
    assert worst < 1e-4                                            # float32 kernels vs float64


def test_hand_computed_spotlight():
    # V = (0, 0, -1), n = +z, a positional spotlight at (1, 0, 0) aiming along -x
    light = Light(space="eye", position=(1, 0, 0, 1), spot_direction=(-1, 0, 0), spot_cutoff=60, spot_exponent=2,
                  constant_attenuation=1, linear_attenuation=0.5, quadratic_attenuation=0.25,
                  ambient=(0.1, 0.2, 0.3, 1), diffuse=(1, 0.5, 0.25, 1), specular=(1, 1, 1, 1))
    m = Material(ambient=(0.5, 0.5, 0.5, 1), diffuse=(0.8, 0.6, 0.4, 1), specular=(0.5, 0.5, 0.5, 1),
                 emission=(0.01, 0.02, 0.03, 1), shininess=10)
    lighting = Lighting(lights=[light], material=m, light_model=LightModel(ambient=(0.2, 0.2, 0.2, 1)))
    d = explain_vertex(lighting, [0, 0, -1], [0, 0, 1]).to_dict()
    L = d["lights"][0]
    r2 = math.sqrt(2)
    att = 1 / (1 + 0.5 * r2 + 0.25 * 2)
    x = 1 / r2                                      # (−VP)·ŝ = (−1/√2, 0, −1/√2)·(−1, 0, 0)
    spot = x ** 2                                   # x ≥ cos 60° = 0.5: inside
    n_dot_VP = 1 / r2
    n_dot_h = math.cos(math.radians(22.5))          # ĥ halves VP (45° from n) and +z
    spec = n_dot_h ** 10
    assert L["d"] == pytest.approx(r2) and L["att"] == pytest.approx(att)
    assert L["x"] == pytest.approx(x) and L["cos_cutoff"] == pytest.approx(0.5) and L["inside"]
    assert L["spot"] == pytest.approx(spot) and L["n_dot_VP"] == pytest.approx(n_dot_VP) and L["f"] == 1
    assert L["n_dot_h"] == pytest.approx(n_dot_h) and L["n_dot_h_pow"] == pytest.approx(spec)
    np.testing.assert_allclose(L["h_hat"], [math.sin(math.radians(22.5)), 0, n_dot_h])
    amb = np.array([0.05, 0.1, 0.15])
    dif = n_dot_VP * np.array([0.8, 0.3, 0.1])
    spc = spec * np.array([0.5, 0.5, 0.5])
    np.testing.assert_allclose(L["bracket"]["ambient"], amb)
    np.testing.assert_allclose(L["bracket"]["diffuse"], dif)
    np.testing.assert_allclose(L["bracket"]["specular"], spc)
    assert L["att_spot"] == pytest.approx(att * spot)
    total = att * spot * (amb + dif + spc)
    np.testing.assert_allclose(L["total"], total)
    want = np.array([0.01, 0.02, 0.03]) + 0.5 * 0.2 + total
    np.testing.assert_allclose(d["sum"], want)
    np.testing.assert_allclose(d["color"], [*np.clip(want, 0, 1), 1.0])
    text = " ".join(str(explain_vertex(lighting, [0, 0, -1], [0, 0, 1])).split())      # columns padded
    assert "att_0 = 1/(k0 + k1·d + k2·d²) = 1/(1 + 0.5·1.41421 + 0.25·1.41421²) = 0.453082" in text
    assert f"spot_0 = x^s_rl0 = 0.707107^2 = {spot:.6g}" in text
    assert "cos(c_rl0) = cos(60°) = 0.5" in text


@pytest.mark.parametrize("seed", range(6))
def test_intermediate_values_agree_with_the_reference(seed):
    s = random_scene(seed)
    rng = np.random.default_rng(seed)
    lighting = s.lighting(0)
    for _ in range(5):
        V, n = rng.normal(size=3) - [0, 0, 3], rng.normal(size=3)
        face = "back" if rng.random() < 0.3 else "front"
        d = explain_vertex(lighting, V, n, face=face, color=[*rng.uniform(0, 1, 3), 1]).to_dict()
        nn = np.array(d["n"])
        for L in d["lights"]:
            if L["positional"]:
                k0, k1, k2 = L["k"]
                assert L["att"] == pytest.approx(1 / (k0 + k1 * L["d"] + k2 * L["d"] ** 2))
            if L["is_spot"]:
                assert L["spot"] == pytest.approx(L["x"] ** L["s_rli"] if L["inside"] else 0.0)
            assert L["n_dot_VP"] == pytest.approx(max(nn @ L["VP_pli"], 0.0))
            assert L["n_dot_h"] == pytest.approx(max(nn @ L["h_hat"], 0.0), abs=1e-12)
            assert L["spec"] == pytest.approx(L["f"] * L["n_dot_h"] ** d["material"]["s_rm"])
        np.testing.assert_allclose(np.sum([L["total"] for L in d["lights"]], axis=0) + d["e_cm"] + d["a_cm_a_cs"],
                                   d["sum"], atol=1e-12)


def test_background_and_outside_pixels(capsys):
    scene = fflight.demo_scene()
    ex = explain_pixel(scene, 2, 2, width=40, height=30)
    assert ex.background and "shows the background" in str(ex)
    np.testing.assert_allclose(ex.rendered, [0.06, 0.07, 0.09, 1.0], atol=1e-7)
    with pytest.raises(ValueError, match="outside the 40×30 picture"):
        explain_pixel(scene, 40, 0, width=40, height=30)
    assert main(["explain", "--pixel", "2", "2", "--width", "40", "--height", "30"]) == 0
    assert "shows the background" in capsys.readouterr().out
    assert main(["explain", "--pixel", "0", "30", "--width", "40", "--height", "30"]) == 1
    assert "outside" in capsys.readouterr().err
    assert main(["explain", "--position", "0", "0", "-1"]) == 1
    assert "--normal" in capsys.readouterr().err


def test_cli_json_plain_text_and_vertex_with_a_scene(tmp_path, capsys):
    scene = fflight.demo_scene()
    path = tmp_path / "demo.toml"
    save_scene(scene, path)
    assert main(["explain", str(path), "--pixel", "30", "20", "--width", "48", "--height", "36", "--shading",
                 "flat", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert {"pixel", "window", "width", "height", "shading", "specular_model", "gl", "background", "object",
            "mesh", "triangle", "clipped_triangle", "front_facing", "face", "two_side", "z_w", "weights",
            "position", "normal", "provoking_vertex", "color", "rendered", "rendered_8bit", "difference"} == set(d)
    v = d["provoking_vertex"]["explanation"]
    assert {"specular_model", "gl", "face", "position", "V", "normal", "n", "normal_length", "material", "a_cs",
            "local_viewer", "VP_e", "separate_specular", "disabled_lights", "e_cm", "a_cm_a_cs", "lights", "sum",
            "primary_sum", "secondary_sum", "primary", "secondary", "color"} == set(v)
    assert {"index", "positional", "is_spot", "P_pli", "VP_pli", "d", "k", "att", "spot", "n_dot_VP", "f", "h",
            "h_hat", "n_dot_h", "n_dot_h_pow", "spec", "bracket", "att_spot", "contribution",
            "total"} <= set(v["lights"][2])
    # the same vertex through --position: the scene's lights placed by its camera, as in the render
    obj = d["object"]
    args = ["explain", str(path), "--object", str(obj), "--position", *map(str, v["position"][:3]),
            "--normal", *map(str, v["normal"]), "--face", v["face"]]
    assert main(args + ["--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(again["color"], v["color"], atol=1e-12)
    assert main(args) == 0                                       # not a terminal: plain text
    text = " ".join(capsys.readouterr().out.split())
    assert "── light 1: positional" in text and "att_1 = 1/(k0 + k1·d + k2·d²) = 1/(0.2 + 0.3·" in text
    assert "(n⊙VP_pl2)·d_cm∗d_cl2" in text and "light 2 adds" in text


def test_rich_and_html_renderings():
    from rich.console import Console
    ex = explain_pixel(fflight.demo_scene(), 24, 22, width=48, height=36)
    console = Console(record=True, width=160)
    console.print(ex)
    out = console.export_text()
    assert "mixing the three vertices" in out and "att_1" in out and "(n⊙ĥ_0)^s_rm" in out
    assert "<table>" in ex._repr_html_() and "PixelExplanation(pixel (24, 22)" in repr(ex)


def test_phong_specular_is_marked_not_gl_and_uses_the_reflection_vector():
    lighting = Lighting(lights=[Light(position=(0, 0.6, 0.8, 0), specular=(1, 1, 1, 1))],
                        material=Material(specular=(1, 1, 1, 1), shininess=5),
                        light_model=LightModel(local_viewer=True))
    n = np.array([0.0, 0.2, 1.0])
    ex = explain_vertex(lighting, [0.1, 0, -2], n, specular="phong")
    d = ex.to_dict()
    L = d["lights"][0]
    VP = np.array([0, 0.6, 0.8])
    R = 2 * (n @ VP) * n - VP
    np.testing.assert_allclose(L["R"], R)
    VP_e = -np.array([0.1, 0, -2]) / np.linalg.norm([0.1, 0, -2])
    assert L["n_dot_h"] == pytest.approx(max(R @ VP_e, 0))
    assert not d["gl"] and "NOT GL" in str(ex)
    image = fflight.render(fflight.demo_scene(), width=48, height=36, specular="phong", shading="phong")
    covered = np.argwhere(image.info["frame"].fragments.tri[::-1] >= 0)
    for y, x in covered[:: max(1, len(covered) // 15)]:
        e = explain_pixel(fflight.demo_scene(), int(x), int(y), image=image)
        assert e.to_dict()["specular_model"] == "phong" and e.to_dict()["difference"] <= 1 / 255
