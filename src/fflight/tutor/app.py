"""The tutor's web application: its own static files, its JSON API, nothing else.

* Static files are served from a fixed name map (:data:`STATIC`), read from the package data
  once when the app is made.  A request names a *key* of that map, never a path: anything
  else — ``/static/../../etc/passwd`` in any encoding included — is a 404, and no file is
  opened for it.
* The API is in :mod:`.api`.  Requests that change or compute things must be JSON (or a
  mesh file as ``application/octet-stream``), which a page of another origin cannot send
  without a CORS preflight, which this server does not answer; a request that carries an
  ``Origin`` other than the tutor's own is refused.  The ``Host`` header must be one the
  server was started for (a DNS-rebinding guard).
"""

from __future__ import annotations

from importlib import resources
from typing import Iterable, Optional

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response

from .workspace import Workspace

__all__ = ["create_app", "STATIC"]

STATIC: dict[str, str] = {
    "index.html": "text/html; charset=utf-8",
    "css/tutor.css": "text/css; charset=utf-8",
    "js/main.js": "text/javascript; charset=utf-8",
    "js/api.js": "text/javascript; charset=utf-8",
    "js/model.js": "text/javascript; charset=utf-8",
    "js/rules.js": "text/javascript; charset=utf-8",
    "js/numbers.js": "text/javascript; charset=utf-8",
    "js/calls.js": "text/javascript; charset=utf-8",
    "js/blocks.js": "text/javascript; charset=utf-8",
    "js/dom.js": "text/javascript; charset=utf-8",
    "js/screen.js": "text/javascript; charset=utf-8",
    "js/terms.js": "text/javascript; charset=utf-8",
    "js/mat.js": "text/javascript; charset=utf-8",
    "js/world.js": "text/javascript; charset=utf-8",
    "js/explain.js": "text/javascript; charset=utf-8",
    "js/files.js": "text/javascript; charset=utf-8",
}
"""URL name (under ``/static/``) → content type: every file the tutor serves."""

_CSP = ("default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
        "connect-src 'self'; font-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'")
_HEADERS = {"X-Content-Type-Options": "nosniff", "Referrer-Policy": "no-referrer",
            "Content-Security-Policy": _CSP, "Cache-Control": "no-store"}


def _load_static() -> dict[str, bytes]:
    root = resources.files("fflight.tutor").joinpath("static")
    out = {}
    for name in STATIC:
        node = root
        for part in name.split("/"):
            node = node.joinpath(part)
        out[name] = node.read_bytes()
    return out


def _not_found() -> JSONResponse:
    return JSONResponse({"ok": False, "errors": [{"message": "not found", "path": "", "value": None,
                                                  "allowed": "", "file": None, "gl_error": None}]},
                        status_code=404, headers=_HEADERS)


def create_app(workspace: Workspace, *, allowed_hosts: Optional[Iterable[str]] = ("127.0.0.1", "localhost", "::1"),
               ) -> FastAPI:
    """The tutor app over ``workspace``.  ``allowed_hosts`` are the host names the ``Host``
    header may carry (any port); None accepts every host (a server bound to all interfaces)."""
    from .api import router
    files = _load_static()
    hosts = None if allowed_hosts is None else {h.lower().strip("[]") for h in allowed_hosts}
    app = FastAPI(title="fflight tutor", docs_url=None, redoc_url=None, openapi_url=None)
    app.state.workspace = workspace

    @app.middleware("http")
    async def guard(request: Request, call_next):
        host = request.headers.get("host", "")
        name = host.rsplit(":", 1)[0] if not host.startswith("[") else host[1:].split("]")[0]
        if hosts is not None and name.lower() not in hosts:
            return JSONResponse({"ok": False, "errors": [{"message": f"unexpected Host header {host!r}"}]},
                                status_code=421, headers=_HEADERS)
        origin = request.headers.get("origin")
        if origin is not None and request.method not in ("GET", "HEAD"):
            own = f"{request.url.scheme}://{host}"
            if origin.lower() != own.lower():
                return JSONResponse({"ok": False, "errors": [{"message": f"cross-origin request from {origin} refused"}]},
                                    status_code=403, headers=_HEADERS)
        response = await call_next(request)
        for k, v in _HEADERS.items():
            response.headers.setdefault(k, v)
        return response

    @app.get("/")
    async def index():
        return Response(files["index.html"], media_type=STATIC["index.html"])

    @app.get("/static/{name:path}")
    async def static(name: str):
        # `name` is only ever a key into the fixed map; no file is opened here.
        if name not in files:
            return _not_found()
        return Response(files[name], media_type=STATIC[name])

    app.include_router(router, prefix="/api")

    @app.exception_handler(404)
    async def not_found(_request, _exc):
        return _not_found()

    return app
