"""The pipeline that runs the stages in order: scene → picture (see :mod:`.frame`)."""

from .frame import Frame, rasterize_scene, render

__all__ = ["render", "rasterize_scene", "Frame"]
