"""VTK plumbing shared by every backend: where an actor is, and what its mapper draws.

Defines
-------
renderer_of, plotter_of
    The renderer of an open pyvista Plotter that holds an actor; the plotter
    of a renderer.
holds
    Whether a renderer really holds an actor (as an actor or a view prop).
mapper_input
    The dataset a mapper draws, brought up to date.
surface_of
    The polygonal surface a mapper draws, as a new shallow copy.
point_normals
    The point normals of a surface: its own, or computed as pyvista's
    ``smooth_shading`` does, on a copy.
cell_kinds
    How many vertex, line, polygon and strip cells a polydata has (what a
    per-face or per-point lighting can draw).
read_window
    The RGB pixels of a render window after a render.
user_mapper, draw_through, stop_drawing_through
    The mapper the user gave an actor, also while a backend draws the actor
    through an internal one (the NumPy backend registers it here).

Every module that needs one of these facts asks here; none keeps its own
copy. This module imports VTK and pyvista, nothing of lightmodel's above the
values layer.
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

__all__ = ["renderer_of", "plotter_of", "holds", "mapper_input", "surface_of", "point_normals", "read_window", "NoSurface", "user_mapper",
           "draw_through", "stop_drawing_through", "cell_kinds", "polygons_only"]

# actor address -> the user's mapper, while a backend draws the actor through its own
# (weak: a closed plotter's mappers are not kept alive here)
_USER_MAPPERS: weakref.WeakValueDictionary[str, Any] = weakref.WeakValueDictionary()


def user_mapper(actor: Any) -> Any:
    """The mapper the user gave ``actor`` (its current one unless a backend swapped in its own)."""
    mapper = _USER_MAPPERS.get(actor.GetAddressAsString("vtkObject"))
    return actor.GetMapper() if mapper is None else mapper


def draw_through(actor: Any, mapper: Any) -> None:
    """Record that ``actor`` now draws through an internal mapper; ``mapper`` is the user's."""
    _USER_MAPPERS[actor.GetAddressAsString("vtkObject")] = mapper


def stop_drawing_through(actor: Any) -> None:
    """The actor draws through the user's mapper again."""
    _USER_MAPPERS.pop(actor.GetAddressAsString("vtkObject"), None)


class NoSurface(ValueError):
    """The mapper draws nothing lightmodel can light as a surface (the message says why)."""


def holds(renderer: vtk.vtkRenderer, actor: vtk.vtkProp) -> bool:
    """Whether ``renderer`` draws ``actor`` (in its actors or its view props).

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.add_mesh(pv.Sphere())
    >>> holds(pl.renderer, actor)
    True
    >>> _ = pl.remove_actor(actor)
    >>> holds(pl.renderer, actor)
    False
    >>> pl.close()
    """
    # the view props first: they hold every prop; GetActors() builds a new collection at each call
    return bool(renderer.GetViewProps().IsItemPresent(actor) or renderer.GetActors().IsItemPresent(actor))


def renderer_of(actor: vtk.vtkProp) -> vtk.vtkRenderer:
    """The renderer holding ``actor``, looked up among the open pyvista plotters.

    Raises
    ------
    ValueError
        When no open plotter's renderer holds it.

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True, shape=(1, 2))
    >>> pl.subplot(0, 1)
    >>> actor = pl.add_mesh(pv.Sphere())
    >>> renderer_of(actor) is pl.renderers[1]
    True
    >>> pl.close()
    """
    from pyvista.plotting.plotter import _ALL_PLOTTERS

    for plotter in list(_ALL_PLOTTERS.values()):
        for ren in getattr(plotter, "renderers", []):
            if holds(ren, actor):
                return ren
    raise ValueError(
        f"actor {actor.GetAddressAsString('vtkObject')} is not in any open pyvista Plotter; "
        "add it first (pl.add_mesh) or pass renderer="
    )


def plotter_of(renderer: vtk.vtkRenderer) -> Any:
    """The open pyvista Plotter one of whose renderers is ``renderer``, or None."""
    from pyvista.plotting.plotter import _ALL_PLOTTERS

    for plotter in list(_ALL_PLOTTERS.values()):
        if any(ren is renderer for ren in getattr(plotter, "renderers", [])):
            return plotter
    return None


def mapper_input(mapper: vtk.vtkMapper) -> Any:
    """The dataset ``mapper`` draws, brought up to date (pyvista feeds mappers through filters).

    The mapper's input with its producing algorithm updated first (so its
    modification time follows the user's mesh); pyvista's ``mapper.dataset``
    or ``GetInput()`` for a mapper without an input connection.
    """
    if mapper.GetNumberOfInputPorts() and mapper.GetNumberOfInputConnections(0):
        mapper.GetInputAlgorithm().Update()
        return mapper.GetInputDataObject(0, 0)
    data = getattr(mapper, "dataset", None)
    if data is not None:
        return data
    return mapper.GetInput() if hasattr(mapper, "GetInput") else None


def pipeline_stamps(mapper: vtk.vtkMapper, limit: int = 8) -> tuple[tuple[Any, int], ...] | None:
    """The algorithms upstream of ``mapper`` and the datasets their sources hold, with their VTK
    modification times; None past ``limit`` objects or without an input connection.

    While every one of them keeps its time, updating the pipeline would run
    nothing (VTK's executive decides by these times), so the mapper's input is
    the dataset it was: :func:`mapper_input` need not update it again (an
    update passes through every algorithm, pyvista's Python ones included).
    A connection changed is a change of the algorithm that holds it.
    """
    if not (mapper.GetNumberOfInputPorts() and mapper.GetNumberOfInputConnections(0)):
        return None
    out: list[tuple[Any, int]] = []
    todo = [mapper.GetInputAlgorithm()]
    while todo:
        alg = todo.pop()
        out.append((alg, alg.GetMTime()))
        if alg.IsA("vtkTrivialProducer"):
            data = alg.GetOutputDataObject(0)
            if data is not None:
                out.append((data, data.GetMTime()))
        for port in range(alg.GetNumberOfInputPorts()):
            todo.extend(alg.GetInputAlgorithm(port, c) for c in range(alg.GetNumberOfInputConnections(port)))
        if len(out) > limit:
            return None
    return tuple(out)


def surface_of(mapper: vtk.vtkMapper) -> vtk.vtkPolyData:
    """The polygonal surface ``mapper`` draws, as a new object (the input is not touched).

    Raises
    ------
    NoSurface
        Without input data, or for a composite dataset (MultiBlock).
    """
    data = mapper_input(mapper)
    if data is None:
        raise NoSurface("the actor's mapper has no input data")
    if data.IsA("vtkCompositeDataSet"):
        raise NoSurface("composite datasets (MultiBlock) have no single surface")
    surface = vtk.vtkPolyData()
    if data.IsA("vtkPolyData"):
        surface.ShallowCopy(data)
        return surface
    geom = vtk.vtkDataSetSurfaceFilter()
    geom.SetInputData(data)
    geom.Update()
    surface.ShallowCopy(geom.GetOutput())
    return surface


def cell_kinds(data: Any) -> dict[str, int]:
    """How many cells of each kind a polydata has: ``verts``, ``lines``, ``polys``, ``strips``.

    Examples
    --------
    >>> import pyvista as pv
    >>> cell_kinds(pv.PolyData([[0.0, 0, 0], [1, 0, 0]]))
    {'verts': 2, 'lines': 0, 'polys': 0, 'strips': 0}
    >>> cell_kinds(pv.Plane(i_resolution=2, j_resolution=1))["polys"]
    2
    """
    return {"verts": data.GetNumberOfVerts(), "lines": data.GetNumberOfLines(), "polys": data.GetNumberOfPolys(),
            "strips": data.GetNumberOfStrips()}


def polygons_only(mapper: vtk.vtkMapper) -> bool:
    """Whether ``mapper`` draws polygons only (no points, lines or strips), so per-face lighting fits.

    A dataset that is not polydata counts as polygons (its outer surface is
    made of faces); an empty one too.
    """
    data = mapper_input(mapper)
    if data is None or not data.IsA("vtkPolyData"):
        return True
    kinds = cell_kinds(data)
    return kinds["polys"] == data.GetNumberOfCells()


def read_window(win: vtk.vtkRenderWindow) -> np.ndarray:
    """The RGB pixels of a render window after a render, row 0 at the top, uint8 (the back buffer)."""
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Modified()
    w2i.Update()
    img = w2i.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)
    return np.ascontiguousarray(a[::-1, :, :3])


def point_normals(surface: vtk.vtkDataSet) -> np.ndarray:
    """Point normals of a dataset, (n, 3): its own (as stored, no copy), else computed on a copy.

    Computed as pyvista's ``smooth_shading`` does (``vtkPolyDataNormals``
    without splitting, so the points stay the same), never stored on the
    dataset. For a dataset that is not polygonal, on its outer surface; points
    inside a volume get a zero normal (lit by the ambient term alone).

    Examples
    --------
    >>> import pyvista as pv
    >>> plane = pv.Plane()
    >>> plane.point_data.clear()
    >>> point_normals(plane)[0].tolist(), "Normals" in plane.point_data
    ([0.0, 0.0, 1.0], False)
    >>> point_normals(pv.ImageData(dimensions=(3, 3, 3)))[13].tolist()  # the centre point
    [0.0, 0.0, 0.0]
    """
    n = surface.GetPointData().GetNormals()
    if n is not None:
        return vtk_to_numpy(n)
    if not surface.IsA("vtkPolyData"):
        geom = vtk.vtkDataSetSurfaceFilter()
        geom.SetInputData(surface)
        geom.PassThroughPointIdsOn()
        geom.Update()
        outer = geom.GetOutput()
        out = np.zeros((surface.GetNumberOfPoints(), 3))
        if outer.GetNumberOfPoints():
            ids = vtk_to_numpy(outer.GetPointData().GetArray(geom.GetOriginalPointIdsName()))
            out[ids] = point_normals(outer)
        return out
    f = vtk.vtkPolyDataNormals()
    f.SetInputData(surface)
    f.ComputePointNormalsOn()
    f.ComputeCellNormalsOff()
    f.SplittingOff()
    f.ConsistencyOn()
    f.AutoOrientNormalsOff()
    f.Update()
    out = f.GetOutput()
    if out.GetNumberOfPoints() != surface.GetNumberOfPoints():  # pragma: no cover - splitting is off
        raise NoSurface("could not compute point normals")
    normals = out.GetPointData().GetNormals()
    if normals is None:  # no polygon to compute them from: points, lines, or nothing at all
        if not surface.GetNumberOfPoints():
            return np.zeros((0, 3), np.float32)
        kinds = cell_kinds(surface)
        raise NoSurface(f"the mesh has no point normals and no polygons to compute them from "
                        f"({kinds['verts']} vertex and {kinds['lines']} line cells)")
    return vtk_to_numpy(normals)
