"""``fflight.render``: a scene to a picture, through GL 2.1's stages in order.

    per object: modelview (V · T · R · S) → eye space → lighting per vertex (front, and back
    when two-sided) → projection → clip space
    all objects, in order: clip (near/far) → perspective division and viewport → facing
    (signed area, glFrontFace) → culling → rasterisation (top-left rule, depth LESS)
    per pixel: front or back colour by facing; smooth (perspective-correct Gouraud), flat
    (the last vertex of the triangle) or phong (the equation per fragment); primary +
    secondary; the background where nothing was drawn.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from ..output import Image
from ..raster import clip_triangles, front_facing, rasterize, signed_area, to_window
from ..scene.document import MAX_VIEWPORT, SHADINGS, Scene
from ..transform import place_lights
from .geometry import ObjectGeometry, prepare_object, scene_meshes
from .resolve import resolve_image

__all__ = ["render", "Frame", "rasterize_scene"]


@dataclass(frozen=True)
class Frame:
    """Everything the rasteriser produced, kept for per-pixel work (resolve, explain, terms).

    ``objects`` are the per-object geometries; ``vertex_offset`` (K+1,) where each object's
    vertices start in the concatenated arrays; ``tri_object`` and ``tri_index`` (T,) the
    object and the object's own triangle of each *clipped* triangle; ``tris`` (T, 3) the
    clipped triangles into the clipped vertices, ``src``/``t`` how clipped vertices are
    made from the concatenated ones; ``front`` (T,) facing; ``fragments`` in GL window
    orientation (row 0 at the bottom).
    """

    width: int
    height: int
    shading: str
    objects: tuple[ObjectGeometry, ...]
    vertex_offset: np.ndarray
    input_tris: np.ndarray
    tri_src: np.ndarray
    tris: np.ndarray
    src: np.ndarray
    t: np.ndarray
    win: np.ndarray
    tri_start: np.ndarray
    front: np.ndarray
    fragments: object

    @functools.cached_property
    def tri_object(self) -> np.ndarray:
        """(T,) int64 the object each clipped triangle belongs to."""
        if len(self.objects) == 1:
            return np.zeros(self.tri_src.shape[0], np.int64)
        return np.searchsorted(self.tri_start[1:], self.tri_src, side="right")

    @functools.cached_property
    def tri_index(self) -> np.ndarray:
        """(T,) int64 each clipped triangle's index among its object's own triangles."""
        return self.tri_src - self.tri_start[self.tri_object]


def _check_size(name: str, value: int) -> int:
    from ..errors import SceneError
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 1 <= value <= MAX_VIEWPORT:
        raise SceneError(f"render.{name}", value, f"allowed range is [1, {MAX_VIEWPORT}] (like GL_MAX_VIEWPORT_DIMS)")
    return int(value)


def rasterize_scene(scene: Scene, *, width: Optional[int] = None, height: Optional[int] = None,
                    shading: Optional[str] = None, meshes=None, specular: str = "blinn",
                    progress: Optional[Callable[[str], None]] = None) -> Frame:
    """Run every stage up to and including rasterisation; see :func:`render`."""
    from ..errors import SceneError
    settings = scene.render
    W = _check_size("width", settings.width if width is None else width)
    H = _check_size("height", settings.height if height is None else height)
    shading = settings.shading if shading is None else shading
    if shading not in SHADINGS:
        raise SceneError("render.shading", shading, "allowed values are " + ", ".join(map(repr, SHADINGS)))
    if specular not in ("blinn", "phong"):
        raise SceneError("specular", specular, "allowed values are 'blinn' (GL) and 'phong' (not GL)")
    step = progress or (lambda _msg: None)

    view = scene.camera.view_matrix()
    projection = scene.camera.projection_matrix(W / H)
    meshes = scene_meshes(scene, meshes)
    objects, offsets = [], [0]
    for k, obj in enumerate(scene.objects):
        step(f"lighting object {k}")
        mesh = meshes[k]
        lighting = place_lights(scene.lighting(k), view)       # glLight after gluLookAt
        g = prepare_object(mesh, view @ obj.model_matrix(), projection, lighting, settings, shading, specular)
        objects.append(g)
        offsets.append(offsets[-1] + g.eye.shape[0])

    if len(objects) == 1:
        clip, tris = objects[0].clip, objects[0].faces
    elif objects:
        clip = np.concatenate([g.clip for g in objects])
        tris = np.concatenate([g.faces + offsets[k] for k, g in enumerate(objects)])
    else:
        clip, tris = np.zeros((0, 4)), np.zeros((0, 3), np.int64)
    tri_start = np.cumsum([0] + [g.faces.shape[0] for g in objects])

    step("clipping")
    cm = clip_triangles(clip, tris)
    win = to_window(cm.clip, W, H)
    front = front_facing(signed_area(win, cm.tris), settings.front_face)
    keep = {"none": None, "back": front, "front": ~front,
            "front_and_back": np.zeros_like(front)}[settings.cull_face]
    kept = np.arange(cm.tris.shape[0]) if keep is None else np.flatnonzero(keep)
    step("rasterising")
    frags = rasterize(win, cm.tris[kept], W, H, depth_test=settings.depth_test)
    # Express the fragments' triangle ids in the full clipped list.
    if keep is not None:
        t = frags.tri
        full = np.full(t.shape, -1, np.int32)
        full[t >= 0] = kept[t[t >= 0]]
        frags = type(frags)(tri=full, bary=frags.bary, depth=frags.depth)
    return Frame(width=W, height=H, shading=shading, objects=tuple(objects),
                 vertex_offset=np.asarray(offsets), input_tris=tris, tri_src=cm.tri_src, tris=cm.tris,
                 src=cm.src, t=cm.t, win=win, tri_start=tri_start, front=front, fragments=frags)


def render(scene: Scene, *, width: Optional[int] = None, height: Optional[int] = None,
           shading: Optional[str] = None, meshes=None, terms: bool = False, specular: str = "blinn",
           progress: Optional[Callable[[str], None]] = None) -> Image:
    """Render ``scene`` as a fixed-function GL 2.1 program with the same calls would.

    ``width``, ``height`` and ``shading`` override the scene's ``[render]`` values;
    ``meshes`` (one :class:`~fflight.scene.mesh.Mesh` per object) skips loading them.
    ``terms=True`` also computes every term of the equation per pixel (``image.terms``).
    ``specular="phong"`` uses Phong's reflection-vector specular, which is not GL.
    Returns an :class:`~fflight.Image` whose ``rgba`` is (H, W, 4) float32 in [0, 1], top
    row first.
    """
    frame = rasterize_scene(scene, width=width, height=height, shading=shading, meshes=meshes,
                            specular=specular, progress=progress)
    if progress:
        progress("shading pixels")
    rgba = resolve_image(frame, np.clip(scene.render.background, 0.0, 1.0))   # glClearColor clamps
    term_images = None
    if terms:
        from .terms import term_images as _term_images
        term_images = _term_images(frame, scene)
    return Image(rgba=rgba, alpha=scene.render.background[3] < 1.0, terms=term_images,
                 info={"frame": frame, "scene": scene, "specular": specular})
