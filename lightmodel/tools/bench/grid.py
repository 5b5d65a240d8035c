"""``lightmodel bench``: the speed/accuracy trade of shading modes and backends, measured.

Run ``lightmodel bench`` (or ``python -m lightmodel.tools.bench``) for the full
grid (under 20 minutes on 2 cores with Mesa llvmpipe) or ``--quick`` (every
shading × backend pair and the VTK row on fewer sizes: 1–2 minutes). Output
goes to ``./build/bench/`` (``--out``, relative to the current folder): ``results.csv`` (one row per
measurement), ``results.json`` (the rows, the run's settings, the automatic
choices and the property-sweep counts) and ``pareto.png``.

The grid
--------
scene (analytic sphere, torus, superquadric; the airplane mesh shipped with
pyvista in the full run) × shading (flat, gouraud, phong) × backend
(``shader``: lightmodel's GLSL; ``numpy``: lightmodel's NumPy backend, whose
"phong" is :func:`lightmodel.render_reference`, the per-pixel NumPy model;
``vtk``: VTK's own Phong, at shininess ≤ 128 only, where VTK clamps) ×
tessellation (about 1e2 to 1e6 vertices) × shininess (1, 10, 100, 1000).

What each column holds
----------------------
``ms_per_frame``
    Shader and VTK rows: median wall time of a frame (``Render`` then
    ``WaitForCompletion``). NumPy rows: median time of one full evaluation
    (both sides of every point or face, :meth:`NumpyBackend.update`; for
    numpy/phong one :func:`render_reference` call). ``timed`` says which.
``ms_empty_frame``, ``ms_net``
    The frame time with nothing visible, measured in the same rounds, and
    the difference (the shading cost; on llvmpipe a frame has a large fixed
    cost). Empty for NumPy rows.
``peak_mb``
    The larger of tracemalloc's peak (NumPy's allocations) and the growth
    of the process's peak resident memory (``VmHWM`` after resetting it
    through ``/proc/self/clear_refs``; includes llvmpipe's) during one
    frame or evaluation, in MB.
``de_mean``, ``de_p95``, ``de_p99``, ``de_max``
    CIEDE2000 against ``reference`` over the pixels both cover (narrow
    highlights cover well under 1 % of the pixels, so only ``de_max`` sees
    them; the plot and the shape checks use it):
    ``analytic`` (the exact surface per pixel, :func:`lightmodel.render_analytic`)
    for parametric scenes, ``phong-per-fragment`` (:func:`render_reference`:
    the difference from per-fragment Phong, not an error) for real meshes.
``predicted_de``, ``auto``
    The error :func:`lightmodel.autoshade.predict_error` predicts for the
    row's shading, and whether :func:`lightmodel.choose_shading` picks that
    shading for this mesh, material and lights (tolerance ``--tolerance``).

Timing method: all contenders of one (scene, tessellation) are actors of the
same mesh in one window, only one visible at a time, programs compiled before
timing; rounds visit every contender in turn (A B C ... A B C ...), each round
one frame or evaluation per contender, and the median over rounds is kept
(5 rounds; 3 for meshes of 2e5 vertices and more). The first, untimed call of
each contender compiles its program and measures ``peak_mb``. Meshes of
5e5 vertices and more (the 1e6 level) run at shininess 100 and 1000 only
(``FULL["large_shininess"]``): there Gouraud has long converged for broad
lobes, and one shininess costs ~35 s. The run prints its elapsed time.
Nothing here asserts a time.

Property sweeps
---------------
The run ends with the property-based sweeps
(:func:`lightmodel.tools.bench.sweeps.extremes_sweep`, hypothesis: the
``bench`` extra), whose cases tried and failed are in ``results.json`` under
``"extremes"`` and printed. Without hypothesis the run stops before
measuring, naming the extra; ``--examples 0`` measures the grid only.
"""

from __future__ import annotations

import functools
import time
import tracemalloc
from collections.abc import Callable, Sequence
from typing import Any, cast

import numpy as np

from ...options import Backend, Shading
from ...scene import Light, Material
from .names import SCENES
from .window import frame_ms, grab

__all__ = ["measure_point", "scene_mesh", "surface_of", "COLUMNS", "CONTENDERS", "FULL", "QUICK", "VTK_MAX_POWER", "scene_lights", "scene_material"]

COLUMNS = [
    "scene", "shading", "backend", "vertices", "triangles", "shininess", "window", "timed", "ms_per_frame",
    "ms_empty_frame", "ms_net", "peak_mb", "de_mean", "de_p95", "de_p99", "de_max", "pixels", "coverage_mismatch",
    "reference", "predicted_de", "auto",
]

FULL: dict[str, Any] = dict(sizes=(100, 1_000, 10_000, 100_000, 1_000_000), shininess=(1, 10, 100, 1000),
            window=(200, 200), rounds=5, scenes=SCENES, examples=25,
            large=500_000, large_shininess=(100, 1000))
QUICK: dict[str, Any] = dict(sizes=(100, 2_000, 40_000), shininess=(10, 1000), window=(160, 160), rounds=3,
             scenes=("sphere", "torus"), examples=8, large=None, large_shininess=None)
#: ``large``/``large_shininess``: meshes of at least ``large`` vertices are measured at those shininess values
#: only. At 1e6 vertices one shininess costs ~35 s (NumPy's flat and per-pixel evaluations take 1-4 s each,
#: five times: warm-up and rounds), and Gouraud has converged there for ns <= 10 (the lobe, ~1/sqrt(ns) rad
#: wide, spans tens of triangles from 1e5 vertices on): the largest size matters for the narrow lobes.

CONTENDERS = [("flat", "shader"), ("gouraud", "shader"), ("phong", "shader"), ("flat", "numpy"),
              ("gouraud", "numpy"), ("phong", "numpy"), ("phong", "vtk")]

#: Largest specular power VTK accepts (vtkProperty clamps to [0, 128]).
VTK_MAX_POWER = 128.0


# =========================================================================== scenes
def scene_material(ns: float) -> Material:
    """The benchmark's material: warm diffuse, white specular; sums stay below 1 (no clipping)."""
    from ...scene import Material

    return Material(ambient=0.2, diffuse=(0.6, 0.45, 0.3), specular=0.35, shininess=float(ns))


def scene_lights() -> list[Light]:
    """An ambient light, a point light and a directional light, white."""
    from ...scene import AmbientLight, DirectionalLight, PointLight

    return [AmbientLight(0.5), PointLight((4.0, 5.0, 6.0), intensity=0.6),
            DirectionalLight((1.0, -0.6, -1.0), intensity=0.4)]


def surface_of(name: str) -> Any:
    from ...analytic import Sphere, Superquadric, Torus

    return {"sphere": Sphere(1.0), "torus": Torus(1.0, 0.4), "superquadric": Superquadric((1, 1, 1), 0.5, 0.5)}.get(name)


def scene_mesh(name: str, size: int | None) -> tuple[Any, Any]:
    """(mesh, analytic surface or None)."""
    surf = surface_of(name)
    if surf is not None:
        return surf.mesh(size), surf
    if name == "airplane":
        from pyvista import examples

        mesh = examples.load_airplane().compute_normals(split_vertices=False, auto_orient_normals=False)
        mesh.points -= np.asarray(mesh.center)
        mesh.points /= float(np.abs(mesh.points).max())
        mesh.GetPointData().SetActiveScalars(None)
        return mesh, None
    raise ValueError(f"unknown scene {name!r}")


def _camera(pl: Any, name: str) -> None:
    direction = np.array([0.45, 0.5, 1.0]) if name != "torus" else np.array([0.3, 1.0, 0.9])
    direction /= np.linalg.norm(direction)
    pl.camera.position = tuple(4.2 * direction)
    pl.camera.focal_point = (0.0, 0.0, 0.0)
    pl.camera.up = (0.0, 1.0, 0.0)
    pl.camera.view_angle = 30.0
    pl.renderer.ResetCameraClippingRange()


def _vtk_setup(pl: Any, actor: Any, material: Material, lights: Sequence[Light]) -> None:
    """VTK's own lighting equal to lightmodel's for white lights: the gallery's VTK equivalent, with Phong's
    interpolation."""
    from ..gallery.equivalent import add_vtk_lights, set_vtk_property, vtk_equivalent

    prop, vtk_lights, _ = vtk_equivalent(material, lights)
    set_vtk_property(actor.GetProperty(), prop)
    actor.GetProperty().SetInterpolationToPhong()
    add_vtk_lights(pl, vtk_lights)


# =========================================================================== measurement helpers
def _reset_peak_rss() -> bool:
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def _status_kb(field: str) -> int | None:
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def _peak_mb(fn: Callable[[], object]) -> float:
    """Peak extra memory of ``fn()`` in MB (see the module docstring)."""
    rss_ok = _reset_peak_rss()
    before = _status_kb("VmRSS")
    tracemalloc.start()
    try:
        fn()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    hwm = _status_kb("VmHWM") if rss_ok else None
    rss = (hwm - before) / 1024 if (hwm is not None and before is not None) else 0.0
    return max(peak / 1e6, rss * 1.048576)


def measure_point(name: str, size: int | None, shininess_list: Sequence[float], cfg: dict[str, Any],
                  tolerance: float, log: Callable[[str], object], cache: dict[Any, Any]) -> list[dict[str, Any]]:
    """All rows of one (scene, tessellation): every contender at every shininess."""
    import pyvista as pv

    from ... import lighting as lmlight
    from ...analytic import render_analytic
    from ...autoshade import choose_shading, predict_error
    from ...metrics import compare
    from ...reference import render_reference

    mesh, surf = scene_mesh(name, size)
    lights = scene_lights()
    w, h = cfg["window"]
    pl = pv.Plotter(off_screen=True, window_size=[w, h])
    pl.ren_win.SetMultiSamples(0)
    pl.disable_anti_aliasing()
    pl.set_background((0.08, 0.08, 0.1))
    _camera(pl, name)
    rows = []
    actors = {}
    mat0 = scene_material(shininess_list[0])
    for shading, backend in CONTENDERS:
        if (shading, backend) == ("phong", "numpy"):
            continue  # render_reference on the shader-phong actor
        a = pl.add_mesh(mesh, color="white", smooth_shading=shading != "flat", show_scalar_bar=False)
        if backend == "vtk":
            _vtk_setup(pl, a, mat0, lights)
        else:
            lmlight.apply(a, mat0, lights, shading=cast(Shading, shading), backend=cast(Backend, backend))
        actors[(shading, backend)] = a
    _camera(pl, name)

    def only(key: Any) -> None:
        for k, a in actors.items():
            a.SetVisibility(k == key)

    for ns in shininess_list:
        material = scene_material(ns)
        for (shading, backend), a in actors.items():
            if backend == "vtk":
                _vtk_setup(pl, a, material, lights)
            else:
                lmlight.apply(a, material, lights, shading=cast(Shading, shading), backend=cast(Backend, backend))
        # references and coverage
        only(("phong", "shader"))
        grab(pl)
        ref_img, ref_info = render_reference(pl, return_info=True)
        coverage = ref_info["mask"]
        if surf is not None:
            key = (name, float(ns), (w, h))
            if key not in cache:  # the camera and window are the same for every size of a scene
                cache[key] = render_analytic(pl, {actors[("phong", "shader")]: surf}, return_info=True)
            truth, tinfo = cache[key]
            tmask, ref_name = tinfo["mask"], "analytic"
        else:
            truth, tmask, ref_name = ref_img, coverage, "phong-per-fragment"
        both = coverage & tmask
        union = coverage | tmask
        mismatch = float(1 - both.sum() / max(1, union.sum()))
        # timing, interleaved
        keys = [k for k in actors if not (k[1] == "vtk" and ns > VTK_MAX_POWER)] + [("phong", "numpy"), "empty"]
        times: dict[Any, list[float]] = {k: [] for k in keys}

        def step(k: Any, material: Material = material) -> float:
            if k == "empty":
                only(None)
                return frame_ms(pl)
            if k == ("phong", "numpy"):
                only(("phong", "shader"))
                t0 = time.perf_counter()
                render_reference(pl)
                return 1000 * (time.perf_counter() - t0)
            only(k)
            if k[1] == "numpy":
                impl = lmlight.lighting_of(actors[k]).implementation
                t0 = time.perf_counter()
                impl.update(material, lights)
                return 1000 * (time.perf_counter() - t0)
            return frame_ms(pl)

        # warm-up (compiles every program) doubles as the peak-memory measurement
        peaks = {k: _peak_mb(functools.partial(step, k)) for k in keys}
        rounds = cfg["rounds"] if mesh.n_points < 200_000 else max(3, cfg["rounds"] - 2)
        for _ in range(rounds):
            for k in keys:
                times[k].append(step(k))
        empty = float(np.median(times["empty"]))
        pred = predict_error(mesh, material, lights)
        choice = choose_shading(mesh, material, lights, tolerance)
        for k in keys:
            if k == "empty":
                continue
            shading, backend = k
            peak = peaks[k]
            if k == ("phong", "numpy"):
                img = np.round(ref_img * 255).astype(np.uint8)
            else:
                only(k)
                img = grab(pl)
            c = compare(img, truth, both, return_image=True)
            ms = float(np.median(times[k]))
            frame = backend != "numpy"
            rows.append(dict(
                scene=name, shading=shading, backend=backend, vertices=int(mesh.n_points),
                triangles=int(mesh.n_cells), shininess=float(min(ns, VTK_MAX_POWER) if backend == "vtk" else ns),
                window=f"{w}x{h}", timed="frame" if frame else "evaluation", ms_per_frame=round(ms, 3),
                ms_empty_frame=round(empty, 3) if frame else "", ms_net=round(ms - empty, 3) if frame else "",
                peak_mb=round(peak, 2), de_mean=round(c["de_mean"], 4), de_p95=round(c["de_p95"], 4),
                de_p99=round(float(np.percentile(c["de"][both], 99)) if both.any() else float("nan"), 4),
                de_max=round(c["de_max"], 4), pixels=c["pixels"], coverage_mismatch=round(mismatch, 5),
                reference=ref_name, predicted_de=round(float(pred[shading]), 4) if backend != "vtk" else "",
                auto=bool(shading == choice and backend == "shader"),
            ))
        log(f"  {name:12s} {mesh.n_points:>8d} v  ns={ns:<6g} " + "  ".join(
            f"{r['shading'][0]}{r['backend'][0]}:{r['ms_per_frame']:.0f}ms/{r['de_p95']:.2f}" for r in rows
            if r["shininess"] == ns or r["backend"] == "vtk" and ns <= VTK_MAX_POWER and r["shininess"] == ns)
            + f"  auto={choice}")
    for a in actors.values():
        lmlight.remove(a)
    pl.close()
    return rows
