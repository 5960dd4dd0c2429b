"""``Image``: what :func:`fflight.render` returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .png import png_bytes, write_png

__all__ = ["Image"]


@dataclass(frozen=True, eq=False)
class Image:
    """A rendered picture: ``rgba`` (H, W, 4) float32 in [0, 1], top row first.

    ``np.asarray(image)`` gives that array; Jupyter shows it as a picture.  ``alpha``
    says whether the PNG keeps the alpha channel (the background's alpha is below 1).
    ``terms`` holds the per-term images when ``render(…, terms=True)`` asked for them, and
    ``info`` what the renderer knows per pixel (object and triangle ids, for ``explain``).
    """

    rgba: np.ndarray
    alpha: bool = False
    terms: Any = None
    info: dict = field(default_factory=dict)

    def __array__(self, dtype=None, copy=None):
        a = self.rgba
        return a if dtype is None else a.astype(dtype)

    @property
    def shape(self) -> tuple[int, ...]:
        return self.rgba.shape

    def to_png(self) -> bytes:
        return png_bytes(self.rgba, alpha=self.alpha)

    def _repr_png_(self) -> bytes:
        return self.to_png()

    def save(self, path: str | Path) -> Path:
        """Write the PNG atomically."""
        return write_png(path, self.rgba, alpha=self.alpha)

    def __repr__(self) -> str:
        h, w = self.rgba.shape[:2]
        return f"Image({w}×{h}, {'RGBA' if self.alpha else 'RGB'})"
