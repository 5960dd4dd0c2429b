"""Timing of the raster stage (not a test): clip → to_window → rasterize.

    PYTHONPATH=src python bench/raster.py [--size 1024] [--frames 5]

A UV sphere of radius 1 seen from distance 3 with gluPerspective(45°, 1, 0.1, 100) fills
most of the frame; it is drawn with both faces (no culling) and the depth test on.  Prints
the median of ``--frames`` frames after a warm-up call (JIT compilation / cache load).
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

from fflight.raster import clip_triangles, rasterize, to_window


def uv_sphere(n_lat: int, n_lon: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit sphere: (n_lat+1)(n_lon+1) vertices (N,3), 2·n_lat·n_lon CCW triangles (T,3)."""
    theta = np.linspace(0.0, np.pi, n_lat + 1)             # from +y (north pole) down
    phi = np.linspace(0.0, 2.0 * np.pi, n_lon + 1)
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    pos = np.stack([np.sin(th) * np.sin(ph), np.cos(th), np.sin(th) * np.cos(ph)], axis=-1)
    idx = np.arange((n_lat + 1) * (n_lon + 1)).reshape(n_lat + 1, n_lon + 1)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    tris = np.concatenate([np.stack([a, c, d], 1), np.stack([a, d, b], 1)])
    return pos.reshape(-1, 3), tris.astype(np.int64)


def perspective(fovy_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """gluPerspective."""
    f = 1.0 / np.tan(np.radians(fovy_deg) / 2.0)
    return np.array([[f / aspect, 0, 0, 0],
                     [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
                     [0, 0, -1, 0]])


def sphere_clip(n: int, distance: float = 3.0) -> tuple[np.ndarray, np.ndarray]:
    """Clip coordinates of an n×n UV sphere at (0, 0, -distance) in eye space."""
    pos, tris = uv_sphere(n, n)
    eye = np.concatenate([pos + [0.0, 0.0, -distance], np.ones((pos.shape[0], 1))], axis=1)
    proj = perspective(45.0, 1.0, 0.1, 100.0)
    # gl_Position = P · eye, written out (a BLAS matmul would leave its threads spinning
    # and competing with numba's while we time)
    clip = sum(eye[:, j, None] * proj[None, :, j] for j in range(4))
    return clip, tris


def timed(fn, frames: int) -> tuple[float, object]:
    out = fn()                                    # warm-up
    times = []
    for _ in range(frames):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--frames", type=int, default=5)
    args = ap.parse_args()
    size = args.size
    print(f"{numba.get_num_threads()} numba threads, {size}x{size} frame, "
          f"median of {args.frames}")
    for n in (1000, 100):
        clip, tris = sphere_clip(n)
        t_clip, cm = timed(lambda: clip_triangles(clip, tris), args.frames)
        t_win, win = timed(lambda: to_window(cm.clip, size, size), args.frames)
        t_rast, frags = timed(lambda: rasterize(win, cm.tris, size, size), args.frames)
        covered = int((frags.tri >= 0).sum())
        print(f"sphere {n}x{n} ({tris.shape[0]:,} triangles, {covered:,} px covered): "
              f"clip {t_clip * 1e3:.1f} ms, to_window {t_win * 1e3:.1f} ms, "
              f"rasterize {t_rast * 1e3:.1f} ms, total {(t_clip + t_win + t_rast) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
