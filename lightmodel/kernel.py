"""A compiled kernel for :func:`lightmodel.shade` (numba): the model fused per point.

Defines
-------
available
    Whether the kernel can be used here (numba installed, the ``fast`` extra).
pack
    The per-light constants of a :class:`~lightmodel.plan.LightPlan` as flat arrays (one row per
    light with a term, and the hemisphere lights'), for the kernel.
evaluate
    One chunk of points through the kernel, into an output block.
to_bytes
    ``rint(clip(a + b, 0, 1)·255)`` into 8-bit colours, in one pass when numba is there.

The NumPy code in :mod:`lightmodel.model` is the definition; this is a second
implementation of the same formula, written point by point so nothing leaves
the registers: no (k, 3, m) temporaries, no second pass over memory. It mirrors
:mod:`lightmodel.safemath` term by term:

* unit vectors by ``1/sqrt(|v|²)`` while ``|v|²`` is safely inside the
  dtype's range, otherwise by first dividing by the largest component; a zero
  vector stays zero (zero normal: ambient only; light on the point: no diffuse
  or specular; eye on the point: V = 0, so V·R = 0);
* the specular factor as ``exp(ns·log1p(-h))`` with ``h = |V − R|²/2`` (Blinn's lobe:
  ``h = |N' − H|²/2``, H = unit(L + V), N' the side N·L lights), only
  where N·L > 0 and h < 1, ``0^0 = 1``, ``ns`` at least the dtype's smallest
  normal number; ``log1p`` and ``exp`` are evaluated in float64 by branch-free
  polynomials (within 3 ulp of float64's correctly rounded values: 2.1 for
  ``log1p`` where LLVM fuses multiply-adds for the host CPU), so the
  points that need them are computed on SIMD lanes rather than by a libm call
  each (on every lane of a block when most points need them, on those gathered
  otherwise); a factor below the dtype's smallest normal number is 0, so no
  subnormal (a hundred cycles an operation) reaches the sums;
* in float32, positions taken relative to the plan's float64 origin, and
  halved, so differences cannot overflow. Float64 points are subtracted in
  float64, then rounded. Float32 points take the origin as two float32 parts,
  ``o = hi + lo`` with ``|lo| <= ulp(hi)/2``, as ``(P − hi) − lo`` in float32,
  which saves the float64 lanes: ``P − hi`` is exact for points within a
  factor 2 of ``hi`` (Sterbenz), so near the origin the difference is rounded
  once and its error stays within about two float32 ulps of ``P − o`` (the
  neglected part of ``lo`` is below an ulp of any nonzero ``P − o`` on the
  float32 grid); far from it, where ``|P − o|`` is of the size of ``|o|``, two
  roundings keep it within an ulp as well.

Points go through in blocks of 512, component by component, so every loop
runs on SIMD lanes, the interleaved (x, y, z) loads and stores included (their
offsets are unsigned, which spares them numba's negative-index test). As it
reads the inputs the kernel notes whether any value fails validation (NaN or
±Inf; a colour outside [0, 1]); :func:`lightmodel.shade` checks them exactly
only then, instead of in a pass of its own.

Every arithmetic step stays in the working dtype (float32 or float64), but the
specular factor's log1p and exp, which run in float64 for both.
The kernel releases the GIL, so :func:`lightmodel.shade` runs chunks on
several threads exactly as it does for the NumPy path.

Compiled code is cached in numba's user-wide cache directory (or in
``NUMBA_CACHE_DIR`` when that is set), never inside the installed package.
It is tested against the NumPy path over the same property sweeps
(``tests/test_kernel.py``).
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import pickle
import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any, NamedTuple, cast

import numpy as np
from numpy.typing import DTypeLike

from .plan import DirectionalTerm, FalloffTerm, LightPlan, PointTerm
from .simdmath import exp_block as _exp_block
from .simdmath import log1p_block as _log1p_block

__all__ = ["available", "pack", "evaluate", "to_bytes", "in_view", "largest_polygon"]

_LOCK = threading.Lock()
_KERNELS: dict[str, Any] = {}  # compiled dispatchers (numba's, typed Any)
_STATE: dict[str, bool] = {}

# Light kinds in the packed arrays.
POINT, DIRECTIONAL = 0, 1
# Unsigned offsets for the stride-3 loads and stores (a signed index gets numba's wraparound test,
# which keeps LLVM from vectorising the interleaved access).
U1, U2, U3 = np.uint64(1), np.uint64(2), np.uint64(3)
# What :func:`evaluate` returns: bits for the inputs it did not read or read a value that fails
# validation in (NaN or ±Inf; colours outside [0, 1]).
SUSPECT_POINTS, SUSPECT_NORMALS, SUSPECT_COLORS = 1, 2, 4


def available() -> bool:
    """True when numba can be imported (``pip install lightmodel[fast]``).

    Examples
    --------
    >>> isinstance(available(), bool)
    True
    """
    if "numba" not in _STATE:
        with _LOCK, _without_stand_in("scipy"):
            try:
                import numba  # noqa: F401
            except ImportError:
                _STATE["numba"] = False
            else:
                _STATE["numba"] = True
    return _STATE["numba"]


@contextlib.contextmanager
def _without_stand_in(name: str) -> Iterator[None]:
    """Hide a stand-in module (no ``__version__``) from imports inside the block, and put it back after.

    colour-science, without SciPy installed, puts a ``MagicMock`` in
    ``sys.modules["scipy"]``; numba's import checks the version of any SciPy it
    finds and fails on the stand-in. Hidden, ``import scipy`` fails as it
    should and numba goes on without it.
    """
    module = sys.modules.get(name)
    if module is None or not _is_mock(module):
        yield
        return
    del sys.modules[name]
    try:
        yield
    finally:
        sys.modules.setdefault(name, module)


def _is_mock(module: object) -> bool:
    return type(module).__module__.startswith("unittest.mock")


def _cached_dispatcher(func: Callable[..., Any]) -> Any:
    """``numba.njit`` of ``func`` with its cache outside the installed package.

    numba's own ``cache=True`` writes next to the module first (the package's
    ``__pycache__``); here only the ``NUMBA_CACHE_DIR`` directory (when set) and
    numba's user-wide cache directory are used.
    """
    import numba
    from numba.core import caching

    disp: Any = numba.njit(nogil=True, error_model="numpy")(func)

    class _Impl(caching.CompileResultCacheImpl):
        _locator_classes = [caching.UserProvidedCacheLocator, caching.UserWideCacheLocator]

    class _Cache(caching.FunctionCache):
        _impl_class = _Impl

        def _index_key(self, sig: Any, codegen: Any) -> tuple[Any, ...]:
            # numba keys a closure by its pickled cells, and a jitted helper in a cell pickles
            # differently in every process, so the cache would never hit: key helpers by their code.
            py = self._py_func
            cells = tuple(_stable(c.cell_contents) for c in (py.__closure__ or ()))
            return (sig, codegen.magic_tuple(), (_sha(pickle.dumps(_code_key(py.__code__))), _sha(pickle.dumps(cells))))

    try:
        disp._cache = _Cache(disp.py_func)
    except RuntimeError:
        # No writable user cache directory: compile on every first use instead.
        pass
    return disp


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _code_key(code: Any) -> tuple[Any, ...]:
    """A code object as plain values (marshal's bytes depend on reference counts, so they are not stable)."""
    consts = tuple(_code_key(c) if hasattr(c, "co_code") else repr(c) for c in code.co_consts)
    return (code.co_code, code.co_names, code.co_varnames, code.co_freevars, consts)


def _stable(value: Any) -> Any:
    """A closure cell's value as the same bytes in every process: a jitted helper by its code and cells."""
    py = getattr(value, "py_func", None)
    if py is None:
        return value
    return ("jit", _code_key(py.__code__), tuple(_stable(c.cell_contents) for c in (py.__closure__ or ())))


def _make_kernel(ft: type[Any]) -> Callable[..., int]:
    """The kernel for one float type ``ft`` (np.float32 or np.float64): its constants are of that type."""
    import numba

    info = np.finfo(ft)
    zero, one, two, half = ft(0), ft(1), ft(2), ft(0.5)
    lo, hi = ft(info.tiny * 1024), ft(info.max / 1024)
    # Factors below the dtype's smallest normal number are flushed to 0: subnormal arithmetic
    # costs a hundred cycles a step, and they are 1e-38 or less.
    tiny = np.float64(info.tiny)

    def robust_unit(x: Any, y: Any, z: Any) -> tuple[Any, Any, Any]:
        s = max(abs(x), abs(y), abs(z))
        if s == zero:
            return zero, zero, zero
        x, y, z = x / s, y / s, z / s
        r = math.sqrt(max(x * x + y * y + z * z, one))
        return x / r, y / r, z / r

    robust_unit = numba.njit(inline="always")(robust_unit)

    # max(x, 0) and min(max(x, 0), 1) as plain selects (builtin min/max keep the loops scalar); x is never NaN.
    def pos(x: Any) -> Any:
        return x if x > zero else zero

    def clamp01(x: Any) -> Any:
        return zero if x < zero else (one if x > one else x)

    pos = numba.njit(inline="always")(pos)
    clamp01 = numba.njit(inline="always")(clamp01)

    def units(x: Any, y: Any, z: Any, b: int) -> bool:
        """Normalise the first b entries of x, y, z in place (vectorised fast path, robust fallback)."""
        bad = False
        for i in range(b):
            l2 = x[i] * x[i] + y[i] * y[i] + z[i] * z[i]
            ok = (l2 > lo) & (l2 < hi)
            r = one / math.sqrt(l2)
            x[i] *= r
            y[i] *= r
            z[i] *= r
            bad |= not ok
        return bad

    units = numba.njit(inline="always")(units)

    def fix_units(x: Any, y: Any, z: Any, cx: Any, cy: Any, cz: Any, x0: Any, y0: Any, z0: Any, sign: Any,
                  b: int) -> None:
        """Where a fast-path unit vector came out wrong (length outside the safe range), redo it robustly.

        The vectors were ``(c + sign·v0)`` (a constant c, per-point v0): they are rebuilt from those.
        """
        for i in range(b):
            ux, uy, uz = cx + sign * x0[i], cy + sign * y0[i], cz + sign * z0[i]
            l2 = ux * ux + uy * uy + uz * uz
            if not ((l2 > lo) & (l2 < hi)):
                x[i], y[i], z[i] = robust_unit(ux, uy, uz)

    fix_units = numba.njit(inline="always")(fix_units)

    log1p_block = numba.njit(inline="always")(_log1p_block)
    exp_block = numba.njit(inline="always")(_exp_block)

    def kernel(P: Any, N: Any, C: Any, out: Any, outb: Any, origin: Any, origin_lo: Any, use_origin: Any,
               need_pos: Any, eye_h: Any,
               use_eye: Any, v_const: Any, ambient: Any, kind: Any, vec: Any, dcol: Any, has_d: Any, scol: Any,
               has_s: Any, att: Any, has_att: Any, axis: Any, cos_cut: Any, spot_exp: Any, has_spot: Any, ns: Any,
               blinn: Any, hemi_up: Any, hemi_sky: Any, hemi_ground: Any, want_ad: Any, want_s: Any, use_colors: Any, clamp: Any, two_sided: Any, facing: Any,
               fm: Any) -> int:
        m = N.shape[0]
        k = kind.shape[0]
        B = 512
        Pf, Nf, Cf, Of, Obf = P.ravel(), N.ravel(), C.ravel(), out.ravel(), outb.ravel()
        nx, ny, nz = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        px, py, pz = np.zeros(B, ft), np.zeros(B, ft), np.zeros(B, ft)
        vx, vy, vz = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        lx, ly, lz = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        tx, ty, tz = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        r0, r1, r2 = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        s0, s1, s2 = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        # the back side (two_sided): lit from the flipped normal
        rb0, rb1, rb2 = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        sb0, sb1, sb2 = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        ndl, f, h, sf = np.empty(B, ft), np.empty(B, ft), np.empty(B, ft), np.empty(B, ft)
        xh, lg, ey, kb = np.empty(B), np.empty(B), np.empty(B), np.empty(B)
        ns64 = np.float64(ns)
        vzero = np.zeros(B, np.bool_)
        need = np.empty(B, np.bool_)
        idx = np.empty(B, np.int64)
        ok_n, ok_p, ok_c = True, True, True  # every value read was finite (colours: in [0, 1], so finite too)
        for start in range(0, m, B):
            b = min(B, m - start)
            base = np.uint64(3 * start)  # unsigned indices: no wraparound test, so the stride-3 loops vectorise
            # N = unit(normal)
            for i in range(b):
                q = base + U3 * np.uint64(i)
                nx[i], ny[i], nz[i] = Nf[q], Nf[q + U1], Nf[q + U2]
                ok_n &= ((nx[i] - nx[i]) + (ny[i] - ny[i]) + (nz[i] - nz[i])) == zero  # x - x is 0 iff x is finite
            if units(nx, ny, nz, b):  # rare: redo from the normals as read
                for i in range(b):
                    q = base + U3 * np.uint64(i)
                    tx[i], ty[i], tz[i] = Nf[q], Nf[q + U1], Nf[q + U2]
                fix_units(nx, ny, nz, zero, zero, zero, tx, ty, tz, one, b)
            # half-coordinates of P (relative to the float64 origin in float32)
            if need_pos:
                if use_origin:
                    for i in range(b):
                        q = base + U3 * np.uint64(i)
                        x0, y0, z0 = Pf[q], Pf[q + U1], Pf[q + U2]
                        ok_p &= ((x0 - x0) + (y0 - y0) + (z0 - z0)) == 0.0
                        # float64 points: ft(P - o) - 0; float32 points: (P - hi) - lo, all in float32
                        px[i] = (ft(x0 - origin[0]) - origin_lo[0]) * half
                        py[i] = (ft(y0 - origin[1]) - origin_lo[1]) * half
                        pz[i] = (ft(z0 - origin[2]) - origin_lo[2]) * half
                else:
                    for i in range(b):
                        q = base + U3 * np.uint64(i)
                        x0, y0, z0 = Pf[q], Pf[q + U1], Pf[q + U2]
                        ok_p &= ((x0 - x0) + (y0 - y0) + (z0 - z0)) == 0.0
                        px[i], py[i], pz[i] = ft(x0) * half, ft(y0) * half, ft(z0) * half
            # V = unit(eye - P), or the constant direction of a viewer at infinity
            if want_s:
                if use_eye:
                    for i in range(b):
                        vx[i], vy[i], vz[i] = eye_h[0] - px[i], eye_h[1] - py[i], eye_h[2] - pz[i]
                    if units(vx, vy, vz, b):
                        fix_units(vx, vy, vz, eye_h[0], eye_h[1], eye_h[2], px, py, pz, -one, b)
                    for i in range(b):
                        vzero[i] = (vx[i] == zero) & (vy[i] == zero) & (vz[i] == zero)
                else:
                    for i in range(b):
                        vx[i], vy[i], vz[i] = v_const[0], v_const[1], v_const[2]
            # facing: the side whose normal faces the viewer, N·(eye - P) >= 0 (or N·V for a viewer at
            # infinity); N is flipped where it faces away, and the side lit is noted in fm.
            if facing:
                if use_eye:
                    for i in range(b):
                        h[i] = nx[i] * (eye_h[0] - px[i]) + ny[i] * (eye_h[1] - py[i]) + nz[i] * (eye_h[2] - pz[i])
                else:
                    for i in range(b):
                        h[i] = nx[i] * v_const[0] + ny[i] * v_const[1] + nz[i] * v_const[2]
                for i in range(b):
                    front = h[i] >= zero
                    fm[start + i] = front
                    sgn = one if front else -one
                    nx[i] *= sgn
                    ny[i] *= sgn
                    nz[i] *= sgn
            a0, a1, a2 = (ambient[0], ambient[1], ambient[2]) if want_ad else (zero, zero, zero)
            for i in range(b):
                r0[i], r1[i], r2[i] = a0, a1, a2
            if two_sided:
                for i in range(b):
                    rb0[i], rb1[i], rb2[i] = a0, a1, a2
            # hemisphere lights: ka·(sky·(1 + N·û)/2 + ground·(1 − N·û)/2); the back side swaps the weights
            for j in range(hemi_up.shape[0] if want_ad else 0):
                u0, u1, u2 = hemi_up[j, 0], hemi_up[j, 1], hemi_up[j, 2]
                k0, k1, k2 = hemi_sky[j, 0], hemi_sky[j, 1], hemi_sky[j, 2]
                g0, g1, g2 = hemi_ground[j, 0], hemi_ground[j, 1], hemi_ground[j, 2]
                for i in range(b):
                    d = nx[i] * u0 + ny[i] * u1 + nz[i] * u2
                    ws, wg = (one + d) * half, (one - d) * half
                    r0[i] += k0 * ws
                    r1[i] += k1 * ws
                    r2[i] += k2 * ws
                    r0[i] += g0 * wg
                    r1[i] += g1 * wg
                    r2[i] += g2 * wg
                    if two_sided:
                        rb0[i] += k0 * wg
                        rb1[i] += k1 * wg
                        rb2[i] += k2 * wg
                        rb0[i] += g0 * ws
                        rb1[i] += g1 * ws
                        rb2[i] += g2 * ws
            if want_s:  # the specular sums (none without a specular term)
                for i in range(b):
                    s0[i] = s1[i] = s2[i] = zero
                if two_sided:
                    for i in range(b):
                        sb0[i] = sb1[i] = sb2[i] = zero
            for j in range(k):
                use_d = want_ad and has_d[j]
                use_s = want_s and has_s[j]
                if not (use_d or use_s):
                    continue
                # L and N·L
                if kind[j] == DIRECTIONAL:
                    for i in range(b):
                        lx[i], ly[i], lz[i] = vec[j, 0], vec[j, 1], vec[j, 2]
                    for i in range(b):
                        ndl[i] = lx[i] * nx[i] + ly[i] * ny[i] + lz[i] * nz[i]
                elif not use_s and not (has_att[j] or has_spot[j]):
                    # Diffuse alone needs N·L, not L: N·D/|D| in one pass, D = P_light - P, summed
                    # into the colour in the same pass (0 where |D|² is outside the safe range,
                    # whose points are redone robustly below). The sums are written out in each
                    # loop: an inlined helper for them kept the fast loop off SIMD lanes (19x
                    # slower), and a two_sided test inside the one-sided loop cost it 15 %.
                    c0, c1, c2 = vec[j, 0], vec[j, 1], vec[j, 2]
                    d0, d1, d2 = dcol[j, 0], dcol[j, 1], dcol[j, 2]
                    bad = False
                    if not two_sided:
                        for i in range(b):
                            dx, dy, dz = c0 - px[i], c1 - py[i], c2 - pz[i]
                            l2 = dx * dx + dy * dy + dz * dz
                            ok = (l2 > lo) & (l2 < hi)
                            v = (nx[i] * dx + ny[i] * dy + nz[i] * dz) * (one / math.sqrt(l2))
                            lit = pos(v if ok else zero)
                            r0[i] += d0 * lit
                            r1[i] += d1 * lit
                            r2[i] += d2 * lit
                            bad |= not ok
                    else:
                        for i in range(b):
                            dx, dy, dz = c0 - px[i], c1 - py[i], c2 - pz[i]
                            l2 = dx * dx + dy * dy + dz * dz
                            ok = (l2 > lo) & (l2 < hi)
                            v = (nx[i] * dx + ny[i] * dy + nz[i] * dz) * (one / math.sqrt(l2))
                            v = v if ok else zero
                            lit = pos(v)
                            r0[i] += d0 * lit
                            r1[i] += d1 * lit
                            r2[i] += d2 * lit
                            lit = pos(-v)
                            rb0[i] += d0 * lit
                            rb1[i] += d1 * lit
                            rb2[i] += d2 * lit
                            bad |= not ok
                    if bad:
                        for i in range(b):
                            dx, dy, dz = c0 - px[i], c1 - py[i], c2 - pz[i]
                            l2 = dx * dx + dy * dy + dz * dz
                            if not ((l2 > lo) & (l2 < hi)):
                                ux, uy, uz = robust_unit(dx, dy, dz)
                                v = ux * nx[i] + uy * ny[i] + uz * nz[i]
                                lit = pos(v)
                                r0[i] += d0 * lit
                                r1[i] += d1 * lit
                                r2[i] += d2 * lit
                                if two_sided:
                                    lit = pos(-v)
                                    rb0[i] += d0 * lit
                                    rb1[i] += d1 * lit
                                    rb2[i] += d2 * lit
                    continue  # this light's diffuse term is summed; it has no specular one
                else:
                    c0, c1, c2 = vec[j, 0], vec[j, 1], vec[j, 2]
                    for i in range(b):
                        lx[i], ly[i], lz[i] = c0 - px[i], c1 - py[i], c2 - pz[i]
                    if units(lx, ly, lz, b):
                        fix_units(lx, ly, lz, c0, c1, c2, px, py, pz, -one, b)
                    for i in range(b):
                        ndl[i] = lx[i] * nx[i] + ly[i] * ny[i] + lz[i] * nz[i]
                # falloff f = att·spot (none for plain lights)
                falloff = has_att[j] or has_spot[j]
                if falloff:
                    for i in range(b):
                        f[i] = one
                if has_att[j]:
                    c0, c1, c2 = att[j, 0], att[j, 1], att[j, 2]
                    for i in range(b):
                        # |D| with D = P_light - P in half-coordinates, doubled
                        dist = ((vec[j, 0] - px[i]) * lx[i] + (vec[j, 1] - py[i]) * ly[i]
                                + (vec[j, 2] - pz[i]) * lz[i]) * two
                        denom = (c2 * dist + c1) * dist + c0
                        f[i] = one / denom if denom > zero else zero
                if has_spot[j]:
                    for i in range(b):
                        cd = -(lx[i] * axis[j, 0] + ly[i] * axis[j, 1] + lz[i] * axis[j, 2])
                        if cd >= cos_cut[j]:
                            f[i] *= one if spot_exp[j] == zero else cd ** spot_exp[j]
                        else:
                            f[i] = zero
                if use_d:
                    d0, d1, d2 = dcol[j, 0], dcol[j, 1], dcol[j, 2]
                    if falloff:
                        for i in range(b):
                            lit = pos(ndl[i]) * f[i]
                            r0[i] += d0 * lit
                            r1[i] += d1 * lit
                            r2[i] += d2 * lit
                    else:
                        for i in range(b):
                            lit = pos(ndl[i])
                            r0[i] += d0 * lit
                            r1[i] += d1 * lit
                            r2[i] += d2 * lit
                    if two_sided:  # N' = -N: N'·L = -N·L exactly
                        for i in range(b):
                            lit = pos(-ndl[i])
                            if falloff:
                                lit *= f[i]
                            rb0[i] += d0 * lit
                            rb1[i] += d1 * lit
                            rb2[i] += d2 * lit
                if use_s:
                    # h = 1 - V·R = |V - R|²/2 with R = 2(N·L)N - L; V = 0 means V·R = 0 (h = 1).
                    # R is the same for N and -N, so one factor serves both sides: the front where
                    # N·L > 0, the back where N·L < 0.
                    if ns == zero:  # both lobes: 1 on the lit side (0^0 = 1)
                        for i in range(b):
                            sf[i] = one if (ndl[i] > zero) | (two_sided & (ndl[i] < zero)) else zero
                    else:
                        if blinn:
                            # h = 1 - N'·H = |N' - H|²/2, H = unit(L + V), N' the side N·L lights (N, or -N
                            # behind): one factor per point again, as a point is lit on one side only.
                            for i in range(b):
                                hx, hy, hz = lx[i] + vx[i], ly[i] + vy[i], lz[i] + vz[i]
                                l2 = hx * hx + hy * hy + hz * hz
                                if (l2 > lo) & (l2 < hi):
                                    r = one / math.sqrt(l2)
                                    hx, hy, hz = hx * r, hy * r, hz * r
                                else:
                                    hx, hy, hz = robust_unit(hx, hy, hz)
                                sg = one if ndl[i] >= zero else -one
                                wx, wy, wz = nx[i] * sg - hx, ny[i] * sg - hy, nz[i] * sg - hz
                                hh = (wx * wx + wy * wy + wz * wz) * half
                                hh = one if vzero[i] | ((hx == zero) & (hy == zero) & (hz == zero)) else hh
                                h[i] = hh
                                need[i] = ((ndl[i] > zero) | (two_sided & (ndl[i] < zero))) & (hh < one)
                                sf[i] = zero
                        else:
                            for i in range(b):
                                w = -two * ndl[i]
                                wx = nx[i] * w + lx[i] + vx[i]
                                wy = ny[i] * w + ly[i] + vy[i]
                                wz = nz[i] * w + lz[i] + vz[i]
                                hh = (wx * wx + wy * wy + wz * wz) * half
                                hh = one if vzero[i] else hh
                                h[i] = hh
                                need[i] = ((ndl[i] > zero) | (two_sided & (ndl[i] < zero))) & (hh < one)
                                sf[i] = zero
                        # exp(ns·log1p(-h)) only where the lobe is not 0 (lit side, V·R > 0), in
                        # float64 on dense SIMD lanes: y = ns·log1p(-h), then exp(y). When most points
                        # need it, on all of them (log1p(0) = 0 elsewhere, then dropped); otherwise on
                        # those gathered.
                        cnt = 0
                        for i in range(b):
                            cnt += need[i]
                        if 2 * cnt > b:
                            for i in range(b):
                                xh[i] = -np.float64(h[i]) if need[i] else 0.0
                            log1p_block(xh, lg, ey, b)
                            for i in range(b):
                                lg[i] *= ns64
                            exp_block(lg, ey, kb, b)
                            for i in range(b):
                                sf[i] = ft(ey[i]) if need[i] & (ey[i] >= tiny) else zero
                        else:
                            cnt = 0
                            for i in range(b):
                                idx[cnt] = i
                                cnt += need[i]
                            for t in range(cnt):
                                xh[t] = -np.float64(h[idx[t]])
                            log1p_block(xh, lg, ey, cnt)
                            for t in range(cnt):
                                lg[t] *= ns64
                            exp_block(lg, ey, kb, cnt)
                            for t in range(cnt):
                                sf[idx[t]] = ft(ey[t]) if ey[t] >= tiny else zero
                    e0, e1, e2 = scol[j, 0], scol[j, 1], scol[j, 2]
                    if falloff:
                        for i in range(b):
                            sf[i] *= f[i]
                    if two_sided:
                        for i in range(b):
                            g = sf[i] if ndl[i] > zero else zero
                            s0[i] += e0 * g
                            s1[i] += e1 * g
                            s2[i] += e2 * g
                            g = sf[i] if ndl[i] < zero else zero
                            sb0[i] += e0 * g
                            sb1[i] += e1 * g
                            sb2[i] += e2 * g
                    else:
                        for i in range(b):
                            g = sf[i]
                            s0[i] += e0 * g
                            s1[i] += e1 * g
                            s2[i] += e2 * g
            if want_ad and use_colors:
                for i in range(b):
                    q = base + U3 * np.uint64(i)
                    c0, c1, c2 = Cf[q], Cf[q + U1], Cf[q + U2]
                    ok_c &= (c0 >= zero) & (c0 <= one) & (c1 >= zero) & (c1 <= one) & (c2 >= zero) & (c2 <= one)
                    r0[i] *= c0
                    r1[i] *= c1
                    r2[i] *= c2
                if two_sided:
                    for i in range(b):
                        q = base + U3 * np.uint64(i)
                        rb0[i] *= Cf[q]
                        rb1[i] *= Cf[q + U1]
                        rb2[i] *= Cf[q + U2]
            for i in range(b):
                q = base + U3 * np.uint64(i)
                o0, o1, o2 = (r0[i] + s0[i], r1[i] + s1[i], r2[i] + s2[i]) if want_s else (r0[i], r1[i], r2[i])
                if clamp:
                    o0, o1, o2 = clamp01(o0), clamp01(o1), clamp01(o2)
                Of[q], Of[q + U1], Of[q + U2] = o0, o1, o2
            if two_sided:
                for i in range(b):
                    q = base + U3 * np.uint64(i)
                    o0, o1, o2 = (rb0[i] + sb0[i], rb1[i] + sb1[i], rb2[i] + sb2[i]) if want_s else (
                        rb0[i], rb1[i], rb2[i])
                    if clamp:
                        o0, o1, o2 = clamp01(o0), clamp01(o1), clamp01(o2)
                    Obf[q], Obf[q + U1], Obf[q + U2] = o0, o1, o2
        return (SUSPECT_NORMALS if not ok_n else 0) | (SUSPECT_POINTS if not ok_p else 0) | (
            SUSPECT_COLORS if not ok_c else 0)

    kernel.__qualname__ = kernel.__name__ = f"shade_kernel_{np.dtype(ft).name}"
    return kernel


def _kernel(dtype: DTypeLike) -> Any:
    key = np.dtype(dtype).name
    with _LOCK:
        if key not in _KERNELS:
            _KERNELS[key] = _cached_dispatcher(_make_kernel(np.dtype(dtype).type))
        return _KERNELS[key]


class Packed(NamedTuple):
    """A plan's constants in one dtype, for one eye: what :func:`evaluate` hands the kernel."""

    dtype: np.dtype[np.floating[Any]]
    any_specular: bool
    origin: np.ndarray | None  # float64; positions are taken relative to it (float32 only)
    eye: bool  # V = unit(eye − P), else the constant v_const
    arrays: tuple[Any, ...]  # the kernel's per-light arguments, eye_h .. ns, blinn and the hemisphere arrays


def pack(plan: LightPlan, dtype: DTypeLike, eye: np.ndarray | None, view_direction: np.ndarray | None) -> Packed:
    """The plan's constants as the kernel's flat arrays (one row per light with a term, in scene order)."""
    from .safemath import unit

    dt = cast(np.dtype[np.floating[Any]], np.dtype(dtype))
    origin = plan.origin(eye) if dt == np.float32 else None
    o = np.zeros(3) if origin is None else origin
    terms = plan.lit
    k = len(terms)
    kind = np.array([DIRECTIONAL if isinstance(t, DirectionalTerm) else POINT for t in terms], dtype=np.int8)
    vec = np.array([-unit(t.direction) if isinstance(t, DirectionalTerm) else
                    (np.asarray(cast(PointTerm, t).position, float) - o) * 0.5 for t in terms], dtype=dt).reshape(k, 3)
    dcol = np.array([t.d for t in terms], dtype=dt).reshape(k, 3)
    scol = np.array([t.s for t in terms], dtype=dt).reshape(k, 3)
    has_d, has_s = dcol.any(axis=1), scol.any(axis=1)
    att = np.zeros((k, 3), dt)
    axis = np.zeros((k, 3), dt)
    cos_cut = np.zeros(k, dt)
    spot_exp = np.zeros(k, dt)
    has_att = np.zeros(k, bool)
    has_spot = np.zeros(k, bool)
    for j, t in enumerate(terms):
        if not isinstance(t, FalloffTerm):
            continue
        if t.attenuation is not None:
            att[j], has_att[j] = t.attenuation, True
        if t.spot is not None:
            axis[j], cos_cut[j] = unit(t.spot.axis).astype(dt), dt.type(t.spot.cos_cut)
            spot_exp[j], has_spot[j] = t.spot.exponent, True
    eye_h = np.zeros(3, dt) if eye is None else ((np.asarray(eye, float) - o) * 0.5).astype(dt)
    v_const = np.zeros(3, dt) if view_direction is None else (-unit(view_direction)).astype(dt)
    ns = dt.type(0) if plan.ns == 0 else max(dt.type(plan.ns), np.finfo(dt).tiny)
    ambient = np.asarray(plan.kaLa, dtype=np.float64).astype(dt)
    hs = plan.hemisphere
    hemi = tuple(np.array([getattr(t, name) if name != "up" else unit(t.up) for t in hs], dtype=dt).reshape(len(hs), 3)
                 for name in ("up", "ka_sky", "ka_ground"))
    return Packed(dt, plan.any_specular, origin, eye is not None,
                  (eye_h, v_const, ambient, kind, vec, dcol, has_d, scol, has_s, att, has_att, axis, cos_cut,
                   spot_exp, has_spot, ns, plan.specular_model == "blinn", *hemi))


def _needs_positions(packed: Packed, want_ad: bool, want_s: bool) -> bool:
    """Whether the points' positions are read: a light at a position with a wanted term, or V = unit(eye − P)."""
    kind, has_d, has_s = packed.arrays[3], packed.arrays[6], packed.arrays[8]
    point = kind == POINT
    return bool(np.any(point & ((want_ad & has_d) | (want_s & has_s)))) or (want_s and packed.eye)


def evaluate(packed: Packed, P: np.ndarray, N: np.ndarray, C: np.ndarray | None, terms: str,
             out: np.ndarray, out_back: np.ndarray | None = None, facing: np.ndarray | None = None) -> int:
    """Evaluate one chunk with the kernel; P, N, C (or None) are (m, 3), out an (m, 3) block of the result dtype.

    With ``out_back`` (an (m, 3) block like ``out``), the chunk is also evaluated with the flipped
    normals -N into it, in the same pass: N·L changes sign and R = 2(N·L)N − L does not, so the
    unit vectors, R and each specular factor are computed once for both sides, and each result
    equals a separate evaluation with -N bit for bit.

    With ``facing`` (an (m,) bool array, not with ``out_back``), each point is lit on the side
    that faces the viewer: with N where ``N·(eye − P) >= 0`` (``N·V`` for a viewer at infinity),
    else with -N; ``facing`` is set True where N was kept.

    Returns the ``SUSPECT_*`` bits of the inputs the caller still has to check: those the kernel
    did not read, and those where it read a NaN or ±Inf (or a colour outside [0, 1]), as it
    converted it to the working dtype. The pass itself is the same whatever the values: a caller
    that validates afterwards (:func:`lightmodel.shade`) saves a pass over memory, and raises
    before returning anything.
    """
    dt = packed.dtype
    want_ad = terms != "view_dependent"
    want_s = terms != "view_independent" and packed.any_specular
    need_pos = _needs_positions(packed, want_ad, want_s) or (facing is not None and packed.eye)
    # Positions: float32 results keep float32 points (relative to the origin in float64 in the kernel);
    # everything else is given in the working dtype.
    # float32 results from float64 points keep them float64 up to the origin's subtraction.
    pdt = np.float32 if (dt == np.float32 and P.dtype == np.float32) else np.float64 if packed.origin is not None else dt
    P = np.ascontiguousarray(P, dtype=pdt) if need_pos else np.zeros((0, 3), pdt)
    N = np.ascontiguousarray(N, dtype=dt)
    C_given = C is not None
    use_colors = C_given and want_ad
    C = np.ascontiguousarray(C, dtype=dt) if use_colors else np.zeros((0, 3), dt)
    target = out if (out.flags.c_contiguous and out.dtype == dt) else np.empty(out.shape, dt)
    two_sided = out_back is not None
    if out_back is not None:
        back = out_back if (out_back.flags.c_contiguous and out_back.dtype == dt) else np.empty(out_back.shape, dt)
    else:
        back = np.zeros((0, 3), dt)
    if facing is not None and (two_sided or facing.shape != (len(N),) or facing.dtype != np.bool_
                               or not facing.flags.c_contiguous):
        raise ValueError("facing needs a contiguous (m,) bool array, and no out_back")
    fm = facing if facing is not None else np.zeros(0, np.bool_)
    use_origin, use_eye = packed.origin is not None, packed.eye
    origin = np.zeros(3) if packed.origin is None else packed.origin
    eye_h, v_const, ambient, *rest = packed.arrays
    origin_lo = np.zeros(3, np.float32)
    if use_origin and pdt == np.float32:  # the origin as hi + lo in float32 (see the module's notes)
        with np.errstate(over="ignore", invalid="ignore"):
            hi = origin.astype(np.float32)
            lo = (origin - hi).astype(np.float32)
        if np.isfinite(hi).all() and np.isfinite(lo).all():
            origin, origin_lo = hi, lo
    suspect = _kernel(dt)(P, N, C, target, back, origin, origin_lo, use_origin, need_pos, eye_h, use_eye, v_const,
                          ambient,
                          *rest, want_ad, want_s, use_colors, terms == "all", two_sided, facing is not None, fm)
    if target is not out:
        out[...] = target
    if out_back is not None and back is not out_back:
        out_back[...] = back
    if not need_pos:
        suspect |= SUSPECT_POINTS  # not read
    if C_given and not use_colors:
        suspect |= SUSPECT_COLORS
    return int(suspect)


def _make_to_bytes() -> Any:
    f0, f1, f255 = np.float32(0), np.float32(1), np.float32(255)

    def fused(a: Any, b: Any, out: Any) -> None:
        af, bf, of = a.ravel(), b.ravel(), out.ravel()
        for i in range(of.shape[0]):
            v = np.float32(af[i] + bf[i])
            v = (f0 if v < f0 else (f1 if v > f1 else v)) * f255  # selects: the loop stays on SIMD lanes
            of[i] = np.uint8(np.int32(np.rint(v)))

    return _cached_dispatcher(fused)


def to_bytes(a: np.ndarray, b: np.ndarray, out: np.ndarray, scratch: np.ndarray | None = None) -> None:
    """``out[...] = rint(clip(float32(a + b), 0, 1) · 255)``: two colour parts summed into 8-bit colours.

    ``a`` and ``b`` are arrays of one shape (float32 or float64; the sum is
    rounded to float32, then clamped and scaled in float32), ``out`` a uint8
    array of that shape. With numba (the ``fast`` extra) it is one pass;
    otherwise NumPy, through ``scratch`` (a float32 array of the shape) when
    given. Both give the same bytes (``np.rint`` rounds halves to even).

    Examples
    --------
    >>> a = np.array([[0.5, 0.2, 1.2]], np.float32)
    >>> out = np.empty((1, 3), np.uint8)
    >>> to_bytes(a, np.array([[0.1, -0.5, 0.0]]), out)
    >>> out.tolist()
    [[153, 0, 255]]
    """
    if not (a.shape == b.shape == out.shape and out.dtype == np.uint8):
        raise ValueError(f"to_bytes needs a, b and a uint8 out of one shape, got {a.shape}, {b.shape}, "
                         f"{out.shape} {out.dtype}")
    if available() and a.flags.c_contiguous and b.flags.c_contiguous and out.flags.c_contiguous:
        with _LOCK:
            if "to_bytes" not in _KERNELS:
                _KERNELS["to_bytes"] = _make_to_bytes()
            fused = _KERNELS["to_bytes"]
        fused(a, b, out)
        return
    buf = scratch if scratch is not None and scratch.shape == out.shape else np.empty(out.shape, np.float32)
    np.add(a, b, out=buf, casting="unsafe")
    np.clip(buf, 0.0, 1.0, out=buf)
    buf *= np.float32(255.0)
    np.rint(buf, out=buf)
    out[...] = buf


def simd_math() -> tuple[Any, Any]:
    """The float64 ``log1p`` and ``exp`` the kernel inlines, compiled on their own (for tests).

    Returns ``(log1p_block, exp_block)``: ``log1p_block(x, out, scratch, b)`` and
    ``exp_block(y, out, scratch, b)`` fill ``out[:b]``; ``y`` is left as it was.
    """
    import numba

    with _LOCK:
        if "simd" not in _KERNELS:
            jit = numba.njit(error_model="numpy")
            _KERNELS["simd"] = (jit(_log1p_block), jit(_exp_block))
        return _KERNELS["simd"]


def _make_in_view() -> Any:
    def test(P: Any, planes: Any, margin: Any, keep: Any) -> int:
        Pf = P.ravel()
        a0, b0, c0, d0 = planes[0, 0], planes[0, 1], planes[0, 2], planes[0, 3] + margin
        a1, b1, c1, d1 = planes[1, 0], planes[1, 1], planes[1, 2], planes[1, 3] + margin
        a2, b2, c2, d2 = planes[2, 0], planes[2, 1], planes[2, 2], planes[2, 3] + margin
        a3, b3, c3, d3 = planes[3, 0], planes[3, 1], planes[3, 2], planes[3, 3] + margin
        count = 0
        for i in range(keep.shape[0]):
            q = U3 * np.uint64(i)
            x, y, z = np.float64(Pf[q]), np.float64(Pf[q + U1]), np.float64(Pf[q + U2])
            k = ((a0 * x + b0 * y + c0 * z + d0 >= 0.0) & (a1 * x + b1 * y + c1 * z + d1 >= 0.0)
                 & (a2 * x + b2 * y + c2 * z + d2 >= 0.0) & (a3 * x + b3 * y + c3 * z + d3 >= 0.0))
            keep[i] = k
            count += k
        return count

    return _cached_dispatcher(test)


def in_view(P: np.ndarray, planes: np.ndarray, margin: float) -> tuple[np.ndarray, int]:
    """Which rows of ``P`` lie within ``margin`` of the region bounded by four planes: ``(mask, count)``.

    ``planes`` is (4, 4), rows ``(a, b, c, d)`` with unit ``(a, b, c)`` pointing inward, so a point
    is kept where ``a·x + b·y + c·z + d >= -margin`` for every row (in float64). Needs numba
    (:func:`available`): the same test in NumPy costs more than the lighting it would save.
    A NaN coordinate is never kept.

    Examples
    --------
    >>> planes = np.array([[1.0, 0, 0, 1], [-1, 0, 0, 1], [0, 1, 0, 1], [0, -1, 0, 1]])  # |x|, |y| <= 1
    >>> mask, count = in_view(np.array([[0.0, 0, 5], [1.5, 0, 0], [0, -1.2, 0]], np.float32), planes, 0.25)
    >>> mask.tolist(), count
    ([True, False, True], 2)
    """
    if not available():
        raise RuntimeError("in_view needs numba (pip install 'lightmodel[fast]')")
    P = np.ascontiguousarray(P)
    if P.ndim != 2 or P.shape[1] != 3 or P.dtype not in (np.float32, np.float64):
        raise ValueError(f"in_view needs (n, 3) float32 or float64 points, got {P.shape} {P.dtype}")
    with _LOCK:
        if "in_view" not in _KERNELS:
            _KERNELS["in_view"] = _make_in_view()
        test = _KERNELS["in_view"]
    keep = np.empty(len(P), np.bool_)
    count = test(P, np.ascontiguousarray(planes, np.float64), np.float64(margin), keep)
    return keep, int(count)


def _make_largest_polygon() -> Any:
    def extent(points: Any, offsets: Any, conn: Any) -> float:
        worst = 0.0
        for f in range(offsets.shape[0] - 1):
            lo_x = lo_y = lo_z = np.inf
            hi_x = hi_y = hi_z = -np.inf
            for e in range(offsets[f], offsets[f + 1]):
                v = conn[e]
                x, y, z = np.float64(points[v, 0]), np.float64(points[v, 1]), np.float64(points[v, 2])
                lo_x, hi_x = min(lo_x, x), max(hi_x, x)
                lo_y, hi_y = min(lo_y, y), max(hi_y, y)
                lo_z, hi_z = min(lo_z, z), max(hi_z, z)
            if hi_x >= lo_x:
                d = math.sqrt((hi_x - lo_x) ** 2 + (hi_y - lo_y) ** 2 + (hi_z - lo_z) ** 2)
                worst = max(worst, d)
        return worst

    return _cached_dispatcher(extent)


def largest_polygon(points: np.ndarray, offsets: np.ndarray, conn: np.ndarray) -> float:
    """The largest bounding-box diagonal over a mesh's polygons (VTK's offsets and connectivity arrays).

    Every point of a polygon lies within this distance of each of its vertices and of its
    centroid. Needs numba (:func:`available`).

    Examples
    --------
    >>> pts = np.array([[0.0, 0, 0], [1, 0, 0], [0, 2, 0], [5, 5, 5]])
    >>> largest_polygon(pts, np.array([0, 3]), np.array([0, 1, 2]))  # one triangle: sqrt(1 + 4)
    2.23606797749979
    """
    if not available():
        raise RuntimeError("largest_polygon needs numba (pip install 'lightmodel[fast]')")
    with _LOCK:
        if "largest_polygon" not in _KERNELS:
            _KERNELS["largest_polygon"] = _make_largest_polygon()
        extent = _KERNELS["largest_polygon"]
    return float(extent(np.ascontiguousarray(points), np.ascontiguousarray(offsets, np.int64),
                        np.ascontiguousarray(conn, np.int64)))
