"""What every explanation shares: text, rich and HTML renderings of its ``sections()``."""

from __future__ import annotations

__all__ = ["Report"]


class Report:
    """Mixin: ``sections()`` (from :mod:`.report`) gives plain text, rich tables and HTML."""

    def sections(self):  # pragma: no cover - each explanation defines it
        raise NotImplementedError

    def to_text(self) -> str:
        from .report import to_text
        return to_text(self.sections())

    def __str__(self) -> str:
        return self.to_text()

    def __rich_console__(self, console, options):
        from .report import rich_renderables
        yield from rich_renderables(self.sections())

    def _repr_html_(self) -> str:
        from .report import to_html
        return to_html(self.sections())
