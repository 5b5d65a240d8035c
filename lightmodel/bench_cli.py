"""``lightmodel bench``: the speed/accuracy trade of shading modes and backends, measured.

Run ``lightmodel bench`` (or ``python -m lightmodel.bench_cli``) for the full
grid (under 20 minutes on 2 cores with Mesa llvmpipe) or ``--quick`` (every
shading × backend pair and the VTK row on fewer sizes: 1–2 minutes). Output
goes to ``build/bench/`` (``--out``): ``results.csv`` (one row per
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
    cost, see notes/measuring.md). Empty for NumPy rows.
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
The run ends with the property-based sweeps of ``tests/test_extremes.py``
(hypothesis; :func:`extremes_sweep`), whose cases tried and failed are in
``results.json`` under ``"extremes"`` and printed.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import json
import os
import sys
import time
import tracemalloc
from pathlib import Path

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import numpy as np

__all__ = [
    "main",
    "run",
    "COLUMNS",
    "scene_lights",
    "scene_material",
    "extremes_sweep",
    "check_shade_extremes",
    "check_render_agreement",
    "render_case",
    "pareto_front",
]

ROOT = Path(__file__).resolve().parents[1]

COLUMNS = [
    "scene", "shading", "backend", "vertices", "triangles", "shininess", "window", "timed", "ms_per_frame",
    "ms_empty_frame", "ms_net", "peak_mb", "de_mean", "de_p95", "de_p99", "de_max", "pixels", "coverage_mismatch",
    "reference", "predicted_de", "auto",
]

FULL = dict(sizes=(100, 1_000, 10_000, 100_000, 1_000_000), shininess=(1, 10, 100, 1000), window=(200, 200),
            rounds=5, scenes=("sphere", "torus", "superquadric", "airplane"), examples=25,
            large=500_000, large_shininess=(100, 1000))
QUICK = dict(sizes=(100, 2_000, 40_000), shininess=(10, 1000), window=(160, 160), rounds=3,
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
def scene_material(ns: float):
    """The benchmark's material: warm diffuse, white specular; sums stay below 1 (no clipping)."""
    from .scene import Material

    return Material(ambient=0.2, diffuse=(0.6, 0.45, 0.3), specular=0.35, shininess=float(ns))


def scene_lights():
    """An ambient light, a point light and a directional light, white."""
    from .scene import AmbientLight, DirectionalLight, PointLight

    return [AmbientLight(0.5), PointLight((4.0, 5.0, 6.0), intensity=0.6),
            DirectionalLight((1.0, -0.6, -1.0), intensity=0.4)]


def _surface_of(name):
    from .reference import Sphere, Superquadric, Torus

    return {"sphere": Sphere(1.0), "torus": Torus(1.0, 0.4), "superquadric": Superquadric((1, 1, 1), 0.5, 0.5)}.get(name)


def _scene_mesh(name, size):
    """(mesh, analytic surface or None)."""
    surf = _surface_of(name)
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


def _camera(pl, name):
    direction = np.array([0.45, 0.5, 1.0]) if name != "torus" else np.array([0.3, 1.0, 0.9])
    direction /= np.linalg.norm(direction)
    pl.camera.position = tuple(4.2 * direction)
    pl.camera.focal_point = (0.0, 0.0, 0.0)
    pl.camera.up = (0.0, 1.0, 0.0)
    pl.camera.view_angle = 30.0
    pl.renderer.ResetCameraClippingRange()


def _vtk_setup(pl, actor, material, lights):
    """VTK's own lighting equal to lightmodel's for white lights (see gallery.vtk_equivalent)."""
    import pyvista as pv

    from .scene import AmbientLight, DirectionalLight, PointLight

    la = sum(l.intensity * np.asarray(l.La) for l in lights)
    p = actor.GetProperty()
    p.SetAmbient(1.0), p.SetAmbientColor(*np.minimum(np.asarray(material.ka) * la, 1))
    p.SetDiffuse(1.0), p.SetDiffuseColor(*material.kd)
    p.SetSpecular(1.0), p.SetSpecularColor(*material.ks)
    p.SetSpecularPower(min(material.ns, VTK_MAX_POWER))
    p.SetInterpolationToPhong()
    pl.remove_all_lights()
    for l in lights:
        if isinstance(l, AmbientLight):
            continue
        if isinstance(l, PointLight):
            v = pv.Light(position=tuple(l.position), focal_point=tuple(np.asarray(l.position) - (0, 0, 1)),
                         color=l.Ld, intensity=l.intensity, positional=True, light_type="scene light")
            v.cone_angle = 90.0
            v.attenuation_values = (1.0, 0.0, 0.0)
        elif isinstance(l, DirectionalLight):
            v = pv.Light(position=tuple(-np.asarray(l.direction)), focal_point=(0, 0, 0), color=l.Ld,
                         intensity=l.intensity, light_type="scene light")
        pl.add_light(v)


# =========================================================================== measurement helpers
def _reset_peak_rss() -> bool:
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def _status_kb(field):
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def _peak_mb(fn) -> float:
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


def _frame(pl):
    win = pl.ren_win
    t0 = time.perf_counter()
    win.Render()
    win.WaitForCompletion()
    return 1000 * (time.perf_counter() - t0)


def _grab(pl):
    pl.ren_win.Render()
    from .reference import _read_window

    return _read_window(pl.ren_win)


def pareto_front(times, errors):
    """Indices of the points no other point beats in both time and error, by increasing time.

    Examples
    --------
    >>> pareto_front([1, 2, 3, 4], [5, 1, 2, 0.5])
    [0, 1, 3]
    """
    t = np.asarray(times, float)
    e = np.asarray(errors, float)
    order = np.lexsort((e, t))
    front, best = [], np.inf
    for i in order:
        if np.isfinite(e[i]) and np.isfinite(t[i]) and e[i] < best:
            front.append(int(i))
            best = e[i]
    return front


# =========================================================================== one grid point
def _measure_point(name, size, shininess_list, cfg, tolerance, log, cache):
    """All rows of one (scene, tessellation): every contender at every shininess."""
    import pyvista as pv

    from . import lighting as lmlight
    from .autoshade import choose_shading, predict_error
    from .reference import compare, render_analytic, render_reference

    mesh, surf = _scene_mesh(name, size)
    lights = scene_lights()
    w, h = cfg["window"]
    pl = pv.Plotter(off_screen=True, window_size=[w, h])
    pl.ren_win.SetMultiSamples(0)
    with contextlib.suppress(Exception):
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
            lmlight.apply(a, mat0, lights, shading=shading, backend=backend)
        actors[(shading, backend)] = a
    _camera(pl, name)

    def only(key):
        for k, a in actors.items():
            a.SetVisibility(k == key)

    for ns in shininess_list:
        material = scene_material(ns)
        for (shading, backend), a in actors.items():
            if backend == "vtk":
                _vtk_setup(pl, a, material, lights)
            else:
                lmlight.apply(a, material, lights, shading=shading, backend=backend)
        # references and coverage
        only(("phong", "shader"))
        _grab(pl)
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
        times = {k: [] for k in keys}

        def step(k):
            if k == "empty":
                only(None)
                return _frame(pl)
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
            return _frame(pl)

        # warm-up (compiles every program) doubles as the peak-memory measurement
        peaks = {k: _peak_mb(lambda: step(k)) for k in keys}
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
                img = _grab(pl)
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


# =========================================================================== property sweeps
def check_shade_extremes(points, normals, material, lights, eye=None, view_direction=None):
    """Properties of :func:`lightmodel.shade` on extreme input; returns a list of failures (empty: passed).

    * float64 and float32 results are finite and in [0, 1];
    * float32 agrees with float64 within :func:`lightmodel.tolerance.shade_f32_tolerance`
      at every point and channel: the bound rounding can explain there, from
      the conditioning of each light and view vector, the shininess, the
      coefficients and intensities (it admits the whole specular term where
      float32 may put N·L on the other side of 0, and the whole term of a
      light or eye exactly on the point).
    """
    from .model import shade
    from .tolerance import shade_f32_tolerance

    problems = []
    kw = {"eye": eye} if eye is not None else {"view_direction": view_direction}
    out64 = shade(np.asarray(points, np.float64), np.asarray(normals, np.float64), material, lights, **kw)
    out32 = shade(np.asarray(points, np.float32), np.asarray(normals, np.float32), material, lights, **kw)
    for name, out in (("float64", out64), ("float32", out32)):
        if not np.all(np.isfinite(out)):
            problems.append(f"{name}: non-finite output {out[~np.isfinite(out)][:3]}")
        elif out.min() < 0 or out.max() > 1:
            problems.append(f"{name}: output outside [0, 1]: {out.min()}..{out.max()}")
    if problems:
        return problems
    tol = shade_f32_tolerance(points, normals, material, lights, **kw)
    d = np.abs(out64 - out32.astype(np.float64))
    ratio = d / tol
    if ratio.max() > 1:
        i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        problems.append(f"float32 differs from float64 by {d[i, j]:.3g} > tolerance {tol[i, j]:.3g} "
                        f"at point {i}, channel {j}")
    return problems


def _transform(scale, angle, axis, offset):
    c, s = np.cos(angle), np.sin(angle)
    k = np.asarray(axis, float)
    k = k / np.linalg.norm(k)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    R = np.eye(3) + s * K + (1 - c) * K @ K
    M = np.eye(4)
    M[:3, :3] = R @ np.diag(scale)
    M[:3, 3] = offset
    return M


def render_case(case, window=64):
    """A small sphere scene for the cross-backend sweeps.

    ``case``: dict with ``scale`` (3 signed numbers: mirrored when their
    product is negative, near-singular when one is tiny against the others),
    ``angle`` and ``axis`` (rotation), ``offset`` (translation, up to ±1e8),
    ``ns`` (shininess), ``light`` (``"grazing"``, ``"surface"``: a point light
    exactly on a vertex, or ``"far"``), ``parallel`` (camera projection).

    Returns ``(plotter, mesh, M, material, lights)`` with the camera fitted to
    the transformed sphere; the caller adds actors and closes the plotter.
    """
    import pyvista as pv

    from .reference import Sphere
    from .scene import AmbientLight, DirectionalLight, Material, PointLight

    mesh = Sphere(1.0).mesh(400)
    sc = np.abs(np.asarray(case["scale"], float))
    if sc.min() < 1e-2 * sc.max():
        # A closed surface squashed this thin has two layers closer than the depth buffer resolves: which one
        # shows is decided by depth rounding and draw order, not lighting. Keep one layer (a hemisphere).
        axis = np.eye(3)[int(np.argmin(sc))]
        keep = mesh.points @ axis >= -1e-9
        mesh = mesh.extract_points(keep, adjacent_cells=False).extract_surface(algorithm="dataset_surface")
        mesh.point_data.active_normals_name = "Normals"
        mesh.GetPointData().SetActiveScalars(None)
    M = _transform(case["scale"], case["angle"], case["axis"], case["offset"])
    wp = mesh.points @ M[:3, :3].T + M[:3, 3]
    center = M[:3, 3].copy()
    radius = float(np.abs(np.asarray(case["scale"])).max())
    view = np.array([0.3, 0.4, 1.0]) / np.linalg.norm([0.3, 0.4, 1.0])
    if case["light"] == "grazing":
        # directional light perpendicular to the viewing direction: N·L crosses 0 on the visible silhouette band
        lights = [DirectionalLight(tuple(-np.cross(view, [0.0, 1.0, 0.0])), intensity=0.5)]
    elif case["light"] == "surface":
        lights = [PointLight(tuple(wp[int(np.argmax(wp @ view))]), intensity=0.5)]
    else:
        lights = [PointLight(tuple(center + radius * np.array([3.0, 4.0, 5.0])), intensity=0.5)]
    lights = [AmbientLight(1.0)] + lights + [DirectionalLight((-0.2, -0.3, -1.0), intensity=0.5)]
    # ka·La + kd·ΣLd + ks·ΣLs ≤ 1: no clipping, so per-vertex clamping (NumPy) equals per-fragment clamping (GLSL)
    material = Material(ambient=0.1, diffuse=(0.5, 0.4, 0.3), specular=0.4, shininess=case["ns"])
    pl = pv.Plotter(off_screen=True, window_size=[window, window])
    pl.ren_win.SetMultiSamples(0)
    pl.set_background((0.0, 0.0, 0.0))
    pl.camera.position = tuple(center + 4.5 * radius * view)
    pl.camera.focal_point = tuple(center)
    pl.camera.up = (0.0, 1.0, 0.0)
    if case.get("parallel"):
        pl.camera.parallel_projection = True
        pl.camera.parallel_scale = 1.3 * radius
    return pl, mesh, M, material, lights


def on_cutoff(case) -> bool:
    """Whether a case sits on the specular cut-off over an area: a flattened (near-singular) surface with a
    light in its plane has N·L = 0 at every point, so float32 rounding alone decides at every pixel whether
    that light's specular term ``ks·Ls·I·max(V·R, 0)^ns`` (R = −L there) is on. With a point light on one of
    its vertices (``"surface"``) V·R = −V·L takes any value, so the jump is visible at any ns; with the
    ``"grazing"`` light, perpendicular to the view, V·R ≈ 0 and the jump is visible for ns < 1 only
    (``test_cutoff_case_is_float32_rounding``). Such cases are excluded from the cross-backend sweeps
    (hypothesis ``assume``; counted as skipped in the bench).

    A point light on a vertex of a surface that is not flattened is not excluded: it is singular at that
    vertex only (its neighbours see the light at N·L ≈ −0.1, well off the cut-off), whose pixels
    :func:`singular_pixels` takes out of the Gouraud comparison."""
    sc = np.abs(np.asarray(case["scale"], float))
    flat = sc.min() < 1e-2 * sc.max()
    return bool(flat and (case["light"] == "surface" or (case["light"] == "grazing" and case["ns"] < 1)))


def needle(case) -> bool:
    """Whether a case collapses the sphere onto a line (two axes under 1e-2 of the largest).

    Its triangles are then slivers (aspect down to 1e-6) covering a few pixels at most. The GPU computes
    their barycentric coordinates in float32 with a relative error of about u/aspect (6e-2 at 1e-6), while
    :func:`render_reference` intersects each pixel's ray with the triangle in float64, so interpolated
    normals, hence per-fragment colours, differ by rounding alone (3 levels on the one pixel of
    ``scale=(1e-8, 1e-14, 1e-14)``). Excluded from the per-fragment comparison only; the Gouraud one
    interpolates colours with the same rasteriser on both sides and keeps them."""
    sc = np.sort(np.abs(np.asarray(case["scale"], float)))
    return bool(sc[1] < 1e-2 * sc[2])


#: |N·L| (float64) below which the shader's float32 (normal matrix, normals, light vectors: a few u each,
#: times the conditioning of a flattened normal matrix) may put a vertex on the other side of the cut-off.
CUTOFF_NDL = 1e-5


def singular_pixels(pl, mesh, M, lights, shape, material=None):
    """Pixels whose Gouraud colour depends on a vertex at a discontinuity of the model, where rounding
    alone decides its colour. Two kinds of vertex:

    * a vertex exactly at a point light: L = unit(P_light − P) is undefined there. The model (and the
      NumPy backend, in float64) takes L = 0, no diffuse or specular term, while the shader's float32
      P_light − P is rounding noise of about u·|P_view| (the two sides of the subtraction come from the
      CPU in float64 and from the GPU's MCVCMatrix in float32), whose direction, hence N·L and the vertex
      colour, rounding decides: up to kd·Ld·I + ks·Ls·I apart. Moving the light 1e-3 of the radius off
      the vertex brings every pixel back within 1 level (``test_light_on_a_vertex_is_singular_there_only``).
    * a vertex on the specular cut-off, |N·L| < :data:`CUTOFF_NDL` in float64 (the poles of the sphere
      under the ``"grazing"`` light, N·L = 2e-17): the specular term of that light, up to ks·Ls·I (all
      of it at ns = 0), is on or off as float32 rounds N·L. Only where ks·Ls·I reaches 1/255.

    Per-vertex shading spreads such a vertex's colour over its triangles (about 1 % of a 64×64 view of
    the 400-vertex sphere). Returns a boolean (H, W) mask of the pixels those triangles cover (dilated by
    one pixel), empty when no vertex is at a discontinuity.
    """
    from matplotlib.path import Path as MPath

    from .scene import DirectionalLight, PointLight
    from .transforms import normal_matrix

    h, w = shape
    mask = np.zeros((h, w), bool)
    wp = np.asarray(mesh.points, float) @ M[:3, :3].T + M[:3, 3]
    flagged = np.zeros(len(wp), bool)
    normals = mesh.point_data.get("Normals")
    N = None
    if normals is not None:
        N = np.asarray(normals, float) @ normal_matrix(M).T
        n = np.linalg.norm(N, axis=1, keepdims=True)
        N = np.divide(N, n, out=np.zeros_like(N), where=n > 0)
    cam = pl.camera
    if cam.parallel_projection:
        V_all = -np.asarray(cam.direction, float)
    else:
        V_all = np.asarray(cam.position, float) - wp
        V_all /= np.maximum(np.linalg.norm(V_all, axis=1, keepdims=True), 1e-300)
    for light in lights:
        if isinstance(light, PointLight):
            D = np.asarray(light.position, float) - wp
            flagged |= np.all(D == 0, axis=1)
        elif isinstance(light, DirectionalLight):
            D = np.broadcast_to(-np.asarray(light.direction, float), wp.shape)
        else:
            continue
        if N is None:
            continue
        dl = np.linalg.norm(D, axis=1)
        L = D / np.where(dl > 0, dl, 1)[:, None]
        ndl = np.einsum("ij,ij->i", N, L)
        near = (np.abs(ndl) < CUTOFF_NDL) & (dl > 0)
        if not near.any():
            continue
        # the jump: ks·Ls·I·max(V·R, 0)^ns (0^0 = 1), in levels of 255
        R = 2 * ndl[:, None] * N - L
        V = V_all[near] if V_all.ndim == 2 else V_all[None]
        vr = np.maximum(np.einsum("ij,ij->i", np.broadcast_to(V, R[near].shape), R[near]), 0)
        ks = np.max(np.asarray(material.ks) * np.asarray(light.Ls)) if material is not None else 1.0
        ns = material.ns if material is not None else 0.0
        jump = 255 * light.intensity * ks * (np.ones_like(vr) if ns == 0 else vr**ns)
        idx = np.flatnonzero(near)
        flagged[idx[jump >= 1]] = True
    on = np.flatnonzero(flagged)
    if not len(on):
        return mask
    tri_mesh = mesh if mesh.is_all_triangles else mesh.triangulate()
    faces = tri_mesh.faces.reshape(-1, 4)[:, 1:]
    ren = pl.renderer
    cols, rows = np.meshgrid(np.arange(w), np.arange(h))
    centres = np.c_[cols.ravel(), rows.ravel()]
    for tri in faces[np.isin(faces, on).any(axis=1)]:
        xy = []
        for p in wp[tri]:
            ren.SetWorldPoint(*p, 1.0)
            ren.WorldToDisplay()
            x, y, _ = ren.GetDisplayPoint()
            xy.append((x, h - 1 - y))  # image rows run top to bottom
        mask |= MPath(xy).contains_points(centres, radius=1e-9).reshape(h, w)
    if mask.any():  # one pixel of margin: pixel centres against rasterisation rules
        m = mask.copy()
        m[1:] |= mask[:-1]
        m[:-1] |= mask[1:]
        m[:, 1:] |= mask[:, :-1]
        m[:, :-1] |= mask[:, 1:]
        mask = m
    return mask


def check_render_agreement(case, mode, window=64):
    """Shader against NumPy on one case: ``mode="gouraud"`` compares the per-vertex shader with the NumPy
    backend's per-point colours; ``mode="phong"`` the per-fragment shader with :func:`render_reference`.

    Passes when every NumPy value is finite and in [0, 1] and at least
    :data:`RENDER_FRACTION` of the pixels either covers are within
    :data:`RENDER_TOL` levels of 255 in every channel. Returns
    ``(failures, stats)``.
    """
    import vtk

    from . import lighting as lmlight
    from .metrics import covered_mask
    from .reference import render_reference

    pl, mesh, M, material, lights = render_case(case, window)
    problems, stats = [], {}
    try:
        vm = vtk.vtkMatrix4x4()
        for i in range(4):
            for j in range(4):
                vm.SetElement(i, j, M[i, j])
        a = pl.add_mesh(mesh, color="white", smooth_shading=True)
        a.SetUserMatrix(vm)
        pl.renderer.ResetCameraClippingRange()
        lit = lmlight.apply(a, material, lights, shading=mode, backend="shader")
        if lit.backend != "shader":
            problems.append(f"shader backend unavailable (got {lit.backend})")
            return problems, stats
        shader_img = _grab(pl)
        if mode == "phong":
            ref = render_reference(pl)
            if not (np.all(np.isfinite(ref)) and ref.min() >= 0 and ref.max() <= 1):
                problems.append("render_reference: values not finite or outside [0, 1]")
            other = np.round(ref * 255).astype(np.uint8)
        else:
            b = pl.add_mesh(mesh, color="white", smooth_shading=True)
            b.SetUserMatrix(vm)
            lmlight.apply(b, material, lights, shading="gouraud", backend="numpy")
            a.SetVisibility(False)
            other = _grab(pl)
            lmlight.remove(b)
        lmlight.remove(a)
        mask = covered_mask(shader_img, other, background=np.zeros(3, np.uint8))
        d = np.abs(shader_img.astype(int) - other.astype(int)).max(axis=-1)
        singular = np.zeros_like(mask)
        if mode == "gouraud":
            singular = singular_pixels(pl, mesh, M, lights, mask.shape, material) & mask
            mask &= ~singular
        n = int(mask.sum())
        within = float((d[mask] <= RENDER_TOL).mean()) if n else 1.0
        stats = {"pixels": n, "within": within, "max_diff": int(d[mask].max()) if n else 0,
                 "singular_pixels": int(singular.sum()),
                 "singular_max_diff": int(d[singular].max()) if singular.any() else 0}
        if n and within < RENDER_FRACTION:
            problems.append(f"{mode}: only {within:.4f} of {n} pixels within {RENDER_TOL}/255 "
                            f"(max {stats['max_diff']})")
    finally:
        pl.close()
    return problems, stats


from .tolerance import RENDER_FRACTION, RENDER_TOL  # noqa: E402  (documented there)


def _strategies():
    from hypothesis import strategies as st

    ns = st.one_of(st.sampled_from([0.0, 1e-3, 0.5, 1.0, 128.0, 1e3, 1e4, 1e6]),
                   st.floats(0, 1e6, allow_nan=False, allow_infinity=False))
    mag = st.sampled_from([1e-8, 1e-4, 1.0, 1e3])
    sign = st.sampled_from([1.0, -1.0])
    squash = st.sampled_from([1.0, 1.0, 0.3, 1e-6])

    @st.composite
    def case(draw):
        s = draw(mag)
        scale = [s * draw(sign) * draw(squash) for _ in range(3)]
        scale[0] = s * draw(sign)  # at least one axis at full size
        offset_mag = draw(st.sampled_from([0.0, 1.0, 1e3, 1e6])) * s
        if s >= 1:
            offset_mag = draw(st.sampled_from([0.0, 10.0, 1e4, 1e8]))
        direction = draw(st.sampled_from([(1, 0, 0), (0.6, -0.8, 0), (0.3, 0.5, -0.81)]))
        return dict(scale=tuple(scale), angle=draw(st.floats(0, 2 * np.pi)),
                    axis=draw(st.sampled_from([(0, 0, 1), (1, 1, 0), (0.2, -0.5, 0.8)])),
                    offset=tuple(offset_mag * np.asarray(direction, float)), ns=draw(ns),
                    light=draw(st.sampled_from(["far", "grazing", "surface"])),
                    parallel=draw(st.booleans()))

    return {"ns": ns, "case": case()}


def extremes_sweep(examples=25, render_examples=None, log=print):
    """Run the property sweeps with hypothesis and count cases: ``{name: {"tried", "failed", "first_failure"}}``.

    Every example is run to the end (a failing one is counted, not raised),
    so ``tried`` is the number of cases hypothesis generated.
    """
    try:
        from hypothesis import HealthCheck, given, settings
        from hypothesis import strategies as st
    except ImportError:  # pragma: no cover - hypothesis is a test dependency
        return {"error": "hypothesis is not installed"}
    from .scene import AmbientLight, DirectionalLight, Material, PointLight

    strat = _strategies()
    render_examples = max(1, examples // 3) if render_examples is None else render_examples
    results = {}

    def record(name, problems, case):
        r = results.setdefault(name, {"tried": 0, "failed": 0, "first_failure": None})
        r["tried"] += 1
        if problems:
            r["failed"] += 1
            if r["first_failure"] is None:
                r["first_failure"] = {"case": repr(case), "problems": problems}

    cfg = settings(max_examples=examples, deadline=None, database=None, derandomize=True,
                   suppress_health_check=list(HealthCheck))

    @cfg
    @given(ns=strat["ns"], coord=st.sampled_from([0.0, 1.0, 1e4, 1e8, -1e8]), scale=st.sampled_from([1e-8, 1e-3, 1.0]),
           grazing=st.floats(-1e-3, 1e-3), seed=st.integers(0, 2**31 - 1))
    def shade_sweep(ns, coord, scale, grazing, seed):
        rng = np.random.default_rng(seed)
        n = 64
        base = np.array([coord, -coord / 2, coord / 3])
        P = base + scale * rng.normal(size=(n, 3))
        N = rng.normal(size=(n, 3))
        N[:4] = 0.0  # zero normals
        N[4:8] *= 1e-30  # tiny (degenerate) normals
        N[8:12] *= 1e30
        light_dir = np.array([0.0, 0.0, -1.0])
        N[12:20] = np.array([1.0, 0.0, grazing])  # grazing: N·L = -grazing
        lights = [AmbientLight(0.3), DirectionalLight(tuple(light_dir), intensity=0.7),
                  PointLight(tuple(P[20]), intensity=0.5),  # a light on the surface point 20
                  PointLight(tuple(base + scale * np.array([2.0, 3.0, 4.0])), intensity=0.5)]
        eye = P[21].copy()  # the eye on the surface point 21
        m = Material(ambient=0.2, diffuse=0.7, specular=0.8, shininess=ns)
        case = dict(ns=ns, coord=coord, scale=scale, grazing=grazing, seed=seed)
        record("shade: finite, in [0,1], float32 ~ float64", check_shade_extremes(P, N, m, lights, eye=eye), case)
        record("shade (viewer at infinity)", check_shade_extremes(P, N, m, lights, view_direction=(0.0, 0.3, -1.0)),
               case)

    rcfg = settings(max_examples=render_examples, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))

    @rcfg
    @given(case=strat["case"])
    def render_sweep(case):
        if on_cutoff(case):
            results.setdefault("skipped (on the specular cut-off, see on_cutoff)", {"cases": 0})["cases"] += 1
            return
        for mode in ("gouraud", "phong"):
            if mode == "phong" and needle(case):
                results.setdefault("skipped phong (collapsed to a line, see needle)", {"cases": 0})["cases"] += 1
                continue
            problems, _ = check_render_agreement(case, mode)
            record(f"shader {mode} vs NumPy {'per-point' if mode == 'gouraud' else 'render_reference'}",
                   problems, case)

    t0 = time.perf_counter()
    shade_sweep()
    try:
        render_sweep()
    except Exception as exc:  # noqa: BLE001 - no OpenGL: report, do not crash the bench
        results["render sweeps"] = {"error": f"{type(exc).__name__}: {exc}"}
    for name, r in results.items():
        if "cases" in r:
            log(f"  {name}: {r['cases']} cases")
        elif "tried" in r:
            log(f"  {name}: {r['tried']} cases tried, {r['failed']} failed"
                + (f"; first: {r['first_failure']['problems'][0]}" if r["failed"] else ""))
        else:
            log(f"  {name}: {r['error']}")
    results["seconds"] = round(time.perf_counter() - t0, 1)
    return results


# =========================================================================== plot
def plot(rows, path: Path, tolerance: float):
    """pareto.png: (a) time against error with the Pareto front and the automatic choices;
    (b) error against tessellation per shading and shininess (the expected shape)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"flat": "tab:orange", "gouraud": "tab:blue", "phong": "tab:green"}
    markers = {"shader": "o", "numpy": "s", "vtk": "^"}
    fig, axes = plt.subplots(1, 2, figsize=(13, 6.0))
    ax = axes[0]
    rs = [r for r in rows if r["reference"] == "analytic"] or rows
    t = np.array([float(r["ms_per_frame"]) for r in rs])
    e = np.array([max(float(r["de_max"]), 1e-3) for r in rs])
    for (shading, backend) in CONTENDERS:
        sel = [i for i, r in enumerate(rs) if r["shading"] == shading and r["backend"] == backend]
        if sel:
            ax.scatter(t[sel], e[sel], c=colours[shading], marker=markers[backend], s=18, alpha=0.65,
                       label=f"{shading} / {backend}")
    front = pareto_front(t, e)
    ax.step(t[front], e[front], where="post", color="k", lw=1.4, zorder=5, label="Pareto front")
    ax.scatter(t[front], e[front], marker="D", facecolors="none", edgecolors="k", s=28, lw=0.9, zorder=5)
    auto = [i for i, r in enumerate(rs) if r["auto"] in (True, "True")]
    ax.scatter(t[auto], e[auto], facecolors="none", edgecolors="red", s=70, lw=1.2,
               label=f"shading='auto' (tol. ΔE {tolerance:g})")
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("ms per frame (shader, vtk) or per evaluation (numpy)")
    ax.set_ylabel("ΔE2000, max over pixels both cover, vs analytic surface")
    ax.set_title("Speed against accuracy (all scenes, sizes, shininess)")
    ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=4)  # below: hides no point
    ax.grid(True, which="both", alpha=0.25)
    ax = axes[1]
    shader = [r for r in rs if r["backend"] == "shader" and r["scene"] == rs[0]["scene"]]
    styles = {1.0: ":", 10.0: "-.", 100.0: "--", 1000.0: "-"}
    for shading in ("flat", "gouraud", "phong"):
        for ns in sorted({float(r["shininess"]) for r in shader}):
            pts = sorted((int(r["vertices"]), max(float(r["de_max"]), 1e-3)) for r in shader
                         if r["shading"] == shading and float(r["shininess"]) == ns)
            if pts:
                x, y = zip(*pts)
                ax.plot(x, y, styles.get(ns, "-"), color=colours[shading], marker=".",
                        label=f"{shading}, ns={ns:g}")
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("vertices")
    ax.set_ylabel("ΔE2000, max")
    ax.set_title(f"Error against tessellation ({rs[0]['scene']}, shader backend)")
    ax.legend(fontsize=6.5, ncol=3)
    ax.grid(True, which="both", alpha=0.25)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# =========================================================================== summary
def shape_summary(rows):
    """Checks of the expected shape, as numbers: per scene (shader backend, analytic reference)."""
    out = {}
    shader = [r for r in rows if r["backend"] == "shader" and r["reference"] == "analytic"]
    for scene in sorted({r["scene"] for r in shader}):
        rs = [r for r in shader if r["scene"] == scene]
        sizes = sorted({r["vertices"] for r in rs})
        nss = sorted({r["shininess"] for r in rs})

        def get(shading, v, ns, key="de_p95"):
            for r in rs:
                if r["shading"] == shading and r["vertices"] == v and r["shininess"] == ns:
                    return float(r[key])
            return float("nan")

        def measured(ns):  # sizes measured at this shininess (the largest meshes run fewer shininess values)
            return [v for v in sizes if np.isfinite(get("gouraud", v, ns))]

        g_falls = [get("gouraud", measured(ns)[-1], ns, "de_max") <= get("gouraud", measured(ns)[0], ns, "de_max")
                   for ns in nss]
        pair = [v for v in sizes if np.isfinite(get("gouraud", v, nss[-1])) and np.isfinite(get("gouraud", v, nss[0]))]
        g_rises = [get("gouraud", v, nss[-1], "de_max") >= get("gouraud", v, nss[0], "de_max") for v in pair]
        p_lower = [get("phong", v, ns, "de_max") <= get("gouraud", v, ns, "de_max") + 0.05
                   for ns in nss for v in measured(ns)]
        table = {f"{shading}": {f"ns={ns:g}": [round(get(shading, v, ns, "de_max"), 2) for v in sizes] for ns in nss}
                 for shading in ("flat", "gouraud", "phong")}
        cost = [get("phong", v, ns, "ms_per_frame") / max(1e-9, get("gouraud", v, ns, "ms_per_frame"))
                for ns in nss for v in measured(ns)]
        out[scene] = {
            "gouraud_error_falls_with_tessellation": f"{sum(g_falls)}/{len(g_falls)} shininess values",
            "gouraud_error_rises_with_shininess": f"{sum(g_rises)}/{len(g_rises)} sizes",
            "phong_error_at_most_gouraud": f"{sum(p_lower)}/{len(p_lower)} (size, shininess) points",
            "phong_over_gouraud_frame_time_median": round(float(np.median(cost)), 3),
            "vertices": sizes,
            "de_max_by_shading_and_shininess": table,
        }
    return out


def auto_summary(rows, tolerance):
    """How the automatic choice fared against the measured errors (shader backend, analytic reference)."""
    groups = {}
    for r in rows:
        if r["backend"] == "shader" and r["reference"] == "analytic":
            groups.setdefault((r["scene"], r["vertices"], r["shininess"]), {})[r["shading"]] = r
    met = cheaper = n = 0
    for g in groups.values():
        chosen = [s for s, r in g.items() if r["auto"]]
        if not chosen:
            continue
        n += 1
        c = chosen[0]
        met += float(g[c]["de_max"]) <= tolerance or c == "phong"
        order = ["flat", "gouraud", "phong"]
        cheaper += any(float(g[s]["de_max"]) <= tolerance for s in order[:order.index(c)] if s in g)
    return {"points": n, "choice_within_tolerance_or_phong": met, "a_cheaper_mode_was_within_tolerance": cheaper,
            "tolerance_de_max": tolerance}


# =========================================================================== main
def run(out: Path, *, quick=False, sizes=None, shininess=None, scenes=None, window=None, rounds=None,
        examples=None, tolerance=1.0, log=print):
    """Run the benchmark and write results.csv, results.json and pareto.png into ``out``; returns the JSON dict."""
    cfg = dict(QUICK if quick else FULL)
    for k, v in dict(sizes=sizes, shininess=shininess, scenes=scenes, window=window, rounds=rounds,
                     examples=examples).items():
        if v is not None:
            cfg[k] = tuple(v) if isinstance(v, (list, tuple)) else v
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows = []
    cache = {}
    log(f"lightmodel bench: scenes {cfg['scenes']}, sizes {cfg['sizes']}, shininess {cfg['shininess']}"
        + (f" (from {cfg['large']} vertices: {cfg['large_shininess']})" if cfg.get("large") else "")
        + f", window {cfg['window']}, {cfg['rounds']} interleaved rounds")
    for name in cfg["scenes"]:
        sizes_here = cfg["sizes"] if _surface_of(name) is not None else (None,)
        for size in sizes_here:
            nss = cfg["shininess"]
            if cfg.get("large") and cfg.get("large_shininess") and size is not None and size >= cfg["large"]:
                nss = tuple(ns for ns in nss if ns in cfg["large_shininess"]) or nss
            rows += _measure_point(name, size, nss, cfg, tolerance, log, cache)
    grid_s = time.perf_counter() - t0
    log("property sweeps (hypothesis):")
    extremes = extremes_sweep(cfg["examples"], log=log) if cfg["examples"] else {}
    with open(out / "results.csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=COLUMNS)
        wr.writeheader()
        for r in rows:
            wr.writerow(r)
    result = {
        "settings": {k: list(v) if isinstance(v, tuple) else v for k, v in cfg.items()} | {
            "quick": quick, "tolerance": tolerance},
        "columns": COLUMNS,
        "rows": rows,
        "shape": shape_summary(rows),
        "auto": auto_summary(rows, tolerance),
        "extremes": extremes,
        "seconds": {"grid": round(grid_s, 1), "total": None},
    }
    plot(rows, out / "pareto.png", tolerance)
    result["seconds"]["total"] = round(time.perf_counter() - t0, 1)
    (out / "results.json").write_text(json.dumps(result, indent=1, default=str), encoding="utf-8")
    log(f"shape: {json.dumps(result['shape'], indent=1)}")
    log(f"auto: {result['auto']}")
    total = result["seconds"]["total"]
    log(f"wrote {out / 'results.csv'} ({len(rows)} rows), results.json, pareto.png")
    log(f"elapsed: {total:.1f} s ({int(total // 60)} min {total % 60:.0f} s; grid {grid_s:.1f} s, "
        f"property sweeps {extremes.get('seconds', 0) if isinstance(extremes, dict) else 0} s)")
    return result


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="lightmodel bench", description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="fewer sizes and scenes (1-2 minutes)")
    p.add_argument("--out", default=str(ROOT / "build" / "bench"), help="output folder (default build/bench)")
    p.add_argument("--sizes", type=float, nargs="+", help="target vertex counts")
    p.add_argument("--shininess", type=float, nargs="+")
    p.add_argument("--scenes", nargs="+", choices=["sphere", "torus", "superquadric", "airplane"])
    p.add_argument("--window", type=int, nargs=2, metavar=("W", "H"))
    p.add_argument("--rounds", type=int, help="interleaved timing rounds (median over them)")
    p.add_argument("--examples", type=int, help="hypothesis examples per property sweep (0: skip)")
    p.add_argument("--tolerance", type=float, default=1.0, help="ΔE tolerance of shading='auto' (default 1)")
    a = p.parse_args(argv)
    run(Path(a.out), quick=a.quick, sizes=None if a.sizes is None else [int(s) for s in a.sizes],
        shininess=a.shininess, scenes=a.scenes, window=a.window, rounds=a.rounds, examples=a.examples,
        tolerance=a.tolerance)
    return 0


if __name__ == "__main__":
    sys.exit(main())
