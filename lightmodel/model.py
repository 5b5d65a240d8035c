"""The lighting model in NumPy: the definition every backend is tested against.

Defines
-------
shade
    Colours of points with normals under a material and lights.
shade_terms
    The same, split into its view-independent part (ambient + diffuse, times
    the point colours) and its view-dependent part (specular), unclamped, for
    backends that cache the former while only the camera moves.

The model, per point and RGB channel::

    I = Σ_lights intensity·[ ka·La + kd·Ld·max(N·L, 0) + ks·Ls·max(V·R, 0)^ns ]

with the specular term only where N·L > 0, N = unit(normal),
L = unit(P_light − P) (point lights) or −unit(direction) (directional lights),
V = unit(eye − P) or −unit(view_direction) (a viewer at infinity),
R = 2(N·L)N − L, and the sum clamped to [0, 1]. Optional per-point colours c
multiply ka and kd (as VTK applies scalar colours); ks is unchanged.

With ``Material(specular_model="blinn")`` the specular factor is Blinn's,
``max(N·H, 0)^ns`` with H = unit(L + V) (still only where N·L > 0). A
:class:`~lightmodel.HemisphereLight` adds ``ka·La(N)`` with
``La(N) = intensity·(sky·(1 + N·û)/2 + ground·(1 − N·û)/2)``, û = unit(up), and
no diffuse or specular term. The lights come to the engines as one
:class:`~lightmodel.plan.LightPlan` (colours folded once).

Point and spot lights may fade: their diffuse and specular terms are
multiplied by ``f = att·spot`` with ``att = 1/(a0 + a1·d + a2·d²)`` at distance
d (ambient is not attenuated) and, for a :class:`~lightmodel.SpotLight` with
axis a, ``spot = (−L·a)^exponent`` where ``−L·a >= cos(cone_angle)`` and 0
outside: VTK's positional lights (``vtkGLSLModLight.cxx``). Lights without
attenuation or cone cost nothing extra: they stay in the batched groups.

``color_space="linear"`` (opt-in): every colour input (ka, kd, ks, La, Ld, Ls
and the per-point colours) is decoded from sRGB to linear light, the model
is evaluated and clamped in linear light, and the result is encoded back to
sRGB. The default ``"srgb"`` lights display values directly, as VTK does.
Intensities are not colours and are not decoded.

Lights in ``frame="camera"`` must be placed first with
:func:`lightmodel.frames.lights_in_world`.

Implementation notes
--------------------
* Two engines evaluate the same formula: this module's NumPy code (the
  definition) and, when numba is installed (the ``fast`` extra), the compiled
  kernel of :mod:`lightmodel.kernel`, tested against it. ``LIGHTMODEL_ENGINE``
  (``auto``, ``numba``, ``numpy``) chooses; ``LIGHTMODEL_THREADS`` sets the
  threads chunks run on (:mod:`lightmodel.threads`, one pool kept per process). Dask inputs go to :mod:`lightmodel.lazy` (lazy, one
  block per chunk of points).
* The NumPy code works in chunks of :data:`CHUNK` points, component-wise on (3, m)
  arrays, so the extra memory stays bounded (a few MB per chunk) whatever n.
  The kernel's working set is fixed, so it takes one chunk per thread, of at
  most :data:`KERNEL_CHUNK` points.
* Only the terms the scene needs are evaluated: no specular pass when every
  ks·Ls·intensity is zero, no diffuse pass for lights with kd·Ld·intensity
  zero, no per-point work for the ambient term (a constant) and no
  per-point L for directional lights.
* Degenerate input has a defined meaning, never NaN: a zero normal gives the
  ambient part alone; a light exactly at the point drops its diffuse and
  specular terms (L = 0); an eye exactly at the point gives V = 0, so
  V·R = 0 and the specular factor is 0 for ns > 0 and 1 for ns = 0.
* In float32, positions are made relative to the eye (or the first point
  light) in float64 before rounding, so data far from the origin keeps its
  precision, and all differences are taken between half-coordinates so they
  cannot overflow.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from typing import Any, Literal, TypeAlias, cast, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import kernel, lazy, threads
from .color import RGB
from .options import COLOR_SPACES, check_choice
from .plan import DirectionalTerm, FalloffTerm, LightPlan, PointTerm, light_plan
from .safemath import dot3, normalize_rows, specular_factor, unit
from .scene import Light, Material, as_lights, as_material, vector3

__all__ = ["shade", "shade_terms", "shade_sides", "shade_facing", "has_specular", "CHUNK", "COLOR_SPACES"]

#: Points evaluated per chunk; keeps the working set in cache and memory bounded.
CHUNK = 65536
#: The most points one call of the compiled kernel takes (its working set is fixed; only dtype
#: conversions of the inputs scale with it).
KERNEL_CHUNK = 1 << 20

#: What :func:`_validate` returns: points, normals, material, lights, eye, view_direction, colors.
_Validated: TypeAlias = tuple[np.ndarray, np.ndarray, Material, tuple[Light, ...], np.ndarray | None,
                              np.ndarray | None, np.ndarray | None]
#: The dtype the model evaluates in (float32 or float64).
_FloatDType: TypeAlias = np.dtype[np.floating[Any]]
#: How a caller names it: ``np.float32``, ``np.float64`` or their dtypes.
_FloatDTypeLike: TypeAlias = type[np.floating[Any]] | np.dtype[np.floating[Any]]
#: A fall-off light as its batch evaluates it: (attenuation or None, unit axis or None, cos(cone) or None, exponent).
_Falloff: TypeAlias = tuple[tuple[float, ...] | None, np.ndarray | None, Any, float]


# --------------------------------------------------------------------------- validation
def _as_points_array(a: ArrayLike | None, name: str) -> np.ndarray:
    if a is None:
        raise TypeError(f"{name} must be an (n, 3) array, got None")
    arr = np.asarray(a)
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating)):
        raise TypeError(f"{name} must be a real numeric (n, 3) array, got dtype {arr.dtype}")
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name} must have shape (n, 3), got shape {arr.shape}")
    return arr


def _check_finite_chunked(arr: np.ndarray, name: str, *, unit: bool = False, offset: int = 0) -> None:
    """Raise naming ``name`` and the first bad row (counted from ``offset``) for NaN/Inf or, with ``unit``, values outside [0, 1]."""
    if not np.issubdtype(arr.dtype, np.floating):
        if unit and arr.size and (arr.min() < 0 or arr.max() > 1):
            raise ValueError(f"{name} must lie in [0, 1]; found values from {arr.min()} to {arr.max()}")
        return
    for s in range(0, len(arr), 4 * CHUNK):
        c = arr[s : s + 4 * CHUNK]
        s += offset
        # One pass first: NaN and ±Inf make the sum non-finite; a finite sum proves the chunk finite
        # (a sum that overflows from finite values only sends it to the exact check).
        with np.errstate(over="ignore", invalid="ignore"):
            total = np.add.reduce(c, axis=None)
        ok = True if np.isfinite(total) else np.isfinite(c)
        if not np.all(ok):
            i, j = np.argwhere(~ok)[0]
            raise ValueError(f"{name} must be finite; {name}[{s + i}, {j}] is {c[i, j]}")
        if unit and (c.min() < 0 or c.max() > 1):
            bad = np.argwhere((c < 0) | (c > 1))[0]
            raise ValueError(
                f"{name} must lie in [0, 1]; {name}[{s + bad[0]}, {bad[1]}] is {c[bad[0], bad[1]]}"
            )


def _as_vector(v: ArrayLike, name: str, *, nonzero: bool = False) -> NDArray[np.float64]:
    return np.array(vector3(v, name, nonzero=nonzero))


def _validate(points: ArrayLike, normals: ArrayLike, material: Material, lights: Light | Iterable[Light],
              eye: ArrayLike | None, view_direction: ArrayLike | None, colors: ArrayLike | None,
              offset: int = 0, *, check_values: bool = True) -> _Validated:
    """Check everything; with ``check_values=False`` all but the arrays' values (see :func:`_check_values`)."""
    material = as_material(material)
    lights = as_lights(lights)
    for i, light in enumerate(lights):
        if getattr(light, "frame", "world") != "world":
            raise ValueError(
                f"lights[{i}] is in frame={light.frame!r}: place camera lights in the world first with "
                "lightmodel.lights_in_world(lights, camera)"
            )
    points = _as_points_array(points, "points")
    normals = _as_points_array(normals, "normals")
    if len(points) != len(normals):
        raise ValueError(f"points and normals must have the same length, got {len(points)} and {len(normals)}")
    if colors is not None:
        colors = _as_points_array(colors, "colors")
        if len(colors) != len(points):
            raise ValueError(f"colors must have one row per point ({len(points)}), got {len(colors)}")
    if (eye is None) == (view_direction is None):
        raise ValueError(
            "give exactly one of eye (a camera position) and view_direction (a viewer at infinity), "
            f"got eye={eye!r} and view_direction={view_direction!r}"
        )
    eye = None if eye is None else _as_vector(eye, "eye")
    if view_direction is not None:
        view_direction = _as_vector(view_direction, "view_direction", nonzero=True)
    if check_values:
        _check_values(points, normals, colors, offset)
    return points, normals, material, lights, eye, view_direction, colors


def _check_values(points: np.ndarray, normals: np.ndarray, colors: np.ndarray | None, offset: int = 0,
                  which: int = kernel.SUSPECT_POINTS | kernel.SUSPECT_NORMALS | kernel.SUSPECT_COLORS) -> None:
    """Raise for the first NaN/Inf in points, then normals, then colors (or a colour outside [0, 1]).

    ``which`` (``kernel.SUSPECT_*`` bits) limits the check to those arrays.
    """
    if which & kernel.SUSPECT_POINTS:
        _check_finite_chunked(points, "points", offset=offset)
    if which & kernel.SUSPECT_NORMALS:
        _check_finite_chunked(normals, "normals", offset=offset)
    if colors is not None and which & kernel.SUSPECT_COLORS:
        _check_finite_chunked(colors, "colors", unit=True, offset=offset)


def _result_dtype(points: np.ndarray, normals: np.ndarray) -> _FloatDType:
    small = (np.float16, np.float32)
    if points.dtype.type in small and normals.dtype.type in small:
        return np.dtype(np.float32)
    return np.dtype(np.float64)


# --------------------------------------------------------------------------- evaluation
class _Batch:
    """Lights of one group of the plan, batched: per-point work runs once for the whole batch.

    ``vec`` is (k, 3): half-coordinates of point lights (relative to the evaluation's
    origin) or the unit vectors L = -unit(direction) of directional lights.
    ``d`` and ``s`` are (3, k): kd·Ld·intensity and ks·Ls·intensity per light
    (columns of zeros where a light has no such term); ``spec`` indexes the
    lights that have a specular term. A fall-off light is a batch of its own (``falloff``).
    """

    def __init__(self, positional: bool, vecs: Sequence[ArrayLike], ds: Sequence[ArrayLike],
                 ss: Sequence[ArrayLike], dtype: _FloatDType, falloff: _Falloff | None = None) -> None:
        self.positional = positional
        self.vec = np.array(vecs, dtype=dtype).reshape(-1, 3)
        self.d = np.array(ds, dtype=dtype).reshape(-1, 3).T.copy()
        s = np.array(ss, dtype=dtype).reshape(-1, 3)
        self.spec = np.flatnonzero(s.any(axis=1))
        self.all_spec = len(self.spec) == len(s)
        self.s = s[self.spec].T.copy()
        self.any_diffuse = bool(self.d.any())
        self.extra = falloff  # (attenuation or None, unit spot axis or None, cos(cone), exponent): one light

    def falloff(self, D: np.ndarray, L: np.ndarray) -> np.ndarray | None:
        """``att·spot`` per point, (1, m), from D = half(P_light − P) and L = unit(D)."""
        att, axis, cos_cut, exponent = cast(_Falloff, self.extra)  # set: falloff runs for batches with an extra
        dt = L.dtype
        f = None
        if att is not None:
            a0, a1, a2 = (dt.type(a) for a in att)
            dist = dot3(D, L)  # |D|, D in half-coordinates
            dist *= dt.type(2)
            with np.errstate(over="ignore", divide="ignore"):
                denom = a2 * dist
                denom += a1
                denom *= dist
                denom += a0
                f = np.divide(1, denom, out=np.zeros_like(denom), where=denom > 0)
        if axis is not None:
            cd = -dot3(L, axis[None, :, None])  # cos of the angle between the axis and P - P_light
            inside = cd >= cos_cut
            spot = np.zeros_like(cd)
            if exponent == 0:
                spot[inside] = 1
            else:
                spot[inside] = np.power(cd[inside], dt.type(exponent))
            f = spot if f is None else f * spot
        return f

    def __len__(self) -> int:
        return len(self.vec)


def _lobe_argument(Nt: np.ndarray, L: np.ndarray, ndl: np.ndarray, V: np.ndarray, blinn: bool) -> np.ndarray:
    """``h = 1 − cos`` of the specular lobe per light and point, (k, m), from unit N (3, m), L (k, 3, m or 1),
    N·L (k, m) and V (3, m or 1): the rule of the specular vectors (the factor is ``(1 − h)^ns``).

    Phong: ``1 − V·R = |V − R|²/2`` with R = 2(N·L)N − L. Blinn: ``1 − N·H = |N − H|²/2`` with
    H = unit(L + V), and h = 1 where L + V = 0 (no half vector: N·H = 0). Both are exact for unit
    vectors and accurate near the peak, where ``1 − dot`` would lose the digits that matter.
    """
    dt = Nt.dtype
    if blinn:
        H = normalize_rows(L + V)
        W = Nt[None] - H
        h = dot3(W, W)
        h *= dt.type(0.5)
        np.copyto(h, 1, where=(H[:, 0] == 0) & (H[:, 1] == 0) & (H[:, 2] == 0))
        return h
    W = Nt[None] * (-2 * ndl)[:, None, :]
    W += L
    W += V
    h = dot3(W, W)
    h *= dt.type(0.5)
    return h


class _Evaluation:
    """A :class:`~lightmodel.plan.LightPlan` made ready for the NumPy model in one dtype, for one eye."""

    def __init__(self, plan: LightPlan, eye: np.ndarray | None, view_direction: np.ndarray | None,
                 dtype: _FloatDType) -> None:
        self.plan = plan
        self.dtype = dt = np.dtype(dtype)
        self.ns = plan.ns
        self.blinn = plan.specular_model == "blinn"
        # float32: positions relative to a float64 origin near the scene, rounded afterwards.
        self.origin = plan.origin(eye) if dt == np.float32 else None
        o = self.origin if self.origin is not None else np.zeros(3)
        self.vectors: dict[int, np.ndarray] = {}  # per term (by scene index): its half-position or unit L
        batches: dict[bool, tuple[list[np.ndarray], list[RGB], list[RGB]]] = {True: ([], [], []), False: ([], [], [])}
        for t in plan.lit:
            if isinstance(t, DirectionalTerm):
                vec = -unit(t.direction)
            else:
                vec = (np.asarray(cast(PointTerm, t).position, float) - o) * 0.5
            self.vectors[t.index] = vec
            if not isinstance(t, FalloffTerm):
                b = batches[not isinstance(t, DirectionalTerm)]
                b[0].append(vec)
                b[1].append(t.d)
                b[2].append(t.s)
        # the batched groups first (point, then directional), then one batch per fall-off light
        self.groups = [_Batch(k, *b, dt) for k, b in batches.items() if b[0]]
        self.falloffs: dict[int, _Falloff] = {}
        for t in plan.falloff:
            spot = t.spot
            extra = self.falloffs[t.index] = (
                t.attenuation,
                None if spot is None else unit(spot.axis).astype(dt),
                None if spot is None else dt.type(spot.cos_cut),
                1.0 if spot is None else spot.exponent,
            )
            self.groups.append(_Batch(True, [self.vectors[t.index]], [t.d], [t.s], dt, extra))
        self.ambient = np.asarray(plan.kaLa, dtype=np.float64).astype(dt)
        # hemisphere lights: (unit up, ka·sky·i, ka·ground·i), each (3, 1)
        self.hemispheres = [tuple(np.asarray(v, dtype=np.float64).astype(dt)[:, None]
                                  for v in (unit(t.up), t.ka_sky, t.ka_ground)) for t in plan.hemisphere]
        self.any_specular = plan.any_specular
        self.eye_h = None if eye is None else ((np.asarray(eye, float) - o) * 0.5).astype(dt)
        self.v_const = None if view_direction is None else (-unit(view_direction)).astype(dt)
        self.n_lights = sum(len(g) for g in self.groups)

    def chunk_size(self) -> int:
        # Keep the (k, 3, m) working arrays of a chunk in cache.
        return max(2048, CHUNK // max(1, self.n_lights))

    def _needs_positions(self, want_ad: bool, want_s: bool) -> bool:
        point_used = any(g.positional and ((want_ad and g.any_diffuse) or (want_s and len(g.spec))) for g in self.groups)
        return point_used or (want_s and self.eye_h is not None)

    def evaluate(self, P: np.ndarray, N: np.ndarray, C: np.ndarray | None, terms: str, out: np.ndarray) -> None:
        """Evaluate one chunk; P, N, C are (m, 3) views, out an (m, 3) view."""
        dt = self.dtype
        m = len(P)
        want_ad = terms != "view_dependent"
        want_s = terms != "view_independent" and self.any_specular
        Nt = normalize_rows(np.array(N.T, dtype=dt))  # (3, m)
        Ph: Any = None  # (3, m) half-coordinates, set whenever a term needs positions
        if self._needs_positions(want_ad, want_s):
            if self.origin is not None:
                Ph = (P.T - self.origin[:, None]).astype(dt)
            else:
                Ph = np.array(P.T, dtype=dt)
            Ph *= dt.type(0.5)  # half-coordinates: differences cannot overflow
        V = None
        v_zero = None  # eye exactly at the point: V = 0, V·R = 0
        if want_s:
            if self.eye_h is not None:
                V = normalize_rows(self.eye_h[:, None] - Ph)
                v_zero = (V[0] == 0) & (V[1] == 0) & (V[2] == 0)
                if not v_zero.any():
                    v_zero = None
            else:
                V = cast(np.ndarray, self.v_const)[:, None]  # set: no eye, so a view direction
        res = np.empty((3, m), dtype=dt)
        res[:] = self.ambient[:, None] if want_ad else 0
        if want_ad:
            for up, sky, ground in self.hemispheres:  # ka·(sky·(1 + N·û)/2 + ground·(1 − N·û)/2)
                d = dot3(Nt, up)
                res += sky * ((1 + d) * dt.type(0.5))
                res += ground * ((1 - d) * dt.type(0.5))
        S = np.zeros((3, m), dtype=dt) if want_s else None
        for g in self.groups:
            use_d = want_ad and g.any_diffuse
            use_s = want_s and len(g.spec) > 0
            if not (use_d or use_s):
                continue
            if not g.positional:
                L = g.vec[:, :, None]  # (k, 3, 1)
                ndl = g.vec @ Nt  # (k, m)
            else:
                D = g.vec[:, :, None] - Ph[None]  # (k, 3, m)
                L = normalize_rows(D.copy() if g.extra is not None else D)
                ndl = dot3(L, Nt[None])
            f = g.falloff(D, L) if g.extra is not None else None
            if use_d:
                lit = np.maximum(ndl, 0)
                if f is not None:
                    lit *= f
                res += g.d @ lit
            if use_s:
                if not g.all_spec:
                    ndl, L = ndl[g.spec], L[g.spec]
                h = _lobe_argument(Nt, L, ndl, cast(np.ndarray, V), self.blinn)  # V: set where want_s
                if v_zero is not None:
                    # both forms hold for unit V only; V = 0 means no highlight (h = 1)
                    np.copyto(h, 1, where=v_zero)
                sf = specular_factor(h, self.ns, ndl > 0)
                if f is not None:
                    sf *= f
                S += g.s @ sf
        if want_ad and C is not None:
            res *= C.T
        if S is not None:
            res += S
        if terms == "all":
            np.clip(res, 0, 1, out=res)
        out[...] = res.T


#: How :func:`shade` evaluates (``LIGHTMODEL_ENGINE``): ``"auto"`` (default) uses the compiled kernel
#: when numba is installed (the ``fast`` extra) and NumPy otherwise; ``"numba"`` requires the kernel;
#: ``"numpy"`` always uses the NumPy code, the definition.
ENGINES = ("auto", "numba", "numpy")


def _engine() -> str:
    """The engine ``LIGHTMODEL_ENGINE`` asks for, resolved to ``"numba"`` or ``"numpy"``."""
    env = os.environ.get("LIGHTMODEL_ENGINE", "").strip() or "auto"
    if env not in ENGINES:
        raise ValueError(f"LIGHTMODEL_ENGINE must be one of {', '.join(map(repr, ENGINES))}, got {env!r}")
    if env == "auto":
        return "numba" if kernel.available() else "numpy"
    if env == "numba" and not kernel.available():
        raise ImportError("LIGHTMODEL_ENGINE='numba' needs numba: pip install 'lightmodel[fast]'")
    return env


@overload
def _run(points: np.ndarray, normals: np.ndarray, material: Material, lights: Sequence[Light], eye: np.ndarray | None,
         view_direction: np.ndarray | None, colors: np.ndarray | None, terms: str, engine: str | None = ...,
         two_sided: Literal[False] = ..., dtype: _FloatDTypeLike | None = ...,
         verify_offset: int | None = ..., facing: Literal[False] = ..., color_space: str = ...) -> np.ndarray: ...
@overload
def _run(points: np.ndarray, normals: np.ndarray, material: Material, lights: Sequence[Light], eye: np.ndarray | None,
         view_direction: np.ndarray | None, colors: np.ndarray | None, terms: str, engine: str | None = ...,
         two_sided: Literal[False] = ..., dtype: _FloatDTypeLike | None = ...,
         verify_offset: int | None = ..., *, facing: Literal[True],
         color_space: str = ...) -> tuple[np.ndarray, NDArray[np.bool_]]: ...
@overload
def _run(points: np.ndarray, normals: np.ndarray, material: Material, lights: Sequence[Light], eye: np.ndarray | None,
         view_direction: np.ndarray | None, colors: np.ndarray | None, terms: str, engine: str | None = ..., *,
         two_sided: Literal[True], dtype: _FloatDTypeLike | None = ...,
         verify_offset: int | None = ..., facing: Literal[False] = ...,
         color_space: str = ...) -> tuple[np.ndarray, np.ndarray]: ...
def _run(points: np.ndarray, normals: np.ndarray, material: Material, lights: Sequence[Light], eye: np.ndarray | None,
         view_direction: np.ndarray | None, colors: np.ndarray | None, terms: str, engine: str | None = None,
         two_sided: bool = False, dtype: _FloatDTypeLike | None = None,
         verify_offset: int | None = None, facing: bool = False,
         color_space: str = "srgb") -> np.ndarray | tuple[np.ndarray, np.ndarray | None] | tuple[np.ndarray, np.ndarray]:
    """The model on validated arrays: ``out``, or ``(out, out_back)`` with ``two_sided`` (see :func:`shade_sides`).

    ``dtype`` (float32 or float64) overrides the working and result dtype the inputs imply.
    With ``verify_offset`` (rows counted from it in messages), the arrays' values are not
    checked yet (:func:`_validate` with ``check_values=False``): checked here, by the kernel as
    it reads them where it runs, so nothing is returned for bad input either way.
    With ``facing``: ``(out, facing)``, each point lit on its side that faces the viewer (see
    :func:`shade_facing`). ``color_space`` is the one the plan folds the colours in (the
    per-point ``colors`` are decoded already: :func:`_to_linear`).
    """
    if engine is None:
        engine = _engine()
    if verify_offset is not None and engine != "numba":
        _check_values(points, normals, colors, verify_offset)
        verify_offset = None
    workers = threads.count()
    dtype = _result_dtype(points, normals) if dtype is None else np.dtype(dtype)
    lp = light_plan(material, lights, color_space)
    n = len(points)
    out = np.empty((n, 3), dtype=dtype)
    back = np.empty((n, 3), dtype=dtype) if two_sided else None
    fmask = np.empty(n, np.bool_) if facing else None
    if terms == "view_dependent" and not lp.any_specular and not facing:
        if verify_offset is not None:
            _check_values(points, normals, colors, verify_offset)
        out[:] = 0
        if back is not None:
            back[:] = 0
        return (out, back) if two_sided else out
    suspects: list[int] = []  # what each kernel call leaves to check (kernel.SUSPECT_* bits)
    if engine == "numba":
        packed = kernel.pack(lp, dtype, eye, view_direction)
        # The kernel's memory does not grow with the chunk: one chunk per thread (each call and
        # hand-over costs time), cut at KERNEL_CHUNK rows to bound the copies of inputs it converts.
        step = min(KERNEL_CHUNK, max(CHUNK, -(-n // workers)))

        def evaluate(P: np.ndarray, N: np.ndarray, C: np.ndarray | None, o: np.ndarray,
                     ob: np.ndarray | None, fm: np.ndarray | None) -> None:
            suspects.append(kernel.evaluate(packed, P, N, C, terms, o, ob, fm))
    else:
        plan = _Evaluation(lp, eye, view_direction, dtype)
        step = plan.chunk_size()

        def evaluate(P: np.ndarray, N: np.ndarray, C: np.ndarray | None, o: np.ndarray,
                     ob: np.ndarray | None, fm: np.ndarray | None) -> None:
            if fm is not None:  # the definition of the side facing the viewer
                d = np.einsum("ij,ij->i", N, eye - P) if eye is not None else N @ -unit(cast(np.ndarray, view_direction))
                np.greater_equal(d, 0, out=fm)
                N = np.where(fm[:, None], N, -N)
            plan.evaluate(P, N, C, terms, o)
            if ob is not None:  # the definition of the back side: the same model with -N
                plan.evaluate(P, -N, C, terms, ob)

    def work(s: int) -> None:
        e = min(n, s + step)
        evaluate(points[s:e], normals[s:e], None if colors is None else colors[s:e], out[s:e],
                 None if back is None else back[s:e], None if fmask is None else fmask[s:e])

    # NumPy releases the GIL inside ufuncs and the kernel runs without it, so chunks
    # evaluate in parallel; each writes its own rows of ``out``. Memory: one chunk per worker.
    threads.run(work, range(0, n, step), workers)
    if verify_offset is not None:
        which = 0
        for bits in suspects:
            which |= bits
        if which:  # exact, in order: raises for what is really bad (a conversion's overflow is not)
            _check_values(points, normals, colors, verify_offset, which)
    if fmask is not None:
        return out, fmask
    return (out, back) if two_sided else out


def _check_color_space(color_space: str) -> None:
    check_choice(color_space, "color_space", COLOR_SPACES)


def _to_linear(args: _Validated) -> _Validated:
    """Decode the per-point colours from sRGB display values to linear light (the plan decodes the
    material's and the lights' colours: :func:`lightmodel.plan.light_plan`)."""
    from .color import srgb_to_linear

    points, normals, material, lights, eye, view_direction, colors = args
    if colors is not None:
        colors = srgb_to_linear(np.asarray(colors, dtype=np.float64)).clip(0, 1).astype(_result_dtype(points, normals))
    return points, normals, material, lights, eye, view_direction, colors


def _encode(out: np.ndarray) -> np.ndarray:
    from .color import linear_to_srgb

    return np.clip(linear_to_srgb(out), 0, 1).astype(out.dtype, copy=False)


def shade(points: ArrayLike, normals: ArrayLike, material: Material, lights: Light | Iterable[Light],
          eye: ArrayLike | None = None, *, view_direction: ArrayLike | None = None, colors: ArrayLike | None = None,
          color_space: str = "srgb") -> NDArray[np.floating[Any]]:
    """Evaluate the lighting model at points with normals.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Surface positions P, in the same coordinates as the lights and eye
        (world coordinates for lightmodel's lights).
    normals : array_like, shape (n, 3)
        Surface normals; any non-zero length is fine (they are normalised
        robustly); an exactly zero normal gives the ambient part alone.
    material : Material
        ka, kd, ks and ns.
    lights : Light or sequence of Light
        Their contributions are summed.
    eye : array_like, shape (3,), optional
        Camera position; V = unit(eye − P).
    view_direction : array_like, shape (3,), optional
        For a viewer at infinity (parallel projection): the direction the
        camera looks, V = −unit(view_direction). Give exactly one of ``eye``
        and ``view_direction``.
    colors : array_like, shape (n, 3), optional
        Per-point colours in [0, 1] that multiply ka and kd (ks unchanged),
        as VTK applies mapped scalar colours.
    color_space : {"srgb", "linear"}, optional
        ``"srgb"`` (default): light the colour values as given (display
        values), as VTK does. ``"linear"``: decode colours from sRGB, light in
        linear RGB, encode the result to sRGB.

    Returns
    -------
    ndarray, shape (n, 3)
        RGB in [0, 1]; float32 when points and normals are float32, float64
        otherwise. The inputs are not modified. When any of ``points``,
        ``normals``, ``colors`` is a dask array: a lazy dask array with the
        row chunks of ``points``, each block validated when it is computed.

    Raises
    ------
    TypeError, ValueError
        For wrong types, shapes, counts, NaN/Inf, colours outside [0, 1], both
        or neither of ``eye`` and ``view_direction``; raised before anything
        is returned, with the inputs unchanged.

    Examples
    --------
    A point lit head-on by a white light at distance 1, viewer on the normal:

    >>> import lightmodel as lm
    >>> m = lm.Material(ambient=0.1, diffuse=0.5, specular=0.25, shininess=10)
    >>> light = lm.PointLight((0, 0, 1), ambient=1.0)
    >>> lm.shade([[0, 0, 0]], [[0, 0, 1]], m, light, eye=(0, 0, 5)).round(6).tolist()
    [[0.85, 0.85, 0.85]]

    The same light at 60 degrees from the normal, viewer at infinity:

    >>> import numpy as np
    >>> c = np.cos(np.pi / 3)
    >>> lm.shade([[0, 0, 0]], [[0, 0, 1]], m.replace(specular=0), lm.DirectionalLight((-np.sin(np.pi / 3), 0, -c)),
    ...          view_direction=(0, 0, -1)).round(6).tolist()
    [[0.25, 0.25, 0.25]]

    In linear light, a surface lit at 60 degrees is brighter on screen (half
    the light, encoded), while a fully lit one keeps its colour:

    >>> lm.shade([[0, 0, 0]], [[0, 0, 1]], m.replace(specular=0, ambient=0), lm.DirectionalLight((-np.sin(np.pi / 3), 0, -c)),
    ...          view_direction=(0, 0, -1), color_space="linear").round(4).tolist()
    [[0.3608, 0.3608, 0.3608]]
    """
    _check_color_space(color_space)
    if lazy.is_dask(points, normals, colors):
        return lazy.shade_dask(points, normals, material, lights, eye, view_direction, colors, color_space, "all",
                               _lazy_ops())
    return _shade_arrays(points, normals, material, lights, eye, view_direction, colors, color_space, "all")


def _shade_arrays(points: ArrayLike, normals: ArrayLike, material: Material, lights: Light | Iterable[Light],
                  eye: ArrayLike | None, view_direction: ArrayLike | None, colors: ArrayLike | None, color_space: str,
                  terms: str, offset: int = 0) -> NDArray[np.floating[Any]]:
    """:func:`shade_terms` on in-memory arrays (rows counted from ``offset`` in error messages).

    In sRGB with the kernel, the arrays' values are checked as the kernel reads them (one pass
    over memory fewer); the error for bad input is the same.
    """
    if color_space == "linear":
        args = _validate(points, normals, material, lights, eye, view_direction, colors, offset)
        out = _run(*_to_linear(args), terms=terms, color_space="linear")
        return _encode(out) if terms == "all" else out
    args = _validate(points, normals, material, lights, eye, view_direction, colors, offset, check_values=False)
    return _run(*args, terms=terms, verify_offset=offset)


def shade_terms(
    points: ArrayLike, normals: ArrayLike, material: Material, lights: Light | Iterable[Light],
    eye: ArrayLike | None = None, *, view_direction: ArrayLike | None = None, colors: ArrayLike | None = None,
    terms: str = "all", color_space: str = "srgb",
) -> NDArray[np.floating[Any]]:
    """Evaluate part of the model: ``terms`` is ``"all"`` (clamped, as :func:`shade`),
    ``"view_independent"`` (ambient + diffuse, times ``colors``, unclamped) or
    ``"view_dependent"`` (specular, unclamped).

    With ``color_space="linear"`` the inputs are decoded from sRGB and the two
    partial terms are returned in *linear* light (encode after summing:
    ``linear_to_srgb(clip(a + s, 0, 1))``); ``terms="all"`` is encoded.

    ``clip(view_independent + view_dependent, 0, 1)`` equals ``shade(...)`` up
    to rounding. Backends use this to reuse the view-independent part while only
    the camera moves.

    Examples
    --------
    >>> import lightmodel as lm
    >>> m = lm.Material(diffuse=0.5, specular=0.5, shininess=1)
    >>> args = ([[0, 0, 0]], [[0, 0, 1]], m, lm.PointLight((0, 0, 1)))
    >>> a = shade_terms(*args, eye=(0, 0, 1), terms="view_independent")
    >>> s = shade_terms(*args, eye=(0, 0, 1), terms="view_dependent")
    >>> (a + s).tolist()
    [[1.0, 1.0, 1.0]]
    """
    if terms not in ("all", "view_independent", "view_dependent"):
        raise ValueError(f"terms must be 'all', 'view_independent' or 'view_dependent', got {terms!r}")
    _check_color_space(color_space)
    if terms == "view_independent" and eye is None and view_direction is None:
        view_direction = (0.0, 0.0, -1.0)  # unused by these terms
    if lazy.is_dask(points, normals, colors):
        return lazy.shade_dask(points, normals, material, lights, eye, view_direction, colors, color_space, terms,
                               _lazy_ops())
    return _shade_arrays(points, normals, material, lights, eye, view_direction, colors, color_space, terms)


def has_specular(material: Any, lights: Any) -> bool:
    """Whether any light gives a specular term (ks·Ls·intensity non-zero): whether the colours depend on the eye.

    Examples
    --------
    >>> import lightmodel as lm
    >>> has_specular(lm.Material(specular=0.0), lm.PointLight((0, 0, 1)))
    False
    >>> has_specular(lm.Material(specular=0.5), [lm.AmbientLight(0.2), lm.PointLight((0, 0, 1))])
    True
    """
    return light_plan(as_material(material), as_lights(lights)).any_specular


def _side_args(points: ArrayLike, normals: ArrayLike, material: Material, lights: Light | Iterable[Light],
               eye: ArrayLike | None, view_direction: ArrayLike | None, colors: ArrayLike | None, terms: str,
               color_space: str, validate: bool, dtype: _FloatDTypeLike | None) -> _Validated:
    """The checks of :func:`shade_sides` and :func:`shade_facing`; the validated arguments."""
    if terms not in ("all", "view_independent", "view_dependent"):
        raise ValueError(f"terms must be 'all', 'view_independent' or 'view_dependent', got {terms!r}")
    _check_color_space(color_space)
    if terms == "view_independent" and eye is None and view_direction is None:
        view_direction = (0.0, 0.0, -1.0)  # unused by these terms
    if validate:
        args = _validate(points, normals, material, lights, eye, view_direction, colors)
    else:
        for name, a in (("points", points), ("normals", normals), ("colors", colors)):
            if a is not None and not (isinstance(a, np.ndarray) and a.ndim == 2 and a.shape == (len(cast(np.ndarray, points)), 3)):
                raise ValueError(f"validate=False needs {name} as an (n, 3) array like points, got "
                                 f"{type(a).__name__} of shape {getattr(a, 'shape', None)}")
        small = _validate(np.zeros((1, 3)), np.zeros((1, 3)), material, lights, eye, view_direction, None)
        args = cast(_Validated, (points, normals, *small[2:6], colors))  # arrays: checked just above
    if dtype is not None and np.dtype(dtype) not in (np.dtype(np.float32), np.dtype(np.float64)):
        raise ValueError(f"dtype must be float32, float64 or None, got {dtype!r}")
    return args


def shade_sides(
    points: ArrayLike, normals: ArrayLike, material: Material, lights: Light | Iterable[Light],
    eye: ArrayLike | None = None, *, view_direction: ArrayLike | None = None, colors: ArrayLike | None = None,
    terms: str = "all", color_space: str = "srgb", validate: bool = True, dtype: _FloatDTypeLike | None = None,
) -> tuple[NDArray[np.floating[Any]], NDArray[np.floating[Any]]]:
    """:func:`shade_terms` for both sides of a surface at once: ``(front, back)``.

    ``front`` is ``shade_terms(points, normals, ...)`` and ``back`` is
    ``shade_terms(points, -normals, ...)``: the side facing away from the
    normals, lit from the flipped normal (VTK's two-sided lighting). With the
    compiled kernel both come from one pass (N·L only changes sign, R does not,
    so every unit vector and specular factor is shared) and equal the two
    separate evaluations bit for bit; the NumPy path evaluates the two.

    ``validate=False`` skips the per-point checks of ``points``, ``normals``
    and ``colors`` (finite, shapes): for a backend that already validated the
    same arrays (its first call validates them) and now only moves the eye.
    The material, lights, eye and view direction are always checked.

    ``dtype=np.float32`` evaluates in float32 whatever the inputs' dtypes
    (float64 positions are taken relative to the eye, or the first point
    light, in float64 before rounding, as :func:`shade` does for float32
    input; normals and colours are rounded to float32, so a normal whose
    components all lie below float32's range counts as zero); ``None``
    (default) follows the inputs as :func:`shade` does.

    Examples
    --------
    >>> import lightmodel as lm
    >>> m = lm.Material(ambient=0.1, diffuse=0.5, specular=0.0)
    >>> front, back = shade_sides([[0, 0, 0]], [[0, 0, 1]], m, lm.DirectionalLight((0, 0, -1), ambient=1.0),
    ...                           view_direction=(0, 0, -1))
    >>> front.round(6).tolist(), back.round(6).tolist()
    ([[0.6, 0.6, 0.6]], [[0.1, 0.1, 0.1]])
    """
    args = _side_args(points, normals, material, lights, eye, view_direction, colors, terms, color_space, validate,
                      dtype)
    if color_space == "linear":
        front, back = _run(*_to_linear(args), terms=terms, two_sided=True, dtype=dtype, color_space="linear")
        return (_encode(front), _encode(back)) if terms == "all" else (front, back)
    return _run(*args, terms=terms, two_sided=True, dtype=dtype)


def shade_facing(
    points: ArrayLike, normals: ArrayLike, material: Material, lights: Light | Iterable[Light],
    eye: ArrayLike | None = None, *, view_direction: ArrayLike | None = None, colors: ArrayLike | None = None,
    terms: str = "all", color_space: str = "srgb", validate: bool = True, dtype: _FloatDTypeLike | None = None,
) -> tuple[NDArray[np.floating[Any]], NDArray[np.bool_]]:
    """:func:`shade_terms` of the side of each point that faces the viewer: ``(colours, facing)``.

    ``facing`` is True where the normal faces the viewer, ``N·(eye − P) >= 0``
    (``N·V >= 0`` for a viewer at infinity); there ``colours`` is the
    front side, ``shade_terms(points, normals, ...)``, elsewhere the back side,
    ``shade_terms(points, -normals, ...)``. It is what a face shows when
    it is drawn with both sides and one colour per face (the side that can
    be seen), for half the work of :func:`shade_sides`. Where ``N·(eye − P)``
    is within rounding of 0 the two engines may choose different sides. The
    keywords are those of :func:`shade_sides`; ``terms="view_independent"``
    still needs the eye (or view direction) that decides the side.

    Examples
    --------
    >>> import lightmodel as lm
    >>> m = lm.Material(ambient=0.1, diffuse=0.5, specular=0.0)
    >>> rgb, facing = shade_facing([[0, 0, 0], [1, 0, 0]], [[0, 0, 1], [0, 0, -1]], m,
    ...                            lm.DirectionalLight((0, 0, -1), ambient=1.0), view_direction=(0, 0, -1))
    >>> rgb.round(6).tolist(), facing.tolist()
    ([[0.6, 0.6, 0.6], [0.6, 0.6, 0.6]], [True, False])
    """
    if eye is None and view_direction is None:
        raise ValueError("shade_facing needs eye or view_direction: they decide which side faces the viewer")
    args = _side_args(points, normals, material, lights, eye, view_direction, colors, terms, color_space, validate,
                      dtype)
    if color_space == "linear":
        out, facing = _run(*_to_linear(args), terms=terms, facing=True, dtype=dtype, color_space="linear")
        return (_encode(out) if terms == "all" else out), facing
    return _run(*args, terms=terms, facing=True, dtype=dtype)


def _lazy_ops() -> lazy.Ops:
    """This module's functions the dask path runs (handed over: :mod:`lightmodel.lazy` imports nothing back)."""
    return lazy.Ops(_validate, _shade_arrays, _as_points_array, _result_dtype)
