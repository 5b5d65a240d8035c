"""The gallery: lightmodel beside VTK's built-in lighting, as a static web page.

Run ``python -m lightmodel.gallery [--out DIR] [--only NAMES] [--jobs N]``
(``make gallery``) to render the scene scripts in ``gallery/`` and write
``build/gallery/index.html`` with its PNG images.

Defines
-------
Surface, Camera, View
    What a panel shows: meshes with their material and model matrix, the
    lights, the camera and the window size.
vtk_equivalent
    The vtkProperty values and VTK lights that reproduce a lightmodel material
    and lights as closely as VTK's built-in lighting can, with notes on what it
    cannot express.
render_vtk, render_lightmodel, render_reference
    Panel renderers: VTK's own lighting; ``lm.apply`` with the shader or NumPy
    backend; and the NumPy reference, :func:`lightmodel.render_reference`
    (Phong, Gouraud or flat) on the lightmodel plotter of the view.
Scene
    Collects a scene's panels, their ΔE2000 heatmaps against the scene's
    reference, statistics and frame times; a failing panel is recorded and
    the others still render.
extra_page
    Decorator registering a page builder for the index (the "Trade-offs" page
    from ``build/bench`` is one).
main
    The command line.

How a scene script looks
------------------------
One file per scene in ``gallery/``, named ``NN_name.py``; its module docstring
is the title (first line) and what it shows (the rest); it defines
``build(scene)`` and ends with ``if __name__ == "__main__": run_script(__file__)``
so it runs on its own (writing that one scene into the gallery folder).

The NumPy reference
-------------------
The "NumPy reference" panels are :func:`lightmodel.render_reference` (an ID
pass, exact ray–triangle intersection in float64, :func:`lightmodel.shade` per
pixel, per vertex or with the face normal); the gallery adds only two
variants it lacks: flat lit once per face at the centroid, and normals moved
with M (wrong on purpose). Anti-aliasing is off in every panel, so pixels
compare one to one.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import hashlib
import html
import importlib.util
import io
import json
import os
import shutil
import subprocess
import sys
import time
import traceback
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

from . import metrics  # noqa: E402
from .model import shade  # noqa: E402
from .scene import AmbientLight, DirectionalLight, Material, PointLight, as_lights  # noqa: E402

__all__ = [
    "Surface",
    "Camera",
    "View",
    "Rendered",
    "vtk_equivalent",
    "render_vtk",
    "render_lightmodel",
    "setup_vtk",
    "setup_lightmodel",
    "interleaved_frame_times",
    "render_reference",
    "Scene",
    "standard_panels",
    "vtk_relation",
    "extra_page",
    "run_script",
    "main",
    "DE_SCALE",
    "WINDOW",
]

#: Default panel size in pixels (width, height): fixed, so re-runs give the same images.
WINDOW = (320, 320)
#: Background of every panel (RGB in [0, 1]).
BACKGROUND = (0.13, 0.13, 0.15)
#: Heatmaps map ΔE2000 from 0 to this value (and saturate above it).
DE_SCALE = 10.0
#: Frames timed per panel (median reported), after one untimed frame.
TIMED_FRAMES = 7
#: Seconds a scene may take before it is stopped and reported as failed.
SCENE_TIMEOUT = 300

SHADINGS = ("phong", "gouraud", "flat")
ROOT = Path(__file__).resolve().parent.parent
GALLERY_DIR = ROOT / "gallery"


# =========================================================================== what a panel shows
def _as_matrix(m) -> np.ndarray:
    if m is None:
        return np.eye(4)
    a = np.asarray(m, dtype=np.float64)
    if a.shape == (3, 3):
        b = np.eye(4)
        b[:3, :3] = a
        a = b
    if a.shape != (4, 4) or not np.all(np.isfinite(a)):
        raise ValueError(f"matrix must be a finite 3×3 or 4×4 array, got shape {a.shape}")
    return a


@dataclasses.dataclass(frozen=True, eq=False)
class Surface:
    """A triangulated mesh with point normals, its material, model matrix and colours.

    Parameters
    ----------
    mesh : pyvista.PolyData
        Any surface; it is triangulated and given point normals (if it has
        none) once, here.
    material : Material
    matrix : array_like (4, 4) or (3, 3), optional
        The model matrix (the actor's ``user_matrix``).
    colors : array_like (n_points, 3) or (n_cells, 3), optional
        Per-point or per-cell colours (uint8, or floats in [0, 1], rounded to
        uint8 as VTK does), multiplying ka and kd.
    name : str, optional
        Shown in the list of values.
    """

    mesh: object
    material: Material
    matrix: np.ndarray | None = None
    colors: np.ndarray | None = None
    name: str = "mesh"

    def __post_init__(self):
        import pyvista as pv

        mesh = self.mesh
        if not isinstance(mesh, pv.PolyData):
            mesh = mesh.extract_surface()
        if not mesh.is_all_triangles:
            mesh = mesh.triangulate()
        if mesh.point_data.active_normals is None:
            mesh = mesh.compute_normals(cell_normals=False, split_vertices=False, auto_orient_normals=False)
        object.__setattr__(self, "mesh", mesh)
        object.__setattr__(self, "matrix", _as_matrix(self.matrix))
        if not isinstance(self.material, Material):
            raise TypeError(f"material must be a lightmodel.Material, got {self.material!r}")
        if self.colors is not None:
            c = np.asarray(self.colors)
            if c.ndim != 2 or c.shape[1] != 3 or len(c) not in (mesh.n_points, mesh.n_cells):
                raise ValueError(
                    f"colors must have shape (n_points={mesh.n_points}, 3) or (n_cells={mesh.n_cells}, 3), got {c.shape}"
                )
            if not np.issubdtype(c.dtype, np.integer):
                c = np.round(np.clip(c, 0, 1) * 255)
            object.__setattr__(self, "colors", c.astype(np.uint8))

    @property
    def color_association(self) -> str | None:
        if self.colors is None:
            return None
        return "point" if len(self.colors) == self.mesh.n_points else "cell"

    @property
    def triangles(self) -> np.ndarray:
        return self.mesh.regular_faces

    def world_points(self) -> np.ndarray:
        m = self.matrix
        return np.asarray(self.mesh.points, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]


@dataclasses.dataclass(frozen=True)
class Camera:
    """A perspective camera: position, focal point, view-up and vertical view angle (degrees)."""

    position: tuple = (0.0, 0.0, 5.0)
    focal_point: tuple = (0.0, 0.0, 0.0)
    view_up: tuple = (0.0, 1.0, 0.0)
    view_angle: float = 30.0

    def apply(self, plotter) -> None:
        cam = plotter.camera
        cam.position = tuple(map(float, self.position))
        cam.focal_point = tuple(map(float, self.focal_point))
        cam.up = tuple(map(float, self.view_up))
        cam.view_angle = float(self.view_angle)
        plotter.renderer.ResetCameraClippingRange()


@dataclasses.dataclass(frozen=True)
class View:
    """Surfaces under lights seen by a camera in a window of fixed size."""

    surfaces: Sequence[Surface]
    lights: Sequence
    camera: Camera = Camera()
    window_size: tuple = WINDOW
    background: tuple = BACKGROUND

    def __post_init__(self):
        if isinstance(self.surfaces, Surface):
            object.__setattr__(self, "surfaces", (self.surfaces,))
        object.__setattr__(self, "surfaces", tuple(self.surfaces))
        object.__setattr__(self, "lights", as_lights(self.lights))

    def replace(self, **changes) -> "View":
        return dataclasses.replace(self, **changes)


@dataclasses.dataclass
class Rendered:
    """A rendered panel: the image, the median frame time and notes."""

    image: np.ndarray
    ms: float | None = None
    ms_label: str = "frame"
    notes: list = dataclasses.field(default_factory=list)
    mask: np.ndarray | None = None


# =========================================================================== VTK equivalents
def _grey(c) -> float | None:
    c = np.asarray(c, dtype=float)
    return float(c[0]) if np.allclose(c, c[0]) else None


def _fmt(v) -> str:
    if isinstance(v, (tuple, list, np.ndarray)):
        vals = [float(x) for x in v]
        if len(set(vals)) == 1:
            return f"{vals[0]:.6g}"
        return "(" + ", ".join(f"{x:.6g}" for x in vals) + ")"
    return f"{float(v):.6g}"


def vtk_equivalent(material: Material, lights, *, scalar_colors: bool = False):
    """vtkProperty values and VTK lights closest to a lightmodel material and lights.

    VTK adds ``Ambient × AmbientColor`` once and lights each light with one
    colour (its ``DiffuseColor × Intensity``, for diffuse and specular alike).
    So every light's ``La·intensity`` is summed into the property's ambient
    colour (``ka·ΣLa``), each light's colour is its ``Ld``, and the specular
    power is ``min(ns, 128)``. With scalar colours shown, VTK replaces the
    property's ambient and diffuse *colours* by the mapped colour, keeping the
    scalar coefficients: ka and kd must then be grey.

    Returns
    -------
    prop : dict
        ``ambient, ambient_color, diffuse, diffuse_color, specular,
        specular_color, specular_power``.
    vtk_lights : list of dict
        ``kind`` ('positional' or 'directional'), ``position``, ``focal_point``,
        ``color`` and ``intensity``.
    notes : list of str
        Where the VTK configuration cannot reproduce the lightmodel one;
        empty when the two are equivalent.
    """
    lights = as_lights(lights)
    notes: list[str] = []
    ka, kd, ks = (np.asarray(c, float) for c in (material.ka, material.kd, material.ks))
    la_sum = np.zeros(3)
    for light in lights:
        la_sum += light.intensity * np.asarray(light.La)
    amb = ka * la_sum
    if np.any(amb > 1):
        notes.append(f"ka·ΣLa = {_fmt(amb)} exceeds 1; vtkProperty clamps colours to [0, 1]")
        amb = np.minimum(amb, 1)
    prop = dict(specular=1.0, specular_color=tuple(ks))
    if scalar_colors:
        ga, gd = _grey(amb), _grey(kd)
        if ga is None or gd is None:
            notes.append("VTK replaces ambient and diffuse colours by the scalar colours: only grey ka·ΣLa and kd carry over")
        prop.update(
            ambient=float(amb.mean()) if ga is None else ga,
            ambient_color=(1.0, 1.0, 1.0),
            diffuse=float(kd.mean()) if gd is None else gd,
            diffuse_color=(1.0, 1.0, 1.0),
        )
    else:
        prop.update(ambient=1.0, ambient_color=tuple(amb), diffuse=1.0, diffuse_color=tuple(kd))
    prop["specular_power"] = min(material.ns, 128.0)
    if material.ns > 128:
        notes.append(f"VTK clamps the specular power to 128 (ns = {material.ns:g})")
    vtk_lights = []
    for light in lights:
        if isinstance(light, AmbientLight):
            continue
        if light.Ld != light.Ls and np.any(ks > 0):
            notes.append(
                f"VTK lights diffuse and specular with one colour: Ld = {_fmt(light.Ld)} is used, Ls = {_fmt(light.Ls)} is not"
            )
        if isinstance(light, PointLight):
            p = np.asarray(light.position, float)
            vtk_lights.append(
                dict(kind="positional", position=tuple(p), focal_point=tuple(p - (0, 0, 1)), color=light.Ld,
                     intensity=light.intensity)
            )
        elif isinstance(light, DirectionalLight):
            d = np.asarray(light.direction, float)
            vtk_lights.append(
                dict(kind="directional", position=tuple(-d), focal_point=(0.0, 0.0, 0.0), color=light.Ld,
                     intensity=light.intensity)
            )
    return prop, vtk_lights, notes


def describe_vtk(prop: dict, vtk_lights: list) -> str:
    """The VTK configuration as text, for the page."""
    lines = [
        "vtkProperty: "
        + ", ".join(f"{k}={_fmt(v)}" for k, v in prop.items() if k != "specular_power")
        + f", specular_power={prop['specular_power']:.6g}"
    ]
    for i, l in enumerate(vtk_lights):
        where = f"position={_fmt(l['position'])}" if l["kind"] == "positional" else (
            f"direction={_fmt(np.subtract(l['focal_point'], l['position']))}")
        cone = ", cone_angle=90" if l["kind"] == "positional" else ""
        lines.append(f"vtkLight {i}: {l['kind']} scene light, {where}, color={_fmt(l['color'])}, "
                     f"intensity={l['intensity']:.6g}{cone}")
    return "\n".join(lines)


def _add_vtk_lights(plotter, vtk_lights) -> None:
    import pyvista as pv

    plotter.remove_all_lights()
    for l in vtk_lights:
        light = pv.Light(
            position=l["position"], focal_point=l["focal_point"], color=l["color"], intensity=l["intensity"],
            positional=l["kind"] == "positional", light_type="scene light",
        )
        if l["kind"] == "positional":
            light.cone_angle = 90.0
            light.attenuation_values = (1.0, 0.0, 0.0)
        plotter.add_light(light)


# =========================================================================== rendering helpers
def _plotter(view: View):
    import pyvista as pv

    pl = pv.Plotter(off_screen=True, window_size=list(view.window_size), lighting="none")
    with contextlib.suppress(Exception):
        pl.disable_anti_aliasing()
    pl.ren_win.SetMultiSamples(0)
    pl.set_background(view.background)
    return pl


def _add_surface(plotter, surf: Surface, *, lit: bool = True, scalars=None, preference="point"):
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


def _configure_property(actor, prop: dict, shading: str) -> None:
    p = actor.GetProperty()
    p.SetAmbient(prop["ambient"])
    p.SetAmbientColor(*prop["ambient_color"])
    p.SetDiffuse(prop["diffuse"])
    p.SetDiffuseColor(*prop["diffuse_color"])
    p.SetSpecular(prop["specular"])
    p.SetSpecularColor(*prop["specular_color"])
    p.SetSpecularPower(prop["specular_power"])
    {"phong": p.SetInterpolationToPhong, "gouraud": p.SetInterpolationToGouraud, "flat": p.SetInterpolationToFlat}[
        shading
    ]()


def _screenshot(plotter) -> np.ndarray:
    plotter.render()
    img = plotter.screenshot(return_img=True)
    return np.ascontiguousarray(np.asarray(img)[..., :3], dtype=np.uint8)


def _time_frames(plotter, n: int = TIMED_FRAMES) -> float:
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
    if shading not in SHADINGS:
        raise ValueError(f"shading must be one of {SHADINGS}, got {shading!r}")


def setup_vtk(view: View, shading: str = "phong"):
    """A plotter showing the view with VTK's built-in lighting (configured by :func:`vtk_equivalent`)."""
    _check_shading(shading)
    pl = _plotter(view)
    try:
        vtk_lights = vtk_equivalent(Material(), view.lights)[1]
        for surf in view.surfaces:
            prop, vtk_lights, _ = vtk_equivalent(surf.material, view.lights, scalar_colors=surf.colors is not None)
            _configure_property(_add_surface(pl, surf), prop, shading)
        _add_vtk_lights(pl, vtk_lights)
        view.camera.apply(pl)
    except BaseException:
        pl.close()
        raise
    return pl


def setup_lightmodel(view: View, shading: str = "phong", backend: str = "shader"):
    """A plotter showing the view lit by ``lightmodel.apply`` (VTK's equivalent lights stay on)."""
    import lightmodel as lm

    _check_shading(shading)
    if not hasattr(lm, "apply"):
        raise NotImplementedError("lightmodel.apply is not available yet (the pyvista glue has not landed)")
    pl = _plotter(view)
    try:
        _add_vtk_lights(pl, vtk_equivalent(Material(), view.lights)[1])
        for surf in view.surfaces:
            prop, _, _ = vtk_equivalent(surf.material, view.lights, scalar_colors=surf.colors is not None)
            actor = _add_surface(pl, surf)
            _configure_property(actor, prop, "phong")
            lit = lm.apply(actor, surf.material, list(view.lights), shading=shading, backend=backend)
            got = getattr(lit, "backend", backend)
            if got != backend:
                raise RuntimeError(f"lm.apply used the {got!r} backend, not {backend!r}")
        view.camera.apply(pl)
    except BaseException:
        pl.close()
        raise
    return pl


def _render_with(pl, time_it: bool) -> Rendered:
    try:
        img = _screenshot(pl)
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


def interleaved_frame_times(setups: dict, rounds: int = 9) -> dict:
    """Median ms per frame of several plotters, rendered in turn (A B C A B C ...) so drift hits all alike.

    ``setups`` maps a name to a function returning a ready plotter (e.g. ``lambda: setup_vtk(view)``).
    Returns ``{name: {"median": ms, "times": [...]}}``; each plotter renders once untimed first.
    """
    plotters = {}
    try:
        for name, make in setups.items():
            plotters[name] = make()
            _screenshot(plotters[name])
        times = {name: [] for name in plotters}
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


# =========================================================================== images
def _font(size: int = 11):
    """DejaVu Sans from matplotlib's data (it has Greek, for "ΔE"), else Pillow's default font."""
    from PIL import ImageFont

    with contextlib.suppress(Exception):
        import matplotlib

        return ImageFont.truetype(str(Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"), size)
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        return ImageFont.load_default()


def _colormap(name: str = "magma"):
    import matplotlib

    return matplotlib.colormaps[name]


def save_png(img: np.ndarray, path: Path) -> None:
    """Write an RGB uint8 image as PNG, deterministically (no timestamps)."""
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.ascontiguousarray(img)).save(path, format="PNG", optimize=False)


def heatmap_image(de: np.ndarray, mask: np.ndarray, scale: float = DE_SCALE) -> np.ndarray:
    """ΔE image through a colour map, outside-mask pixels dark grey, with a colour bar on the right."""
    from PIL import Image, ImageDraw

    cmap = _colormap()
    h, w = de.shape
    x = np.clip(np.nan_to_num(de, nan=scale) / scale, 0, 1)
    rgb = (cmap(x)[..., :3] * 255).round().astype(np.uint8)
    rgb[~mask] = (40, 40, 44)
    k = max(1.0, w / 300)  # the page shows panels at most 300 px wide: keep the bar legible there
    bar_w, fs = int(58 * k), int(round(10 * k))
    canvas = Image.new("RGB", (w + bar_w, h), (255, 255, 255))
    canvas.paste(Image.fromarray(rgb), (0, 0))
    top, bottom = int(18 * k), h - int(8 * k)
    ramp = np.linspace(1, 0, bottom - top)[:, None].repeat(int(12 * k), axis=1)
    canvas.paste(Image.fromarray((cmap(ramp)[..., :3] * 255).round().astype(np.uint8)), (w + int(6 * k), top))
    draw = ImageDraw.Draw(canvas)
    font = _font(fs)
    x0 = w + int(18 * k)
    for frac in (0, 0.25, 0.5, 0.75, 1):
        yy = int(round(bottom - 1 - frac * (bottom - top - 1)))
        draw.line([(x0, yy), (x0 + int(3 * k), yy)], fill=(0, 0, 0))
        label = f"{frac * scale:g}" + ("+" if frac == 1 else "")
        draw.text((x0 + int(5 * k), yy - fs // 2 - 1), label, fill=(0, 0, 0), font=font)
    draw.text((w + int(6 * k), int(2 * k)), "ΔE00", fill=(0, 0, 0), font=font)
    return np.asarray(canvas)


def _is_blank(img: np.ndarray) -> bool:
    a = np.asarray(img)[..., :3].reshape(-1, 3)
    return bool((a == a[0]).all())


# =========================================================================== scenes
@dataclasses.dataclass
class Panel:
    key: str
    label: str
    section: int
    image: str | None = None
    heatmap: str | None = None
    compare_to: str | None = None
    stats: dict | None = None
    ms: float | None = None
    ms_label: str = "frame"
    relation: str | None = None  # "reference", "equivalent", "differs" or None
    note: str = ""
    notes: list = dataclasses.field(default_factory=list)
    error: str | None = None
    error_detail: str | None = None


@dataclasses.dataclass
class Section:
    title: str
    text: str = ""
    values: str = ""
    reference: str | None = None
    extra_html: str = ""


class Scene:
    """Builds one scene's panels into ``outdir`` and records what happened.

    Scripts call :meth:`section`, then :meth:`panel` for each image; the first
    panel of a section marked ``reference=True`` is what the others are
    compared with (ΔE2000), unless a panel names ``compare_to``.
    """

    def __init__(self, name: str, outdir: Path, *, title: str = "", description: str = ""):
        self.name = name
        self.outdir = Path(outdir)
        self.outdir.mkdir(parents=True, exist_ok=True)
        self.title = title or name
        self.description = description
        self.sections: list[Section] = []
        self.panels: list[Panel] = []
        self._images: dict[str, tuple[np.ndarray, np.ndarray | None]] = {}
        self.notes: list[str] = []
        self.tables: list[dict] = []

    # ----------------------------------------------------------------- structure
    def section(self, title: str, text: str = "", *, views: Sequence[View] = ()) -> Section:
        """Start a group of panels; ``views`` are listed with their exact values."""
        s = Section(title, text, values=describe_views(views))
        self.sections.append(s)
        return s

    def note(self, text: str) -> None:
        self.notes.append(text)

    def table(self, title: str, columns: Sequence[str], rows: Sequence[Sequence], note: str = "") -> None:
        """A free-form table in the current section (e.g. shader sizes)."""
        self._current().extra_html += _html_table(title, columns, rows, note)

    def _current(self) -> Section:
        if not self.sections:
            self.section("")
        return self.sections[-1]

    # ----------------------------------------------------------------- panels
    def panel(
        self,
        key: str,
        label: str,
        render: Callable[[], Rendered],
        *,
        reference: bool = False,
        compare_to: str | None = None,
        equivalent: bool = False,
        differs: str | None = None,
        note: str = "",
    ) -> Panel:
        """Render one panel (errors are caught and shown on the page).

        Parameters
        ----------
        key : str
            Unique within the scene; used for file names and ``compare_to``.
        label : str
            Caption.
        render : callable
            Returns a :class:`Rendered`; e.g. ``lambda: render_vtk(view)``.
        reference : bool
            This panel is what the section's other panels are compared with.
        compare_to : str, optional
            Compare with this panel instead of the section's reference.
        equivalent : bool
            Configured to be equivalent to what it is compared with: the page
            states the ΔE as an agreement figure.
        differs : str, optional
            Differs on purpose; the reason is shown.
        """
        sec = self._current()
        idx = len(self.sections) - 1
        if any(p.key == key for p in self.panels):
            raise ValueError(f"duplicate panel key {key!r}")
        relation = "reference" if reference else ("equivalent" if equivalent else ("differs" if differs else None))
        p = Panel(key, label, idx, relation=relation, note=differs or note)
        self.panels.append(p)
        try:
            r = render()
            img = np.ascontiguousarray(r.image[..., :3]).astype(np.uint8)
            if _is_blank(img):
                raise RuntimeError("the panel rendered blank (one colour everywhere)")
            p.image = f"{key}.png"
            save_png(img, self.outdir / p.image)
            p.ms, p.ms_label = r.ms, r.ms_label
            p.notes = [n for n in r.notes if n not in p.note]
            self._images[key] = (img, r.mask)
        except Exception as exc:  # noqa: BLE001 - reported on the page
            p.error = f"{type(exc).__name__}: {exc}"
            p.error_detail = traceback.format_exc(limit=6)
            if reference:
                sec.reference = key  # compared panels then report the missing reference
            return p
        if reference and sec.reference is None:
            sec.reference = key
            return p
        target = compare_to or sec.reference
        if target and target != key:
            p.compare_to = target
            if target not in self._images:
                p.notes.append(f"no ΔE: the panel it is compared with ({target}) did not render")
            else:
                self._compare(p, target)
        return p

    def _compare(self, p: Panel, target: str) -> None:
        img, mask_a = self._images[p.key]
        ref, mask_b = self._images[target]
        if img.shape != ref.shape:
            p.notes.append(f"no ΔE: sizes differ ({img.shape} vs {ref.shape})")
            return
        bg = np.round(np.asarray(BACKGROUND) * 255).astype(np.uint8)
        mask = metrics.covered_mask(img, ref, background=bg)
        for m in (mask_a, mask_b):
            if m is not None:
                mask |= m
        de = metrics.delta_e_image(img, ref)
        p.stats = metrics.summarize(de, mask)
        diff = np.abs(img.astype(np.int16) - ref.astype(np.int16))[mask]
        p.stats["levels"] = int(diff.max()) if diff.size else 0  # largest difference, in 8-bit levels
        p.heatmap = f"{p.key}_de.png"
        save_png(heatmap_image(de, mask), self.outdir / p.heatmap)

    # ----------------------------------------------------------------- results
    @property
    def failed(self) -> bool:
        return any(p.error for p in self.panels)

    def result(self) -> dict:
        return {
            "name": self.name,
            "title": self.title,
            "description": self.description,
            "status": "failed" if self.failed else "ok",
            "error": None,
            "notes": self.notes,
            "sections": [dataclasses.asdict(s) for s in self.sections],
            "panels": [dataclasses.asdict(p) for p in self.panels],
        }


def describe_views(views: Sequence[View]) -> str:
    """Exact material and light values of views (lightmodel and the VTK equivalent), deduplicated."""
    out: list[str] = []
    seen = set()
    for view in views:
        lights_txt = "lights = [\n" + "".join(f"    {l!r},\n" for l in view.lights) + "]"
        if lights_txt not in seen:
            seen.add(lights_txt)
            out.append(lights_txt)
        for s in view.surfaces:
            mat = f"{s.name}: {s.material!r}"
            if not np.allclose(s.matrix, np.eye(4)):
                mat += "\n  model matrix = " + np.array2string(s.matrix, precision=4, suppress_small=True).replace("\n", "\n                 ")
            if s.colors is not None:
                mat += f"\n  per-{s.color_association} colours ({len(s.colors)} of them) multiply ka and kd"
            prop, vl, notes = vtk_equivalent(s.material, view.lights, scalar_colors=s.colors is not None)
            mat += "\n  VTK: " + describe_vtk(prop, vl).replace("\n", "\n       ")
            for n in notes:
                mat += f"\n  VTK cannot match: {n}"
            key = mat + lights_txt
            if key not in seen:
                seen.add(key)
                out.append(mat)
    return "\n".join(out)


# =========================================================================== shared scene helpers
def sphere(resolution: int = 32, radius: float = 1.0, center=(0.0, 0.0, 0.0)):
    """A UV sphere with exact analytic point normals."""
    import pyvista as pv

    m = pv.Sphere(radius=radius, center=center, theta_resolution=resolution, phi_resolution=resolution)
    m = m.triangulate()
    n = np.asarray(m.points) - np.asarray(center, float)
    m.point_data["Normals"] = n / np.linalg.norm(n, axis=1, keepdims=True)
    m.point_data.active_normals_name = "Normals"
    return m


def rotation(axis, degrees: float) -> np.ndarray:
    """A 4×4 rotation about ``axis`` (Rodrigues)."""
    k = np.asarray(axis, float)
    k = k / np.linalg.norm(k)
    t = np.radians(degrees)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K
    return m


def scaling(sx, sy, sz) -> np.ndarray:
    return np.diag([float(sx), float(sy), float(sz), 1.0])


def translation(tx, ty, tz) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (tx, ty, tz)
    return m


def label_colors(labels, cmap: str = "tab20") -> np.ndarray:
    """Colours (uint8 RGB) of integer labels through a categorical colour map: the i-th distinct label
    (in increasing order) gets the colour map's i-th colour."""
    labels = np.asarray(labels)
    uniq = np.unique(labels)
    cm = _colormap(cmap)
    n = getattr(cm, "N", 256)
    table = np.array([cm(i % n)[:3] for i in range(len(uniq))])
    return np.round(table[np.searchsorted(uniq, labels)] * 255).astype(np.uint8)


def fit_camera(surfaces: Sequence[Surface], direction=(0.3, 0.25, 1.0), view_up=(0, 1, 0), view_angle=30.0,
               margin: float = 1.15, aspect: float = 1.0) -> Camera:
    """A camera looking from ``direction`` at the centre of the surfaces' bounds, just far enough
    for every point to be in view (``aspect`` = window width / height)."""
    pts = np.concatenate([s.world_points() for s in surfaces])
    c = (pts.min(axis=0) + pts.max(axis=0)) / 2
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    right = np.cross(-d, np.asarray(view_up, float))
    right /= np.linalg.norm(right)
    up = np.cross(right, -d)
    q = pts - c
    x, y, z = q @ right, q @ up, q @ d
    tv = np.tan(np.radians(view_angle) / 2)
    dist = float(np.max(np.maximum(z + np.abs(y) * margin / tv, z + np.abs(x) * margin / (tv * aspect))))
    return Camera(tuple(c + dist * d), tuple(c), tuple(up), view_angle)


NAMES = {"phong": "Phong", "gouraud": "Gouraud", "flat": "flat"}


def vtk_relation(view: View, shading: str = "phong") -> dict:
    """``equivalent=True`` or ``differs=<why>`` for VTK's built-in lighting of a view against the model."""
    why = []
    for s in view.surfaces:
        for n in vtk_equivalent(s.material, view.lights, scalar_colors=s.colors is not None)[2]:
            if n not in why:
                why.append(n)
    if shading == "gouraud":
        why.insert(0, "VTK's 'Gouraud' lights per fragment like its Phong (there is no per-vertex lighting in "
                      "VTK's OpenGL2 backend)")
    return {"differs": "; ".join(why)} if why else {"equivalent": True}


def standard_panels(scene: Scene, view: View, shading: str = "phong", *, prefix: str = "", vtk: bool = True,
                    shader: bool = True, numpy: bool = True, reference: bool = True) -> None:
    """The usual panels of a section, all with one shading: the NumPy reference (the section's
    reference), VTK's built-in lighting, and lightmodel's shader and NumPy backends (the NumPy
    backend lights per vertex or per face only: it has no Phong panel)."""
    name = NAMES[shading]
    if reference:
        scene.panel(f"{prefix}ref-{shading}", f"NumPy reference · {name}", lambda: render_reference(view, shading),
                    reference=True)
    if vtk:
        scene.panel(f"{prefix}vtk-{shading}", f"VTK built-in · {name}", lambda: render_vtk(view, shading),
                    **vtk_relation(view, shading))
    if shader:
        scene.panel(f"{prefix}lm-{shading}", f"lightmodel shader · {name}",
                    lambda: render_lightmodel(view, shading, "shader"), equivalent=True)
    if numpy and shading == "gouraud":
        scene.panel(f"{prefix}np-{shading}", f"lightmodel NumPy backend · {name}",
                    lambda: render_lightmodel(view, shading, "numpy"), equivalent=True,
                    note="the NumPy backend interpolates colours clamped per vertex (8-bit vertex colours), the "
                         "shader and the reference interpolate the unclamped sums and clamp per pixel: they part "
                         "where a vertex saturates, in highlights")
    if numpy and shading == "flat":
        scene.panel(f"{prefix}ref-flat-face", "NumPy reference · flat, one colour per face",
                    lambda: render_reference(view, "flat", per_face=True),
                    differs="lit once per face at its centroid, where lightmodel's flat shader lights every "
                            "fragment with the face normal (the specular term varies across a face)")
        scene.panel(f"{prefix}np-{shading}", f"lightmodel NumPy backend · {name}",
                    lambda: render_lightmodel(view, shading, "numpy"), compare_to=f"{prefix}ref-flat-face",
                    equivalent=True, note="compared with the per-face reference")


# =========================================================================== pages
def _esc(s) -> str:
    return html.escape(str(s))


def _num(v, digits=2) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "–"
    return f"{v:.{digits}f}"


def _html_table(title: str, columns, rows, note: str = "") -> str:
    head = "".join(f"<th>{_esc(c)}</th>" for c in columns)
    body = "".join("<tr>" + "".join(f"<td>{_esc(c)}</td>" for c in r) + "</tr>" for r in rows)
    cap = f"<caption>{_esc(title)}</caption>" if title else ""
    tail = f'<p class="note">{_esc(note)}</p>' if note else ""
    return f'<table class="stats">{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>{tail}'


CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;margin:0;background:#f6f6f4;color:#222}
header{background:#1d2430;color:#eee;padding:18px 28px}
header h1{margin:0 0 6px 0;font-size:24px} header p{margin:2px 0;color:#c8ccd4;max-width:70em}
header a{color:#9cc7ff}
nav{padding:8px 28px;background:#e8e8e4;border-bottom:1px solid #ccc;font-size:14px}
nav a{margin-right:14px;color:#164a8a;text-decoration:none} nav a.failed{color:#b00020;font-weight:bold}
main{padding:8px 28px 40px 28px}
section.scene{background:#fff;border:1px solid #ddd;border-radius:6px;margin:20px 0;padding:8px 20px 16px 20px}
section.scene.failed{border:2px solid #b00020}
h2{font-size:20px;margin:12px 0 4px 0} h3{font-size:16px;margin:18px 0 4px 0;color:#333}
p.desc{max-width:75em;white-space:pre-line;margin:4px 0}
.grid{display:flex;flex-wrap:wrap;gap:14px;margin:10px 0}
figure{margin:0;padding:6px;background:#fafafa;border:1px solid #e2e2e2;border-radius:4px;max-width:650px}
figure.failed{background:#fff0f0;border-color:#e0a0a0}
figure .imgs{display:flex;gap:4px;align-items:flex-start} figure img{display:block;max-width:290px;height:auto} figure img.de{max-width:346px}
figcaption{font-size:13px;margin-top:4px;max-width:636px}
.badge{display:inline-block;font-size:11px;padding:1px 6px;border-radius:8px;margin-left:4px;color:#fff}
.badge.reference{background:#555} .badge.equivalent{background:#2a7a2a} .badge.differs{background:#a66a00}
.badge.failed{background:#b00020}
.agree{background:#eaf6ea;border-left:4px solid #2a7a2a;padding:4px 10px;margin:6px 0;font-size:14px}
.differ{background:#fff5e6;border-left:4px solid #a66a00;padding:4px 10px;margin:6px 0;font-size:14px}
.error{background:#fff0f0;border-left:4px solid #b00020;padding:4px 10px;margin:6px 0;font-size:13px;white-space:pre-wrap;font-family:monospace}
table.stats{border-collapse:collapse;font-size:13px;margin:8px 0}
table.stats caption{text-align:left;font-weight:bold;padding:2px 0}
table.stats th,table.stats td{border:1px solid #ccc;padding:3px 8px;text-align:right}
table.stats th:first-child,table.stats td:first-child{text-align:left}
pre.values{background:#f3f3f0;border:1px solid #ddd;padding:8px;font-size:12px;overflow-x:auto;max-width:100%}
details summary{cursor:pointer;font-size:14px;color:#164a8a}
p.note{font-size:13px;color:#444;max-width:75em}
"""


def _panel_html(p: dict, scene_dir: str) -> str:
    badge = ""
    if p["error"]:
        badge = '<span class="badge failed">failed</span>'
    elif p["relation"]:
        badge = f'<span class="badge {p["relation"]}">{_esc(p["relation"])}</span>'
    imgs = ""
    if p["image"]:
        src = f"{scene_dir}/{p['image']}"
        imgs += f'<a href="{src}"><img src="{src}" alt="{_esc(p["label"])}"></a>'
    if p["heatmap"]:
        src = f"{scene_dir}/{p['heatmap']}"
        imgs += (f'<a href="{src}"><img class="de" src="{src}" alt="ΔE2000 of {_esc(p["label"])} against '
                 f'{_esc(p["compare_to"])}"></a>')
    cap = f"<b>{_esc(p['label'])}</b>{badge}"
    if p["stats"]:
        s = p["stats"]
        cap += (f"<br>ΔE00 against <i>{_esc(p['compare_to'])}</i>: mean {_num(s['mean'])}, "
                f"p95 {_num(s['p95'])}, max {_num(s['max'])}")
    if p["ms"] is not None:
        cap += f"<br>{_num(p['ms'], 1)} ms per {_esc(p['ms_label'])}"
    if p["note"]:
        cap += f"<br>{_esc(p['note'])}"
    for n in p["notes"]:
        cap += f"<br><i>{_esc(n)}</i>"
    if p["error"]:
        cap += f'<div class="error">{_esc(p["error"])}</div>'
    cls = ' class="failed"' if p["error"] else ""
    return f'<figure{cls} id="{_esc(p["key"])}"><div class="imgs">{imgs}</div><figcaption>{cap}</figcaption></figure>'


def _stats_table(panels: list) -> str:
    rows = []
    for p in panels:
        s = p["stats"] or {}
        rows.append([
            p["label"],
            p["compare_to"] or ("(reference)" if p["relation"] == "reference" else ""),
            _num(s.get("mean")), _num(s.get("p95")), _num(s.get("max")),
            (_num(p["ms"], 1) + (" (NumPy)" if p["ms_label"] != "frame" else "")) if p["ms"] is not None else "–",
            "failed" if p["error"] else (p["relation"] or ""),
        ])
    return _html_table("", ["panel", "compared with", "mean ΔE", "p95 ΔE", "max ΔE", "ms/frame", ""], rows)


def _agreement_html(panels: list) -> str:
    out = ""
    for p in panels:
        s = p["stats"]
        if p["relation"] == "equivalent" and s:
            out += (f'<div class="agree">Configured equivalent — <b>{_esc(p["label"])}</b> against '
                    f'<i>{_esc(p["compare_to"])}</i>: ΔE00 mean {_num(s["mean"])}, p95 {_num(s["p95"])}, '
                    f'max {_num(s["max"])} over {s["pixels"]} pixels'
                    + (f'; largest difference {s["levels"]}/255 in a channel' if "levels" in s else "") + ".</div>")
        elif p["relation"] == "differs" and p["note"]:
            fig = f" (ΔE00 mean {_num(s['mean'])}, p95 {_num(s['p95'])})" if s else ""
            out += f'<div class="differ">Differs on purpose — <b>{_esc(p["label"])}</b>{fig}: {_esc(p["note"])}</div>'
    return out


def scene_html(res: dict, scene_dir: str) -> str:
    """One scene's section of the index page."""
    failed = res["status"] != "ok"
    cls = "scene failed" if failed else "scene"
    h = f'<section class="{cls}" id="{_esc(res["name"])}"><h2>{_esc(res["title"])}'
    if failed:
        h += ' <span class="badge failed">failed</span>'
    if res.get("stale"):
        h += ' <span class="badge reference">from an earlier run</span>'
    h += "</h2>"
    if res.get("description"):
        h += f'<p class="desc">{_esc(res["description"])}</p>'
    meta = []
    if res.get("source"):
        meta.append(f'<a href="{_esc(res["source"])}">scene script</a>')
    if res.get("seconds") is not None:
        meta.append(f"rendered in {res['seconds']:.1f} s")
    if meta:
        h += f'<p class="note">{" · ".join(meta)}</p>'
    if res.get("error"):
        h += f'<div class="error">{_esc(res["error"])}</div>'
    for n in res.get("notes", []):
        h += f'<p class="note">{_esc(n)}</p>'
    panels = res.get("panels", [])
    for i, sec in enumerate(res.get("sections", [])):
        ps = [p for p in panels if p["section"] == i]
        if sec["title"]:
            h += f"<h3>{_esc(sec['title'])}</h3>"
        if sec["text"]:
            h += f'<p class="desc">{_esc(sec["text"])}</p>'
        if ps:
            h += '<div class="grid">' + "".join(_panel_html(p, scene_dir) for p in ps) + "</div>"
            h += _agreement_html(ps)
            h += _stats_table(ps)
        h += sec.get("extra_html", "")
        if sec["values"]:
            h += f'<details><summary>Exact material and light values</summary><pre class="values">{_esc(sec["values"])}</pre></details>'
    return h + "</section>"


_GROUPS = (("VTK built-in", "VTK built-in"), ("lightmodel shader", "lightmodel shader"),
           ("lightmodel NumPy backend", "NumPy backend"))


def _summary_html(results: list) -> str:
    """Agreement at a glance: per scene and renderer, the worst ΔE among panels configured equivalent."""
    rows = []
    for r in results:
        eq = [p for p in r.get("panels", []) if p["relation"] == "equivalent" and p["stats"]]
        row = [r["title"], r["status"]]
        for prefix, _ in _GROUPS:
            ps = [p for p in eq if p["label"].startswith(prefix)]
            if ps:
                row.append(" / ".join(_num(max(p["stats"][k] for p in ps)) for k in ("mean", "p95", "max")))
            else:
                row.append("–")
        row.append(sum(p["relation"] == "differs" for p in r.get("panels", [])))
        rows.append(row)
    cols = ["scene", "status"] + [f"{name}: mean / p95 / max ΔE" for _, name in _GROUPS] + ["panels that differ on purpose"]
    return ('<section class="scene"><h2>Agreement at a glance</h2>' + _html_table("", cols, rows)
            + '<p class="note">ΔE00 against the NumPy model, over the panels configured to be equivalent (the worst '
              'of each renderer in the scene). Panels that differ on purpose are not counted here; each says why.</p>'
              '</section>')


# --------------------------------------------------------------------------- extra pages (hook)
#: Page builders: ``fn(out_dir: Path, bench_dir: Path) -> (link title, relative href) | None``.
EXTRA_PAGES: list[Callable] = []


def extra_page(fn: Callable) -> Callable:
    """Register a page builder; it returns ``(title, href)`` when its page was written, else None."""
    EXTRA_PAGES.append(fn)
    return fn


def _csv_table(path: Path, max_rows: int = 200) -> str:
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return ""
    note = f"first {max_rows} of {len(rows) - 1} rows" if len(rows) - 1 > max_rows else ""
    return _html_table(path.name, rows[0], rows[1 : max_rows + 1], note)


def _page(title: str, body: str, back: str = "index.html") -> str:
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{_esc(title)}</title>'
            f"<style>{CSS}</style></head><body><header><h1>{_esc(title)}</h1>"
            f'<p><a href="{back}">← gallery</a></p></header><main>{body}</main></body></html>')


def _bench_findings(results: dict) -> str:
    """The benchmark's measured findings (``results.json``) as an HTML summary."""
    settings = results.get("settings", {})
    rows = []
    for scene, shape in results.get("shape", {}).items():
        if not shape:
            continue
        rows.append([scene, shape.get("gouraud_error_falls_with_tessellation", "-"),
                     shape.get("gouraud_error_rises_with_shininess", "-"),
                     shape.get("phong_error_at_most_gouraud", "-"),
                     _num(shape.get("phong_over_gouraud_frame_time_median"))])
    html = ("<p>Every point of the grid below is one measurement: a scene, a shading mode, a backend, a "
            "tessellation and a shininess, timed (median of interleaved frames for the shader and VTK, of "
            "evaluations for NumPy) and compared with the reference (CIEDE2000 over covered pixels: the "
            "analytic surface for the sphere, torus and superquadric; per-fragment Phong for real meshes, "
            "which have no ground truth). The left plot is time against the worst pixel's error with the "
            "Pareto front; red circles are what <code>shading=\"auto\"</code> chose. The right plot is "
            "the error of each mode against tessellation: Gouraud's falls with tessellation and rises with "
            "shininess, Phong's does not depend on shininess. The floor near ΔE 1 is silhouette pixels, "
            "which no shading mode removes.</p>")
    if settings:
        html += (f'<p class="note">Grid: sizes {_esc(settings.get("sizes"))}, shininess '
                 f'{_esc(settings.get("shininess"))}, window {_esc(settings.get("window"))}, scenes '
                 f'{_esc(settings.get("scenes"))}{" (quick run)" if settings.get("quick") else ""}; '
                 f'{_num(results.get("seconds", {}).get("total"), 0)} s.</p>')
    if rows:
        html += _html_table("Expected shape, checked", ["scene", "Gouraud error falls with tessellation",
                                                       "Gouraud error rises with shininess",
                                                       "Phong error ≤ Gouraud's", "Phong / Gouraud frame time"],
                            rows)
    auto = results.get("auto")
    if auto:
        html += (f'<p><code>shading="auto"</code> (tolerance ΔE {_num(auto.get("tolerance_de_max"))}): '
                 f'{auto.get("choice_within_tolerance_or_phong")} of {auto.get("points")} choices within the '
                 f'tolerance or Phong; a cheaper mode was within the tolerance in '
                 f'{auto.get("a_cheaper_mode_was_within_tolerance")} cases.</p>')
    ext = {k: v for k, v in results.get("extremes", {}).items() if isinstance(v, dict) and "tried" in v}
    if ext:
        html += _html_table("Property-based sweeps at the extremes (hypothesis)", ["sweep", "tried", "failed"],
                            [[k, v["tried"], v["failed"]] for k, v in ext.items()])
    return html


@extra_page
def tradeoffs_page(out: Path, bench: Path):
    """The "Trade-offs" page, when the benchmark has written ``pareto.png`` (and tables) in ``bench``."""
    png = bench / "pareto.png"
    if not png.is_file():
        return None
    dest = out / "tradeoffs"
    dest.mkdir(parents=True, exist_ok=True)
    body = ""
    js = bench / "results.json"
    if js.is_file():
        try:
            body += _bench_findings(json.loads(js.read_text(encoding="utf-8")))
        except (ValueError, KeyError, TypeError) as exc:  # a partial file: say so, keep the page
            body += f'<p class="note">results.json could not be summarised: {_esc(exc)}</p>'
    for img in sorted(bench.glob("*.png")):
        shutil.copyfile(img, dest / img.name)
        body += (f'<figure style="max-width:1440px"><img src="tradeoffs/{_esc(img.name)}" alt="{_esc(img.stem)}" '
                 f'style="width:100%;max-width:1440px"><figcaption>{_esc(img.name)}</figcaption></figure>')
    for csvf in sorted(bench.glob("*.csv")):
        shutil.copyfile(csvf, dest / csvf.name)
        body += _csv_table(csvf) + f'<p class="note"><a href="tradeoffs/{_esc(csvf.name)}">{_esc(csvf.name)}</a></p>'
    for jsf in sorted(bench.glob("*.json")):
        shutil.copyfile(jsf, dest / jsf.name)
        body += f'<p class="note"><a href="tradeoffs/{_esc(jsf.name)}">{_esc(jsf.name)}</a></p>'
    (out / "tradeoffs.html").write_text(_page("Trade-offs: speed against accuracy", body), encoding="utf-8")
    return ("Trade-offs", "tradeoffs.html")


def write_index(out: Path, results: list, *, bench: Path | None = None, elapsed: float | None = None) -> Path:
    """Write ``index.html`` (and the extra pages) for scene results."""
    out.mkdir(parents=True, exist_ok=True)
    links = []
    for fn in EXTRA_PAGES:
        try:
            link = fn(out, bench if bench is not None else ROOT / "build" / "bench")
        except Exception as exc:  # noqa: BLE001 - a broken extra page must not break the gallery
            print(f"gallery: extra page {fn.__name__} failed: {exc}", file=sys.stderr)
            link = None
        if link:
            links.append(link)
    nav = "".join(
        f'<a href="#{_esc(r["name"])}"{" class=failed" if r["status"] != "ok" else ""}>{_esc(r["title"])}</a>'
        for r in results
    )
    nav += "".join(f'<a href="{_esc(href)}"><b>{_esc(t)}</b></a>' for t, href in links)
    n_failed = sum(r["status"] != "ok" for r in results)
    summary = f"{len(results)} scenes, {n_failed} failed." if n_failed else f"{len(results)} scenes."
    if elapsed is not None:
        summary += f" Built in {elapsed:.0f} s."
    intro = (
        "<p>The classic ambient + diffuse + specular model, rendered by VTK's built-in lighting, by lightmodel "
        "(GLSL shader replacement and NumPy backends) and by a NumPy per-pixel reference evaluating "
        "<code>lightmodel.shade</code>. Heatmaps show CIEDE2000 (ΔE00) against each section's reference on a fixed "
        f"scale of 0 to {DE_SCALE:g} (≈1 is a just-noticeable difference). Anti-aliasing is off so pixels compare "
        f"one to one. Frame times are medians of {TIMED_FRAMES} offscreen frames on this machine's OpenGL "
        "(on Mesa llvmpipe they are dominated by a fixed per-frame cost).</p>"
        f"<p>{_esc(summary)}</p>"
    )
    body = _summary_html(results) + "".join(scene_html(r, f"scenes/{r['name']}") for r in results)
    page = (
        '<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>lightmodel gallery</title>'
        f"<style>{CSS}</style></head><body><header><h1>lightmodel gallery</h1>{intro}</header>"
        f"<nav>{nav}</nav><main>{body}</main></body></html>"
    )
    path = out / "index.html"
    path.write_text(page, encoding="utf-8")
    return path


# =========================================================================== running scenes
def discover(directory: Path = GALLERY_DIR) -> list[Path]:
    """Scene scripts: ``gallery/*.py`` not starting with an underscore, sorted by name."""
    return sorted(p for p in Path(directory).glob("*.py") if not p.name.startswith("_"))


def _load_module(path: Path):
    spec = importlib.util.spec_from_file_location(f"lightmodel_gallery_scene_{path.stem}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _doc_parts(doc: str | None) -> tuple[str, str]:
    doc = (doc or "").strip()
    if not doc:
        return "", ""
    title, _, rest = doc.partition("\n")
    return title.strip().rstrip("."), rest.strip()


def _source_page(script: Path, out: Path) -> str:
    rel = f"src/{script.stem}.html"
    (out / "src").mkdir(parents=True, exist_ok=True)
    src = script.read_text(encoding="utf-8")
    (out / rel).write_text(_page(script.name, f'<pre class="values">{_esc(src)}</pre>'), encoding="utf-8")
    return rel


def _hash(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()[:16]


def render_scene(script: Path, out: Path) -> dict:
    """Render one scene script into ``out/scenes/<name>`` (in this process) and return its result."""
    script = Path(script).resolve()
    name = script.stem
    sdir = out / "scenes" / name
    if sdir.exists():
        shutil.rmtree(sdir)
    sdir.mkdir(parents=True)
    t0 = time.perf_counter()
    title, desc = name, ""
    try:
        mod = _load_module(script)
        title, desc = _doc_parts(mod.__doc__)
        scene = Scene(name, sdir, title=title or name, description=desc)
        if not hasattr(mod, "build"):
            raise AttributeError(f"{script.name} defines no build(scene) function")
        try:
            mod.build(scene)
            res = scene.result()
        except Exception as exc:  # noqa: BLE001
            res = scene.result()
            res["status"] = "failed"
            res["error"] = f"{type(exc).__name__}: {exc}\n\n{traceback.format_exc(limit=8)}"
    except Exception as exc:  # noqa: BLE001 - import errors
        res = Scene(name, sdir, title=title, description=desc).result()
        res["status"] = "failed"
        res["error"] = f"{type(exc).__name__}: {exc}\n\n{traceback.format_exc(limit=8)}"
    res["seconds"] = time.perf_counter() - t0
    res["script_hash"] = _hash(script)
    res["source"] = _source_page(script, out)
    (sdir / "result.json").write_text(json.dumps(res, indent=1, default=float), encoding="utf-8")
    return res


def _failed_result(script: Path, out: Path, error: str, seconds: float) -> dict:
    title, desc = _doc_parts(_read_docstring(script))
    return {
        "name": script.stem, "title": title or script.stem, "description": desc, "status": "failed",
        "error": error, "notes": [], "sections": [], "panels": [], "seconds": seconds,
        "script_hash": _hash(script), "source": _source_page(script, out),
    }


def _read_docstring(script: Path) -> str:
    import ast

    try:
        return ast.get_docstring(ast.parse(script.read_text(encoding="utf-8"))) or ""
    except SyntaxError:
        return ""


def _progress(done: int, total: int, text: str) -> None:
    width = 24
    fill = int(round(width * done / total)) if total else width
    print(f"gallery [{'#' * fill}{'-' * (width - fill)}] {done}/{total} {text}", file=sys.stderr, flush=True)


def _run_workers(scripts: list[Path], out: Path, jobs: int, timeout: float) -> list[dict]:
    """Each scene in its own Python process (a crash or hang fails that scene only)."""
    results: dict[Path, dict] = {}
    pending = list(scripts)
    running: list[tuple[Path, subprocess.Popen, float, object]] = []
    total = len(scripts)
    _progress(0, total, "starting")
    env = dict(os.environ)
    env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    while pending or running:
        while pending and len(running) < jobs:
            s = pending.pop(0)
            log = open(out / f".{s.stem}.log", "w+b")  # noqa: SIM115
            proc = subprocess.Popen(
                [sys.executable, "-m", "lightmodel.gallery", "--worker", str(s), "--out", str(out)],
                stdout=log, stderr=subprocess.STDOUT, env=env, cwd=str(ROOT),
            )
            running.append((s, proc, time.perf_counter(), log))
        time.sleep(0.05)
        for item in list(running):
            s, proc, t0, log = item
            rc = proc.poll()
            elapsed = time.perf_counter() - t0
            if rc is None and elapsed < timeout:
                continue
            if rc is None:
                proc.kill()
                proc.wait()
            running.remove(item)
            log.seek(0)
            tail = log.read().decode("utf-8", "replace")[-3000:]
            log.close()
            with contextlib.suppress(OSError):
                os.unlink(log.name)
            rj = out / "scenes" / s.stem / "result.json"
            if rc == 0 and rj.is_file():
                res = json.loads(rj.read_text(encoding="utf-8"))
            else:
                why = f"stopped after {timeout:.0f} s" if rc is None else f"the scene's process exited with status {rc}"
                res = _failed_result(s, out, f"{why}\n\n{tail}", elapsed)
                (out / "scenes" / s.stem).mkdir(parents=True, exist_ok=True)
                rj.write_text(json.dumps(res, indent=1), encoding="utf-8")
            results[s] = res
            _progress(len(results), total, f"{s.stem} {res['status']} ({elapsed:.1f} s)")
    return [results[s] for s in scripts]


def _select(scripts: list[Path], only: Sequence[str] | None) -> list[Path]:
    if not only:
        return scripts
    chosen = []
    for token in only:
        for t in token.split(","):
            t = t.strip()
            if not t:
                continue
            p = Path(t)
            if p.suffix == ".py" and p.exists():
                chosen.append(p.resolve())
                continue
            hits = [s for s in scripts if s.stem == t] or [s for s in scripts if t in s.stem]
            if not hits:
                names = ", ".join(s.stem for s in scripts)
                raise SystemExit(f"gallery: no scene matches {t!r}; scenes are: {names}")
            chosen += hits
    seen, out = set(), []
    for c in chosen:
        if c not in seen:
            seen.add(c)
            out.append(c)
    return out


def _earlier_results(out: Path, scripts: list[Path], fresh: set) -> list[dict]:
    """Results left in ``out`` by earlier runs, for scenes whose script is unchanged."""
    keep = []
    for s in scripts:
        if s.stem in fresh:
            continue
        rj = out / "scenes" / s.stem / "result.json"
        if not rj.is_file():
            continue
        with contextlib.suppress(ValueError, KeyError, OSError):
            res = json.loads(rj.read_text(encoding="utf-8"))
            if res.get("script_hash") == _hash(s):
                res["stale"] = True
                keep.append(res)
    return keep


def build(out: Path, *, only: Sequence[str] | None = None, jobs: int = 1, bench: Path | None = None,
          scenes_dir: Path = GALLERY_DIR, timeout: float = SCENE_TIMEOUT, keep_earlier: bool = True) -> tuple[Path, list]:
    """Render the selected scenes (each in a subprocess) and write the index; returns (index, results)."""
    t0 = time.perf_counter()
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    everything = discover(scenes_dir)
    scripts = _select(everything, only)
    if not scripts:
        raise SystemExit(f"gallery: no scene scripts found in {scenes_dir}")
    results = _run_workers(scripts, out, max(1, jobs), timeout)
    fresh = {r["name"] for r in results}
    allres = results + (_earlier_results(out, everything, fresh) if keep_earlier else [])
    order = {s.stem: i for i, s in enumerate(everything)}
    allres.sort(key=lambda r: order.get(r["name"], 1 << 30))
    index = write_index(out, allres, bench=bench, elapsed=time.perf_counter() - t0)
    return index, results


def run_script(path: str, argv: Sequence[str] | None = None) -> None:
    """Entry point of a scene script run on its own: render that scene into the gallery folder."""
    args = list(sys.argv[1:] if argv is None else argv)
    raise SystemExit(main(["--only", str(Path(path).resolve()), *args]))


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m lightmodel.gallery", description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(ROOT / "build" / "gallery"), help="output folder (default build/gallery)")
    ap.add_argument("--only", action="append", help="scene names (or parts of names, or script paths), comma-separated")
    ap.add_argument("--jobs", type=int, default=int(os.environ.get("GALLERY_JOBS", "1")),
                    help="scenes rendered at once (default 1, so frame times are not disturbed)")
    ap.add_argument("--bench", default=str(ROOT / "build" / "bench"), help="benchmark output for the Trade-offs page")
    ap.add_argument("--scenes", default=str(GALLERY_DIR), help="folder of scene scripts (default gallery/)")
    ap.add_argument("--timeout", type=float, default=SCENE_TIMEOUT, help="seconds per scene")
    ap.add_argument("--page-only", action="store_true",
                    help="render nothing: rewrite the pages from the scene results already in --out")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    out = Path(a.out)
    if a.worker:
        res = render_scene(Path(a.worker), out.resolve())
        return 0 if res is not None else 1
    if a.page_only:
        scripts = discover(Path(a.scenes))
        results = _earlier_results(out.resolve(), _select(scripts, a.only), set())
        for r in results:
            r.pop("stale", None)
        index = write_index(out.resolve(), results, bench=Path(a.bench))
        print(f"gallery: wrote {index} from {len(results)} earlier scene results", file=sys.stderr)
        return 0 if all(r["status"] == "ok" for r in results) else 1
    index, results = build(out, only=a.only, jobs=a.jobs, bench=Path(a.bench), scenes_dir=Path(a.scenes),
                           timeout=a.timeout)
    failed = [r["name"] for r in results if r["status"] != "ok"]
    print(f"gallery: wrote {index}", file=sys.stderr)
    if failed:
        print(f"gallery: {len(failed)} scene(s) failed: {', '.join(failed)} (see the page)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
