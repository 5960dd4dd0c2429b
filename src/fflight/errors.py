"""The errors fflight raises for bad input.

Every error names *where* (a field path such as ``lights[2].spot_cutoff``, and for scene
files the file), *what* (the value), and *what is allowed*.  All are ``ValueError``s, so
callers that already catch ``ValueError`` keep working.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = ["FflightError", "LightingError", "SceneError", "MeshError", "did_you_mean"]


class FflightError(ValueError):
    """Base class of fflight's input errors.

    Attributes
    ----------
    path : str
        The key path of the offending value, e.g. ``lights[2].spot_cutoff`` ('' for the
        whole document).
    value : object
        The offending value (``None`` when a key is missing or unknown).
    allowed : str
        What would have been accepted, in words.
    file : str or None
        The file the value came from, when it came from a file.
    """

    def __init__(self, path: str, value: object, allowed: str, *, file: str | None = None,
                 detail: str | None = None):
        self.path = path
        self.value = value
        self.allowed = allowed
        self.file = file
        self.detail = detail
        super().__init__(self._message())

    def _message(self) -> str:
        where = f"{self.file}: " if self.file else ""
        if self.detail is not None:
            return f"{where}{self.path}: {self.detail}" if self.path else f"{where}{self.detail}"
        head = f"{where}{self.path} = {self.value!r}" if self.path else f"{where}{self.value!r}"
        return f"{head}: {self.allowed}"

    def __str__(self) -> str:  # the message tracks later changes of path/file
        return self._message()

    def with_prefix(self, prefix: str) -> "FflightError":
        """Return this error with ``prefix`` put in front of its path (in place)."""
        if prefix:
            if not self.path:
                self.path = prefix
            elif self.path.startswith("["):
                self.path = prefix + self.path
            else:
                self.path = f"{prefix}.{self.path}"
        return self

    def with_file(self, file: str) -> "FflightError":
        """Return this error with the file it came from recorded (in place)."""
        self.file = str(file)
        return self


class LightingError(FflightError):
    """A lighting parameter GL would refuse (with GL_INVALID_VALUE) or a malformed one."""


class SceneError(FflightError):
    """A scene document that does not follow the scene format."""


class MeshError(SceneError):
    """A mesh that cannot be used: missing, unparseable, out-of-range indices, NaN, no faces."""


def did_you_mean(key: str, choices: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the closest of ``choices``, or ``""``."""
    choices = list(choices)
    close = difflib.get_close_matches(key, choices, n=1, cutoff=0.6)
    if not close and len(key) >= 3:  # a prefix or a part: "separate" -> "separate_specular_color"
        close = [c for c in choices if key.lower() in c.lower()][:1]
    return f" (did you mean {close[0]!r}?)" if close else ""
