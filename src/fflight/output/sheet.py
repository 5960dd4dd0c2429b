"""Labelled picture grids: the term sheet, side-by-side comparisons, the tutorial's strips.

Labels are drawn with Pillow's ImageFont in DejaVu Sans, the TrueType font matplotlib
bundles (found with ``matplotlib.font_manager.findfont``); it has ⊙, ĥ, ∗, · and Σ.  A
label is a small markup of the equation's symbols: ``_{…}`` is a subscript and ``^{…}`` a
superscript (they nest), so ``"(n⊙ĥ_{0})^{s_{rm}}"`` draws (n⊙ĥ₀) raised to s_rm.  Pixels
that no fragment covers are drawn over a grey checkerboard, as image editors show
transparency.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Optional

import numpy as np

__all__ = ["Tile", "font_path", "grid", "sheet_png", "checkerboard", "plain_label"]

BACKGROUND = (250, 250, 248)
INK = (25, 25, 30)
MUTED = (105, 105, 115)
NOT_GL = (176, 40, 30)


@functools.lru_cache(maxsize=1)
def font_path() -> str:
    """The path of DejaVu Sans (matplotlib's bundled TrueType font)."""
    from matplotlib import font_manager
    return font_manager.findfont("DejaVu Sans", fallback_to_default=True)


@functools.lru_cache(maxsize=64)
def _font(size: int):
    from PIL import ImageFont
    return ImageFont.truetype(font_path(), max(int(round(size)), 6))


def _parse(markup: str) -> list[tuple[str, int, int]]:
    """Split markup into runs ``(text, level, shift)``: level = nesting depth (smaller type),
    shift = −1 subscript, +1 superscript per level (summed)."""
    runs: list[tuple[str, int, int]] = []

    def walk(s: str, level: int, shift: int) -> None:
        buf, i = "", 0
        while i < len(s):
            c = s[i]
            if c in "_^" and i + 1 < len(s) and s[i + 1] == "{":
                depth, j = 1, i + 2
                while j < len(s) and depth:
                    depth += {"{": 1, "}": -1}.get(s[j], 0)
                    j += 1
                if buf:
                    runs.append((buf, level, shift))
                    buf = ""
                walk(s[i + 2:j - 1], level + 1, shift + (-1 if c == "_" else 1))
                i = j
                continue
            buf += c
            i += 1
        if buf:
            runs.append((buf, level, shift))

    walk(markup, 0, 0)
    return runs


def plain_label(markup: str) -> str:
    """The markup as plain text: ``_{cm}`` → ``_cm``, ``^{s_{rm}}`` → ``^s_rm``."""
    out = markup
    for a, b in (("_{", "_"), ("^{", "^"), ("}", "")):
        out = out.replace(a, b)
    return out


def _runs_width(markup: str, size: float) -> float:
    return sum(_font(max(size * 0.75 ** level, 8.0) if level else size).getlength(text)
               for text, level, _ in _parse(markup))


def _draw_markup(draw, x: float, baseline: float, markup: str, size: float, fill) -> float:
    """Draw ``markup`` with its baseline at ``baseline``; returns the x where it ends."""
    for text, level, shift in _parse(markup):
        s = max(size * 0.75 ** level, 8.0) if level else size
        # a subscript (shift < 0) goes down, a superscript up, by a share of the base size
        draw.text((x, baseline - shift * size * 0.3), text, font=_font(s), fill=fill, anchor="ls")
        x += _font(s).getlength(text)
    return x


def _fit(markup: str, width: float, size: float) -> float:
    """The largest type size ≤ ``size`` at which ``markup`` fits ``width`` pixels."""
    w = _runs_width(markup, size)
    return size if w <= width else max(size * width / w, 7.0)


def checkerboard(h: int, w: int, cell: int = 8, dark: float = 0.22, light: float = 0.32) -> np.ndarray:
    """(h, w, 3) float grey checkerboard, the mark of "no fragment here"."""
    yy, xx = np.mgrid[0:h, 0:w]
    on = ((yy // cell + xx // cell) % 2).astype(bool)
    return np.repeat(np.where(on, light, dark)[..., None], 3, axis=2)


@dataclass(frozen=True)
class Tile:
    """One picture of a grid: ``rgb`` (H, W, 3) float in [0, 1] (values outside clip),
    ``mask`` (H, W) bool, False where no fragment (drawn as a checkerboard), ``label``
    (markup), ``note`` a smaller second line, ``not_gl`` draws the label in red."""

    rgb: np.ndarray
    label: str
    mask: Optional[np.ndarray] = None
    note: str = ""
    not_gl: bool = False

    def pixels(self) -> np.ndarray:
        """(H, W, 3) uint8, the checkerboard where masked out."""
        rgb = np.nan_to_num(np.asarray(self.rgb, np.float64)[..., :3], nan=0.0)
        if self.mask is not None:
            h, w = rgb.shape[:2]
            rgb = np.where(self.mask[..., None], rgb, checkerboard(h, w, max(4, min(h, w) // 24)))
        return np.rint(np.clip(rgb, 0.0, 1.0) * 255.0).astype(np.uint8)


def grid(rows: Sequence[tuple[str, Sequence[Tile]]], *, title: str = "", subtitle: str = "",
         tile_width: Optional[int] = None, footer: str = ""):
    """A labelled grid as a PIL image.

    ``rows``: per row an optional header (markup, drawn above the row) and its tiles.
    Tiles are scaled to ``tile_width`` (default: their own width, at most 320 px) keeping
    their aspect ratio; every tile of the grid gets the same box.  ``img.info["boxes"]``
    lists each tile's (x, y, width, height), in order.
    """
    from PIL import Image, ImageDraw
    tiles = [t for _, ts in rows for t in ts]
    if not tiles:
        raise ValueError("grid: no tiles")
    h0, w0 = tiles[0].rgb.shape[:2]
    tw = int(tile_width or min(w0, 320))
    th = max(1, int(round(tw * h0 / w0)))
    size = float(np.clip(tw / 20.0, 9.0, 15.0))           # label type size
    pad = int(round(size * 0.7))
    label_h = int(round(size * 2.9))
    head_h = int(round(size * 1.9))
    cols = max(len(ts) for _, ts in rows)
    W = pad + cols * (tw + pad)
    title_h = int(round(size * 2.4)) if title else 0
    sub_h = int(round(size * 1.6)) if subtitle else 0
    foot_h = int(round(size * 1.8)) if footer else 0
    H = pad + title_h + sub_h + sum((head_h if head else 0) + th + label_h for head, _ in rows) + foot_h
    img = Image.new("RGB", (W, H), BACKGROUND)
    draw = ImageDraw.Draw(img)
    boxes = []
    y = pad
    if title:
        s = _fit(title, W - 2 * pad, size * 1.35)
        _draw_markup(draw, pad, y + s * 1.1, title, s, INK)
        y += title_h
    if subtitle:
        s = _fit(subtitle, W - 2 * pad, size)
        _draw_markup(draw, pad, y + s * 1.0, subtitle, s, MUTED)
        y += sub_h
    for head, ts in rows:
        if head:
            s = _fit(head, W - 2 * pad, size * 1.05)
            _draw_markup(draw, pad, y + s * 1.3, head, s, INK)
            y += head_h
        x = pad
        for t in ts:
            px = Image.fromarray(t.pixels(), "RGB")
            if px.size != (tw, th):
                px = px.resize((tw, th), Image.Resampling.BOX if px.width > tw else Image.Resampling.NEAREST)
            img.paste(px, (x, y))
            boxes.append((x, y, tw, th))
            s = _fit(t.label, tw, size)
            _draw_markup(draw, x, y + th + s * 1.25, t.label, s, NOT_GL if t.not_gl else INK)
            if t.note:
                ns = _fit(t.note, tw, size * 0.8)
                _draw_markup(draw, x, y + th + size * 1.25 + ns * 1.3, t.note, ns, MUTED)
            x += tw + pad
        y += th + label_h
    if footer:
        s = _fit(footer, W - 2 * pad, size * 0.85)
        _draw_markup(draw, pad, y + s * 1.0, footer, s, MUTED)
    img.info["boxes"] = boxes
    return img


def sheet_png(img) -> bytes:
    """PNG bytes of a PIL image."""
    import io
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    return buf.getvalue()
