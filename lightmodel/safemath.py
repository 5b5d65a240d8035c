"""Safe arithmetic for the lighting model, named once and used everywhere.

Defines
-------
normalize_rows
    Unit vectors of the columns of a (3, m) array, robust for any non-zero
    length (1e-30 to 1e30, float32 included) and exactly zero for zero input.
specular_factor
    ``max(V·R, 0)^ns`` computed from ``h = 1 - V·R = |V - R|²/2`` as
    ``exp(ns·log1p(-h))``, with ``0^0 = 1`` and no NaN for any input.
log1p_accurate
    ``log(1 + x)`` for x in [-1, 0], accurate for small x (Goldberg's identity).
dot3, unit
    Dot products along an axis of length 3; one vector scaled to length 1.

The shaders have their own safe functions for the same two jobs
(``glsl/common.glsl``, ``glsl/specular.glsl``), written for float32 on the GPU
rather than as a copy of these; they are tested against this module to stated
tolerances, not bit for bit:

- ``lm_normalize`` divides by the square root of the squared length, without
  the scaling by the largest component that :func:`normalize_rows` falls back
  to, so in float32 a vector shorter than about 1e-19 or longer than about
  1e19 becomes zero there (and a unit vector here). The vectors a shader
  normalises are far inside that range.
- ``lm_specular`` takes V and R and forms ``q = |V - R|² = 2h`` itself. Where
  :func:`lightmodel.tolerance.needs_precise_specular` says the plain form is
  enough (ns below about 5000) it is ``pow(1 - q/2, ns)``, within
  :func:`lightmodel.tolerance.pow_specular_error` of :func:`specular_factor`;
  above, ``exp2(ns·log2(1 - h))``, where ``log2(1 - h)`` comes from the series
  ``-(h + h²/2 + h³/3)/ln 2`` below h = 1/32 and from ``log2`` above it. GLSL
  has no ``log1p``, and the shaders do not use :func:`log1p_accurate`'s
  identity: it needs ``log(u)`` accurate relative to its value near u = 1,
  where GLSL bounds ``log2``'s error only in absolute terms (2^-21).

Why ``|V - R|²/2``: near the centre of a highlight V·R is within a few ulp of 1,
so ``(V·R)^ns`` computed from the dot product has an error of about
``ns·eps``: for ns = 1e6 in float32 that is ~0.06, the whole 8-bit range of a
highlight. With unit V and R, ``1 - V·R = |V - R|²/2`` exactly, and the
difference ``V - R`` is small there and computed with small absolute error, so
the error of the factor falls to about ``sqrt(2·ns)·eps`` (1e-4 at ns = 1e6).
"""

from __future__ import annotations

import numpy as np

__all__ = ["dot3", "normalize_rows", "specular_factor", "log1p_accurate", "unit"]


def dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot products along axis -2 (of length 3) of two (..., 3, m) arrays."""
    d = a[..., 0, :] * b[..., 0, :]
    d += a[..., 1, :] * b[..., 1, :]
    d += a[..., 2, :] * b[..., 2, :]
    return d


def normalize_rows(v: np.ndarray) -> np.ndarray:
    """Normalise the columns of a (3, m) (or (k, 3, m)) float array in place and return it.

    Fast path: when every squared length lies safely inside the dtype's range,
    divide by the square root of the squared length. Otherwise (lengths below
    about 1e-18 or above 1e18 in float32, zero vectors, subnormals) the robust
    path first divides each vector by its largest absolute component (so
    squaring can neither overflow nor underflow), then by the length of the
    result, which lies in [1, sqrt(3)]. An exactly zero vector stays zero.

    Examples
    --------
    >>> import numpy as np
    >>> v = np.array([[3e-30, 0.0], [4e-30, 0.0], [0.0, 0.0]], dtype=np.float32)
    >>> normalize_rows(v).T.tolist()
    [[0.6000000238418579, 0.800000011920929, 0.0], [0.0, 0.0, 0.0]]
    """
    if v.size == 0:
        return v
    info = np.finfo(v.dtype)
    with np.errstate(over="ignore", under="ignore"):
        l2 = dot3(v, v)
    # Squares are exact to rounding only if neither they nor their sum left the
    # normal range: require a margin of 2**10 on both sides.
    if l2.min() > info.tiny * 1024 and l2.max() < info.max / 1024:
        np.sqrt(l2, out=l2)
        np.divide(1, l2, out=l2)
        v *= l2[..., None, :]
        return v
    return _normalize_rows_robust(v)


def _normalize_rows_robust(v: np.ndarray) -> np.ndarray:
    s = np.abs(v[..., 0, :])
    np.maximum(s, np.abs(v[..., 1, :]), out=s)
    np.maximum(s, np.abs(v[..., 2, :]), out=s)
    np.copyto(s, 1, where=s == 0)  # zero vectors: divide by 1, stay zero
    v /= s[..., None, :]
    # After dividing by the largest component, that component is exactly +-1,
    # so l2 is in [1, 3] for every non-zero vector and 0 for zero vectors.
    l2 = dot3(v, v)
    np.maximum(l2, 1, out=l2)
    np.sqrt(l2, out=l2)
    v /= l2[..., None, :]
    return v


def log1p_accurate(x: np.ndarray) -> np.ndarray:
    """``log(1 + x)`` accurate for small ``x``, for x in [-1, 0].

    Uses Goldberg's identity ``log1p(x) = log(u)·x/(u - 1)`` with ``u = 1 + x``
    (exactly ``x`` where ``u == 1``): a few ulp from ``numpy.log1p`` in float32
    and float64. The shaders compute their logarithm otherwise (a series near
    1, see the module's notes). ``x = -1`` gives ``-inf``.
    """
    u = 1 + x
    d = u - 1
    exact = d == 0
    np.copyto(d, 1, where=exact)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.log(u)
        out *= x
        out /= d
    np.copyto(out, x, where=exact)
    return out


def specular_factor(h: np.ndarray, ns: float, lit: np.ndarray) -> np.ndarray:
    """The specular factor ``max(V·R, 0)^ns`` where ``lit``, else 0.

    Parameters
    ----------
    h : ndarray
        ``1 - V·R``, computed as ``|V - R|²/2``; values >= 1 mean V·R <= 0.
        Overwritten.
    ns : float
        Shininess, >= 0. ``ns = 0`` gives 1 wherever ``lit`` (``0^0 = 1``).
    lit : ndarray of bool
        Where N·L > 0 (the specular term exists only there).

    Returns
    -------
    ndarray
        In [0, 1], never NaN.

    Examples
    --------
    >>> import numpy as np
    >>> h = np.array([0.0, 0.5, 1.0, 2.0])
    >>> specular_factor(h.copy(), 2.0, np.array([True, True, True, True])).tolist()
    [1.0, 0.25, 0.0, 0.0]
    >>> specular_factor(h.copy(), 0.0, np.array([True, False, True, True])).tolist()
    [1.0, 0.0, 1.0, 1.0]
    """
    if ns == 0:
        return lit.astype(h.dtype)
    # The factor is 0 outside the lit side and where V·R <= 0 (h >= 1): evaluate
    # log and exp only where it is not, when that is a minority of the points.
    where = lit & (h < 1)
    count = int(np.count_nonzero(where))
    if count < 0.6 * where.size:
        out = np.zeros(h.shape, dtype=h.dtype)
        if count:
            idx = np.flatnonzero(where)
            out.flat[idx] = _lobe(h.ravel()[idx], ns)
        return out
    np.minimum(h, 1, out=h)
    f = _lobe(h, ns)
    f *= lit
    return f


def _lobe(h: np.ndarray, ns: float) -> np.ndarray:
    """``(1 - h)^ns`` for h in [0, 1] and ns > 0, as ``exp(ns·log1p(-h))``; h is overwritten."""
    np.negative(h, out=h)
    f = log1p_accurate(h)
    # A positive ns must stay positive in the working dtype (1e-50 would round
    # to 0 in float32, and 0·log(0) is NaN): use at least the smallest normal.
    f *= max(h.dtype.type(ns), np.finfo(h.dtype).tiny)
    with np.errstate(under="ignore"):
        np.exp(f, out=f)
    return f


def unit(v: np.typing.ArrayLike) -> np.ndarray:
    """One vector scaled to length 1, in float64, for any finite non-zero input (no overflow or
    underflow: it is scaled by its largest component first).

    Examples
    --------
    >>> unit([0.0, 3e200, 4e200]).tolist()
    [0.0, 0.6, 0.8]
    """
    a = np.asarray(v, dtype=np.float64)
    a = a / np.abs(a).max()
    return np.asarray(a / np.linalg.norm(a))
