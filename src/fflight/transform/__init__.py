"""Stage 2, the transform: GL/GLU matrices and object → eye coordinates."""

from .eye import (normal_matrix, normalize, place_light, place_lights, rescale_factor,
                  transform_normals, transform_positions, vertex_stage)
from .matrices import frustum, identity, look_at, ortho, perspective, rotate, scale, translate

__all__ = ["identity", "translate", "rotate", "scale", "look_at", "perspective", "frustum", "ortho",
           "normal_matrix", "rescale_factor", "normalize", "transform_positions",
           "transform_normals", "place_light", "place_lights", "vertex_stage"]
