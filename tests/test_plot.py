"""``fflight plot`` and ``fflight compare``: the curves are the equation's, the pictures the renders."""

import io

import numpy as np
import pytest
from PIL import Image as PILImage

import fflight
from fflight.cli import main
from fflight.compare import compare_shading, compare_specular
from fflight.output import quantize
from fflight.plot import plot, plot_data


def test_curves_are_the_equation():
    scene = fflight.demo_scene()
    data = plot_data(scene, samples=181)
    assert [c.index for c in data.lights] == [0, 1, 2]
    for c in data.lights:
        light = scene.lights[c.index]
        k0, k1, k2 = light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation
        d = c.distance
        want = 1 / (k0 + k1 * d + k2 * d * d) if light.position[3] != 0 else np.ones_like(d)
        np.testing.assert_allclose(c.att, want, rtol=1e-12)
        x = np.cos(np.radians(c.angle))
        if light.spot_cutoff == 180:
            np.testing.assert_array_equal(c.spot, 1.0)
        else:
            away = np.abs(c.angle - light.spot_cutoff) > 1e-6
            want = np.where(c.angle <= light.spot_cutoff, x ** light.spot_exponent, 0.0)
            np.testing.assert_allclose(c.spot[away], want[away], atol=1e-12)
            assert c.angle[-1] > light.spot_cutoff                      # the cutoff is in the picture
    assert data.lights[1].object_distances.size == len(scene.objects)
    shininess = sorted({o.material.shininess for o in scene.objects} |
                       {o.back_material.shininess for o in scene.objects if o.back_material is not None})
    assert [lobe.shininess for lobe in data.lobes] == shininess
    for lobe in data.lobes:
        t = np.radians(lobe.angle)
        np.testing.assert_allclose(lobe.blinn, np.cos(t) ** lobe.shininess, atol=1e-12)


def test_phong_lobe_is_twice_the_angle():
    for lobe in plot_data(fflight.demo_scene(), samples=91).lobes:
        t = np.radians(lobe.angle)
        np.testing.assert_allclose(lobe.phong, np.maximum(np.cos(2 * t), 0) ** lobe.shininess, atol=1e-12)


def test_figure_draws_the_data_and_writes_a_png(tmp_path):
    scene = fflight.demo_scene()
    out = tmp_path / "plot.png"
    fig = plot(scene, out, dpi=40, samples=64)
    data = plot_data(scene, samples=64)
    lines = {line.get_gid(): line for ax in fig.axes for line in ax.get_lines() if line.get_gid()}
    # light 0 is directional without a spot: said in words; light 1 attenuates; light 2 is a spot
    assert {"att1", "spot2"} <= set(lines) and not {"att0", "spot0", "spot1", "att2"} & set(lines)
    np.testing.assert_array_equal(lines["att1"].get_ydata(), data.lights[1].att)
    np.testing.assert_array_equal(lines["att1"].get_xdata(), data.lights[1].distance)
    np.testing.assert_array_equal(lines["spot2"].get_ydata(), data.lights[2].spot)
    for lobe in data.lobes:
        np.testing.assert_array_equal(lines[f"blinn{lobe.shininess:g}"].get_ydata(), lobe.blinn)
    png = PILImage.open(out)
    assert png.format == "PNG" and png.size == (11 * 40, round((3.0 * 2 + 3.6) * 40))
    titles = " ".join(ax.get_title() for ax in fig.axes)
    assert r"$att_{1} = 1/(k_0 + k_1 d + k_2 d^2)$" in titles and r"$spot_{2} = x^{s_{rl}}$" in titles
    assert main(["plot", "-o", str(tmp_path / "cli.png"), "--dpi", "30"]) == 0
    assert PILImage.open(tmp_path / "cli.png").size == (330, 288)


def _tile(img, k):
    x, y, w, h = img.info["boxes"][k]
    return quantize(np.asarray(img))[y:y + h, x:x + w, :3]


def test_compare_specular_shows_the_two_renders(tmp_path):
    img = compare_specular(fflight.demo_scene(), width=64, height=48)
    blinn, phong = img.info["renders"]
    assert len(img.info["boxes"]) == 3 and blinn.info["specular"] == "blinn" and phong.info["specular"] == "phong"
    np.testing.assert_array_equal(_tile(img, 0), quantize(np.asarray(blinn))[..., :3])
    np.testing.assert_array_equal(_tile(img, 1), quantize(np.asarray(phong))[..., :3])
    np.testing.assert_array_equal(quantize(np.asarray(blinn)),
                                  quantize(np.asarray(fflight.render(fflight.demo_scene(), width=64, height=48))))
    assert main(["compare", "--specular", "--width", "40", "--height", "30", "-o", str(tmp_path / "c.png")]) == 0
    assert PILImage.open(tmp_path / "c.png").width > 3 * 40


def test_phong_specular_changes_only_the_highlights():
    img = compare_specular(fflight.demo_scene(), width=64, height=48)
    b, p = (np.asarray(r) for r in img.info["renders"])
    assert np.abs(p - b).max() > 0.05
    T = fflight.render(fflight.demo_scene(), width=64, height=48, terms=True, specular="phong").terms
    Tb = fflight.render(fflight.demo_scene(), width=64, height=48, terms=True).terms
    assert T.specular_model == "phong"
    np.testing.assert_allclose(T.diffuse, Tb.diffuse, atol=1e-12)
    assert np.abs(T.specular - Tb.specular).max() > 0.05


def test_compare_shading_and_repr_png(tmp_path):
    img = compare_shading(fflight.demo_scene(), width=48, height=36)
    smooth, flat, phong = img.info["renders"]
    assert [r.info["frame"].shading for r in (smooth, flat, phong)] == ["smooth", "flat", "phong"]
    for k, r in enumerate((smooth, flat, phong)):
        np.testing.assert_array_equal(_tile(img, k), quantize(np.asarray(r))[..., :3])
    assert PILImage.open(io.BytesIO(img._repr_png_())).size == (img.shape[1], img.shape[0])
    assert main(["compare", "--shading", "--width", "32", "--height", "24", "-o", str(tmp_path / "s.png")]) == 0
    with pytest.raises(SystemExit):
        main(["compare"])                                  # say what to compare
