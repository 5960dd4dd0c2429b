"""Stage 1, the state: GL's lighting parameters in GL's own terms."""

from .lighting import Lighting
from .params import ColorMaterial, Light, LightModel, Material

__all__ = ["Light", "Material", "LightModel", "ColorMaterial", "Lighting"]
