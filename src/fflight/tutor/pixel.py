"""One pixel's colour, term by term, for the explain panel: :func:`fflight.explain.explain_pixel`.

The explanation is ``explain_pixel(…).to_dict()``, the content of ``fflight explain --json``,
computed from the workspace's cached render of the scene (the ``image=`` it accepts), so
the pixel explained is the very pixel of the picture ``/api/render`` returns.  The
answer adds that picture's colour at the pixel (floats and 8-bit) for the page to show
beside the canvas's own.

Pixels are counted from the top-left corner, x right, y down (the picture's rows).
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from ..errors import SceneError
from ..explain import explain_pixel

__all__ = ["explain"]


def explain(workspace, scene, x: int, y: int, shading: Optional[str] = None) -> dict[str, Any]:
    """``{"source", "explain", "color"}``: the explanation of pixel (x, y) and its colour in
    fflight's render."""
    _frame, image = workspace.frame(scene, shading)
    H, W = image.rgba.shape[:2]
    if not (0 <= x < W and 0 <= y < H):
        raise SceneError("pixel", [x, y], f"a pixel of the {W}×{H} picture: 0 <= x < {W}, 0 <= y < {H}")
    rgba = image.rgba[y, x]
    color = {"rgba": [float(v) for v in rgba], "rgba8": [int(v) for v in np.rint(np.clip(rgba, 0, 1) * 255)]}
    doc = explain_pixel(scene, x, y, shading=shading, meshes=workspace.meshes_of(scene), image=image).to_dict()
    return {"source": "fflight.explain", "explain": doc, "color": color}
