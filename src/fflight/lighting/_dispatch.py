"""``shade_kernel``: the numba path of :func:`fflight.shade` (private).

It picks the working dtype (float32 when positions and normals are both float32,
float64 otherwise), makes the arrays contiguous in it (no copy when they already are),
prepares the state (:mod:`fflight.lighting.prepare`, cached) and runs
:func:`fflight.lighting._kernels.shade_blocks`.  Two compiled signatures in all, one per
dtype, cached on disk by numba.
"""

from __future__ import annotations

import numpy as np

from ..state import Lighting
from .prepare import prepare
from .result import ShadeResult

__all__ = ["shade_kernel", "working_dtype"]


def working_dtype(positions: np.ndarray, normals: np.ndarray) -> np.dtype:
    """float32 when both arrays are float32, float64 otherwise."""
    if positions.dtype == np.float32 and normals.dtype == np.float32:
        return np.dtype(np.float32)
    return np.dtype(np.float64)


def shade_kernel(lighting: Lighting, positions: np.ndarray, normals: np.ndarray, *,
                 face: str = "front", colors: np.ndarray | None = None) -> ShadeResult:
    """Light N eye-space vertices with the numba kernel.

    ``positions`` (N, 3) or (N, 4), ``normals`` (N, 3), ``colors`` (N, 4) or None, already
    checked by :func:`fflight.shade` (shapes, finite, w ≠ 0).  Returns primary and
    secondary (N, 4) in the working dtype, as :func:`~fflight.lighting.reference.shade_reference`
    defines them.
    """
    import numba

    from ._kernels import TASKS_PER_THREAD, shade_blocks

    dtype = working_dtype(positions, normals)
    V = np.ascontiguousarray(positions, dtype=dtype)
    n = np.ascontiguousarray(normals, dtype=dtype)
    prep = prepare(lighting, face, dtype, colors is not None)
    if prep.key.color_material is not None:
        C = np.ascontiguousarray(colors, dtype=dtype)
    else:
        C = np.zeros((1, 4), dtype=dtype)             # not read
    N = V.shape[0]
    primary = np.empty((N, 4), dtype=dtype)
    secondary = np.empty((N, 4), dtype=dtype)
    if N:
        # chunk size 1: the tasks are handed out one by one, so a thread slowed down by
        # other work on the machine takes fewer of them (numba's default splits statically)
        old = numba.set_parallel_chunksize(1)
        try:
            shade_blocks(V, n, C, prep.lights, prep.material, prep.flags, primary, secondary,
                         TASKS_PER_THREAD * numba.get_num_threads())
        finally:
            numba.set_parallel_chunksize(old)
    return ShadeResult(primary=primary, secondary=secondary)
