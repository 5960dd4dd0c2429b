"""The scene the tutor opens with when it is given none: one teapot, one light, every term visible.

GL's initial material (ambient 0.2, diffuse 0.8) with a grey specular highlight, lit by
GL_LIGHT0 as a white positional light up and to the left of the eye.  The teapot is not
scaled: without GL_NORMALIZE a glScale would change the normals' length, and with it the
highlight (a lesson the tutor lets the user find by adding one).
"""

from __future__ import annotations

from ..scene import Scene, parse_scene

__all__ = ["DEFAULT_SCENE_TOML", "default_scene"]

DEFAULT_SCENE_TOML = """\
format = 1

[render]
width = 480
height = 360
background = [0.08, 0.09, 0.11, 1]
shading = "smooth"

[camera]
fovy = 40.0
near = 0.5
far = 30.0
eye = [0.0, 0.9, 2.7]
center = [0.0, 0.0, 0.0]

[light_model]
ambient = [0.2, 0.2, 0.2, 1]

[[lights]]
position = [-2.0, 3.0, 4.0, 1.0]
diffuse = [1, 1, 1, 1]
specular = [1, 1, 1, 1]

[[objects]]
mesh = "teapot"
transform = [{ translate = [-0.06, -0.02, 0] }, { rotate = [-30, 0, 1, 0] }]
[objects.material]
ambient = [0.2, 0.2, 0.2, 1]
diffuse = [0.8, 0.8, 0.8, 1]
specular = [0.6, 0.6, 0.6, 1]
shininess = 32.0
"""


def default_scene() -> Scene:
    return parse_scene(DEFAULT_SCENE_TOML, file="<tutor scene>", name="tutor")
