"""Loading PyOpenGL on OSMesa, lazily, and the one OSMesa context of the process.

Nothing here imports OpenGL at module import time: :func:`load` does, the first time it is
called, after setting ``PYOPENGL_PLATFORM=osmesa`` when the variable is unset (PyOpenGL
reads it once, when ``OpenGL`` is first imported).  The result, or the reason it failed,
is cached for the life of the process.
"""

from __future__ import annotations

import os
import sys
from types import SimpleNamespace
from typing import Optional

__all__ = ["MesaUnavailable", "load", "load_error", "shared_context"]


class MesaUnavailable(RuntimeError):
    """PyOpenGL or OSMesa cannot be used in this process; the message says why."""


_gl: Optional[SimpleNamespace] = None
_error: Optional[str] = None
_context = None


def _import() -> SimpleNamespace:
    platform = os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    if platform != "osmesa":
        raise MesaUnavailable(f"PYOPENGL_PLATFORM={platform!r}; the Mesa oracle needs 'osmesa' "
                              "(set it, or leave it unset, before OpenGL is first imported)")
    if "OpenGL" in sys.modules:
        loaded = getattr(sys.modules["OpenGL"], "platform", None)
        name = type(getattr(loaded, "PLATFORM", None)).__name__
        if loaded is not None and "OSMesa" not in name:
            raise MesaUnavailable(f"OpenGL was already imported with platform {name}, not OSMesa")
    try:
        from OpenGL import GL, arrays, osmesa
        from OpenGL.raw.GL.VERSION import GL_1_0 as raw10, GL_1_1 as raw11
    except ImportError as e:
        raise MesaUnavailable(f"PyOpenGL is not installed ({e}); pip install PyOpenGL") from None
    except Exception as e:  # noqa: BLE001 - e.g. libOSMesa.so missing: PyOpenGL raises various errors
        raise MesaUnavailable(f"PyOpenGL cannot load OSMesa: {type(e).__name__}: {e} "
                              "(Debian/Ubuntu: apt-get install libosmesa6)") from None
    # PyOpenGL's wrapped glRenderMode is broken (it tries to read the feedback buffer
    # itself); the raw entry point returns the count, as C does.
    return SimpleNamespace(GL=GL, arrays=arrays, osmesa=osmesa, raw10=raw10, raw11=raw11)


def load() -> SimpleNamespace:
    """The OpenGL modules (``GL``, ``osmesa``, ``arrays``, raw ``raw10``/``raw11``).

    Raises :class:`MesaUnavailable` with the reason, every time, once loading failed.
    """
    global _gl, _error
    if _gl is not None:
        return _gl
    if _error is not None:
        raise MesaUnavailable(_error)
    try:
        _gl = _import()
    except MesaUnavailable as e:
        _error = str(e)
        raise
    return _gl


def shared_context():
    """The process's OSMesa context (RGBA, 24-bit depth), created on first use."""
    global _context, _error
    if _context is not None:
        return _context
    gl = load()
    try:
        ctx = gl.osmesa.OSMesaCreateContextExt(gl.osmesa.OSMESA_RGBA, 24, 0, 0, None)
    except Exception as e:  # noqa: BLE001
        _error = f"OSMesaCreateContextExt failed: {type(e).__name__}: {e}"
        raise MesaUnavailable(_error) from None
    if not ctx:
        _error = "OSMesaCreateContextExt returned no context"
        raise MesaUnavailable(_error)
    _context = ctx
    return ctx


def load_error() -> Optional[str]:
    """Why Mesa cannot be used, or ``None`` when a context can be made."""
    try:
        shared_context()
    except MesaUnavailable as e:
        return str(e)
    return None
