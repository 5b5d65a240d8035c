"""Choosing flat, Gouraud or Phong shading from a tolerance in ΔE.

Defines
-------
choose_shading
    The cheapest shading mode whose predicted error stays within a ΔE
    tolerance for a mesh (or actor), material and lights: what
    ``lm.apply(..., shading="auto")`` uses.
predict_error
    The predicted error of each mode (ΔE2000) and the quantities it comes
    from, for inspection and for the benchmark's plot.
angular_size
    The angle the normals turn across a triangle, per triangle.

The model of the error
----------------------
A mesh approximates a curved surface; its triangles are small in *angle*: θ,
the largest angle between the vertex normals of a triangle (taken at the
95th percentile over triangles, so a few sliver or crease triangles do not
decide alone). The lighting is a function of the normal direction, and each
mode approximates it differently over a triangle:

* **flat** uses one normal per face: up to about θ/2 from the true normal.
  The error is the first derivative of the lighting times θ/2.
* **Gouraud** interpolates colours computed at the vertices: the error of
  linear interpolation, θ²/8 times the second derivative.
* **Phong** interpolates normals and lights each pixel: the normalised
  interpolated normal is that of the surface point radially above the
  triangle's point (exactly so on a sphere), but the point a pixel sees lies on
  the flat triangle instead of the surface (the sagitta), which shifts the
  normal by about θ²/8: θ²/8 times the first derivative. Gouraud has this
  term too, on top of its interpolation error.

The derivatives with respect to the normal's angle come from the material
and the lights: the diffuse term ``d·cos`` has first and second derivatives
at most ``d`` (``d`` = the largest channel of Σ kd·Ld·intensity); the
specular lobe ``s·cos^ns ψ`` with ψ the angle between R and V, which turns
twice as fast as the normal, has first derivative at most ``2·s·g1(ns)``
with ``g1(ns) = max_ψ ns·sin ψ·cos^(ns−1) ψ ≈ √ns·e^(−1/2)`` and second
derivative ``4·s·ns`` at its peak (its width is about ``1/√ns``). Blinn's
lobe (``specular_model="blinn"``) has ψ the angle between N and H = unit(L + V),
which turns as fast as the normal: ``s·g1(ns)`` and ``s·ns``. Every
specular estimate is capped at ``s`` (a highlight entirely missed or
misplaced) and the sum at 1.

RGB errors become ΔE2000 with a factor of :data:`DE_PER_RGB` = 100 ΔE per
unit of RGB (the slope of CIE L* against sRGB values is 90–150 from dark to
mid-grey and about 55 near white after CIEDE2000's lightness weighting), so
the predictions are upper estimates for the brightest regions and roughly
right elsewhere. They estimate the error of the worst-lit regions of the
surface (highlights, terminator) away from silhouettes; compare them with a
high percentile of a measured ΔE image (``lightmodel bench`` shows both).

What "cheapest" means
---------------------
Modes are tried in the classical order of cost: flat (once per face),
Gouraud (once per vertex), Phong (once per pixel); the first within the
tolerance is chosen, and Phong when none is. On lightmodel's shader backend
flat is also evaluated per pixel (face normals from derivatives), so flat and
Phong cost the same there; on Mesa's llvmpipe all three are within the
fixed cost of a frame except for meshes of 1e5 vertices and more (see
``lightmodel bench``). With ``backend="numpy"``, where per-pixel lighting
does not exist, the answer is flat or Gouraud.

References
----------
B. T. Phong, "Illumination for computer generated pictures", CACM 18(6),
1975. H. Gouraud, "Continuous shading of curved surfaces", IEEE Trans.
Computers C-20(6), 1971. CIE 142-2001 (CIEDE2000).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from .plan import light_plan
from .scene import Light, Material, as_lights, as_material

__all__ = ["choose_shading", "predict_error", "angular_size", "DE_PER_RGB", "ORDER"]

#: ΔE2000 per unit of RGB error used to turn predicted RGB errors into ΔE.
DE_PER_RGB = 100.0

#: Modes in order of increasing cost (and accuracy).
ORDER = ("flat", "gouraud", "phong")


def _polydata_and_matrix(mesh_or_actor: Any) -> tuple[Any, np.ndarray]:
    import vtk

    from .plumbing import NoSurface, surface_of, user_mapper
    from .transforms import vtk_to_numpy_matrix

    if isinstance(mesh_or_actor, vtk.vtkActor):
        try:
            surf = surface_of(user_mapper(mesh_or_actor))
        except NoSurface as exc:
            raise ValueError(str(exc)) from exc
        return surf, vtk_to_numpy_matrix(mesh_or_actor.GetMatrix())
    if isinstance(mesh_or_actor, vtk.vtkPolyData):
        return mesh_or_actor, np.eye(4)
    if isinstance(mesh_or_actor, vtk.vtkDataSet):
        f = vtk.vtkDataSetSurfaceFilter()
        f.SetInputData(mesh_or_actor)
        f.Update()
        return f.GetOutput(), np.eye(4)
    raise TypeError(f"mesh_or_actor must be a pyvista/VTK mesh or a vtkActor, got {type(mesh_or_actor).__name__}")


def angular_size(mesh_or_actor: Any) -> np.ndarray:
    """The largest angle (radians) between the vertex normals of each triangle.

    Normals are the mesh's point normals (computed with vtkPolyDataNormals,
    without splitting, when it has none), moved with the actor's normal matrix
    when an actor is given (a non-uniform scale changes angles).

    Examples
    --------
    >>> import numpy as np, pyvista as pv
    >>> th = angular_size(pv.Sphere(theta_resolution=36, phi_resolution=18))
    >>> bool(np.degrees(np.percentile(th, 50)) < 15)
    True
    """
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    from .reference import fan_triangles
    from .transforms import normal_matrix

    surf, M = _polydata_and_matrix(mesh_or_actor)
    tris, _ = fan_triangles(surf)
    if len(tris) == 0:
        return np.zeros(0)
    n = surf.GetPointData().GetNormals()
    if n is None:
        f = vtk.vtkPolyDataNormals()
        f.SetInputData(surf)
        f.ComputePointNormalsOn(), f.ComputeCellNormalsOff(), f.SplittingOff()
        f.ConsistencyOn(), f.AutoOrientNormalsOff()
        f.Update()
        n = f.GetOutput().GetPointData().GetNormals()
    N = vtk_to_numpy(n).astype(np.float64) @ normal_matrix(M, name="the actor's matrix").T
    length = np.linalg.norm(N, axis=1, keepdims=True)
    N = np.divide(N, length, out=np.zeros_like(N), where=length > 0)
    a, b, c = N[tris[:, 0]], N[tris[:, 1]], N[tris[:, 2]]

    def ang(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        # atan2(|u×v|, u·v): accurate for small angles, unlike arccos
        return np.arctan2(np.linalg.norm(np.cross(u, v), axis=1), np.einsum("ij,ij->i", u, v))

    return np.maximum(np.maximum(ang(a, b), ang(b, c)), ang(c, a))


def _lobe_slope(ns: float) -> float:
    """``max_ψ d/dψ cos^ns ψ`` over ψ in [0, π/2] (1 for ns <= 1, where the bound is taken as 1)."""
    if ns <= 1:
        return 1.0
    psi = np.arctan(1.0 / np.sqrt(ns - 1.0))
    return float(ns * np.sin(psi) * np.cos(psi) ** (ns - 1.0))


def _light_sums(material: Material, lights: Iterable[Light]) -> tuple[float, float]:
    d = np.zeros(3)
    s = np.zeros(3)
    for t in light_plan(material, tuple(lights)).lit:
        d += t.d
        s += t.s
    return float(min(d.max(), 1.0)), float(min(s.max(), 1.0))


def predict_error(mesh_or_actor: Any, material: Material, lights: Light | Iterable[Light], *,
                  percentile: float = 95.0) -> dict[str, float]:
    """Predicted ΔE2000 of flat, Gouraud and Phong shading (see the module docstring).

    Parameters
    ----------
    mesh_or_actor : pyvista.DataSet, vtkPolyData or vtkActor
    material : Material
    lights : Light or sequence of Light
    percentile : float
        Which percentile of the triangles' angular size θ to use.

    Returns
    -------
    dict
        ``flat``, ``gouraud``, ``phong``: predicted ΔE; ``theta``: θ in
        radians; ``lobe``: the width of the specular lobe ``1/√ns`` (radians,
        inf for ns = 0); ``diffuse``, ``specular``: the light sums d and s.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> e = predict_error(pv.Sphere(theta_resolution=60, phi_resolution=30),
    ...                   lm.Material(diffuse=0.7, specular=0.3, shininess=100), lm.PointLight((3, 3, 3)))
    >>> e["flat"] > e["gouraud"] > e["phong"]
    True
    """
    material = as_material(material)
    lights = as_lights(lights)
    th = angular_size(mesh_or_actor)
    theta = float(np.percentile(th, percentile)) if len(th) else 0.0
    d, s = _light_sums(material, lights)
    ns = float(material.ns)
    turn = 1.0 if material.specular_model == "blinn" else 2.0  # how fast ψ turns with the normal
    g1 = _lobe_slope(ns) if ns > 0 else 0.0
    g2 = ns  # second derivative of cos^ns at its peak (per ψ²)

    sag = theta**2 / 8  # the normal's tilt from seeing the flat triangle instead of the surface
    flat = d * float(np.sin(theta / 2)) + s * min(1.0, turn * g1 * theta / 2)
    gouraud = d * 2 * sag + s * min(1.0, (turn**2 * g2 + turn * g1) * sag)
    phong = d * sag + s * min(1.0, turn * g1 * sag)
    return {
        "flat": DE_PER_RGB * min(1.0, flat),
        "gouraud": DE_PER_RGB * min(1.0, gouraud),
        "phong": DE_PER_RGB * min(1.0, phong),
        "theta": theta,
        "lobe": float(1 / np.sqrt(ns)) if ns > 0 else float("inf"),
        "diffuse": d,
        "specular": s,
    }


def choose_shading(mesh_or_actor: Any, material: Material | None = None, lights: Light | Iterable[Light] | None = None,
                   tolerance: float = 1.0, *, backend: str = "shader") -> str:
    """The cheapest shading mode whose predicted error is within ``tolerance`` ΔE2000.

    Parameters
    ----------
    mesh_or_actor : pyvista.DataSet, vtkPolyData or vtkActor
        The mesh, or an actor (its matrix's effect on normals is included).
    material : Material, optional
        Default: the actor's material (from its lightmodel lighting or its
        vtkProperty).
    lights : Light or sequence of Light, optional
        Default: the actor's lightmodel lights, or its renderer's lights.
    tolerance : float
        Accepted error in ΔE2000 (1 is about a just-noticeable difference).
    backend : {"shader", "numpy"}
        ``"numpy"`` never answers ``"phong"`` (it has no per-pixel lighting):
        it answers ``"gouraud"`` when neither flat nor Gouraud is within the
        tolerance.

    Returns
    -------
    str
        ``"flat"``, ``"gouraud"`` or ``"phong"``: the first of :data:`ORDER`
        predicted within the tolerance, else ``"phong"``.

    Examples
    --------
    A coarse sphere with a sharp highlight needs Phong; a dull one is fine
    with Gouraud, and with a very fine mesh flat is enough:

    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> lights = [lm.AmbientLight(0.1), lm.PointLight((3, 3, 3))]
    >>> coarse = pv.Sphere(theta_resolution=24, phi_resolution=12)
    >>> choose_shading(coarse, lm.Material(diffuse=0.6, specular=0.4, shininess=500), lights)
    'phong'
    >>> choose_shading(coarse, lm.Material(diffuse=0.3, specular=0.0), lights, tolerance=2.0)
    'gouraud'
    >>> fine = pv.Sphere(theta_resolution=400, phi_resolution=400)
    >>> choose_shading(fine, lm.Material(diffuse=0.6), lights, tolerance=2.0)
    'flat'
    """
    import vtk

    if not (np.isfinite(tolerance) and tolerance >= 0):
        raise ValueError(f"tolerance must be a finite number >= 0 (ΔE2000), got {tolerance!r}")
    if backend not in ("shader", "numpy"):
        raise ValueError(f"backend={backend!r} is not one of 'shader', 'numpy'")
    if material is None or lights is None:
        if not isinstance(mesh_or_actor, vtk.vtkActor):
            raise ValueError("give material and lights, or an actor to read them from")
        from . import convert
        from .bindings import lighting_of
        from .plumbing import renderer_of

        lit = lighting_of(mesh_or_actor)
        if material is None:
            material = lit.material if lit is not None else convert.material_from_property(
                mesh_or_actor.GetProperty(), scalars=convert.scalars_shown(mesh_or_actor))
        if lights is None:
            lights = lit.lights if lit is not None else convert.lights_from_renderer(renderer_of(mesh_or_actor))
    e = predict_error(mesh_or_actor, material, lights)
    order = ORDER if backend == "shader" else ORDER[:2]
    for mode in order:
        if e[mode] <= tolerance:
            return mode
    return order[-1]
