"""The GLSL generator: keys and the cache, the code's shape, compilation, linking, the CLI.

* Keys: equal structure gives one program (the very same cached code object); a change of
  structure gives another; a change of values gives the same code and other uniforms.
* Compilation: every version × shading × a handful of keys compiles and links with
  ``glslangValidator`` (Debian's glslang-tools) and links in moderngl (3.30 and ES 3.00; a
  core context has no GLSL 1.20).
* The CLI function prints or writes the three files.

glslangValidator and GL are skipped where missing, unless ``FFLIGHT_REQUIRE_MESA=1``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from argparse import Namespace

import numpy as np
import pytest

import fflight
from fflight import ColorMaterial, Light, Lighting, LightModel, Material
from fflight.glsl import generate, shader_code, state_key
from fflight.glsl.dialect import VERSIONS
from fflight.glsl.key import FaceKey, LightKey, StateKey
from fflight.glsl.stages import SHADINGS

REQUIRE = os.environ.get("FFLIGHT_REQUIRE_MESA", "") == "1"


def _need(ok: bool, reason: str) -> None:
    if not ok:
        if REQUIRE:
            pytest.fail(f"FFLIGHT_REQUIRE_MESA=1 but {reason}", pytrace=False)
        pytest.skip(reason)


def _lighting(**kw) -> Lighting:
    base = dict(lights=[Light(), Light.point((1, 2, 3), constant_attenuation=0.5, diffuse=(0.2, 0.3, 0.4, 1)),
                        Light.spot((0, 3, 0), (0, -1, 0), 30.0, 4.0)],
                material=Material(specular=(1, 1, 1, 1), shininess=20.0),
                light_model=LightModel(local_viewer=True))
    base.update(kw)
    return Lighting(**base)


ALL_KINDS = [Light(position=(0, 0, 1, 0)), Light.point((1, 1, 1)),
             Light.point((1, 1, 1), linear_attenuation=0.3),
             Light.spot((0, 2, 0), (0, -1, 0), 45.0, 10.0),
             Light.spot((0, 2, 0), (0, -1, 0), 45.0, 10.0, quadratic_attenuation=0.1),
             Light(position=(1, 1, 1, 0), spot_cutoff=60.0, spot_exponent=2.0),
             Light.point((-1, 0, 2), constant_attenuation=0.0, linear_attenuation=1.0),
             Light(position=(0, 1, 0, 0), diffuse=(0.5, 0.5, 0.5, 1))]

KEYS = {
    "initial": (Lighting(lights=[Light()]), {}),
    "no lights": (Lighting(), {}),
    "demo object": (fflight.demo_scene(), {"object_index": 2}),
    "8 lights, separate, cm front_and_back, normalize+rescale": (
        Lighting(lights=ALL_KINDS, light_model=LightModel(color_control="separate_specular_color",
                                                          local_viewer=True),
                 material=Material(shininess=128.0), color_material=ColorMaterial()),
        {"normalize": True, "rescale_normal": True}),
    "two-sided, faces differ (cm emission front, shininess 0 front)": (
        _lighting(light_model=LightModel(two_side=True), material=Material(shininess=0.0),
                  back_material=Material(shininess=5.0), color_material=ColorMaterial("front", "emission")), {}),
    "two-sided, equal faces, cm diffuse, separate": (
        _lighting(light_model=LightModel(two_side=True, color_control="separate_specular_color"),
                  back_material=Material(diffuse=(0, 1, 0, 1), shininess=3.0),
                  color_material=ColorMaterial("front_and_back", "diffuse")), {}),
    "cm specular back, infinite viewer, directional spots": (
        Lighting(lights=[ALL_KINDS[5], ALL_KINDS[0]], light_model=LightModel(two_side=True),
                 color_material=ColorMaterial("back", "specular"), material=Material(shininess=7.0)), {}),
}


def _generate(name, shading="smooth", version="330"):
    state, kw = KEYS[name]
    return generate(state, shading=shading, version=version, **kw)


# -- keys and the cache ------------------------------------------------------------------------

def test_equal_structure_gives_the_same_program():
    a = _lighting()
    b = _lighting(lights=[Light(diffuse=(0.1, 0.2, 0.3, 1)),
                          Light.point((5, 5, 5), constant_attenuation=2.0, linear_attenuation=0.1),
                          Light.spot((1, 1, 1), (1, 0, 0), 60.0, 100.0)],
                  material=Material(diffuse=(1, 0, 0, 0.5), shininess=99.0))
    pa, pb = generate(a), generate(b)
    assert pa.key == pb.key and hash(pa.key) == hash(pb.key)
    assert pa.code is pb.code and pa.vertex is pb.vertex and pa.fragment is pb.fragment
    # value changes: the same code, other uniforms
    assert set(pa.uniforms) == set(pb.uniforms)
    assert pa.uniforms["light0_front_dcm_dcli"] != pb.uniforms["light0_front_dcm_dcli"]
    assert pb.uniforms["front_alpha"] == 0.5 and pb.uniforms["front_s_rm"] == 99.0
    assert pb.uniforms["light2_s_rli"] == 100.0


@pytest.mark.parametrize("change", [
    dict(lights=[Light()]),                                                    # number of lights
    dict(lights=[Light.point((0, 0, 1)), Light.point((1, 2, 3), constant_attenuation=0.5),
                 Light.spot((0, 3, 0), (0, -1, 0), 30.0, 4.0)]),               # directional → positional
    dict(lights=[Light(), Light.point((1, 2, 3)), Light.spot((0, 3, 0), (0, -1, 0), 30.0)]),   # not attenuated
    dict(lights=[Light(), Light.point((1, 2, 3), constant_attenuation=0.5), Light.point((0, 3, 0))]),  # no spot
    dict(light_model=LightModel(local_viewer=False)),
    dict(light_model=LightModel(local_viewer=True, two_side=True)),
    dict(light_model=LightModel(local_viewer=True, color_control="separate_specular_color")),
    dict(color_material=ColorMaterial()),
    dict(color_material=ColorMaterial("front_and_back", "specular")),
    dict(material=Material(specular=(1, 1, 1, 1), shininess=0.0)),
], ids=["n_lights", "positional", "attenuated", "spot", "local_viewer", "two_side", "separate",
        "color_material", "cm_mode", "shininess_zero"])
def test_a_change_of_structure_gives_another_program(change):
    a, b = generate(_lighting()), generate(_lighting(**change))
    assert a.key != b.key
    assert a.code is not b.code and a.vertex != b.vertex


def test_shading_version_and_normal_flags_are_part_of_the_cache_key():
    L = _lighting()
    codes = {id(generate(L, shading=s, version=v).code) for s in SHADINGS for v in VERSIONS}
    assert len(codes) == 9
    assert generate(L, normalize=True).code is not generate(L).code
    assert generate(L, rescale_normal=True).code is not generate(L, normalize=True).code
    assert "normal_scale" in generate(L, rescale_normal=True).uniforms


def test_key_is_small_and_canonical():
    k = state_key(_lighting())
    assert k == StateKey(lights=(LightKey(False, False, False), LightKey(True, False, True),
                                 LightKey(True, True, False)),
                         local_viewer=True, separate_specular=False,
                         front=FaceKey(color_material=None, shininess_zero=False), back=None)
    # without two-sided lighting the back material is not part of the key
    assert state_key(_lighting(back_material=Material(shininess=0.0))) == k
    # colour material on the back face only does nothing one-sided
    assert state_key(_lighting(color_material=ColorMaterial("back", "diffuse"))) == k
    # disabled lights are not in the key
    assert state_key(_lighting(lights=[Light(), Light(enabled=False), Light.point((1, 2, 3), constant_attenuation=0.5),
                                       Light.spot((0, 3, 0), (0, -1, 0), 30.0, 4.0)])) == k
    assert shader_code.cache_info().currsize >= 1


def test_uniforms_are_plain_json_and_precomputed():
    L = _lighting(material=Material(ambient=(0.5, 0.25, 1, 1), diffuse=(0.5, 0.5, 0.5, 1), emission=(0.1, 0, 0, 1)),
                  light_model=LightModel(ambient=(0.2, 0.4, 0.6, 1), local_viewer=True))
    p = generate(L)
    json.dumps(p.uniforms)                                     # plain floats and lists
    doc = json.loads(p.uniforms_json())
    assert set(doc) == set(p.uniforms) and doc["modelview"]["type"] == "mat4"
    np.testing.assert_allclose(p.uniforms["front_base"], [0.1 + 0.5 * 0.2, 0.25 * 0.4, 0.6])    # e_cm + a_cm*a_cs
    np.testing.assert_allclose(p.uniforms["light1_front_dcm_dcli"], [0.1, 0.15, 0.2])           # d_cm*d_cli
    np.testing.assert_allclose(p.uniforms["light2_s_dli"], [0, -1, 0])
    np.testing.assert_allclose(p.uniforms["light2_cos_c_rli"], np.cos(np.radians(30)))
    assert "light0_h_hat" not in p.uniforms                    # local viewer: ĥ_i per vertex
    inf = generate(_lighting(lights=[Light(position=(0, 3, 4, 0))], light_model=LightModel()))
    np.testing.assert_allclose(inf.uniforms["light0_VPpli"], [0, 0.6, 0.8])
    np.testing.assert_allclose(inf.uniforms["light0_h_hat"], np.array([0, 0.6, 1.8]) / np.linalg.norm([0, 0.6, 1.8]))
    assert p.uniforms["modelview"] == np.eye(4).ravel().tolist()


def test_scene_matrices_are_column_major_and_lights_in_eye_space():
    scene = fflight.demo_scene()
    p = generate(scene, object_index=1)
    view = scene.camera.view_matrix()
    M = view @ scene.objects[1].model_matrix()
    np.testing.assert_allclose(np.reshape(p.uniforms["modelview"], (4, 4)).T, M)
    np.testing.assert_allclose(np.reshape(p.uniforms["normal_matrix"], (3, 3)).T, np.linalg.inv(M[:3, :3]).T)
    P1 = np.asarray(scene.lights[1].position)
    np.testing.assert_allclose(p.uniforms["light1_position"], (view @ P1)[:3] / (view @ P1)[3])
    assert p.shading == scene.render.shading


def test_code_is_built_from_the_equation():
    """Names from the equation, one block per light, no leftover template markers, the
    header documents every attribute and uniform."""
    p = _generate("8 lights, separate, cm front_and_back, normalize+rescale")
    v = p.vertex
    for name in ("VP_pli", "att_i", "spot_i", "vec3 h = VP_pli + VP_e", "n_dot_VP", "n_dot_h", "DEN_MIN",
                 "powz", "log2z"):
        assert name in v
    assert v.count("{   // light ") == 8
    assert not re.search(r"\{\{|\}\}|\$\{|%\(|@[A-Z]", v)
    header = [line for line in v.splitlines() if line.startswith("//")]
    for u in p.uniforms:
        assert any(f"  {u} " in line for line in header), u
    for attr in ("position", "normal", "color"):
        assert any(f"  {attr} " in line for line in header)
    assert "uniform mat4 modelview;" in v and "uniform mat3 normal_matrix;" in v


def test_flat_and_versions():
    assert "flat out vec4 front_primary;" in _generate("initial", "flat", "330").vertex
    assert "flat in vec4 front_primary;" in _generate("initial", "flat", "300 es").fragment
    es = _generate("initial", "smooth", "300 es")
    assert es.vertex.startswith("#version 300 es\nprecision highp float;")
    assert es.fragment.startswith("#version 300 es\nprecision highp float;")
    old = _generate("demo object", "flat", "120")
    code = [line for line in old.vertex.splitlines() if not line.startswith("//")]
    assert not any(re.match(r"\s*flat ", line) for line in code)
    assert "gl_FrontColor = front_primary;" in old.vertex and "gl_BackColor" in old.vertex
    assert "glShadeModel(GL_FLAT)" in old.vertex and "GL_VERTEX_PROGRAM_TWO_SIDE" in old.vertex
    assert "attribute vec4 position;" in old.vertex and "gl_FragColor" in old.fragment


def test_phong_negates_the_normal_for_back_faces():
    f = _generate("two-sided, equal faces, cm diffuse, separate", "phong").fragment
    assert "n = back_face ? -n : n;" in f
    assert "(back_face ? light0_back_acm_acli : light0_front_acm_acli)" in f
    f2 = _generate("two-sided, faces differ (cm emission front, shininess 0 front)", "phong").fragment
    assert "vec4 primary = back_face ? back_primary : front_primary;" in f2


def test_bad_arguments():
    with pytest.raises(ValueError, match="shading"):
        generate(_lighting(), shading="gouraud")
    with pytest.raises(ValueError, match="GLSL version"):
        generate(_lighting(), version="450")
    with pytest.raises(TypeError):
        generate("scene.toml")


# -- compilation and linking ------------------------------------------------------------------

GLSLANG = shutil.which("glslangValidator")


@pytest.mark.parametrize("shading", SHADINGS)
@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", list(KEYS))
def test_compiles_and_links_with_glslang(tmp_path, name, version, shading):
    _need(GLSLANG is not None, "glslangValidator is not installed (Debian: apt-get install glslang-tools)")
    p = _generate(name, shading, version)
    vert, frag = tmp_path / "shader.vert", tmp_path / "shader.frag"
    vert.write_text(p.vertex)
    frag.write_text(p.fragment)
    for f, stage in ((vert, "vert"), (frag, "frag")):
        r = subprocess.run([GLSLANG, "-S", stage, str(f)], capture_output=True, text=True)
        assert r.returncode == 0, f"{name} {version} {shading} {stage}:\n{r.stdout}{r.stderr}"
    r = subprocess.run([GLSLANG, "-l", str(vert), str(frag)], capture_output=True, text=True)
    assert r.returncode == 0, f"{name} {version} {shading} link:\n{r.stdout}{r.stderr}"


@pytest.fixture(scope="module")
def gl():
    from fflight.glsl import backend
    ok, reason = backend.gl_available()
    _need(ok, f"no GL context: {reason}")
    return backend


@pytest.mark.parametrize("shading", SHADINGS)
@pytest.mark.parametrize("version", ["330", "300 es"])
@pytest.mark.parametrize("name", list(KEYS))
def test_links_in_moderngl(gl, name, version, shading):
    p = _generate(name, shading, version)
    with gl.current() as ctx:
        prog = ctx.program(vertex_shader=p.vertex, fragment_shader=p.fragment)
        # every uniform the linker kept is one generate() gives a value for
        kept = {k for k in prog if not k.startswith("gl_") and k not in ("position", "normal", "color")
                and k not in ("frag_color",)}
        missing = {k for k in kept if k not in p.uniforms and type(prog[k]).__name__ == "Uniform"}
        assert not missing
        gl.set_uniforms(prog, p.uniforms)
        prog.release()


# -- the CLI function ---------------------------------------------------------------------------

def test_cli_writes_the_three_files(tmp_path, capsys):
    from fflight.glsl import cli_glsl
    out = tmp_path / "shaders"
    assert cli_glsl(Namespace(scene=None, shading="phong", glsl_version="300 es", object=1,
                              output=str(out))) == 0
    assert sorted(x.name for x in out.iterdir()) == ["fragment.glsl", "uniforms.json", "vertex.glsl"]
    assert (out / "vertex.glsl").read_text().startswith("#version 300 es")
    doc = json.loads((out / "uniforms.json").read_text())
    assert doc["modelview"]["type"] == "mat4" and len(doc["modelview"]["value"]) == 16
    assert "wrote" in capsys.readouterr().out


def test_cli_prints_without_output(tmp_path, capsys):
    from fflight.glsl import cli_glsl
    scene = tmp_path / "s.toml"
    scene.write_text("[[lights]]\n[[objects]]\nmesh = 'cube'\n")
    assert cli_glsl(Namespace(scene=str(scene), shading=None, glsl_version="330", object=0, output=None)) == 0
    text = capsys.readouterr().out
    assert "#version 330" in text and "// ---- uniforms.json ----" in text
    json.loads(text.split("// ---- uniforms.json ----\n", 1)[1])


def test_cli_arguments():
    import argparse

    from fflight.glsl.cli import add_arguments
    p = argparse.ArgumentParser()
    add_arguments(p)
    a = p.parse_args(["scene.toml", "--shading", "flat", "--version", "300 es", "-o", "out"])
    assert (a.scene, a.shading, a.glsl_version, a.output, a.object) == ("scene.toml", "flat", "300 es", "out", 0)


# -- GLSL 1.20 in a compatibility context (OSMesa, in a child process) --------------------------

OSMESA_SCRIPT = r'''
import ctypes, json, sys
import numpy as np
from fflight.oracle import _gl
try:
    gl = _gl.load(); ctx = _gl.shared_context()
except Exception as e:                       # noqa: BLE001
    print(json.dumps({"unavailable": str(e)})); sys.exit(0)
from OpenGL import GL
from OpenGL.GL import shaders
W = H = 8
buf = gl.arrays.GLubyteArray.zeros((H, W, 4))
assert gl.osmesa.OSMesaMakeCurrent(ctx, buf, GL.GL_UNSIGNED_BYTE, W, H)
import fflight
from fflight.glsl import generate
cases = json.loads(sys.argv[1])
out = []
for case in cases:
    state = fflight.Lighting.from_dict(case["lighting"])
    p = generate(state, shading=case["shading"], version="120", projection=np.diag([0.25, 0.25, -0.125, 1.0]))
    prog = GL.glCreateProgram()
    for src, kind in ((p.vertex, GL.GL_VERTEX_SHADER), (p.fragment, GL.GL_FRAGMENT_SHADER)):
        GL.glAttachShader(prog, shaders.compileShader(src, kind))
    GL.glBindAttribLocation(prog, 0, "position")
    GL.glLinkProgram(prog)
    if GL.glGetProgramiv(prog, GL.GL_LINK_STATUS) != GL.GL_TRUE:
        out.append({"error": GL.glGetProgramInfoLog(prog).decode()}); continue
    GL.glUseProgram(prog)
    for u in p.code.uniform_declarations:
        loc = GL.glGetUniformLocation(prog, u.name)
        if loc < 0:
            continue
        v = np.asarray(p.uniforms[u.name], np.float32).ravel()
        {"float": lambda: GL.glUniform1f(loc, float(v[0])), "vec3": lambda: GL.glUniform3fv(loc, 1, v),
         "mat3": lambda: GL.glUniformMatrix3fv(loc, 1, False, v),
         "mat4": lambda: GL.glUniformMatrix4fv(loc, 1, False, v)}[u.type]()
    GL.glViewport(0, 0, W, H)
    GL.glClearColor(0, 0, 0, 0); GL.glClear(GL.GL_COLOR_BUFFER_BIT)
    GL.glDisable(GL.GL_DEPTH_TEST); GL.glDisable(GL.GL_CULL_FACE)
    GL.glShadeModel(GL.GL_FLAT if case["shading"] == "flat" else GL.GL_SMOOTH)
    GL.glEnable(GL.GL_VERTEX_PROGRAM_TWO_SIDE)
    loc_n, loc_c = GL.glGetAttribLocation(prog, "normal"), GL.glGetAttribLocation(prog, "color")
    GL.glBegin(GL.GL_TRIANGLES)
    for (x, y, z), n, c in zip(case["positions"], case["normals"], case["colors"]):
        if loc_n >= 0: GL.glVertexAttrib3f(loc_n, *n)
        if loc_c >= 0: GL.glVertexAttrib4f(loc_c, *c)
        GL.glVertexAttrib4f(0, x, y, z, 1.0)
    GL.glEnd()
    GL.glFinish()
    px = np.empty((H, W, 4), np.uint8)
    GL.glReadPixels(0, 0, W, H, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, px.ctypes.data_as(ctypes.c_void_p))
    out.append({"pixel": px[H // 2, W // 2].tolist(), "error": None})
    GL.glUseProgram(0)
print(json.dumps(out))
'''


def test_glsl_120_flat_in_a_compatibility_context():
    """GLSL 1.20 in a GL 2.1-style compatibility context (OSMesa, in a child process: OSMesa
    and EGL in one process corrupt each other): it links, and with glShadeModel(GL_FLAT) and
    GL_VERTEX_PROGRAM_TWO_SIDE a triangle takes its *last* vertex's colour — the back one
    for a clockwise triangle."""
    import sys
    lighting = Lighting(
        lights=[Light(position=(0, 0, 1, 0), diffuse=(0.4, 0.3, 0.2, 1), specular=(0.3, 0.3, 0.3, 1)),
                Light(position=(0.3, 0.2, -1, 0), diffuse=(0.2, 0.5, 0.3, 1), specular=(0.2, 0.2, 0.2, 1))],
        material=Material(diffuse=(0.6, 0.5, 0.9, 1), specular=(0.5, 0.4, 0.3, 1), shininess=10.0),
        back_material=Material(diffuse=(0.1, 0.9, 0.2, 1), specular=(0.5, 0.5, 0.5, 1), shininess=4.0),
        light_model=LightModel(ambient=(0.1, 0.1, 0.1, 1), two_side=True,
                               color_control="separate_specular_color"))
    # a triangle over the centre pixel of an 8×8 view of [-4, 4]²; three different normals
    normals = [[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [0.0, -0.6, 0.8]]
    colors = [[1, 1, 1, 1]] * 3
    tri_ccw = [[-2.0, -2.0, -1.0], [3.0, -1.0, -1.5], [-1.0, 3.0, -2.0]]
    tri_cw = [tri_ccw[1], tri_ccw[0], tri_ccw[2]]
    cases = [dict(lighting=lighting.to_dict(), shading=s, positions=tri, normals=normals, colors=colors)
             for s, tri in (("flat", tri_ccw), ("flat", tri_cw), ("smooth", tri_ccw))]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.dirname(os.path.dirname(fflight.__file__)),
                                                       os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-c", OSMESA_SCRIPT, json.dumps(cases)], capture_output=True,
                       text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout.strip().splitlines()[-1])
    if isinstance(res, dict):
        _need(False, f"OSMesa is unavailable: {res['unavailable']}")
    assert all(c["error"] is None for c in res), res
    for case, face in ((res[0], "front"), (res[1], "back")):
        want = fflight.shade(lighting, [tri_ccw[2]], [normals[2]], face=face, backend="reference")
        rgb = np.clip(want.primary[0, :3] + want.secondary[0, :3], 0, 1)
        np.testing.assert_allclose(np.asarray(case["pixel"][:3]) / 255, rgb, atol=1.5 / 255, err_msg=face)
    assert res[2]["pixel"] != res[0]["pixel"]           # smooth: interpolated, not the last vertex's
