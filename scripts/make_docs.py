#!/usr/bin/env python3
"""Make every picture of the tutorial (docs/tutorial.md, docs/tutorial.ko.md) with fflight.

    python scripts/make_docs.py [--size N] [--out DIR]

``--size`` is the width of one rendered picture in pixels (height 3/4 of it; default 240);
``--out`` the folder (default docs/images).  The pictures are fflight's own output: renders,
term images, sheets, plots and comparisons, so the docs stay true to the code.  The
tests run this at a small size and check that every picture the tutorials show is made.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

import numpy as np  # noqa: E402

import fflight  # noqa: E402
from fflight import Light, LightModel, Material, Scene, SceneObject  # noqa: E402
from fflight.compare import compare_shading, compare_specular  # noqa: E402
from fflight.output.sheet import Tile, grid  # noqa: E402
from fflight.plot import plot  # noqa: E402
from fflight.scene.document import Camera, RenderSettings  # noqa: E402

BG = (0.06, 0.07, 0.09, 1.0)
IVORY = Material(ambient=(0.25, 0.24, 0.22, 1), diffuse=(0.85, 0.82, 0.75, 1), specular=(0.8, 0.8, 0.8, 1),
                 shininess=40)
FLOOR = Material(ambient=(0.3, 0.3, 0.32, 1), diffuse=(0.55, 0.55, 0.6, 1), specular=(0.1, 0.1, 0.1, 1),
                 shininess=8)


def _floor(subdivisions=120, y=-1.0):
    return SceneObject(mesh="plane", mesh_options={"size": 12.0, "subdivisions": subdivisions},
                       transform=({"translate": [0, y, -1.0]},), material=FLOOR)


def _sphere(x, z=0.0, r=0.55, material=IVORY, subdivisions=32, y=None):
    y = -1.0 + r if y is None else y
    return SceneObject(mesh="sphere", mesh_options={"radius": r, "subdivisions": subdivisions},
                       transform=({"translate": [x, y, z]},), material=material)


def _scene(size, objects, lights, *, camera=None, shading="smooth", **model):
    cam = camera or Camera(fovy=40, near=0.5, far=40, eye=(0, 2.4, 6.5), center=(0, -0.2, 0))
    return Scene(render=RenderSettings(width=size, height=size * 3 // 4, background=BG, shading=shading,
                                       normalize=True),
                 camera=cam, objects=objects, lights=lights, light_model=LightModel(**model), name="tutorial")


def _rgb(image) -> np.ndarray:
    return np.asarray(image)[..., :3]


def demo(size):
    return fflight.render(fflight.demo_scene(), width=size, height=size * 3 // 4)


def sheet(size):
    return fflight.render(fflight.demo_scene(), width=size, height=size * 3 // 4, terms=True).terms.sheet(
        tile_width=max(size * 3 // 4, 32))


def terms_one_light(size):
    teapot = SceneObject(mesh="teapot", mesh_options={"subdivisions": 10},
                         transform=({"translate": [0, -0.45, 0]}, {"rotate": [-25, 0, 1, 0]}, {"scale": [1.6] * 3}),
                         material=dataclasses.replace(IVORY, emission=(0.12, 0.02, 0.0, 1)))
    light = Light(position=(2.0, 2.5, 3.0, 1.0), ambient=(0.15, 0.15, 0.3, 1), diffuse=(0.9, 0.85, 0.75, 1),
                  specular=(1, 1, 1, 1))
    cam = Camera(fovy=40, near=0.5, far=40, eye=(0, 1.6, 4.6), center=(0, 0.0, 0))
    s = _scene(size, [teapot], [light], camera=cam, ambient=(0.3, 0.3, 0.3, 1), local_viewer=True)
    T = fflight.render(s, terms=True).terms
    by = {e["name"]: e for e in T.entries()}
    names = ["e_cm", "a_cm_a_cs", "light0_ambient", "light0_diffuse", "light0_specular", "picture"]
    notes = ["emission", "scene ambient", "light 0: ambient", "light 0: diffuse", "light 0: specular", "the sum"]
    tiles = [Tile(by[n]["array"], by[n]["label"] if n != "picture" else "c", mask=None if n == "picture" else T.mask,
                  note=note) for n, note in zip(names, notes)]
    return grid([("", tiles)], title="one term at a time: e_{cm} + a_{cm}∗a_{cs} + att·spot·[ambient + diffuse + "
                                     "specular] = c", tile_width=max(size * 2 // 3, 32))


def _rows_of(scenes, factor, labels, notes, title, size, gray_label):
    """Row 1 the pictures, row 2 a grey factor image of light 0 for each setting."""
    pics, grays = [], []
    for s, label, note in zip(scenes, labels, notes):
        T = fflight.render(s, terms=True).terms
        pics.append(Tile(_rgb(T.picture), label, note=note))
        g = getattr(T, factor)[0]
        top = float(g[T.mask].max()) if T.mask.any() else 1.0
        top = top if top > 1.0 + 1e-3 else 1.0
        grays.append(Tile(np.repeat((g / top)[..., None], 3, axis=2), gray_label,
                          mask=T.mask, note="" if top == 1.0 else f"shown ÷ {top:.3g}"))
    return grid([("", pics), ("", grays)], title=title, tile_width=max(size * 3 // 4, 32))


def attenuation(size):
    objs = [_floor(), _sphere(-1.6), _sphere(0.0, z=-1.5), _sphere(1.6, z=-3.0)]
    ks = [(1.0, 0.0, 0.0), (0.4, 0.4, 0.0), (0.4, 0.0, 0.3)]
    scenes = [_scene(size, objs, [Light(position=(-2.2, 0.6, 1.6, 1.0), diffuse=(1, 0.95, 0.85, 1),
                                        specular=(1, 1, 1, 1), constant_attenuation=k0, linear_attenuation=k1,
                                        quadratic_attenuation=k2)], ambient=(0.1, 0.1, 0.1, 1)) for k0, k1, k2 in ks]
    labels = [f"k_{{0}}, k_{{1}}, k_{{2}} = {k0:g}, {k1:g}, {k2:g}" for k0, k1, k2 in ks]
    notes = ["no attenuation: att = 1", "linear: 1/(k_{0} + k_{1}·d)", "quadratic: 1/(k_{0} + k_{2}·d^{2})"]
    return _rows_of(scenes, "att", labels, notes, "attenuation: att_{0} = 1/(k_{0} + k_{1}·d + k_{2}·d^{2}), "
                    "a point light at the left", size, "att_{0}")


def spotlight(size):
    objs = [_floor(160), _sphere(0.0, z=-0.5)]
    settings = [(25.0, 0.0), (25.0, 40.0), (45.0, 8.0)]
    scenes = [_scene(size, objs, [Light(position=(0.0, 3.5, 1.5, 1.0), spot_direction=(0.0, -1.0, -0.55),
                                        spot_cutoff=c, spot_exponent=e, diffuse=(1, 0.9, 0.7, 1),
                                        specular=(1, 1, 1, 1))], ambient=(0.12, 0.12, 0.12, 1)) for c, e in settings]
    labels = [f"c_{{rl}} = {c:g}°, s_{{rl}} = {e:g}" for c, e in settings]
    notes = ["a hard edge: x^{0} = 1 inside", "x^{s_{rl}} dims towards the edge", "a wider, softer cone"]
    return _rows_of(scenes, "spot", labels, notes, "spotlights: spot_{0} = x^{s_{rl}} inside the cone "
                    "(x ≥ cos c_{rl}), 0 outside", size, "spot_{0}")


def local_viewer(size):
    shiny = dataclasses.replace(FLOOR, specular=(0.7, 0.7, 0.7, 1), shininess=24)
    objs = [dataclasses.replace(_floor(160), material=shiny)] + [
        _sphere(x, z=z, r=0.45, material=dataclasses.replace(IVORY, shininess=60)) for x, z in
        ((-1.8, -0.8), (-0.6, -1.6), (0.6, -1.6), (1.8, -0.8))]
    light = Light(position=(0.0, 1.0, -1.6, 0.0), diffuse=(0.8, 0.8, 0.8, 1), specular=(1, 1, 1, 1))
    cam = Camera(fovy=50, near=0.5, far=40, eye=(0, 1.4, 4.0), center=(0, -0.6, -1.0))
    tiles = []
    for local in (False, True):
        fill = Light(position=(0.3, 0.5, 1.0, 0.0), diffuse=(0.45, 0.45, 0.5, 1), specular=(0, 0, 0, 1))
        s = _scene(size, objs, [light, fill], camera=cam, local_viewer=local, ambient=(0.1, 0.1, 0.1, 1))
        T = fflight.render(s, shading="phong", terms=True).terms
        v = "v_{bs} = true: ĥ = normalize(VP_{pl} + VP_{e})" if local else "v_{bs} = false: ĥ = normalize(VP_{pl} + z)"
        tiles.append((Tile(_rgb(T.picture), v, note="local viewer" if local else "infinite viewer (GL's default)"),
                      Tile(T.specular[0], "att·spot·f·(n⊙ĥ)^{s_{rm}}·s_{cm}∗s_{cl}", mask=T.mask,
                           note="the specular term alone")))
    return grid([("", [t for pair in tiles for t in pair])],
                title="local viewer: a flat floor under a directional light, seen from close by",
                tile_width=max(size * 3 // 4, 32))


def two_side(size):
    copper = Material(ambient=(0.19, 0.07, 0.02, 1), diffuse=(0.7, 0.27, 0.08, 1), specular=(0.26, 0.14, 0.09, 1),
                      shininess=12.8)
    jade = Material(ambient=(0.135, 0.2225, 0.1575, 1), diffuse=(0.54, 0.89, 0.63, 1),
                    specular=(0.32, 0.32, 0.32, 1), shininess=12.8)
    bowl = SceneObject(mesh="sphere", mesh_options={"radius": 1.2, "subdivisions": 40, "open_angle": 70.0},
                       transform=({"translate": [0, -0.1, 0]}, {"rotate": [40, 1, 0, 0]}), material=copper,
                       back_material=jade)
    light = Light(position=(0.5, 1.0, 0.8, 0.0), diffuse=(1, 1, 1, 1), specular=(1, 1, 1, 1))
    tiles = []
    for two in (False, True):
        s = _scene(size, [bowl], [light], ambient=(0.2, 0.2, 0.2, 1), two_side=two)
        tiles.append(Tile(_rgb(fflight.render(s)), f"t_{{bs}} = {'true' if two else 'false'}",
                          note="inside: back material, −n" if two else "inside: front material, n (dark)"))
    return grid([("", tiles)], title="two-sided lighting: the inside of an open sphere", tile_width=max(size, 32))


def separate_specular(size):
    red = Material(ambient=(0.2, 0.05, 0.05, 1), diffuse=(0.8, 0.15, 0.1, 1), specular=(1, 1, 1, 1), shininess=30)
    objs = [_floor(), _sphere(-0.9, r=0.8, material=red), _sphere(1.0, z=-0.4, r=0.8, material=red)]
    light = Light(position=(-1.0, 2.0, 2.0, 0.0), diffuse=(1, 1, 1, 1), specular=(1, 1, 1, 1))
    s = _scene(size, objs, [light], ambient=(0.15, 0.15, 0.15, 1), local_viewer=True,
               color_control="separate_specular_color")
    T = fflight.render(s, shading="phong", terms=True).terms      # per fragment: the clamps are exact
    h, w = T.mask.shape
    yy, xx = np.mgrid[0:h, 0:w]
    cell = max(w // 10, 2)
    tex = np.where((((yy + xx) // cell) % 2)[..., None] == 0, 1.0, 0.3)       # stripes: a "texture" T
    P, S = np.clip(T.primary, 0, 1), np.clip(T.secondary, 0, 1)
    bg = np.asarray(BG[:3])
    over = lambda c: np.where(T.mask[..., None], c, bg)  # noqa: E731
    single = over(tex * np.clip(T.unclamped, 0, 1))
    separate = over(np.clip(tex * P + S, 0, 1))
    tiles = [Tile(over(P), "primary", note="e_{cm} + a_{cm}∗a_{cs} + Σ att·spot·(ambient + diffuse)"),
             Tile(over(S), "secondary", note="Σ att·spot·specular"),
             Tile(single, "single_color: T·c", note="the texture darkens the highlight too"),
             Tile(separate, "separate_specular_color: T·primary + secondary",
                  note="the highlight is added after texturing")]
    return grid([("", tiles)], title="separate specular colour, with stripes T standing in for a texture",
                tile_width=max(size * 3 // 4, 32))


def shading(size):
    objs = [_floor(24), _sphere(-1.3, r=0.8, subdivisions=8), _sphere(1.3, r=0.8, subdivisions=24)]
    lights = [Light(position=(-1.0, 2.0, 2.0, 0.0), diffuse=(0.8, 0.8, 0.8, 1), specular=(1, 1, 1, 1)),
              Light(position=(0.0, 3.0, 1.0, 1.0), spot_direction=(0, -1, -0.3), spot_cutoff=18, spot_exponent=4,
                    diffuse=(0.6, 0.3, 0.9, 1), specular=(0.5, 0.3, 0.6, 1))]
    s = _scene(size, objs, lights, ambient=(0.12, 0.12, 0.12, 1), local_viewer=True)
    return compare_shading(s, width=size, height=size * 3 // 4)


def specular(size):
    objs = [_floor(), _sphere(-1.3, r=0.8), _sphere(1.3, r=0.8, material=dataclasses.replace(IVORY, shininess=10))]
    light = Light(position=(-1.0, 2.0, 2.0, 0.0), diffuse=(0.8, 0.8, 0.8, 1), specular=(1, 1, 1, 1))
    s = _scene(size, objs, [light], ambient=(0.12, 0.12, 0.12, 1), local_viewer=True)
    return compare_specular(s, width=size, height=size * 3 // 4)


def plots(size):
    import io

    from PIL import Image
    buf = io.BytesIO()
    plot(fflight.demo_scene(), dpi=max(int(size / 4), 10)).savefig(buf, format="png", dpi=max(int(size / 4), 10))
    return Image.open(io.BytesIO(buf.getvalue()))


PICTURES = {"demo": demo, "sheet": sheet, "terms-one-light": terms_one_light, "attenuation": attenuation,
            "spotlight": spotlight, "plot": plots, "local-viewer": local_viewer, "two-side": two_side,
            "separate-specular": separate_specular, "shading": shading, "compare-specular": specular}


def save(picture, path: Path) -> None:
    from PIL import Image

    from fflight.output import quantize
    from fflight.output.files import atomic_write_bytes
    if not isinstance(picture, Image.Image):
        picture = Image.fromarray(np.ascontiguousarray(quantize(np.asarray(picture))[..., :3]), "RGB")
    import io
    buf = io.BytesIO()
    picture.convert("RGB").save(buf, format="PNG", optimize=True)
    atomic_write_bytes(path, buf.getvalue())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", type=int, default=240, help="width of one rendered picture (default 240)")
    ap.add_argument("--out", default=str(ROOT / "docs" / "images"), help="output folder (default docs/images)")
    ap.add_argument("--only", nargs="*", choices=sorted(PICTURES), help="make only these")
    args = ap.parse_args(argv)
    if args.size < 16:
        ap.error("--size must be at least 16")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in args.only or PICTURES:
        t0 = time.monotonic()
        path = out / f"{name}.png"
        save(PICTURES[name](args.size), path)
        print(f"{path}  {path.stat().st_size // 1024} KB  {time.monotonic() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
