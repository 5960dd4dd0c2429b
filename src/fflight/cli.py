"""The ``fflight`` command: it parses arguments and calls the public API, nothing more."""

from __future__ import annotations

import argparse
import sys

from . import __version__

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="fflight", description=(
        "OpenGL's fixed-function lighting equation, exact to GL 2.1 and Mesa."))
    p.add_argument("--version", action="version", version=f"fflight {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    s = sub.add_parser("shade", help="light one eye-space vertex and print its colours",
                       description="Light one eye-space vertex with the scene's light model, lights and "
                                   "first object's material (GL's initial state with GL_LIGHT0 enabled "
                                   "when no scene is given). Light positions are taken as eye coordinates.")
    s.add_argument("scene", nargs="?", help="a scene file (TOML or JSON)")
    s.add_argument("--position", nargs=3, type=float, required=True, metavar=("X", "Y", "Z"),
                   help="the vertex, eye coordinates")
    s.add_argument("--normal", nargs=3, type=float, required=True, metavar=("X", "Y", "Z"),
                   help="the normal, eye coordinates, used as given")
    s.add_argument("--face", choices=("front", "back"), default="front",
                   help="back: the back material and -n, as two-sided lighting")
    s.add_argument("--color", nargs=4, type=float, metavar=("R", "G", "B", "A"),
                   help="the vertex colour, for color_material")
    s.set_defaults(run=_cmd_shade)
    return p


def _cmd_shade(args) -> int:
    from .lighting import shade
    from .scene import load_scene
    from .state import Light, Lighting
    if args.scene:
        lighting = load_scene(args.scene).lighting(0)
        where = args.scene
    else:
        lighting = Lighting(lights=[Light()])
        where = "GL's initial state, GL_LIGHT0 enabled"
    colors = None if args.color is None else [args.color]
    r = shade(lighting, [args.position], [args.normal], face=args.face, colors=colors, backend="reference")
    fmt = lambda c: " ".join(f"{x:.6f}" for x in c)  # noqa: E731
    print(f"# {where}; {args.face} face")
    print(f"primary   {fmt(r.primary[0])}")
    print(f"secondary {fmt(r.secondary[0])}")
    return 0


def main(argv: list[str] | None = None) -> int:
    from .errors import FflightError
    args = _parser().parse_args(argv)
    if not getattr(args, "command", None):
        _parser().print_help()
        return 0
    try:
        return args.run(args)
    except (FflightError, ValueError, OSError) as e:
        print(f"fflight: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("fflight: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
