"""The scene, format 1 (shared scene-format.md): what a fixed-function GL program sets up.

``Scene`` holds ``render`` (viewport and raster state), ``camera`` (projection and
gluLookAt), ``light_model``, ``lights`` and ``objects``, each object with its mesh,
transform list and materials.  ``Scene.from_dict`` checks every key; errors name the key
path and what is allowed (the loader adds the file).  ``Scene.to_dict`` writes every value,
so ``tomli_w.dumps(scene.to_dict())`` is a complete scene file.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Optional

import numpy as np

from ..errors import LightingError, SceneError, did_you_mean
from ..state import ColorMaterial, Light, Lighting, LightModel, Material
from ..state import validate as v
from ..transform import frustum, look_at, ortho, perspective, rotate, scale, translate

__all__ = ["RenderSettings", "Camera", "SceneObject", "Scene", "MAX_VIEWPORT"]

MAX_VIEWPORT = 16384
"""Largest width or height, like GL_MAX_VIEWPORT_DIMS."""

SHADINGS = ("smooth", "flat", "phong")
FACES = ("ccw", "cw")
CULL_FACES = ("none", "back", "front", "front_and_back")
PROJECTIONS = ("perspective", "frustum", "ortho")
BUILTIN_MESHES = ("sphere", "torus", "cube", "plane", "teapot")


def _scene_check(check, value, path, *args):
    """Run a ``validate`` check and report a failure as a SceneError."""
    try:
        return check(value, path, *args)
    except LightingError as e:
        raise SceneError(e.path, e.value, e.allowed, detail=e.detail) from None


def _integer(value, path, lo, hi):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) and not (
            isinstance(value, float) and value.is_integer()):
        raise SceneError(path, value, f"expected a whole number in [{lo}, {hi}]")
    if not lo <= int(value) <= hi:
        raise SceneError(path, value, f"allowed range is [{lo}, {hi}]")
    return int(value)


def _from_table(cls, d, path, checks):
    """Check a table's keys and values against a dataclass's fields and ``checks``."""
    keys = tuple(f.name for f in fields(cls))
    _scene_check(v.mapping, d, path, keys)
    kw = {}
    for k, value in d.items():
        kw[k] = checks[k](value, f"{path}.{k}" if path else k)
    return cls(**kw)


def _to_table(obj) -> dict[str, Any]:
    return {f.name: list(getattr(obj, f.name)) if isinstance(getattr(obj, f.name), tuple)
            else getattr(obj, f.name) for f in fields(obj)}


@dataclass(frozen=True)
class RenderSettings:
    """``[render]``: the viewport, glClearColor, glShadeModel and the raster state."""

    width: int = 640
    height: int = 480
    background: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    shading: str = "smooth"
    front_face: str = "ccw"
    cull_face: str = "none"
    depth_test: bool = True
    normalize: bool = False
    rescale_normal: bool = False

    CHECKS = {
        "width": lambda x, p: _integer(x, p, 1, MAX_VIEWPORT),
        "height": lambda x, p: _integer(x, p, 1, MAX_VIEWPORT),
        "background": lambda x, p: _scene_check(v.color, x, p),
        "shading": lambda x, p: _scene_check(v.choice, x, p, SHADINGS),
        "front_face": lambda x, p: _scene_check(v.choice, x, p, FACES),
        "cull_face": lambda x, p: _scene_check(v.choice, x, p, CULL_FACES),
        "depth_test": lambda x, p: _scene_check(v.boolean, x, p),
        "normalize": lambda x, p: _scene_check(v.boolean, x, p),
        "rescale_normal": lambda x, p: _scene_check(v.boolean, x, p),
    }

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, self.CHECKS[f.name](getattr(self, f.name), f.name))


def _number(x, p):
    return _scene_check(v.number, x, p)


def _vec3(x, p):
    return _scene_check(v.vector3, x, p)


@dataclass(frozen=True)
class Camera:
    """``[camera]``: the projection matrix and the view part of the modelview (gluLookAt).

    ``perspective`` is gluPerspective(fovy, width/height, near, far); ``frustum`` and
    ``ortho`` take left, right, bottom, top, near, far.
    """

    projection: str = "perspective"
    fovy: float = 45.0
    near: float = 0.1
    far: float = 100.0
    left: float = -1.0
    right: float = 1.0
    bottom: float = -1.0
    top: float = 1.0
    eye: tuple[float, float, float] = (0.0, 0.0, 5.0)
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)

    CHECKS = {
        "projection": lambda x, p: _scene_check(v.choice, x, p, PROJECTIONS),
        "fovy": lambda x, p: _scene_check(v.in_range, x, p, 1e-6, 179.999999),
        "near": _number, "far": _number, "left": _number, "right": _number,
        "bottom": _number, "top": _number, "eye": _vec3, "center": _vec3, "up": _vec3,
    }

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, self.CHECKS[f.name](getattr(self, f.name), f.name))
        try:
            self.projection_matrix(1.0)
        except ValueError as e:
            raise SceneError("near" if "near" in str(e) else "projection", self.near, str(e)) from None
        try:
            self.view_matrix()
        except ValueError as e:
            raise SceneError("up", list(self.up), str(e)) from None

    def view_matrix(self) -> np.ndarray:
        """(4, 4) gluLookAt(eye, center, up)."""
        return look_at(self.eye, self.center, self.up)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """(4, 4) the projection for a viewport of ``aspect`` = width / height."""
        if self.projection == "perspective":
            return perspective(self.fovy, aspect, self.near, self.far)
        args = (self.left, self.right, self.bottom, self.top, self.near, self.far)
        return frustum(*args) if self.projection == "frustum" else ortho(*args)


def _transform_op(op, path):
    if not isinstance(op, Mapping) or len(op) != 1:
        raise SceneError(path, op, "expected a one-key table: { translate = [x, y, z] }, "
                                   "{ rotate = [angle, x, y, z] } or { scale = [x, y, z] }")
    (kind, args), = op.items()
    sub = f"{path}.{kind}"
    if kind == "translate" or kind == "scale":
        if kind == "scale" and not isinstance(args, (list, tuple)):
            s = _number(args, sub)
            return {kind: [s, s, s]}
        return {kind: list(_vec3(args, sub))}
    if kind == "rotate":
        if not isinstance(args, (list, tuple)) or len(args) != 4:
            raise SceneError(sub, args, "expected [angle in degrees, x, y, z], as glRotate")
        return {kind: [_number(a, f"{sub}[{i}]") for i, a in enumerate(args)]}
    raise SceneError(path + "." + str(kind), None, "", detail=(
        f"unknown transform {kind!r}{did_you_mean(str(kind), ('translate', 'rotate', 'scale'))}; "
        "allowed are translate, rotate, scale"))


def _transform_list(x, p):
    if isinstance(x, (str, bytes, Mapping)) or not isinstance(x, Sequence):
        raise SceneError(p, x, "expected a list of { translate | rotate | scale = […] } tables")
    return tuple(_transform_op(op, f"{p}[{i}]") for i, op in enumerate(x))


def _mesh_name(x, p):
    if not isinstance(x, str) or not x:
        raise SceneError(p, x, "expected a built-in mesh name (" + ", ".join(BUILTIN_MESHES)
                         + ") or the path of a .obj, .ply, .stl, .off or .glb file")
    return x


MESH_SUFFIXES = (".obj", ".ply", ".stl", ".off", ".glb")


def _check_mesh_exists(mesh: str, base_dir: Path, path: str) -> None:
    """A mesh is a built-in name or an existing file with a supported suffix."""
    if mesh in BUILTIN_MESHES:
        return
    allowed = ("expected a built-in mesh (" + ", ".join(BUILTIN_MESHES) + ") or a mesh file ("
               + ", ".join(MESH_SUFFIXES) + "), relative to the scene file")
    if Path(mesh).suffix.lower() not in MESH_SUFFIXES:
        raise SceneError(path, mesh, allowed + did_you_mean(mesh, BUILTIN_MESHES))
    if not (base_dir / mesh).is_file():
        raise SceneError(path, mesh, f"no such file: {base_dir / mesh}")


def _options(x, p):
    if not isinstance(x, Mapping):
        raise SceneError(p, x, "expected a table of mesh options, e.g. { subdivisions = 64 }")
    return dict(x)


@dataclass(frozen=True)
class SceneObject:
    """``[[objects]]``: a mesh, its transform list (M = V·T·R·S in call order) and materials."""

    mesh: str = "teapot"
    mesh_options: dict = field(default_factory=dict)
    transform: tuple = ()
    material: Material = Material()
    back_material: Optional[Material] = None
    color_material: Optional[ColorMaterial] = None

    KEYS = ("mesh", "mesh_options", "transform", "material", "back_material", "color_material")

    @classmethod
    def from_dict(cls, d, path):
        _scene_check(v.mapping, d, path, cls.KEYS)
        kw: dict[str, Any] = {}
        for k, value in d.items():
            p = f"{path}.{k}"
            if k == "mesh":
                kw[k] = _mesh_name(value, p)
            elif k == "mesh_options":
                kw[k] = _options(value, p)
            elif k == "transform":
                kw[k] = _transform_list(value, p)
            elif k in ("material", "back_material"):
                kw[k] = Material.from_dict(value, p)
            else:
                kw[k] = ColorMaterial.from_dict(value, p)
        mesh = kw.get("mesh", "teapot")
        if mesh in BUILTIN_MESHES:
            from .builtin import check_options
            try:
                check_options(mesh, kw.get("mesh_options", {}))
            except SceneError as e:
                raise e.with_prefix(path) from None
        return cls(**kw)

    def model_matrix(self) -> np.ndarray:
        """(4, 4) the product of the transform list, in call order (glTranslate · glRotate · …)."""
        m = np.eye(4)
        for op in self.transform:
            (kind, args), = op.items()
            m = m @ {"translate": translate, "rotate": rotate, "scale": scale}[kind](*args)
        return m

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"mesh": self.mesh, "mesh_options": dict(self.mesh_options),
                               "transform": [dict(op) for op in self.transform],
                               "material": self.material.to_dict()}
        if self.back_material is not None:
            out["back_material"] = self.back_material.to_dict()
        if self.color_material is not None:
            out["color_material"] = self.color_material.to_dict()
        return out


@dataclass(frozen=True)
class Scene:
    """A whole scene.  ``base_dir`` is where relative mesh paths are looked up."""

    render: RenderSettings = RenderSettings()
    camera: Camera = Camera()
    light_model: LightModel = LightModel()
    lights: tuple[Light, ...] = ()
    objects: tuple[SceneObject, ...] = ()
    base_dir: Path = Path(".")
    name: str = "scene"

    KEYS = ("format", "render", "camera", "light_model", "lights", "objects")

    def __post_init__(self):
        # Resolve the lights' initial colours by index, as Lighting does.
        object.__setattr__(self, "lights", Lighting(lights=tuple(self.lights)).lights)
        object.__setattr__(self, "objects", tuple(self.objects))

    def lighting(self, index: int = 0) -> Lighting:
        """The lighting state for object ``index`` (lights as given: world or eye space)."""
        obj = self.objects[index] if self.objects else SceneObject()
        return Lighting(lights=self.lights, material=obj.material, back_material=obj.back_material,
                        light_model=self.light_model, color_material=obj.color_material)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], *, base_dir: Path | str = ".", name: str = "scene") -> "Scene":
        """Check and build a scene from a format-1 document (raises SceneError/LightingError)."""
        _scene_check(v.mapping, d, "", cls.KEYS)
        if "format" in d and (isinstance(d["format"], bool) or d["format"] != 1):
            raise SceneError("format", d["format"], "this is format 1; the only allowed value is 1")
        kw: dict[str, Any] = {"base_dir": Path(base_dir), "name": name}
        if "render" in d:
            kw["render"] = _from_table(RenderSettings, d["render"], "render", RenderSettings.CHECKS)
        if "camera" in d:
            kw["camera"] = _camera_from_dict(d["camera"])
        lighting = Lighting.from_dict({k: d[k] for k in ("light_model", "lights") if k in d})
        kw["light_model"], kw["lights"] = lighting.light_model, lighting.lights
        if "objects" in d:
            objs = d["objects"]
            if isinstance(objs, (str, bytes, Mapping)) or not isinstance(objs, Sequence):
                raise SceneError("objects", objs, "expected a list of object tables ([[objects]])")
            kw["objects"] = tuple(SceneObject.from_dict(o, f"objects[{i}]") for i, o in enumerate(objs))
            for i, o in enumerate(kw["objects"]):
                _check_mesh_exists(o.mesh, Path(base_dir), f"objects[{i}].mesh")
        return cls(**kw)

    def to_dict(self) -> dict[str, Any]:
        """The complete format-1 document."""
        return {"format": 1, "render": _to_table(self.render), "camera": _to_table(self.camera),
                "light_model": self.light_model.to_dict(),
                "lights": [light.to_dict() for light in self.lights],
                "objects": [o.to_dict() for o in self.objects]}

    def replace(self, **kw) -> "Scene":
        return dataclasses.replace(self, **kw)


def _camera_from_dict(d) -> Camera:
    try:
        return _from_table(Camera, d, "camera", Camera.CHECKS)
    except SceneError as e:
        raise e.with_prefix("camera") if not e.path.startswith("camera") else e from None
