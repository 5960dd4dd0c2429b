"""What :func:`fflight.shade` returns: the clamped colours, and on request every term."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

__all__ = ["Terms", "ShadeResult"]


@dataclass(frozen=True)
class Terms:
    """Every term of the lighting equation, by the equation's names, for N vertices and the
    L *enabled* lights (``light_index[l]`` is light l's index in ``Lighting.lights``).

    Colours are RGB, float64, unclamped::

        c = e_cm + a_cm*a_cs + Σ_l (ambient[l] + diffuse[l] + specular[l])

    =============  ==========  ====================================================
    ``e_cm``       (N, 3)      material emission
    ``a_cm_a_cs``  (N, 3)      a_cm * a_cs, the scene ambient
    ``ambient``    (L, N, 3)   att_i · spot_i · a_cm*a_cli
    ``diffuse``    (L, N, 3)   att_i · spot_i · (n ⊙ VP_pli) · d_cm*d_cli
    ``specular``   (L, N, 3)   att_i · spot_i · f_i · (n ⊙ ĥ_i)^s_rm · s_cm*s_cli
    ``att``        (L, N)      att_i
    ``spot``       (L, N)      spot_i
    ``n_dot_VP``   (L, N)      n ⊙ VP_pli
    ``n_dot_h``    (L, N)      n ⊙ ĥ_i
    ``f``          (L, N)      f_i, 1.0 or 0.0
    ``spec``       (L, N)      f_i · (n ⊙ ĥ_i)^s_rm
    =============  ==========  ====================================================

    With ``specular_model == "phong"`` (not GL) ``n_dot_h`` holds R_i ⊙ VP_e instead.
    """

    e_cm: np.ndarray
    a_cm_a_cs: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    att: np.ndarray
    spot: np.ndarray
    n_dot_VP: np.ndarray
    n_dot_h: np.ndarray
    f: np.ndarray
    spec: np.ndarray
    light_index: tuple[int, ...]
    specular_model: str = "blinn"

    @property
    def unclamped(self) -> np.ndarray:
        """(N, 3) the sum of every colour term, before clamping."""
        return self.e_cm + self.a_cm_a_cs + (self.ambient + self.diffuse + self.specular).sum(axis=0)

    def __repr__(self) -> str:
        n = self.e_cm.shape[0]
        lines = [f"Terms(N={n}, lights={list(self.light_index)})"]
        if n == 1:
            fmt = lambda a: "(" + ", ".join(f"{x:.6f}" for x in np.ravel(a)) + ")"  # noqa: E731
            lines.append(f"  e_cm            = {fmt(self.e_cm[0])}")
            lines.append(f"  a_cm*a_cs       = {fmt(self.a_cm_a_cs[0])}")
            for l, i in enumerate(self.light_index):
                lines.append(f"  light {i}: att = {self.att[l, 0]:.6f}  spot = {self.spot[l, 0]:.6f}  "
                             f"n⊙VP = {self.n_dot_VP[l, 0]:.6f}  f = {self.f[l, 0]:g}  "
                             f"n⊙ĥ = {self.n_dot_h[l, 0]:.6f}")
                lines.append(f"    ambient  = {fmt(self.ambient[l, 0])}")
                lines.append(f"    diffuse  = {fmt(self.diffuse[l, 0])}")
                lines.append(f"    specular = {fmt(self.specular[l, 0])}")
            lines.append(f"  sum (unclamped) = {fmt(self.unclamped[0])}")
        else:
            for name in ("e_cm", "a_cm_a_cs", "ambient", "diffuse", "specular", "att", "spot",
                         "n_dot_VP", "n_dot_h", "f", "spec"):
                a = getattr(self, name)
                rng = f"[{a.min():.6g}, {a.max():.6g}]" if a.size else "[]"
                lines.append(f"  {name:<10} {str(a.shape):<14} {rng}")
        if self.specular_model == "phong":
            lines.append("  specular: Phong's (R_i ⊙ VP_e)^s_rm in place of n ⊙ ĥ_i — NOT GL")
        return "\n".join(lines)


@dataclass(frozen=True)
class ShadeResult:
    """The lit colours of N vertices.

    ``primary`` (N, 4) and ``secondary`` (N, 4) are clamped to [0, 1]; alpha is d_cm's
    alpha in ``primary`` and 0 in ``secondary``.  Under single_color the secondary is all
    zeros; under separate_specular_color it holds the specular sum.  ``terms`` is set when
    ``shade(…, terms=True)`` asked for it.
    """

    primary: np.ndarray
    secondary: np.ndarray
    terms: Optional[Terms] = None

    @property
    def color(self) -> np.ndarray:
        """(N, 4) primary + secondary RGB, clamped: the colour a fragment gets untextured."""
        c = self.primary.copy()
        c[:, :3] = np.minimum(c[:, :3] + self.secondary[:, :3], 1.0)
        return c

    def __repr__(self) -> str:
        n = self.primary.shape[0]
        if n <= 4:
            rows = "; ".join("(" + ", ".join(f"{x:.6f}" for x in row) + ")" for row in self.primary)
            srows = "; ".join("(" + ", ".join(f"{x:.6f}" for x in row) + ")" for row in self.secondary)
            text = f"ShadeResult(primary={rows}, secondary={srows})"
        else:
            text = f"ShadeResult(N={n}, dtype={self.primary.dtype})"
        if self.terms is not None:
            text += "\n" + repr(self.terms)
        return text
