"""The tutor's JSON API (mounted under ``/api``).

=========================  ====================================================================
``GET  /state``            the current scene: ``{"name", "scene"}`` (a complete format-1 document)
``PUT  /state``            ``{"scene"}``: check it and make it the current scene
``POST /validate``         ``{"scene"}`` → ``{"ok": true}`` or ``{"ok": false, "errors": [...]}``
``POST /program``          ``{"scene", "shading"?}`` → one generated GLSL ES 3.00 program per object
``POST /explain``          ``{"scene", "x", "y", "shading"?}`` → the pixel's colour, term by term
``POST /render``           ``{"scene", "shading"?}`` → ``fflight.render``'s PNG
``POST /import``           ``{"text"}`` (a scene TOML or JSON) → ``{"ok", "scene"}``
``POST /export``           ``{"scene"}`` → ``{"toml", "c"}``: the scene file and its GL calls in C
``GET  /presets``          the classic materials, as scene-format material tables
``GET  /meshes``           the built-ins (with their options) and the uploaded meshes
``POST /meshes/data``      ``{"mesh", "mesh_options"?}`` → the vertex arrays, base64 little-endian
``POST /meshes/upload``    a mesh file as ``application/octet-stream``, ``?filename=bunny.obj``
=========================  ====================================================================

Errors are ``{"ok": false, "errors": [{"message", "path", "value", "allowed", "file",
"gl_error"}]}``: 422 for a value fflight refuses (with GL's reason), 400 for a malformed
request, 413 for one that is too large, 415 for the wrong content type.
"""

from __future__ import annotations

import base64
import json
from typing import Any

import numpy as np
from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse, Response
from starlette.concurrency import run_in_threadpool

from ..errors import FflightError, SceneError
from ..scene import scene_to_toml
from ..scene.builtin import BUILTIN_OPTIONS
from ..scene.mesh import MESH_EXTENSIONS
from ..state.presets import preset_dict
from . import validation
from .workspace import MAX_MESH_BYTES, MAX_SCENE_BYTES, Workspace, error_dict

__all__ = ["router"]

router = APIRouter()
MAX_JSON_BYTES = 2 * MAX_SCENE_BYTES


class ApiError(Exception):
    def __init__(self, status: int, errors: list[dict]):
        self.status, self.errors = status, errors


def _fail(status: int, message: str, **kw) -> ApiError:
    return ApiError(status, [{"message": message, "path": kw.get("path", ""), "value": kw.get("value"),
                              "allowed": kw.get("allowed", ""), "file": None, "gl_error": None}])


def _error_response(e: ApiError) -> JSONResponse:
    return JSONResponse({"ok": False, "errors": e.errors}, status_code=e.status)


async def _body(request: Request, limit: int, content_types: tuple[str, ...]) -> bytes:
    ctype = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if ctype not in content_types:
        raise _fail(415, f"content type {ctype or '(none)'!r}; allowed: " + ", ".join(content_types))
    length = request.headers.get("content-length")
    if length is not None and length.isdigit() and int(length) > limit:
        raise _fail(413, f"the request is {length} bytes; allowed: at most {limit} bytes")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise _fail(413, f"the request is over {limit} bytes; allowed: at most {limit} bytes")
        chunks.append(chunk)
    return b"".join(chunks)


async def _json(request: Request, limit: int = MAX_JSON_BYTES) -> dict[str, Any]:
    raw = await _body(request, limit, ("application/json",))
    try:
        doc = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as e:
        raise _fail(400, f"the request is not valid JSON: {e}") from None
    if not isinstance(doc, dict):
        raise _fail(400, "the request must be a JSON object")
    return doc


def _ws(request: Request) -> Workspace:
    return request.app.state.workspace


def _scene(ws: Workspace, doc: dict):
    if "scene" not in doc:
        raise _fail(400, "the request needs a 'scene' (a format-1 scene document)", path="scene")
    try:
        return ws.parse(doc["scene"])
    except FflightError as e:
        raise ApiError(422, [error_dict(e)]) from None


def _shading(doc: dict):
    shading = doc.get("shading")
    if shading not in (None, "smooth", "flat", "phong"):
        raise ApiError(422, [error_dict(SceneError("shading", shading, "allowed values are 'smooth', 'flat', 'phong'"))])
    return shading


def _endpoint(fn):
    """Run ``fn(request)``; report ApiError and fflight's errors as the API's JSON errors."""
    async def wrapper(request: Request):
        try:
            return await fn(request)
        except ApiError as e:
            return _error_response(e)
        except FflightError as e:
            return _error_response(ApiError(422, [error_dict(e)]))
    wrapper.__name__ = fn.__name__
    wrapper.__doc__ = fn.__doc__
    return wrapper


@router.get("/state")
@_endpoint
async def get_state(request: Request):
    ws = _ws(request)
    return {"ok": True, "name": ws.name, "scene": ws.scene.to_dict()}


@router.put("/state")
@_endpoint
async def put_state(request: Request):
    ws = _ws(request)
    scene = _scene(ws, await _json(request))
    ws.set_scene(scene)
    return {"ok": True, "scene": scene.to_dict()}


@router.post("/validate")
@_endpoint
async def validate(request: Request):
    ws = _ws(request)
    doc = await _json(request)
    errors = validation.collect_errors(ws, doc.get("scene"))
    return {"ok": not errors, "errors": errors}


@router.post("/program")
@_endpoint
async def program(request: Request):
    ws = _ws(request)
    doc = await _json(request)
    scene, shading = _scene(ws, doc), _shading(doc)
    return await run_in_threadpool(_programs, ws, scene, shading)


def _programs(ws: Workspace, scene, shading):
    from ..glsl import generate
    shading = shading or scene.render.shading
    out = []
    enabled = [i for i, light in enumerate(scene.lights) if light.enabled]
    for k, obj in enumerate(scene.objects):
        p = generate(scene, shading=shading, version="300 es", object_index=k)
        out.append({"object": k, "mesh": obj.mesh, "mesh_options": dict(obj.mesh_options),
                    "vertex": p.vertex, "fragment": p.fragment, "uniforms": p.uniforms,
                    "uniform_types": {u.name: u.type for u in p.code.uniform_declarations},
                    "uses_color": p.key.uses_color, "key": p.key.describe()})
    r = scene.render
    return {"ok": True, "shading": shading, "width": r.width, "height": r.height,
            "background": [float(np.clip(c, 0, 1)) for c in r.background], "front_face": r.front_face,
            "cull_face": r.cull_face, "depth_test": r.depth_test, "enabled_lights": enabled,
            "programs": out}


@router.post("/explain")
@_endpoint
async def explain(request: Request):
    from .pixel import explain as explain_pixel
    ws = _ws(request)
    doc = await _json(request)
    scene, shading = _scene(ws, doc), _shading(doc)
    x, y = doc.get("x"), doc.get("y")
    if not all(isinstance(v, int) and not isinstance(v, bool) for v in (x, y)):
        raise _fail(400, "the request needs the pixel as integers 'x' and 'y' (from the top-left corner)",
                    path="x", value=[x, y])
    result = await run_in_threadpool(explain_pixel, ws, scene, x, y, shading)
    return {"ok": True, **result}


@router.post("/render")
@_endpoint
async def render_png(request: Request):
    ws = _ws(request)
    doc = await _json(request)
    scene, shading = _scene(ws, doc), _shading(doc)
    _frame, image = await run_in_threadpool(ws.frame, scene, shading)
    return Response(image.to_png(), media_type="image/png")


@router.post("/import")
@_endpoint
async def import_scene(request: Request):
    ws = _ws(request)
    doc = await _json(request, limit=MAX_SCENE_BYTES + 1024)
    text = doc.get("text")
    if not isinstance(text, str):
        raise _fail(400, "the request needs 'text': the scene file's contents", path="text")
    if len(text.encode("utf-8")) > MAX_SCENE_BYTES:
        raise _fail(413, f"the scene file is over {MAX_SCENE_BYTES} bytes; allowed: at most {MAX_SCENE_BYTES} bytes")
    file = str(doc.get("filename") or "<imported scene>")[:200]
    fmt = "json" if text.lstrip().startswith("{") else "toml"
    try:
        import tomllib
        raw = json.loads(text) if fmt == "json" else tomllib.loads(text)
    except (ValueError, RecursionError) as e:     # JSONDecodeError and TOMLDecodeError are ValueErrors
        raise SceneError("", None, "", file=file, detail=f"not valid {fmt.upper()}: {e}") from None
    try:
        scene = ws.parse(raw)                     # file meshes: only those the tutor holds
    except FflightError as e:
        raise e.with_file(file) from None
    return {"ok": True, "scene": scene.to_dict()}


@router.post("/export")
@_endpoint
async def export(request: Request):
    from .c_export import c_snippet
    ws = _ws(request)
    scene = _scene(ws, await _json(request))
    return {"ok": True, "toml": scene_to_toml(scene), "c": c_snippet(scene)}


@router.get("/presets")
async def presets():
    return {"ok": True, "presets": preset_dict()}


@router.get("/meshes")
async def meshes(request: Request):
    return {"ok": True, "builtin": BUILTIN_OPTIONS, "uploaded": _ws(request).mesh_names(),
            "extensions": list(MESH_EXTENSIONS), "max_bytes": MAX_MESH_BYTES}


def _b64(a: np.ndarray, dtype) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype=np.dtype(dtype).newbyteorder("<")).tobytes()).decode("ascii")


def _mesh_data(ws: Workspace, name, options):
    mesh = ws.mesh(name, options)
    p = np.asarray(mesh.positions)
    return {"ok": True, "mesh": name, "n_vertices": mesh.n_vertices, "n_faces": mesh.n_faces,
            "positions": _b64(p, np.float32), "normals": _b64(mesh.normals, np.float32),
            "faces": _b64(mesh.faces, np.uint32),
            "colors": None if mesh.colors is None else _b64(mesh.colors, np.float32),
            "bounds": [p.min(0).tolist(), p.max(0).tolist()] if len(p) else [[0, 0, 0], [0, 0, 0]]}


@router.post("/meshes/data")
@_endpoint
async def mesh_data(request: Request):
    doc = await _json(request)
    name, options = doc.get("mesh"), doc.get("mesh_options") or {}
    if not isinstance(name, str) or not isinstance(options, dict):
        raise _fail(400, "the request needs 'mesh' (a name) and optionally 'mesh_options' (a table)", path="mesh")
    return await run_in_threadpool(_mesh_data, _ws(request), name, options)


@router.post("/meshes/upload")
@_endpoint
async def upload_mesh(request: Request):
    ws = _ws(request)
    filename = request.query_params.get("filename", "")
    data = await _body(request, MAX_MESH_BYTES, ("application/octet-stream",))
    mesh = await run_in_threadpool(ws.add_mesh, filename, data)
    return {"ok": True, "name": mesh.name, "n_vertices": mesh.n_vertices, "n_faces": mesh.n_faces}
