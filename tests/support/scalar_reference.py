"""A slow scalar evaluation of the lighting model, written straight from the formula.

Independent of lightmodel's NumPy code: plain Python floats (float64), ``math``
only, one point at a time, the textbook expression with no reformulation. Used
as the oracle in tests.
"""

from __future__ import annotations

import math


def _unit(v):
    # Exact scaling first so that tiny/huge vectors don't under/overflow.
    m = max(abs(c) for c in v)
    if m == 0:
        return (0.0, 0.0, 0.0)
    w = [c / m for c in v]
    n = math.sqrt(sum(c * c for c in w))
    return tuple(c / n for c in w)


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b, strict=True))


def shade_point(p, n, material, lights, eye=None, view_direction=None, color=None):
    """RGB at one point, by the formula term by term (float64 scalars)."""
    p = [float(c) for c in p]
    N = _unit([float(c) for c in n])
    if eye is not None:
        V = _unit([float(e) - pc for e, pc in zip(eye, p, strict=True)])
    else:
        V = _unit([-float(c) for c in view_direction])
    c = [1.0, 1.0, 1.0] if color is None else [float(x) for x in color]
    out = [0.0, 0.0, 0.0]
    for light in lights:
        i = light.intensity
        for ch in range(3):
            out[ch] += i * material.ka[ch] * c[ch] * light.La[ch]
        if light.kind == "ambient":
            continue
        if light.kind == "directional":
            L = _unit([-float(d) for d in light.direction])
        else:
            L = _unit([lp - pc for lp, pc in zip(light.position, p, strict=True)])
        ndl = _dot(N, L)
        R = [2 * ndl * nc - lc for nc, lc in zip(N, L, strict=True)]
        vr = max(_dot(V, R), 0.0)
        if material.ns == 0:
            spec = 1.0
        else:
            spec = vr ** material.ns if vr > 0 else 0.0
        for ch in range(3):
            out[ch] += i * material.kd[ch] * c[ch] * light.Ld[ch] * max(ndl, 0.0)
            if ndl > 0:
                out[ch] += i * material.ks[ch] * light.Ls[ch] * spec
    return [min(max(x, 0.0), 1.0) for x in out]
