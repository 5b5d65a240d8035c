"""Gallery scenes made from the user's own files: a scene TOML or any mesh :func:`pyvista.read` opens.

Each becomes one gallery scene, framed by the camera ``lightmodel render`` gives
it (:func:`lightmodel.camera.place_camera`: the scene file's ``[camera]``, pyvista's
view of the mesh for what it leaves out, or all of it for a bare mesh),
with the standard panels of the three shading modes (NumPy reference, VTK's
built-in lighting, lightmodel's shader and NumPy backends, heatmaps and
statistics) and its own speed/accuracy table: every shading of both
backends, and VTK's Phong, timed interleaved and compared with the
per-pixel Phong reference.

Material and lights come from the scene file; where it gives none (and for a
bare mesh) a default material and a white rig placed around the view:
:data:`DEFAULT_MATERIAL` and :func:`default_lights`. Panels keep the gallery's
background (the coverage masks of the ΔE statistics depend on it).

Defines
-------
user_scene_builder
    ``build(scene)`` for one file.
describe_file
    Its title, description and the text of its source page.
default_lights, DEFAULT_MATERIAL
    What a file without material or lights is shown with.
"""

from __future__ import annotations

import csv
import functools
import io
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ...camera import place_camera
from ...frames import has_camera_lights, lights_in_world
from ...metrics import delta_e_image, summarize
from ...options import MODEL_SHADINGS
from ...scene import AmbientLight, DirectionalLight, Light, Material, PointLight
from .render import screenshot, setup_lightmodel, setup_vtk
from .scene import NAMES, standard_panels
from .views import Camera, Surface, View

if TYPE_CHECKING:
    from .scene import Scene

__all__ = ["user_scene_builder", "describe_file", "default_lights", "DEFAULT_MATERIAL", "MAX_PANEL", "speed_accuracy"]

#: The material of a mesh file, and of a scene file without ``[material]``.
DEFAULT_MATERIAL = Material(ambient=0.1, diffuse=(0.72, 0.58, 0.42), specular=0.45, shininess=40)
#: Panels of a mesh file are this size; a scene file's ``window_size`` is scaled down to fit it.
MAX_PANEL = (360, 360)
#: Interleaved timing rounds of the speed/accuracy table.
ROUNDS = 7


def default_lights(camera: Camera, surface: Surface) -> list[Light]:
    """A white key light above the camera's left, a dim fill from its right, and a unit ambient light."""
    pts = surface.world_points()
    c = (pts.min(axis=0) + pts.max(axis=0)) / 2
    r = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))) / 2 or 1.0
    fwd = np.asarray(camera.focal_point, float) - np.asarray(camera.position, float)
    fwd /= np.linalg.norm(fwd)
    right = np.cross(fwd, np.asarray(camera.view_up, float))
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    key = c + r * (-1.6 * right + 1.8 * up - 2.5 * fwd)
    return [AmbientLight(1.0), PointLight(tuple(key), intensity=0.85),
            DirectionalLight(tuple(fwd - 0.6 * right - 0.3 * up), intensity=0.3)]


def _is_scene_file(path: Path) -> bool:
    return path.suffix.lower() == ".toml"


def _read(path: Path) -> dict[str, Any]:
    """What the scene needs from a file: mesh, material, lights, camera and window size."""
    if _is_scene_file(path):
        from ...scenefile import load_scene

        return load_scene(path)
    from ...scenefile import read_mesh_file

    mesh = read_mesh_file(path)  # the guarded reader of `lightmodel render`: its checks, its one line
    if mesh.GetNumberOfPolys() + mesh.GetNumberOfStrips() == 0:
        raise ValueError(f"{path}: pyvista.read found no surface to show ({mesh.n_points} points, "
                         f"{mesh.n_cells} cells, none of them polygons)")
    return {"mesh": mesh, "material": None, "lights": None, "camera": {}, "window_size": MAX_PANEL}


def _panel_size(window: tuple[int, int]) -> tuple[int, int]:
    w, h = window
    k = min(1.0, MAX_PANEL[0] / w, MAX_PANEL[1] / h)
    return max(16, round(w * k)), max(16, round(h * k))


def _camera(cam: dict[str, Any], mesh: Any, window: tuple[int, int]) -> Camera:
    """The camera ``lightmodel render`` gives the file (:func:`lightmodel.camera.place_camera`), for a panel."""
    import pyvista as pv

    pl = pv.Plotter(off_screen=True, window_size=list(window))
    try:
        pl.add_mesh(mesh)
        place_camera(pl, cam)
        c = pl.camera
        return Camera(tuple(map(float, c.position)), tuple(map(float, c.focal_point)), tuple(map(float, c.up)),
                      float(c.view_angle))
    finally:
        pl.close()


def _world_lights(lights: tuple[Light, ...], camera: Camera) -> tuple[Light, ...]:
    """Camera-frame lights (``frame="camera"``, headlights) placed for the panel's camera."""
    if not has_camera_lights(lights):
        return lights
    import pyvista as pv

    pc = pv.Camera()
    pc.position, pc.focal_point, pc.up = camera.position, camera.focal_point, camera.view_up
    return tuple(lights_in_world(lights, pc))


def view_of(path: Path) -> tuple[View, list[str]]:
    """The file's view, and notes on what the gallery changed or chose."""
    data = _read(path)
    notes = []
    material = data["material"]
    if material is None:
        material = DEFAULT_MATERIAL
        notes.append(f"material: none in the file, shown with {DEFAULT_MATERIAL!r}")
    mesh = data["mesh"]
    surface = Surface(mesh, material, name=f"{path.name} ({mesh.n_points} points, {mesh.n_cells} cells)")
    window = _panel_size(tuple(data["window_size"]))
    camera = _camera(data["camera"], mesh, window)
    if data["camera"].get("parallel_projection"):
        notes.append("camera: parallel_projection is shown in perspective (the gallery's panels and references "
                     "are perspective), from the same position")
    lights = data["lights"]
    if lights is None:
        lights = default_lights(camera, surface)
        notes.append("lights: none in the file, shown with a white key light, a fill light and an ambient light")
    return View([surface], _world_lights(tuple(lights), camera), camera, window_size=window), notes


def speed_accuracy(view: View, reference: np.ndarray, mask: np.ndarray,
                   rounds: int = ROUNDS) -> list[dict[str, Any]]:
    """Every shading of both backends and VTK's Phong: median frame time over ``rounds`` interleaved rounds
    (A B C ... A B C ...) and CIEDE2000 against ``reference`` (the per-pixel Phong image) over ``mask``.

    NumPy rows time frames of the plotter the NumPy backend set up (its colours are computed once, when
    applied); its "phong" is the shader's (the NumPy backend has no per-fragment mode).
    """
    setups: dict[tuple[str, str], Callable[[], Any]] = {("phong", "vtk"): functools.partial(setup_vtk, view, "phong")}
    for shading in MODEL_SHADINGS:
        setups[(shading, "shader")] = functools.partial(setup_lightmodel, view, shading, "shader")
    for shading in ("gouraud", "flat"):
        setups[(shading, "numpy")] = functools.partial(setup_lightmodel, view, shading, "numpy")
    plotters: dict[tuple[str, str], Any] = {}
    images: dict[tuple[str, str], np.ndarray] = {}
    try:
        for key, make in setups.items():
            plotters[key] = make()
            images[key] = screenshot(plotters[key])
        times: dict[tuple[str, str], list[float]] = {k: [] for k in plotters}
        for i in range(rounds):
            for key, pl in plotters.items():
                pl.camera.Azimuth(0.25 if i % 2 == 0 else -0.25)
                t0 = time.perf_counter()
                pl.ren_win.Render()
                pl.ren_win.WaitForCompletion()
                times[key].append(1000 * (time.perf_counter() - t0))
    finally:
        for pl in plotters.values():
            pl.close()
    rows = []
    for (shading, backend), img in images.items():
        s = summarize(delta_e_image(img, reference), mask)
        rows.append({"shading": shading, "backend": backend, "ms_per_frame": float(np.median(times[(shading, backend)])),
                     "de_mean": s["mean"], "de_p95": s["p95"], "de_max": s["max"], "pixels": s["pixels"]})
    return rows


def user_scene_builder(path: Path) -> Callable[[Scene], None]:
    """``build(scene)`` for a scene file or mesh file: the three shadings' standard panels, then the
    speed/accuracy table (also written as ``speed_accuracy.csv`` in the scene's folder)."""

    def build(scene: Scene) -> None:
        view, notes = view_of(path)
        for n in notes:
            scene.note(n)
        for shading in MODEL_SHADINGS:
            scene.section(f"{NAMES[shading]}", f"Reference: lightmodel.shade per pixel ({NAMES[shading]}).",
                          views=[view])
            standard_panels(scene, view, shading, prefix=f"{shading}-")
        ref = scene.image("phong-ref-phong")
        if ref is None:
            scene.note("no speed/accuracy table: the Phong reference did not render")
            return
        img, mask = ref
        rows = speed_accuracy(view, img, mask if mask is not None else np.ones(img.shape[:2], bool))
        scene.section("Speed and accuracy", f"Each shading and backend: median ms per frame over {ROUNDS} "
                      "interleaved rounds, ΔE00 against the per-pixel Phong reference.")
        scene.table("", ["shading", "backend", "ms per frame", "mean ΔE", "p95 ΔE", "max ΔE"],
                    [[r["shading"], r["backend"], f"{r['ms_per_frame']:.1f}", f"{r['de_mean']:.2f}",
                      f"{r['de_p95']:.2f}", f"{r['de_max']:.2f}"] for r in rows],
                    note="NumPy rows: frames of the colours the NumPy backend computed (it has no Phong mode).")
        f = io.StringIO(newline="")
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
        scene.write_text("speed_accuracy.csv", f.getvalue())

    return build


def describe_file(path: Path) -> tuple[str, str, str]:
    """(title, description, source-page text) of a user's file, read without loading the mesh."""
    if _is_scene_file(path):
        return (f"Scene file {path.name}", "The scene file's mesh, material and lights (the lightmodel render "
                "format), framed and compared with VTK's built-in lighting in every shading mode.",
                path.read_text(encoding="utf-8"))
    return (f"Mesh {path.name}", "A mesh file, framed automatically under a default material and white lights, "
            "compared with VTK's built-in lighting in every shading mode.",
            f"{path.name}: {path.stat().st_size} bytes, read with pyvista.read")
