"""The ``fflight`` command: it parses arguments and calls the public API, nothing more."""

from __future__ import annotations

import argparse
import sys

from . import __version__

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    """argparse, with bad arguments exiting 1 like every other bad input."""

    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(1, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="fflight", description=(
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

    r = sub.add_parser("render", help="render a scene file (or the built-in demo) to a PNG",
                       description="Render SCENE as a fixed-function GL 2.1 program would draw it. "
                                   "Without SCENE, renders the built-in demo scene.")
    r.add_argument("scene", nargs="?", help="a scene file (TOML or JSON); default: the demo scene")
    r.add_argument("-o", "--output", help="the PNG to write (default: <scene name>.png here)")
    r.add_argument("--width", type=int, help="override render.width")
    r.add_argument("--height", type=int, help="override render.height")
    r.add_argument("--shading", choices=("smooth", "flat", "phong"), help="override render.shading")
    r.add_argument("--specular", choices=("blinn", "phong"), default="blinn",
                   help="blinn: GL's half vector (default); phong: Phong's reflection vector, NOT GL")
    r.add_argument("--terms", metavar="DIR", help="also write one PNG per term of the equation, and sheet.png, "
                                                  "into DIR")
    r.add_argument("--backend", choices=("auto", "gl", "cpu"), default="auto",
                   help="gl: the generated GLSL through moderngl; cpu: fflight's own rasteriser; "
                        "auto (default): gl where a GL context can be had, else cpu (--terms and "
                        "--specular phong always use cpu)")
    r.set_defaults(run=_cmd_render)

    from .glsl.cli import add_arguments as add_glsl_arguments
    g = sub.add_parser("glsl", help="print or write the GLSL that reproduces a scene's lighting",
                       description="Generate the vertex and fragment shaders (and their uniform values) "
                                   "that reproduce SCENE's fixed-function lighting.")
    add_glsl_arguments(g)
    g.set_defaults(run=_cmd_glsl)

    from . import compare, plot
    from .explain import cli as explain_cli
    e = sub.add_parser("explain", help="the equation at a pixel of a render, or at one eye-space vertex",
                       description="Explain how the lighting equation made a pixel's colour (--pixel X Y, "
                                   "y down from the top-left) or a vertex's (--position, --normal): every "
                                   "symbol's value substituted, light by light.")
    explain_cli.add_arguments(e)
    e.set_defaults(run=explain_cli.cli_explain)
    pl = sub.add_parser("plot", help="plot att_i, spot_i and the specular lobe of a scene",
                        description="Plot, per light, att_i against distance and spot_i against the angle "
                                    "from the spot axis, and the specular lobe for the scene's shininess values.")
    plot.add_arguments(pl)
    pl.set_defaults(run=plot.cli_plot)
    c = sub.add_parser("compare", help="render a scene two ways side by side (--specular: Blinn vs Phong)",
                       description="Render SCENE with Blinn's (GL) and Phong's (not GL) specular side by side "
                                   "(--specular), or smooth, flat and phong shading (--shading).")
    compare.add_arguments(c)
    c.set_defaults(run=compare.cli_compare)

    t = sub.add_parser("tutor", help="the interactive lights-and-materials tutor, in the browser",
                       description="Serve the tutor page for SCENE (default: one teapot and one light) "
                                   "and print its URL. Ctrl-C stops it.")
    t.add_argument("scene", nargs="?", help="a scene file (TOML or JSON) to start from")
    t.add_argument("--host", default="127.0.0.1", help="the address to listen on (default: 127.0.0.1)")
    t.add_argument("--port", type=int, default=8000, help="the port (default: 8000; 0: any free port)")
    t.add_argument("--open", action="store_true", help="open the page in the default browser")
    t.set_defaults(run=_cmd_tutor)
    return p


def _cmd_tutor(args) -> int:
    from .tutor import serve
    return serve(args.scene, host=args.host, port=args.port, open_browser=args.open)


def _load(scene_arg):
    from .scene import demo_scene, load_scene
    return load_scene(scene_arg) if scene_arg else demo_scene()


def _cmd_glsl(args) -> int:
    from .glsl import cli_glsl
    return cli_glsl(args)


def _cmd_render(args) -> int:
    from pathlib import Path

    from ._progress import progress_reporter
    from .glsl import render_backend
    scene = _load(args.scene)
    out = Path(args.output) if args.output else Path(f"{scene.name}.png")
    cpu_only = args.terms is not None or args.specular == "phong"
    if cpu_only and args.backend == "gl":
        raise ValueError("--terms and --specular phong need --backend cpu (or auto)")
    backend = "cpu" if cpu_only else args.backend
    with progress_reporter() as step:
        image = render_backend(scene, backend, width=args.width, height=args.height, shading=args.shading,
                               progress=step, **({"specular": args.specular, "terms": args.terms is not None}
                                                 if backend == "cpu" else {}))
        step("writing " + str(out))
        image.save(out)
        if args.terms is not None:
            step("writing the term images")
            paths = image.terms.save(args.terms)
    h, w = image.shape[:2]
    print(f"wrote {out} ({w}×{h}, {'RGBA' if image.alpha else 'RGB'})"
          + (", specular: Phong, NOT GL" if args.specular == "phong" else ""))
    if args.terms is not None:
        print(f"wrote {len(paths)} files into {args.terms} (sheet.png: every term in one picture)")
    return 0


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
        if isinstance(e, OSError) and e.strerror:
            e = f"{e.filename}: {e.strerror}" if e.filename else e.strerror
        print(f"fflight: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("fflight: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
