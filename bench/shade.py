"""Benchmark: ``fflight.shade`` against Mesa llvmpipe's fixed-function lighting, same state, same run.

    PYTHONPATH=src python bench/shade.py [--vertices 1000000] [--lights 8] [--repeat 7]

The state: ``--lights`` positional spotlights with distance attenuation, a local viewer and
a specular material; float32 eye-space vertices in front of the eye with normals roughly
towards it, inside every light's cone, so almost every light contributes at every vertex.

* fflight: ``fflight.shade(lighting, positions, normals)`` (the ``auto`` backend: the numba
  kernel from 4096 vertices; the NumPy reference where the kernel cannot be imported).
* Mesa: the same state set with :mod:`fflight.oracle.mesa`, the vertices drawn as GL_POINTS
  from client-side vertex and normal arrays (glVertexPointer/glNormalPointer, glDrawArrays)
  into a 64×64 viewport, so the draw is bound by vertex processing; timed to glFinish.

Each is timed ``--repeat`` times after one warm-up, and the median reported, with the
throughput in millions of vertex-lights per second and the ratio fflight / Mesa.  Both
are first checked to compute the same colours on a subsample (Mesa's through feedback),
so the timings compare the same work.  Peak RSS is that of the whole process.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import sys
import time

import numpy as np

import fflight
from fflight import Light, Lighting, LightModel, Material


def make_state(lights: int) -> Lighting:
    """``lights`` positional spotlights around the scene, each aimed at its centre."""
    rng = np.random.default_rng(1)
    centre = np.array([0.0, 0.0, -3.0])
    out = []
    for i in range(lights):
        angle = 2 * np.pi * i / max(lights, 1)
        position = centre + [3 * np.cos(angle), 3 * np.sin(angle), 4.0]
        out.append(Light.spot(position, centre - position, cutoff=60.0, exponent=float(rng.uniform(1, 8)),
                              ambient=(0.02, 0.02, 0.02, 1), diffuse=(*rng.uniform(0.1, 0.3, 3), 1),
                              specular=(*rng.uniform(0.1, 0.3, 3), 1), space="eye",
                              constant_attenuation=0.5, linear_attenuation=0.05, quadratic_attenuation=0.01))
    return Lighting(lights=out, material=Material(specular=(0.8, 0.8, 0.8, 1), shininess=24.0),
                    light_model=LightModel(local_viewer=True))


def make_vertices(n: int):
    """(n, 3) float32 positions in front of the eye and (n, 3) float32 unit normals towards it."""
    rng = np.random.default_rng(2)
    V = np.empty((n, 3), np.float32)
    V[:, 0] = rng.uniform(-1.0, 1.0, n)
    V[:, 1] = rng.uniform(-1.0, 1.0, n)
    V[:, 2] = rng.uniform(-4.0, -2.0, n)
    N = rng.normal(0.0, 0.3, (n, 3)).astype(np.float32)
    N[:, 2] += 1.0
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    return V, N


def median_time(fn, repeat: int) -> float:
    fn()                                                    # warm-up (JIT, shader compile)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def fflight_runner(lighting, V, N):
    """A callable that shades with ``auto``, or with the reference where the kernel is missing."""
    try:
        fflight.shade(lighting, V[:4096], N[:4096])        # 4096 = auto's kernel threshold
        return "auto", lambda: fflight.shade(lighting, V, N)
    except ImportError as e:
        print(f"note: the kernel is not importable ({e}); timing backend='reference'")
        return "reference", lambda: fflight.shade(lighting, V, N, backend="reference")


def mesa_runner(ctx, lighting, V, N):
    """A callable that draws V, N as GL_POINTS with client arrays and waits for glFinish."""
    GL = ctx.GL
    ctx.apply_lighting(lighting)
    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glLoadIdentity()
    GL.glOrtho(-1.5, 1.5, -1.5, 1.5, 0.5, 10.0)           # every vertex inside: none clipped
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glLoadIdentity()
    GL.glDisable(GL.GL_DITHER)
    GL.glEnableClientState(GL.GL_VERTEX_ARRAY)
    GL.glEnableClientState(GL.GL_NORMAL_ARRAY)
    GL.glVertexPointer(3, GL.GL_FLOAT, 0, V)
    GL.glNormalPointer(GL.GL_FLOAT, 0, N)
    n = len(V)

    def draw():
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        GL.glDrawArrays(GL.GL_POINTS, 0, n)
        GL.glFinish()
    return draw


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vertices", type=int, default=1_000_000)
    ap.add_argument("--lights", type=int, default=8)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--check", type=int, default=2000, help="vertices in the agreement subsample")
    args = ap.parse_args(argv)

    lighting = make_state(args.lights)
    V, N = make_vertices(args.vertices)
    vl = args.vertices * args.lights
    print(f"{args.vertices:,} vertices x {args.lights} positional spotlights with attenuation, local viewer, "
          f"specular; float32; {os.cpu_count()} CPUs")

    backend, run_fflight = fflight_runner(lighting, V, N)
    result = run_fflight()
    t_ff = median_time(run_fflight, args.repeat)

    from fflight.oracle import mesa
    if not mesa.available():
        print(f"fflight ({backend}): {t_ff * 1e3:9.1f} ms  {vl / t_ff / 1e6:8.1f} M vertex-lights/s")
        print(f"Mesa unavailable: {mesa.unavailable_reason()}")
        return 1
    with mesa.MesaContext(64, 64) as ctx:
        print(f"Mesa: {ctx.renderer}")
        sub = np.random.default_rng(3).choice(args.vertices, min(args.check, args.vertices), replace=False)
        want = ctx.feedback_colors(lighting, V[sub].astype(np.float64), N[sub].astype(np.float64))
        diff = float(np.max(np.abs(np.asarray(result.primary[sub], np.float64) - want)))
        contributing = fflight.shade(lighting, V[sub], N[sub], terms=True, backend="reference").terms
        lit = float(np.mean((contributing.spot > 0) & (contributing.n_dot_VP > 0)))
        print(f"agreement on {len(sub)} vertices (Mesa via feedback): max |diff| = {diff:.2e}; "
              f"{lit:.0%} of vertex-lights lit", flush=True)
        if diff > 1e-4:
            print("WARNING: fflight and Mesa disagree; the timings may not compare the same work")
        t_gl = median_time(mesa_runner(ctx, lighting, V, N), args.repeat)
        GL = ctx.GL
        pixels = np.frombuffer(GL.glReadPixels(0, 0, ctx.width, ctx.height, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE),
                               np.uint8).reshape(ctx.height, ctx.width, 4)
        print(f"Mesa's draw lit {np.mean(pixels[..., :3].any(axis=-1)):.0%} of the viewport's pixels")

    r_ff, r_gl = vl / t_ff / 1e6, vl / t_gl / 1e6
    print(f"fflight ({backend}, {result.primary.dtype}): {t_ff * 1e3:9.1f} ms  {r_ff:8.1f} M vertex-lights/s"
          f"  (median of {args.repeat})")
    print(f"Mesa llvmpipe (GL_POINTS):  {t_gl * 1e3:9.1f} ms  {r_gl:8.1f} M vertex-lights/s"
          f"  (median of {args.repeat})")
    print(f"ratio fflight / Mesa: {r_ff / r_gl:.2f}")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(f"peak RSS: {rss / 1024:.0f} MiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
