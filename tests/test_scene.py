"""Scene files: every key checked, errors that name the file, the key path and what is allowed."""

import json

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fflight
from fflight import LightingError, SceneError
from fflight.scene import demo_scene, load_scene, parse_scene, save_scene, scene_to_toml
from fflight.scene.document import Scene


def test_missing_keys_take_gl_initial_values(tmp_path):
    f = tmp_path / "empty.toml"
    f.write_text("format = 1\n[[lights]]\n[[lights]]\n[[objects]]\nmesh = 'sphere'\n")
    s = load_scene(f)
    assert s.name == "empty" and s.render.width == 640 and s.render.height == 480
    assert s.lights[0].diffuse == (1, 1, 1, 1) and s.lights[1].diffuse == (0, 0, 0, 1)
    assert s.objects[0].material == fflight.Material()
    assert s.camera.eye == (0, 0, 5) and s.camera.fovy == 45


@pytest.mark.parametrize("text, cls, pattern", [
    ("[render]\nwidht = 3", SceneError, r"s\.toml: render\.widht: unknown key 'widht' \(did you mean 'width'\?\)"),
    ("[render]\nwidth = 0", SceneError, r"render\.width = 0: allowed range is \[1, 16384\]"),
    ("[render]\nheight = 20000", SceneError, r"render\.height = 20000"),
    ("[render]\nshading = 'gouraud'", SceneError, r"render\.shading = 'gouraud': allowed values are 'smooth', 'flat', 'phong'"),
    ("[render]\nbackground = [0, 0]", SceneError, r"render\.background"),
    ("[camera]\nprojection = 'fisheye'", SceneError, r"camera\.projection"),
    ("[camera]\neye = [0, 0, 0]\ncenter = [0, 0, 0]", SceneError, r"same point"),
    ("[camera]\nnear = -1.0", SceneError, r"camera\.near"),
    ("[[lights]]\nspot_cutoff = 91", LightingError, r"lights\[0\]\.spot_cutoff = 91: .*\[0, 90\] or exactly 180.*GL_INVALID_VALUE"),
    ("[[lights]]\n[[lights]]\nspot_exponent = 129", LightingError, r"lights\[1\]\.spot_exponent = 129"),
    ("[[lights]]\nlinear_attenuation = -1", LightingError, r"lights\[0\]\.linear_attenuation = -1: must be >= 0"),
    ("[[lights]]\nposition = [0, 0, 1]", LightingError, r"lights\[0\]\.position.*w = 0 is a directional"),
    ("[[lights]]\nspace = 'object'", LightingError, r"lights\[0\]\.space"),
    ("[[objects]]\nmesh = 'teapt'", SceneError, r"objects\[0\]\.mesh = 'teapt'.*did you mean 'teapot'"),
    ("[[objects]]\nmesh = 'sphere'\nmesh_options = { subdivison = 3 }", SceneError,
     r"objects\[0\]\.mesh_options\.subdivison.*did you mean 'subdivisions'"),
    ("[[objects]]\nmesh = 'sphere'\nmesh_options = { radius = -1 }", SceneError,
     r"objects\[0\]\.mesh_options\.radius = -1: a number > 0"),
    ("[[objects]]\nmesh = 'nothere.obj'", SceneError, r"objects\[0\]\.mesh = 'nothere\.obj': no such file"),
    ("[[objects]]\n[objects.material]\nshininess = 300", LightingError, r"objects\[0\]\.material\.shininess = 300"),
    ("[[objects]]\ntransform = [{ rotat = [1, 0, 0, 1] }]", SceneError, r"objects\[0\]\.transform\[0\]\.rotat.*did you mean 'rotate'"),
    ("[[objects]]\ntransform = [{ rotate = [1, 0, 0] }]", SceneError, r"objects\[0\]\.transform\[0\]\.rotate"),
    ("[[objects]]\n[objects.color_material]\nmode = 'shine'", LightingError, r"objects\[0\]\.color_material\.mode"),
    ("format = 2", SceneError, r"format = 2"),
    ("colour = 1", SceneError, r"unknown key 'colour'"),
    ("x = ", SceneError, r"s\.toml: not valid TOML"),
])
def test_errors_name_file_path_value_and_allowed(tmp_path, text, cls, pattern):
    f = tmp_path / "s.toml"
    f.write_text(text)
    with pytest.raises(cls, match=pattern) as e:
        load_scene(f)
    assert str(f) in str(e.value)


def test_json_is_accepted_and_toml_round_trips(tmp_path):
    scene = demo_scene()
    f = tmp_path / "demo.json"
    f.write_text(json.dumps(scene.to_dict()))
    again = load_scene(f)
    assert again.to_dict() == scene.to_dict()
    save_scene(scene, tmp_path / "demo.toml")
    assert load_scene(tmp_path / "demo.toml").to_dict() == scene.to_dict()
    assert parse_scene(scene_to_toml(scene)).to_dict() == scene.to_dict()


def test_scene_buildable_in_python():
    obj = fflight.SceneObject(mesh="sphere", material=fflight.Material(diffuse=(1, 0, 0, 1)),
                              transform=({"translate": [0, 0, -1]}, {"scale": [2, 2, 2]}))
    s = Scene(lights=[fflight.Light()], objects=[obj])
    np.testing.assert_allclose(obj.model_matrix() @ [1, 0, 0, 1], [2, 0, -1, 1])
    assert s.lighting(0).material.diffuse == (1, 0, 0, 1)
    assert parse_scene(scene_to_toml(s)).to_dict() == s.to_dict()


def test_unreadable_file(tmp_path):
    with pytest.raises(SceneError, match="cannot read the scene file"):
        load_scene(tmp_path / "missing.toml")
    (tmp_path / "bin.toml").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(SceneError, match="not UTF-8"):
        load_scene(tmp_path / "bin.toml")


# ---- fuzzing: every failure is a SceneError or a LightingError, never another exception ----

SCALARS = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8))
VALUES = st.recursive(SCALARS, lambda c: st.one_of(st.lists(c, max_size=5),
                                                    st.dictionaries(st.text(max_size=8), c, max_size=4)),
                      max_leaves=12)
KEYS = {
    "render": ["width", "height", "background", "shading", "front_face", "cull_face", "depth_test",
               "normalize", "rescale_normal"],
    "camera": ["projection", "fovy", "near", "far", "eye", "center", "up", "left", "right", "bottom", "top"],
    "light_model": ["ambient", "local_viewer", "two_side", "color_control"],
    "light": ["enabled", "space", "position", "ambient", "diffuse", "specular", "spot_direction",
              "spot_exponent", "spot_cutoff", "constant_attenuation", "linear_attenuation",
              "quadratic_attenuation"],
    "object": ["mesh", "mesh_options", "transform", "material", "back_material", "color_material"],
}
NEAR_VALID = st.one_of(VALUES, st.sampled_from([[0, 0, 1, 0], [1, 1, 1], [1, 1, 1, 1], 90, 180, 128, -1,
                                                 "smooth", "phong", "eye", "sphere", "teapot", True]))


def _table(kind):
    return st.dictionaries(st.sampled_from(KEYS[kind] + ["bogus"]), NEAR_VALID, max_size=5)


DOCS = st.fixed_dictionaries({}, optional={
    "format": st.one_of(st.just(1), SCALARS), "render": _table("render"), "camera": _table("camera"),
    "light_model": _table("light_model"), "lights": st.lists(_table("light"), max_size=3),
    "objects": st.lists(_table("object"), max_size=2), "extra": VALUES})


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(DOCS)
def test_fuzz_documents(doc):
    try:
        Scene.from_dict(doc)
    except (SceneError, LightingError):
        pass


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_fuzz_text(text):
    try:
        parse_scene(text, file="fuzz.toml")
    except (SceneError, LightingError) as e:
        assert "fuzz.toml" in str(e)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(DOCS)
def test_fuzz_toml_round_trip(doc):
    try:
        text = tomli_w.dumps({k: v for k, v in doc.items()})
    except Exception:        # not representable in TOML (None values and the like)
        return
    try:
        parse_scene(text, file="fuzz.toml")
    except (SceneError, LightingError):
        pass
