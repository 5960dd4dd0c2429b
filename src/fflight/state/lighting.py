"""``Lighting``: the whole lighting state that the equation reads.

It holds the lights (any number; GL guarantees GL_MAX_LIGHTS >= 8), the front and back
materials, the light model and the colour material.  ``from_dict`` / ``to_dict`` use the
scene-format keys: ``light_model``, ``lights``, ``material``, ``back_material``,
``color_material``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Optional

from ..errors import FflightError, LightingError
from . import validate as v
from .params import ColorMaterial, Light, LightModel, Material

KEYS = ("light_model", "lights", "material", "back_material", "color_material")


@dataclass(frozen=True)
class Lighting:
    """The lighting state: ``lights``, ``material`` (front), ``back_material``,
    ``light_model`` and ``color_material`` (``None`` = GL_COLOR_MATERIAL disabled).

    ``Lighting()`` is GL's initial state: no light enabled (GL_LIGHT0 starts disabled);
    ``Lighting(lights=[Light()])`` is the initial state with GL_LIGHT0 enabled.
    ``back_material`` left as ``None`` is the front material (a scene that sets one
    material sets GL_FRONT_AND_BACK).  Lights whose diffuse/specular are ``None`` get GL's
    initial value for their index (white for light 0, black for the others).
    """

    lights: tuple[Light, ...] = ()
    material: Material = Material()
    back_material: Optional[Material] = None
    light_model: LightModel = LightModel()
    color_material: Optional[ColorMaterial] = None

    def __post_init__(self) -> None:
        lights = self.lights
        if isinstance(lights, Light) or not isinstance(lights, Sequence):
            raise LightingError("lights", lights, "expected a list of Light")
        resolved = []
        for i, light in enumerate(lights):
            if not isinstance(light, Light):
                raise LightingError(f"lights[{i}]", light, "expected a Light")
            resolved.append(light.resolved(i))
        object.__setattr__(self, "lights", tuple(resolved))
        for name, cls, optional in (("material", Material, False), ("back_material", Material, True),
                                    ("light_model", LightModel, False),
                                    ("color_material", ColorMaterial, True)):
            value = getattr(self, name)
            if not (isinstance(value, cls) or (optional and value is None)):
                raise LightingError(name, value, f"expected a {cls.__name__}")

    @property
    def back(self) -> Material:
        """The material used for back faces under two-sided lighting."""
        return self.material if self.back_material is None else self.back_material

    def material_for(self, face: str) -> Material:
        """The material of ``face`` ('front' or 'back')."""
        return self.back if face == "back" else self.material

    @property
    def enabled_lights(self) -> tuple[Light, ...]:
        return tuple(light for light in self.lights if light.enabled)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], path: str = "", *, extra_keys: Sequence[str] = ()) -> "Lighting":
        """Build from a scene-format document (or the lighting part of one).

        ``extra_keys`` are other keys the caller accepts and ignores (a scene's
        ``render``, ``camera``, …).  Missing keys take GL's initial values.
        """
        v.mapping(d, path, KEYS + tuple(extra_keys))
        pre = f"{path}." if path else ""
        kw: dict[str, Any] = {}
        if "lights" in d:
            lights = d["lights"]
            if isinstance(lights, (str, bytes, Mapping)) or not isinstance(lights, Sequence):
                raise LightingError(pre + "lights", lights, "expected a list of light tables ([[lights]])")
            kw["lights"] = tuple(Light.from_dict(light, f"{pre}lights[{i}]") for i, light in enumerate(lights))
        for key, klass in (("material", Material), ("back_material", Material),
                           ("light_model", LightModel), ("color_material", ColorMaterial)):
            if key in d:
                kw[key] = klass.from_dict(d[key], pre + key)
        try:
            return cls(**kw)
        except FflightError as e:  # pragma: no cover - every part was checked above
            raise e.with_prefix(path) from None

    def to_dict(self) -> dict[str, Any]:
        """The scene-format keys, with every value written out."""
        out: dict[str, Any] = {
            "light_model": self.light_model.to_dict(),
            "lights": [light.to_dict() for light in self.lights],
            "material": self.material.to_dict(),
        }
        if self.back_material is not None:
            out["back_material"] = self.back_material.to_dict()
        if self.color_material is not None:
            out["color_material"] = self.color_material.to_dict()
        return out
