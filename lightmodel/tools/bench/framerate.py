"""Frame-rate benchmark of the shader backend beside VTK's built-in lighting.

Run ``python -m lightmodel.tools.bench.framerate`` (full grid, bounded: about 10-15
minutes on 2 cores with llvmpipe) or ``--quick`` (under 2 minutes). Not a
test: nothing here asserts a time.

Method
------
* One render window per (mesh size, window size). Every contender is its own
  actor of the same mesh in that window; only one is visible at a time, so
  all programs are compiled before timing starts and nothing is rebuilt.
  The contenders: ``empty`` (nothing visible), ``vtk`` (VTK's Phong with the
  same number of directional lights), ``vtk-again`` (a second VTK actor: the
  ratio an identical program measures, which shows the method's resolution),
  ``phong``, ``gouraud`` (both with the lights given as lightmodel lights),
  ``dropin`` (plain ``lm.apply(actor)`` on the actor pyvista drew: VTK's
  colours and the renderer's lights, followed on every render) and, where
  asked, ``phong-diffuse`` (ks = 0), ``phong-unrolled`` (lights written out
  instead of the default fixed-count loops) and ``phong-moving`` (a light
  moved every frame through ``update``). lightmodel's per-render Python runs
  for the visible actor only (a hidden actor's observers return at once), so
  each contender's frame holds its own Python and no other's.
* A row with shadows on (``pl.enable_shadows()``, 1 light) per mesh size and
  window: ``vtk`` against ``dropin`` (lights given to ``apply`` cast no
  shadows, so ``phong`` and ``gouraud`` are not in it); the empty frame runs the
  shadow pass too.
* Rounds (``--runs``: 21, or 41 with ``--quick``): each round visits every
  contender once, in an order drawn anew per round; a visit shows the
  contender, draws one untimed frame (the first after a switch binds another
  program) and then ``--frames`` timed frames (default 1), each followed by
  ``glFinish`` (``WaitForCompletion``). A round is short (tens of ms on small
  meshes), so every contender of a round meets the same machine.
* Clock: by default llvmpipe rasterises in the calling thread
  (``LP_NUM_THREADS=0``, set before the first context) and the process's CPU
  time is measured; ``--wall`` uses wall time and llvmpipe's own threads
  instead. Multisampling is off (``--msaa N`` to change): pyvista's default of
  8 samples multiplies the rasteriser's cost on llvmpipe for both contenders
  alike. Why rounds this short: on the shared 2-core VM the same frame's CPU
  time switches between two levels (e.g. 7 and 12 ms) in spells of about
  0.2-0.6 s (the thread's CPU time and wall time alike: the host, not the
  process). Blocks of 1 + 3 frames per contender and 7 runs left ratios of
  identical programs 0.93-1.03 and moved a grid point's median by up to 0.08
  between two runs of the bench; with these rounds ``vtk-again`` measures
  1.00 with an interval of about ±0.01 (1e3 vertices, 800x600, 150 rounds).
* Shading cost = frame time − the empty-scene frame time of the same round.
  For each contender the ratio cost / cost(vtk) is formed per round; the report
  gives the median over the rounds and a bootstrap 95 % interval of that
  median (resampling rounds, 2000 resamples).
* Recompile cost at a structural transition: the time of the first frame
  after an ``update`` that changes the variant (a new program is compiled:
  VTK caches programs by source, so each transition goes to a source not seen
  before), minus a steady frame.
* Compilations over 100 frames with a moving light are counted with the
  backend's program counter.

Output: a table on stdout and, with ``--json PATH``, every number.

Measured (2026-12-13, 2-core VM, Mesa llvmpipe, VTK 9.7.2; full grid,
685 s; CPU time; sphere covering 98k px at 800x600 and 319k px at 1920x1080;
directional lights; ratio = shading cost / VTK's, median [95 % CI])
------------------------------------------------------------------------------
* Phong vs VTK: 0.99-1.03 at every grid point (1e3-1e6 vertices, 1-8 lights,
  both windows); every interval inside [0.94, 1.07].
* Gouraud vs VTK: 0.31-0.96 while vertices <= covered pixels (cheaper the
  more lights: 8 lights at 1e3 vertices 0.31-0.36); at 1e6 vertices 1.09-1.26
  at 800x600 (10x more vertices than pixels) and 0.97-1.02 at 1920x1080 (3x).
  Crossover: per-vertex lighting evaluates every vertex, both sides, front-
  and back-facing (half the sphere is culled only after the vertex shader),
  where per-fragment lighting evaluates each covered pixel once; Gouraud's
  lighting work is ~2·V·(per-light cost) against ~P·(per-light cost), so it
  overtakes Phong/VTK once V exceeds roughly 1-3 P (measured: even at
  V ≈ 3P, costlier at V ≈ 10P).
* Diffuse-only Phong (no specular code) vs full VTK: 0.60-0.87.
* Unrolled vs the default fixed-count loop: 1.01-1.06 against 1.01-1.03.
* A light moved every frame through ``update``: 1.01-1.07 on meshes of 1e4
  vertices and more, 1.13 at 1e3 vertices (Python per frame: building the new
  light and ``update``, 0.7 ms then; after making ``update`` a single
  plain-Python pass, 0.19 ms, re-measured at 1e3 vertices / 8 lights: moving
  1.05 [1.04, 1.07] against static 1.01 [1.00, 1.02]); 1 program compiled
  over 100 frames.
* Re-measured 2026-12-19 (``--quick``, the same VM shared with ~6 other jobs, load 8-12 on 2 cores,
  so intervals are wide; before = f159166, after = the pow specular form, one evaluation per light in
  Gouraud; two back-to-back pairs): Phong 1e3 vertices / 8 lights 1.18 and 1.06 before, 1.06 and 1.02
  after; ``dropin`` 1.02-1.16 both before and after. Instruction counts (callgrind, which the load
  does not move; ``lightmodel.tools.bench.terms``' contenders, 10k vertices, 300x300): Phong 1.026 →
  1.018 of VTK's cost at 8 lights, 1.009 → 1.007 at 1; ``dropin`` 1.058 → 1.047 and 1.053 → 1.047;
  Gouraud 0.708 → 0.675 and 0.938 → 0.937. Gouraud at 1e6 vertices, 800x600 (10 vertices per
  covered pixel; timed, one pair): 1.17 → 0.98 at 1 light, 1.47 → 1.22 at 8 lights.
* Re-measured 2026-12-20 with the rounds method above (full grid, 21 rounds; ``vtk-again`` median
  1.000, its intervals mostly within ±0.02; medians / maxima over the 32 points without shadows):
  before (9e95958, this file copied in; there every contender's per-frame Python ran in every
  frame and was subtracted with the empty frame) Phong 1.030 / 1.06, drop-in 1.033 / 1.10, Gouraud
  max 1.17; after (VTK's normal taken as VTK normalised it, the drop-in's per-frame reads keyed on
  VTK's modification times, one observer a frame; two runs, the second on a noisier host: its
  ``vtk-again`` reached 1.12) Phong 1.005 and 1.002 / 1.03 and 1.05, drop-in 1.015 / 1.07 and
  1.06, Gouraud max 1.20 and 1.29 (1e6 vertices at 800x600: 10 vertices per covered pixel). The
  drop-in stays above 1.03 at 1e3-1e4 vertices: ~120-150 us of Python a frame (2-3 % of a 5-7 ms
  frame) and a fragment path 1.5-3 % above lightmodel's Phong at 4-8 lights.
* Re-measured 2026-12-20 after Gouraud's fragment stage took one summed colour per side where
  VTK's colour is the property's (3 floats a side handed on instead of 6) and its light block lost
  its branch: 1e6 vertices at 800x600 (10 vertices per covered pixel), 1/2/4/8 lights, back to
  back (21 rounds): Gouraud 1.08/1.16/1.13/1.21 before, 1.03/1.09/1.08/1.07 after. Full grid after
  (medians / maxima over the 32 points without shadows; ``vtk-again`` 1.000 / 1.07): Gouraud
  0.685 / 1.09 (1.03-1.09 at 10 vertices per pixel, 0.28-0.92 where vertices <= covered pixels),
  Phong 0.991 / 1.11 (its maximum at 1e6 vertices, 4 lights, [0.97, 1.16]), drop-in 1.014 / 1.06.
  The drop-in's 1e3-vertex, 8-light residue (1.05-1.06): ~290 us of Python a frame (~20 us a
  light, polling each light's modification time) and ~230 us of fragment work above Phong's.
* Recompile at a structural transition (800x600, 1e4 vertices): 139 and
  166 ms in two runs (median of 6 transitions, each to a new light count
  from 2 to 7 lights; it grows with the count, 117-219 ms) on top of a
  46-49 ms frame, compiled cold; 8 ms when Mesa's on-disk shader cache has the source
  already (``--mesa-cache``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["main", "bootstrap_median_ci", "run_grid_point"]


def bootstrap_median_ci(x: ArrayLike, n_boot: int = 2000, seed: int = 0) -> tuple[float, float, float]:
    """Median of ``x`` and a bootstrap 95 % interval of the median.

    Examples
    --------
    >>> m, lo, hi = bootstrap_median_ci([1.0, 1.0, 1.0])
    >>> (m, lo, hi)
    (1.0, 1.0, 1.0)
    """
    a = np.asarray(x, dtype=float)
    a = a[np.isfinite(a)]
    if a.size == 0:
        return float("nan"), float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, a.size, size=(n_boot, a.size))
    meds = np.median(a[idx], axis=1)
    return float(np.median(a)), float(np.percentile(meds, 2.5)), float(np.percentile(meds, 97.5))


def sphere_mesh(n_vertices: int) -> Any:
    import pyvista as pv

    r = max(4, int(round(np.sqrt(n_vertices))))
    return pv.Sphere(theta_resolution=r, phi_resolution=r + 2)


def light_directions(n: int) -> np.ndarray:
    rng = np.random.default_rng(7)
    d = rng.normal(size=(n, 3))
    d[:, 2] = -np.abs(d[:, 2]) - 0.5  # towards the scene, from the camera's side
    return d


_clock = time.process_time


def run_grid_point(n_vertices: int, window: tuple[int, int], n_lights: int, contenders: Sequence[str], runs: int = 21,
                   frames: int = 1, msaa: int = 0, shadows: bool = False,
                   seed: int = 0) -> tuple[dict[str, list[float]], dict[str, int], int]:
    """Time the contenders on one mesh/window/light count (``shadows``: with VTK's shadow pass).

    ``runs`` rounds; each visits every contender once, in an order drawn anew
    per round (``seed``): the contender is shown, one frame is drawn untimed,
    then ``frames`` frames are timed. Returns per-round frame times (s) per
    contender, the backends' program counts and the number of pixels the mesh
    covers.
    """
    import pyvista as pv

    import lightmodel as lm
    from lightmodel.backends.shader import ShaderBackend

    mesh = sphere_mesh(n_vertices)
    pl = pv.Plotter(off_screen=True, window_size=window)
    pl.render_window.SetMultiSamples(msaa)
    pl.set_background("black")
    pl.remove_all_lights()
    dirs = light_directions(n_lights)
    lights: list[lm.Light] = [lm.AmbientLight(1.0)]
    for d in dirs:
        col = (1.0, 0.9, 0.8)
        pl.add_light(pv.Light(position=tuple(-d), focal_point=(0, 0, 0), color=col, intensity=0.6 / np.sqrt(n_lights),
                              light_type="scene light"))
        lights.append(lm.DirectionalLight(d, diffuse=col, specular=col, intensity=0.6 / np.sqrt(n_lights)))
    if shadows:
        pl.enable_shadows()
    kw = dict(color=(0.8, 0.6, 0.4), ambient=0.1, diffuse=0.7, specular=0.4, specular_power=30, smooth_shading=True)
    mat = lm.Material(ambient=0.1 * np.array((0.8, 0.6, 0.4)), diffuse=0.7 * np.array((0.8, 0.6, 0.4)),
                      specular=0.4, shininess=30)
    actors, backends = {}, {}
    for name in contenders:
        if name == "empty":
            continue
        a = pl.add_mesh(mesh, **kw)
        actors[name] = a
        if name in ("vtk", "vtk-again"):
            continue
        if name == "dropin":
            lit = lm.apply(a)
            if lit.backend != "shader":
                raise RuntimeError(f"dropin: lm.apply chose the {lit.backend} backend, not the shader")
            backends[name] = lit.implementation
            continue
        shading = "gouraud" if name.startswith("gouraud") else "phong"
        m = mat.replace(specular=0) if name.endswith("diffuse") else mat
        loop = "unrolled" if name.endswith("unrolled") else "loop"
        backends[name] = ShaderBackend(a, pl.renderer, m, lights, shading, loop=loop)
    pl.camera_position = [(0, 0, 3.2), (0, 0, 0), (0, 1, 0)]
    win = pl.render_window
    # compile everything once
    for name in actors:
        for a in actors.values():
            a.SetVisibility(a is actors[name])
        win.Render()
    for key, a in actors.items():
        a.SetVisibility(key == "vtk")
    win.Render()
    covered = int(np.any(np.asarray(pl.screenshot(return_img=True))[..., :3] > 0, axis=-1).sum())
    times: dict[str, list[float]] = {name: [] for name in contenders}
    angle = [0.0]

    def step(name: str) -> None:
        if name == "phong-moving":
            angle[0] += 0.05
            moved = list(lights)
            moved[1] = lm.DirectionalLight((np.cos(angle[0]), np.sin(angle[0]), -1.0), diffuse=lights[1].Ld,
                                           specular=lights[1].Ls, intensity=lights[1].intensity)
            backends[name].update(backends[name].material, moved)
        win.Render()
        win.WaitForCompletion()

    rng = np.random.default_rng(seed)
    for _round in range(runs):
        for name in rng.permutation(list(contenders)):
            for key, a in actors.items():
                a.SetVisibility(key == name)
            step(name)  # untimed: the first frame after a switch (a program bound anew, a changed actor)
            t0 = _clock()
            for _ in range(frames):
                step(name)
            times[name].append((_clock() - t0) / frames)
    comps = {name: b.compilations for name, b in backends.items()}
    pl.close()
    return times, comps, covered


def summarize_point(times: dict[str, list[float]], baseline: str = "vtk") -> dict[str, Any]:
    """Per contender: median frame (ms), cost (ms) and cost ratio to ``baseline`` with its 95 % interval."""
    empty = np.asarray(times["empty"])
    out: dict[str, Any] = {"empty_ms": float(np.median(empty) * 1e3)}
    base_cost = np.asarray(times[baseline]) - empty
    for name, frame_times in times.items():
        if name == "empty":
            continue
        t = np.asarray(frame_times)
        cost = t - empty
        entry = {"frame_ms": float(np.median(t) * 1e3), "cost_ms": float(np.median(cost) * 1e3)}
        if name != baseline:
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = cost / base_cost
            entry["ratio"], entry["ci_lo"], entry["ci_hi"] = bootstrap_median_ci(ratio)
        out[name] = entry
    return out


def recompile_cost(window: tuple[int, int] = (800, 600), n_vertices: int = 10_000, transitions: int = 6) -> dict[str, Any]:
    """Milliseconds of the first frame after a structural change, minus a steady frame."""
    import pyvista as pv

    import lightmodel as lm
    from lightmodel.backends.shader import ShaderBackend

    pl = pv.Plotter(off_screen=True, window_size=window)
    pl.render_window.SetMultiSamples(0)
    a = pl.add_mesh(sphere_mesh(n_vertices), smooth_shading=True)
    mat = lm.Material(ambient=0.1, diffuse=0.7, specular=0.3, shininess=20)
    b = ShaderBackend(a, pl.renderer, mat, [lm.DirectionalLight((0, 0, -1))], "phong")
    win = pl.render_window
    win.Render()
    costs, steady = [], []
    for k in range(transitions):
        for _ in range(3):
            t0 = _clock()
            win.Render()
            win.WaitForCompletion()
            steady.append(_clock() - t0)
        # a new light count each time: a source VTK's program cache has not seen
        lights = [lm.DirectionalLight((0.1 * j, 0, -1)) for j in range(k + 2)]
        b.update(mat, lights)
        t0 = _clock()
        win.Render()
        win.WaitForCompletion()
        costs.append(_clock() - t0)
    n = b.compilations
    pl.close()
    s = float(np.median(steady))
    return {"first_frame_ms": [c * 1e3 for c in costs], "steady_ms": s * 1e3,
            "recompile_ms_median": float(np.median(costs) - s) * 1e3, "programs": n}


def moving_light_compilations(frames: int = 100) -> int:
    """Compilations over ``frames`` frames with a point light moved every frame."""
    import pyvista as pv

    import lightmodel as lm
    from lightmodel.backends.shader import ShaderBackend

    pl = pv.Plotter(off_screen=True, window_size=(400, 300))
    a = pl.add_mesh(sphere_mesh(10_000), smooth_shading=True)
    mat = lm.Material(ambient=0.1, diffuse=0.7, specular=0.3, shininess=20)
    b = ShaderBackend(a, pl.renderer, mat, [lm.PointLight((2, 2, 2))], "phong")
    pl.render_window.Render()
    for i in range(frames):
        t = 2 * np.pi * i / frames
        b.update(mat, [lm.PointLight((3 * np.cos(t), 2, 3 * np.sin(t)))])
        pl.render_window.Render()
    n = b.compilations
    pl.close()
    return n


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    """Command line: ``python -m lightmodel.tools.bench.framerate [--quick] [--json PATH]``."""
    p = argparse.ArgumentParser(prog="python -m lightmodel.tools.bench.framerate", description=(__doc__ or "").split("\n")[0])
    p.add_argument("--quick", action="store_true", help="a small grid, under ~2 minutes")
    p.add_argument("--runs", type=int, default=None, help="rounds per grid point (>= 7; default 41 with --quick, "
                   "else 21)")
    p.add_argument("--frames", type=int, default=None, help="timed frames per run and contender")
    p.add_argument("--sizes", type=str, default=None, help="comma-separated vertex counts")
    p.add_argument("--lights", type=str, default=None, help="comma-separated light counts")
    p.add_argument("--windows", type=str, default=None, help="comma-separated WxH")
    p.add_argument("--json", type=str, default=None, help="write all numbers here")
    p.add_argument("--wall", action="store_true", help="wall time with llvmpipe's threads (default: CPU time, "
                   "LP_NUM_THREADS=0)")
    p.add_argument("--msaa", type=int, default=0, help="multisamples of the render window (default 0)")
    p.add_argument("--no-shadows", action="store_true", help="leave out the rows with shadows on")
    p.add_argument("--mesa-cache", action="store_true", help="keep Mesa's on-disk shader cache (default: "
                   "disabled, so recompiles are measured cold)")
    args = p.parse_args(argv)
    # Set before the first OpenGL context of the process (here, not at import: importing sets nothing).
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    if not args.wall:
        os.environ.setdefault("LP_NUM_THREADS", "0")
    if not args.mesa_cache:
        # Mesa's on-disk shader cache would turn a recompile into a lookup (8 ms
        # instead of ~140 ms here) once the same source was compiled before
        os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
    global _clock
    _clock = time.perf_counter if args.wall else time.process_time
    if args.quick:
        sizes, lights, windows, frames, runs = [1_000, 100_000], [1, 8], [(800, 600)], 1, 41
    else:
        sizes, lights, windows, frames, runs = [1_000, 10_000, 100_000, 1_000_000], [1, 2, 4, 8], \
            [(800, 600), (1920, 1080)], 1, 21
    if args.runs is not None:
        runs = max(7, args.runs)
    if args.sizes:
        sizes = [int(float(s)) for s in args.sizes.split(",")]
    if args.lights:
        lights = [int(s) for s in args.lights.split(",")]
    if args.windows:
        windows = [(int(w.split("x")[0]), int(w.split("x")[1])) for w in args.windows.split(",")]
    if args.frames:
        frames = args.frames
    t_start = time.perf_counter()
    grid: list[dict[str, Any]] = []
    results: dict[str, Any] = {"grid": grid, "runs": runs, "frames": frames}
    hdr = (f"{'verts':>8} {'window':>10} {'pixels':>7} {'L':>3} {'empty':>7} {'vtk':>7}  "
           f"{'vtk again/vtk [95% CI]':>22}  {'phong/vtk [95% CI]':>22}  {'gouraud/vtk [95% CI]':>22}  {'dropin/vtk [95% CI]':>22}  "
           f"{'diffuse/vtk':>12} {'unroll/vtk':>10} {'moving/vtk':>10}")
    print(hdr)
    points = [(window, n, k, False) for window in windows for n in sizes for k in lights]
    if not args.no_shadows:  # a row with shadows on after each window's rows
        points = [p for w in windows for p in [q for q in points if q[0] == w] + [(w, n, 1, True) for n in sizes]]
    for window, n, k, shadows in points:
        if shadows:
            contenders = ["empty", "vtk", "vtk-again", "dropin"]
        else:
            contenders = ["empty", "vtk", "vtk-again", "phong", "gouraud", "dropin"]
            if k == max(lights):
                contenders += ["phong-diffuse", "phong-unrolled", "phong-moving"]
        times, comps, covered = run_grid_point(n, window, k, contenders, runs=runs, frames=frames,
                                               msaa=args.msaa, shadows=shadows, seed=len(grid))
        s = summarize_point(times)
        grid.append({"vertices": n, "window": window, "lights": k, "shadows": shadows,
                     "covered_pixels": covered, "summary": s, "times_s": times, "compilations": comps})

        def fmt(name: str, width: int = 22, s: dict[str, Any] = s) -> str:
            e = s.get(name)
            if not e:
                return " " * width
            if width < 20:
                return f"{e['ratio']:>{width}.2f}"
            return f"{e['ratio']:.2f} [{e['ci_lo']:.2f}, {e['ci_hi']:.2f}]".rjust(width)

        tag = f"{k}s" if shadows else str(k)
        print(f"{n:>8} {window[0]:>4}x{window[1]:<5} {covered:>7} {tag:>3} {s['empty_ms']:7.1f} "
              f"{s['vtk']['frame_ms']:7.1f}  {fmt('vtk-again')}  "
              f"{fmt('phong')}  {fmt('gouraud')}  {fmt('dropin')}  {fmt('phong-diffuse', 12)} "
              f"{fmt('phong-unrolled', 10)} {fmt('phong-moving', 10)}", flush=True)
    rc = recompile_cost()
    results["recompile"] = rc
    print(f"recompile at a structural transition: {rc['recompile_ms_median']:.0f} ms over a steady "
          f"{rc['steady_ms']:.1f} ms frame (first frames {', '.join(f'{x:.0f}' for x in rc['first_frame_ms'])} ms)")
    nmov = moving_light_compilations()
    results["moving_light_compilations_100_frames"] = nmov
    print(f"programs compiled over 100 frames with a light moving every frame: {nmov}")
    results["elapsed_s"] = time.perf_counter() - t_start
    print(f"elapsed {results['elapsed_s']:.0f} s; costs are frame minus empty-scene frame "
          f"({'wall' if args.wall else 'CPU'} time, ms); ratios are medians of "
          f"per-round cost ratios over {runs} rounds, {frames} timed frame(s) each, [bootstrap 95% CI]; "
          f"'vtk again' is VTK's actor once more: the ratio an identical program measures")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1, default=float)
    return results


if __name__ == "__main__":  # pragma: no cover
    main(sys.argv[1:])
