"""Checks of single lighting values, mirroring the errors GL raises.

Each check takes the value and the field's path (``spot_cutoff``); a violation raises
:class:`fflight.LightingError` naming the path, the value, what is allowed and the GL
error GL would raise.  The callers put the object's own prefix (``lights[2]``) in front.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from ..errors import LightingError, did_you_mean

INVALID_VALUE = "GL would raise GL_INVALID_VALUE"


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) or _is_numpy_number(x)


def _is_numpy_number(x: Any) -> bool:
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a hard dependency
        return False
    return isinstance(x, (np.integer, np.floating))


def number(value: Any, path: str) -> float:
    """A finite real number."""
    if not _is_number(value):
        raise LightingError(path, value, "expected a finite number")
    v = float(value)
    if not math.isfinite(v):
        raise LightingError(path, value, "expected a finite number; non-finite values are meaningless to GL")
    return v


def in_range(value: Any, path: str, lo: float, hi: float) -> float:
    """A finite number in [lo, hi] (GL_INVALID_VALUE outside)."""
    v = number(value, path)
    if not lo <= v <= hi:
        raise LightingError(path, value, f"allowed range is [{lo:g}, {hi:g}] ({INVALID_VALUE})")
    return v


def non_negative(value: Any, path: str) -> float:
    """A finite number >= 0 (attenuation factors; GL_INVALID_VALUE when negative)."""
    v = number(value, path)
    if v < 0:
        raise LightingError(path, value, f"must be >= 0 ({INVALID_VALUE})")
    return v


def spot_cutoff(value: Any, path: str) -> float:
    """c_rli: in [0, 90], or exactly 180 (no spotlight)."""
    v = number(value, path)
    if not (0.0 <= v <= 90.0 or v == 180.0):
        raise LightingError(path, value, f"allowed values are [0, 90] or exactly 180 ({INVALID_VALUE})")
    return v


def _sequence(value: Any, path: str, allowed: str) -> list:
    try:
        import numpy as np
        if isinstance(value, np.ndarray):
            value = value.tolist()
    except ImportError:  # pragma: no cover
        pass
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or not hasattr(value, "__iter__"):
        raise LightingError(path, value, allowed)
    return list(value)


def color(value: Any, path: str) -> tuple[float, float, float, float]:
    """An RGBA colour: 3 or 4 finite numbers (3 means alpha 1). Not clamped."""
    allowed = "expected a colour: a list of 3 or 4 finite numbers (RGB or RGBA; RGB means alpha 1)"
    seq = _sequence(value, path, allowed)
    if len(seq) not in (3, 4) or not all(_is_number(c) for c in seq):
        raise LightingError(path, value, allowed)
    rgba = [float(c) for c in seq] + ([1.0] if len(seq) == 3 else [])
    if not all(math.isfinite(c) for c in rgba):
        raise LightingError(path, value, allowed)
    return tuple(rgba)  # type: ignore[return-value]


def position(value: Any, path: str) -> tuple[float, float, float, float]:
    """A homogeneous position: 4 finite numbers; w = 0 is directional, w = 1 positional."""
    allowed = ("expected a homogeneous position: 4 finite numbers [x, y, z, w]; "
               "w = 0 is a directional light, w = 1 a positional one")
    seq = _sequence(value, path, allowed)
    if len(seq) != 4 or not all(_is_number(c) for c in seq):
        raise LightingError(path, value, allowed)
    p = tuple(float(c) for c in seq)
    if not all(math.isfinite(c) for c in p):
        raise LightingError(path, value, allowed)
    return p  # type: ignore[return-value]


def vector3(value: Any, path: str) -> tuple[float, float, float]:
    """A direction: 3 finite numbers."""
    allowed = "expected a direction: 3 finite numbers [x, y, z]"
    seq = _sequence(value, path, allowed)
    if len(seq) != 3 or not all(_is_number(c) for c in seq):
        raise LightingError(path, value, allowed)
    v = tuple(float(c) for c in seq)
    if not all(math.isfinite(c) for c in v):
        raise LightingError(path, value, allowed)
    return v  # type: ignore[return-value]


def boolean(value: Any, path: str) -> bool:
    """true or false."""
    if isinstance(value, bool):
        return value
    try:
        import numpy as np
        if isinstance(value, np.bool_):
            return bool(value)
    except ImportError:  # pragma: no cover
        pass
    raise LightingError(path, value, "expected true or false")


def choice(value: Any, path: str, choices: tuple[str, ...]) -> str:
    """One of the strings ``choices``."""
    allowed = "allowed values are " + ", ".join(repr(c) for c in choices)
    if not isinstance(value, str):
        raise LightingError(path, value, allowed)
    if value not in choices:
        raise LightingError(path, value, allowed + did_you_mean(value, choices))
    return value


def mapping(value: Any, path: str, keys: tuple[str, ...]) -> Mapping[str, Any]:
    """A table whose keys are all among ``keys`` (unknown keys get a "did you mean")."""
    if not isinstance(value, Mapping):
        raise LightingError(path, value, "expected a table (a mapping of keys to values)")
    for k in value:
        if k not in keys:
            key_path = f"{path}.{k}" if path else str(k)
            raise LightingError(key_path, None, "", detail=(
                f"unknown key {k!r}{did_you_mean(str(k), keys)}; allowed keys are "
                + ", ".join(keys)))
    return value
