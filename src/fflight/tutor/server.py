"""``fflight tutor``: the tutor's web server (uvicorn), bound to 127.0.0.1 unless told otherwise."""

from __future__ import annotations

import socket
import sys
from pathlib import Path
from typing import Optional

from ..scene import Scene, load_scene
from .workspace import Workspace

__all__ = ["make_workspace", "serve", "url_for", "LiveServer"]

LOOPBACK = ("127.0.0.1", "localhost", "::1")


def make_workspace(scene_path: Optional[str | Path] = None) -> Workspace:
    """The workspace of a scene file (its mesh files read now, once) or of the tutor's scene."""
    from ..render.geometry import object_mesh
    from ..scene.builtin import BUILTIN_MESHES
    from .default_scene import default_scene
    if scene_path is None:
        return Workspace(default_scene())
    scene: Scene = load_scene(scene_path)
    meshes = {}
    for k, obj in enumerate(scene.objects):
        if obj.mesh not in BUILTIN_MESHES and obj.mesh not in meshes:
            try:
                meshes[obj.mesh] = object_mesh(obj, scene.base_dir)
            except Exception as e:
                if hasattr(e, "with_prefix"):
                    raise e.with_prefix(f"objects[{k}]") from None
                raise
    return Workspace(scene, meshes)


def url_for(host: str, port: int) -> str:
    shown = "127.0.0.1" if host in ("0.0.0.0", "") else host
    return f"http://[{shown}]:{port}/" if ":" in shown else f"http://{shown}:{port}/"


def serve(scene_path: Optional[str] = None, *, host: str = "127.0.0.1", port: int = 8000,
          open_browser: bool = False, log_level: str = "warning") -> int:
    """Run the tutor until Ctrl-C.  Prints the URL once the socket is bound."""
    import uvicorn

    from .app import create_app
    workspace = make_workspace(scene_path)
    allowed = LOOPBACK + (host,) if host not in ("0.0.0.0", "::", "") else None
    app = create_app(workspace, allowed_hosts=allowed)
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as e:
        sock.close()
        raise OSError(f"cannot listen on {host}:{port}: {e.strerror}") from None
    port = sock.getsockname()[1]
    url = url_for(host, port)
    print(f"fflight tutor: {url}  (Ctrl-C stops it)", flush=True)
    if host not in LOOPBACK:
        print("fflight tutor: warning: listening beyond this machine; anyone who can reach "
              f"{host}:{port} can use the tutor", file=sys.stderr, flush=True)
    if open_browser:
        import webbrowser
        webbrowser.open(url)
    config = uvicorn.Config(app, log_level=log_level, lifespan="off", timeout_graceful_shutdown=2)
    server = uvicorn.Server(config)
    try:
        server.run(sockets=[sock])      # Ctrl-C: uvicorn shuts down, then re-raises the signal
    except KeyboardInterrupt:
        pass
    finally:
        sock.close()
        workspace.close()
    print("fflight tutor: stopped", flush=True)
    return 0


class LiveServer:
    """The tutor's server in a background thread, on an ephemeral loopback port by default
    (for notebooks and tests)::

        with LiveServer() as live:
            print(live.url)          # http://127.0.0.1:PORT
    """

    def __init__(self, workspace: Optional[Workspace] = None, *, host: str = "127.0.0.1", port: int = 0):
        import threading
        import time

        import uvicorn

        from .app import create_app
        self.workspace = workspace if workspace is not None else make_workspace()
        self.sock = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET, socket.SOCK_STREAM)
        self.sock.bind((host, port))
        self.port = self.sock.getsockname()[1]
        self.url = url_for(host, self.port).rstrip("/")
        app = create_app(self.workspace, allowed_hosts=LOOPBACK + (host,))
        self.server = uvicorn.Server(uvicorn.Config(app, log_level="error", lifespan="off", timeout_graceful_shutdown=2))
        self.thread = threading.Thread(target=self.server.run, kwargs={"sockets": [self.sock]}, daemon=True,
                                       name="fflight-tutor")
        self.thread.start()
        deadline = time.monotonic() + 30
        while not self.server.started:
            if not self.thread.is_alive() or time.monotonic() > deadline:
                raise RuntimeError("the tutor's server did not start")
            time.sleep(0.01)

    def close(self) -> None:
        self.server.should_exit = True
        self.thread.join(10)
        self.sock.close()
        self.workspace.close()

    def __enter__(self) -> "LiveServer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
