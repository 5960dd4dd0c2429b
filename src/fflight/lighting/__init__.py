"""Stage 3, lighting: the fixed-function lighting equation, evaluated per vertex or fragment."""

from .reference import shade_reference
from .result import ShadeResult, Terms
from .api import shade

__all__ = ["shade", "shade_reference", "ShadeResult", "Terms"]
