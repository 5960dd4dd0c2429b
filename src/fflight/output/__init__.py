"""Stage 5, the output: quantisation, PNG files written atomically, the Image object."""

from .files import atomic_write_bytes
from .image import Image
from .png import png_bytes, quantize, write_png

__all__ = ["Image", "quantize", "png_bytes", "write_png", "atomic_write_bytes"]
