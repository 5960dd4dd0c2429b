"""GL/GLU matrices and the eye-space transforms, checked against their definitions."""

import math

import numpy as np
import pytest

from fflight import Light, Lighting
from fflight.transform import (frustum, look_at, normal_matrix, ortho, perspective, place_light,
                               place_lights, rescale_factor, rotate, scale, transform_normals,
                               transform_positions, translate)


def test_look_at_puts_eye_at_origin_looking_down_minus_z():
    v = look_at([1, 2, 3], [1, 2, -7], [0, 1, 0])
    np.testing.assert_allclose(v @ [1, 2, 3, 1], [0, 0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(v @ [1, 2, -7, 1], [0, 0, -10, 1], atol=1e-12)
    v = look_at([5, 0, 0], [0, 0, 0], [0, 1, 0])   # looking along -x: world +z is eye +x... right
    np.testing.assert_allclose(v @ [0, 0, 0, 1], [0, 0, -5, 1], atol=1e-12)
    np.testing.assert_allclose(v @ [0, 0, -1, 0], [1, 0, 0, 0], atol=1e-12)
    with pytest.raises(ValueError):
        look_at([0, 0, 0], [0, 0, 0], [0, 1, 0])
    with pytest.raises(ValueError):
        look_at([0, 0, 0], [0, 1, 0], [0, 1, 0])


def test_perspective_equals_frustum():
    fovy, aspect, n, f = 50.0, 1.5, 0.5, 30.0
    top = n * math.tan(math.radians(fovy) / 2)
    np.testing.assert_allclose(perspective(fovy, aspect, n, f), frustum(-top * aspect, top * aspect, -top, top, n, f),
                               atol=1e-12)
    p = perspective(fovy, aspect, n, f)
    for z, ndc in ((-n, -1.0), (-f, 1.0)):
        c = p @ [0, 0, z, 1]
        assert c[2] / c[3] == pytest.approx(ndc)


def test_ortho_maps_box_to_cube():
    o = ortho(-2, 4, -1, 3, 1, 11)
    np.testing.assert_allclose(o @ [-2, -1, -1, 1], [-1, -1, -1, 1])
    np.testing.assert_allclose(o @ [4, 3, -11, 1], [1, 1, 1, 1])


def test_rotate_translate_scale():
    np.testing.assert_allclose(rotate(90, 0, 0, 2) @ [1, 0, 0, 1], [0, 1, 0, 1], atol=1e-12)
    np.testing.assert_allclose(rotate(90, 1, 0, 0) @ [0, 1, 0, 1], [0, 0, 1, 1], atol=1e-12)
    np.testing.assert_allclose((translate(1, 2, 3) @ scale(2, 3, 4)) @ [1, 1, 1, 1], [3, 5, 7, 1])


def test_normal_matrix_keeps_normals_perpendicular():
    rng = np.random.default_rng(1)
    m = np.eye(4)
    m[:3, :3] = rng.normal(size=(3, 3))
    tangent, normal = np.array([1.0, 0, 0]), np.array([0, 0, 1.0])
    assert np.dot(m[:3, :3] @ tangent, normal_matrix(m) @ normal) == pytest.approx(0, abs=1e-12)


def test_normals_used_as_given_then_rescale_then_normalize():
    m = scale(2, 2, 2)
    n = np.array([[0.0, 0, 1], [0, 3, 0]])
    np.testing.assert_allclose(transform_normals(m, n), [[0, 0, 0.5], [0, 1.5, 0]])
    # GL_RESCALE_NORMAL: f = 1/sqrt(m31²+m32²+m33²) of M⁻¹ = 1/0.5
    assert rescale_factor(m) == pytest.approx(2.0)
    np.testing.assert_allclose(transform_normals(m, n, rescale=True), [[0, 0, 1], [0, 3, 0]])
    np.testing.assert_allclose(transform_normals(m, n, normalize_=True), [[0, 0, 1], [0, 1, 0]])
    # non-uniform scaling: rescale is right only along z's row, as the spec says
    m2 = scale(1, 1, 4)
    assert rescale_factor(m2) == pytest.approx(4.0)
    np.testing.assert_allclose(transform_normals(m2, [[0, 0, 0]], normalize_=True), [[0, 0, 0]])


def test_place_light_position_by_m_direction_by_upper_3x3():
    m = translate(1, 2, 3) @ rotate(90, 0, 1, 0)
    light = Light(position=(0, 0, 1, 1), spot_direction=(0, 0, -1), spot_cutoff=30)
    placed = place_light(light, m)
    np.testing.assert_allclose(placed.position, [2, 2, 3, 1], atol=1e-12)
    np.testing.assert_allclose(placed.spot_direction, [-1, 0, 0], atol=1e-12)   # no translation
    d = place_light(Light(position=(0, 0, 1, 0)), m)
    np.testing.assert_allclose(d.position, [1, 0, 0, 0], atol=1e-12)           # w = 0: no translation
    lit = place_lights(Lighting(lights=[light, Light(space="eye", position=(0, 0, 1, 1))]), m)
    np.testing.assert_allclose(lit.lights[0].position, [2, 2, 3, 1], atol=1e-12)
    assert lit.lights[1].position == (0, 0, 1, 1)


def test_transform_positions():
    p = transform_positions(translate(0, 0, -5), [[1, 2, 3]])
    np.testing.assert_allclose(p, [[1, 2, -2, 1]])


def test_vertex_stage_kernel_equals_numpy():
    from fflight.transform import perspective, vertex_stage
    rng = np.random.default_rng(7)
    m = translate(0.5, -1, -4) @ rotate(33, 1, 2, 3) @ scale(1.5, 0.5, 2.0)
    p = perspective(50, 1.3, 0.5, 20)
    pos, nrm = rng.normal(size=(500, 3)), rng.normal(size=(500, 3))
    nrm[0] = 0.0
    for norm, resc in ((False, False), (True, False), (False, True), (True, True)):
        eye, eye32, n32, clip = vertex_stage(m, p, pos, nrm, normalize_=norm, rescale=resc)
        np.testing.assert_allclose(eye, transform_positions(m, pos), atol=1e-12)
        np.testing.assert_allclose(clip, transform_positions(m, pos) @ p.T, atol=1e-12)
        np.testing.assert_allclose(eye32, eye[:, :3], rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(n32, transform_normals(m, nrm, normalize_=norm, rescale=resc), rtol=1e-6, atol=1e-6)
        assert not np.isnan(n32).any()
