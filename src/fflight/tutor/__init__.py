"""The tutor: an interactive lights-and-materials page (``fflight tutor``).

A local web server (FastAPI on uvicorn, 127.0.0.1 by default) serves one page, its own
JS and CSS (no CDN, nothing fetched from elsewhere) and a JSON API over fflight:

* the screen view draws the scene live with WebGL2 and the GLSL ES 3.00 that
  :func:`fflight.glsl.generate` writes for it (smooth, flat, phong);
* the state pane shows the scene as a GL program's calls, every number draggable and
  typeable, checked as GL checks it;
* the world view shows the camera, the lights and their spot cones;
* clicking a pixel explains its colour term by term, from the server.

:func:`create_app` makes the app over a :class:`Workspace`; :func:`serve` runs it until
Ctrl-C, :class:`LiveServer` in a background thread.
"""

from .app import STATIC, create_app
from .server import LiveServer, make_workspace, serve
from .workspace import Workspace

__all__ = ["create_app", "serve", "LiveServer", "make_workspace", "Workspace", "STATIC"]
