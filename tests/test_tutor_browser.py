"""The tutor page in a real browser: Debian's Chromium through Playwright, WebGL2 on SwiftShader.

What a user sees is checked by numbers: the canvas read back pixel for pixel against
``fflight.render`` of the scene the page exports (within 3/255 on at least 98 % of the
pixels), the term view against ``fflight.render`` of a scene that keeps only that term,
drags and clicks by the mouse, files through the page's own inputs.

Without /usr/bin/chromium the tests are skipped, unless ``FFLIGHT_REQUIRE_MESA=1`` (CI):
then they fail.  Screenshots go to ``$FFLIGHT_TUTOR_SCREENSHOTS`` when it is set.
"""

from __future__ import annotations

import base64
import json
import os
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("fastapi")
pytest.importorskip("uvicorn")
httpx = pytest.importorskip("httpx")

import fflight  # noqa: E402
from fflight.scene import parse_scene  # noqa: E402
from fflight.state.presets import PRESETS  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
REQUIRE = os.environ.get("FFLIGHT_REQUIRE_MESA", "") == "1"
ARGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--disable-background-networking", "--disable-component-update", "--no-first-run"]
SHOTS = os.environ.get("FFLIGHT_TUTOR_SCREENSHOTS")
TETRA_OBJ = b"v -1 -1 -1\nv 1 -1 -1\nv 0 1 -1\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n"


def _missing() -> str | None:
    if not Path(CHROMIUM).exists():
        return f"{CHROMIUM} is missing (apt-get install chromium)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError as e:
        return f"playwright is not installed: {e}"
    return None


@pytest.fixture(scope="module")
def browser():
    reason = _missing()
    if reason:
        if REQUIRE:
            pytest.fail(f"FFLIGHT_REQUIRE_MESA=1 but {reason}", pytrace=False)
        pytest.skip(reason)
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=ARGS)
        yield b
        b.close()


@pytest.fixture(scope="module")
def live():
    from fflight.tutor import LiveServer
    with LiveServer() as server:
        server.initial = httpx.get(server.url + "/api/state").json()["scene"]
        yield server


class Page:
    """A fresh page on the tutor, started from its initial scene, recording console errors."""

    def __init__(self, browser, live):
        httpx.put(live.url + "/api/state", json={"scene": live.initial}).raise_for_status()
        self.live = live
        self.page = browser.new_page(viewport={"width": 1360, "height": 1000})
        self.errors: list[str] = []
        self.requests: list[str] = []
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(f"uncaught: {e}"))
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.goto(live.url + "/")
        self.page.wait_for_selector("body[data-ready='1']", timeout=30000)
        self.settle()

    def unexpected_errors(self, *statuses):
        """The console errors, less Chrome's "Failed to load resource" for the HTTP ``statuses``
        the test provoked on purpose (the server refusing a file, with its reasons)."""
        return [e for e in self.errors if not any(f"status of {s}" in e for s in statuses)]

    def settle(self):
        self.page.evaluate("() => window.tutor.settled()")

    def js(self, expr, arg=None):
        return self.page.evaluate(expr, arg)

    def pixels(self) -> np.ndarray:
        d = self.js("() => window.tutor.readPixelsBase64()")
        return np.frombuffer(base64.b64decode(d["data"]), np.uint8).reshape(d["height"], d["width"], 4)

    def scene(self) -> dict:
        return self.js("() => window.tutor.model.snapshot()")

    def replace(self, doc):
        """Put scene ``doc`` in the page, completed with GL's initial values as fflight reads it."""
        r = httpx.put(self.live.url + "/api/state", json={"scene": doc})
        r.raise_for_status()
        self.js("(s) => window.tutor.model.replace(s)", r.json()["scene"])
        self.settle()

    def export(self, kind="toml") -> str:
        return self.js("(k) => window.tutor.files.exportText(k)", kind)

    def span(self, path):
        return self.page.locator(f".num[data-path='{json.dumps(path, separators=(',', ':'))}']")

    def drag(self, path, dx):
        self.span(path).scroll_into_view_if_needed()
        box = self.span(path).bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        m = self.page.mouse
        m.move(x, y)
        m.down()
        for i in range(1, 11):
            m.move(x + dx * i / 10, y)
        m.up()
        self.settle()

    def shot(self, name):
        if SHOTS:
            Path(SHOTS).mkdir(parents=True, exist_ok=True)
            self.page.screenshot(path=str(Path(SHOTS) / name), full_page=True)

    def close(self):
        self.page.close()


@pytest.fixture
def page(browser, live):
    p = Page(browser, live)
    yield p
    p.close()


def rgb8(image: fflight.Image) -> np.ndarray:
    return np.rint(np.clip(image.rgba, 0, 1) * 255).astype(int)[..., :3]


def assert_matches(canvas: np.ndarray, reference: np.ndarray, what: str):
    """≥ 98 % of the pixels within 3/255 in every channel."""
    assert canvas.shape[:2] == reference.shape[:2], what
    d = np.abs(canvas[..., :3].astype(int) - reference).max(axis=-1)
    share = float((d <= 3).mean())
    assert share >= 0.98, f"{what}: {share:.4%} of pixels within 3/255 (worst {d.max()} at {np.unravel_index(d.argmax(), d.shape)})"
    return share


# -- the tests ------------------------------------------------------------------------------------

def test_page_loads_with_no_console_errors_and_nothing_from_elsewhere(page):
    assert page.js("() => !!document.getElementById('screen').getContext('webgl2')")
    calls = page.page.locator("#calls").inner_text()
    for call in ("glLightfv(GL_LIGHT0, GL_POSITION,", "glLightf(GL_LIGHT0, GL_SPOT_CUTOFF,",
                 "glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE,", "glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS,",
                 "glLightModelfv(GL_LIGHT_MODEL_AMBIENT,", "glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER,",
                 "glShadeModel(", "gluLookAt("):
        assert call in calls
    px = page.pixels()
    assert px[..., :3].std() > 10                                   # the teapot is drawn
    world = page.js("""() => { const c = document.getElementById('world');
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] > 60) n++; return n; }""")
    assert world > 200                                              # grid, camera, light, box
    page.shot("tutor_loaded.png")
    assert not page.errors, page.errors
    assert all(u.startswith((page.live.url, "data:", "blob:")) for u in page.requests), page.requests


@pytest.mark.parametrize("shading", ["smooth", "flat", "phong"])
def test_canvas_matches_fflight_render_of_the_exported_scene(page, shading):
    doc = page.scene()
    doc["render"]["shading"] = shading
    doc["lights"].append({"position": [1.5, 2.0, 2.5, 1.0], "spot_direction": [-0.4, -0.6, -0.7], "spot_cutoff": 22.0,
                          "spot_exponent": 4.0, "diffuse": [0.3, 0.5, 1.0, 1], "specular": [0.5, 0.5, 1, 1],
                          "linear_attenuation": 0.1})
    doc["light_model"].update(local_viewer=True, color_control="separate_specular_color")
    page.replace(doc)
    scene = parse_scene(page.export())
    assert scene.render.shading == shading
    share = assert_matches(page.pixels(), rgb8(fflight.render(scene)), shading)
    print(f"{shading}: {share:.4%} within 3/255")
    page.shot(f"tutor_{shading}.png")
    assert not page.errors, page.errors


def test_the_demo_scene_matches_too(page):
    page.replace(fflight.demo_scene().to_dict())
    scene = parse_scene(page.export())
    assert_matches(page.pixels(), rgb8(fflight.render(scene)), "demo")
    page.shot("tutor_demo.png")


def test_dragging_shininess_and_a_light_change_the_canvas(page):
    before = page.pixels()
    path = ["objects", 0, "material", "shininess"]
    s0 = page.scene()["objects"][0]["material"]["shininess"]
    page.drag(path, 60)
    s1 = page.scene()["objects"][0]["material"]["shininess"]
    assert s1 > s0 + 5
    assert float(page.span(path).inner_text()) == s1
    after = page.pixels()
    changed = int((np.abs(after.astype(int) - before).max(-1) > 3).sum())
    assert changed > 300, changed
    page.drag(["lights", 0, "position", 0], 120)                   # light 0 to the right
    assert page.scene()["lights"][0]["position"][0] > -2.0 + 1.5
    moved = page.pixels()
    assert int((np.abs(moved.astype(int) - after).max(-1) > 3).sum()) > 300
    assert_matches(moved, rgb8(fflight.render(parse_scene(page.export()))), "after dragging")
    assert not page.errors, page.errors


def test_bad_values_are_refused_with_gls_reason(page):
    page.drag(["lights", 0, "spot_cutoff"], 40)                     # 180 → 190: GL refuses
    assert page.scene()["lights"][0]["spot_cutoff"] == 180.0
    msg = page.page.locator("#message").inner_text()
    assert "GL_INVALID_VALUE" in msg and "allowed values are [0, 90] or exactly 180" in msg
    assert "lights[0].spot_cutoff" in msg
    span = page.span(["lights", 0, "spot_cutoff"])
    span.click()                                                    # a click types
    page.page.keyboard.press("Control+A")
    page.page.keyboard.type("95")
    page.page.keyboard.press("Enter")
    page.page.wait_for_function("() => document.getElementById('message').textContent.includes('95')")
    assert page.scene()["lights"][0]["spot_cutoff"] == 180.0
    span.click()
    page.page.keyboard.press("Control+A")
    page.page.keyboard.type("128.5")
    page.page.keyboard.press("Escape")                              # cancelled
    span.click()
    page.page.keyboard.press("Control+A")
    page.page.keyboard.type("25")
    page.page.keyboard.press("Enter")
    page.page.wait_for_function("() => window.tutor.model.scene.lights[0].spot_cutoff === 25")
    page.settle()
    page.span(["objects", 0, "material", "shininess"]).click()
    page.page.keyboard.press("Control+A")
    page.page.keyboard.type("-3")
    page.page.keyboard.press("Enter")
    page.page.wait_for_function("() => document.getElementById('message').textContent.includes('shininess')")
    assert "allowed range is [0, 128]" in page.page.locator("#message").inner_text()
    page.shot("tutor_refused.png")
    assert not page.errors, page.errors


def test_a_click_shows_the_explain_panel_with_the_pixels_colour(page):
    box = page.js("""() => { const c = document.getElementById('screen'), r = c.getBoundingClientRect();
        return {x: r.left + c.clientLeft, y: r.top + c.clientTop, w: c.clientWidth, h: c.clientHeight}; }""")
    assert (box["w"], box["h"]) == (480, 360)                       # shown at its own size
    x, y = 240, 190                                                 # on the teapot
    page.page.mouse.click(box["x"] + x + 0.5, box["y"] + y + 0.5)
    page.page.wait_for_selector("#explain h3[data-pixel]")
    px, py = (int(v) for v in page.page.locator("#explain h3").get_attribute("data-pixel").split(","))
    assert abs(px - x) <= 1 and abs(py - y) <= 1                   # the browser rounds mouse positions
    x, y = px, py
    sw = page.page.locator("#explain .swatches")
    shown = [int(v) for v in sw.get_attribute("data-canvas").split(",")]
    server = [int(v) for v in sw.get_attribute("data-server").split(",")]
    assert shown == page.pixels()[y, x].tolist()
    assert max(abs(a - b) for a, b in zip(shown[:3], server[:3])) <= 3
    text = page.page.locator("#explain").inner_text()
    assert f"rgb({', '.join(map(str, shown[:3]))})" in text
    for word in ("GL_LIGHT0", "ambient", "diffuse", "specular", "att", "spot", "n⊙VP", "e_cm", "a_cm·a_cs", "w="):
        assert word in text
    page.shot("tutor_explain.png")
    assert not page.errors, page.errors


def _only(doc, keep):
    """The scene with every colour zeroed but the one term `keep` needs (for the term view)."""
    d = json.loads(json.dumps(doc))
    d["light_model"]["ambient"] = [0, 0, 0, 1]
    for obj in d["objects"]:
        obj["material"]["emission"] = [0, 0, 0, 1]
    for i, light in enumerate(d["lights"]):
        for c in ("ambient", "diffuse", "specular"):
            if (i, c) != keep:
                light[c] = [0, 0, 0, 1]
    return d


def test_term_view_shows_one_term(page):
    doc = page.scene()
    doc["lights"].append({"position": [0.4, 3.0, 1.0, 1.0], "spot_direction": [-0.1, -1, -0.35], "spot_cutoff": 12.0,
                          "spot_exponent": 20.0, "diffuse": [1.0, 0.6, 0.2, 1], "specular": [1, 1, 1, 1]})
    page.replace(doc)
    options = page.js("() => [...document.getElementById('term').options].map(o => o.value)")
    assert {"color", "e_cm", "0.diffuse", "1.spot", "1.specular"} <= set(options)
    page.js("() => window.tutor.setTerm('1.diffuse')")
    ref = fflight.render(fflight.Scene.from_dict(_only(doc, (1, "diffuse"))))
    assert_matches(page.pixels(), rgb8(ref), "diffuse of light 1")
    page.js("() => window.tutor.setTerm('0.specular')")
    assert_matches(page.pixels(), rgb8(fflight.render(fflight.Scene.from_dict(_only(doc, (0, "specular"))))), "specular 0")
    # the spot factor: light 1's ambient set to 1 and the material's ambient to 1, nothing else
    page.js("() => window.tutor.setTerm('1.spot')")
    spot = _only(doc, (1, "ambient"))
    spot["lights"][1]["ambient"] = [1, 1, 1, 1]
    spot["objects"][0]["material"]["ambient"] = [1, 1, 1, 1]
    assert_matches(page.pixels(), rgb8(fflight.render(fflight.Scene.from_dict(spot))), "spot factor of light 1")
    page.shot("tutor_term_spot.png")
    page.js("() => window.tutor.setTerm('color')")
    assert_matches(page.pixels(), rgb8(fflight.render(fflight.Scene.from_dict(doc))), "whole colour again")
    assert not page.errors, page.errors


def test_lights_presets_and_light_model_toggles(page):
    before = page.pixels()
    page.page.click("[data-role=add-light]")
    page.settle()
    assert len(page.scene()["lights"]) == 2
    after_add = page.pixels()
    assert (np.abs(after_add.astype(int) - before).max(-1) > 3).sum() > 300
    page.page.locator(".block.light[data-light='1'] [data-role=light-enable]").click()
    page.settle()
    assert page.scene()["lights"][1]["enabled"] is False
    assert np.abs(page.pixels().astype(int) - before).max() <= 1      # light 1 off: as before
    page.page.locator(".block.light[data-light='1'] [data-role=light-remove]").click()
    page.settle()
    assert len(page.scene()["lights"]) == 1
    for role, key, value in (("local_viewer", "local_viewer", True), ("two_side", "two_side", True),
                             ("color_control", "color_control", "separate_specular_color")):
        page.page.click(f"[data-role={role}]")
        page.settle()
        assert page.scene()["light_model"][key] == value
    page.page.select_option("[data-role=preset-material]", "gold")
    page.settle()
    gold = page.scene()["objects"][0]["material"]
    assert gold == {k: list(v) if isinstance(v, tuple) else v for k, v in PRESETS["gold"].to_dict().items()}
    page.page.click("[data-shading=flat]")
    page.settle()
    assert page.scene()["render"]["shading"] == "flat"
    assert_matches(page.pixels(), rgb8(fflight.render(parse_scene(page.export()))), "gold, flat, toggles")
    page.shot("tutor_gold_flat.png")
    assert not page.errors, page.errors


def test_export_import_export_is_unchanged(page):
    doc = page.scene()
    doc["lights"].append({"position": [1, 2, 3, 1], "space": "eye", "spot_cutoff": 40.0, "diffuse": [0.1, 0.2, 0.3, 1]})
    doc["objects"][0]["back_material"] = PRESETS["ruby"].to_dict()
    page.replace(doc)
    page.page.click("#export-toml")
    page.page.wait_for_selector("#export-dialog[open]")
    first = page.page.locator("#export-text").input_value()
    page.page.click("#export-close")
    page.page.click("#import")
    page.page.fill("#import-text", first)
    page.page.click("#import-go")
    page.page.wait_for_function("() => !document.getElementById('import-dialog').open")
    page.settle()
    assert page.export() == first
    page.page.click("#export-c")
    page.page.wait_for_selector("#export-dialog[open]")
    c = page.page.locator("#export-text").input_value()
    assert "glLightfv(GL_LIGHT1, GL_POSITION, light1_position);" in c and "#include <GL/gl.h>" in c
    page.page.click("#export-close")
    # a bad scene file is refused with fflight's words, and the state stays
    page.page.click("#import")
    page.page.fill("#import-text", "format = 1\n[[lights]]\nspot_exponent = 200\n")
    page.page.click("#import-go")
    page.page.wait_for_function("() => document.getElementById('import-error').textContent.length > 0")
    err = page.page.locator("#import-error").inner_text()
    assert "lights[0].spot_exponent" in err and "GL_INVALID_VALUE" in err
    page.page.click("#import-cancel")
    assert page.export() == first
    assert not page.unexpected_errors(422), page.errors


def test_mesh_files_from_the_page(page, tmp_path):
    good, bad = tmp_path / "tetra.obj", tmp_path / "broken.obj"
    good.write_bytes(TETRA_OBJ)
    bad.write_bytes(b"v 0 0 0\nf 1 2 9\n")
    page.page.set_input_files("#mesh-file", str(bad))
    page.page.wait_for_function("() => document.getElementById('message').textContent.includes('broken.obj')")
    msg = page.page.locator("#message").inner_text()
    assert "out of range" in msg and page.scene()["objects"][0]["mesh"] == "teapot"
    page.js("() => { window.tutor.files.meshTarget = 0; }")
    page.page.set_input_files("#mesh-file", str(good))
    page.page.wait_for_function("() => window.tutor.model.scene.objects[0].mesh === 'tetra.obj'")
    page.settle()
    assert "4 vertices, 4 triangles" in page.page.locator("#message").inner_text()
    scene = page.live.workspace.parse(page.scene())
    ref = fflight.render(scene, meshes=page.live.workspace.meshes_of(scene))
    assert_matches(page.pixels(), rgb8(ref), "uploaded tetrahedron")
    page.page.select_option("[data-role=mesh]", "torus")
    page.settle()
    assert page.scene()["objects"][0]["mesh"] == "torus"
    page.page.click("[data-role=add-object]")
    page.settle()
    objects = page.scene()["objects"]
    assert [o["mesh"] for o in objects] == ["torus", "sphere"]
    assert_matches(page.pixels(), rgb8(fflight.render(parse_scene(page.export()))), "torus and a sphere")
    page.shot("tutor_torus.png")
    page.page.locator(".block.object[data-object='1'] [data-role=object-remove]").click()
    page.settle()
    assert len(page.scene()["objects"]) == 1
    assert not page.unexpected_errors(422), page.errors
