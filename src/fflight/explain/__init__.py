"""``fflight explain``: the lighting equation with every symbol's value substituted.

* :func:`explain_vertex` — one eye-space vertex, no rendering (what a student checks
  homework against);
* :func:`explain_pixel` — one pixel of a render: which object and triangle it shows,
  and how the equation and the shading mode made its colour.

Both return objects with ``to_dict()`` (stable keys, for ``--json``), ``str()`` (plain
text) and a rich rendering (tables in a terminal and in Jupyter).
"""

from .pixel import PixelExplanation, explain_pixel
from .vertex import VertexExplanation, explain_vertex

__all__ = ["explain_pixel", "explain_vertex", "PixelExplanation", "VertexExplanation"]
