"""numba kernel of the vertex stage: eye space, normals and gl_Position in one pass."""

from __future__ import annotations

import math

from numba import njit, prange


@njit(cache=True, parallel=True)
def vertex_stage(positions, normals, modelview, normal_matrix, projection, rescale, normalize,
                 eye, eye32, normal32, clip):
    """For N object-space vertices, write

    eye (N, 4) float64 = M·(p, 1); eye32 (N, 3) float32 = eye.xyz (w = 1);
    normal32 (N, 3) float32 = N·n, times ``rescale`` (1.0 for none), normalised when
    ``normalize`` (a zero normal stays zero); clip (N, 4) float64 = P·eye.
    """
    n = positions.shape[0]
    for i in prange(n):
        px, py, pz = positions[i, 0], positions[i, 1], positions[i, 2]
        for r in range(4):
            v = modelview[r, 0] * px + modelview[r, 1] * py + modelview[r, 2] * pz + modelview[r, 3]
            eye[i, r] = v
        ex, ey, ez, ew = eye[i, 0], eye[i, 1], eye[i, 2], eye[i, 3]
        for r in range(4):
            clip[i, r] = projection[r, 0] * ex + projection[r, 1] * ey + projection[r, 2] * ez + projection[r, 3] * ew
        eye32[i, 0], eye32[i, 1], eye32[i, 2] = ex / ew, ey / ew, ez / ew
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        mx = (normal_matrix[0, 0] * nx + normal_matrix[0, 1] * ny + normal_matrix[0, 2] * nz) * rescale
        my = (normal_matrix[1, 0] * nx + normal_matrix[1, 1] * ny + normal_matrix[1, 2] * nz) * rescale
        mz = (normal_matrix[2, 0] * nx + normal_matrix[2, 1] * ny + normal_matrix[2, 2] * nz) * rescale
        if normalize:
            length = math.sqrt(mx * mx + my * my + mz * mz)
            if length > 0.0:
                mx, my, mz = mx / length, my / length, mz / length
        normal32[i, 0], normal32[i, 1], normal32[i, 2] = mx, my, mz
