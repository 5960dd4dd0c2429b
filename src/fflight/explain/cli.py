"""``fflight explain``: the equation at a pixel of a render, or at one eye-space vertex.

    fflight explain [SCENE] --pixel X Y [--shading …] [--width W] [--height H] [--specular …] [--json]
    fflight explain [SCENE] --position X Y Z --normal X Y Z [--face back] [--color R G B A] [--object K] [--json]

The CLI module wires it as ``add_arguments(sub.add_parser("explain", …))`` and
``set_defaults(run=cli_explain)``.  On a terminal the explanation is printed as rich
tables, piped as plain text, with ``--json`` as JSON.  A background pixel prints what it
is and exits with status 0 (``"background": true`` in the JSON): it is an answer, not an
error.  A pixel outside the picture is an error (status 1).
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "cli_explain"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", nargs="?", help="a scene file (TOML or JSON); default: the demo scene for --pixel, "
                                            "GL's initial state with GL_LIGHT0 enabled for --position")
    p.add_argument("--pixel", nargs=2, type=int, metavar=("X", "Y"),
                   help="the pixel, x right and y down from the top-left (as image viewers count)")
    p.add_argument("--position", nargs=3, type=float, metavar=("X", "Y", "Z"),
                   help="explain one vertex instead: its eye-space position (nothing is rendered)")
    p.add_argument("--normal", nargs=3, type=float, metavar=("X", "Y", "Z"),
                   help="with --position: the eye-space normal, used as given")
    p.add_argument("--face", choices=("front", "back"), default="front",
                   help="with --position: back = the back material and -n, as two-sided lighting")
    p.add_argument("--color", nargs=4, type=float, metavar=("R", "G", "B", "A"),
                   help="with --position: the vertex colour, for color_material")
    p.add_argument("--object", type=int, default=0, metavar="K",
                   help="with --position: whose material to use (default 0); the scene's lights are placed "
                        "in eye space by its camera, as the render places them")
    p.add_argument("--width", type=int, help="override render.width")
    p.add_argument("--height", type=int, help="override render.height")
    p.add_argument("--shading", choices=("smooth", "flat", "phong"), help="override render.shading")
    p.add_argument("--specular", choices=("blinn", "phong"), default="blinn",
                   help="blinn: GL's half vector (default); phong: Phong's reflection vector, NOT GL")
    p.add_argument("--json", action="store_true", help="print the explanation as JSON (stable keys)")


def _vertex_lighting(scene_arg, k: int):
    from ..scene import load_scene
    from ..state import Light, Lighting
    from ..transform import place_lights
    if not scene_arg:
        return Lighting(lights=[Light()])
    scene = load_scene(scene_arg)
    if scene.objects and not 0 <= k < len(scene.objects):
        raise ValueError(f"explain: --object {k}: the scene has objects 0 to {len(scene.objects) - 1}")
    return place_lights(scene.lighting(k), scene.camera.view_matrix())


def cli_explain(args: argparse.Namespace) -> int:
    """Run ``fflight explain`` with parsed ``args``; returns the exit status."""
    from . import explain_pixel, explain_vertex
    if (args.pixel is None) == (args.position is None):
        raise ValueError("explain: give either --pixel X Y or --position X Y Z --normal X Y Z")
    if args.position is not None:
        if args.normal is None:
            raise ValueError("explain: --position needs --normal X Y Z")
        ex = explain_vertex(_vertex_lighting(args.scene, args.object), args.position, args.normal,
                            face=args.face, color=args.color, specular=args.specular)
    else:
        from ..scene import demo_scene, load_scene
        scene = load_scene(args.scene) if args.scene else demo_scene()
        ex = explain_pixel(scene, args.pixel[0], args.pixel[1], width=args.width, height=args.height,
                           shading=args.shading, specular=args.specular)
    if args.json:
        from .report import dumps
        print(dumps(ex.to_dict()))
    elif sys.stdout.isatty():
        from rich.console import Console
        Console().print(ex)
    else:
        sys.stdout.write(ex.to_text())
    return 0
