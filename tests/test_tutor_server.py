"""The tutor's server (``fflight tutor``): its API against fflight, and that it is safe to leave running.

Every test talks HTTP to a live uvicorn on an ephemeral loopback port (one per module, in a
thread), except the command-line test, which runs ``fflight tutor`` and stops it with
SIGINT.  Path traversal is sent as raw bytes on a socket, so no client normalises it away,
and a Python audit hook records every file the process opens meanwhile.
"""

from __future__ import annotations

import base64
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

fastapi = pytest.importorskip("fastapi")
uvicorn = pytest.importorskip("uvicorn")
httpx = pytest.importorskip("httpx")

import fflight  # noqa: E402
from fflight.glsl import generate  # noqa: E402
from fflight.scene import scene_to_toml  # noqa: E402
from fflight.scene.builtin import builtin_mesh  # noqa: E402
from fflight.state.presets import PRESETS, preset  # noqa: E402
from fflight.tutor import STATIC, LiveServer, make_workspace  # noqa: E402
from fflight.explain import explain_pixel  # noqa: E402
from fflight.tutor.workspace import MAX_MESH_BYTES, MAX_SCENE_BYTES  # noqa: E402

SRC = Path(fflight.__file__).resolve().parents[1]

# -- a live server and a record of the files the process opens ------------------------------

_opened: list[str] = []
_recording = threading.Event()


def _audit(event, args):
    if event == "open" and _recording.is_set() and args and isinstance(args[0], (str, bytes, os.PathLike)):
        _opened.append(os.fsdecode(args[0]))


sys.addaudithook(_audit)


class Recorder:
    def __enter__(self):
        _opened.clear()
        _recording.set()
        return _opened

    def __exit__(self, *exc):
        _recording.clear()


class Live(LiveServer):
    def __init__(self, workspace):
        super().__init__(workspace)
        self.client = httpx.Client(base_url=self.url, timeout=60)

    def raw(self, target: str, host: str = "127.0.0.1") -> tuple[int, bytes]:
        """GET ``target`` byte for byte (no normalisation); (status, body)."""
        with socket.create_connection(("127.0.0.1", self.port), timeout=10) as s:
            s.sendall(f"GET {target} HTTP/1.1\r\nHost: {host}:{self.port}\r\nConnection: close\r\n\r\n".encode("latin-1"))
            data = b""
            while chunk := s.recv(65536):
                data += chunk
        head, _, body = data.partition(b"\r\n\r\n")
        return int(head.split()[1]), body

    def close(self):
        self.client.close()
        super().close()


@pytest.fixture(scope="module")
def live():
    server = Live(make_workspace())
    yield server
    server.close()


def scene_doc(live) -> dict:
    return live.client.get("/api/state").json()["scene"]


def post(live, path, body):
    return live.client.post(path, json=body)


# -- static files and path traversal ---------------------------------------------------------

def test_index_and_static_files_are_served_from_the_name_map(live):
    r = live.client.get("/")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert "/static/js/main.js" in r.text and "http" not in r.text.replace("http-equiv", "")  # no CDN
    for name, ctype in STATIC.items():
        r = live.client.get(f"/static/{name}")
        assert r.status_code == 200, name
        assert r.headers["content-type"] == ctype
        assert "default-src 'none'" in r.headers["content-security-policy"]
        assert r.headers["x-content-type-options"] == "nosniff"
    # every static file the page loads is in the map, and no file refers outside the server
    static = Path(fflight.__file__).parent / "tutor" / "static"
    on_disk = {p.relative_to(static).as_posix() for p in static.rglob("*") if p.is_file()}
    assert on_disk == set(STATIC)
    for name in STATIC:
        text = (static / name).read_text("utf-8")
        assert not re.search(r"https?://(?!\S*\$\{)", text.replace("http://[", "")), name
        for ref in re.findall(r"""from "\./([a-z]+\.js)"|src="/static/([^"]+)"|href="/static/([^"]+)\"""", text):
            target = next(x for x in ref if x)
            assert ("js/" + target if ref[0] else target) in STATIC, (name, target)


TRAVERSALS = [
    "/static/../../etc/passwd",
    "/static/../../../../../../etc/passwd",
    "/static/%2e%2e/%2e%2e/etc/passwd",
    "/static/%2E%2E%2F%2E%2E%2Fetc%2Fpasswd",
    "/static/..%2f..%2f..%2fetc%2fpasswd",
    "/static/%252e%252e%252f%252e%252e%252fetc%252fpasswd",
    "/static/..%5c..%5cetc%5cpasswd",
    "/static/js/../../../../../etc/passwd",
    "/static//etc/passwd",
    "/static/%2fetc%2fpasswd",
    "/static/..%c0%af..%c0%afetc%c0%afpasswd",
    "/static/index.html%00.js",
    "/static/../app.py",
    "/static/../../tutor/app.py",
    "/static/js/../../app.py",
    "/static/js",
    "/static/",
    "/../../etc/passwd",
    "/%2e%2e/%2e%2e/etc/passwd",
    "/api/../static/../../etc/passwd",
    "/etc/passwd",
]


@pytest.mark.parametrize("target", TRAVERSALS)
def test_path_traversal_is_404_and_opens_no_file(live, target):
    with Recorder() as opened:
        status, body = live.raw(target)
    assert status in (404, 400), (target, status)
    assert b"root:" not in body and b"import" not in body
    assert not opened, f"{target} made the server open {opened}"


def test_unknown_api_and_methods(live):
    assert live.client.get("/api/nothing").status_code == 404
    assert live.client.delete("/api/state").status_code == 405
    assert live.client.get("/api/explain").status_code == 405


def test_host_and_origin_guards(live):
    status, _ = live.raw("/api/state", host="evil.example")
    assert status == 421                                             # DNS rebinding
    r = live.client.post("/api/validate", json={"scene": {}}, headers={"Origin": "http://evil.example"})
    assert r.status_code == 403
    r = live.client.post("/api/validate", content=json.dumps({"scene": {}}), headers={"Content-Type": "text/plain"})
    assert r.status_code == 415                                      # a cross-site form could send text/plain
    r = live.client.post("/api/validate", json={"scene": {}}, headers={"Origin": live.url})
    assert r.status_code == 200


# -- the API against fflight -------------------------------------------------------------------

def test_state_round_trip(live):
    doc = scene_doc(live)
    original = json.loads(json.dumps(doc))
    assert doc["format"] == 1 and doc["objects"][0]["mesh"] == "teapot"
    doc["objects"][0]["material"]["shininess"] = 77.0
    r = live.client.put("/api/state", json={"scene": doc})
    assert r.status_code == 200
    assert scene_doc(live)["objects"][0]["material"]["shininess"] == 77.0
    bad = json.loads(json.dumps(doc))
    bad["objects"][0]["material"]["shininess"] = 300
    assert live.client.put("/api/state", json={"scene": bad}).status_code == 422
    assert scene_doc(live)["objects"][0]["material"]["shininess"] == 77.0  # unchanged, as GL leaves it
    assert live.client.put("/api/state", json={"scene": original}).status_code == 200


@pytest.mark.parametrize("path, value, allowed", [
    (("lights", 0, "spot_cutoff"), 95.0, "allowed values are [0, 90] or exactly 180"),
    (("lights", 0, "spot_exponent"), 128.5, "allowed range is [0, 128]"),
    (("lights", 0, "linear_attenuation"), -0.5, "must be >= 0"),
    (("objects", 0, "material", "shininess"), 129.0, "allowed range is [0, 128]"),
])
def test_bad_values_are_refused_with_gls_reason(live, path, value, allowed):
    doc = scene_doc(live)
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    r = post(live, "/api/validate", {"scene": doc})
    assert r.status_code == 200
    out = r.json()
    assert out["ok"] is False
    err = out["errors"][0]
    want = "".join(f"[{k}]" if isinstance(k, int) else f".{k}" for k in path).lstrip(".")
    assert err["path"] == want and err["value"] == value
    assert allowed in err["allowed"] and err["gl_error"] == "GL_INVALID_VALUE"
    assert "GL would raise GL_INVALID_VALUE" in err["message"]
    for endpoint in ("/api/program", "/api/render", "/api/export"):
        r = post(live, endpoint, {"scene": doc})
        assert r.status_code == 422 and r.json()["errors"][0]["path"] == want


def test_validate_reports_every_error_and_non_finite_numbers(live):
    doc = scene_doc(live)
    doc["lights"].append(dict(doc["lights"][0], spot_cutoff=100.0))
    doc["objects"][0]["material"]["shininess"] = -1.0
    out = post(live, "/api/validate", {"scene": doc}).json()
    assert {e["path"] for e in out["errors"]} >= {"lights[1].spot_cutoff", "objects[0].material.shininess"}
    text = re.sub(r'"shininess": [0-9.]+', '"shininess": NaN', json.dumps({"scene": scene_doc(live)}))
    assert "NaN" in text
    r = live.client.post("/api/validate", content=text, headers={"Content-Type": "application/json"})
    err = r.json()["errors"][0]
    assert err["path"] == "objects[0].material.shininess" and "finite" in err["allowed"]
    doc = scene_doc(live)
    doc["lights"][0]["spot_cutof"] = 30
    err = post(live, "/api/validate", {"scene": doc}).json()["errors"][0]
    assert "did you mean 'spot_cutoff'" in err["message"]
    assert post(live, "/api/validate", {"scene": scene_doc(live)}).json() == {"ok": True, "errors": []}


def test_program_is_fflights_glsl_300_es(live):
    doc = scene_doc(live)
    scene = fflight.Scene.from_dict(doc)
    for shading in ("smooth", "flat", "phong"):
        out = post(live, "/api/program", {"scene": doc, "shading": shading}).json()
        p = generate(scene, shading=shading, version="300 es")
        prog = out["programs"][0]
        assert prog["vertex"] == p.vertex and prog["fragment"] == p.fragment
        assert prog["vertex"].startswith("#version 300 es")
        assert prog["uniforms"] == json.loads(json.dumps(p.uniforms))
        assert set(prog["uniform_types"]) == set(p.uniforms)
        assert out["width"] == scene.render.width and out["shading"] == shading


def test_meshes_and_mesh_data(live):
    out = live.client.get("/api/meshes").json()
    assert set(out["builtin"]) == {"sphere", "torus", "cube", "plane", "teapot"}
    d = post(live, "/api/meshes/data", {"mesh": "sphere", "mesh_options": {"subdivisions": 6}}).json()
    m = builtin_mesh("sphere", subdivisions=6)
    pos = np.frombuffer(base64.b64decode(d["positions"]), "<f4").reshape(-1, 3)
    faces = np.frombuffer(base64.b64decode(d["faces"]), "<u4").reshape(-1, 3)
    np.testing.assert_array_equal(pos, m.positions.astype(np.float32))
    np.testing.assert_array_equal(faces, m.faces)
    assert d["n_vertices"] == m.n_vertices and d["colors"] is None
    r = post(live, "/api/meshes/data", {"mesh": "sphere", "mesh_options": {"subdivisions": 1}})
    assert r.status_code == 422 and "subdivisions" in r.json()["errors"][0]["message"]
    r = post(live, "/api/meshes/data", {"mesh": "/etc/passwd"})
    assert r.status_code == 422 and "uploaded mesh" in r.json()["errors"][0]["message"]


def test_presets_are_the_classic_table(live):
    out = live.client.get("/api/presets").json()["presets"]
    names = {"brass", "bronze", "chrome", "copper", "gold", "silver", "emerald", "jade", "obsidian",
             "pearl", "ruby", "turquoise"} | {f"{c} {k}" for c in ("black", "cyan", "green", "red", "white", "yellow")
                                              for k in ("plastic", "rubber")}
    assert set(out) == names == set(PRESETS)
    assert out["brass"]["diffuse"] == [0.780392, 0.568627, 0.113725, 1.0]
    assert out["brass"]["shininess"] == pytest.approx(0.21794872 * 128)
    assert out["chrome"]["shininess"] == pytest.approx(76.8)
    assert out["white rubber"]["shininess"] == pytest.approx(10.0)
    assert out["pearl"]["shininess"] == pytest.approx(11.264)
    with pytest.raises(fflight.LightingError, match="did you mean 'brass'"):
        preset("bras")


def test_render_is_fflight_render(live):
    doc = scene_doc(live)
    r = post(live, "/api/render", {"scene": doc, "shading": "phong"})
    assert r.status_code == 200 and r.headers["content-type"] == "image/png"
    assert r.content == fflight.render(fflight.Scene.from_dict(doc), shading="phong").to_png()


def test_export_import_round_trip_and_c_snippet(live, tmp_path):
    doc = scene_doc(live)
    doc["lights"].append({"position": [1, 2, 3, 1], "spot_cutoff": 25.0, "spot_direction": [0, -1, 0],
                          "space": "eye", "diffuse": [0.2, 0.4, 0.6, 1]})
    doc["light_model"]["color_control"] = "separate_specular_color"
    doc["objects"][0]["back_material"] = PRESETS["jade"].to_dict()
    out = post(live, "/api/export", {"scene": doc}).json()
    assert out["toml"] == scene_to_toml(fflight.Scene.from_dict(doc))
    again = post(live, "/api/import", {"text": out["toml"]}).json()
    assert post(live, "/api/export", {"scene": again["scene"]}).json()["toml"] == out["toml"]
    c = out["c"]
    for call in ("glLightfv(GL_LIGHT1, GL_POSITION, light1_position);", "glLightf(GL_LIGHT1, GL_SPOT_CUTOFF, 25.0f);",
                 "glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);",
                 "glMaterialfv(GL_BACK, GL_DIFFUSE, back_material0_diffuse);", 'draw_mesh(0, "teapot");'):
        assert call in c
    # the eye-space light is specified before gluLookAt, the world-space one after
    assert c.index("glLightfv(GL_LIGHT1, GL_POSITION") < c.index("gluLookAt(") < c.index("glLightfv(GL_LIGHT0, GL_POSITION")
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None or not Path("/usr/include/GL/glu.h").exists():
        if os.environ.get("FFLIGHT_REQUIRE_MESA", "") == "1":    # CI installs libglu1-mesa-dev
            pytest.fail("FFLIGHT_REQUIRE_MESA=1 but there is no C compiler with GL/glu.h", pytrace=False)
        pytest.skip("no C compiler with GL/glu.h to compile the snippet")
    src = tmp_path / "scene_gl.c"
    src.write_text(c)
    done = subprocess.run([cc, "-std=c99", "-Wall", "-Werror", "-pedantic", "-c", str(src), "-o", str(tmp_path / "s.o")],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr


def test_import_errors_and_size_limit(live):
    r = post(live, "/api/import", {"text": "format = 1\n[[lights]]\nspot_cutoff = 91\n", "filename": "mine.toml"})
    err = r.json()["errors"][0]
    assert r.status_code == 422 and err["path"] == "lights[0].spot_cutoff" and err["file"] == "mine.toml"
    r = post(live, "/api/import", {"text": "format = = 1"})
    assert r.status_code == 422 and "not valid TOML" in r.json()["errors"][0]["message"]
    with Recorder() as opened:
        r = post(live, "/api/import", {"text": 'format = 1\n[[objects]]\nmesh = "../../../../etc/passwd.obj"\n'})
    assert r.status_code == 422 and "upload the file first" in r.json()["errors"][0]["message"]
    assert not [p for p in opened if "passwd" in p]
    big = "# " + "x" * MAX_SCENE_BYTES + "\nformat = 1\n"
    r = post(live, "/api/import", {"text": big})
    assert r.status_code == 413 and "at most" in r.json()["errors"][0]["message"]


TETRA_OBJ = b"""v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"""


def upload(live, name, data, ctype="application/octet-stream"):
    return live.client.post("/api/meshes/upload", params={"filename": name}, content=data,
                            headers={"Content-Type": ctype})


def test_mesh_upload_limits_and_checks(live):
    r = upload(live, "big.obj", b"v 0 0 0\n" * (MAX_MESH_BYTES // 8 + 1))
    assert r.status_code == 413 and f"at most {MAX_MESH_BYTES} bytes" in r.json()["errors"][0]["message"]
    r = upload(live, "tool.exe", TETRA_OBJ)
    assert r.status_code == 422 and "unsupported mesh file" in r.json()["errors"][0]["message"]
    r = upload(live, "broken.obj", b"v 0 0 0\nf 1 2 3\n")
    err = r.json()["errors"][0]
    assert r.status_code == 422 and err["file"] == "broken.obj" and "out of range" in err["message"]
    r = upload(live, "nan.obj", b"v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert r.status_code == 422 and "NaN" in r.json()["errors"][0]["message"]
    assert upload(live, "empty.obj", b"").status_code == 422
    assert upload(live, "t.obj", TETRA_OBJ, ctype="text/plain").status_code == 415
    assert "broken.obj" not in live.client.get("/api/meshes").json()["uploaded"]


def test_uploaded_mesh_is_used_by_name_only(live):
    with Recorder():
        r = upload(live, "../../evil/tetra.OBJ", TETRA_OBJ)
    assert r.status_code == 200
    name = r.json()["name"]
    assert name == "tetra.obj" and r.json()["n_faces"] == 4
    assert name in live.client.get("/api/meshes").json()["uploaded"]
    doc = scene_doc(live)
    doc["objects"][0]["mesh"] = name
    assert post(live, "/api/validate", {"scene": doc}).json()["ok"]
    assert post(live, "/api/program", {"scene": doc}).status_code == 200
    d = post(live, "/api/meshes/data", {"mesh": name}).json()
    assert d["n_vertices"] == 4
    png = post(live, "/api/render", {"scene": doc})
    assert png.status_code == 200
    doc["objects"][0]["mesh"] = "other.obj"
    with Recorder() as opened:
        err = post(live, "/api/validate", {"scene": doc}).json()["errors"][0]
    assert err["path"] == "objects[0].mesh" and "upload the file first" in err["message"]
    assert not [p for p in opened if "other.obj" in p]


def test_bad_requests(live):
    assert live.client.post("/api/explain", content=b"{", headers={"Content-Type": "application/json"}).status_code == 400
    assert post(live, "/api/explain", {"scene": scene_doc(live)}).status_code == 400
    r = post(live, "/api/explain", {"scene": scene_doc(live), "x": 10000, "y": 0})
    assert r.status_code == 422 and "0 <= x < 480" in r.json()["errors"][0]["allowed"]
    assert post(live, "/api/program", {"scene": scene_doc(live), "shading": "gouraud"}).status_code == 422
    assert post(live, "/api/program", {"nothing": 1}).status_code == 400
    doc = scene_doc(live)
    doc["render"].update(width=16384, height=16384)                 # fflight takes it; the tutor does not
    r = post(live, "/api/render", {"scene": doc})
    assert r.status_code == 422 and "at most" in r.json()["errors"][0]["message"]


# -- explain, one at a time and 50 at once ---------------------------------------------------

def _expected_explains(live, doc, pixels, shading):
    """What ``fflight explain --json`` says about each pixel, computed here one by one."""
    scene = live.workspace.parse(doc)
    image = fflight.render(scene, shading=shading)
    out = []
    for x, y in pixels:
        rgba = image.rgba[y, x]
        out.append({"explain": explain_pixel(scene, x, y, shading=shading).to_dict(),
                    "color": {"rgba": [float(v) for v in rgba],
                              "rgba8": [int(v) for v in np.rint(np.clip(rgba, 0, 1) * 255)]}})
    return out


def test_explain_is_fflight_explain_of_the_render(live):
    doc = scene_doc(live)
    for shading in ("smooth", "flat", "phong"):
        pixels = [(240, 190), (200, 150), (5, 5)]
        for (x, y), want in zip(pixels, _expected_explains(live, doc, pixels, shading)):
            out = post(live, "/api/explain", {"scene": doc, "x": x, "y": y, "shading": shading}).json()
            assert out["source"] == "fflight.explain"
            assert out["explain"] == json.loads(json.dumps(want["explain"])) and out["color"] == want["color"]
            e = out["explain"]
            assert e["pixel"] == {"x": x, "y": y} and e["shading"] == shading
            assert e["rendered_8bit"] == out["color"]["rgba8"]
            assert e["background"] == ((x, y) == (5, 5))
            if not e["background"]:
                assert e["object"] == 0 and e["difference"] < 1e-5


def test_fifty_concurrent_explains(live):
    """50 requests at once, over three shadings (three pictures to render, one at a time)."""
    doc = scene_doc(live)
    doc["objects"][0]["material"]["shininess"] = 12.5          # a picture no earlier test cached
    live.workspace._frames.clear()
    rng = np.random.default_rng(6)
    shadings = ("smooth", "flat", "phong")
    asks = [(int(x), int(y), shadings[i % 3])
            for i, (x, y) in enumerate(zip(rng.integers(150, 330, 50), rng.integers(100, 260, 50)))]
    expected = {}
    for shading in shadings:
        mine = [(x, y) for x, y, s in asks if s == shading]
        for xy, want in zip(mine, _expected_explains(live, doc, mine, shading)):
            expected[(*xy, shading)] = want
    barrier = threading.Barrier(50)

    def ask(a):
        with httpx.Client(base_url=live.url, timeout=120) as c:
            barrier.wait()
            return c.post("/api/explain", json={"scene": doc, "x": a[0], "y": a[1], "shading": a[2]})

    with ThreadPoolExecutor(max_workers=50) as pool:
        answers = list(pool.map(ask, asks))
    assert [r.status_code for r in answers] == [200] * 50
    for r, a in zip(answers, asks):
        out, want = r.json(), expected[a]
        assert out["color"] == want["color"], a
        assert out["explain"] == json.loads(json.dumps(want["explain"])), a


# -- the command ---------------------------------------------------------------------------------

def test_cli_prints_the_url_binds_loopback_and_stops_on_ctrl_c(tmp_path):
    scene = tmp_path / "mine.toml"
    (tmp_path / "tetra.obj").write_bytes(TETRA_OBJ)
    scene.write_text('format = 1\n[[lights]]\n[[objects]]\nmesh = "tetra.obj"\n')
    env = dict(os.environ, PYTHONPATH=str(SRC) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    p = subprocess.Popen([sys.executable, "-m", "fflight.cli", "tutor", str(scene), "--port", "0"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = p.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        assert m, line
        url = m.group(0)
        state = httpx.get(url + "api/state", timeout=30).json()
        assert state["scene"]["objects"][0]["mesh"] == "tetra.obj"      # the scene's mesh file, read at start
        assert httpx.post(url + "api/program", json={"scene": state["scene"]}, timeout=60).status_code == 200
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=15)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 0, err
    assert "stopped" in out and "Traceback" not in err
