"""The built-in meshes a scene names, their options checked, and what makes a mesh unrenderable.

Defines
-------
EXAMPLES
    The built-in meshes a scene's ``[mesh] example`` may name: pyvista's
    geometric sources and the examples shipped inside pyvista.
example_keywords, example_options
    An example's keywords read from its function's signature, and options
    checked against them and :data:`~lightmodel.scenefile.values.LIMITS`
    (an upper bound on the vertices they make, computed before the mesh is).
mesh_problem, cells_problem, scalars_problem
    What keeps a mesh from being drawn (empty, not finite, no faces, too
    large), what is broken in its cells (sizes, point ids out of range), and
    what keeps one of its arrays from being mapped to colours.

It checks meshes already made; reading a mesh file is
:mod:`~lightmodel.scenefile.meshfiles`'s job, and whether the camera sees
the mesh :mod:`~lightmodel.scenefile.render`'s.
"""

from __future__ import annotations

import importlib
import inspect
import re
from collections.abc import Callable
from typing import Any

from ..camera import plain
from ..inputs import show
from .errors import BadValue, clip_text
from .values import LIMITS, check_boolean, check_choice, check_integer, check_number, check_vector

__all__ = ["EXAMPLES", "example_keywords", "example_options", "mesh_problem", "cells_problem", "scalars_problem"]


#: Built-in meshes: pyvista geometric sources and the examples shipped inside pyvista.
EXAMPLES: dict[str, tuple[str, str]] = {
    "sphere": ("pyvista", "Sphere"),
    "cube": ("pyvista", "Cube"),
    "cylinder": ("pyvista", "Cylinder"),
    "cone": ("pyvista", "Cone"),
    "plane": ("pyvista", "Plane"),
    "arrow": ("pyvista", "Arrow"),
    "disc": ("pyvista", "Disc"),
    "icosphere": ("pyvista", "Icosphere"),
    "torus": ("pyvista", "ParametricTorus"),
    "superquadric": ("pyvista", "Superquadric"),
    "airplane": ("pyvista.examples", "load_airplane"),
    "ant": ("pyvista.examples", "load_ant"),
    "nut": ("pyvista.examples", "load_nut"),
    "globe": ("pyvista.examples", "load_globe"),
    "hexbeam": ("pyvista.examples", "load_hexbeam"),
    "random_hills": ("pyvista.examples", "load_random_hills"),
    "sphere_file": ("pyvista.examples", "load_sphere"),
}


# --------------------------------------------------------------------------- meshes
def _r(o: dict[str, Any], key: str) -> int:
    """A resolution as VTK uses it: below its minimum (3 to 8, by source) VTK clamps it up."""
    return max(int(o[key]), 8)


#: Upper bounds on the vertices each example makes from its options.
_VERTEX_BOUNDS: dict[str, Callable[[dict[str, Any]], int]] = {
    "sphere": lambda o: (_r(o, "theta_resolution") * max(o["phi_resolution"] - 2, 0) + 2
                         if (o["start_theta"], o["end_theta"], o["start_phi"], o["end_phi"]) == (0, 360, 0, 180)
                         and o["theta_resolution"] >= 3 and o["phi_resolution"] >= 3
                         else (_r(o, "theta_resolution") + 1) * _r(o, "phi_resolution") + 2),
    "cube": lambda o: 24,
    "cylinder": lambda o: 4 * _r(o, "resolution") + 2,
    "cone": lambda o: _r(o, "resolution") + 1,
    "plane": lambda o: (_r(o, "i_resolution") + 1) * (_r(o, "j_resolution") + 1),
    "arrow": lambda o: 4 * (_r(o, "tip_resolution") + _r(o, "shaft_resolution")) + 10,
    "disc": lambda o: (_r(o, "r_res") + 1) * _r(o, "c_res"),
    "icosphere": lambda o: 10 * 4 ** min(o["nsub"], 16) + 2,
    "torus": lambda o: _r(o, "u_res") * _r(o, "v_res"),
    "superquadric": lambda o: 2 * (_r(o, "theta_resolution") + 8) * (_r(o, "phi_resolution") + 8),
}
#: Positive lengths: zero or negative sizes make an empty or inside-out mesh.
_POSITIVE = {"radius", "height", "x_length", "y_length", "z_length", "i_size", "j_size", "outer", "tip_length",
             "tip_radius", "shaft_radius", "size", "ringradius", "crosssectionradius", "thickness"}


def example_keywords(name: str) -> dict[str, tuple[str | tuple[str, ...], Any]]:
    """The keywords of an example's function: name -> (kind, default), from its signature.

    kind is ``"int"``, ``"float"``, ``"bool"``, ``"vector3"``, ``"vector6"``,
    a tuple of strings (choices) or ``("float", choices...)``.

    Examples
    --------
    >>> example_keywords("icosphere")["nsub"]
    ('int', 3)
    """
    module, func = EXAMPLES[name]
    fn = getattr(importlib.import_module(module), func)
    params = dict(inspect.signature(fn).parameters)
    if any(p.kind == p.VAR_KEYWORD for p in params.values()):
        import pyvista as pv  # ParametricTorus passes **kwargs to surface_from_para

        params.update({k: v for k, v in inspect.signature(pv.surface_from_para).parameters.items()
                       if k != "parametric_function"})
    out: dict[str, tuple[str | tuple[str, ...], Any]] = {}
    for key, p in params.items():
        if p.kind not in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY):
            continue
        ann = str(p.annotation)
        kind: str | tuple[str, ...]
        choices = tuple(re.findall(r"'([^']*)'", ann.split("Literal[", 1)[1])) if "Literal[" in ann else ()
        if "VectorLike" in ann:
            kind = "vector6" if key == "bounds" else "vector3"
        elif ann.startswith("bool"):
            kind = "bool"
        elif ann.startswith("int"):
            kind = "int"
        elif ann.startswith("float"):
            kind = ("float", *choices) if choices else "float"
        elif choices:
            kind = choices
        elif ann.startswith("str"):  # Cube's point dtype
            kind = ("float32", "float64")
        else:
            continue  # not settable from a scene file
        out[key] = (kind, p.default)
    return out


def _check_option(kind: str | tuple[str, ...], key: str, v: Any) -> object:
    if kind == "int":
        return check_integer(v, lo=0, hi=LIMITS["resolution per axis"],
                             what="an integer (the limit on mesh resolution per axis applies)")
    if kind == "bool":
        return check_boolean(v)
    if kind in ("vector3", "vector6"):
        return list(check_vector(v, 3 if kind == "vector3" else 6, nonzero=key in ("direction", "normal", "scale")))
    if kind == "float" or (isinstance(kind, tuple) and kind[0] == "float"):
        if isinstance(v, str) and isinstance(kind, tuple) and v in kind[1:]:
            return v
        return check_number(v, lo=0.0 if key in _POSITIVE else -LIMITS["coordinate"], lo_open=key in _POSITIVE,
                            hi=LIMITS["coordinate"])
    return check_choice(v, kind)


def example_options(name: str, options: dict[str, Any]) -> dict[str, Any]:
    """Check an example's options against its signature and the limits; the keywords to call it with.

    Raises ``ValueError`` naming the option and the limit that applies.

    Examples
    --------
    >>> example_options("sphere", {"theta_resolution": 3162, "phi_resolution": 3164})  # the benchmark's 1e7
    {'theta_resolution': 3162, 'phi_resolution': 3164}
    >>> try:
    ...     example_options("sphere", {"phi_resolution": 65536})
    ... except ValueError as e:
    ...     print(e)
    phi_resolution: must be an integer (the limit on mesh resolution per axis applies) from 0 to 4096, got 65536
    """
    keywords = example_keywords(name)
    if options and not keywords:
        raise BadValue(f"unknown option {show(next(iter(options)))}: example {name!r} takes no options")
    kwargs: dict[str, Any] = {}
    for key, value in options.items():
        if key not in keywords:
            raise BadValue(f"unknown option {show(key)} for {name!r} (valid: {', '.join(keywords)})")
        try:
            kwargs[key] = _check_option(keywords[key][0], key, value)
        except BadValue as exc:
            raise BadValue(f"{clip_text(key, 30)}: {exc}") from None
    if name in _VERTEX_BOUNDS:
        full = {k: d for k, (_, d) in keywords.items()}
        full.update(kwargs)
        n = _VERTEX_BOUNDS[name](full)
        if n > LIMITS["mesh vertices"]:
            raise BadValue(f"{n} vertices is more than the limit of {LIMITS['mesh vertices']} mesh vertices")
    if name == "disc" and kwargs.get("inner", 0.25) >= kwargs.get("outer", 0.5):
        raise BadValue("inner must be smaller than outer")
    return kwargs


def scalars_problem(mesh: Any, name: str) -> str | None:
    """What keeps the mesh's array ``name`` (point data first) from being colours (None when nothing)."""
    import numpy as np

    arr = mesh.point_data[name] if name in mesh.point_data else mesh.cell_data[name]
    arr = np.asarray(arr)
    if not (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool) or np.iscomplexobj(arr):
        return f"the array {show(name)} is not real numbers"
    if np.issubdtype(arr.dtype, np.floating) and not np.all(np.isfinite(arr)):
        return f"the array {show(name)} has non-finite values"
    return None


def mesh_problem(mesh: Any) -> str | None:
    """What makes a mesh unrenderable (None when nothing).

    Examples
    --------
    >>> import pyvista as pv
    >>> mesh_problem(pv.Sphere()) is None
    True
    >>> mesh_problem(pv.Sphere(radius=1e-30).scale(0.0))
    'the mesh is a single point (all its points are at (0, 0, 0))'
    """
    import numpy as np

    limit = LIMITS["mesh vertices"]
    if mesh.n_points > limit:
        return f"{mesh.n_points} vertices is more than the limit of {limit} mesh vertices"
    if mesh.n_points == 0 or mesh.n_cells == 0:
        return f"the mesh is empty ({mesh.n_points} points, {mesh.n_cells} cells)"
    pts = np.asarray(mesh.points)
    finite = np.isfinite(pts).all(axis=1)
    if not finite.all():
        return f"{int((~finite).sum())} of the mesh's {len(pts)} points are not finite (NaN or inf)"
    if np.abs(pts).max() > LIMITS["coordinate"]:
        return f"the mesh's points are beyond ±{LIMITS['coordinate']:g} (the limit on coordinates)"
    for where, data in (("point", mesh.point_data), ("cell", mesh.cell_data)):
        normals = data.get("Normals") if hasattr(data, "get") else None
        if normals is not None and not np.all(np.isfinite(np.asarray(normals))):
            return f"the mesh's {where} normals are not finite (NaN or inf)"
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    if not np.any(hi > lo):
        return f"the mesh is a single point (all its points are at {show(plain(lo.tolist()))})"
    if mesh.GetNumberOfPolys() + mesh.GetNumberOfStrips() == 0:
        return "the mesh has no faces to light (only points or lines)"
    if mesh.n_cells <= 2_000_000:  # a few tenths of a second at most
        areas = np.asarray(mesh.compute_cell_sizes(length=False, area=True, volume=False)["Area"])
        if not np.any(areas > 0):
            return f"every face of the mesh has zero area ({mesh.n_cells} cells): nothing to draw"
    return None


def cells_problem(mesh: Any) -> str | None:
    """What is broken in a PolyData's cells (None when nothing): sizes and point ids out of range.

    VTK trusts the cell arrays it reads; a file with a face of zero points or
    an id past the last point can crash a filter or the renderer, so meshes
    read from files are checked (in the reader's child process) first.

    Examples
    --------
    >>> import pyvista as pv
    >>> cells_problem(pv.Sphere()) is None
    True
    >>> cells_problem(pv.PolyData([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[3, 0, 1, 7]))
    "the mesh's faces refer to points that do not exist (ids up to 7, with 3 points)"
    """
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy

    n = mesh.n_points
    for kind, cells, smallest in (("vertices", mesh.GetVerts(), 1), ("lines", mesh.GetLines(), 2),
                                  ("faces", mesh.GetPolys(), 3), ("strips", mesh.GetStrips(), 3)):
        if cells is None or cells.GetNumberOfCells() == 0:
            continue
        offsets = vtk_to_numpy(cells.GetOffsetsArray())
        ids = vtk_to_numpy(cells.GetConnectivityArray())
        sizes = np.diff(offsets)
        if offsets[0] != 0 or offsets[-1] != len(ids) or np.any(sizes < 0):
            return f"the mesh's {kind} are corrupt (their offsets do not match their point ids)"
        if np.any(sizes < smallest):
            return f"the mesh has {int((sizes < smallest).sum())} {kind} with fewer than {smallest} points"
        if ids.size and (ids.min() < 0 or ids.max() >= n):
            return (f"the mesh's {kind} refer to points that do not exist (ids up to {int(ids.max())}, with "
                    f"{n} points)")
    return None
