"""How far float32 results may lie from float64 ones: the documented float32 tolerances, derived once.

Defines
-------
shade_f32_tolerance
    Per point and channel, the largest difference between :func:`lightmodel.shade`
    on float32 input and on the same points in float64 that rounding can
    explain. Used by ``tests/test_extremes.py`` and ``lightmodel bench``
    (:func:`lightmodel.tools.bench.oracles.check_shade_extremes`).
lobe_error
    The part of it that depends on the shininess: how far the specular lobe
    ``max(cos α, 0)^ns`` moves when its angle α moves by δ.
lobe_lipschitz
    The largest slope of that lobe in α (ns >= 1).
RENDER_TOL, RENDER_FRACTION
    Shader (float32 on the GPU) against NumPy (float64), in 8-bit levels.
pow_specular_error, needs_precise_specular
    What GLSL's ``pow`` adds to the specular factor at the highlight's peak, and
    whether that exceeds half a display level (:data:`HALF_LEVEL`): the shader
    compiles its precise specular form only there (``lightmodel.shaders``).

Derivation (u = 2**-24, the unit roundoff of float32)
-----------------------------------------------------
1. Every vector the model uses is a unit vector; float32 moves each by a
   small *angle*. Positions are rounded (by the caller, ``|δP| <= u·|P|``),
   made relative to the eye in float64 and rounded again (``u·|P − eye|``),
   half-coordinates are subtracted (``u·|D|``) and normalised (2u). So
   ``L = unit(P_light − P)`` moves by ``δL <= u·(4 + (|P| + |P − o| + |P_light − o|)/|P_light − P|)``
   (o: the eye, or the first point light), V likewise, N by 3u. (Plain point and
   directional lights; attenuation and spot factors, at most 1, are not bounded here.) Far from
   the origin (|P| = 1e4 with distances of 1) that is 1e-3 rad, not 1e-7:
   the input rounding, not the arithmetic, dominates.
2. Diffuse ``max(N·L, 0)`` is 1-Lipschitz in the cosine: error ``<= kd·Ld·I·δ(N·L)``
   with ``δ(N·L) <= δN + δL + 3u``.
3. Specular: the model computes ``1 − V·R = |V − R|²/2`` (safemath), so its
   error is that of the *angle* α between V and R, ``δα <= δV + 3δL + 4δN + 30u``
   (R = 2(N·L)N − L, and rounding W = V − R), not ``δ(V·R)/sin α`` (from a
   dot product near 1, which would give ``ns·u``). The factor moves by
   ``lobe_error(ns, α, δα)``, bounded over all α by:
   ns = 0: 0 (the factor is 1 wherever lit); 0 < ns < 1: ``(sin δα)^ns``
   (x^ns is ns-Hölder with constant 1, its slope unbounded at V·R → 0);
   ns >= 1: ``Λ(ns)·δα`` with ``Λ(ns) = √ns·(1 − 1/ns)^((ns−1)/2)``
   (1 at ns = 1, → √(ns/e) ≈ 0.61·√ns for large ns, i.e. ~√(2ns)·u·c).
   exp/log in float32 add a relative 3u·|ns·log(V·R)|, at most 3u/e absolute.
   Blinn's lobe (``specular_model="blinn"``) is the same factor of the angle α between N
   and H = unit(L + V), computed as ``1 − N·H = |N − H|²/2``: H turns by at most
   ``(δL + δV)/|L + V|`` (the sum's error over its length), so
   ``δα <= 2δN + 2(δL + δV + 4u)/|L + V| + 30u`` (twice the first-order terms, for the rounding
   of H and of W = N − H), unbounded (capped at π) where L + V vanishes.
4. The cut-off: where ``|N·L| <= δ(N·L)`` float32 may decide the other
   side, so the whole specular term of that light (ks·Ls·I times the
   largest lobe value within δα) may switch. A light or eye *on* the point
   (distance 0 in float64, not in float32) makes δ unbounded: that light's
   terms may take any value (the bound is capped at the whole term).
5. Sum over lights with ``kd·Ld·I`` and ``ks·Ls·I`` per channel, plus 4u
   for the sum and the clamp. The bound is per point and channel.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .scene import Material

__all__ = ["U32", "lobe_lipschitz", "lobe_error", "shade_f32_tolerance", "RENDER_TOL", "RENDER_FRACTION",
           "GLSL_LOG2_ABS", "HALF_LEVEL", "pow_specular_error", "needs_precise_specular"]

#: Unit roundoff of float32.
U32 = 2.0**-24

#: Shader against NumPy: levels of 255 per channel, and the fraction of covered pixels that must be within.
#: The shader's float32 moves an 8-bit result by at most one level (≤ 1e-3 of 255 in the model, step 3 of
#: the derivation above, plus rounding to 8 bits on both sides) except where a pixel sits on a
#: discontinuity: the specular cut-off N·L = 0, or a light exactly on a vertex (L undefined there;
#: ``lightmodel.tools.bench.oracles.singular_pixels``), which callers handle explicitly.
RENDER_TOL = 2
RENDER_FRACTION = 0.995

#: GLSL's bound on ``log2``'s absolute error for x in [0.5, 2] (the GLSL 4.60 specification, 4.7.1
#: "Range and Precision": 3 ULP outside that range; ``pow(x, y)`` is inherited from
#: ``exp2(y * log2(x))``, ``exp2(x)`` is within 3 + 2·|x| ULP).
GLSL_LOG2_ABS = 2.0**-21

#: Half a display level (8 bits): what the cheap specular form may add to a channel.
HALF_LEVEL = 0.5 / 255


def pow_specular_error(ns: float) -> float:
    """Bound on how far GLSL's ``pow(1 − q/2, ns)`` lies from ``(1 − q/2)^ns`` at the highlight's peak.

    The shader's cheap specular form (``glsl/specular.glsl`` without ``LM_SPECULAR_PRECISE``) rounds
    x = 1 − q/2 to float32 (relative error ≤ u) and evaluates ``exp2(ns·log2(x))``, whose ``log2``
    may err by :data:`GLSL_LOG2_ABS` for x in [1/2, 1]. Both move ``ns·log2(x)`` by
    ``ns·(u/ln 2 + 2^-21)``, so the factor f = x^ns by a relative ``expm1(ns·(u + ln 2·2^-21))``; the
    largest f is 1, at the peak, so that is the absolute bound there and below it (at most 1). The rest (the
    product's and ``exp2``'s 3 + 2|y| ULP, y = log2 f, and ``log2``'s 3 ULP for x < 1/2, where
    f ≤ 2^-ns) is below 16u wherever f·|y| ≤ 1/(e·ln 2). The precise form (log2 from a series near
    the peak) has no such ns-proportional term: its error is the lobe's own (:func:`lobe_error`).

    The error is relative to f, so a channel moves by at most this much whatever the specular
    weight ks·Ls·i: the clamp to [0, 1] is 1-Lipschitz and stops the term at 1. In the linear
    colour space a relative error r of a term t ≤ T (the channel's total) moves the encoded value by
    encode'(T)·t·r ≤ encode'(T)·T·r ≤ 0.44·r (1.055/2.4·T^(1/2.4) above sRGB's linear segment,
    12.92·T ≤ 0.041 in it): less than in the sRGB space.

    Examples
    --------
    >>> round(pow_specular_error(128.0) * 255, 3), round(pow_specular_error(1e6) * 255, 1)
    (0.013, 121.7)
    """
    if not ns >= 0:
        raise ValueError(f"ns must be >= 0, got {ns!r}")
    # the factor lies in [0, 1]: so does its error
    return min(1.0, math.expm1(min(1.0, ns * (U32 + math.log(2.0) * GLSL_LOG2_ABS))) + 16 * U32)


def needs_precise_specular(ns: float) -> bool:
    """Whether ``pow`` may move the specular factor by more than half a display level at the peak.

    True from ns ≈ 5000 on (:func:`pow_specular_error` > :data:`HALF_LEVEL`); the shader compiles its
    precise form there only.

    Examples
    --------
    >>> needs_precise_specular(128.0), needs_precise_specular(1e4), needs_precise_specular(1e6)
    (False, True, True)
    """
    return pow_specular_error(ns) > HALF_LEVEL


def lobe_lipschitz(ns: float) -> float:
    """Largest slope ``|d/dα max(cos α, 0)^ns|`` for ns >= 1: ``√ns·(1 − 1/ns)^((ns−1)/2)``.

    Examples
    --------
    >>> lobe_lipschitz(1.0), round(lobe_lipschitz(1e6) / (1e6 / np.e) ** 0.5, 4)
    (1.0, 1.0)
    """
    if ns < 1:
        raise ValueError("the lobe's slope is unbounded for ns < 1; use lobe_error")
    if ns == 1:
        return 1.0
    return float(np.sqrt(ns) * np.exp((ns - 1) / 2 * np.log1p(-1 / ns)))


def _lobe(alpha: np.ndarray, ns: float) -> np.ndarray:
    c = np.cos(np.clip(alpha, 0, np.pi))
    with np.errstate(divide="ignore"):
        return np.where(c > 0, np.power(np.maximum(c, 0), ns), 0.0)


def lobe_error(ns: float, delta: ArrayLike, cos_angle: ArrayLike | None = None) -> np.ndarray:
    """How far ``max(cos α, 0)^ns`` can move when α moves by at most ``delta`` (radians).

    With ``cos_angle`` (cos α, the float64 V·R; an array), the exact largest
    change from that α; without, the worst case over all α (see the module
    docstring, step 3). ns = 0 gives 0 (the factor is 1 wherever lit).

    Examples
    --------
    >>> float(lobe_error(0.0, 1e-3)), round(float(lobe_error(0.5, 1e-6)), 6), round(float(lobe_error(1e6, 1e-7)), 6)
    (0.0, 0.001, 6.1e-05)
    """
    delta = np.asarray(delta, float)
    if ns == 0:
        return np.zeros(np.broadcast(delta, 0.0 if cos_angle is None else np.asarray(cos_angle)).shape)[()]
    if cos_angle is None:
        d = np.minimum(delta, np.pi / 2)
        if ns < 1:
            return np.minimum(1.0, np.sin(d) ** ns)
        return np.minimum(1.0, lobe_lipschitz(ns) * d)
    c = np.asarray(cos_angle, float)
    alpha = np.arccos(np.clip(c, -1, 1))
    here = np.where(c > 0, np.power(np.maximum(c, 0), ns), 0.0)  # not cos(arccos c): 0 must stay 0
    up = np.where(alpha <= delta, 1.0, _lobe(alpha - delta, ns))  # the lobe peaks at α = 0
    down = _lobe(alpha + delta, ns)
    return np.maximum(up - here, here - down)


def _unit_rows(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, n, out=np.zeros_like(v), where=n > 0), n[..., 0]


def shade_f32_tolerance(points: ArrayLike, normals: ArrayLike, material: Material, lights: Any,
                        eye: ArrayLike | None = None, view_direction: ArrayLike | None = None) -> np.ndarray:
    """Per point and channel, an (n, 3) bound on ``|shade(float32 input) − shade(float64 input)|``.

    ``points`` and ``normals`` are the float64 values (the float32 run
    rounds them). Follows the module docstring's derivation: angular errors
    of N, L and V from the conditioning of each difference, then the diffuse
    term's 1-Lipschitz bound, :func:`lobe_error` for the specular term at
    the float64 angle between V and R, the whole specular term where float32
    may put N·L on the other side of 0, and 4u for the sum.

    Examples
    --------
    A point 1e4 from the origin lit from 1 away: the input rounding moves L
    by ~1e-3 rad, and at ns = 0.5 a V·R near 0 turns that into ~0.01.

    >>> import lightmodel as lm
    >>> m = lm.Material(ambient=0.2, diffuse=0.7, specular=0.8, shininess=0.5)
    >>> tol = shade_f32_tolerance([[1e4, 0, 0]], [[0, 0, 1]], m, lm.PointLight((1e4, 0, 1)), eye=(1e4 + 1, 0, 0))
    >>> tol.shape, bool(1e-4 < tol.max() < 0.1)
    ((1, 3), True)
    """
    from .plan import DirectionalTerm, PointTerm, light_plan
    from .scene import as_lights, as_material

    material, lights = as_material(material), as_lights(lights)
    plan = light_plan(material, lights)
    u = U32
    P = np.asarray(points, np.float64)
    N, _ = _unit_rows(np.asarray(normals, np.float64))
    zero_n = ~np.any(np.asarray(normals) != 0, axis=1)
    ns = float(material.ns)
    blinn = plan.specular_model == "blinn"
    origin = plan.origin(eye)  # as the model's float32 evaluation
    o = np.zeros(3) if origin is None else origin
    rP = np.linalg.norm(P, axis=1) + np.linalg.norm(P - o, axis=1)  # rounding of P, then of P − o
    with np.errstate(divide="ignore", invalid="ignore"):
        if eye is not None:
            V, dv = _unit_rows(np.asarray(eye, float) - P)
            dV = u * (2 + np.where(dv > 0, rP / dv, np.inf))
        else:
            d = np.asarray(view_direction, float)
            V = np.broadcast_to(-d / np.linalg.norm(d), P.shape)
            dV = np.full(len(P), 2 * u)
    dN = 3 * u
    tol = np.full((len(P), 3), 4 * u)
    for t in plan.lit:  # the lights with a term (a fall-off factor is not part of this bound)
        if isinstance(t, DirectionalTerm):
            L = np.broadcast_to(-np.asarray(t.direction, float) / np.linalg.norm(t.direction), P.shape)
            dL = np.full(len(P), 2 * u)
        else:
            pos = np.asarray(cast(PointTerm, t).position, float)
            L, dl = _unit_rows(pos - P)
            with np.errstate(divide="ignore", invalid="ignore"):
                dL = u * (4 + np.where(dl > 0, (rP + np.linalg.norm(pos - o)) / dl, np.inf))
        d = np.asarray(t.d)  # kd·Ld·i (3,)
        s = np.asarray(t.s)
        ndl = np.einsum("ij,ij->i", N, L)
        dNL = np.minimum(dN + dL + 3 * u, 2.0)
        Vb = np.broadcast_to(V, P.shape)
        if blinn:
            # N·H, H = unit(L + V): H turns by at most (δL + δV)/|L + V| (and rounding), N·H's angle by
            # that and N's own error (counted twice, with the rounding of H, for margin)
            H, hl = _unit_rows(L + Vb)
            vr = np.einsum("ij,ij->i", N, H)
            with np.errstate(divide="ignore", invalid="ignore"):
                dA = np.minimum(2 * dN + np.where(hl > 0, 2 * (dL + dV + 4 * u) / hl, np.inf) + 30 * u, np.pi)
        else:
            R = 2 * ndl[:, None] * N - L
            vr = np.einsum("ij,ij->i", Vb, R)
            dA = np.minimum(dV + 3 * dL + 4 * dN + 30 * u, np.pi)
        v_zero = ~np.any(Vb != 0, axis=1)
        vr = np.where(v_zero, 0.0, vr)  # V = 0: no highlight (model.py)
        diff_err = np.minimum(dNL, 1.0)
        if ns == 0:
            spec_err = np.zeros(len(P))
            peak = np.ones(len(P))
        else:
            spec_err = lobe_error(ns, dA, vr) + 3 * u / math.e
            alpha = np.arccos(np.clip(vr, -1, 1))
            peak = np.where(alpha <= dA, 1.0, _lobe(alpha - dA, ns))  # the largest lobe value within δα
        near_cut = np.abs(ndl) <= dNL
        spec_err = np.where(near_cut, np.maximum(spec_err, peak), np.where(ndl > 0, spec_err, 0.0))
        if ns > 0:
            spec_err = np.minimum(spec_err, 1.0)
        term = diff_err[:, None] * d[None] + spec_err[:, None] * s[None]
        tol += np.where(zero_n[:, None], 0.0, term)
    return tol
