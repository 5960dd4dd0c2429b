"""``fflight glsl SCENE [--shading …] [--version …] [--object K] [-o DIR]``: the shaders of a scene.

Without ``-o`` it prints the vertex shader, the fragment shader and the uniforms (JSON);
with ``-o DIR`` it writes ``DIR/vertex.glsl``, ``DIR/fragment.glsl`` and
``DIR/uniforms.json`` (each atomically).  The CLI module wires it as::

    g = sub.add_parser("glsl", help=…)
    fflight.glsl.cli.add_arguments(g)
    g.set_defaults(run=fflight.glsl.cli_glsl)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .dialect import VERSIONS
from .generate import Program, generate
from .stages import SHADINGS

__all__ = ["add_arguments", "cli_glsl", "write_program", "FILES"]

FILES = ("vertex.glsl", "fragment.glsl", "uniforms.json")


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The ``fflight glsl`` arguments."""
    p.add_argument("scene", nargs="?", help="a scene file (TOML or JSON); default: the demo scene")
    p.add_argument("--shading", choices=SHADINGS, help="default: the scene's render.shading")
    p.add_argument("--version", dest="glsl_version", choices=VERSIONS, default="330",
                   help="GLSL 1.20 (GL 2.1), 3.30 (GL 3.3 core, the default) or ES 3.00 (WebGL2)")
    p.add_argument("--object", type=int, default=0, metavar="K",
                   help="the object whose lighting and material to generate for (default 0)")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="write vertex.glsl, fragment.glsl and uniforms.json into DIR (created if needed)")


def write_program(program: Program, directory) -> list[Path]:
    """Write ``vertex.glsl``, ``fragment.glsl`` and ``uniforms.json`` into ``directory``."""
    from ..output.files import atomic_write_bytes
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    paths = [d / name for name in FILES]
    for path, text in zip(paths, (program.vertex, program.fragment, program.uniforms_json())):
        atomic_write_bytes(path, text.encode("utf-8"))
    return paths


def cli_glsl(args: argparse.Namespace) -> int:
    """Run ``fflight glsl`` with parsed ``args`` (see :func:`add_arguments`); returns 0."""
    from ..scene import demo_scene, load_scene
    scene = load_scene(args.scene) if args.scene else demo_scene()
    version = getattr(args, "glsl_version", None) or "330"
    program = generate(scene, shading=args.shading, version=version, object_index=args.object)
    if args.output:
        paths = write_program(program, args.output)
        print("wrote " + ", ".join(str(p) for p in paths))
        return 0
    out = sys.stdout
    out.write(f"// ---- vertex.glsl ----\n{program.vertex}\n")
    out.write(f"// ---- fragment.glsl ----\n{program.fragment}\n")
    out.write(f"// ---- uniforms.json ----\n{program.uniforms_json()}")
    return 0
