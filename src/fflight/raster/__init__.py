"""The raster stage: clip → viewport → rasterize.

Clip-space triangles (gl_Position per vertex) become a per-pixel fragment record
(PyTorch3D style): which triangle covers each pixel centre, its perspective-correct
barycentrics and its depth.  Shading interpolates the varyings from that record.

    cm = clip_triangles(clip, tris)             # near/far clipping, (M,4), (T',3)
    win = to_window(cm.clip, W, H)              # (M,4): x_w, y_w, z_w, 1/w
    frags = rasterize(win, cm.tris, W, H)       # Fragments: tri, bary, depth (row 0 = bottom)
    colour = interpolate_clipped(cm, rgba)      # per output vertex, then Σ bary·colour
"""

from .clip import ClippedMesh, clip_triangles, interpolate_clipped
from .rasterize import Fragments, rasterize
from .viewport import front_facing, signed_area, to_window

__all__ = [
    "ClippedMesh", "clip_triangles", "interpolate_clipped",
    "to_window", "signed_area", "front_facing",
    "Fragments", "rasterize",
]
