"""Soak test of lightmodel's lifecycle: what is left after many cycles of lighting actors and taking them off.

Run ``python -m lightmodel.tools.bench.soak`` (1000 cycles of each kind; on a loaded 2-core machine
with llvmpipe, several minutes) or ``--cycles 200``. Not a test: it prints what it measures (the test
suite runs :func:`run` with fewer cycles and asserts what should stay flat).

Cycle kinds (every render is a real one, ``pl.screenshot``; pyvista's ``pl.render()`` draws
nothing before a plotter's first ``show`` or ``screenshot``):

* ``remove_actor <backend> <shading>``: ``pl.add_mesh`` + ``lm.apply`` + screenshot +
  ``pl.remove_actor``, in one plotter, for the shader backend (shadings vtk, phong, gouraud,
  flat) and the NumPy backend (vtk, gouraud, flat).
* ``lights+shading <backend>``: the same, and each cycle adds a light (``renderer.AddLight``:
  pyvista's ``add_light`` keeps every light in a list of its own, which has no remove), renders,
  switches the shading (``lm.apply`` again), removes the light and renders again before removing
  the actor.
* ``apply/remove <backend>``: one actor, ``lm.apply`` + screenshot + ``lm.remove``.
* ``plotters``: ``cycles / 10`` plotters opened, lit (backends alternating) and closed, half of
  them never rendered.

For each kind, after a warm-up (a tenth of the cycles, at least 3) and at the end: the live VTK
objects (Python wrappers of VTK classes the garbage collector sees), the memory traced by
``tracemalloc`` (started with the kind), the process's resident set (RSS), the renderer's props
(for plotters: the open pyvista plotters) and lightmodel's bindings. Goal: VTK objects, props and
bindings equal, traced memory less than 1 MB more.

Measured (2026-12-19, 2-core VM shared with other jobs, Mesa llvmpipe, VTK 9.7.2, pyvista 0.49.3,
``--cycles 1000``; after the warm-up → at the end)::

    kind                        VTK objects  traced MB change  RSS MB      props  bound
    remove_actor shader vtk     24 → 24      +30.7 kB          385 → 387   0 → 0  0 → 0
    remove_actor shader phong   25 → 25      +40.5 kB          388 → 388   0 → 0  0 → 0
    remove_actor shader gouraud 24 → 24      +42.4 kB          386 → 387   0 → 0  0 → 0
    remove_actor shader flat    24 → 24      +49.4 kB          388 → 388   0 → 0  0 → 0
    remove_actor numpy vtk      24 → 24      +25.6 kB          489 → 490   0 → 0  0 → 0
    remove_actor numpy gouraud  24 → 24      +40.1 kB          498 → 498   0 → 0  0 → 0
    remove_actor numpy flat     24 → 24      +25.4 kB          498 → 498   0 → 0  0 → 0
    lights+shading shader       24 → 24      +32.8 kB          386 → 389   0 → 0  0 → 0
    lights+shading numpy        24 → 24      +31.1 kB          489 → 490   0 → 0  0 → 0
    apply/remove shader         25 → 25      +18.7 kB          497 → 487   1 → 1  0 → 0
    apply/remove numpy          25 → 25      +40.4 kB          495 → 495   1 → 1  0 → 0
    plotters (100)               1 → 1       +37.9 kB          486 → 486   0 → 0  0 → 0

Every kind flat: the same VTK objects, props and bindings, at most 50 kB more traced memory over
1000 cycles (0.05 kB a cycle), RSS within 3 MB.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import time
import tracemalloc
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass
from typing import Any

from lightmodel.options import Backend, Shading

__all__ = ["Sample", "Result", "KINDS", "run", "main"]

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

#: window size of every plotter (small: the lifecycle, not the rasteriser, is measured)
WINDOW = (64, 64)


@dataclass(frozen=True)
class Sample:
    """What is alive at one moment."""

    vtk_objects: int
    traced_mb: float
    rss_mb: float
    props: int
    bindings: int


@dataclass(frozen=True)
class Result:
    """One cycle kind: after the warm-up and at the end."""

    kind: str
    cycles: int
    warm: Sample
    end: Sample
    seconds: float

    @property
    def flat(self) -> bool:
        """The goal: VTK objects, props and bindings equal, traced memory < 1 MB more."""
        return (self.end.vtk_objects == self.warm.vtk_objects and self.end.props == self.warm.props
                and self.end.bindings == self.warm.bindings and self.end.traced_mb - self.warm.traced_mb < 1.0)


def _vtk_objects() -> int:
    """Live Python objects wrapping a VTK object (pyvista's classes included), after a collection."""
    from vtkmodules.vtkCommonCore import vtkObjectBase

    gc.collect()
    # by type, not isinstance: a dead weakref.proxy among the objects raises on isinstance
    return sum(1 for o in gc.get_objects() if issubclass(type(o), vtkObjectBase))


def _rss_mb() -> float:
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):  # not Linux: the peak instead
        import resource

        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _sample(props: Callable[[], int]) -> Sample:
    from lightmodel import bindings

    objects = _vtk_objects()
    return Sample(vtk_objects=objects, traced_mb=tracemalloc.get_traced_memory()[0] / 2**20, rss_mb=_rss_mb(),
                  props=props(), bindings=bindings.count())


def _mesh() -> Any:
    import pyvista as pv

    return pv.Sphere(theta_resolution=12, phi_resolution=12)


def _plotter() -> Any:
    import pyvista as pv

    return pv.Plotter(off_screen=True, window_size=WINDOW)


def _remove_actor_cycles(backend: Backend, shading: Shading) -> Callable[[int], Iterator[Callable[[], int]]]:
    def cycles(n: int) -> Iterator[Callable[[], int]]:
        import lightmodel as lm

        pl = _plotter()
        mesh = _mesh()
        props = pl.renderer.GetViewProps().GetNumberOfItems
        try:
            for _ in range(n):
                actor = pl.add_mesh(mesh, smooth_shading=shading == "phong")
                lm.apply(actor, shading=shading, backend=backend)
                pl.screenshot(return_img=True)
                pl.remove_actor(actor)
                del actor
                yield props
        finally:
            pl.close()

    return cycles


def _lights_and_shading_cycles(backend: Backend) -> Callable[[int], Iterator[Callable[[], int]]]:
    shadings: tuple[Shading, ...] = ("gouraud", "flat", "phong") if backend == "shader" else ("gouraud", "flat")

    def cycles(n: int) -> Iterator[Callable[[], int]]:
        import pyvista as pv

        import lightmodel as lm

        pl = _plotter()
        mesh = _mesh()
        props = pl.renderer.GetViewProps().GetNumberOfItems
        try:
            for k in range(n):
                actor = pl.add_mesh(mesh)
                lm.apply(actor, shading=shadings[k % len(shadings)], backend=backend)
                # VTK's own AddLight/RemoveLight: pyvista's add_light keeps every light in a list of its own
                light = pv.Light(position=(1.0, 2.0, 3.0), color="orange", positional=True, cone_angle=120)
                pl.renderer.AddLight(light)
                pl.screenshot(return_img=True)
                lm.apply(actor, shading=shadings[(k + 1) % len(shadings)], backend=backend)
                pl.renderer.RemoveLight(light)
                pl.screenshot(return_img=True)
                pl.remove_actor(actor)
                del actor, light
                yield props
        finally:
            pl.close()

    return cycles


def _apply_remove_cycles(backend: Backend) -> Callable[[int], Iterator[Callable[[], int]]]:
    def cycles(n: int) -> Iterator[Callable[[], int]]:
        import lightmodel as lm

        pl = _plotter()
        actor = pl.add_mesh(_mesh())
        props = pl.renderer.GetViewProps().GetNumberOfItems
        try:
            for _ in range(n):
                lm.apply(actor, shading="gouraud", backend=backend)
                pl.screenshot(return_img=True)
                lm.remove(actor)
                yield props
        finally:
            pl.close()

    return cycles


def _plotter_cycles(n: int) -> Iterator[Callable[[], int]]:
    from pyvista.plotting.plotter import _ALL_PLOTTERS

    import lightmodel as lm

    mesh = _mesh()
    for k in range(n):
        pl = _plotter()
        actor = pl.add_mesh(mesh)
        lm.apply(actor, shading="gouraud", backend=_BACKENDS[(k // 2) % 2])
        if k % 2 == 0:
            pl.screenshot(return_img=True)
        pl.close()
        del pl, actor
        yield lambda: len(_ALL_PLOTTERS)


_BACKENDS: tuple[Backend, ...] = ("shader", "numpy")
_BACKEND_SHADINGS: tuple[tuple[Backend, Shading], ...] = (
    ("shader", "vtk"), ("shader", "phong"), ("shader", "gouraud"), ("shader", "flat"),
    ("numpy", "vtk"), ("numpy", "gouraud"), ("numpy", "flat"))

#: name -> (cycles generator, share of --cycles it runs)
KINDS: dict[str, tuple[Callable[[int], Iterator[Callable[[], int]]], float]] = {
    **{f"remove_actor {b} {s}": (_remove_actor_cycles(b, s), 1.0) for b, s in _BACKEND_SHADINGS},
    **{f"lights+shading {b}": (_lights_and_shading_cycles(b), 1.0) for b in _BACKENDS},
    **{f"apply/remove {b}": (_apply_remove_cycles(b), 1.0) for b in _BACKENDS},
    "plotters": (_plotter_cycles, 0.1),
}


def run(kind: str, cycles: int) -> Result:
    """Run ``cycles`` cycles of ``kind`` (a key of :data:`KINDS`; ``plotters`` runs a tenth of them).

    Returns what was alive after the warm-up (a tenth of the cycles, at least 3, run first) and
    at the end.
    """
    make, share = KINDS[kind]
    n = max(1, round(cycles * share))
    warmup = max(3, n // 10)
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # e.g. "computed normals on an internal copy"
            steps = make(warmup + n)
            props = None
            for _ in range(warmup):
                props = next(steps)
            assert props is not None
            warm = _sample(props)
            for _ in range(n):
                props = next(steps)
            end = _sample(props)
            for _ in steps:  # close the plotter
                pass
    finally:
        tracemalloc.stop()
    return Result(kind=kind, cycles=n, warm=warm, end=end, seconds=time.perf_counter() - t0)


def _row(r: Result) -> str:
    w, e = r.warm, r.end
    return (f"{r.kind:<26} {r.cycles:>6} {w.vtk_objects:>5} → {e.vtk_objects:<5} {w.traced_mb:>7.2f} → {e.traced_mb:<7.2f}"
            f" ({(e.traced_mb - w.traced_mb) * 1024:+7.1f} kB) {w.rss_mb:>6.0f} → {e.rss_mb:<6.0f} {w.props:>3} → {e.props:<3}"
            f" {w.bindings:>2} → {e.bindings:<2} {r.seconds:>6.0f} s  {'flat' if r.flat else 'GROWS'}")


def main(argv: Sequence[str] | None = None) -> list[Result]:
    """Command line: run every kind (or those ``--only`` names) and print a table."""
    p = argparse.ArgumentParser(prog="python -m lightmodel.tools.bench.soak", description=(__doc__ or "").split("\n")[0])
    p.add_argument("--cycles", type=int, default=1000, help="cycles of each kind (plotters: a tenth); default 1000")
    p.add_argument("--only", action="append", default=[], metavar="TEXT",
                   help="run only the kinds whose name contains TEXT (repeatable)")
    p.add_argument("--json", metavar="PATH", help="also write every figure to PATH")
    args = p.parse_args(argv)
    if args.cycles < 1:
        p.error(f"--cycles must be at least 1, got {args.cycles}")
    kinds = [k for k in KINDS if not args.only or any(t in k for t in args.only)]
    if not kinds:
        p.error(f"--only {args.only} matches no kind; kinds: {', '.join(KINDS)}")
    print(f"{'kind':<26} {'cycles':>6} {'VTK objects':^13} {'traced MB':^30} {'RSS MB':^15} {'props':^9} {'bound':^7}")
    results = []
    for kind in kinds:
        r = run(kind, args.cycles)
        results.append(r)
        print(_row(r), flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump([{**asdict(r), "flat": r.flat} for r in results], f, indent=1)
    return results


if __name__ == "__main__":
    main()
