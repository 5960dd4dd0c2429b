"""Checking a scene from the page the way fflight (and GL) checks it, reporting every error.

fflight stops at a scene's first error; the page wants each refused value marked, so
:func:`collect_errors` checks the scene's parts one by one (every light, the light model,
every object's materials, the camera and the raster state) and then the whole scene, and
returns each distinct error with its path, value, what is allowed and GL's error.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..errors import FflightError
from ..state import ColorMaterial, Light, LightModel, Material
from .workspace import error_dict

__all__ = ["collect_errors"]


def _try(errors: list, fn, *args) -> None:
    try:
        fn(*args)
    except FflightError as e:
        errors.append(error_dict(e))


def collect_errors(workspace, doc: Any) -> list[dict]:
    """Every error of scene document ``doc`` (an empty list when fflight accepts it)."""
    errors: list[dict] = []
    if isinstance(doc, Mapping):
        lights = doc.get("lights")
        if isinstance(lights, list):
            for i, light in enumerate(lights):
                _try(errors, Light.from_dict, light, f"lights[{i}]")
        if "light_model" in doc:
            _try(errors, LightModel.from_dict, doc["light_model"], "light_model")
        objects = doc.get("objects")
        if isinstance(objects, list):
            for k, obj in enumerate(objects):
                if not isinstance(obj, Mapping):
                    continue
                for key in ("material", "back_material"):
                    if key in obj:
                        _try(errors, Material.from_dict, obj[key], f"objects[{k}].{key}")
                if obj.get("color_material") is not None:
                    _try(errors, ColorMaterial.from_dict, obj["color_material"], f"objects[{k}].color_material")
    try:
        workspace.parse(doc)
    except FflightError as e:
        errors.append(error_dict(e))
    seen, out = set(), []
    for e in errors:
        if e["message"] not in seen:
            seen.add(e["message"])
            out.append(e)
    return out
