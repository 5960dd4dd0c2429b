"""The material colours each vertex sees: the face's material, with GL_COLOR_MATERIAL's
vertex colour standing in for the colours its mode names."""

from __future__ import annotations

import numpy as np

from ..state import Lighting

__all__ = ["vertex_materials"]


def vertex_materials(lighting: Lighting, face: str, colors: np.ndarray | None, N: int):
    """Per-vertex material of ``face`` for N vertices.

    Returns ``(e_cm, a_cm, d_cm, s_cm, alpha, s_rm)``: four (N, 3) float64 RGB arrays, the
    (N,) alpha of d_cm (the lit colour's alpha) and the shininess s_rm.  Without colour
    material (or when it does not apply to ``face``) the arrays are the material's
    colours broadcast.
    """
    m = lighting.material_for(face)
    rgba = {name: np.broadcast_to(np.asarray(getattr(m, name), dtype=np.float64), (N, 4))
            for name in ("emission", "ambient", "diffuse", "specular")}
    cm = lighting.color_material
    if cm is not None and colors is not None and cm.applies_to(face):
        vc = np.asarray(colors, dtype=np.float64)
        for name in cm.colors:
            rgba[name] = vc
    return (rgba["emission"][:, :3], rgba["ambient"][:, :3], rgba["diffuse"][:, :3],
            rgba["specular"][:, :3], rgba["diffuse"][:, 3], m.shininess)
