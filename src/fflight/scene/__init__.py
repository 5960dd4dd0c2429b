"""Scenes: the scene file (format 1), built-in meshes and mesh files."""

from .document import Camera, RenderSettings, Scene, SceneObject
from .load import demo_scene, load_scene, parse_scene, save_scene, scene_to_toml

__all__ = ["Scene", "SceneObject", "Camera", "RenderSettings", "load_scene", "parse_scene",
           "demo_scene", "scene_to_toml", "save_scene"]
