"""Raster stage: clipping, viewport, facing, and the rasterizer against a NumPy reference."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from fflight.raster import (ClippedMesh, Fragments, clip_triangles, front_facing,
                            interpolate_clipped, rasterize, signed_area, to_window)

SUB = 256.0   # subpixel steps per pixel (llvmpipe's 8 fractional bits)


# ------------------------------------------------------------------ NumPy reference
def ref_rasterize(win, tris, width, height, depth_test=True):
    """Slow, obviously-correct rasteriser: every triangle against every pixel centre.

    Same conventions as fflight.raster.rasterize: snap to 1/256 px, top-left rule in GL
    window coordinates (y up) for the counter-clockwise-oriented triangle, z linear in
    screen space rounded to float32, GL_LESS, perspective-correct barycentrics.
    """
    win = np.asarray(win, dtype=np.float64)
    sx = np.rint(win[:, 0] * SUB)
    sy = np.rint(win[:, 1] * SUB)
    px, py = np.meshgrid(np.arange(width), np.arange(height))
    cx = px * SUB + SUB / 2
    cy = py * SUB + SUB / 2
    tri = np.full((height, width), -1, np.int32)
    depth = np.full((height, width), 1.0, np.float32)
    bary = np.zeros((height, width, 3), np.float32)
    for t, idx in enumerate(np.asarray(tris)):
        if not np.isfinite(win[idx]).all():
            continue
        x, y = sx[idx], sy[idx]
        z, q = win[idx, 2], win[idx, 3]
        area2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
        if area2 == 0:
            continue
        s = 1.0 if area2 > 0 else -1.0
        e = []
        inside = np.ones((height, width), bool)
        for k in range(3):                       # edge opposite vertex k: a -> b
            a, b = (k + 1) % 3, (k + 2) % 3
            ek = s * ((x[b] - x[a]) * (cy - y[a]) - (y[b] - y[a]) * (cx - x[a]))
            dx, dy = s * (x[b] - x[a]), s * (y[b] - y[a])     # counter-clockwise edge
            top_left = dy < 0 or (dy == 0 and dx < 0)
            inside &= (ek > 0) | ((ek == 0) & top_left)
            e.append(ek)
        zf = (z[0] + (e[1] * (z[1] - z[0]) + e[2] * (z[2] - z[0])) / (area2 * s)
              ).astype(np.float32)
        if depth_test:
            inside &= zf < depth
        w = [e[k] * q[k] for k in range(3)]
        ws = w[0] + w[1] + w[2]
        depth[inside] = zf[inside]
        tri[inside] = t
        for k in range(3):
            bary[..., k][inside] = (w[k] / np.where(inside, ws, 1.0))[inside]
    return tri, bary, depth


def assert_frags_equal(frags, ref):
    tri, bary, depth = ref
    bad = np.argwhere(frags.tri != tri)
    assert bad.size == 0, f"{len(bad)} pixels differ on tri, first (y, x) = {bad[:5].tolist()}"
    err = np.abs(frags.bary - bary)
    where = np.unravel_index(err.argmax(), err.shape)
    assert err.max() <= 1e-6, f"bary differs by {err.max()} at {where}"
    np.testing.assert_array_equal(frags.depth, depth)


def coverage_count(win, tris, width, height):
    """How many triangles cover each pixel, each rasterised on its own (no depth test)."""
    count = np.zeros((height, width), int)
    for t in np.asarray(tris):
        count += rasterize(win, t[None], width, height, depth_test=False).tri >= 0
    return count


def window(xy, z=0.5, q=1.0):
    """(M,4) window coordinates from (M,2) pixel positions."""
    xy = np.asarray(xy, np.float64)
    out = np.empty((len(xy), 4))
    out[:, :2] = xy
    out[:, 2] = z
    out[:, 3] = q
    return out


def perspective(fovy, aspect, near, far):
    f = 1.0 / np.tan(np.radians(fovy) / 2)
    return np.array([[f / aspect, 0, 0, 0], [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
                     [0, 0, -1, 0]])


# ---------------------------------------------------------------------------- clipping
def test_clip_near_one_vertex_behind():
    clip = np.array([[0.0, 0.0, -2.0, 1.0],     # z + w = -1: behind the near plane
                     [1.0, 0.0, 0.5, 1.0],
                     [0.0, 1.0, 0.5, 1.0]])
    cm = clip_triangles(clip, [[0, 1, 2]])
    assert isinstance(cm, ClippedMesh)
    # new vertices on edges 1->0 and 2->0, measured from the inside vertex:
    # t = d_in / (d_in - d_out) = 1.5 / 2.5
    np.testing.assert_array_equal(cm.src, [[0, 0], [1, 1], [2, 2], [1, 0], [2, 0]])
    np.testing.assert_allclose(cm.t, [0, 0, 0, 0.6, 0.6], rtol=0, atol=1e-15)
    np.testing.assert_allclose(cm.clip[3:], [[0.4, 0.0, -1.0, 1.0], [0.0, 0.4, -1.0, 1.0]],
                               atol=1e-15)
    np.testing.assert_allclose(cm.clip[3:, 2] + cm.clip[3:, 3], 0, atol=1e-15)  # z = -w
    # fan from the first polygon vertex, in the triangle's order and winding
    np.testing.assert_array_equal(cm.tris, [[3, 1, 2], [3, 2, 4]])
    np.testing.assert_array_equal(cm.tri_src, [0, 0])
    assert cm.n_input == 3
    assert np.all(signed_area(cm.clip, cm.tris) > 0) and signed_area(clip, [[0, 1, 2]])[0] > 0
    # attributes interpolate linearly in clip space, and reproduce the positions
    rgba = np.array([[1.0, 0, 0, 1], [0, 1.0, 0, 1], [0, 0, 1.0, 1]])
    col = interpolate_clipped(cm, rgba)
    np.testing.assert_allclose(col, [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1],
                                     [0.6, 0.4, 0, 1], [0.6, 0, 0.4, 1]], atol=1e-15)
    np.testing.assert_array_equal(interpolate_clipped(cm, clip), cm.clip)
    np.testing.assert_allclose(interpolate_clipped(cm, [1.0, 2.0, 3.0]),
                               [1, 2, 3, 1.4, 1.8], atol=1e-15)


def test_clip_two_vertices_behind_and_fully_outside():
    clip = np.array([[0.0, 0.0, -3.0, 1.0], [2.0, 0.0, -3.0, 1.0], [0.0, 1.0, 0.0, 1.0],
                     [0.0, 0.0, -5.0, 1.0], [1.0, 0.0, -5.0, 1.0], [0.0, 1.0, -4.0, 1.0],
                     [0.0, 0.0, 5.0, 1.0], [1.0, 0.0, 5.0, 1.0], [0.0, 1.0, 4.0, 1.0]])
    cm = clip_triangles(clip, [[0, 1, 2], [3, 4, 5], [6, 7, 8]])
    # triangle 0 keeps one corner: a smaller triangle with two new vertices at
    # t = d_in / (d_in - d_out) = 1/3 from v2, walked v1->v2 (entry), v2, v2->v0 (exit)
    np.testing.assert_array_equal(cm.tri_src, [0])
    np.testing.assert_array_equal(cm.tris, [[9, 2, 10]])
    np.testing.assert_array_equal(cm.src[9:], [[2, 1], [2, 0]])
    np.testing.assert_allclose(cm.t[9:], [1 / 3, 1 / 3], atol=1e-15)
    np.testing.assert_allclose(cm.clip[9:], [[2 / 3, 2 / 3, -1, 1], [0, 2 / 3, -1, 1]],
                               atol=1e-15)
    assert signed_area(clip, [[0, 1, 2]])[0] > 0 and signed_area(cm.clip, cm.tris)[0] > 0
    # triangles 1 (behind near) and 2 (beyond far) are dropped


def test_clip_near_and_far_pentagon_keeps_winding():
    clip = np.array([[0.0, 0.0, -3.0, 1.0],     # behind near
                     [0.0, 1.0, 3.0, 1.0],      # beyond far
                     [1.0, 0.0, 0.0, 1.0]])     # inside
    cm = clip_triangles(clip, [[0, 1, 2]])
    third = 1 / 3
    np.testing.assert_allclose(cm.clip[3:], [[0, third, -1, 1], [0, 2 * third, 1, 1],
                                             [2 * third, third, 1, 1], [2 * third, 0, -1, 1]],
                               atol=1e-15)
    np.testing.assert_array_equal(cm.tris, [[3, 4, 5], [3, 5, 2], [3, 2, 6]])
    np.testing.assert_array_equal(cm.tri_src, [0, 0, 0])
    z, w = cm.clip[:, 2], cm.clip[:, 3]
    used = np.unique(cm.tris)
    assert np.all(np.abs(z[used]) <= w[used] + 1e-15)
    # same (clockwise) winding as the input, and the fan covers the clipped pentagon
    # (w = 1, so the xy plane is the screen)
    area = signed_area(cm.clip, cm.tris)
    assert signed_area(clip, [[0, 1, 2]])[0] < 0 and np.all(area < 0)
    poly = np.array([[0, third], [0, 2 * third], [2 * third, third], [1, 0], [2 * third, 0]])
    x, y = poly.T
    shoelace = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    np.testing.assert_allclose(area.sum(), shoelace, atol=1e-15)


def test_clip_order_tri_src_and_passthrough():
    clip = np.array([[0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0],
                     [0.0, 0.0, -2.0, 1.0], [0.0, 0.0, -9.0, 1.0], [5.0, 0.0, 0.0, 1.0],
                     [6.0, 0.0, 0.0, 1.0], [5.0, 1.0, 0.0, 1.0]])
    tris = [[0, 1, 2], [3, 1, 2], [4, 3, 3], [0, 2, 1], [5, 6, 7]]
    cm = clip_triangles(clip, tris)
    # inside triangles keep their own vertex indices; the crossing one is fanned in place;
    # the one behind near is dropped, and so is the one right of x = w (trivial reject)
    np.testing.assert_array_equal(cm.tri_src, [0, 1, 1, 3])
    np.testing.assert_array_equal(cm.tris[[0, 3]], [[0, 1, 2], [0, 2, 1]])
    assert cm.tris[1:3].max() >= 8 and cm.clip.shape == (10, 4)


def test_clip_fast_path_and_shared_edges():
    rng = np.random.default_rng(1)
    clip = np.concatenate([rng.uniform(-0.5, 0.5, (50, 3)), np.ones((50, 1))], axis=1)
    tris = rng.integers(0, 50, (80, 3))
    cm = clip_triangles(clip, tris)
    np.testing.assert_array_equal(cm.tris, tris)
    np.testing.assert_array_equal(cm.tri_src, np.arange(80))
    np.testing.assert_array_equal(cm.clip, clip)
    np.testing.assert_array_equal(cm.src, np.stack([np.arange(50)] * 2, 1))
    # an edge shared by two crossing triangles is cut at bit-identical points
    clip = np.array([[0.0, 0.0, -3.0, 1.0], [1.0, 0.3, 0.7, 1.0],
                     [0.1, 1.0, 0.2, 1.0], [-1.0, 0.5, 0.1, 1.0]])
    cm = clip_triangles(clip, [[0, 1, 2], [2, 3, 0]])
    new = cm.clip[4:]
    on_shared = new[np.all(np.sort(cm.src[4:], axis=1) == [0, 2], axis=1)]
    assert len(on_shared) == 2 and np.array_equal(on_shared[0], on_shared[1])


def sutherland_hodgman(poly):
    """Textbook Sutherland–Hodgman (Mesa's loop: edges v0→v1 ... v(n-1)→v0, emit the
    edge's start if inside, then its crossing point), near then far, on (n,4) positions."""
    for dist in (lambda v: v[2] + v[3], lambda v: v[3] - v[2]):
        out = []
        for i in range(len(poly)):
            prev, cur = poly[i], poly[(i + 1) % len(poly)]
            dp, dc = dist(prev), dist(cur)
            if dp >= 0:
                out.append(prev)
            if (dp < 0) != (dc < 0):
                a, b, da, db = (prev, cur, dp, dc) if dp >= 0 else (cur, prev, dc, dp)
                t = da / (da - db)
                out.append((1 - t) * a + t * b)
        poly = out
        if not poly:
            return []
    return poly


def test_clip_matches_sutherland_hodgman():
    rng = np.random.default_rng(5)
    n = 300
    w = rng.uniform(0.5, 2.0, n)
    clip = np.column_stack([rng.uniform(-1, 1, (n, 2)) * w[:, None],
                            rng.uniform(-3, 3, n) * w, w])
    tris = np.array([rng.choice(n, 3, replace=False) for _ in range(200)])
    cm = clip_triangles(clip, tris)
    for k, tri in enumerate(tris):
        expect = sutherland_hodgman([clip[i] for i in tri])
        fan = cm.tris[cm.tri_src == k]
        if len(expect) < 3:
            assert len(fan) == 0
            continue
        got = cm.clip[np.concatenate([fan[0], fan[1:, 2]])]
        np.testing.assert_allclose(got, np.array(expect), atol=1e-12)
        got_src = interpolate_clipped(cm, clip)[np.concatenate([fan[0], fan[1:, 2]])]
        np.testing.assert_array_equal(got_src, got)
    assert len(np.unique(cm.tri_src)) > 100 and cm.clip.shape[0] > n + 100


def test_clip_corner_at_infinity_is_dropped():
    # w < 0 for v1: the clipped region would need the point z = w = 0 (at infinity)
    clip = np.array([[0.0, 0.0, -0.5, 1.0], [0.0, 1.0, 0.0, -1.0], [1.0, 0.0, 0.5, 1.0]])
    cm = clip_triangles(clip, [[0, 1, 2]])
    assert cm.tris.shape == (0, 3) and cm.tri_src.shape == (0,)


def test_clip_rejects_bad_indices():
    with pytest.raises(ValueError, match="tris"):
        clip_triangles(np.zeros((3, 4)), [[0, 1, 3]])


# ----------------------------------------------------------------- viewport and facing
def test_to_window_numbers():
    clip = np.array([[0.0, 0.0, 0.0, 1.0], [-2.0, 2.0, -2.0, 2.0], [0.5, -0.5, 0.25, 0.5]])
    win = to_window(clip, 640, 480)
    np.testing.assert_allclose(win, [[320, 240, 0.5, 1.0],
                                     [0, 480, 0.0, 0.5],
                                     [640, 0, 0.75, 2.0]], atol=1e-12)
    win = to_window(clip, 640, 480, depth_range=(0.25, 0.75))
    np.testing.assert_allclose(win[:, 2], [0.5, 0.25, 0.625], atol=1e-15)
    win = to_window([[1.0, 1.0, 1.0, 0.0]], 8, 8)       # w = 0: not finite, no warning
    assert not np.isfinite(win).all()


def test_signed_area_and_facing():
    win = window([[0, 0], [4, 0], [0, 2], [1, 1], [2, 2]])
    tris = [[0, 1, 2], [0, 2, 1], [0, 3, 4]]            # ccw, cw, degenerate
    area = signed_area(win, tris)
    np.testing.assert_allclose(area, [4.0, -4.0, 0.0])
    # GL's own form: a = 1/2 sum x_i y_{i+1} - x_{i+1} y_i
    x, y = win[:, 0][np.array(tris)], win[:, 1][np.array(tris)]
    np.testing.assert_allclose(area, 0.5 * np.sum(x * np.roll(y, -1, 1) - np.roll(x, -1, 1) * y, 1))
    np.testing.assert_array_equal(front_facing(area, "ccw"), [True, False, False])
    np.testing.assert_array_equal(front_facing(area, "cw"), [False, True, False])
    with pytest.raises(ValueError):
        front_facing(area, "left")


# ------------------------------------------------------------------------- fill rule
def test_square_top_left_rule():
    # corners exactly on pixel centres (i + 1/2): left and top edges are in, right and
    # bottom edges out (GL window coordinates, y up)
    win = window([[0.5, 0.5], [4.5, 0.5], [4.5, 4.5], [0.5, 4.5]])
    tris = np.array([[0, 1, 2], [0, 2, 3]])
    expect = np.zeros((6, 6), int)
    expect[1:5, 0:4] = 1
    np.testing.assert_array_equal(coverage_count(win, tris, 6, 6), expect)
    # the same with clockwise triangles, and for one draw of both
    np.testing.assert_array_equal(coverage_count(win, tris[:, ::-1], 6, 6), expect)
    frags = rasterize(win, tris, 6, 6)
    np.testing.assert_array_equal(frags.tri >= 0, expect.astype(bool))
    # the diagonal (0,0)-(4,4) centres belong to exactly one of the two triangles
    assert frags.tri[1, 0] == 1 and frags.tri[2, 1] == 1 and frags.tri[1, 1] == 0


@pytest.mark.parametrize("centre, radius, n, reverse", [
    ((16.5, 16.5), 12.0, 16, False),      # hub on a pixel centre, spokes through centres
    ((16.5, 16.5), 12.0, 16, True),
    ((16.5, 15.5), 9.5, 37, False),
    ((15.25, 16.75), 11.0, 24, True),
])
def test_fan_covers_each_pixel_once(centre, radius, n, reverse):
    ang = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = np.stack([centre[0] + radius * np.cos(ang), centre[1] + radius * np.sin(ang)], 1)
    if n == 16:                         # put the outer vertices on pixel centres too
        ring = np.floor(ring) + 0.5
    win = window(np.concatenate([[centre], ring]))
    tris = np.array([[0, 1 + i, 1 + (i + 1) % n] for i in range(n)])
    if reverse:
        tris = tris[:, ::-1]
    count = coverage_count(win, tris, 34, 34)
    assert count.max() == 1, "a pixel was drawn twice"
    # every centre strictly inside the (convex) polygon is drawn; none outside
    cx, cy = np.meshgrid(np.arange(34) + 0.5, np.arange(34) + 0.5)
    sx, sy = np.rint(ring * SUB).T / SUB
    e = [(np.roll(sx, -1)[i] - sx[i]) * (cy - sy[i]) - (np.roll(sy, -1)[i] - sy[i]) * (cx - sx[i])
         for i in range(n)]
    inside = np.all(np.array(e) > 0, axis=0)
    outside = np.any(np.array(e) < 0, axis=0)
    assert np.all(count[inside] == 1), "a pixel inside the fan was missed"
    assert np.all(count[outside] == 0)
    # on the spokes the fill rule decides: the union is still one draw per pixel
    frags = rasterize(win, tris, 34, 34, depth_test=False)
    np.testing.assert_array_equal(frags.tri >= 0, count == 1)


# ------------------------------------------------------------- interpolation and depth
def test_perspective_correct_barycentrics():
    # a quad in eye space, slanted away from the viewer: z_eye = -3.5 - 1.5 y
    eye = np.array([[-1.0, -1, -2, 1], [1, -1, -2, 1], [1, 1, -5, 1], [-1, 1, -5, 1]])
    proj = perspective(60.0, 1.0, 0.5, 20.0)
    clip = eye @ proj.T
    size = 64
    win = to_window(clip, size, size)
    tris = np.array([[0, 1, 2], [0, 2, 3]])
    frags = rasterize(win, tris, size, size)
    assert frags.mask.sum() > 500
    assert_frags_equal(frags, ref_rasterize(win, tris, size, size))
    # exact per-pixel computation: screen-space λ of the snapped triangle at the centre,
    # weighted by 1/w and normalised (GL 2.1 eq. 3.6)
    ys, xs = np.nonzero(frags.mask)
    idx = tris[frags.tri[ys, xs]]
    sx, sy = np.rint(win[:, 0] * SUB) / SUB, np.rint(win[:, 1] * SUB) / SUB
    px, py = xs + 0.5, ys + 0.5
    x, y = sx[idx], sy[idx]
    lam = np.empty((len(xs), 3))
    for k in range(3):
        a, b = (k + 1) % 3, (k + 2) % 3
        lam[:, k] = (x[:, b] - x[:, a]) * (py - y[:, a]) - (y[:, b] - y[:, a]) * (px - x[:, a])
    lam /= lam.sum(1, keepdims=True)
    wq = lam * win[idx, 3]
    exact = wq / wq.sum(1, keepdims=True)
    np.testing.assert_allclose(frags.bary[ys, xs], exact, atol=1e-6)
    # the interpolated eye z matches the ray-plane intersection at the pixel centre
    z_interp = np.sum(frags.bary[ys, xs] * eye[idx, 2], axis=1)
    dy = (2 * py / size - 1) / proj[1, 1]
    z_true = -3.5 / (1 - 1.5 * dy)
    err = np.abs(z_interp - z_true)
    assert err.max() < 2e-3
    z_linear = np.sum(lam * eye[idx, 2], axis=1)          # what screen-space would give
    assert np.abs(z_linear - z_true).max() > 50 * err.max()
    np.testing.assert_allclose(frags.bary.sum(-1)[frags.mask], 1.0, atol=1e-6)
    # depth: window z, linear in screen space
    zw = np.sum(lam * win[idx, 2], axis=1)
    np.testing.assert_allclose(frags.depth[ys, xs], zw, atol=1e-6)


def test_depth_test_less_and_order():
    near = window([[1, 1], [15, 1], [1, 15]], z=0.25)
    far = window([[2, 2], [15, 2], [2, 15]], z=0.75)
    win = np.concatenate([near, far])
    for tris, front in ([[[0, 1, 2], [3, 4, 5]], 0], [[[3, 4, 5], [0, 1, 2]], 1]):
        frags = rasterize(win, tris, 16, 16)
        both = (coverage_count(win, np.array(tris)[:1], 16, 16) > 0) & \
               (coverage_count(win, np.array(tris)[1:], 16, 16) > 0)
        assert both.sum() > 50
        assert np.all(frags.tri[both] == front)
        assert np.all(frags.depth[both] == np.float32(0.25))
        assert np.all(frags.depth[~frags.mask] == 1.0) and np.all(frags.tri[~frags.mask] == -1)
    # equal depth: GL_LESS keeps the first triangle drawn
    same = np.concatenate([near, window([[2, 2], [15, 2], [2, 15]], z=0.25)])
    frags = rasterize(same, [[3, 4, 5], [0, 1, 2]], 16, 16)
    assert frags.tri[5, 5] == 0 and frags.tri[1, 1] == 1
    # no depth test: the last triangle drawn wins, and depth is that fragment's
    frags = rasterize(win, [[0, 1, 2], [3, 4, 5]], 16, 16, depth_test=False)
    assert frags.tri[5, 5] == 1 and frags.depth[5, 5] == np.float32(0.75)
    frags = rasterize(win, [[3, 4, 5], [0, 1, 2]], 16, 16, depth_test=False)
    assert frags.tri[5, 5] == 1 and frags.depth[5, 5] == np.float32(0.25)
    # a fragment at z = 1.0 fails GL_LESS against the cleared buffer
    assert not rasterize(window([[1, 1], [15, 1], [1, 15]], z=1.0), [[0, 1, 2]], 16, 16).mask.any()


def test_degenerate_and_non_finite_triangles_produce_nothing():
    win = window([[1, 1], [9, 9], [5, 5], [1, 9], [3, 3]])
    bad = win.copy()
    bad[4] = [np.nan, 3, 0.5, 1]
    tris = [[0, 1, 2], [0, 0, 3], [0, 3, 3], [0, 3, 4]]   # collinear, repeated, repeated, NaN
    frags = rasterize(bad, tris, 12, 12)
    assert not frags.mask.any()
    for col, value in ((2, np.inf), (3, np.inf), (3, np.nan)):
        w = window([[1, 1], [9, 1], [1, 9]])
        w[2, col] = value
        assert not rasterize(w, [[0, 1, 2]], 12, 12).mask.any()
    with pytest.raises(ValueError, match="tris"):
        rasterize(win, [[0, 1, 7]], 12, 12)


def test_no_nan_anywhere_and_scissor():
    rng = np.random.default_rng(7)
    n = 300
    win = np.column_stack([rng.uniform(-200, 260, n), rng.uniform(-150, 200, n),
                           rng.uniform(-0.2, 1.2, n), rng.uniform(-2, 3, n)])
    win[::17, 3] = 0.0                                     # 1/w = 0 and mixed signs
    win[::23, :2] = [1e7, -1e7]                            # far outside the guard band
    tris = rng.integers(0, n, (400, 3))
    frags = rasterize(win, tris, 50, 40)
    assert isinstance(frags, Fragments)
    assert frags.tri.shape == (40, 50) and frags.bary.shape == (40, 50, 3)
    assert frags.tri.dtype == np.int32 and frags.bary.dtype == np.float32
    assert frags.depth.dtype == np.float32
    assert np.isfinite(frags.bary).all() and np.isfinite(frags.depth).all()
    assert frags.mask.any()
    np.testing.assert_allclose(frags.bary.sum(-1)[frags.mask], 1.0, atol=1e-5)
    assert np.all(frags.bary[~frags.mask] == 0)


@pytest.mark.parametrize("seed", range(6))
def test_kernel_equals_reference(seed):
    rng = np.random.default_rng(seed)
    width, height = 150, 90                    # 3 x 2 tiles of 64 px, partial at the edges
    n = 60
    xy = rng.uniform([-10, -10], [width + 10, height + 10], (n, 2))
    if seed % 2:
        xy = np.round(xy * 2) / 2              # many vertices on pixel centres / corners
    if seed >= 4:
        xy = xy[:, :1] + rng.uniform(-3, 3, (n, 2))   # thin and sub-pixel triangles
        xy[:, 1] += rng.uniform(0, height, n)
    win = np.column_stack([xy, rng.uniform(0, 1, n), rng.uniform(0.2, 3, n)])
    win[: n // 4, 2] = 0.5                     # coplanar, equal-depth triangles
    tris = rng.integers(0, n, (40, 3))
    tris[::9, 2] = tris[::9, 1]                # a few degenerate ones
    for depth_test in (True, False):
        frags = rasterize(win, tris, width, height, depth_test=depth_test)
        assert_frags_equal(frags, ref_rasterize(win, tris, width, height, depth_test))
    # a shared-edge mesh: a grid with random offsets, every pixel drawn exactly once
    g = np.stack(np.meshgrid(np.linspace(-5, width + 5, 7), np.linspace(-5, height + 5, 6)),
                 -1).reshape(-1, 2)
    g += rng.uniform(-4, 4, g.shape)
    win = window(g)
    idx = np.arange(42).reshape(6, 7)
    quads = np.stack([idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]], -1).reshape(-1, 4)
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    count = coverage_count(win, tris, width, height)
    assert count.max() == 1 and count[5:-5, 5:-5].min() == 1
    assert_frags_equal(rasterize(win, tris, width, height),
                       ref_rasterize(win, tris, width, height))


def test_pipeline_clip_then_rasterize():
    # a ground plane from the eye to far away: clipped at near, drawn to the horizon
    eye = np.array([[-50.0, -1, 5, 1], [50, -1, 5, 1], [50, -1, -100, 1], [-50, -1, -100, 1]])
    clip = eye @ perspective(45.0, 4 / 3, 1.0, 50.0).T
    tris = np.array([[0, 1, 2], [0, 2, 3]])
    cm = clip_triangles(clip, tris)
    assert cm.clip.shape[0] > 4 and np.all(cm.clip[np.unique(cm.tris), 3] > 0)
    win = to_window(cm.clip, 64, 48)
    frags = rasterize(win, cm.tris, 64, 48)
    assert_frags_equal(frags, ref_rasterize(win, cm.tris, 64, 48))
    rows = frags.mask.any(axis=1)
    assert rows[0] and not rows[-1]                        # ground below the horizon only
    # eye-space z interpolated through clipping and the perspective-correct weights
    zc = interpolate_clipped(cm, eye[:, 2])
    ys, xs = np.nonzero(frags.mask)
    z = np.sum(frags.bary[ys, xs] * zc[cm.tris[frags.tri[ys, xs]]], axis=1)
    assert np.all((z <= -1.0 + 1e-3) & (z >= -50.0 - 1e-2))
    np.testing.assert_array_equal(cm.tri_src[frags.tri[ys, xs]] >= 0, True)


def test_pure_python_kernels_match():
    """NUMBA_DISABLE_JIT=1 runs the same kernel bodies as plain Python: same numbers, and
    the plain-Python kernels pass the reference tests too (they raise on an index out of
    bounds where compiled code would not)."""
    code = (
        "import sys\n"
        "import numpy as np\n"
        "from fflight.raster import rasterize, clip_triangles\n"
        "rng = np.random.default_rng(3)\n"
        "win = np.column_stack([rng.uniform(-10, 58, (12, 2)), rng.uniform(0, 1, 12),"
        " rng.uniform(0.5, 2, 12)])\n"
        "f = rasterize(win, rng.integers(0, 12, (8, 3)), 48, 40)\n"
        "cm = clip_triangles(np.array([[0, 0, -2, 1], [1, 0, .5, 1], [0, 1, .5, 1.]]),"
        " [[0, 1, 2]])\n"
        "print(f.tri.tobytes().hex(), f.bary.tobytes().hex(), f.depth.tobytes().hex(),"
        " cm.tris.tolist(), cm.t.tolist())\n"
        "sys.path.insert(0, sys.argv[1])\n"
        "import test_raster as t\n"
        "t.test_kernel_equals_reference(0)\n"
        "t.test_clip_matches_sutherland_hodgman()\n")
    env = dict(os.environ)
    here = os.path.dirname(os.path.abspath(__file__))
    src = os.path.join(here, os.pardir, "src")
    env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")])
    outs = []
    for disable in ("0", "1"):
        env["NUMBA_DISABLE_JIT"] = disable
        res = subprocess.run([sys.executable, "-W", "ignore", "-c", code, here], env=env,
                             capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, res.stderr
        outs.append(res.stdout)
    assert outs[0] == outs[1]
