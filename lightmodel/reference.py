"""The per-pixel reference for lightmodel's images: VTK's rasteriser for coverage, the model in NumPy.

Defines
-------
render_reference
    The lighting model evaluated per pixel of a pyvista Plotter in NumPy:
    positions and interpolated normals per pixel from VTK's own rasteriser
    (an ID pass) and exact ray–triangle intersection, shaded with
    :func:`lightmodel.shade` for each lightmodel actor's material and lights.
    The oracle for per-fragment (Phong) results.
fan_triangles
    The triangles VTK's mapper draws for a polydata's polygons.
CameraView, renderer_of, world_lights
    A window's rays through pixel centres, the renderer of a plotter, and
    lights placed in the world: what :mod:`lightmodel.analytic` casts its
    rays with too.
SHADINGS
    The shading modes of the reference.

The analytic surfaces and their ground truth (:func:`lightmodel.render_analytic`)
are in :mod:`lightmodel.analytic`; the comparison of an image with a reference
(:func:`lightmodel.metrics.compare`) in :mod:`lightmodel.metrics`.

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
J. Graphics Tools 2(1), 1997.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from typing import Any, Literal, overload

import numpy as np

from .frames import has_camera_lights, lights_in_world
from .model import shade, shade_terms
from .options import MODEL_SHADINGS
from .plumbing import read_window
from .scene import Light, as_lights, as_material
from .transforms import normal_matrix, vtk_to_numpy_matrix

__all__ = ["render_reference", "fan_triangles", "CameraView", "renderer_of", "world_lights", "SHADINGS"]

#: Shading modes of the references: per pixel with interpolated normals
#: (``"phong"``), per vertex interpolated (``"gouraud"``, as lightmodel's
#: Gouraud shader), per pixel with the face normal (``"flat"``, as its flat shader).
SHADINGS = MODEL_SHADINGS


# =========================================================================== camera and window
class CameraView:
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


def renderer_of(plotter: Any) -> tuple[Any, Any]:
    """The renderer and render window of a pyvista Plotter (its active renderer) or of a vtkRenderer."""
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


def world_lights(lights: Light | Iterable[Light], camera: Any) -> tuple[Light, ...]:
    """``lights`` with those in the camera's frame placed in the world for ``camera``."""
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
    renderer, win = renderer_of(plotter)
    if win is None:
        raise ValueError("the renderer is not in a render window")
    size = win.GetSize()
    view = CameraView(renderer, size)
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
        lights = world_lights(lit.lights, view.camera)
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
