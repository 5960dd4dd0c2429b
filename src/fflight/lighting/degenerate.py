"""How fflight defines the equation where the geometry degenerates.

The specification divides by lengths that can be zero.  fflight defines each case so
that finite input never yields NaN, and the reference and the kernels share the rules:

* **normalize(0) = 0.**  A zero normal, a zero spot direction, a vertex exactly on a
  positional light (VP_pli = 0) and a zero half vector (VP_pli = −VP_e, the light straight
  behind the vertex as seen from the eye) all give the zero vector.  Then every dot
  product with it is 0: n ⊙ VP_pli = 0 (so f_i = 0: no diffuse, no specular), n ⊙ ĥ_i = 0
  (so the specular factor is 0^s_rm: 1 when s_rm = 0, else 0), and x = 0 in the spot test.
* **att_i = 1 / max(k_0 + k_1·d + k_2·d², DEN_MIN).**  The denominator is 0 only when all
  the factors that matter are 0 (k_0 = 0 and d = 0, or k = (0, 0, 0)); GL would give
  1/0 = ∞.  fflight caps att_i at 1/DEN_MIN, a very bright but finite light, which clamps
  to the light's colour sign.
* **cos(c_rli)** is exact at c_rli = 0 and 90 (1 and 0), so a vertex on the cone's
  boundary plane is inside in float32 and float64 alike.
* **Clamping** maps NaN (reachable only by overflow of absurdly large colours) to 0.
"""

from __future__ import annotations

import math

import numpy as np

from .._math import normalize

__all__ = ["DEN_MIN", "normalize", "cos_cutoff", "clamp01"]

DEN_MIN = 2.0 ** -60
"""Smallest attenuation denominator; att_i <= 2^60 (finite in float32 too)."""


def cos_cutoff(c_rli: float) -> float:
    """cos(c_rli) for a cutoff in degrees, exact at 0 and 90."""
    if c_rli == 90.0:
        return 0.0
    if c_rli == 0.0:
        return 1.0
    return math.cos(math.radians(c_rli))


def clamp01(c: np.ndarray) -> np.ndarray:
    """Clamp to [0, 1]; NaN becomes 0."""
    return np.nan_to_num(np.clip(c, 0.0, 1.0), nan=0.0)
