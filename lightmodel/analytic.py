"""Analytic surfaces and the ground truth they give: the model at the exact surface point each pixel sees.

Defines
-------
Sphere, Torus, Superquadric
    Analytic surfaces (:class:`AnalyticSurface`): exact ray intersection,
    exact normals, and a tessellation of any size
    (:meth:`AnalyticSurface.mesh`) for the renderers.
render_analytic
    The model evaluated per pixel at the *analytic* surface point each pixel
    sees (ray–surface intersection, analytic normal): the ground truth the
    benchmark measures every shading mode and backend against.

How :func:`render_analytic` works: the ray through each pixel centre (from
:class:`lightmodel.reference.CameraView`, the same rays as the per-pixel
reference) is moved into each surface's own coordinates with the inverse of
its actor's matrix and intersected there (closed form for the sphere; for the
others the ray is clipped to a bounding sphere, sampled for the first change
of sign of the implicit function and bisected to float64 precision); the
nearest hit wins, and :func:`lightmodel.shade` lights it with the analytic
normal. Nothing is rasterised: unlike :func:`lightmodel.render_reference`, it
knows nothing of the triangles VTK draws, so it measures the tessellation's
error too. It stops at the surfaces it is given: other actors are not drawn.

References
----------
A. H. Barr, "Superquadrics and angle-preserving transformations", IEEE CG&A
1(1), 1981.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike

from .model import shade
from .reference import CameraView, renderer_of, world_lights
from .scene import Light, Material, as_material
from .transforms import normal_matrix, vtk_to_numpy_matrix

__all__ = ["AnalyticSurface", "Sphere", "Torus", "Superquadric", "render_analytic"]


# =========================================================================== analytic surfaces
def _spow(x: np.ndarray, p: float) -> np.ndarray:
    """Signed power ``sign(x)·|x|^p`` (Barr's superquadric notation)."""
    return np.sign(x) * np.abs(x) ** p


class AnalyticSurface:
    """A closed surface with an exact ray intersection and exact normals.

    Subclasses define :meth:`implicit` (negative inside), :meth:`gradient`,
    :attr:`bound` (radius of a sphere about the origin that contains the
    surface) and :meth:`_grid` (a parametric tessellation). Surfaces are in
    their own coordinates; place them with an actor's matrix.
    """

    #: Samples along each ray before bisection (generic intersection).
    samples = 192
    #: A tessellation of about the given number of vertices: (points (n, 3), triangles (m, 3)).
    _grid: Callable[[int], tuple[np.ndarray, np.ndarray]]

    def implicit(self, p: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def gradient(self, p: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    bound = 1.0

    def normals(self, p: np.ndarray) -> np.ndarray:
        """Unit outward normals at surface points ``p`` (m, 3)."""
        g = self.gradient(p)
        n = np.linalg.norm(g, axis=1, keepdims=True)
        return np.divide(g, n, out=np.zeros_like(g), where=n > 0)

    def intersect(self, origins: ArrayLike, directions: ArrayLike) -> np.ndarray:
        """Distance parameter t of the first hit of rays ``o + t·d`` (NaN where missed), t >= 0.

        Generic method: the ray is clipped to the bounding sphere, sampled at
        :attr:`samples` points for the first change of sign of
        :meth:`implicit`, and that bracket is bisected to float64 precision.
        Rays that graze the surface within less than one sample step are
        reported as misses (they lie on the silhouette).
        """
        o = np.asarray(origins, dtype=np.float64)
        d = np.asarray(directions, dtype=np.float64)
        t = np.full(len(o), np.nan)
        dd = np.einsum("ij,ij->i", d, d)
        od = np.einsum("ij,ij->i", o, d)
        oo = np.einsum("ij,ij->i", o, o)
        disc = od * od - dd * (oo - self.bound**2)
        hit = disc > 0
        sq = np.sqrt(np.where(hit, disc, 0))
        t0 = np.maximum((-od - sq) / np.where(dd > 0, dd, 1), 0)
        t1 = (-od + sq) / np.where(dd > 0, dd, 1)
        hit &= t1 > t0
        idx = np.nonzero(hit)[0]
        step = 4096
        k = self.samples
        s = np.linspace(0, 1, k)
        for c0 in range(0, len(idx), step):
            ii = idx[c0:c0 + step]
            a, b = t0[ii], t1[ii]
            ts = a[:, None] + (b - a)[:, None] * s[None, :]
            pts = o[ii, None, :] + ts[..., None] * d[ii, None, :]
            f = self.implicit(pts.reshape(-1, 3)).reshape(len(ii), k)
            inside = f <= 0
            anyin = inside.any(axis=1)
            first = np.argmax(inside, axis=1)
            ok = anyin & (first > 0)
            lo = ts[np.arange(len(ii)), np.maximum(first - 1, 0)]
            hi = ts[np.arange(len(ii)), first]
            at_start = anyin & (first == 0)  # the ray starts inside the bound and the surface
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                fm = self.implicit(o[ii] + mid[:, None] * d[ii])
                inner = fm <= 0
                hi = np.where(inner, mid, hi)
                lo = np.where(inner, lo, mid)
            tt = np.where(ok, hi, np.nan)
            tt = np.where(at_start, a, tt)
            t[ii] = tt
        return t

    def mesh(self, vertices: int = 10_000) -> Any:
        """A tessellation with about ``vertices`` points on the surface and its analytic normals.

        Returns
        -------
        pyvista.PolyData
            Triangles, with point normals ``"Normals"`` (the exact normals
            at the vertices), so Gouraud and Phong interpolate true normals.
        """
        import pyvista as pv

        points, tris = self._grid(max(int(vertices), 12))
        mesh = pv.PolyData(points, faces=np.hstack([np.full((len(tris), 1), 3), tris]).ravel())
        mesh.point_data["Normals"] = self.normals(points)
        mesh.point_data.active_normals_name = "Normals"
        mesh.GetPointData().SetActiveScalars(None)  # normals are not colours
        return mesh

    def _uv(self, vertices: int, periodic_v: bool) -> tuple[int, int]:
        """Grid sizes (nu, nv) with nu = 2·nv and about ``vertices`` points."""
        nv = max(3, int(round(np.sqrt(vertices / 2))))
        return 2 * nv, nv


class _PolarSurface(AnalyticSurface):
    """Surfaces parametrised by longitude u and latitude v with two poles (sphere, superquadric)."""

    def _param(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _grid(self, vertices: int) -> tuple[np.ndarray, np.ndarray]:
        nu, nv = self._uv(vertices, False)
        nrings = max(1, nv - 1)
        u = np.linspace(-np.pi, np.pi, nu, endpoint=False)
        v = np.linspace(-np.pi / 2, np.pi / 2, nrings + 2)[1:-1]
        U, V = np.meshgrid(u, v)  # rings: (nrings, nu)
        ring = self._param(U.ravel(), V.ravel())
        south = self._param(np.zeros(1), np.full(1, -np.pi / 2))
        north = self._param(np.zeros(1), np.full(1, np.pi / 2))
        points = np.vstack([ring, south, north])
        s_id, n_id = len(ring), len(ring) + 1
        idx = np.arange(nrings * nu).reshape(nrings, nu)
        nxt = np.roll(idx, -1, axis=1)
        tris = []
        a, b, c, dd = idx[:-1], nxt[:-1], nxt[1:], idx[1:]
        tris.append(np.stack([a, b, c], -1).reshape(-1, 3))
        tris.append(np.stack([a, c, dd], -1).reshape(-1, 3))
        tris.append(np.stack([np.full(nu, s_id), nxt[0], idx[0]], -1))
        tris.append(np.stack([np.full(nu, n_id), idx[-1], nxt[-1]], -1))
        return points, np.vstack(tris)


class Sphere(_PolarSurface):
    """A sphere of radius ``radius`` about the origin; exact (closed-form) intersection.

    Examples
    --------
    >>> import numpy as np
    >>> s = Sphere(2.0)
    >>> s.intersect(np.array([[0.0, 0.0, 5.0]]), np.array([[0.0, 0.0, -1.0]])).tolist()
    [3.0]
    >>> m = s.mesh(500)
    >>> bool(np.allclose(np.linalg.norm(m.points, axis=1), 2.0, atol=1e-6))
    True
    """

    def __init__(self, radius: float = 1.0) -> None:
        self.radius = float(radius)
        self.bound = self.radius * 1.001

    def __repr__(self) -> str:
        return f"Sphere(radius={self.radius:g})"

    def implicit(self, p: np.ndarray) -> np.ndarray:
        return np.einsum("ij,ij->i", p, p) / self.radius**2 - 1

    def gradient(self, p: np.ndarray) -> np.ndarray:
        return 2 * np.asarray(p, dtype=np.float64)

    def intersect(self, origins: ArrayLike, directions: ArrayLike) -> np.ndarray:
        o = np.asarray(origins, dtype=np.float64)
        d = np.asarray(directions, dtype=np.float64)
        dd = np.einsum("ij,ij->i", d, d)
        od = np.einsum("ij,ij->i", o, d)
        oo = np.einsum("ij,ij->i", o, o)
        disc = od * od - dd * (oo - self.radius**2)
        ok = (disc >= 0) & (dd > 0)
        sq = np.sqrt(np.where(ok, disc, 0))
        safe = np.where(dd > 0, dd, 1)
        # numerically stable roots: q = -(od + sign(od)·sq), t = q/dd and c/q
        q = -(od + np.copysign(sq, od))
        c = oo - self.radius**2
        r1 = q / safe
        r2 = np.divide(c, q, out=np.full_like(q, np.nan), where=q != 0)
        lo, hi = np.fmin(r1, r2), np.fmax(r1, r2)
        t = np.where(lo >= 0, lo, hi)
        return np.where(ok & (t >= 0), t, np.nan)

    def _param(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        r = self.radius
        return np.stack([r * np.cos(v) * np.cos(u), r * np.cos(v) * np.sin(u), r * np.sin(v)], axis=1)


class Superquadric(_PolarSurface):
    """Barr's superquadric ellipsoid (axis of symmetry z).

    ``((|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1)) = 1`` with
    parametrisation ``(a·cos^e1 v·cos^e2 u, b·cos^e1 v·sin^e2 u, c·sin^e1 v)``
    (signed powers). ``e1`` is the latitude (phi) roundness, ``e2`` the
    longitude (theta) roundness; 1 and 1 is an ellipsoid, small values tend to
    a box. Keep both in [0.3, 2] for a smooth surface.

    Examples
    --------
    >>> import numpy as np
    >>> q = Superquadric(e1=0.5, e2=0.5)
    >>> m = q.mesh(2000)
    >>> float(np.abs(q.implicit(m.points)).max()) < 1e-4
    True
    """

    def __init__(self, size: Iterable[float] = (1.0, 1.0, 1.0), e1: float = 0.5, e2: float = 0.5) -> None:
        self.size = tuple(float(s) for s in size)
        self.e1, self.e2 = float(e1), float(e2)
        if not (0.1 <= self.e1 <= 4 and 0.1 <= self.e2 <= 4):
            raise ValueError(f"roundness e1, e2 must lie in [0.1, 4], got {e1!r}, {e2!r}")
        self.bound = 1.001 * float(np.linalg.norm(self.size))  # inside the box |x/a|, |y/b|, |z/c| <= 1

    def __repr__(self) -> str:
        return f"Superquadric(size={self.size}, e1={self.e1:g}, e2={self.e2:g})"

    def _parts(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        a, b, c = self.size
        x, y, z = np.abs(p[:, 0] / a), np.abs(p[:, 1] / b), np.abs(p[:, 2] / c)
        A = x ** (2 / self.e2) + y ** (2 / self.e2)
        return x, y, z, A

    def implicit(self, p: np.ndarray) -> np.ndarray:
        x, y, z, A = self._parts(np.asarray(p, dtype=np.float64))
        return A ** (self.e2 / self.e1) + z ** (2 / self.e1) - 1

    def gradient(self, p: np.ndarray) -> np.ndarray:
        p = np.asarray(p, dtype=np.float64)
        a, b, c = self.size
        e1, e2 = self.e1, self.e2
        x, y, z, A = self._parts(p)
        with np.errstate(divide="ignore", invalid="ignore"):
            outer = np.where(A > 0, (e2 / e1) * A ** (e2 / e1 - 1), 0.0)
        gx = outer * (2 / e2) * x ** (2 / e2 - 1) * np.sign(p[:, 0]) / a
        gy = outer * (2 / e2) * y ** (2 / e2 - 1) * np.sign(p[:, 1]) / b
        gz = (2 / e1) * z ** (2 / e1 - 1) * np.sign(p[:, 2]) / c
        g = np.stack([gx, gy, gz], axis=1)
        return np.nan_to_num(g, nan=0.0, posinf=0.0, neginf=0.0)

    def _param(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        a, b, c = self.size
        cv = _spow(np.cos(v), self.e1)
        return np.stack([a * cv * _spow(np.cos(u), self.e2), b * cv * _spow(np.sin(u), self.e2),
                         c * _spow(np.sin(v), self.e1)], axis=1)


class Torus(AnalyticSurface):
    """A ring torus about the z axis: ring radius R, tube radius r < R.

    Implicit ``(|p|² + R² − r²)² − 4R²(x² + y²) = 0``.

    Examples
    --------
    >>> import numpy as np
    >>> t = Torus(1.0, 0.25)
    >>> t.intersect(np.array([[1.0, 0.0, 5.0]]), np.array([[0.0, 0.0, -1.0]])).round(12).tolist()
    [4.75]
    """

    def __init__(self, ring_radius: float = 1.0, tube_radius: float = 0.35) -> None:
        self.R, self.r = float(ring_radius), float(tube_radius)
        if not 0 < self.r < self.R:
            raise ValueError(f"need 0 < tube_radius < ring_radius, got {tube_radius!r} and {ring_radius!r}")
        self.bound = 1.001 * (self.R + self.r)

    def __repr__(self) -> str:
        return f"Torus(ring_radius={self.R:g}, tube_radius={self.r:g})"

    def implicit(self, p: np.ndarray) -> np.ndarray:
        p = np.asarray(p, dtype=np.float64)
        q = np.einsum("ij,ij->i", p, p) + self.R**2 - self.r**2
        # scaled by 1/(4R²r²) so values near the surface are O(distance/r)
        return (q * q - 4 * self.R**2 * (p[:, 0] ** 2 + p[:, 1] ** 2)) / (4 * self.R**2 * self.r**2)

    def gradient(self, p: np.ndarray) -> np.ndarray:
        # The outward normal: from the nearest point of the ring to p.
        p = np.asarray(p, dtype=np.float64)
        rho = np.hypot(p[:, 0], p[:, 1])
        safe = np.where(rho > 0, rho, 1)
        ring = np.stack([self.R * p[:, 0] / safe, self.R * p[:, 1] / safe, np.zeros(len(p))], axis=1)
        return p - ring

    def _uv(self, vertices: int, periodic_v: bool) -> tuple[int, int]:
        nv = max(3, int(round(np.sqrt(vertices / 2))))
        return 2 * nv, nv

    def _grid(self, vertices: int) -> tuple[np.ndarray, np.ndarray]:
        nu, nv = self._uv(vertices, True)
        u = np.linspace(0, 2 * np.pi, nu, endpoint=False)
        v = np.linspace(0, 2 * np.pi, nv, endpoint=False)
        U, V = np.meshgrid(u, v)  # (nv, nu)
        rr = self.R + self.r * np.cos(V)
        points = np.stack([rr * np.cos(U), rr * np.sin(U), self.r * np.sin(V)], axis=-1).reshape(-1, 3)
        idx = np.arange(nv * nu).reshape(nv, nu)
        right = np.roll(idx, -1, axis=1)
        up = np.roll(idx, -1, axis=0)
        diag = np.roll(right, -1, axis=0)
        tris = np.vstack([np.stack([idx, right, diag], -1).reshape(-1, 3),
                          np.stack([idx, diag, up], -1).reshape(-1, 3)])
        return points, tris


# =========================================================================== render_analytic
@overload
def render_analytic(plotter: Any, surfaces: Mapping[Any, AnalyticSurface], *, material: Material | None = ...,
                    lights: Light | Iterable[Light] | None = ..., return_info: Literal[False] = ...) -> np.ndarray: ...
@overload
def render_analytic(plotter: Any, surfaces: Mapping[Any, AnalyticSurface], *, material: Material | None = ...,
                    lights: Light | Iterable[Light] | None = ...,
                    return_info: Literal[True]) -> tuple[np.ndarray, dict[str, Any]]: ...
def render_analytic(plotter: Any, surfaces: Mapping[Any, AnalyticSurface], *, material: Material | None = None,
                    lights: Light | Iterable[Light] | None = None,
                    return_info: bool = False) -> np.ndarray | tuple[np.ndarray, dict[str, Any]]:
    """The model per pixel at the exact surface point each pixel's ray hits.

    Parameters
    ----------
    plotter : pyvista.Plotter or vtkRenderer
        Its camera, window size and background are used.
    surfaces : dict
        ``{actor: AnalyticSurface}``: each surface is placed with its actor's
        matrix and lit with that actor's lightmodel material and lights
        (:func:`lightmodel.lighting_of`), or with ``material`` and ``lights``
        when given (for actors VTK lights itself). Only these surfaces are
        drawn; the nearest hit wins.
    material : Material, optional
    lights : Light or sequence of Light, optional
    return_info : bool
        Also return ``{"mask", "pixels", "ms"}``.

    Returns
    -------
    ndarray, shape (H, W, 3), float64
        RGB in [0, 1], background elsewhere.

    Notes
    -----
    Rays are cast in each surface's own coordinates (``M⁻¹`` of its actor's
    matrix, which must be invertible); positions go back to the world with M
    and normals with :func:`lightmodel.normal_matrix`. Normals face the
    viewer (two-sided lighting): a ray always meets the outside of a closed
    surface first, so this flips nothing unless the eye is inside.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True, window_size=(48, 48))
    >>> s = lm.Sphere(1.0)
    >>> actor = pl.add_mesh(s.mesh(2000), smooth_shading=True)
    >>> img = lm.render_analytic(pl, {actor: s}, material=lm.Material(diffuse=0.8),
    ...                          lights=lm.DirectionalLight((0, 0, -1)))
    >>> img.shape
    (48, 48, 3)
    >>> pl.close()
    """
    from .bindings import lighting_of

    t0 = time.perf_counter()
    renderer, win = renderer_of(plotter)
    size = win.GetSize() if win is not None else (300, 300)
    view = CameraView(renderer, size)
    h, w = view.height, view.width
    rows, cols = np.mgrid[0:h, 0:w]
    rows, cols = rows.ravel(), cols.ravel()
    p0, d = view.rays(rows.astype(np.float64), cols.astype(np.float64))
    best = np.full(len(rows), np.inf)
    colours = np.zeros((len(rows), 3))
    for actor, surf in surfaces.items():
        M = vtk_to_numpy_matrix(actor.GetMatrix())
        Minv = np.linalg.inv(M)
        o_m = p0 @ Minv[:3, :3].T + Minv[:3, 3]
        d_m = d @ Minv[:3, :3].T
        t = surf.intersect(o_m, d_m)
        hit = np.isfinite(t) & (t < best)
        if not hit.any():
            continue
        best[hit] = t[hit]
        pm = o_m[hit] + t[hit, None] * d_m[hit]
        nm = surf.normals(pm) @ normal_matrix(M).T
        pw = p0[hit] + t[hit, None] * d[hit]
        away = np.einsum("ij,ij->i", nm, d[hit]) > 0
        nm[away] *= -1
        lit = lighting_of(actor)
        mat = material if material is not None else (lit.material if lit is not None else None)
        lts = lights if lights is not None else (lit.lights if lit is not None else None)
        if mat is None or lts is None:
            raise ValueError("an actor has no lightmodel lighting: pass material= and lights=")
        colours[hit] = shade(pw, nm, as_material(mat), world_lights(lts, view.camera), **view.shade_kwargs())
    covered = np.isfinite(best)
    img = np.empty((h * w, 3))
    img[:] = view.background
    img[covered] = colours[covered]
    img = np.clip(img.reshape(h, w, 3), 0, 1)
    if not return_info:
        return img
    mask = covered.reshape(h, w)
    return img, {"mask": mask, "pixels": int(mask.sum()), "ms": {"total": 1000 * (time.perf_counter() - t0)}}
