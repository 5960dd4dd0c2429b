"""``fflight.glsl.generate``: a lighting state (or a scene's object) to GLSL and its uniforms.

The code depends only on the :class:`~fflight.glsl.key.StateKey`, the shading mode and
the GLSL version; it is generated once per such triple and cached (:func:`shader_code`),
so equal structure gives the very same :class:`ShaderCode` object.  The values of a state
are its uniforms, computed per call (:func:`~fflight.glsl.uniforms.uniform_values`).

>>> import fflight, fflight.glsl
>>> p = fflight.glsl.generate(fflight.Lighting(lights=[fflight.Light()]), version="330")
>>> print(p.vertex)                                   # doctest: +SKIP
>>> p.uniforms["light0_front_dcm_dcli"]
[0.8, 0.8, 0.8]
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from typing import Any, Optional, Union

import numpy as np

from ..errors import SceneError
from ..scene.document import Scene
from ..state import Lighting
from ..transform import place_lights
from .dialect import dialect
from .key import StateKey, state_key
from .stages import SHADINGS, fragment_source, vertex_source
from .uniforms import Uniform, declarations, uniform_values

__all__ = ["ShaderCode", "Program", "generate", "shader_code", "object_state"]


@dataclass(frozen=True)
class ShaderCode:
    """The generated code of one (key, shading, version): cached, shared by every state of
    that structure."""

    key: StateKey
    shading: str
    version: str
    vertex: str
    fragment: str
    uniform_declarations: tuple[Uniform, ...]


@functools.lru_cache(maxsize=256)
def shader_code(key: StateKey, shading: str = "smooth", version: str = "330") -> ShaderCode:
    """The (cached) :class:`ShaderCode` for ``key``, ``shading`` and ``version``."""
    if shading not in SHADINGS:
        raise ValueError(f"shading {shading!r}: allowed are " + ", ".join(map(repr, SHADINGS)))
    d = dialect(version)
    return ShaderCode(key=key, shading=shading, version=version,
                      vertex=vertex_source(key, shading, d), fragment=fragment_source(key, shading, d),
                      uniform_declarations=tuple(declarations(key)))


@dataclass(frozen=True, eq=False)
class Program:
    """A generated program: the cached ``code`` and this state's ``uniforms``.

    ``vertex`` and ``fragment`` are the GLSL sources, ``uniforms`` maps every uniform's name
    to its value (floats and flat lists; matrices column-major), ``key`` the structure.
    Programs of equal structure share one ``code`` object (and so the very same source
    strings).
    """

    code: ShaderCode
    uniforms: dict[str, Any]

    @property
    def vertex(self) -> str:
        return self.code.vertex

    @property
    def fragment(self) -> str:
        return self.code.fragment

    @property
    def key(self) -> StateKey:
        return self.code.key

    @property
    def shading(self) -> str:
        return self.code.shading

    @property
    def version(self) -> str:
        return self.code.version

    def uniforms_json(self) -> str:
        """The uniforms as a JSON object (name → value), with each uniform's type and meaning."""
        doc = {u.name: {"type": u.type, "value": self.uniforms[u.name], "meaning": u.meaning}
               for u in self.code.uniform_declarations}
        return json.dumps(doc, indent=2, ensure_ascii=False) + "\n"


def object_state(scene: Scene, index: int = 0, *, aspect: Optional[float] = None):
    """(lighting, modelview, projection) of object ``index`` of ``scene``: the lights placed
    in eye coordinates by the camera (glLight after gluLookAt), M = V·model, and the
    projection for ``aspect`` (default: the scene's width / height)."""
    if scene.objects and not 0 <= index < len(scene.objects):
        raise SceneError("objects", index, f"no object {index}: the scene has {len(scene.objects)}")
    view = scene.camera.view_matrix()
    model = scene.objects[index].model_matrix() if scene.objects else np.eye(4)
    aspect = scene.render.width / scene.render.height if aspect is None else aspect
    return (place_lights(scene.lighting(index), view), view @ model,
            scene.camera.projection_matrix(aspect))


def generate(lighting_or_scene: Union[Lighting, Scene], shading: Optional[str] = None,
             version: str = "330", *, object_index: int = 0, normalize: Optional[bool] = None,
             rescale_normal: Optional[bool] = None, modelview=None, projection=None,
             has_colors: bool = True) -> Program:
    """GLSL that evaluates the fixed-function lighting of a state, and its uniforms.

    Parameters
    ----------
    lighting_or_scene : Lighting or Scene
        A :class:`~fflight.Lighting` (lights in eye coordinates; ``modelview`` and
        ``projection`` default to the identity), or a :class:`~fflight.Scene`: then object
        ``object_index``'s lighting, with the camera's view and projection and the scene's
        GL_NORMALIZE / GL_RESCALE_NORMAL.
    shading : 'smooth', 'flat' or 'phong'
        Default: the scene's ``render.shading``, or 'smooth'.
    version : '120', '330' or '300 es'
        GLSL 1.20 (GL 2.1), 3.30 (GL 3.3 core) or ES 3.00 (WebGL2).
    has_colors : bool
        Whether vertex colours feed GL_COLOR_MATERIAL (the ``color`` attribute).

    Returns
    -------
    Program
        ``vertex``, ``fragment``, ``uniforms`` and ``key``.
    """
    if isinstance(lighting_or_scene, Scene):
        scene = lighting_or_scene
        lighting, mv, proj = object_state(scene, object_index)
        modelview = mv if modelview is None else modelview
        projection = proj if projection is None else projection
        shading = scene.render.shading if shading is None else shading
        normalize = scene.render.normalize if normalize is None else normalize
        rescale_normal = scene.render.rescale_normal if rescale_normal is None else rescale_normal
    elif isinstance(lighting_or_scene, Lighting):
        lighting = lighting_or_scene
    else:
        raise TypeError("generate: expected a fflight.Lighting or a fflight.Scene, not "
                        f"{type(lighting_or_scene).__name__}")
    key = state_key(lighting, normalize=bool(normalize), rescale_normal=bool(rescale_normal),
                    has_colors=has_colors)
    code = shader_code(key, shading or "smooth", version)
    return Program(code=code, uniforms=uniform_values(key, lighting, modelview=modelview,
                                                      projection=projection))
