"""Pictures out: quantisation as GL's framebuffer does it, and PNG files."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from .files import atomic_write_bytes

__all__ = ["quantize", "png_bytes", "write_png"]


def quantize(rgba: np.ndarray) -> np.ndarray:
    """(H, W, C) float colours in [0, 1] → uint8 as round(255·c) (NaN → 0)."""
    c = np.nan_to_num(np.asarray(rgba, dtype=np.float64), nan=0.0)
    return np.rint(np.clip(c, 0.0, 1.0) * 255.0).astype(np.uint8)


def png_bytes(rgba: np.ndarray, *, alpha: bool | None = None) -> bytes:
    """An 8-bit PNG of the (H, W, 4) image, top row first.

    RGB unless ``alpha`` (by default: RGBA when any alpha is below 1).
    """
    from PIL import Image
    q = quantize(rgba)
    if alpha is None:
        alpha = bool(np.any(q[..., 3] < 255)) if q.shape[-1] == 4 else False
    img = Image.fromarray(q if alpha else np.ascontiguousarray(q[..., :3]), "RGBA" if alpha else "RGB")
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def write_png(path: str | Path, rgba: np.ndarray, *, alpha: bool | None = None) -> Path:
    """Write the image atomically (a temporary file, then a rename); returns the path."""
    path = Path(path)
    atomic_write_bytes(path, png_bytes(rgba, alpha=alpha))
    return path
