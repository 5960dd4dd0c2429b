"""Reading and writing scene files (TOML, or JSON with the same structure)."""

from __future__ import annotations

import json
import tomllib
from importlib import resources
from pathlib import Path

import tomli_w

from ..errors import FflightError, SceneError
from .document import Scene

__all__ = ["load_scene", "parse_scene", "demo_scene", "scene_to_toml", "save_scene"]


def parse_scene(text: str, *, file: str = "<scene>", base_dir: Path | str = ".", name: str = "scene",
                fmt: str | None = None) -> Scene:
    """Parse and check a scene document; every error is a SceneError or LightingError naming ``file``."""
    fmt = fmt or ("json" if text.lstrip().startswith("{") else "toml")
    try:
        doc = json.loads(text) if fmt == "json" else tomllib.loads(text)
    except (ValueError, RecursionError) as e:  # JSONDecodeError and TOMLDecodeError are ValueErrors
        raise SceneError("", None, "", file=file, detail=f"not valid {fmt.upper()}: {e}") from None
    if not isinstance(doc, dict):
        raise SceneError("", doc, "a scene is a table (a JSON object) of keys", file=file)
    try:
        return Scene.from_dict(doc, base_dir=base_dir, name=name)
    except FflightError as e:
        raise e.with_file(file) from None


def load_scene(path: str | Path) -> Scene:
    """Load and check a scene file.  Relative mesh paths are relative to the file."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as e:
        raise SceneError("", None, "", file=str(p), detail=f"cannot read the scene file: {e.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SceneError("", None, "", file=str(p), detail=f"not UTF-8 text: {e}") from None
    fmt = "json" if p.suffix.lower() == ".json" else "toml" if p.suffix.lower() == ".toml" else None
    return parse_scene(text, file=str(p), base_dir=p.parent, name=p.stem, fmt=fmt)


def demo_scene() -> Scene:
    """The built-in demo: the teapot, spheres in classic materials, three kinds of light and
    an open surface lit on both sides."""
    text = resources.files("fflight.scene").joinpath("data/demo.toml").read_text("utf-8")
    return parse_scene(text, file="<demo scene>", name="demo")


def scene_to_toml(scene: Scene) -> str:
    """The scene as a complete format-1 TOML document."""
    return tomli_w.dumps(scene.to_dict())


def save_scene(scene: Scene, path: str | Path) -> None:
    """Write the scene as TOML (atomically: a temporary file, then a rename)."""
    from ..output.files import atomic_write_bytes
    atomic_write_bytes(Path(path), scene_to_toml(scene).encode("utf-8"))
