"""Per-pixel references for lightmodel's images, evaluated in NumPy.

Defines
-------
render_reference
    The lighting model evaluated per pixel of a pyvista Plotter in NumPy:
    positions and interpolated normals per pixel from VTK's own rasteriser
    (an ID pass) and exact ray–triangle intersection, shaded with
    :func:`lightmodel.shade` for each lightmodel actor's material and lights.
    The oracle for per-fragment (Phong) results.
Sphere, Torus, Superquadric
    Analytic surfaces: exact ray intersection, exact normals, and a
    tessellation of any size (:meth:`AnalyticSurface.mesh`) for the renderers.
render_analytic
    The model evaluated per pixel at the *analytic* surface point each pixel
    sees (ray–surface intersection, analytic normal): the ground truth the
    benchmark measures every shading mode and backend against.
compare
    CIEDE2000 statistics (mean, 95th percentile, max) between a render and a
    reference over the pixels both cover.

How :func:`render_reference` finds each pixel's surface point
--------------------------------------------------------------
1. *ID pass.* In an offscreen window of the same class and size, with a copy
   of the plotter's camera, every visible actor is drawn unlit with its own
   model matrix, each of its triangles in a unique 24-bit colour (polygons
   are split into the triangle fans VTK's mapper draws). VTK's rasteriser
   therefore decides coverage and occlusion exactly as in the real frame.
2. *Ray cast.* For each covered pixel the ray through the pixel centre
   (unprojected with the camera's composite projection matrix) is
   intersected in float64 with the triangle the ID names (Möller–Trumbore),
   which gives the perspective-correct barycentric coordinates OpenGL
   interpolates varyings with, and the world position.
3. *Shade.* Normals are interpolated in model coordinates, moved with
   :func:`lightmodel.normal_matrix` of the actor's matrix and flipped on
   back-facing triangles (VTK's two-sided lighting: ``gl_FrontFacing``, here
   the world-space winding seen from the eye, reversed for an actor whose
   matrix mirrors, so that its outer side is lit as the outer side), then :func:`lightmodel.shade`
   runs on all pixels of an actor at once, with the lights placed in the
   world (:func:`lightmodel.lights_in_world`) and the camera as the eye (or
   its direction of projection for a parallel camera).

Cost: one extra unlit VTK frame (the ID pass, about one frame time of the
plotter), a few µs of NumPy per covered pixel for the intersection, and one
:func:`lightmodel.shade` call per actor (about 1 µs per pixel for a couple of
lights). A 200×200 window with a sphere covering 40 % of it takes about
0.1 s in all on a 2-core machine (``info["ms"]`` with ``return_info=True``
gives the breakdown); the cost scales with covered pixels, hardly with
triangles.

Limits: MSAA or FXAA in the plotter blend edge pixels, which a per-pixel
reference does not (turn them off to compare: ``pl.ren_win.SetMultiSamples(0)``);
translucent actors are treated as opaque; only the plotter's active renderer
is evaluated, over the whole window. Mapped scalar colours are taken per point
(or per cell) and interpolated, i.e. ``interpolate_before_map=False``.

References
----------
T. Möller and B. Trumbore, "Fast, minimum storage ray-triangle intersection",
J. Graphics Tools 2(1), 1997. A. H. Barr, "Superquadrics and angle-preserving
transformations", IEEE CG&A 1(1), 1981.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike

from .frames import has_camera_lights, lights_in_world
from .model import shade, shade_terms
from .options import MODEL_SHADINGS
from .plumbing import read_window
from .scene import Light, Material, as_lights, as_material
from .transforms import normal_matrix, vtk_to_numpy_matrix

__all__ = [
    "render_reference",
    "render_analytic",
    "compare",
    "AnalyticSurface",
    "Sphere",
    "Torus",
    "Superquadric",
    "SHADINGS",
]

#: Shading modes of the references: per pixel with interpolated normals
#: (``"phong"``), per vertex interpolated (``"gouraud"``, as lightmodel's
#: Gouraud shader), per pixel with the face normal (``"flat"``, as its flat shader).
SHADINGS = MODEL_SHADINGS


# =========================================================================== camera and window
class _View:
    """What the rays of a window need: size, eye, projection, background."""

    def __init__(self, renderer: Any, size: tuple[int, int]) -> None:
        cam = renderer.GetActiveCamera()
        self.width, self.height = int(size[0]), int(size[1])
        aspect = self.width / self.height
        self.proj = vtk_to_numpy_matrix(cam.GetCompositeProjectionTransformMatrix(aspect, -1, 1))
        self.parallel = bool(cam.GetParallelProjection())
        self.eye = np.asarray(cam.GetPosition(), dtype=np.float64)
        self.dop = np.asarray(cam.GetDirectionOfProjection(), dtype=np.float64)
        self.camera = cam
        self.background = np.asarray(renderer.GetBackground(), dtype=np.float64)

    def rays(self, rows: np.ndarray, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Origins (on the near plane) and directions of the rays through pixel centres (row 0 at the top)."""
        x = 2 * (cols + 0.5) / self.width - 1
        y = 1 - 2 * (rows + 0.5) / self.height
        inv = np.linalg.inv(self.proj)

        def unproject(z: float) -> np.ndarray:
            p = np.stack([x, y, np.full_like(x, z), np.ones_like(x)])
            q = inv @ p
            return (q[:3] / q[3]).T

        p0, p1 = unproject(-1.0), unproject(1.0)
        return p0, p1 - p0

    def shade_kwargs(self) -> dict[str, Any]:
        return {"view_direction": tuple(self.dop)} if self.parallel else {"eye": tuple(self.eye)}

    def facing(self, geo: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Whether triangles with world normal ``geo`` (through ``a``) face the camera (gl_FrontFacing)."""
        if self.parallel:
            return geo @ (-self.dop) >= 0
        return np.einsum("ij,ij->i", geo, self.eye - a) >= 0


def _renderer_of(plotter: Any) -> tuple[Any, Any]:
    import vtk

    if isinstance(plotter, vtk.vtkRenderer):
        return plotter, plotter.GetRenderWindow()
    ren = getattr(plotter, "renderer", None)
    if ren is None:
        raise TypeError(f"plotter must be a pyvista Plotter or a vtkRenderer, got {type(plotter).__name__}")
    return ren, ren.GetRenderWindow()


# =========================================================================== geometry of actors
def _surface(actor: Any) -> Any:
    """The polygonal surface the user's mapper of ``actor`` draws, or None (no input data)."""
    from .plumbing import NoSurface, surface_of, user_mapper

    try:
        return surface_of(user_mapper(actor))
    except NoSurface as exc:
        if "composite" in str(exc):
            raise ValueError("composite datasets (MultiBlock) are not supported; add each block as its own mesh") \
                from exc
        return None


def fan_triangles(surface: Any) -> tuple[np.ndarray, np.ndarray]:
    """The triangles VTK's mapper draws for a polydata's polygons, and the cell each comes from.

    Polygons are split into fans ``(0, i, i+1)``, as vtkOpenGLIndexBufferObject
    does; cell indices count verts and lines first, as VTK orders cells.

    Returns
    -------
    tris : ndarray, (m, 3) int64
    cells : ndarray, (m,) int64
    """
    from vtk.util.numpy_support import vtk_to_numpy

    polys = surface.GetPolys()
    if polys is None or polys.GetNumberOfCells() == 0:
        return np.zeros((0, 3), dtype=np.int64), np.zeros(0, dtype=np.int64)
    offsets = vtk_to_numpy(polys.GetOffsetsArray()).astype(np.int64)
    conn = vtk_to_numpy(polys.GetConnectivityArray()).astype(np.int64)
    sizes = np.diff(offsets)
    ntri = np.maximum(sizes - 2, 0)
    cell = np.repeat(np.arange(len(sizes)), ntri)
    first = np.repeat(offsets[:-1], ntri)
    k = np.arange(len(cell)) - np.repeat(np.cumsum(ntri) - ntri, ntri)
    tris = np.stack([conn[first], conn[first + k + 1], conn[first + k + 2]], axis=1)
    return tris, cell + surface.GetVerts().GetNumberOfCells() + surface.GetLines().GetNumberOfCells()


class _Geometry:
    """An actor's triangles (the fans VTK draws), points, point normals and colours, in model coordinates."""

    def __init__(self, actor: Any) -> None:
        from vtk.util.numpy_support import vtk_to_numpy

        self.actor = actor
        surf = _surface(actor)
        self.surface = surf
        if surf is None or surf.GetNumberOfPoints() == 0 or surf.GetPolys().GetNumberOfCells() == 0:
            self.points = np.zeros((0, 3))
            self.tris = np.zeros((0, 3), dtype=np.int64)
            self.tri_cell = np.zeros(0, dtype=np.int64)
            return
        self.points = vtk_to_numpy(surf.GetPoints().GetData()).astype(np.float64)
        self.tris, self.tri_cell = fan_triangles(surf)
        self.matrix = vtk_to_numpy_matrix(actor.GetMatrix())

    def world_points(self) -> np.ndarray:
        M = self.matrix
        return self.points @ M[:3, :3].T + M[:3, 3]

    def point_normals(self) -> np.ndarray:
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy

        n = self.surface.GetPointData().GetNormals()
        if n is not None:
            return vtk_to_numpy(n).astype(np.float64)
        f = vtk.vtkPolyDataNormals()
        f.SetInputData(self.surface)
        f.ComputePointNormalsOn(), f.ComputeCellNormalsOff(), f.SplittingOff()
        f.ConsistencyOn(), f.AutoOrientNormalsOff()
        f.Update()
        return vtk_to_numpy(f.GetOutput().GetPointData().GetNormals()).astype(np.float64)

    def colors(self) -> tuple[str, np.ndarray] | None:
        """Mapped scalar colours: ``("point", (n, 3))``, ``("cell", (ncells, 3))`` or None."""
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy

        from .plumbing import user_mapper

        m = user_mapper(self.actor)
        if not m.GetScalarVisibility():
            return None
        tmp = vtk.vtkPolyDataMapper()
        tmp.ShallowCopy(m)
        tmp.SetInputData(self.surface)
        tmp.SetInterpolateScalarsBeforeMapping(False)
        rgba = tmp.MapScalars(self.surface, 1.0)
        if rgba is None or rgba.GetNumberOfTuples() == 0:
            return None
        c = vtk_to_numpy(rgba)[:, :3].astype(np.float64) / 255.0
        cell_modes = (vtk.VTK_SCALAR_MODE_USE_CELL_DATA, vtk.VTK_SCALAR_MODE_USE_CELL_FIELD_DATA)
        if tmp.GetScalarMode() in cell_modes or len(c) != self.surface.GetNumberOfPoints():
            if len(c) == self.surface.GetNumberOfCells():
                return "cell", c
            return None
        return "point", c


# =========================================================================== ID pass
def _encode(ids: np.ndarray) -> np.ndarray:
    return np.stack([ids & 255, (ids >> 8) & 255, (ids >> 16) & 255], axis=-1).astype(np.uint8)


def _id_pass(renderer: Any, win: Any, geoms: list[_Geometry]) -> np.ndarray:
    """Render every geometry's triangles as ID colours with the renderer's camera; returns (H, W) ids (-1: none)."""
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray

    total = sum(len(g.tris) for g in geoms)
    if total >= 2**24 - 1:
        raise ValueError(f"too many triangles for the 24-bit ID pass ({total})")
    w, h = win.GetSize()
    idwin = win.NewInstance()
    idwin.SetOffScreenRendering(1)
    idwin.SetMultiSamples(0)
    idwin.SetSize(w, h)
    ren = vtk.vtkRenderer()
    ren.SetBackground(0, 0, 0)
    ren.SetViewport(renderer.GetViewport())
    idwin.AddRenderer(ren)
    cam = vtk.vtkCamera()
    cam.DeepCopy(renderer.GetActiveCamera())
    ren.SetActiveCamera(cam)
    keep = []
    offset = 0
    for g in geoms:
        n = len(g.tris)
        if n == 0:
            continue
        pd = vtk.vtkPolyData()
        pts = vtk.vtkPoints()
        pts.SetData(numpy_to_vtk(g.points, deep=True))
        pd.SetPoints(pts)
        cells = vtk.vtkCellArray()
        cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 3 * n + 1, 3, dtype=np.int64), deep=True),
                      numpy_to_vtkIdTypeArray(g.tris.ravel().astype(np.int64), deep=True))
        pd.SetPolys(cells)
        col = numpy_to_vtk(_encode(np.arange(offset + 1, offset + n + 1, dtype=np.int64)), deep=True)
        col.SetName("lm_id")
        pd.GetCellData().SetScalars(col)
        offset += n
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(pd)
        mapper.SetScalarModeToUseCellData()
        mapper.SetColorModeToDirectScalars()
        mapper.ScalarVisibilityOn()
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        actor.SetUserMatrix(g.actor.GetMatrix())
        p = actor.GetProperty()
        p.LightingOff()
        p.SetInterpolationToFlat()
        ren.AddActor(actor)
        keep.append((pd, mapper, actor))
    idwin.Render()
    img = read_window(idwin).astype(np.int64)
    idwin.Finalize()
    return img[..., 0] + 256 * img[..., 1] + 65536 * img[..., 2] - 1


def _internal_actors(actors: Iterable[Any]) -> set[str]:
    """Addresses of helper actors lightmodel's NumPy backend adds (its back-face actors)."""
    from .bindings import lighting_of

    out = set()
    for a in actors:
        lit = lighting_of(a)
        back = getattr(getattr(lit, "implementation", None), "_back", None)
        if back is not None:
            out.add(back.GetAddressAsString("vtkObject"))
    return out


def _visible_actors(renderer: Any) -> list[Any]:
    actors = []
    coll = renderer.GetActors()
    coll.InitTraversal()
    for _ in range(coll.GetNumberOfItems()):
        a = coll.GetNextActor()
        if a is not None and a.GetVisibility() and a.GetMapper() is not None:
            actors.append(a)
    skip = _internal_actors(actors)
    return [a for a in actors if a.GetAddressAsString("vtkObject") not in skip]


# =========================================================================== ray–triangle
def _intersect(p0: np.ndarray, d: np.ndarray, a: np.ndarray, b: np.ndarray,
               c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Möller–Trumbore: (position, barycentrics (m, 3)) of rays p0 + t·d with triangles abc (float64)."""
    e1, e2 = b - a, c - a
    pvec = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, pvec)
    ok = det != 0
    inv = np.divide(1.0, det, out=np.zeros_like(det), where=ok)
    tvec = p0 - a
    u = np.einsum("ij,ij->i", tvec, pvec) * inv
    q = np.cross(tvec, e1)
    v = np.einsum("ij,ij->i", d, q) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    # A pixel centre the rasteriser put in this triangle is inside it up to rounding: clamp.
    u, v = np.clip(u, 0, 1), np.clip(v, 0, 1)
    s = np.maximum(u + v, 1.0)
    u, v = u / s, v / s
    bary = np.stack([1 - u - v, u, v], axis=1)
    pos_interp = bary[:, :1] * a + bary[:, 1:2] * b + bary[:, 2:] * c
    pos = np.where(ok[:, None], p0 + t[:, None] * d, pos_interp)
    return pos, bary


def _interp(values: np.ndarray, tris: np.ndarray, bary: np.ndarray) -> np.ndarray:
    return np.einsum("mk,mkc->mc", bary, values[tris])


def _world_lights(lights: Light | Iterable[Light], camera: Any) -> tuple[Light, ...]:
    lights = as_lights(lights)
    return lights_in_world(lights, camera) if has_camera_lights(lights) else lights


# =========================================================================== render_reference
@overload
def render_reference(plotter: Any, *, shading: str = ..., others: str = ...,
                     return_info: Literal[False] = ...) -> np.ndarray: ...
@overload
def render_reference(plotter: Any, *, shading: str = ..., others: str = ...,
                     return_info: Literal[True]) -> tuple[np.ndarray, dict[str, Any]]: ...
def render_reference(plotter: Any, *, shading: str = "phong", others: str = "render",
                     return_info: bool = False) -> np.ndarray | tuple[np.ndarray, dict[str, Any]]:
    """The lighting model evaluated per pixel in NumPy for a plotter's lightmodel actors.

    Parameters
    ----------
    plotter : pyvista.Plotter or vtkRenderer
        A plotter whose actors were lit with :func:`lightmodel.apply`; its
        active renderer, camera and window size are used as they are.
    shading : {"phong", "gouraud", "flat"}
        ``"phong"`` (default): interpolated normals, lit per pixel (the
        per-fragment model). ``"gouraud"``: both sides lit per vertex and the
        sums interpolated, times the colour, clamped per pixel (what
        lightmodel's Gouraud shader computes). ``"flat"``: the triangle's
        normal, towards the viewer, lit per pixel (lightmodel's flat shader;
        the NumPy backend's flat mode lights once per face instead).
    others : {"render", "background"}
        Actors not lit by lightmodel still hide what is behind them; their
        pixels are taken from a render of the plotter (``"render"``, default)
        or left as background.
    return_info : bool
        Also return a dict with ``mask`` (pixels lit by the reference),
        ``pixels`` and ``ms`` (time of each stage: ``id_pass``, ``geometry``,
        ``shade``, ``total``).

    Returns
    -------
    ndarray, shape (H, W, 3), float64
        RGB in [0, 1]; the renderer's background where nothing is covered.
        Quantise with ``np.round(img * 255)`` to compare with a screenshot.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True, window_size=(64, 64))
    >>> pl.ren_win.SetMultiSamples(0)
    >>> actor = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    >>> _ = lm.apply(actor, lm.Material(diffuse=0.7, specular=0.3, shininess=20),
    ...              [lm.AmbientLight(0.1), lm.PointLight((2, 2, 3))], shading="phong")
    >>> img = lm.render_reference(pl)
    >>> img.shape, bool(0 <= img.min() and img.max() <= 1)
    ((64, 64, 3), True)
    >>> pl.close()
    """
    if shading not in SHADINGS:
        raise ValueError(f"shading={shading!r} is not one of {', '.join(map(repr, SHADINGS))}")
    if others not in ("render", "background"):
        raise ValueError(f"others={others!r} is not one of 'render', 'background'")
    from .bindings import lighting_of

    t_start = time.perf_counter()
    renderer, win = _renderer_of(plotter)
    if win is None:
        raise ValueError("the renderer is not in a render window")
    size = win.GetSize()
    view = _View(renderer, size)
    actors = _visible_actors(renderer)
    geoms = [_Geometry(a) for a in actors]
    ids = _id_pass(renderer, win, geoms)
    t_id = time.perf_counter()

    h, w = ids.shape
    out = np.empty((h, w, 3), dtype=np.float64)
    out[:] = view.background
    mask = np.zeros((h, w), dtype=bool)
    rows, cols = np.nonzero(ids >= 0)
    gid = ids[rows, cols]
    counts = [len(g.tris) for g in geoms]
    starts = np.cumsum([0] + counts)
    owner = np.searchsorted(starts, gid, side="right") - 1
    tri = gid - starts[np.clip(owner, 0, len(geoms))]
    p0, d = view.rays(rows.astype(np.float64), cols.astype(np.float64))
    unlit = np.zeros(len(rows), dtype=bool)
    t_geo = 0.0
    t_shade = 0.0
    for k, g in enumerate(geoms):
        sel = np.nonzero(owner == k)[0]
        if not len(sel):
            continue
        lit = lighting_of(g.actor)
        if lit is None:
            unlit[sel] = True
            continue
        t0 = time.perf_counter()
        tris = g.tris[tri[sel]]
        wp = g.world_points()
        a, b, c = wp[tris[:, 0]], wp[tris[:, 1]], wp[tris[:, 2]]
        pos, bary = _intersect(p0[sel], d[sel], a, b, c)
        front = view.facing(np.cross(b - a, c - a), a)
        if np.linalg.slogdet(g.matrix[:3, :3])[0] < 0:
            # a mirroring matrix reverses the winding: what gl_FrontFacing calls front is the
            # inner side, and lightmodel lights the outer one (as the shader's mirror correction)
            front = ~front
        colors = g.colors()
        pcol = None
        if colors is not None:
            assoc, cv = colors
            pcol = cv[g.tri_cell[tri[sel]]] if assoc == "cell" else np.clip(_interp(cv, tris, bary), 0, 1)
        nm = normal_matrix(g.matrix, name="the actor's matrix (actor.scale, orientation, user_matrix)")
        s = np.abs(nm).max()
        nm = nm / s if s > 0 else nm
        lights = _world_lights(lit.lights, view.camera)
        material = as_material(lit.material)
        kw = view.shade_kwargs()
        t1 = time.perf_counter()
        t_geo += t1 - t0
        if shading == "phong":
            n = _interp(g.point_normals(), tris, bary) @ nm.T
            n[~front] *= -1
            col = shade(pos, n, material, lights, colors=pcol, **kw)
        elif shading == "flat":
            geo = np.cross(b - a, c - a)
            towards = view.facing(geo, pos)
            geo[~towards] *= -1
            col = shade(pos, geo, material, lights, colors=pcol, **kw)
        else:  # gouraud: per-vertex sums of both sides, interpolated, picked by the facing of the triangle
            nw = g.point_normals() @ nm.T
            col = np.zeros((len(sel), 3))
            for side, sgn in ((front, 1.0), (~front, -1.0)):
                if not side.any():
                    continue
                vi = shade_terms(wp, sgn * nw, material, lights, terms="view_independent", **kw)
                vd = shade_terms(wp, sgn * nw, material, lights, terms="view_dependent", **kw)
                ad = _interp(vi, tris[side], bary[side])
                if pcol is not None:
                    ad *= pcol[side]
                col[side] = ad + _interp(vd, tris[side], bary[side])
            np.clip(col, 0, 1, out=col)
        out[rows[sel], cols[sel]] = col
        mask[rows[sel], cols[sel]] = True
        t_shade += time.perf_counter() - t1
    if unlit.any() and others == "render":
        win.Render()
        rendered = read_window(win).astype(np.float64) / 255.0
        if rendered.shape[:2] == (h, w):
            out[rows[unlit], cols[unlit]] = rendered[rows[unlit], cols[unlit]]
    img = np.clip(out, 0, 1)
    if not return_info:
        return img
    total = time.perf_counter() - t_start
    info = {
        "mask": mask,
        "pixels": int(mask.sum()),
        "ms": {"id_pass": 1000 * (t_id - t_start), "geometry": 1000 * t_geo, "shade": 1000 * t_shade,
               "total": 1000 * total},
    }
    return img, info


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
    renderer, win = _renderer_of(plotter)
    size = win.GetSize() if win is not None else (300, 300)
    view = _View(renderer, size)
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
        colours[hit] = shade(pw, nm, as_material(mat), _world_lights(lts, view.camera), **view.shade_kwargs())
    covered = np.isfinite(best)
    img = np.empty((h * w, 3))
    img[:] = view.background
    img[covered] = colours[covered]
    img = np.clip(img.reshape(h, w, 3), 0, 1)
    if not return_info:
        return img
    mask = covered.reshape(h, w)
    return img, {"mask": mask, "pixels": int(mask.sum()), "ms": {"total": 1000 * (time.perf_counter() - t0)}}


# =========================================================================== comparison
def compare(image: ArrayLike, reference: ArrayLike, mask: ArrayLike | None = None, *, quantize: bool = True,
            return_image: bool = False) -> dict[str, Any]:
    """CIEDE2000 of a render against a reference over the pixels both cover.

    Parameters
    ----------
    image : array_like, (H, W, 3[+1])
        uint8 or float in [0, 1].
    reference : array_like, (H, W, 3)
        A reference from :func:`render_reference` or :func:`render_analytic`.
    mask : array_like of bool, optional
        Pixels to compare (default: not background in either image).
    quantize : bool
        Round a float reference to 8 bits first, as the render was, so that
        identical lighting gives ΔE = 0.
    return_image : bool
        Also return the ΔE image under ``"de"``.

    Returns
    -------
    dict
        ``de_mean``, ``de_p95``, ``de_max``, ``pixels``, and ``rgb_within_2``:
        the fraction of compared pixels whose largest channel difference is at
        most 2/255.

    Examples
    --------
    >>> import numpy as np
    >>> a = np.zeros((2, 2, 3)); a[0, 0] = 0.5
    >>> compare(a, a)["de_max"]
    0.0
    """
    from .metrics import covered_mask, delta_e_image, summarize, to_float_rgb

    img = np.asarray(image)
    ref = np.asarray(reference)
    if img.ndim == 3 and img.shape[2] == 4:
        img = img[..., :3]
    if np.issubdtype(img.dtype, np.integer):
        img8 = img.astype(np.int64)
    else:
        img8 = np.round(np.clip(img, 0, 1) * 255).astype(np.int64)
    ref8 = np.round(np.clip(to_float_rgb(ref), 0, 1) * 255).astype(np.int64)
    if mask is None:
        mask = covered_mask(img8, ref8)
    mask = np.asarray(mask, dtype=bool)
    reff = ref8 / 255.0 if quantize else to_float_rgb(ref)
    de = delta_e_image(img8 / 255.0, reff)
    s = summarize(de, mask)
    diff = np.abs(img8 - ref8).max(axis=-1)
    within = float((diff[mask] <= 2).mean()) if mask.any() else float("nan")
    out = {"de_mean": s["mean"], "de_p95": s["p95"], "de_max": s["max"], "pixels": s["pixels"],
           "rgb_within_2": within}
    if return_image:
        out["de"] = de
    return out
