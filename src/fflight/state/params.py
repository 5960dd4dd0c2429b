"""GL's lighting parameters, one class per glLight / glMaterial / glLightModel / glColorMaterial.

Every field has GL's initial value (OpenGL 2.1, table 6.11–6.13) and is checked the way GL
checks it: a violation raises :class:`fflight.LightingError` (a ``ValueError``) naming the
field, the value, what is allowed and the GL error.  Values are stored as floats and tuples;
the objects are immutable (use :func:`dataclasses.replace`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any, ClassVar, Optional

from ..errors import FflightError
from . import validate as v

Color = tuple[float, float, float, float]

BLACK: Color = (0.0, 0.0, 0.0, 1.0)
WHITE: Color = (1.0, 1.0, 1.0, 1.0)


class _Params:
    """Shared from_dict / to_dict over the dataclass fields (the scene-format keys)."""

    _checks: ClassVar[dict[str, Any]] = {}

    def __post_init__(self) -> None:
        for f in fields(self):  # type: ignore[arg-type]
            check = self._checks.get(f.name)
            value = getattr(self, f.name)
            if check is not None and value is not None:
                object.__setattr__(self, f.name, check(value, f.name))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], path: str = ""):
        """Build from a scene-format table; unknown keys get a "did you mean"."""
        keys = tuple(f.name for f in fields(cls))  # type: ignore[arg-type]
        v.mapping(d, path, keys)
        try:
            return cls(**dict(d))
        except FflightError as e:
            raise e.with_prefix(path) from None

    def to_dict(self) -> dict[str, Any]:
        """The scene-format table (lists for tuples; ``None`` fields left out)."""
        out: dict[str, Any] = {}
        for f in fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if value is not None:
                out[f.name] = list(value) if isinstance(value, tuple) else value
        return out


@dataclass(frozen=True)
class Light(_Params):
    """One of GL_LIGHT0, GL_LIGHT1, … (glLightfv).

    ``position`` is homogeneous: w = 0 is a directional light (VP_pli = normalize(P.xyz)),
    w ≠ 0 a positional one.  ``spot_cutoff`` = 180 means no spotlight.  ``diffuse`` and
    ``specular`` left as ``None`` take GL's initial value for the light's index: white for
    light 0, black for the others (resolved by :class:`fflight.Lighting`).  ``space`` says
    whether position and spot direction are world coordinates (transformed by the view
    matrix, as glLight after gluLookAt) or eye coordinates; :func:`fflight.shade` works in
    eye coordinates and ignores it.
    """

    enabled: bool = True
    space: str = "world"
    position: Color = (0.0, 0.0, 1.0, 0.0)
    ambient: Color = BLACK
    diffuse: Optional[Color] = None
    specular: Optional[Color] = None
    spot_direction: tuple[float, float, float] = (0.0, 0.0, -1.0)
    spot_exponent: float = 0.0
    spot_cutoff: float = 180.0
    constant_attenuation: float = 1.0
    linear_attenuation: float = 0.0
    quadratic_attenuation: float = 0.0

    _checks: ClassVar[dict[str, Any]] = {
        "enabled": v.boolean,
        "space": lambda x, p: v.choice(x, p, ("world", "eye")),
        "position": v.position,
        "ambient": v.color,
        "diffuse": v.color,
        "specular": v.color,
        "spot_direction": v.vector3,
        "spot_exponent": lambda x, p: v.in_range(x, p, 0.0, 128.0),
        "spot_cutoff": v.spot_cutoff,
        "constant_attenuation": v.non_negative,
        "linear_attenuation": v.non_negative,
        "quadratic_attenuation": v.non_negative,
    }

    @staticmethod
    def initial(index: int) -> "Light":
        """GL's initial state of GL_LIGHT<index>."""
        c = WHITE if index == 0 else BLACK
        return Light(diffuse=c, specular=c)

    def resolved(self, index: int) -> "Light":
        """This light with ``None`` colours replaced by GL's initial value for ``index``."""
        if self.diffuse is not None and self.specular is not None:
            return self                 # already explicit: no copy, no second validation
        c = WHITE if index == 0 else BLACK
        return dataclasses.replace(
            self,
            diffuse=c if self.diffuse is None else self.diffuse,
            specular=c if self.specular is None else self.specular)

    # Convenience constructors: all return the one Light class, in GL terms.
    @classmethod
    def directional(cls, direction, **kw) -> "Light":
        """A directional light shining *from* ``direction`` (GL position (x, y, z, 0))."""
        x, y, z = v.vector3(direction, "direction")
        return cls(position=(x, y, z, 0.0), **kw)

    @classmethod
    def point(cls, position, **kw) -> "Light":
        """A positional light at ``position`` (GL position (x, y, z, 1))."""
        x, y, z = v.vector3(position, "position")
        return cls(position=(x, y, z, 1.0), **kw)

    @classmethod
    def spot(cls, position, direction, cutoff: float, exponent: float = 0.0, **kw) -> "Light":
        """A positional spotlight at ``position`` pointing along ``direction``."""
        x, y, z = v.vector3(position, "position")
        return cls(position=(x, y, z, 1.0), spot_direction=direction, spot_cutoff=cutoff,
                   spot_exponent=exponent, **kw)

    @property
    def is_positional(self) -> bool:
        return self.position[3] != 0.0

    @property
    def is_spot(self) -> bool:
        return self.spot_cutoff != 180.0

    @property
    def is_attenuated(self) -> bool:
        """Whether att_i can differ from 1 (positional, and not the initial (1, 0, 0))."""
        return self.is_positional and (self.constant_attenuation, self.linear_attenuation,
                                       self.quadratic_attenuation) != (1.0, 0.0, 0.0)


@dataclass(frozen=True)
class Material(_Params):
    """glMaterial for one face: a_cm, d_cm, s_cm, e_cm and s_rm (GL_SHININESS in [0, 128])."""

    ambient: Color = (0.2, 0.2, 0.2, 1.0)
    diffuse: Color = (0.8, 0.8, 0.8, 1.0)
    specular: Color = BLACK
    emission: Color = BLACK
    shininess: float = 0.0

    _checks: ClassVar[dict[str, Any]] = {
        "ambient": v.color,
        "diffuse": v.color,
        "specular": v.color,
        "emission": v.color,
        "shininess": lambda x, p: v.in_range(x, p, 0.0, 128.0),
    }


COLOR_CONTROLS = ("single_color", "separate_specular_color")


@dataclass(frozen=True)
class LightModel(_Params):
    """glLightModel: a_cs (scene ambient), v_bs (local viewer), t_bs (two-sided), c_es."""

    ambient: Color = (0.2, 0.2, 0.2, 1.0)
    local_viewer: bool = False
    two_side: bool = False
    color_control: str = "single_color"

    _checks: ClassVar[dict[str, Any]] = {
        "ambient": v.color,
        "local_viewer": v.boolean,
        "two_side": v.boolean,
        "color_control": lambda x, p: v.choice(x, p, COLOR_CONTROLS),
    }

    @property
    def separate_specular(self) -> bool:
        return self.color_control == "separate_specular_color"


COLOR_MATERIAL_FACES = ("front", "back", "front_and_back")
COLOR_MATERIAL_MODES = ("emission", "ambient", "diffuse", "specular", "ambient_and_diffuse")


@dataclass(frozen=True)
class ColorMaterial(_Params):
    """glColorMaterial(face, mode) with GL_COLOR_MATERIAL enabled.

    The vertex colour stands in for the material colour(s) that ``mode`` names, on the
    face(s) ``face`` names.  GL's initial values are front_and_back, ambient_and_diffuse.
    """

    face: str = "front_and_back"
    mode: str = "ambient_and_diffuse"

    _checks: ClassVar[dict[str, Any]] = {
        "face": lambda x, p: v.choice(x, p, COLOR_MATERIAL_FACES),
        "mode": lambda x, p: v.choice(x, p, COLOR_MATERIAL_MODES),
    }

    def applies_to(self, face: str) -> bool:
        """Whether the vertex colour replaces material colours of ``face`` ('front'/'back')."""
        return self.face in (face, "front_and_back")

    @property
    def colors(self) -> tuple[str, ...]:
        """The material colours replaced: a subset of ambient, diffuse, specular, emission."""
        return ("ambient", "diffuse") if self.mode == "ambient_and_diffuse" else (self.mode,)

