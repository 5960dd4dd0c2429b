"""The classic material presets: the table every GL lighting tutor has used since the 1990s.

The values are the standard ones (Nate Robins' "Light & Material" tutor, the OpenGL
"teapots" example, after McReynolds and Blythe's course notes): the ambient, diffuse and
specular RGB of each material, alpha 1, no emission, and the shininess given as a
fraction of 128 (the table's convention) — GL_SHININESS = fraction × 128.

>>> from fflight.state.presets import preset
>>> round(preset("brass").shininess, 4)
27.8974
>>> sorted(PRESETS)[:3]                          # doctest: +SKIP
['black plastic', 'black rubber', 'brass']
"""

from __future__ import annotations

from types import MappingProxyType

from ..errors import LightingError, did_you_mean
from .params import Material

__all__ = ["PRESETS", "PRESET_NAMES", "preset", "preset_dict"]

# name: (ambient RGB, diffuse RGB, specular RGB, shininess as a fraction of 128)
_TABLE: dict[str, tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...], float]] = {
    "emerald":        ((0.0215, 0.1745, 0.0215), (0.07568, 0.61424, 0.07568), (0.633, 0.727811, 0.633), 0.6),
    "jade":           ((0.135, 0.2225, 0.1575), (0.54, 0.89, 0.63), (0.316228, 0.316228, 0.316228), 0.1),
    "obsidian":       ((0.05375, 0.05, 0.06625), (0.18275, 0.17, 0.22525), (0.332741, 0.328634, 0.346435), 0.3),
    "pearl":          ((0.25, 0.20725, 0.20725), (1.0, 0.829, 0.829), (0.296648, 0.296648, 0.296648), 0.088),
    "ruby":           ((0.1745, 0.01175, 0.01175), (0.61424, 0.04136, 0.04136), (0.727811, 0.626959, 0.626959), 0.6),
    "turquoise":      ((0.1, 0.18725, 0.1745), (0.396, 0.74151, 0.69102), (0.297254, 0.30829, 0.306678), 0.1),
    "brass":          ((0.329412, 0.223529, 0.027451), (0.780392, 0.568627, 0.113725),
                       (0.992157, 0.941176, 0.807843), 0.21794872),
    "bronze":         ((0.2125, 0.1275, 0.054), (0.714, 0.4284, 0.18144), (0.393548, 0.271906, 0.166721), 0.2),
    "chrome":         ((0.25, 0.25, 0.25), (0.4, 0.4, 0.4), (0.774597, 0.774597, 0.774597), 0.6),
    "copper":         ((0.19125, 0.0735, 0.0225), (0.7038, 0.27048, 0.0828), (0.256777, 0.137622, 0.086014), 0.1),
    "gold":           ((0.24725, 0.1995, 0.0745), (0.75164, 0.60648, 0.22648), (0.628281, 0.555802, 0.366065), 0.4),
    "silver":         ((0.19225, 0.19225, 0.19225), (0.50754, 0.50754, 0.50754), (0.508273, 0.508273, 0.508273), 0.4),
    "black plastic":  ((0.0, 0.0, 0.0), (0.01, 0.01, 0.01), (0.5, 0.5, 0.5), 0.25),
    "cyan plastic":   ((0.0, 0.1, 0.06), (0.0, 0.50980392, 0.50980392), (0.50196078, 0.50196078, 0.50196078), 0.25),
    "green plastic":  ((0.0, 0.0, 0.0), (0.1, 0.35, 0.1), (0.45, 0.55, 0.45), 0.25),
    "red plastic":    ((0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (0.7, 0.6, 0.6), 0.25),
    "white plastic":  ((0.0, 0.0, 0.0), (0.55, 0.55, 0.55), (0.7, 0.7, 0.7), 0.25),
    "yellow plastic": ((0.0, 0.0, 0.0), (0.5, 0.5, 0.0), (0.6, 0.6, 0.5), 0.25),
    "black rubber":   ((0.02, 0.02, 0.02), (0.01, 0.01, 0.01), (0.4, 0.4, 0.4), 0.078125),
    "cyan rubber":    ((0.0, 0.05, 0.05), (0.4, 0.5, 0.5), (0.04, 0.7, 0.7), 0.078125),
    "green rubber":   ((0.0, 0.05, 0.0), (0.4, 0.5, 0.4), (0.04, 0.7, 0.04), 0.078125),
    "red rubber":     ((0.05, 0.0, 0.0), (0.5, 0.4, 0.4), (0.7, 0.04, 0.04), 0.078125),
    "white rubber":   ((0.05, 0.05, 0.05), (0.5, 0.5, 0.5), (0.7, 0.7, 0.7), 0.078125),
    "yellow rubber":  ((0.05, 0.05, 0.0), (0.5, 0.5, 0.4), (0.7, 0.7, 0.04), 0.078125),
}


def _material(entry) -> Material:
    ambient, diffuse, specular, fraction = entry
    rgba = lambda c: tuple(float(x) for x in c) + (1.0,)  # noqa: E731
    return Material(ambient=rgba(ambient), diffuse=rgba(diffuse), specular=rgba(specular),
                    emission=(0.0, 0.0, 0.0, 1.0), shininess=fraction * 128.0)


PRESETS = MappingProxyType({name: _material(entry) for name, entry in _TABLE.items()})
"""name → :class:`~fflight.Material`, in the table's order (gems, metals, plastics, rubbers)."""

PRESET_NAMES = tuple(PRESETS)


def preset(name: str) -> Material:
    """The :class:`~fflight.Material` of preset ``name`` (LightingError with a "did you mean")."""
    if not isinstance(name, str) or name not in PRESETS:
        raise LightingError("preset", name, "one of " + ", ".join(map(repr, PRESET_NAMES))
                            + did_you_mean(str(name), PRESET_NAMES))
    return PRESETS[name]


def preset_dict() -> dict[str, dict]:
    """Every preset as a scene-format material table (JSON-serialisable)."""
    return {name: material.to_dict() for name, material in PRESETS.items()}
