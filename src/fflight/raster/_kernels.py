"""Numba kernels of the raster stage (private; use :mod:`fflight.raster`).

Plain functions over arrays and scalars, compiled with ``cache=True``; the bodies are plain
Python so ``NUMBA_DISABLE_JIT=1`` runs them unchanged.  The public functions in
``clip.py`` and ``rasterize.py`` cast every input to one fixed dtype (float64 positions,
int64 indices, C order) so each kernel is compiled for a single signature.

Conventions shared with ``rasterize.py`` (see its docstring for the full statement):

* window positions are snapped to ``SUBPIXEL = 256`` steps per pixel (llvmpipe's 8
  fractional bits) with round-half-to-even; pixel centre (x + ½, y + ½) is the integer
  point ``(256·x + 128, 256·y + 128)`` in subpixel units, so every edge function below is
  an integer computed exactly in float64 while coordinates stay within ±2**25 subpixels
  (±131072 px);
* edge function of the directed edge a→b at p: ``E = (xb-xa)(py-ya) - (yb-ya)(px-xa)``,
  multiplied by the sign of the triangle's area so that the interior is E > 0 whatever
  the winding; ``E_k`` is the edge opposite vertex k, so ``λ_k = E_k / ΣE``;
* top-left rule in GL window coordinates (y up): a centre with E == 0 is covered when the
  counter-clockwise-oriented edge is a *left* edge (dy < 0) or a *top* edge (dy == 0 and
  dx < 0).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

SUBPIXEL = 256.0          # 1 / snapping step in pixels (llvmpipe FIXED_ONE)
HALF = 128.0              # pixel centre offset in subpixel units
TILE = 64                 # screen tile edge in pixels (one thread owns one tile)


# --------------------------------------------------------------------------- clipping
@njit(cache=True, parallel=True, error_model="numpy")
def classify_triangles(clip, tris, n_chunks):
    """Per triangle: 0 = inside near & far, 1 = crosses near or far, 2 = rejected.

    clip (N,4) float64 clip coordinates; tris (T,3) int64.  Rejected = all three vertices
    outside one of the six frustum half-spaces (for near/far: entirely outside).  A
    triangle with a vertex index outside [0, N) gets 3.
    Returns (cls (T,) uint8, counts (n_chunks, 4) int64 of each class per chunk).
    """
    n = clip.shape[0]
    flat = clip.reshape(-1)        # 1-D indexing and sums of bools: this loop vectorises
    code = np.empty(n, np.uint8)
    for i in prange(n):
        x = flat[4 * i]
        y = flat[4 * i + 1]
        z = flat[4 * i + 2]
        w = flat[4 * i + 3]
        # out code, bit set = outside: 1 near (z + w < 0), 2 far (w - z < 0),
        # 4/8 right/left (w -+ x < 0), 16/32 top/bottom (w -+ y < 0); NaN is inside
        code[i] = np.uint8((z + w < 0.0) + 2 * (w - z < 0.0) + 4 * (w - x < 0.0)
                           + 8 * (w + x < 0.0) + 16 * (w - y < 0.0) + 32 * (w + y < 0.0))
    t_count = tris.shape[0]
    cls = np.empty(t_count, np.uint8)
    counts = np.zeros((n_chunks, 4), np.int64)
    step = (t_count + n_chunks - 1) // n_chunks
    for c in prange(n_chunks):
        n_cross = 0
        n_rej = 0
        n_bad = 0
        t_lo = c * step
        t_hi = min(t_count, (c + 1) * step)
        for t in range(t_lo, t_hi):
            i0 = tris[t, 0]
            i1 = tris[t, 1]
            i2 = tris[t, 2]
            if i0 < 0 or i1 < 0 or i2 < 0 or i0 >= n or i1 >= n or i2 >= n:
                cls[t] = 3
                n_bad += 1
                continue
            c0 = code[i0]
            c1 = code[i1]
            c2 = code[i2]
            if (c0 & c1 & c2) != 0:
                cls[t] = 2
                n_rej += 1
            elif ((c0 | c1 | c2) & 3) != 0:
                cls[t] = 1
                n_cross += 1
            else:
                cls[t] = 0
        counts[c, 0] = max(t_hi - t_lo, 0) - n_cross - n_rej - n_bad
        counts[c, 1] = n_cross
        counts[c, 2] = n_rej
        counts[c, 3] = n_bad
    return cls, counts


@njit(cache=True, parallel=True)
def identity_sources(n, t_count):
    """(src (n,2) int64 with rows (i, i), tri_src (t_count,) int64 = 0..t_count-1)."""
    src = np.empty((n, 2), np.int64)
    for i in prange(n):
        src[i, 0] = i
        src[i, 1] = i
    tri_src = np.empty(t_count, np.int64)
    for t in prange(t_count):
        tri_src[t] = t
    return src, tri_src


@njit(cache=True, parallel=True, error_model="numpy")
def viewport(clip, half_w, half_h, half_depth, mid_depth):
    """(M,4) clip coordinates -> (x_w, y_w, z_w, 1/w): x_w = (x/w + 1)·half_w, ...,
    z_w = z/w · half_depth + mid_depth."""
    m = clip.shape[0]
    out = np.empty((m, 4), np.float64)
    for i in prange(m):
        w = clip[i, 3]
        out[i, 0] = (clip[i, 0] / w + 1.0) * half_w
        out[i, 1] = (clip[i, 1] / w + 1.0) * half_h
        out[i, 2] = clip[i, 2] / w * half_depth + mid_depth
        out[i, 3] = 1.0 / w
    return out


@njit(cache=True, error_model="numpy")
def clip_crossing(clip, tris, idx):
    """Clip the triangles ``tris[idx]`` against near and far (Sutherland–Hodgman).

    The clipped polygon is walked along the triangle's own edges v0→v1, v1→v2, v2→v0
    (the order Sutherland–Hodgman produces, near plane then far plane): for each edge
    a→b it emits a if a is inside both planes, then the point where the edge enters the
    slab (if a is outside), then the point where it leaves it (if b is outside).  Every new
    point lies on an original edge and is computed from that edge's two original vertices,
    always from the vertex inside the plane towards the one outside, so an edge shared by
    two triangles yields bit-identical points.  The polygon is fanned from its first
    vertex.  A polygon whose boundary would have to run from the near plane to the far
    plane between two edges needs a corner at z = w = 0 (a point at infinity, only for
    input with w <= 0 that no finite eye-space triangle produces): such a triangle is
    dropped.

    Returns (new_src (V,2) int64, new_t (V,), new_pos (V,4), out_tris (U,3) int64 with new
    vertices numbered from N, out_owner (U,) int64 = position in idx, n_out (K,) int64).
    """
    n = clip.shape[0]
    k_count = idx.shape[0]
    new_src = np.empty((6 * k_count, 2), np.int64)
    new_t = np.empty(6 * k_count, np.float64)
    new_pos = np.empty((6 * k_count, 4), np.float64)
    out_tris = np.empty((7 * k_count, 3), np.int64)
    out_owner = np.empty(7 * k_count, np.int64)
    n_out = np.zeros(k_count, np.int64)
    poly = np.empty(9, np.int64)
    kind = np.empty(9, np.int64)   # -1 original vertex, 10+p entry on plane p, 20+p exit
    nv = 0
    nt = 0
    for k in range(k_count):
        tri = idx[k]
        nv_start = nv
        m = 0
        for e in range(3):
            a = tris[tri, e]
            b = tris[tri, (e + 1) % 3]
            # parameter interval [lo, hi] of a→b inside both planes (u = 0 at a)
            lo = 0.0
            hi = 1.0
            lo_plane = -1
            hi_plane = -1
            empty = False
            for p in range(2):
                # plane 0 = near (z + w >= 0), plane 1 = far (w - z >= 0)
                da = clip[a, 3] + (clip[a, 2] if p == 0 else -clip[a, 2])
                db = clip[b, 3] + (clip[b, 2] if p == 0 else -clip[b, 2])
                if da >= 0.0 and db >= 0.0:
                    continue
                if da < 0.0 and db < 0.0:
                    empty = True
                    continue
                u = da / (da - db)
                if da < 0.0:        # entering
                    if u > lo or lo_plane < 0:
                        lo = u
                        lo_plane = p
                else:               # leaving
                    if u < hi or hi_plane < 0:
                        hi = u
                        hi_plane = p
            if empty or lo > hi:
                continue
            if lo_plane < 0:
                poly[m] = a
                kind[m] = -1
                m += 1
            for side in range(2):
                p = lo_plane if side == 0 else hi_plane
                if p < 0:
                    continue
                da = clip[a, 3] + (clip[a, 2] if p == 0 else -clip[a, 2])
                db = clip[b, 3] + (clip[b, 2] if p == 0 else -clip[b, 2])
                if da >= 0.0:
                    i_in, i_out, d_in, d_out = a, b, da, db
                else:
                    i_in, i_out, d_in, d_out = b, a, db, da
                t = d_in / (d_in - d_out)
                kind[m] = (10 if side == 0 else 20) + p
                if t == 0.0:            # the in-vertex itself lies on the plane
                    poly[m] = i_in
                    m += 1
                    continue
                new_src[nv, 0] = i_in
                new_src[nv, 1] = i_out
                new_t[nv] = t
                for c in range(4):
                    new_pos[nv, c] = (1.0 - t) * clip[i_in, c] + t * clip[i_out, c]
                poly[m] = n + nv
                nv += 1
                m += 1
        # an exit on one plane followed by an entry on the other: corner at w = 0
        bad = False
        for j in range(m):
            if kind[j] >= 20:
                for jj in range(1, m + 1):
                    q = kind[(j + jj) % m]
                    if q >= 10:
                        if q < 20 and q - 10 != kind[j] - 20:
                            bad = True
                        break
        # drop repeated vertices (a vertex lying exactly on a plane)
        mm = 0
        for j in range(m):
            if mm == 0 or poly[j] != poly[mm - 1]:
                poly[mm] = poly[j]
                mm += 1
        while mm > 1 and poly[mm - 1] == poly[0]:
            mm -= 1
        m = mm
        if bad or m < 3:
            nv = nv_start
            continue
        for j in range(1, m - 1):
            out_tris[nt, 0] = poly[0]
            out_tris[nt, 1] = poly[j]
            out_tris[nt, 2] = poly[j + 1]
            out_owner[nt] = k
            nt += 1
        n_out[k] = m - 2
    return new_src[:nv], new_t[:nv], new_pos[:nv], out_tris[:nt], out_owner[:nt], n_out


# ------------------------------------------------------------------------ rasterizing
@njit(cache=True, parallel=True, error_model="numpy")
def setup_vertices(win):
    """Per-vertex raster data: (M,4) window coords -> V (M,4) = (sx, sy, z_w, 1/w).

    sx, sy are x_w, y_w snapped to 1/256 px (integer-valued float64, round half to even).
    A vertex with a non-finite x_w, y_w, z_w or 1/w gets sx = NaN, which makes every
    triangle using it fail the area test.
    """
    m = win.shape[0]
    v = np.empty((m, 4), np.float64)
    src = win.reshape(-1)
    dst = v.reshape(-1)          # 1-D indexing: this loop vectorises
    for i in prange(m):
        x = np.rint(src[4 * i] * SUBPIXEL)
        y = np.rint(src[4 * i + 1] * SUBPIXEL)
        z = src[4 * i + 2]
        q = src[4 * i + 3]
        ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(z) & np.isfinite(q)
        dst[4 * i] = x if ok else np.nan
        dst[4 * i + 1] = y
        dst[4 * i + 2] = z
        dst[4 * i + 3] = q
    return v


@njit(cache=True)
def _mn(a, b):
    return a if a < b else b


@njit(cache=True)
def _mx(a, b):
    return a if a > b else b


@njit(cache=True)
def _edge(xa, ya, xb, yb, sgn):
    """s·E for edge a→b as E(p) = A·(px - xa) + B·(py - ya); returns (A, B, threshold)."""
    a = (ya - yb) * sgn
    b = (xb - xa) * sgn
    # oriented edge (dx, dy) = (b, -a); top-left: dy < 0, or dy == 0 and dx < 0
    top_left = (a > 0.0) or (a == 0.0 and b < 0.0)
    thr = -0.5 if top_left else 0.0   # covered iff E > thr (E is an integer)
    return a, b, thr


@njit(cache=True)
def _covers(x0, y0, x1, y1, x2, y2, sgn, cx, cy):
    """Top-left coverage of the centre (cx, cy) (subpixel units) by the triangle."""
    a0, b0, t0 = _edge(x1, y1, x2, y2, sgn)
    a1, b1, t1 = _edge(x2, y2, x0, y0, sgn)
    a2, b2, t2 = _edge(x0, y0, x1, y1, sgn)
    return ((a0 * (cx - x1) + b0 * (cy - y1) > t0)
            & (a1 * (cx - x2) + b1 * (cy - y2) > t1)
            & (a2 * (cx - x0) + b2 * (cy - y0) > t2))


@njit(cache=True, parallel=True, error_model="numpy")
def bin_triangles(v, tris, width, height, n_chunks):
    """Setup + binning pass: cull triangles, count the rest per screen tile.

    Chunk c covers triangles [c·step, (c+1)·step) and writes the triangles it keeps, in
    order, to the same range of kept_t (T,) int32 with their pixel boxes in kept_box (T,)
    int64 = px0 | px1<<16 | py0<<32 | py1<<48 (the viewport pixels whose centres lie in
    the triangle's bbox).  Returns (kept_t, kept_box, n_kept (C,), counts (C, n_tiles)
    int64, first_bad (C,) int64: first triangle with a vertex index outside [0, M), or -1).

    Dropped: zero or non-finite area, no pixel centre in the bbox, and, when the bbox
    holds one or two centres, not covering either (tested here with the exact edge
    functions; the box shrinks to the covered centre when only one is, so a one-pixel
    box in the tile pass is known to be covered).
    """
    m = v.shape[0]
    t_count = tris.shape[0]
    ntx = (width + TILE - 1) // TILE
    nty = (height + TILE - 1) // TILE
    kept_t = np.empty(t_count, np.int32)
    kept_box = np.empty(t_count, np.int64)
    n_kept = np.zeros(n_chunks, np.int64)
    counts = np.zeros((n_chunks, ntx * nty), np.int64)
    first_bad = np.full(n_chunks, -1, np.int64)
    step = (t_count + n_chunks - 1) // n_chunks
    xhi = width - 1.0
    yhi = height - 1.0
    for c in prange(n_chunks):
        k = c * step
        for t in range(c * step, min(t_count, (c + 1) * step)):
            i0 = tris[t, 0]
            i1 = tris[t, 1]
            i2 = tris[t, 2]
            if (i0 < 0) | (i1 < 0) | (i2 < 0) | (i0 >= m) | (i1 >= m) | (i2 >= m):
                if first_bad[c] < 0:
                    first_bad[c] = t
                continue
            x0, y0, x1, y1 = v[i0, 0], v[i0, 1], v[i1, 0], v[i1, 1]
            x2, y2 = v[i2, 0], v[i2, 1]
            area2 = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
            sgn = 1.0 if area2 > 0.0 else -1.0
            # pixels whose centre 256·p + 128 lies in [min, max], scissored to the viewport
            fx0 = _mx(np.ceil((_mn(_mn(x0, x1), x2) - HALF) * (1.0 / SUBPIXEL)), 0.0)
            fx1 = _mn(np.floor((_mx(_mx(x0, x1), x2) - HALF) * (1.0 / SUBPIXEL)), xhi)
            fy0 = _mx(np.ceil((_mn(_mn(y0, y1), y2) - HALF) * (1.0 / SUBPIXEL)), 0.0)
            fy1 = _mn(np.floor((_mx(_mx(y0, y1), y2) - HALF) * (1.0 / SUBPIXEL)), yhi)
            # zero, NaN (non-finite vertex) and inf areas all fail
            if not ((abs(area2) > 0.0) & (abs(area2) < np.inf) & (fx0 <= fx1) & (fy0 <= fy1)):
                continue
            if (fx1 - fx0) + (fy1 - fy0) <= 1.0:
                # one or two candidate centres: (fx0, fy0) and (fx1, fy1)
                cov_a = _covers(x0, y0, x1, y1, x2, y2, sgn,
                                fx0 * SUBPIXEL + HALF, fy0 * SUBPIXEL + HALF)
                cov_b = _covers(x0, y0, x1, y1, x2, y2, sgn,
                                fx1 * SUBPIXEL + HALF, fy1 * SUBPIXEL + HALF)
                if not (cov_a | cov_b):
                    continue
                fx0 = fx0 if cov_a else fx1
                fy0 = fy0 if cov_a else fy1
                fx1 = fx1 if cov_b else fx0
                fy1 = fy1 if cov_b else fy0
            px0 = int(fx0)
            px1 = int(fx1)
            py0 = int(fy0)
            py1 = int(fy1)
            kept_t[k] = t
            kept_box[k] = px0 | (px1 << 16) | (py0 << 32) | (py1 << 48)
            k += 1
            for ty in range(py0 // TILE, py1 // TILE + 1):
                for tx in range(px0 // TILE, px1 // TILE + 1):
                    counts[c, ty * ntx + tx] += 1
        n_kept[c] = k - c * step
    return kept_t, kept_box, n_kept, counts, first_bad


@njit(cache=True, parallel=True, error_model="numpy")
def fill_bins(kept_t, kept_box, n_kept, tris, chunk_start, n_entries, width):
    """Scatter the kept triangles into per-tile lists (CSR).

    chunk_start (C, n_tiles) is where chunk c writes its first triangle of each tile, so
    every list is in triangle order whatever the number of threads.  Each entry is one
    record of what the tile pass needs, so that pass reads its list sequentially:
    ``rec[j] = (pixel bbox, i0 | i1 << 32, i2 | t << 32)`` (E,3) int64.
    """
    ntx = (width + TILE - 1) // TILE
    n_chunks = chunk_start.shape[0]
    step = (kept_t.shape[0] + n_chunks - 1) // n_chunks
    rec = np.empty((n_entries, 3), np.int64)
    for c in prange(n_chunks):
        pos = chunk_start[c].copy()
        for k in range(c * step, c * step + n_kept[c]):
            t = np.int64(kept_t[k])
            box = kept_box[k]
            px0 = box & 0xFFFF
            px1 = (box >> 16) & 0xFFFF
            py0 = (box >> 32) & 0xFFFF
            py1 = (box >> 48) & 0xFFFF
            r1 = tris[t, 0] | (tris[t, 1] << 32)
            r2 = tris[t, 2] | (t << 32)
            for ty in range(py0 // TILE, py1 // TILE + 1):
                for tx in range(px0 // TILE, px1 // TILE + 1):
                    tile = ty * ntx + tx
                    j = pos[tile]
                    rec[j, 0] = box
                    rec[j, 1] = r1
                    rec[j, 2] = r2
                    pos[tile] = j + 1
    return rec


@njit(cache=True)
def _span(lo, hi, e, step, thr):
    """Narrow [lo, hi] to the i with e + i·step > thr, without branches.

    e, step are integers and thr is 0 or -0.5, so r = (thr - e) / step is an exact
    integer or at least 1/(2|step|) >= 2**-35 away from one (|step| <= 2**34 in the exact
    range), while its rounding error is below 2**-46 wherever r is within the row: the
    floor / ceil of the computed quotient are exact where they matter.
    """
    r = (thr - e) / step                  # ±inf or NaN when step == 0 (numpy errors)
    lo = _mx(lo, np.floor(r) + 1.0) if step > 0.0 else lo     # i > r
    hi = _mn(hi, np.ceil(r) - 1.0) if step < 0.0 else hi      # i < r
    return lo, (-1.0 if (step == 0.0) & (not e > thr) else hi)


@njit(cache=True)
def _fragment(e0, e1, e2, inv_area2, z0, dz1, dz2, q0, q1, q2):
    """(gl_FragCoord.z as float32, bary_0, bary_1, bary_2) from the edge values e_k."""
    z = np.float32(z0 + (e1 * dz1 + e2 * dz2) * inv_area2)
    w0 = e0 * q0
    w1 = e1 * q1
    w2 = e2 * q2
    ws = w0 + w1 + w2
    bad = not ((ws > 0.0) & (ws < np.inf))
    w0 = e0 if bad else w0
    w1 = e1 if bad else w1
    w2 = e2 if bad else w2
    inv = 1.0 / ((e0 + e1 + e2) if bad else ws)
    return z, w0 * inv, w1 * inv, w2 * inv


WIDE = 16    # boxes at least this wide find row spans by division, drawn vectorised


@njit(cache=True, error_model="numpy")
def raster_tile(v, rec, j0, j1, bx0, bx1, by0, by1, width, depth_test,
                tri_buf, bary_buf, depth_buf):
    """Draw entries rec[j0:j1] into the tile [bx0, bx1] × [by0, by1], in order.

    A box of one pixel centre is known covered (bin_triangles tested it).  In other
    boxes each row's covered pixels form one span (the triangle is convex).  In a
    box narrower than WIDE pixels the row is stepped to its first covered centre and
    drawn to its last; in a wider one the span is found exactly from the three edge
    functions by :func:`_span` and drawn by a loop without branches (the depth test is
    a select), which LLVM vectorises.  (This is a separate, serial function because the
    same loop inside a prange body is not vectorised.)

    Per fragment (GL 2.1 §3.5.1): with λ_k = e_k / (2·area),
    gl_FragCoord.z = z0 + λ1·(z1 - z0) + λ2·(z2 - z0) (float64, rounded to float32),
    bary_k = (λ_k / w_k) / Σ_j (λ_j / w_j), or λ_k where that sum is not positive
    (vertices with w <= 0 that were not clipped).
    """
    tri_flat = tri_buf.reshape(-1)
    depth_flat = depth_buf.reshape(-1)
    bary_flat = bary_buf.reshape(-1)
    one = np.uint64(1)
    two = np.uint64(2)
    three = np.uint64(3)
    # glClear, tile by tile (bary_buf comes zeroed: untouched pages cost nothing)
    tri_buf[by0:by1 + 1, bx0:bx1 + 1] = -1
    depth_buf[by0:by1 + 1, bx0:bx1 + 1] = 1.0
    for j in range(j0, j1):
        box = rec[j, 0]
        i0 = rec[j, 1] & 0xFFFFFFFF
        i1 = rec[j, 1] >> 32
        i2 = rec[j, 2] & 0xFFFFFFFF
        t = np.int32(rec[j, 2] >> 32)
        x0, y0, z0, q0 = v[i0, 0], v[i0, 1], v[i0, 2], v[i0, 3]
        x1, y1, z1, q1 = v[i1, 0], v[i1, 1], v[i1, 2], v[i1, 3]
        x2, y2, z2, q2 = v[i2, 0], v[i2, 1], v[i2, 2], v[i2, 3]
        dz1 = z1 - z0
        dz2 = z2 - z0
        px0 = box & 0xFFFF
        px1 = (box >> 16) & 0xFFFF
        py0 = (box >> 32) & 0xFFFF
        py1 = (box >> 48) & 0xFFFF
        area2 = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        sgn = 1.0 if area2 > 0.0 else -1.0
        inv_area2 = 1.0 / (area2 * sgn)
        if px0 == px1 and py0 == py1:
            # one centre, known covered (a box never straddles tiles then)
            cx = px0 * SUBPIXEL + HALF
            cy = py0 * SUBPIXEL + HALF
            e0 = sgn * ((y1 - y2) * (cx - x1) + (x2 - x1) * (cy - y1))
            e1 = sgn * ((y2 - y0) * (cx - x2) + (x0 - x2) * (cy - y2))
            e2 = sgn * ((y0 - y1) * (cx - x0) + (x1 - x0) * (cy - y0))
            z, c0, c1, c2 = _fragment(e0, e1, e2, inv_area2, z0, dz1, dz2, q0, q1, q2)
            if (not depth_test) or z < depth_buf[py0, px0]:
                depth_buf[py0, px0] = z
                tri_buf[py0, px0] = t
                bary_buf[py0, px0, 0] = c0
                bary_buf[py0, px0, 1] = c1
                bary_buf[py0, px0, 2] = c2
            continue
        a0, b0, t0 = _edge(x1, y1, x2, y2, sgn)
        a1, b1, t1 = _edge(x2, y2, x0, y0, sgn)
        a2, b2, t2 = _edge(x0, y0, x1, y1, sgn)
        px0 = max(px0, bx0)
        px1 = min(px1, bx1)
        py0 = max(py0, by0)
        py1 = min(py1, by1)
        s0 = a0 * SUBPIXEL
        s1 = a1 * SUBPIXEL
        s2 = a2 * SUBPIXEL
        cx = px0 * SUBPIXEL + HALF
        last = px1 - px0
        for py in range(py0, py1 + 1):
            cy = py * SUBPIXEL + HALF
            # edge values at the row's first pixel centre
            e0 = a0 * (cx - x1) + b0 * (cy - y1)
            e1 = a1 * (cx - x2) + b1 * (cy - y2)
            e2 = a2 * (cx - x0) + b2 * (cy - y0)
            if last < WIDE:
                # narrow box: step to the first covered centre, draw up to the last
                k = 0
                while k <= last and not ((e0 > t0) & (e1 > t1) & (e2 > t2)):
                    k += 1
                    e0 += s0
                    e1 += s1
                    e2 += s2
                while k <= last and (e0 > t0) & (e1 > t1) & (e2 > t2):
                    px = px0 + k
                    z, c0, c1, c2 = _fragment(e0, e1, e2, inv_area2,
                                              z0, dz1, dz2, q0, q1, q2)
                    if (not depth_test) or z < depth_buf[py, px]:
                        depth_buf[py, px] = z
                        tri_buf[py, px] = t
                        bary_buf[py, px, 0] = c0
                        bary_buf[py, px, 1] = c1
                        bary_buf[py, px, 2] = c2
                    k += 1
                    e0 += s0
                    e1 += s1
                    e2 += s2
                continue
            lo, hi = _span(0.0, float(last), e0, s0, t0)
            lo, hi = _span(lo, hi, e1, s1, t1)
            lo, hi = _span(lo, hi, e2, s2, t2)
            if lo > hi:           # (never convert a negative hi to uint64)
                continue
            base = np.uint64(py * width + px0)
            for k in range(np.uint64(lo), np.uint64(hi) + one):
                fk = float(k)
                z, c0, c1, c2 = _fragment(e0 + fk * s0, e1 + fk * s1,
                                          e2 + fk * s2, inv_area2,
                                          z0, dz1, dz2, q0, q1, q2)
                idx = base + k
                old = depth_flat[idx]
                ok = (z < old) | (not depth_test)    # glDepthFunc(GL_LESS)
                depth_flat[idx] = z if ok else old
                tri_flat[idx] = t if ok else tri_flat[idx]
                b = three * idx
                bary_flat[b] = np.float32(c0) if ok else bary_flat[b]
                bary_flat[b + one] = np.float32(c1) if ok else bary_flat[b + one]
                bary_flat[b + two] = np.float32(c2) if ok else bary_flat[b + two]


@njit(cache=True, parallel=True, error_model="numpy")
def raster_tiles(v, rec, tile_start, width, height, depth_test, n_jobs,
                 tri_buf, bary_buf, depth_buf):
    """Rasterise every tile's list (fragment → depth test → write), tiles in parallel.

    One job owns tiles job, job + n_jobs, ...; a tile's pixels are written by that job
    only (cleared first: tri -1, depth 1.0), so the result equals the serial order.
    tri_buf (H,W) int32 and depth_buf (H,W) float32 may hold anything on entry,
    bary_buf (H,W,3) float32 must be zero.
    """
    ntx = (width + TILE - 1) // TILE
    n_tiles = tile_start.shape[0] - 1
    for job in prange(n_jobs):
        for tile in range(job, n_tiles, n_jobs):
            bx0 = (tile % ntx) * TILE
            by0 = (tile // ntx) * TILE
            raster_tile(v, rec, tile_start[tile], tile_start[tile + 1],
                        bx0, min(bx0 + TILE, width) - 1, by0, min(by0 + TILE, height) - 1,
                        width, depth_test, tri_buf, bary_buf, depth_buf)
