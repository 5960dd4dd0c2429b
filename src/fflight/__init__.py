"""fflight: OpenGL's fixed-function lighting equation, exact to the GL 2.1 specification.

Pipeline, one subpackage per stage::

    state → transform → lighting → raster → output

>>> import fflight
>>> lighting = fflight.Lighting(lights=[fflight.Light()])          # GL_LIGHT0 enabled
>>> fflight.shade(lighting, [[0, 0, -1]], [[0, 0, 1]]).primary      # doctest: +SKIP
array([[0.84, 0.84, 0.84, 1.  ]])
"""

from ._version import __version__
from .errors import FflightError, LightingError, MeshError, SceneError
from .lighting import ShadeResult, Terms, shade
from .output import Image
from .render import render
from .scene import Scene, SceneObject, demo_scene, load_scene
from .state import ColorMaterial, Light, Lighting, LightModel, Material

__all__ = ["__version__", "Light", "Material", "LightModel", "ColorMaterial", "Lighting",
           "shade", "ShadeResult", "Terms",
           "render", "Image", "Scene", "SceneObject", "load_scene", "demo_scene", "FflightError", "LightingError", "SceneError", "MeshError"]
