"""Triangle rasterization (GL 2.1 §3.5 "Polygons"), tiled and parallel.

Rules, as GL / llvmpipe draw them:

* **Coverage.** Pixel (x, y) is covered when its centre (x + ½, y + ½) is inside the
  triangle.  Window x_w, y_w are first snapped to 1/256 pixel (llvmpipe's 8 subpixel bits;
  ``rint(256·x_w)`` in float64, round half to even); the edge functions are then integers,
  evaluated exactly in float64 for coordinates within ±131072 px (a guard band of 32
  screens at 4096 px).  Beyond that (clipping only at near and far lets a vertex close to
  the eye plane go far off screen) the edge functions are rounded and a centre within
  rounding error of an edge may be assigned to either side.  z_w and 1/w are not snapped.
* **Fill rule: top-left**, in GL window coordinates (y up).  A centre exactly on an edge is
  covered when, with the triangle taken counter-clockwise, the edge is a *left* edge
  (going down, dy < 0) or a *top* edge (horizontal, interior below it: dy = 0, dx < 0).
  The rule does not depend on the winding (back-facing triangles rasterise the same
  pixels), so an edge shared by two triangles draws each centre on it exactly once.
* **Depth.** z_w is interpolated linearly in screen space (gl_FragCoord.z,
  ``z0 + λ1·(z1 - z0) + λ2·(z2 - z0)`` in float64), rounded to float32 (a 32-bit float
  depth buffer, where llvmpipe's default is 24-bit fixed point), and tested with GL_LESS
  against a buffer cleared to 1.0: on equal depth the first triangle drawn stays.  With
  ``depth_test=False`` every fragment is kept, so the last triangle drawn wins.
* **Barycentrics** are perspective-correct (GL 2.1 eq. 3.6):
  ``b_k = (λ_k / w_k) / Σ_j (λ_j / w_j)`` with λ the screen-space barycentrics of the
  pixel centre.  Varyings are then ``Σ_k b_k · f_k``.
* Zero-area triangles and triangles with a non-finite x_w, y_w, z_w or 1/w produce no
  fragments.  Triangles are drawn in order.

Implementation (kernels in ``_kernels.py``): snap vertices (parallel over vertices); set
up, cull and bin triangles into 64×64-pixel tiles with per-chunk counts and prefix sums
(CSR lists in triangle order, each entry a record of the triangle's vertices and bbox);
rasterise each tile's list in order on one thread (parallel over tiles), writing tri,
depth and barycentrics of every fragment that passes the depth test.  Memory is
O(T + M + W·H) (12 bytes per triangle, 32 per vertex, 24 per triangle-tile pair);
nothing of size pixels × triangles is made.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from . import _kernels
from .clip import vertices_and_triangles

__all__ = ["Fragments", "rasterize"]


@dataclass(frozen=True)
class Fragments:
    """What the rasterizer hands to fragment shading, one sample per pixel centre.

    Arrays are in GL window orientation: row 0 is the *bottom* row of the image (flip with
    ``[::-1]`` for a top-down picture).

    Attributes
    ----------
    tri : (H, W) int32
        Index into ``tris`` of the triangle that covers the pixel centre after the depth
        test, -1 for background.
    bary : (H, W, 3) float32
        Perspective-correct weights of that triangle's three vertices (in the order of
        ``tris[tri]``), summing to 1; zeros for background.
    depth : (H, W) float32
        Window z of the kept fragment (the depth buffer); 1.0 for background.  With
        ``depth_test=False`` it is still the kept (last) fragment's z.
    """

    tri: np.ndarray
    bary: np.ndarray
    depth: np.ndarray

    @property
    def mask(self) -> np.ndarray:
        """(H, W) bool: pixels covered by some triangle."""
        return self.tri >= 0


def rasterize(win, tris, width: int, height: int, *, depth_test: bool = True) -> Fragments:
    """Rasterise triangles into a fragment record.

    Parameters
    ----------
    win : (M, 4) array
        Window coordinates ``(x_w, y_w, z_w, 1/w_c)`` from :func:`~fflight.raster.to_window`
        (origin bottom-left, pixel centres at half-integers).
    tris : (T, 3) int array
        Vertex indices; drawn in this order.
    width, height : int
        Framebuffer size; fragments outside it are scissored.
    depth_test : bool
        GL_DEPTH_TEST with glDepthFunc(GL_LESS); off: the last triangle drawn wins.

    Returns
    -------
    Fragments
        ``tri`` (H, W) int32, ``bary`` (H, W, 3) float32, ``depth`` (H, W) float32, row 0
        at the bottom.
    """
    width = int(width)
    height = int(height)
    if width <= 0 or height <= 0:
        raise ValueError(f"width, height = {width}, {height}: must be positive")
    if width > 32767 or height > 32767:
        raise ValueError(f"width, height = {width}, {height}: at most 32767 pixels")
    win, tris = vertices_and_triangles("win", win, tris)

    if tris.shape[0] == 0:
        return Fragments(np.full((height, width), -1, dtype=np.int32),
                         np.zeros((height, width, 3), np.float32),
                         np.full((height, width), 1.0, dtype=np.float32))
    if tris.shape[0] >= 2**31 or win.shape[0] >= 2**31:
        raise ValueError("at most 2**31 - 1 triangles and vertices per call")

    n_threads = numba.get_num_threads()
    n_chunks = 4 * n_threads
    v = _kernels.setup_vertices(win)
    kept_t, kept_box, n_kept, counts, first_bad = _kernels.bin_triangles(
        v, tris, width, height, n_chunks)
    if (first_bad >= 0).any():
        bad = int(first_bad[first_bad >= 0][0])
        raise ValueError(f"tris[{bad}] = {tris[bad].tolist()}: vertex indices must be in "
                         f"[0, {win.shape[0]})")
    # CSR: tile_start[tile] .. tile_start[tile+1]; chunk c of each tile after chunks < c
    per_tile = counts.sum(axis=0)
    tile_start = np.zeros(per_tile.shape[0] + 1, dtype=np.int64)
    np.cumsum(per_tile, out=tile_start[1:])
    chunk_start = tile_start[:-1] + (np.cumsum(counts, axis=0) - counts)
    rec = _kernels.fill_bins(kept_t, kept_box, n_kept, tris, chunk_start,
                             int(tile_start[-1]), width)
    # tri and depth are cleared tile by tile by the kernel, on the thread that draws the
    # tile; bary starts as fresh zero pages, so background costs no writes
    tri_buf = np.empty((height, width), dtype=np.int32)
    depth_buf = np.empty((height, width), dtype=np.float32)
    bary_buf = np.zeros((height, width, 3), dtype=np.float32)
    n_jobs = min(per_tile.shape[0], 8 * n_threads)
    _kernels.raster_tiles(v, rec, tile_start, width, height, bool(depth_test), n_jobs,
                          tri_buf, bary_buf, depth_buf)
    return Fragments(tri_buf, bary_buf, depth_buf)
