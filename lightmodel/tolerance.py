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
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .scene import Material

__all__ = ["U32", "lobe_lipschitz", "lobe_error", "shade_f32_tolerance", "RENDER_TOL", "RENDER_FRACTION"]

#: Unit roundoff of float32.
U32 = 2.0**-24

#: Shader against NumPy: levels of 255 per channel, and the fraction of covered pixels that must be within.
#: The shader's float32 moves an 8-bit result by at most one level (≤ 1e-3 of 255 in the model, step 3 of
#: the derivation above, plus rounding to 8 bits on both sides) except where a pixel sits on a
#: discontinuity: the specular cut-off N·L = 0, or a light exactly on a vertex (L undefined there;
#: ``lightmodel.tools.bench.oracles.singular_pixels``), which callers handle explicitly.
RENDER_TOL = 2
RENDER_FRACTION = 0.995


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
    from .scene import DirectionalLight, PointLight, as_lights, as_material

    material, lights = as_material(material), as_lights(lights)
    u = U32
    P = np.asarray(points, np.float64)
    N, _ = _unit_rows(np.asarray(normals, np.float64))
    zero_n = ~np.any(np.asarray(normals) != 0, axis=1)
    ns = float(material.ns)
    point_positions = [np.asarray(lt.position, float) for lt in lights if isinstance(lt, PointLight)]
    if eye is not None:
        o = np.asarray(eye, float)
    elif point_positions:
        o = point_positions[0]
    else:
        o = np.zeros(3)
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
    ka, kd, ks = (np.asarray(c, float) for c in (material.ka, material.kd, material.ks))
    for light in lights:
        if isinstance(light, PointLight):
            pos = np.asarray(light.position, float)
            L, dl = _unit_rows(pos - P)
            with np.errstate(divide="ignore", invalid="ignore"):
                dL = u * (4 + np.where(dl > 0, (rP + np.linalg.norm(pos - o)) / dl, np.inf))
        elif isinstance(light, DirectionalLight):
            L = np.broadcast_to(-np.asarray(light.direction, float) / np.linalg.norm(light.direction), P.shape)
            dL = np.full(len(P), 2 * u)
        else:
            continue
        d = kd * np.asarray(light.Ld) * light.intensity  # (3,)
        s = ks * np.asarray(light.Ls) * light.intensity
        ndl = np.einsum("ij,ij->i", N, L)
        dNL = np.minimum(dN + dL + 3 * u, 2.0)
        R = 2 * ndl[:, None] * N - L
        vr = np.einsum("ij,ij->i", np.broadcast_to(V, P.shape), R)
        v_zero = ~np.any(np.broadcast_to(V, P.shape) != 0, axis=1)
        vr = np.where(v_zero, 0.0, vr)  # V = 0: V·R = 0 (model.py)
        dA = np.minimum(dV + 3 * dL + 4 * dN + 30 * u, np.pi)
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
