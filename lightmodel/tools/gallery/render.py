"""Gallery panel renderers: VTK's built-in lighting, lightmodel's backends and the NumPy reference.

Defines
-------
setup_vtk, setup_lightmodel
    A ready plotter showing a view with VTK's built-in lighting (configured
    by :func:`~lightmodel.tools.gallery.equivalent.vtk_equivalent`) or lit by
    :func:`lightmodel.apply`.
render_vtk, render_lightmodel
    Those plotters' images and median frame times.
render_reference
    :func:`lightmodel.render_reference` (Phong, Gouraud or flat) on the
    lightmodel plotter of the view; plus two variants it lacks: flat lit once
    per face at the centroid, and normals moved with M (wrong on purpose).
interleaved_frame_times
    Median frame times of several plotters rendered in turn.

Anti-aliasing is off in every panel, so pixels compare one to one.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any, cast

import numpy as np

from ...model import shade
from ...options import MODEL_SHADINGS, Backend, Shading, check_choice
from ...scene import AmbientLight, DirectionalLight, Material
from .equivalent import add_vtk_lights, set_vtk_property, vtk_equivalent
from .views import Rendered, Surface, View

__all__ = ["setup_vtk", "setup_lightmodel", "render_vtk", "render_lightmodel", "render_reference",
           "interleaved_frame_times", "screenshot", "TIMED_FRAMES"]

#: Frames timed per panel (median reported), after one untimed frame.
TIMED_FRAMES = 7


def _plotter(view: View) -> Any:
    import pyvista as pv

    pl = pv.Plotter(off_screen=True, window_size=list(view.window_size), lighting="none")
    pl.disable_anti_aliasing()
    pl.ren_win.SetMultiSamples(0)
    pl.set_background(view.background)
    return pl


def _add_surface(plotter: Any, surf: Surface, *, lit: bool = True, scalars: np.ndarray | None = None,
                 preference: str | None = "point") -> Any:
    """Add a surface as pyvista would, with its normals and, if any, direct RGB colours.

    The colours are wired into the mapper here rather than through ``add_mesh(scalars=...)``,
    which (for cell scalars) hands the mapper a copy without the point normals.
    """
    import pyvista as pv

    mesh = pv.PolyData(surf.mesh.points, faces=surf.mesh.faces)
    mesh.point_data["Normals"] = surf.mesh.point_data.active_normals
    mesh.point_data.active_normals_name = "Normals"
    mesh.GetPointData().SetActiveScalars(None)  # normals are not colours
    if scalars is None and surf.colors is not None:
        scalars, preference = surf.colors, surf.color_association
    if scalars is not None:
        data = mesh.cell_data if preference == "cell" else mesh.point_data
        data["_rgb"] = scalars
        mesh.GetPointData().SetActiveScalars(None)
        mesh.GetCellData().SetActiveScalars(None)
    actor = plotter.add_mesh(mesh, lighting=lit, show_scalar_bar=False, smooth_shading=False, color="white")
    if scalars is not None:
        mapper = actor.GetMapper()
        mapper.SetInputData(mesh)
        mapper.ScalarVisibilityOn()
        mapper.SetColorModeToDirectScalars()
        if preference == "cell":
            mapper.SetScalarModeToUseCellFieldData()
        else:
            mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray("_rgb")
    actor.user_matrix = surf.matrix
    return actor


def _configure_property(actor: Any, prop: dict[str, Any], shading: str) -> None:
    p = actor.GetProperty()
    set_vtk_property(p, prop)
    {"phong": p.SetInterpolationToPhong, "gouraud": p.SetInterpolationToGouraud, "flat": p.SetInterpolationToFlat}[
        shading
    ]()


def screenshot(plotter: Any) -> np.ndarray:
    plotter.render()
    img = plotter.screenshot(return_img=True)
    return np.ascontiguousarray(np.asarray(img)[..., :3], dtype=np.uint8)


def _time_frames(plotter: Any, n: int = TIMED_FRAMES) -> float:
    """Median ms per frame, the camera turning a little each frame (so view-dependent work reruns)."""
    cam = plotter.camera
    rw = plotter.ren_win
    times = []
    for i in range(n + 1):
        cam.Azimuth(0.25 if i % 2 == 0 else -0.25)
        t0 = time.perf_counter()
        rw.Render()
        rw.WaitForCompletion()
        times.append(time.perf_counter() - t0)
    return 1000.0 * float(np.median(times[1:]))


def _check_shading(shading: str) -> None:
    check_choice(shading, "shading", MODEL_SHADINGS)


def setup_vtk(view: View, shading: str = "phong") -> Any:
    """A plotter showing the view with VTK's built-in lighting (configured by :func:`vtk_equivalent`)."""
    _check_shading(shading)
    pl = _plotter(view)
    try:
        vtk_lights = vtk_equivalent(Material(), view.lights)[1]
        for surf in view.surfaces:
            prop, vtk_lights, _ = vtk_equivalent(surf.material, view.lights, scalar_colors=surf.colors is not None)
            _configure_property(_add_surface(pl, surf), prop, shading)
        add_vtk_lights(pl, vtk_lights)
        view.camera.apply(pl)
    except BaseException:
        pl.close()
        raise
    return pl


def setup_lightmodel(view: View, shading: str = "phong", backend: str = "shader") -> Any:
    """A plotter showing the view lit by ``lightmodel.apply`` (VTK's equivalent lights stay on)."""
    import lightmodel as lm

    _check_shading(shading)
    pl = _plotter(view)
    try:
        add_vtk_lights(pl, vtk_equivalent(Material(), view.lights)[1])
        for surf in view.surfaces:
            prop, _, _ = vtk_equivalent(surf.material, view.lights, scalar_colors=surf.colors is not None)
            actor = _add_surface(pl, surf)
            _configure_property(actor, prop, "phong")
            lit = lm.apply(actor, surf.material, list(view.lights), shading=cast(Shading, shading), backend=cast(Backend, backend))
            got = getattr(lit, "backend", backend)
            if got != backend:
                raise RuntimeError(f"lm.apply used the {got!r} backend, not {backend!r}")
        view.camera.apply(pl)
    except BaseException:
        pl.close()
        raise
    return pl


def _render_with(pl: Any, time_it: bool) -> Rendered:
    try:
        img = screenshot(pl)
        ms = _time_frames(pl) if time_it else None
    finally:
        pl.close()
    return Rendered(img, ms, "frame")


def render_vtk(view: View, shading: str = "phong", *, time_it: bool = True) -> Rendered:
    """VTK's built-in lighting, configured as close to the view's lightmodel values as VTK allows."""
    return _render_with(setup_vtk(view, shading), time_it)


def render_lightmodel(view: View, shading: str = "phong", backend: str = "shader", *, time_it: bool = True) -> Rendered:
    """``lightmodel.apply`` on each surface with the given shading and backend."""
    return _render_with(setup_lightmodel(view, shading, backend), time_it)


def interleaved_frame_times(setups: dict[str, Callable[[], Any]], rounds: int = 9) -> dict[str, dict[str, Any]]:
    """Median ms per frame of several plotters, rendered in turn (A B C A B C ...) so drift hits all alike.

    ``setups`` maps a name to a function returning a ready plotter (e.g. ``lambda: setup_vtk(view)``).
    Returns ``{name: {"median": ms, "times": [...]}}``; each plotter renders once untimed first.
    """
    plotters = {}
    try:
        for name, make in setups.items():
            plotters[name] = make()
            screenshot(plotters[name])
        times: dict[str, list[float]] = {name: [] for name in plotters}
        for i in range(rounds):
            for name, pl in plotters.items():
                pl.camera.Azimuth(0.25 if i % 2 == 0 else -0.25)
                t0 = time.perf_counter()
                pl.ren_win.Render()
                pl.ren_win.WaitForCompletion()
                times[name].append(1000 * (time.perf_counter() - t0))
    finally:
        for pl in plotters.values():
            pl.close()
    return {n: {"median": float(np.median(t)), "times": t} for n, t in times.items()}


# --------------------------------------------------------------------------- NumPy reference
def _normals_moved_with_model(view: View) -> View:
    """The view with point normals n replaced by MᵀM·n, so :func:`lightmodel.render_reference`,
    which moves normals with (M⁻¹)ᵀ (up to a positive scale), interpolates M·n: the wrong transform."""
    surfaces = []
    for s in view.surfaces:
        a = s.matrix[:3, :3]
        mesh = s.mesh.copy()
        mesh.point_data["Normals"] = np.asarray(s.mesh.point_data.active_normals, np.float64) @ (a.T @ a)
        mesh.point_data.active_normals_name = "Normals"
        surfaces.append(dataclasses.replace(s, mesh=mesh))
    return view.replace(surfaces=surfaces)


def _face_colours(view: View) -> View:
    """The view with each face showing the model lit once at its centroid (face normal towards the
    eye, the face's mean colour for point colours), as lightmodel's NumPy backend lights flat faces.

    :func:`lightmodel.render_reference` has no such mode: the colours become cell colours of an
    ambient-only material (ka = 1 under a unit ambient light), which it shows unchanged. The
    directional light adds nothing (kd = ks = 0) but keeps a VTK light on, as ``lm.apply`` needs.
    """
    eye = np.asarray(view.camera.position, np.float64)
    surfaces = []
    for s in view.surfaces:
        if s.mesh.n_cells == s.mesh.n_points:  # Surface would read the face colours as point colours
            raise ValueError("per_face=True needs a mesh whose cell and point counts differ")
        a, b, c = s.world_points()[s.triangles].transpose(1, 0, 2)
        centre = (a + b + c) / 3
        n = np.cross(b - a, c - a)
        n[np.einsum("ij,ij->i", n, eye - centre) < 0] *= -1
        colours = None
        if s.colors is not None:
            colours = s.colors.astype(np.float64) / 255
            if s.color_association == "point":
                colours = colours[s.triangles].mean(axis=1)
        rgb = shade(centre, n, s.material, view.lights, eye=eye, colors=colours)
        surfaces.append(dataclasses.replace(s, material=Material(ambient=1.0, diffuse=0.0), colors=rgb))
    return view.replace(surfaces=surfaces, lights=[AmbientLight(1.0), DirectionalLight((0, 0, -1))])


def render_reference(view: View, shading: str = "phong", *, normal_transform: str = "inverse-transpose",
                     per_face: bool = False) -> Rendered:
    """:func:`lightmodel.render_reference` of the view, lit by ``lm.apply`` (see its documentation).

    Phong: interpolated normals, lit per pixel. Gouraud: both sides lit per
    vertex, the sums interpolated, times the colour, clamped per pixel. Flat:
    the face normal (towards the viewer) lit per pixel, as lightmodel's shader
    does, or with ``per_face=True`` lit once per face at its centroid, as
    lightmodel's NumPy backend does. ``normal_transform='model'`` moves normals
    with the model matrix M instead of its inverse-transpose (wrong on purpose,
    for the normal-transforms scene). The time reported is that of the NumPy
    evaluation (all but the ID pass).
    """
    import lightmodel as lm

    _check_shading(shading)
    t0 = time.perf_counter()
    if normal_transform == "model":
        view = _normals_moved_with_model(view)
    elif normal_transform != "inverse-transpose":
        raise ValueError(f"normal_transform must be 'inverse-transpose' or 'model', got {normal_transform!r}")
    if per_face:
        if shading != "flat":
            raise ValueError(f"per_face=True is a flat reference, got shading={shading!r}")
        view = _face_colours(view)
    prep = 1000 * (time.perf_counter() - t0)
    pl = setup_lightmodel(view, shading)
    try:
        img, info = lm.render_reference(pl, shading=shading, return_info=True)
    finally:
        pl.close()
    ms = prep + info["ms"]["total"] - info["ms"]["id_pass"]
    return Rendered(np.round(img * 255).astype(np.uint8), ms, "NumPy evaluation", mask=info["mask"])

