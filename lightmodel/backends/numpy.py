"""The NumPy backend: lighting evaluated by :func:`lightmodel.shade`, shown as colours.

Defines
-------
NumpyBackend
    Per-vertex (``shading="gouraud"``) or per-face (``shading="flat"``)
    colours computed in NumPy and drawn by VTK with its lighting off; no
    shaders involved, so it works wherever VTK renders.

How it draws
------------
While attached, the actor draws a shallow copy of its surface through an
internal mapper, with an internal property whose lighting is off (VTK then
shows ``(ambient + diffuse)·colour``, so the property has ambient 0 and
diffuse 1) and back faces culled. A second, internal actor draws the back faces
(front faces culled) with colours lit from the flipped normal, which is how
VTK lights two-sided by default. Flat shading of a triangle mesh needs no
second actor: each face is shown in the colour of its side that faces the eye
(lit from the normal or the flipped normal, :func:`lightmodel.model.shade_facing`),
drawn without culling, and that colour is updated as the eye moves. Your mesh, its arrays and your mapper and
property objects are never changed: changes you make through ``actor.prop``
while attached are forwarded to your property (pyvista-level settings such as
``actor.prop.specular = 0`` directly; VTK-level ``SetSpecular`` calls at the
next render, except setting one of the values the internal property draws
with, ambient 0, specular 0, lighting off or flat interpolation, which cannot
be told from no change); ``actor.mapper`` is the internal
mapper while attached, yours is ``lm.lighting_of(actor).user_mapper``
(pyvista's ``update_scalar_bar_range`` uses yours). :meth:`NumpyBackend.detach`
puts your mapper and property back, so a render afterwards is pixel-identical
to one that never had lightmodel.

Points and lines
----------------
Points and lines are lit per point (``shading="vtk"`` and ``"auto"`` choose Gouraud for them;
``"flat"`` is refused: they have no faces), from their normal only, as VTK lights them: no
back-face actor. Without normals, points drawn as spheres and lines drawn as tubes take the
normal VTK's impostor has at each one's middle (towards the eye; for a tube, the part of that
across the line), recomputed at every camera move, so each sphere or tube is one colour, that
of its middle; plain points and lines without normals, which VTK draws unlit, are refused
(``BackendUnavailable``). An empty mesh draws nothing and keeps the backend attached.

When it recomputes
------------------
On every render (a renderer ``StartEvent`` observer) it compares the actor's
matrix, the camera, the lights and the material with the last render's, and
the modification times of your mesh, mapper and lookup table (a changed scalar
range or mesh rebuilds geometry and colours): nothing changed, nothing is done
(no VTK object is modified); only the camera moved (and every light is in the
world frame), only the view-dependent specular term is evaluated again and
added to the cached ambient + diffuse part. With numba, a move evaluates only
the rows that can show in the view: vertices (or face centroids) within the
largest polygon's extent of the frustum's four side planes; the others keep
their colours, out of sight, until a move brings them in. It is skipped when
the whole mesh is in view, when too much of it is (gathering the rows would
cost more than it saves), for surfaces drawn with edges or vertices, and for
the first view after the static part changed, which lights every row.

``color_space="linear"``: both parts come from :func:`lightmodel.shade_terms`
in linear light; they are summed, clamped and encoded to sRGB per vertex (or
face) before VTK draws them.

Colours
-------
When the actor shows scalars, the colours VTK maps them to (its lookup table
and settings, per point or per cell) multiply ka and kd, as in VTK. Per-vertex
(gouraud) lighting uses per-point colours (cell colours are averaged to the
points); per-face (flat) lighting uses per-cell colours (point colours are
averaged over each face). pyvista's default ``interpolate_before_map`` samples
colours per fragment on the GPU; here colours are per vertex.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import vtk
from numpy.typing import DTypeLike
from vtk.util.numpy_support import numpy_to_vtk, vtk_to_numpy

from .. import kernel
from ..color import linear_to_srgb
from ..frames import has_camera_lights, lights_in_world, lights_moved
from ..kernel import to_bytes
from ..model import has_specular, shade_facing, shade_sides
from ..options import COLOR_SPACES, check_choice
from ..plumbing import (
    NoSurface,
    cell_kinds,
    draw_through,
    mapper_input,
    point_normals,
    stop_drawing_through,
    surface_of,
)
from ..scene import Light, Material, as_lights, as_material
from ..transforms import normal_matrix, side_planes, vtk_to_numpy_matrix
from . import BackendUnavailable

__all__ = ["NumpyBackend"]

_FRONT, _BACK = "lightmodel_front", "lightmodel_back"
# Property settings the user may change through actor.prop while attached;
# forwarded to their property (everything else is the backend's).
_FORWARDED = [
    "Ambient", "Diffuse", "Specular", "SpecularPower", "AmbientColor", "DiffuseColor", "SpecularColor",
    "Opacity", "EdgeVisibility", "EdgeColor", "LineWidth", "PointSize", "Representation",
    "Interpolation", "Lighting", "BackfaceCulling", "FrontfaceCulling", "RenderLinesAsTubes",
    "RenderPointsAsSpheres", "VertexVisibility", "VertexColor",
]
_OVERRIDES = {"Ambient": 0.0, "Diffuse": 1.0, "Specular": 0.0, "Lighting": False, "Interpolation": 0,
              "BackfaceCulling": True, "FrontfaceCulling": False}
# With one actor (flat triangles, each face in the colour of its visible side) nothing is culled.
_OVERRIDES_ONE_ACTOR = {**_OVERRIDES, "BackfaceCulling": False}


def _copy_settings(src: Any, dst: Any, names: Sequence[str]) -> None:
    """Copy settings, writing only those that differ (no needless modification times)."""
    for n in names:
        value = getattr(src, "Get" + n)()
        if getattr(dst, "Get" + n)() != value:
            getattr(dst, "Set" + n)(value)


_FORWARDING_CLASS: type | None = None


def _forwarding_class() -> type:
    """The internal-property class, defined once (not once per attach)."""
    global _FORWARDING_CLASS
    if _FORWARDING_CLASS is None:
        import pyvista

        class _ForwardingProperty(pyvista.Property):
            """A pyvista Property whose pyvista-level settings go straight to the user's property."""

            def __setattr__(self, name: str, value: Any) -> None:
                user = self.__dict__.get("_lm_user")
                if user is not None and not name.startswith("_") and hasattr(type(user), name):
                    setattr(user, name, value)  # drawn from the next render on (sync_property)
                    return
                super().__setattr__(name, value)

        _FORWARDING_CLASS = _ForwardingProperty
    return _FORWARDING_CLASS


def _new_property_like(prop: Any) -> Any:
    """The internal property: for a pyvista Property, one whose pyvista-level settings
    (``actor.prop.specular = 0``) go straight to the user's property."""
    import pyvista

    if not isinstance(prop, pyvista.Property):
        return vtk.vtkProperty()
    internal = _forwarding_class()()
    object.__setattr__(internal, "_lm_user", prop)
    return internal


def _surface_of(mapper: Any) -> Any:
    try:
        return surface_of(mapper)
    except NoSurface as exc:
        raise BackendUnavailable(str(exc)) from exc


def _point_normals(surface: Any) -> np.ndarray:
    try:
        return point_normals(surface)
    except NoSurface as exc:  # points or lines without normals
        raise BackendUnavailable(
            f"{exc}: VTK draws such points and lines unlit (drawn as spheres or tubes, they are lit here with "
            "the normal at each one's middle); give the mesh point normals (mesh.point_data.active_normals) to "
            "light them per point, or use backend='shader', which draws them as VTK does") from exc


_CHUNK = 1 << 20  # polygons per step of the flat build (bounded temporaries)


def _polygons(surface: Any) -> tuple[np.ndarray, np.ndarray]:
    polys = surface.GetPolys()
    if surface.GetNumberOfCells() != polys.GetNumberOfCells():
        k = cell_kinds(surface)
        raise BackendUnavailable(
            f"shading='flat' lights per face, and besides its {k['polys']} polygons this mesh has {k['verts']} "
            f"vertex, {k['lines']} line and {k['strips']} triangle-strip cells, which have no face of their own: "
            "use shading='gouraud' (per point)")
    offsets = vtk_to_numpy(polys.GetOffsetsArray())
    conn = vtk_to_numpy(polys.GetConnectivityArray())
    return offsets, conn


def _cell_geometry(surface: Any, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centroids and geometric normals (Newell's method) of each polygon, in cell order, both float32.

    Built in chunks of polygons, so that no temporary grows with the mesh beyond the
    outputs; triangles (the usual case) take a direct cross product.
    """
    offsets, conn = _polygons(surface)
    n = len(offsets) - 1
    centroids = np.empty((n, 3), np.float32)  # the precision of VTK's float32 points
    normals = np.empty((n, 3), np.float32)
    if n and len(conn) == 3 * n:  # all triangles
        tri = conn.reshape(n, 3)
        for s0 in range(0, n, _CHUNK):
            t = tri[s0:s0 + _CHUNK]
            a, b, c = (points[t[:, j]].astype(np.float64) for j in range(3))
            normals[s0:s0 + _CHUNK] = np.cross(b - a, c - a)
            a += b
            a += c
            a /= 3.0
            centroids[s0:s0 + _CHUNK] = a
        return centroids, normals
    offsets = offsets.astype(np.int64)
    for s0 in range(0, n, _CHUNK):
        s1 = min(n, s0 + _CHUNK)
        o = offsets[s0:s1 + 1]
        c = conn[o[0]:o[-1]].astype(np.int64)
        sizes = np.diff(o)
        cell_of = np.repeat(np.arange(s1 - s0), sizes)
        nxt = np.arange(len(c)) + 1
        nxt[o[1:] - o[0] - 1] = o[:-1] - o[0]  # wrap around within each polygon
        a, b = points[c].astype(np.float64), points[c[nxt]].astype(np.float64)
        newell = np.stack([(a[:, 1] - b[:, 1]) * (a[:, 2] + b[:, 2]),
                           (a[:, 2] - b[:, 2]) * (a[:, 0] + b[:, 0]),
                           (a[:, 0] - b[:, 0]) * (a[:, 1] + b[:, 1])], axis=1)
        acc = np.zeros((s1 - s0, 3))
        np.add.at(acc, cell_of, newell)
        normals[s0:s1] = acc
        acc[:] = 0.0
        np.add.at(acc, cell_of, a)
        centroids[s0:s1] = acc / np.maximum(sizes, 1)[:, None]
    return centroids, normals


def _transform(v: np.ndarray, a: np.ndarray, t: np.ndarray | None = None, dtype: DTypeLike = np.float64) -> np.ndarray:
    """``v @ a.T + t`` into a new (n, 3) array of ``dtype``, in chunks (no full-size temporary).

    Each chunk is computed in the wider of ``a``'s and ``dtype``'s types, ``t`` added, then rounded
    once to ``dtype``.
    """
    out = np.empty((len(v), 3), dtype)
    for s0 in range(0, len(v), _CHUNK):
        w = v[s0:s0 + _CHUNK] @ a.T
        if t is not None:
            w += t
        out[s0:s0 + _CHUNK] = w
    return out


_SLICE = 1 << 20  # rows per step of a camera move's evaluation
# Frustum culling of a camera move's evaluation (with numba: its NumPy test costs more than the
# lighting it saves): for meshes of at least _CULL_MIN rows, and only when the rows kept are few
# enough to pay for gathering and scattering them. Measured on a 1e6-vertex sphere, 4 point
# lights, 2 threads (Python per move, lit all -> culled): Gouraud 31 -> 30 ms at 21 % kept and
# 33 -> 14 ms at 9 %; flat triangles (one actor, 2e6 faces) 53 -> 35 ms at 21 % and 22 ms at 9 %.
_CULL_MIN = 1 << 15
_CULL_KEEP = {False: 0.15, True: 0.35}  # by self._one_actor


def _positions(P: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World positions of ``P`` under ``M`` as float32 relative to a float64 origin: ``(P', origin)``.

    With an identity matrix, ``P`` itself (a view of VTK's array) and origin 0.
    Otherwise ``M·P − origin``, with the origin the transformed centre of
    ``P``'s bounds: float32 then keeps the points' precision relative to the
    mesh's size wherever the actor is placed (lights and eye move by -origin).
    Computed in float64 chunk by chunk; no (n, 3) float64 array survives.
    """
    if np.array_equal(M, np.eye(4)) and P.dtype in (np.float32, np.float64):
        return P, np.zeros(3)
    centre = (P.min(axis=0).astype(np.float64) + P.max(axis=0)) / 2 if len(P) else np.zeros(3)
    origin = M[:3, :3] @ centre + M[:3, 3]
    return _transform(P, M[:3, :3], M[:3, 3] - origin, np.float32), origin


def _take(a: np.ndarray, sel: slice | np.ndarray) -> np.ndarray:
    """Rows ``sel`` of ``a``: a view for a slice, else ``np.take`` (several times faster than ``a[idx]``)."""
    return a[sel] if isinstance(sel, slice) else np.take(a, sel, axis=0)


def _put(a: np.ndarray, sel: slice | np.ndarray, values: np.ndarray) -> None:
    """``a[sel] = values`` for C-contiguous rows, an index array put as whole rows (one copy each)."""
    if isinstance(sel, slice) or a.ndim == 1:
        a[sel] = values
        return
    row = np.dtype((np.void, a.dtype.itemsize * a.shape[1]))
    np.put(a.view(row).ravel(), sel, np.ascontiguousarray(values, a.dtype).view(row).ravel())


def _impostor(surface: Any, prop: Any) -> str | None:
    """``"spheres"`` or ``"tubes"`` where VTK draws points as spheres or lines as tubes with normals
    it makes itself (the mesh has none and no faces), else None."""
    k = cell_kinds(surface)
    if k["polys"] + k["strips"] or surface.GetPointData().GetNormals() is not None or not surface.GetNumberOfPoints():
        return None
    as_points = prop.GetRepresentation() == vtk.VTK_POINTS or not k["lines"]
    if as_points:
        return "spheres" if prop.GetRenderPointsAsSpheres() else None
    return "tubes" if not k["verts"] and prop.GetRenderLinesAsTubes() else None


def _tangents(surface: Any, points: np.ndarray) -> np.ndarray:
    """Unit tangents of the polylines at each point: the sum of its segments' directions."""
    lines = surface.GetLines()
    offsets = vtk_to_numpy(lines.GetOffsetsArray()).astype(np.int64)
    conn = vtk_to_numpy(lines.GetConnectivityArray()).astype(np.int64)
    T = np.zeros((len(points), 3))
    if len(conn) > 1:
        starts = np.arange(len(conn) - 1)
        within = np.ones(len(conn) - 1, bool)
        within[offsets[1:-1] - 1] = False  # no segment from one line's end to the next line's start
        a, b = conn[starts[within]], conn[starts[within] + 1]
        d = points[b].astype(np.float64) - points[a]
        np.add.at(T, a, d)
        np.add.at(T, b, d)
    length = np.linalg.norm(T, axis=1, keepdims=True)
    return np.divide(T, length, out=np.zeros_like(T), where=length > 0)


def _all_triangles(surface: Any) -> bool:
    offsets, conn = _polygons(surface)
    return len(conn) == 3 * (len(offsets) - 1)


def _cell_topology(surface: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(connectivity, cell of each entry, polygon sizes): for averaging colours between points and cells."""
    offsets, conn = _polygons(surface)
    sizes: np.ndarray = np.diff(offsets.astype(np.int64))
    return conn.astype(np.int64), np.repeat(np.arange(len(sizes)), sizes), sizes


class NumpyBackend:
    """Lighting computed in NumPy, shown as per-vertex or per-face colours.

    Parameters
    ----------
    actor : vtkActor (or pyvista.Actor)
    renderer : vtkRenderer
        The renderer whose camera is the eye.
    material : Material
    lights : Light or sequence of Light
    shading : {"gouraud", "flat"}
        Per-vertex or per-face evaluation. ``"phong"`` (per fragment) is not a
        NumPy-backend mode: ``lm.apply`` maps it to ``"gouraud"`` with a warning
        when it falls back here.
    color_space : {"srgb", "linear"}
        Light display values (default, as VTK) or linear light, encoded to
        sRGB after summing (as :func:`lightmodel.shade`'s ``color_space``).

    Attributes
    ----------
    evaluations : dict
        How many full and specular-only evaluations were done (for tests and
        benchmarks).
    """

    name = "numpy"
    shadings = ("gouraud", "flat")
    lights_actor = True
    own_mapper = True
    samples_shadows = False
    numpy_fallback = False

    def __init__(self, actor: Any, renderer: Any, material: Material, lights: Light | Sequence[Light],
                 shading: str = "gouraud", *, color_space: str = "srgb") -> None:
        check_choice(color_space, "color_space", COLOR_SPACES)
        self.color_space = color_space
        if shading not in self.shadings:
            raise ValueError(
                f"shading={shading!r}: the NumPy backend evaluates per vertex ('gouraud') or per face ('flat')"
            )
        user_mapper = actor.GetMapper()
        if user_mapper is None:
            raise BackendUnavailable("the actor has no mapper")
        self.actor, self.renderer = actor, renderer
        self.material, self.lights, self.shading = as_material(material), as_lights(lights), shading
        self.evaluations = {"full": 0, "specular": 0}
        self.attached = False
        self._user_mapper = user_mapper
        self._user_prop = actor.GetProperty()
        # Everything is built and evaluated before the actor is touched: a failure here
        # (no surface, a NaN point or normal, an overflowing matrix) leaves it as it was.
        self._surface = _surface_of(user_mapper)
        self._build_geometry()
        self._colors = self._mapped_colors()
        self._mapper = self._make_mapper(_FRONT)
        # A pyvista Property when the actor is pyvista's, so `actor.prop.diffuse = ...` keeps working.
        self._prop = _new_property_like(self._user_prop)
        self._sync_property(initial=True)
        self._back = vtk.vtkActor()
        self._back.SetMapper(self._make_mapper(_BACK))
        self._back.SetProperty(vtk.vtkProperty())
        self._back.PickableOff()
        self._cache: dict[str, Any] = {}
        self._data_mtime = self._data_key()
        self._back_prop_source = None
        self._observer = None
        self._probe = vtk.vtkCamera()  # a copy of the camera with a fixed clipping range: the frustum's sides
        self._evaluate()
        self._swap_in()

    def _swap_in(self) -> None:
        """The one step that changes the actor and the renderer; undone whole if any part fails."""
        try:
            draw_through(self.actor, self._user_mapper)
            self.actor.SetMapper(self._mapper)
            self.actor.SetProperty(self._prop)
            self._place_back()
            self._observer = self.renderer.AddObserver(vtk.vtkCommand.StartEvent, self._on_render)
            self.attached = True
            self.refresh()
        except BaseException:
            self._swap_out()
            raise

    def _place_back(self) -> None:
        """The back-face actor in the renderer when this mode draws one, out of it when not."""
        if self._one_actor or self._faceless:
            self.renderer.RemoveActor(self._back)
        elif not self.renderer.HasViewProp(self._back):
            self.renderer.AddActor(self._back)

    def _swap_out(self) -> None:
        if self._observer is not None:
            self.renderer.RemoveObserver(self._observer)
            self._observer = None
        self.renderer.RemoveActor(self._back)
        self.actor.SetMapper(self._user_mapper)
        self.actor.SetProperty(self._user_prop)
        stop_drawing_through(self.actor)
        self.attached = False

    # ------------------------------------------------------------------ set-up
    def _build_geometry(self) -> None:
        s = self._surface
        # VTK's own arrays, viewed, not copied (no (n, 3) float64 survives the build but the
        # transformed positions the model needs in float64)
        pts = vtk_to_numpy(s.GetPoints().GetData()) if s.GetPoints() else np.zeros((0, 3), np.float32)
        self._points = pts
        self._impostor = None if self.shading != "gouraud" else _impostor(s, self._user_prop)
        self._tangents: np.ndarray | None = None
        if self._impostor is not None:  # normals from the eye at every view (_impostor_normals)
            self._normals = np.zeros((len(pts), 3), np.float32)
            self._tangents = _tangents(s, pts) if self._impostor == "tubes" else None
            self._n = len(pts)
        elif self.shading == "gouraud":
            own = s.GetPointData().GetNormals()
            self._normals = vtk_to_numpy(own) if own is not None else _point_normals(s).astype(np.float32)
            self._n = len(pts)
        else:
            self._centroids, self._face_normals = _cell_geometry(s, pts)
            self._n = len(self._centroids)
        # Flat triangles: one actor, each face in the colour of its side facing the eye (a polygon
        # of more vertices is drawn as triangles whose sides can differ: two actors, as Gouraud).
        self._one_actor = self.shading == "flat" and _all_triangles(s)
        # Points and lines only: VTK lights them from their normal (no back side), so no back-face actor
        k = cell_kinds(s)
        self._faceless = k["polys"] + k["strips"] == 0
        self._extent: float | None = None  # largest polygon's bounding-box diagonal (model space), when needed
        self._mesh = vtk.vtkPolyData()
        self._mesh.ShallowCopy(s)
        self._arrays: dict[str, tuple[np.ndarray, Any]] = {}
        data = self._mesh.GetPointData() if self.shading == "gouraud" else self._mesh.GetCellData()
        for name in (_FRONT, _BACK):
            arr = np.zeros((self._n, 3), np.uint8)
            varr = numpy_to_vtk(arr, deep=False)
            varr.SetName(name)
            data.AddArray(varr)
            self._arrays[name] = (arr, varr)

    def _mapped_colors(self) -> np.ndarray | None:
        """Colours the user's mapper shows (per point for gouraud, per cell for flat), or None."""
        m = self._user_mapper
        if not m.GetScalarVisibility():
            return None
        tmp = vtk.vtkPolyDataMapper()
        tmp.ShallowCopy(m)
        tmp.SetInputData(self._surface)
        tmp.SetInterpolateScalarsBeforeMapping(False)  # else VTK maps to texture coordinates, not colours
        rgba = tmp.MapScalars(self._surface, 1.0)
        if rgba is None or rgba.GetNumberOfTuples() == 0:
            return None
        c = vtk_to_numpy(rgba)[:, :3].astype(np.float64) / 255.0
        per_point = len(c) == self._surface.GetNumberOfPoints() and tmp.GetScalarMode() != vtk.VTK_SCALAR_MODE_USE_CELL_DATA \
            and tmp.GetScalarMode() != vtk.VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
        if per_point and self._n == len(c) and self.shading == "gouraud":
            return c
        if self.shading == "flat" and not per_point and len(c) == self._n:
            return c
        # Mismatched association: average to what this mode lights.
        conn, cell_of, sizes = _cell_topology(self._surface)
        if self.shading == "gouraud":  # cell colours -> points
            acc = np.zeros((len(self._points), 3))
            cnt = np.zeros(len(self._points))
            np.add.at(acc, conn, c[cell_of])
            np.add.at(cnt, conn, 1)
            return acc / np.maximum(cnt, 1)[:, None]
        acc = np.zeros((len(sizes), 3))
        np.add.at(acc, cell_of, c[conn])
        return acc / np.maximum(sizes, 1)[:, None]

    def _make_mapper(self, array: str) -> Any:
        m = vtk.vtkPolyDataMapper()
        m.SetInputData(self._mesh)
        m.ScalarVisibilityOn()
        m.SetColorModeToDirectScalars()
        if self.shading == "gouraud":
            m.SetScalarModeToUsePointFieldData()
        else:
            m.SetScalarModeToUseCellFieldData()
        m.SelectColorArray(array)
        m.SetInterpolateScalarsBeforeMapping(False)
        return m

    def sync_property(self) -> None:
        """Forward edits made through ``actor.prop`` to the user's property now.

        Called on every render; :class:`lightmodel.Lighting` calls it before it
        reads the material from the user's property.
        """
        self._sync_property()

    def _sync_property(self, initial: bool = False) -> None:
        """Forward user edits of the internal property, then impose the backend's settings.

        An edit is a setting whose value differs from what this method left
        there last time (overridden settings included: ``actor.prop.specular =
        0.7`` reaches the user's property although the internal one draws with
        specular 0).
        """
        if not initial:
            for name, value in self._prop_snapshot.items():
                now = getattr(self._prop, "Get" + name)()
                if now != value:
                    getattr(self._user_prop, "Set" + name)(now)
        _copy_settings(self._user_prop, self._prop, [n for n in _FORWARDED if n not in _OVERRIDES])
        for k, v in (_OVERRIDES_ONE_ACTOR if self._one_actor else _OVERRIDES).items():
            if getattr(self._prop, "Get" + k)() != v:
                getattr(self._prop, "Set" + k)(v)
        self._prop_snapshot: dict[str, Any] = {n: getattr(self._prop, "Get" + n)() for n in _FORWARDED}

    # ------------------------------------------------------------------ per render
    def _on_render(self, _obj: Any, _event: str) -> None:
        self.refresh()

    def refresh(self) -> None:
        """Bring the colours up to date with the camera, transform, lights and material."""
        self._sync_property()
        self._follow_data()
        self._sync_back()
        self._evaluate()

    def _sync_back(self) -> None:
        back = self._back
        if back.GetUserMatrix() is not self.actor.GetMatrix():
            back.SetUserMatrix(self.actor.GetMatrix())
        if back.GetVisibility() != self.actor.GetVisibility():
            back.SetVisibility(self.actor.GetVisibility())
        if self._prop.GetMTime() != self._back_prop_source:
            bp = back.GetProperty()
            bp.DeepCopy(self._prop)
            bp.BackfaceCullingOff(), bp.FrontfaceCullingOn()
            self._back_prop_source = self._prop.GetMTime()

    def _evaluate(self) -> None:
        """The colours of both sides (only the view-dependent part when only the camera moved).

        A mirroring matrix (det < 0) reverses the winding of every face, so the
        side VTK rasterises as front is the surface's inner side: its colours
        are lit from the flipped normal, and the back side's from the normal.
        """
        cam = self.renderer.GetActiveCamera()
        M = vtk_to_numpy_matrix(self.actor.GetMatrix())
        parallel = bool(cam.GetParallelProjection())
        view = tuple(cam.GetDirectionOfProjection()) if parallel else tuple(cam.GetPosition())
        planes = self._frustum(cam)
        key_view = (parallel, view, None if planes is None else planes.tobytes())
        camera_lights = has_camera_lights(self.lights)
        lights = lights_in_world(self.lights, cam) if camera_lights else self.lights
        key_static = (M.tobytes(), self.material, lights) + ((key_view,) if self._impostor else ())
        c = self._cache
        if c.get("static") != key_static:
            P = self._points if self.shading == "gouraud" else self._centroids
            N = self._normals if self.shading == "gouraud" else self._face_normals
            mirror = -1.0 if np.linalg.slogdet(M[:3, :3])[0] < 0 else 1.0
            c["sides"] = ((_FRONT, mirror), (_BACK, -mirror))
            c["P"], c["origin"] = _positions(P, M)
            c["M"] = M
            nm = normal_matrix(M, name="the actor's matrix (actor.scale, orientation, user_matrix)")
            s = np.abs(nm).max()
            nm = nm / s if s > 0 else nm
            c["N"] = N if np.array_equal(nm, np.eye(3)) else _transform(N, nm.astype(np.float32), None, np.float32)
            if self._impostor is not None:
                c["N"] = self._impostor_normals(c["P"], M, parallel, view, c["origin"])
            c["lights"] = lights_moved(lights, -c["origin"]) if c["origin"].any() else lights
            c["static"], c["view"], c["facing"], c["ad"] = key_static, None, None, None
            if self._one_actor:  # ambient + diffuse of the side each face shows: with the view (_show_faces)
                c["shown"] = np.empty((self._n, 3), np.float32)
            else:
                front, back = shade_sides(c["P"], c["N"], self.material, c["lights"], terms="view_independent",
                                          colors=self._colors, color_space=self.color_space, dtype=np.float32)
                c["ad"] = {side: (front if sgn > 0 else back) for side, sgn in c["sides"]}  # lit from N and -N
                del front, back
            self.evaluations["full"] += 1
        elif c.get("view") != key_view:
            if not self._one_actor and not has_specular(self.material, c["lights"]):
                c["view"] = key_view  # nothing depends on the eye: the colours shown stay right
                return
            self.evaluations["specular"] += 1
        if c.get("view") != key_view:
            # the first view after the static part changed lights every row (they all need colours)
            self._show_view(parallel, view, None if c.get("view") is None else planes)
            c["view"] = key_view

    def _impostor_normals(self, P: np.ndarray, M: np.ndarray, parallel: bool, view: tuple[float, ...],
                          origin: np.ndarray) -> np.ndarray:
        """The normal at the middle of each sphere or tube VTK draws: towards the eye (spheres), or
        the part of it across the line (tubes), in the world (``P`` relative to ``origin``)."""
        if parallel:
            V = np.broadcast_to(-np.asarray(view, np.float64), P.shape)
        else:
            V = (np.asarray(view, np.float64) - origin) - P
        if self._tangents is not None:
            T = self._tangents @ M[:3, :3].T
            T /= np.maximum(np.linalg.norm(T, axis=1, keepdims=True), 1e-300)
            V = V - np.sum(V * T, axis=1, keepdims=True) * T
        length = np.linalg.norm(V, axis=1, keepdims=True)
        return np.divide(V, length, out=np.zeros_like(V), where=length > 0).astype(np.float32)

    def _frustum(self, cam: Any) -> np.ndarray | None:
        """The view's four side planes in world coordinates, or None where nothing is culled.

        Culled: a surface drawn without edges or vertices (their lines and points can reach a
        few pixels past their geometry), of at least :data:`_CULL_MIN` rows, with numba.
        """
        p = self._prop
        if (self._n < _CULL_MIN or not kernel.available() or p.GetRepresentation() != vtk.VTK_SURFACE
                or p.GetEdgeVisibility() or p.GetVertexVisibility()):
            return None
        probe = self._probe
        probe.DeepCopy(cam)
        probe.SetClippingRange(1.0, 2.0)  # VTK refits it every frame; the side planes do not depend on it
        aspect = self.renderer.GetTiledAspectRatio()
        clip = vtk_to_numpy_matrix(probe.GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0))
        return side_planes(clip) if np.isfinite(clip).all() else None

    def _view_rows(self, planes: np.ndarray | None) -> np.ndarray | None:
        """The rows a camera move must light: those that can show in the view, or None for all.

        A vertex is kept within the largest polygon's extent of the frustum (any face it is part
        of that reaches into the view lies within that distance of it), a face's centroid
        likewise; everything else cannot be seen, and keeps its colours until it can.
        """
        c = self._cache
        if planes is None:
            return None
        pl = planes.copy()
        pl[:, 3] += pl[:, :3] @ c["origin"]  # for positions relative to the origin
        b = self._surface.GetBounds()
        corners = np.array([[x, y, z, 1.0] for x in b[:2] for y in b[2:4] for z in b[4:]]) @ c["M"].T
        if (corners[:, :3] @ planes[:, :3].T + planes[:, 3] >= 0).all():
            return None  # the whole mesh is in the view
        if self._extent is None:
            try:
                offsets, conn = _polygons(self._surface)
            except BackendUnavailable:  # strips or lines: not culled
                self._extent = np.inf
            else:
                self._extent = kernel.largest_polygon(self._points, offsets, conn)
        size = float(np.linalg.norm(corners[0, :3] - corners[7, :3]))
        margin = self._extent * np.linalg.norm(c["M"][:3, :3], 2) + 1e-6 * size
        if not np.isfinite(margin):
            return None
        keep, count = kernel.in_view(c["P"], pl, float(margin))
        if count > _CULL_KEEP[self._one_actor] * self._n:
            return None
        return np.flatnonzero(keep)

    def _pieces(self, rows: np.ndarray | None) -> Any:
        """Slices of :data:`_SLICE` rows over all rows (None), or pieces of ``rows``."""
        if rows is None:
            for s0 in range(0, self._n, _SLICE):
                yield slice(s0, min(self._n, s0 + _SLICE))
        else:
            for s0 in range(0, len(rows), _SLICE):
                yield rows[s0:s0 + _SLICE]

    def _write_bytes(self, arr: np.ndarray, sel: slice | np.ndarray, ad: np.ndarray, spec: np.ndarray) -> None:
        """The 8-bit colours of rows ``sel`` from their ambient + diffuse and specular parts."""
        out = arr[sel] if isinstance(sel, slice) else np.empty((len(sel), 3), np.uint8)
        if self.color_space == "linear":  # summed and clamped in linear light, then encoded
            rgb = np.clip(ad + spec, 0.0, 1.0)
            rgb = np.clip(linear_to_srgb(rgb), 0.0, 1.0).astype(np.float32)
            to_bytes(rgb, np.zeros_like(rgb), out)
        else:
            to_bytes(ad, spec, out)
        if not isinstance(sel, slice):
            _put(arr, sel, out)

    def _show_faces(self, kw: dict[str, Any], rows: np.ndarray | None) -> None:
        """One actor: each face's visible side, its ambient + diffuse kept and the specular for this view.

        Faces are lit from N where ``N·(eye − P) >= 0``, from -N elsewhere (the side the eye sees,
        drawn without culling). The ambient + diffuse of the side shown is kept per face (one
        (n, 3) array): a move recomputes it only for the faces that turned. Without a specular
        term only those faces need new colours: when none turned, nothing is uploaded. Only
        ``rows`` (None: all) are lit; the first evaluation lights all.
        """
        c = self._cache
        arr, varr = self._arrays[_FRONT]
        specular = has_specular(self.material, c["lights"])
        first = c["facing"] is None  # the full evaluation: every face's static part, its values validated
        if first:
            rows = None
        changed = False
        facing = np.empty(self._n, np.bool_) if first else c["facing"]
        shown = c["shown"]
        for sel in self._pieces(rows):
            if first:  # both sides' static parts (validating the slice), before the view's pass
                front, back = shade_sides(c["P"][sel], c["N"][sel], self.material, c["lights"],
                                          terms="view_independent", colors=self._slice_colors(sel),
                                          color_space=self.color_space, dtype=np.float32)
            spec, side = shade_facing(_take(c["P"], sel), _take(c["N"], sel), self.material, c["lights"],
                                      terms="view_dependent", color_space=self.color_space, validate=False,
                                      dtype=np.float32, **kw)
            if not first:
                turned = np.flatnonzero(side != _take(facing, sel))
                if not (len(turned) or specular):
                    continue
                if len(turned):  # the static part of the side these faces show now
                    at = sel.start + turned if isinstance(sel, slice) else sel[turned]
                    front, back = shade_sides(_take(c["P"], at), _take(c["N"], at), self.material, c["lights"],
                                              terms="view_independent", colors=self._slice_colors(at),
                                              color_space=self.color_space, validate=False, dtype=np.float32)
                    np.copyto(front, back, where=~side[turned, None])
                    _put(shown, at, front)
                    del front, back, at
            else:
                np.copyto(front, back, where=~side[:, None])
                shown[sel] = front
                del front, back
            changed = True
            _put(facing, sel, side)
            self._write_bytes(arr, sel, _take(shown, sel), spec)
            del spec, side
        c["facing"] = facing
        if changed:
            varr.Modified()

    def _slice_colors(self, rows: slice | np.ndarray) -> np.ndarray | None:
        return None if self._colors is None else _take(self._colors, rows)

    def _show_view(self, parallel: bool, view: tuple[float, ...], planes: np.ndarray | None = None) -> None:
        """Add the specular part for this view to the cached ambient + diffuse, into both sides' 8-bit colours.

        Both sides come from one pass (:func:`lightmodel.model.shade_sides`), slice by slice of
        :data:`_SLICE` rows, so the temporaries stay a few MB whatever the mesh; the points,
        normals and colours were validated by the full evaluation. Only the rows that can show
        in the view (``planes``, :meth:`_view_rows`; None: all) are lit.
        """
        c = self._cache
        kw = {"view_direction": view} if parallel else {"eye": tuple(np.asarray(view, float) - c["origin"])}
        rows = self._view_rows(planes)
        c["lit_rows"] = self._n if rows is None else len(rows)  # for tests and benchmarks
        if self._one_actor:
            self._show_faces(kw, rows)
            return
        for sel in self._pieces(rows):
            front, back = shade_sides(_take(c["P"], sel), _take(c["N"], sel), self.material, c["lights"],
                                      terms="view_dependent", color_space=self.color_space, validate=False,
                                      dtype=np.float32, **kw)
            for side, sgn in c["sides"]:
                self._write_bytes(self._arrays[side][0], sel, _take(c["ad"][side], sel), front if sgn > 0 else back)
            del front, back
        for _, varr in self._arrays.values():
            varr.Modified()

    def _data_key(self) -> tuple[Any, Any, Any]:
        m = self._user_mapper
        lut = m.GetLookupTable() if m.GetScalarVisibility() else None
        data = mapper_input(m)
        return (m.GetMTime(), None if lut is None else lut.GetMTime(), None if data is None else data.GetMTime())

    def _follow_data(self) -> None:
        """Rebuild geometry and colours when the user's mesh, mapper or lookup table changed."""
        key = self._data_key()
        if key == self._data_mtime:
            return
        self._surface = _surface_of(self._user_mapper)
        self._build_geometry()
        self._colors = self._mapped_colors()
        self._mapper.SetInputData(self._mesh)
        self._back.GetMapper().SetInputData(self._mesh)
        self._cache.clear()
        self._data_mtime = self._data_key()
        self._place_back()
        self._sync_property()

    # ------------------------------------------------------------------ interface
    def update(self, material: Material, lights: Light | Sequence[Light], shading: str | None = None, *,
               color_space: str | None = None) -> None:
        """Use new values; a change of shading rebuilds the geometry (None keeps shading / colour space)."""
        if color_space is not None:
            check_choice(color_space, "color_space", COLOR_SPACES)
            self.color_space = color_space
        self.material, self.lights = as_material(material), as_lights(lights)
        if shading is not None and shading != self.shading:
            if shading not in ("gouraud", "flat"):
                raise ValueError(f"shading={shading!r}: the NumPy backend evaluates per vertex or per face")
            self.shading = shading
            self._build_geometry()
            self._colors = self._mapped_colors()
            self._mapper = self._make_mapper(_FRONT)
            self._back.SetMapper(self._make_mapper(_BACK))
            self.actor.SetMapper(self._mapper)
            if self.attached:
                self._place_back()
        self._cache.clear()
        self.refresh()

    def detach(self) -> None:
        """Put the user's mapper and property back and remove the internal actor."""
        if not self.attached:
            return
        self._sync_property()  # forward the last edits
        self._swap_out()
