"""Small vector helpers shared by the stages."""

from __future__ import annotations

import numpy as np


def normalize(v: np.ndarray) -> np.ndarray:
    """Unit vectors along the last axis of ``v`` (…, 3); a zero vector stays zero (never NaN)."""
    v = np.asarray(v, dtype=np.float64)
    length = np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    return np.divide(v, length, out=np.zeros_like(v), where=length > 0)
