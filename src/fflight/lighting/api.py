"""``fflight.shade``: the public entry to the lighting equation."""

from __future__ import annotations

import numpy as np

from ..state import Lighting
from .reference import shade_reference
from .result import ShadeResult

__all__ = ["shade", "KERNEL_MIN_VERTICES"]

KERNEL_MIN_VERTICES = 4096
"""Below this many vertices ``backend="auto"`` uses the NumPy reference (no JIT warm-up)."""

BACKENDS = ("auto", "kernel", "reference")


def _as_array(name: str, a, widths: tuple[int, ...], N: int | None) -> np.ndarray:
    try:
        arr = np.asarray(a)
    except Exception as e:  # ragged lists and the like
        raise ValueError(f"shade: {name} must be an array of shape (N, {'|'.join(map(str, widths))}): {e}") from None
    if arr.dtype.kind not in "fiu" or arr.ndim != 2 or arr.shape[1] not in widths:
        raise ValueError(f"shade: {name} must be a numeric array of shape (N, {' or '.join(map(str, widths))}), "
                         f"got shape {arr.shape} and dtype {arr.dtype}")
    if N is not None and arr.shape[0] != N:
        raise ValueError(f"shade: {name} has {arr.shape[0]} rows but positions has {N}")
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise ValueError(f"shade: {name}[{bad}] = {arr[bad].tolist()} is not finite; every value must be finite")
    return arr


def shade(lighting: Lighting, positions, normals, *, face: str = "front", colors=None,
          terms: bool = False, backend: str = "auto", specular: str = "blinn") -> ShadeResult:
    """Light N eye-space vertices with the fixed-function lighting equation.

    Parameters
    ----------
    lighting : Lighting
        The lighting state; light positions and spot directions are eye coordinates.
    positions : (N, 3) or (N, 4) array
        Eye-space vertex positions V (w = 1 when absent; w must not be 0).
    normals : (N, 3) array
        Eye-space normals n, used as given: a non-unit normal changes the result.
    face : 'front' or 'back'
        'back' lights with the back material and −n, as two-sided lighting does for
        back-facing polygons.
    colors : (N, 4) or (N, 3) array, optional
        Vertex colours, which stand in for material colours under ``color_material``.
    terms : bool
        Also return every term of the equation (``result.terms``; always float64,
        computed by the reference).
    backend : 'auto', 'kernel' or 'reference'
        'reference' is the float64 NumPy specification; 'kernel' the numba kernel, in
        float32 when positions and normals are both float32 and float64 otherwise;
        'auto' takes the kernel from :data:`KERNEL_MIN_VERTICES` vertices up.
    specular : 'blinn' or 'phong'
        'blinn' is GL's half-vector term; 'phong' Phong's reflection vector, which is
        **not GL** and is evaluated by the reference only.

    Returns
    -------
    ShadeResult
        ``primary`` and ``secondary``, (N, 4), clamped to [0, 1].
    """
    if not isinstance(lighting, Lighting):
        raise TypeError(f"shade: lighting must be a fflight.Lighting, not {type(lighting).__name__}")
    if face not in ("front", "back"):
        raise ValueError(f"shade: face must be 'front' or 'back', not {face!r}")
    if specular not in ("blinn", "phong"):
        raise ValueError(f"shade: specular must be 'blinn' or 'phong', not {specular!r}")
    if backend not in BACKENDS:
        raise ValueError(f"shade: backend must be one of {', '.join(BACKENDS)}, not {backend!r}")
    V = _as_array("positions", positions, (3, 4), None)
    N = V.shape[0]
    n = _as_array("normals", normals, (3,), N)
    if V.shape[1] == 4 and np.any(V[:, 3] == 0):
        bad = int(np.argmax(V[:, 3] == 0))
        raise ValueError(f"shade: positions[{bad}] = {V[bad].tolist()} has w = 0; a vertex needs w != 0")
    C = None
    if colors is not None:
        C = _as_array("colors", colors, (3, 4), N)
        if C.shape[1] == 3:
            C = np.concatenate([C, np.ones((N, 1), C.dtype)], axis=1)

    use_kernel = backend == "kernel" or (backend == "auto" and N >= KERNEL_MIN_VERTICES)
    if use_kernel and not terms and specular == "blinn":
        from ._dispatch import shade_kernel
        return shade_kernel(lighting, V, n, face=face, colors=C)
    if V.shape[1] == 3:
        V = np.concatenate([V, np.ones((N, 1))], axis=1)
    return shade_reference(lighting, V, n, face=face, colors=C, terms=terms, specular=specular)
