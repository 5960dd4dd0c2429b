"""``fflight compare``: one scene rendered two or three ways, side by side, labelled.

* ``--specular``: Blinn's half-vector specular (n⊙ĥ)^s_rm, which is GL, beside Phong's
  reflection-vector specular (R⊙VP_e)^s_rm, which is **not GL**, and their difference;
* ``--shading``: smooth (Gouraud), flat (the provoking vertex) and phong (the equation per
  fragment, not fixed-function GL).
"""

from __future__ import annotations

import argparse
from typing import Optional

import numpy as np

from .output import Image
from .output.sheet import Tile, grid

__all__ = ["compare_specular", "compare_shading", "add_arguments", "cli_compare"]


def _image(img, renders) -> Image:
    """The grid as an Image; ``info["boxes"]`` each tile's (x, y, w, h), ``info["renders"]``
    the Images shown."""
    rgb = np.asarray(img, np.float32) / 255.0
    return Image(rgba=np.concatenate([rgb, np.ones(rgb.shape[:2] + (1,), np.float32)], axis=2),
                 info={"boxes": img.info["boxes"], "renders": renders})


def compare_specular(scene, *, width: Optional[int] = None, height: Optional[int] = None,
                     shading: Optional[str] = None, meshes=None, gain: float = 4.0) -> Image:
    """Blinn (GL) | Phong (not GL) | |Phong − Blinn|·gain, labelled, as one Image."""
    from .render import render
    kw = dict(width=width, height=height, shading=shading, meshes=meshes)
    blinn = render(scene, specular="blinn", **kw)
    phong = render(scene, specular="phong", **kw)
    b, p = np.asarray(blinn)[..., :3], np.asarray(phong)[..., :3]
    diff = np.abs(p - b)
    mode = blinn.info["frame"].shading
    tiles = [Tile(b, "Blinn: (n⊙ĥ_{i})^{s_{rm}}", note="GL's specular, the half vector ĥ"),
             Tile(p, "Phong: (R_{i}⊙VP_{e})^{s_{rm}}  — not GL", note="R_{i} = 2(n·VP_{pli})n − VP_{pli}",
                  not_gl=True),
             Tile(diff * gain, f"|Phong − Blinn| × {gain:g}",
                  note=f"largest difference {diff.max():.3f}")]
    img = grid([("", tiles)], title=f"{scene.name}: the specular term, Blinn (GL) and Phong (not GL)",
               subtitle=f"{mode} shading; the same s_{{rm}} gives Phong a narrower highlight "
                        "(the angle between R and VP_{e} is twice that between n and ĥ near the peak)",
               tile_width=min(b.shape[1], 400))
    return _image(img, [blinn, phong])


def compare_shading(scene, *, width: Optional[int] = None, height: Optional[int] = None,
                    specular: str = "blinn", meshes=None) -> Image:
    """smooth | flat | phong shading of the same scene, labelled, as one Image."""
    from .render import render
    notes = {"smooth": ("smooth (Gouraud)", "the equation at the vertices, colours mixed"),
             "flat": ("flat", "the provoking (last) vertex's colour"),
             "phong": ("phong (per fragment)", "the equation at every pixel; not fixed-function GL")}
    tiles, renders = [], []
    for mode in ("smooth", "flat", "phong"):
        img = render(scene, width=width, height=height, shading=mode, specular=specular, meshes=meshes)
        renders.append(img)
        label, note = notes[mode]
        tiles.append(Tile(np.asarray(img)[..., :3], label, note=note, not_gl=mode == "phong"))
    sheet = grid([("", tiles)], title=f"{scene.name}: smooth, flat and phong shading",
                 tile_width=min(tiles[0].rgb.shape[1], 400))
    return _image(sheet, renders)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", nargs="?", help="a scene file (TOML or JSON); default: the demo scene")
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--specular", action="store_true",
                      help="Blinn's specular (GL) beside Phong's (not GL) and their difference")
    what.add_argument("--shading", action="store_true", help="smooth, flat and phong shading side by side")
    p.add_argument("-o", "--output", help="the PNG to write (default: <scene name>-compare.png here)")
    p.add_argument("--width", type=int, help="override render.width (each picture)")
    p.add_argument("--height", type=int, help="override render.height (each picture)")
    p.add_argument("--shading-mode", dest="shading_mode", choices=("smooth", "flat", "phong"),
                   help="with --specular: override render.shading")


def cli_compare(args: argparse.Namespace) -> int:
    from .scene import demo_scene, load_scene
    scene = load_scene(args.scene) if args.scene else demo_scene()
    out = args.output or f"{scene.name}-compare.png"
    if args.specular:
        img = compare_specular(scene, width=args.width, height=args.height, shading=args.shading_mode)
    else:
        img = compare_shading(scene, width=args.width, height=args.height)
    img.save(out)
    h, w = img.shape[:2]
    print(f"wrote {out} ({w}×{h})")
    return 0
