r"""numba kernels of the lighting equation (private; the entry is
:func:`fflight.lighting._dispatch.shade_kernel`).

The kernel is a fast copy of :mod:`fflight.lighting.reference`; it evaluates, per vertex,

    c = e_cm + a_cm*a_cs
        + Σ_i att_i · spot_i · [ a_cm*a_cli + (n ⊙ VP_pli) · d_cm*d_cli
                                 + f_i · (n ⊙ ĥ_i)^s_rm · s_cm*s_cli ]

with the per-state values of :mod:`fflight.lighting.prepare` and the degenerate cases of
:mod:`fflight.lighting.degenerate` (normalize(0) = 0, att_i ≤ 1/DEN_MIN, 0⁰ = 1,
clamping maps NaN to 0).

Layout.  The vertices are cut into blocks of :data:`BLOCK`; ``prange`` runs over a few
tasks per thread, each owning one scratch row that holds its current block as a structure
of arrays (V/V.w, n, VP_e, the nine light sums ΣA, ΣD, ΣS and the current light's
intermediate values, each BLOCK long).  Per block the kernel loops over the lights, and
for each light over the block's vertices in three innermost loops (geometry; logarithms;
exponentials and sums) that are branch-free (selects, min/max) and touch one array at
constant offsets, so LLVM vectorises them with no alias checks: 16 float32 (8 float64)
lanes with AVX-512, asked for by :func:`_wide_vectors` since LLVM's tuning for these CPUs
otherwise stops at 256 bits.  Memory is O(N): the inputs, the two outputs and a few
kilobytes per task.

Powers.  This llvmlite has no SVML, so LLVM cannot vectorise ``pow``; in float32,
x^s = exp2(s·log2 x) with our own branch-free log2/exp2 (polynomials after Cephes, the
exponent taken and made by bit operations in :func:`_frexp32` / :func:`_exp2i32`),
and x = 0 handled exactly: 0⁰ = 1, 0^s = 0 for s > 0.  float64 uses ``x ** s`` (exact,
not vectorised).

Every function body is plain Python: with ``NUMBA_DISABLE_JIT=1`` the kernel runs as
Python (slowly), the bit helpers falling back to NumPy.
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, prange, types
from numba.extending import intrinsic, overload

from .degenerate import DEN_MIN
from .prepare import (F_CM_A, F_CM_D, F_CM_E, F_CM_S, F_LOCAL_VIEWER, F_SEPARATE, L_AMB, L_COS,
                      L_DIF, L_K0, L_K1, L_K2, L_POS, L_PX, L_PY, L_PZ, L_SEXP, L_SPC, L_SX, L_SY,
                      L_SZ, M_A, M_ACS, M_ALPHA, M_BASE, M_E, M_NSIGN, M_SRM)

__all__ = ["shade_blocks", "powz", "BLOCK", "FASTMATH"]

FASTMATH = {"contract", "arcp", "nsz", "reassoc", "afn"}
"""LLVM fast-math flags: no ``nnan``/``ninf``, which would let LLVM drop the selects
that map NaN to 0 and keep 0·∞ out."""

_JIT = {"fastmath": FASTMATH, "error_model": "numpy"}
"""Options of every kernel function: ``error_model="numpy"`` drops the ZeroDivisionError
checks (a division by zero never reaches a result: every one is guarded by a select)."""

BLOCK = 256
"""Vertices per block: the scratch of one task is 24·BLOCK values (24 KiB in float32)."""

TASKS_PER_THREAD = 8
"""Parallel tasks per thread, handed out one at a time (see _dispatch), for balance on a busy machine."""

# Scratch rows, each BLOCK long: V.xyz/V.w, ±n, VP_e, ΣA, ΣD, ΣS (RGB each).
_VX, _VY, _VZ, _NX, _NY, _NZ, _EX, _EY, _EZ = (k * BLOCK for k in range(9))
_AR, _AG, _AB, _DR, _DG, _DB, _SR, _SG, _SB = (k * BLOCK for k in range(9, 18))
# per light: att_i, x (the spot cosine), n ⊙ VP_pli, n ⊙ ĥ_i
_ATT, _X, _NDVP, _NDH = (k * BLOCK for k in range(18, 22))
# per light: the halves of the powers (see pow_log)
_T_SPOT, _T_SPEC = 22 * BLOCK, 23 * BLOCK
SCRATCH = 24 * BLOCK


# ---------------------------------------------------------------------------------------------
# float32 bit helpers: x = m · 2^e, and 2^k

def _frexp32(x):
    """(m, e) with x = m · 2^e, m in [1, 2), for a positive normal float32 x (both float32)."""
    m, e = np.frexp(np.float32(x))
    return np.float32(m * 2), np.float32(e - 1)


def _exp2i32(k):
    """2^k as float32 for an integral float32 k in [-126, 127]."""
    return np.float32(np.ldexp(np.float32(1), int(k)))


@intrinsic
def _frexp32_ir(typingctx, x):
    if x != types.float32:
        return None

    def codegen(context, builder, sig, args):
        i32 = ir.IntType(32)
        bits = builder.bitcast(args[0], i32)
        mbits = builder.or_(builder.and_(bits, ir.Constant(i32, 0x007FFFFF)), ir.Constant(i32, 0x3F800000))
        m = builder.bitcast(mbits, ir.FloatType())
        e = builder.sub(builder.lshr(bits, ir.Constant(i32, 23)), ir.Constant(i32, 127))
        e = builder.sitofp(e, ir.FloatType())
        return context.make_tuple(builder, sig.return_type, [m, e])

    return types.UniTuple(types.float32, 2)(types.float32), codegen


@intrinsic
def _exp2i32_ir(typingctx, k):
    if k != types.float32:
        return None

    def codegen(context, builder, sig, args):
        i32 = ir.IntType(32)
        e = builder.add(builder.fptosi(args[0], i32), ir.Constant(i32, 127))
        return builder.bitcast(builder.shl(e, ir.Constant(i32, 23)), ir.FloatType())

    return types.float32(types.float32), codegen


@overload(_frexp32, jit_options=_JIT)
def _frexp32_ov(x):
    if x == types.float32:
        return lambda x: _frexp32_ir(x)


@overload(_exp2i32, jit_options=_JIT)
def _exp2i32_ov(k):
    if k == types.float32:
        return lambda k: _exp2i32_ir(k)


def _wide_vectors():
    """Ask LLVM for 512-bit vectors in the calling function (a no-op in Python).

    LLVM's tuning for AVX-512 Intel CPUs prefers 256-bit vectors; this sets the calling
    function's ``"prefer-vector-width"="512"`` attribute, as clang's
    ``-mprefer-vector-width=512`` does.  Harmless on CPUs without AVX-512.
    """


@intrinsic
def _wide_vectors_ir(typingctx):
    def codegen(context, builder, sig, args):
        # llvmlite only lets known attribute names through .add(); this is a string attribute.
        # Should a later llvmlite store attributes otherwise, the kernel just stays at 256 bits.
        try:
            set.add(builder.function.attributes, '"prefer-vector-width"="512"')
        except TypeError:  # pragma: no cover
            pass
        return context.get_dummy_value()

    return types.none(), codegen


@overload(_wide_vectors, inline="always")
def _wide_vectors_ov():
    return lambda: _wide_vectors_ir()


# ---------------------------------------------------------------------------------------------
# x^s for x >= 0 with 0^0 = 1

_F0, _F1, _FHALF = np.float32(0.0), np.float32(1.0), np.float32(0.5)
_SQRT2 = np.float32(1.41421356)
_LOG2E = np.float32(1.44269504088896341)
_TINY = np.float32(2.0 ** -126)          # smallest normal float32
_TWO24, _F24 = np.float32(2.0 ** 24), np.float32(24.0)
_TMIN, _TMAX = np.float32(-126.0), np.float32(127.0)
# log(1+f) = f - f²/2 + f³·P(f) on f in [sqrt(1/2) - 1, sqrt(2) - 1], P of degree 6 fitted for
# relative error (1.4e-7 evaluated in float32; x^s needs about 1e-6, see _powf)
_LP0, _LP1, _LP2, _LP3, _LP4, _LP5, _LP6 = (np.float32(c) for c in (
    0.08699951778056768, -0.14266895955322553, 0.14914672349131575, -0.16577650795231424,
    0.1996307811109279, -0.25001335307294276, 0.33333910398114525))
# Cephes exp2f: 2^t = 1 + t·Q(t), t in [-1/2, 1/2]
_EQ0, _EQ1, _EQ2, _EQ3, _EQ4, _EQ5 = (np.float32(c) for c in (
    1.535336188319500e-4, 1.339887440266574e-3, 9.618437357674640e-3, 5.550332471162809e-2,
    2.402264791363012e-1, 6.931472028550421e-1))


@njit(cache=True, **_JIT)
def _log2f(x):
    """log2 x for x > 0 (float32, branch-free, relative error about 2e-7); denormals are scaled first."""
    small = x < _TINY
    x = x * _TWO24 if small else x
    m, e = _frexp32(x)
    e = e - _F24 if small else e
    big = m > _SQRT2
    m = m * _FHALF if big else m
    e = e + _F1 if big else e
    f = m - _F1
    z = f * f
    p = (((((_LP0 * f + _LP1) * f + _LP2) * f + _LP3) * f + _LP4) * f + _LP5) * f + _LP6
    ln = f - _FHALF * z + f * z * p          # log(1 + f)
    return ln * _LOG2E + e


@njit(cache=True, **_JIT)
def _exp2f(t):
    """2^t (float32, branch-free, about 2 ulp); 0 below 2^-126, at most 2^127.5."""
    under = t < _TMIN
    t = min(max(t, _TMIN), _TMAX)
    k = np.floor(t + _FHALF)
    r = t - k
    q = ((((_EQ0 * r + _EQ1) * r + _EQ2) * r + _EQ3) * r + _EQ4) * r + _EQ5
    y = (_F1 + r * q) * _exp2i32(k)
    return _F0 if under else y


@njit(cache=True, **_JIT)
def _powf(x, s):
    """x^s in float32 for x >= 0, s >= 0: exp2(s·log2 x); 0⁰ = 1 and 0^s = 0 for s > 0.

    An error ε relative in log2 x and in exp2 moves x^s by about x^s·(|t|·ln2·ε + ε),
    t = s·log2 x, and x^s·|t| ≤ 1/(e·ln 2): so ε ≈ 2e-7 gives x^s within about 3e-7
    (absolute, for x^s ≤ 1) for every s in [0, 128].  x^s = 1 exactly for s = 0 or x = 1.
    """
    pos = x > _F0
    y = _exp2f(s * _log2f(x if pos else _F1))
    zero_case = _F1 if s == _F0 else _F0
    return y if pos else zero_case


@njit(cache=True, **_JIT)
def _powf_log(x, s):
    """The first half of :func:`_powf`: s·log2 x (0 for x = 0)."""
    return s * _log2f(x if x > _F0 else _F1)


@njit(cache=True, **_JIT)
def _powf_exp(t, x, s):
    """The second half of :func:`_powf`: exp2(t), and the cases x = 0."""
    y = _exp2f(t)
    zero_case = _F1 if s == _F0 else _F0
    return y if x > _F0 else zero_case


def powz(x, s):
    """x^s for x >= 0, s >= 0, with 0⁰ = 1: fast in float32 (about 3e-7), exact in float64.

    ``powz(x, s) == pow_exp(pow_log(x, s), x, s)``: the two halves let a kernel run them
    in separate loops.
    """
    return pow_exp(pow_log(x, s), x, s)


def pow_log(x, s):
    """float32: s·log2 x (0 for x = 0); float64: x itself (nothing to do before ``x ** s``)."""
    if isinstance(x, np.float32):
        return _powf_log(x, s)
    return x


def pow_exp(t, x, s):
    """float32: exp2(t), 0⁰ = 1, 0^s = 0 for s > 0; float64: x ** s (t is x)."""
    if isinstance(x, np.float32):
        return _powf_exp(t, x, s)
    return x ** s


@overload(powz, jit_options=_JIT)
def _powz_ov(x, s):
    if x == types.float32:
        return lambda x, s: _powf(x, s)
    if x == types.float64:
        return lambda x, s: x ** s


@overload(pow_log, jit_options=_JIT)
def _pow_log_ov(x, s):
    if x == types.float32:
        return lambda x, s: _powf_log(x, s)
    if x == types.float64:
        return lambda x, s: x


@overload(pow_exp, jit_options=_JIT)
def _pow_exp_ov(t, x, s):
    if x == types.float32:
        return lambda t, x, s: _powf_exp(t, x, s)
    if x == types.float64:
        return lambda t, x, s: x ** s


# ---------------------------------------------------------------------------------------------
# the kernel

@njit(cache=True, **_JIT)
def _load_block(V, n, nsign, local_viewer, s):
    """Scratch ← V.xyz/V.w, nsign·n and VP_e of one block (V, n: the block's rows); zero the sums."""
    _wide_vectors()
    zero = s.dtype.type(0.0)
    one = s.dtype.type(1.0)
    m = V.shape[0]
    # flat views: LLVM vectorises the strided (de-interleaving) loads of 1-D arrays, not of 2-D
    vf = V.reshape(-1)
    nf = n.reshape(-1)
    if V.shape[1] == 4:
        for j in range(m):
            inv_w = one / vf[4 * j + 3]
            s[_VX + j] = vf[4 * j] * inv_w
            s[_VY + j] = vf[4 * j + 1] * inv_w
            s[_VZ + j] = vf[4 * j + 2] * inv_w
    else:
        for j in range(m):
            s[_VX + j] = vf[3 * j]
            s[_VY + j] = vf[3 * j + 1]
            s[_VZ + j] = vf[3 * j + 2]
    for j in range(m):
        s[_NX + j] = nsign * nf[3 * j]
        s[_NY + j] = nsign * nf[3 * j + 1]
        s[_NZ + j] = nsign * nf[3 * j + 2]
    if local_viewer:
        for j in range(m):
            # VP_e = normalize(−V): the eye sits at the eye-space origin
            x, y, z = s[_VX + j], s[_VY + j], s[_VZ + j]
            d = math.sqrt(x * x + y * y + z * z)
            inv = one / (d if d > zero else one)
            inv = inv if d > zero else zero
            s[_EX + j] = -x * inv
            s[_EY + j] = -y * inv
            s[_EZ + j] = -z * inv
    else:
        for j in range(m):
            s[_EX + j] = zero                 # VP_e = (0, 0, 1), the infinite viewer
            s[_EY + j] = zero
            s[_EZ + j] = one
    for j in range(9 * BLOCK):
        s[_AR + j] = zero


@njit(cache=True, **_JIT)
def _light_block(lp, s_rm, s, m):
    """Add light ``lp`` (a row of prepare.LIGHT_COLUMNS) to the sums of the block's m vertices.

    Branch-free; every value is in the working dtype.
    """
    _wide_vectors()
    zero = lp.dtype.type(0.0)
    one = lp.dtype.type(1.0)
    den_min = lp.dtype.type(DEN_MIN)
    px, py, pz, pos = lp[L_PX], lp[L_PY], lp[L_PZ], lp[L_POS]
    sx, sy, sz, s_rli, cos_c = lp[L_SX], lp[L_SY], lp[L_SZ], lp[L_SEXP], lp[L_COS]
    k0, k1, k2 = lp[L_K0], lp[L_K1], lp[L_K2]
    ar, ag, ab = lp[L_AMB], lp[L_AMB + 1], lp[L_AMB + 2]
    dr, dg, db = lp[L_DIF], lp[L_DIF + 1], lp[L_DIF + 2]
    sr, sg, sb = lp[L_SPC], lp[L_SPC + 1], lp[L_SPC + 2]
    # Three loops, not one (geometry, logarithms, exponentials and sums): each has a shorter
    # chain of dependent operations, so the CPU overlaps more iterations.
    for j in range(m):
        # VP_pli = normalize(P_pli − V) (positional) or normalize(P_pli.xyz) (directional)
        vpx = px - pos * s[_VX + j]
        vpy = py - pos * s[_VY + j]
        vpz = pz - pos * s[_VZ + j]
        dd = vpx * vpx + vpy * vpy + vpz * vpz
        lit = dd > zero                       # normalize(0) = 0
        inv = one / math.sqrt(dd if lit else one)
        d = dd * inv                          # |VP|, 0 when VP = 0
        inv = inv if lit else zero
        vpx, vpy, vpz = vpx * inv, vpy * inv, vpz * inv
        # att_i = 1 / max(k0 + k1·d + k2·d², DEN_MIN)   (k = (1, 0, 0) when directional)
        att = one / max(k0 + k1 * d + k2 * dd, den_min)
        # spot_i = x^s_rli if x >= cos(c_rli) else 0,  x = (−VP_pli) ⊙ ŝ_dli
        x = -(vpx * sx + vpy * sy + vpz * sz)
        x = x if x > zero else zero
        # n ⊙ VP_pli
        nx, ny, nz = s[_NX + j], s[_NY + j], s[_NZ + j]
        n_dot_VP = nx * vpx + ny * vpy + nz * vpz
        n_dot_VP = n_dot_VP if n_dot_VP > zero else zero
        # n ⊙ ĥ_i, ĥ_i = normalize(VP_pli + VP_e)
        hx = vpx + s[_EX + j]
        hy = vpy + s[_EY + j]
        hz = vpz + s[_EZ + j]
        hh = hx * hx + hy * hy + hz * hz
        h_ok = hh > zero                      # ĥ_i = 0 when VP_pli = −VP_e
        n_dot_h = (nx * hx + ny * hy + nz * hz) / math.sqrt(hh if h_ok else one)
        n_dot_h = n_dot_h if (h_ok and n_dot_h > zero) else zero
        s[_ATT + j] = att
        s[_X + j] = x
        s[_NDVP + j] = n_dot_VP
        s[_NDH + j] = n_dot_h
    for j in range(m):
        s[_T_SPOT + j] = pow_log(s[_X + j], s_rli)
        s[_T_SPEC + j] = pow_log(s[_NDH + j], s_rm)
    for j in range(m):
        # spot_i = x^s_rli if x >= cos(c_rli) else 0;  f_i · (n ⊙ ĥ_i)^s_rm
        x = s[_X + j]
        n_dot_VP = s[_NDVP + j]
        spot = pow_exp(s[_T_SPOT + j], x, s_rli)
        spot = spot if x >= cos_c else zero
        f = one if n_dot_VP > zero else zero
        spec = f * pow_exp(s[_T_SPEC + j], s[_NDH + j], s_rm)
        # the sums, each multiplied by the material (or the vertex colour) at the end
        w = s[_ATT + j] * spot
        wd = w * n_dot_VP
        ws = w * spec
        s[_AR + j] += w * ar
        s[_AG + j] += w * ag
        s[_AB + j] += w * ab
        s[_DR + j] += wd * dr
        s[_DG + j] += wd * dg
        s[_DB + j] += wd * db
        s[_SR + j] += ws * sr
        s[_SG + j] += ws * sg
        s[_SB + j] += ws * sb


@njit(cache=True, **_JIT)
def _clamp01(c, zero, one):
    """Clamp to [0, 1], NaN → 0."""
    c = c if c > zero else zero
    return c if c < one else one


@njit(cache=True, **_JIT)
def _store_block(C, mat, flags, s, primary, secondary):
    """primary, secondary ← one block's colours (C and the outputs: the block's rows).

    c = base + ΣA + ΣD and s = ΣS, with the light columns premultiplied by the material;
    under GL_COLOR_MATERIAL the sums of the replaced colours are multiplied by the
    vertex colour here (and base = e_cm + a_cm*a_cs is made per vertex if needed).
    """
    _wide_vectors()
    zero = s.dtype.type(0.0)
    one = s.dtype.type(1.0)
    m = primary.shape[0]
    separate = flags[F_SEPARATE] != 0
    cm_e, cm_a, cm_d, cm_s = flags[F_CM_E] != 0, flags[F_CM_A] != 0, flags[F_CM_D] != 0, flags[F_CM_S] != 0
    if not (cm_e or cm_a or cm_d or cm_s):
        br, bg, bb = mat[M_BASE], mat[M_BASE + 1], mat[M_BASE + 2]
        alpha = _clamp01(mat[M_ALPHA], zero, one)
        pf = primary.reshape(-1)              # flat views, for vectorised interleaving stores
        sf = secondary.reshape(-1)
        for j in range(m):
            sr, sg, sb = s[_SR + j], s[_SG + j], s[_SB + j]
            # single colour: the specular sum joins the primary colour, the secondary is 0
            pr = s[_AR + j] + s[_DR + j] + (zero if separate else sr)
            pg = s[_AG + j] + s[_DG + j] + (zero if separate else sg)
            pb = s[_AB + j] + s[_DB + j] + (zero if separate else sb)
            pf[4 * j] = _clamp01(br + pr, zero, one)
            pf[4 * j + 1] = _clamp01(bg + pg, zero, one)
            pf[4 * j + 2] = _clamp01(bb + pb, zero, one)
            pf[4 * j + 3] = alpha
            sf[4 * j] = _clamp01(sr if separate else zero, zero, one)
            sf[4 * j + 1] = _clamp01(sg if separate else zero, zero, one)
            sf[4 * j + 2] = _clamp01(sb if separate else zero, zero, one)
            sf[4 * j + 3] = zero
        return
    for j in range(m):
        for k in range(3):
            vc = C[j, k]
            e = vc if cm_e else mat[M_E + k]
            a = vc if cm_a else mat[M_A + k]
            base = e + a * mat[M_ACS + k]
            c = (base + (vc if cm_a else one) * s[_AR + k * BLOCK + j]
                 + (vc if cm_d else one) * s[_DR + k * BLOCK + j])
            spec = (vc if cm_s else one) * s[_SR + k * BLOCK + j]
            if separate:
                primary[j, k] = _clamp01(c, zero, one)
                secondary[j, k] = _clamp01(spec, zero, one)
            else:
                primary[j, k] = _clamp01(c + spec, zero, one)
                secondary[j, k] = zero
        primary[j, 3] = _clamp01(C[j, 3] if cm_d else mat[M_ALPHA], zero, one)
        secondary[j, 3] = zero


@njit(cache=True, parallel=True, **_JIT)
def shade_blocks(V, n, C, lights, mat, flags, primary, secondary, ntasks):
    """Light N vertices into ``primary`` and ``secondary`` (N, 4), in V's dtype.

    V (N, 3|4) eye positions, n (N, 3) eye normals, C (N, 4) vertex colours (any shape when
    no colour material applies), ``lights``, ``mat``, ``flags`` from
    :func:`fflight.lighting.prepare.prepare`.  All arrays C-contiguous, one float dtype.
    ``ntasks``: how many parallel tasks to cut the blocks into (a few per thread).
    """
    N = V.shape[0]
    nblocks = (N + BLOCK - 1) // BLOCK
    ntasks = max(1, min(nblocks, ntasks))
    scratch = np.empty((ntasks, SCRATCH), dtype=V.dtype)
    local_viewer = flags[F_LOCAL_VIEWER] != 0
    cm = flags[F_CM_E] != 0 or flags[F_CM_A] != 0 or flags[F_CM_D] != 0 or flags[F_CM_S] != 0
    s_rm = mat[M_SRM]
    nsign = mat[M_NSIGN]
    for t in prange(ntasks):
        s = scratch[t]
        for b in range(t * nblocks // ntasks, (t + 1) * nblocks // ntasks):
            i0 = b * BLOCK
            i1 = min(N, i0 + BLOCK)
            m = i1 - i0
            _load_block(V[i0:i1], n[i0:i1], nsign, local_viewer, s)
            for l in range(lights.shape[0]):
                _light_block(lights[l], s_rm, s, m)
            _store_block(C[i0:i1] if cm else C, mat, flags, s, primary[i0:i1], secondary[i0:i1])
