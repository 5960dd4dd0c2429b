"""Benchmark: fflight's GL backend (generated GLSL) against Mesa's own fixed-function pipeline.

The same frame for both: a UV sphere of n×n (``--grids``, default 1000 and 100: 2M and
20k triangles) at ``--size``² (default 1024²), 8 attenuated spot lights, local viewer,
smooth shading; plus phong shading, which fixed-function GL does not have (with ``--cpu``
also for the CPU renderer).  Each figure is the median of ``--repeat`` frames (default 5)
after two warm-up frames (llvmpipe compiles shader variants over the first draws); the fastest
frames are printed too, as they are the least disturbed by other load on the machine.

* GL backend, *draw*: the scene uploaded once (:class:`fflight.glsl.backend.GLFrame`),
  then per frame clear + one glDrawElements per object + glFinish — what the
  fixed-function program below does.
* GL backend, *render_gl*: the whole :func:`fflight.glsl.render_gl` call (buffers
  uploaded, drawn, read back into an Image).
* CPU (``--cpu``): :func:`fflight.render`, the whole call.
* Mesa fixed-function: :class:`fflight.oracle.mesa_render.FixedFunctionScene` — glLight,
  glMaterial, vertex and normal arrays, glDrawElements, glFinish — on OSMesa (llvmpipe).
  It runs in a child process of this run (OSMesa and EGL in one process corrupt each
  other's heap), which draws a frame whenever asked: GL and Mesa frames alternate, so the
  load of the machine falls on both alike.

    PYTHONPATH=src python bench/render_gl.py [--grids 1000 100] [--size 1024] [--repeat 5] [--cpu]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time


from fflight.scene.builtin import builtin_mesh
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render import bench_scene, median_ms  # noqa: E402  (bench/render.py: the same scene and timing)


def sphere(n: int):
    return builtin_mesh("sphere", stacks=n, slices=n)


def mesa_child(n: int, size: int) -> None:
    """The child process: Mesa's fixed-function frame, one per 'draw' line on stdin, its time
    (ms) printed back; 'mean' prints the picture's mean colour; 'quit' ends it."""
    from fflight.oracle import mesa
    if not mesa.available():
        print(json.dumps({"error": mesa.unavailable_reason()}), flush=True)
        return
    from fflight.oracle.mesa_render import FixedFunctionScene
    ff = FixedFunctionScene(bench_scene(size), size, size, [sphere(n)])
    with ff.context:
        renderer = ff.context.renderer
    print(json.dumps({"renderer": renderer}), flush=True)
    for line in sys.stdin:
        if line.strip() == "draw":
            t = time.perf_counter()
            ff.draw()                                           # ends with glFinish
            print(json.dumps({"ms": 1000 * (time.perf_counter() - t)}), flush=True)
        elif line.strip() == "mean":
            print(json.dumps({"mean": float(ff.read()[..., :3].mean())}), flush=True)
        else:
            return


class Mesa:
    """Mesa's fixed-function frame in a child process (OSMesa and EGL in one process corrupt
    each other's heap), drawn on request so that its frames interleave with ours."""

    def __init__(self, n: int, size: int):
        cmd = [sys.executable, os.path.abspath(__file__), "--mesa-child", str(n), "--size", str(size)]
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        hello = self._reply()
        self.error, self.renderer = hello.get("error"), hello.get("renderer")

    def _reply(self) -> dict:
        line = self.proc.stdout.readline()
        return json.loads(line) if line else {"error": "the Mesa child process died"}

    def frame_ms(self) -> float:
        self.proc.stdin.write("draw\n")
        self.proc.stdin.flush()
        return self._reply()["ms"]

    def mean(self) -> float:
        self.proc.stdin.write("mean\n")
        self.proc.stdin.flush()
        return self._reply()["mean"]

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.stdin.write("quit\n")
            self.proc.stdin.close()
            self.proc.wait(timeout=60)


def interleaved(fns: dict, repeat: int, warmup: int = 2) -> tuple[dict, dict]:
    """(name → median ms, name → fastest ms), the frames of every fn taken in turn (so that
    other load on the machine falls on all of them alike).  A fn returns its own time (ms)
    or None (timed here)."""
    times = {name: [] for name in fns}
    for r in range(warmup + repeat):
        for name, fn in fns.items():
            t = time.perf_counter()
            own = fn()
            if r >= warmup:
                times[name].append(own if own is not None else 1000 * (time.perf_counter() - t))
    return ({name: statistics.median(ts) for name, ts in times.items()},
            {name: min(ts) for name, ts in times.items()})


def run(args) -> int:
    from fflight.glsl import backend, render_gl
    ok, renderer = backend.gl_available()
    if not ok:
        print(f"no GL context: {renderer}")
        return 1
    print(f"GL backend on {renderer}; {args.size}×{args.size}; 8 spot lights, attenuated, local viewer; "
          f"median of {args.repeat} frames, GL and Mesa frames interleaved")
    mesa_renderer = None
    for n in args.grids:
        mesh = sphere(n)
        tris = mesh.faces.shape[0]
        scene = bench_scene(args.size)
        smooth = backend.GLFrame(scene, shading="smooth", meshes=[mesh])
        phong = backend.GLFrame(scene, shading="phong", meshes=[mesh])
        mesa = Mesa(n, args.size)
        fns = {"smooth": lambda: (smooth.draw(), smooth.finish()) and None,
               "render_gl": lambda: render_gl(scene, meshes=[mesh]) and None,
               "phong": lambda: (phong.draw(), phong.finish()) and None}
        if mesa.error is None:
            fns["mesa"] = mesa.frame_ms
            mesa_renderer = mesa.renderer
        ms, fastest = interleaved(fns, args.repeat)
        gl_mean = float(smooth.read()[..., :3].mean())
        smooth.release()
        phong.release()
        line = (f"sphere {n}×{n} ({tris:,} triangles): GL smooth draw {ms['smooth']:7.1f} ms, "
                f"render_gl {ms['render_gl']:7.1f} ms; GL phong draw {ms['phong']:7.1f} ms")
        if "mesa" in ms:
            line += (f"; Mesa fixed-function {ms['mesa']:7.1f} ms → GL/Mesa {ms['smooth'] / ms['mesa']:.2f}"
                     f" (draw; fastest frames {fastest['smooth']:.1f} / {fastest['mesa']:.1f} ms = "
                     f"{fastest['smooth'] / fastest['mesa']:.2f}), {ms['render_gl'] / ms['mesa']:.2f} "
                     f"(render_gl); mean colour GL {gl_mean:.4f}, Mesa {mesa.mean():.4f}")
        else:
            line += f"; Mesa unavailable: {mesa.error}"
        mesa.close()
        if args.cpu:
            import fflight
            c_smooth = median_ms(lambda: fflight.render(scene, meshes=[mesh]), args.repeat, warmup=1)
            c_phong = median_ms(lambda: fflight.render(scene, meshes=[mesh], shading="phong"), args.repeat, warmup=1)
            line += f"; CPU smooth {c_smooth:7.1f} ms, phong {c_phong:7.1f} ms"
        print(line, flush=True)
    if mesa_renderer:
        print(f"Mesa fixed-function on {mesa_renderer} (OSMesa, a child process)")
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--grids", type=int, nargs="+", default=[1000, 100], help="sphere sizes n (n×n)")
    p.add_argument("--size", type=int, default=1024)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--cpu", action="store_true", help="also time the CPU renderer (smooth and phong)")
    p.add_argument("--mesa-child", type=int, metavar="N", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.mesa_child is not None:
        mesa_child(args.mesa_child, args.size)
        return 0
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
