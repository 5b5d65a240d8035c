"""``lightmodel bench shade|compile|numpy-backend|dask-disk``: the micro-benchmarks, one cost each.

Defines
-------
bench_shade
    Points/s of :func:`lightmodel.shade` for 1e6 points with 1 and 4 lights
    in float32 and float64, on 1 and 2 threads (``LIGHTMODEL_THREADS``),
    beside a plain transcription of the formula measured in the same run,
    interleaved (A B C A B C ...), with medians and a bootstrap 95% interval
    for each ratio; with numba installed, the NumPy path
    (``LIGHTMODEL_ENGINE=numpy``) is timed in the same loop. Then a
    diffuse-only scene against the full one (three times the runs: its calls
    are short, so their medians need more), and the peak extra memory of
    ``shade`` at 1e6 and 1e7 points (tracemalloc, which sees NumPy's
    allocations; the kernel's few block buffers are not NumPy's).
bench_compile
    Shader compile cost against the light count, cold shader cache, each
    measurement a fresh process.
bench_numpy_backend
    The NumPy backend's camera-move latency above VTK's own frame, and peak
    memory against VTK's.
bench_dask_disk
    :func:`lightmodel.shade` on dask arrays memory-mapped from disk: time,
    peak RSS, and a check of a few blocks against the in-memory result.
transcription
    The baseline of :func:`bench_shade`.
main
    The command line, run by ``lightmodel bench NAME`` (:mod:`lightmodel.tools.bench.cli`
    hands it the arguments); the grid behind the Trade-offs page is
    ``lightmodel bench`` without a name.

Each prints its figures as it goes and returns an exit status; none writes
files outside a temporary folder (``dask-disk --dir`` names another).

The transcription is the formula written term by term over whole (n, 3)
arrays: ``np.linalg.norm`` for every normalisation, row-wise sums for dot
products, ``np.power`` for the exponent, no chunking. It is kept readable on
purpose: it is the baseline, not a competitor.
"""

from __future__ import annotations

import math
import os
import sys
import time
import tracemalloc
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from ... import AmbientLight, DirectionalLight, Light, Material, PointLight, kernel, shade
from ...argparsing import OneLineParser
from ...plan import light_kind
from .names import MICRO

__all__ = ["bench_shade", "bench_compile", "bench_numpy_backend", "bench_dask_disk", "transcription", "main"]

#: A benchmark scene: points, normals, material, lights, eye.
_Scene = tuple[np.ndarray, np.ndarray, Material, list[Light], np.ndarray]


def transcription(points: np.ndarray, normals: np.ndarray, material: Material, lights: Iterable[Light],
                  eye: np.ndarray) -> np.ndarray:
    """The model written term by term over whole arrays (the baseline)."""
    ka, kd, ks = (np.asarray(c, dtype=points.dtype) for c in (material.ka, material.kd, material.ks))
    N = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    V = eye - points
    V = V / np.linalg.norm(V, axis=1, keepdims=True)
    total = np.zeros_like(points)
    if material.specular_model != "phong":
        raise ValueError(f"the transcription writes Phong's lobe only, got specular_model={material.specular_model!r}")
    for light in lights:
        kind = light_kind(light)
        if kind not in ("ambient", "directional", "point") or (
                kind == "point" and cast(PointLight, light).attenuation != (1.0, 0.0, 0.0)):
            raise ValueError(f"the transcription writes ambient, directional and unattenuated point lights only, "
                             f"got {light!r}")
        La, Ld, Ls = (np.asarray(c, dtype=points.dtype) * light.intensity for c in (light.La, light.Ld, light.Ls))
        total += ka * La
        if kind == "ambient":
            continue
        if kind == "directional":
            L = -np.asarray(cast(DirectionalLight, light).direction, dtype=points.dtype)
            L = np.broadcast_to(L / np.linalg.norm(L), points.shape)
        else:
            L = cast(PointLight, light).position - points
            L = L / np.linalg.norm(L, axis=1, keepdims=True)
        NdotL = np.sum(N * L, axis=1, keepdims=True)
        total += kd * Ld * np.maximum(NdotL, 0)
        R = 2 * NdotL * N - L
        RdotV = np.maximum(np.sum(R * V, axis=1, keepdims=True), 0)
        total += ks * Ls * np.power(RdotV, material.ns) * (NdotL > 0)
    return np.clip(total, 0, 1)


def _scene(n: int, n_lights: int, dtype: DTypeLike, seed: int = 0) -> _Scene:
    rng = np.random.default_rng(seed)
    points = rng.uniform(-1, 1, (n, 3)).astype(dtype)
    normals = rng.normal(size=(n, 3)).astype(dtype)
    material = Material(ambient=0.1, diffuse=(0.8, 0.6, 0.4), specular=0.5, shininess=30)
    lights: list[Light] = [AmbientLight(0.2)]
    for i in range(n_lights):
        a = 2 * np.pi * i / n_lights
        lights.append(PointLight((4 * np.cos(a), 4 * np.sin(a), 3), diffuse=(1, 0.9, 0.8), intensity=0.5))
    return points, normals, material, lights, np.array([0.0, 0.0, 6.0])


def _bootstrap_ratio(a: ArrayLike, b: ArrayLike, rng: np.random.Generator, n: int = 2000) -> np.ndarray:
    x, y = np.asarray(a), np.asarray(b)
    ia = rng.integers(0, len(x), (n, len(x)))
    ib = rng.integers(0, len(y), (n, len(y)))
    r = np.median(x[ia], axis=1) / np.median(y[ib], axis=1)
    return np.percentile(r, [2.5, 97.5])


class _Threads:
    """``LIGHTMODEL_THREADS`` set to ``n`` inside the block, restored after."""

    def __init__(self, n: int) -> None:
        self.n: int = n
        self.old: str | None = None

    def __enter__(self) -> None:
        self.old = os.environ.get("LIGHTMODEL_THREADS")
        os.environ["LIGHTMODEL_THREADS"] = str(self.n)

    def __exit__(self, *exc: object) -> None:
        if self.old is None:
            os.environ.pop("LIGHTMODEL_THREADS", None)
        else:
            os.environ["LIGHTMODEL_THREADS"] = self.old


def _shade_with(engine: str) -> Callable[..., np.ndarray]:
    def run(points: np.ndarray, normals: np.ndarray, material: Material, lights: Sequence[Light],
            eye: np.ndarray) -> np.ndarray:
        old = os.environ.get("LIGHTMODEL_ENGINE")
        os.environ["LIGHTMODEL_ENGINE"] = engine
        try:
            return shade(points, normals, material, lights, eye=eye)
        finally:
            if old is None:
                os.environ.pop("LIGHTMODEL_ENGINE", None)
            else:
                os.environ["LIGHTMODEL_ENGINE"] = old
    return run


def _interleaved(contenders: Mapping[str, Callable[..., object]], args: Sequence[Any],
                 repeats: int) -> dict[str, list[float]]:
    """Times of each contender on ``args``, run in turn (A B C A B C ...) after one warm-up each."""
    times: dict[str, list[float]] = {name: [] for name in contenders}
    for fn in contenders.values():
        fn(*args)
    for _ in range(repeats):
        for name, fn in contenders.items():
            t0 = time.perf_counter()
            fn(*args)
            times[name].append(time.perf_counter() - t0)
    return times


def _engine_note() -> str:
    if kernel.available():
        import numba

        return f"numba {numba.__version__} installed (pip install 'lightmodel[fast]'): shade runs the compiled kernel"
    return "numba not installed: shade runs the NumPy code (pip install 'lightmodel[fast]' for the kernel)"


def bench_shade(n: int = 1_000_000, repeats: int = 7, memory_sizes: Iterable[int] = (1_000_000, 10_000_000),
                threads: Iterable[int] = (1, 2)) -> None:
    """Print points/s of :func:`lightmodel.shade` against :func:`transcription`, then the diffuse-only ratio and
    the peak memory (see the module's notes); ``n`` points, ``repeats`` interleaved runs, each of ``threads``."""
    rng = np.random.default_rng(1)
    print(f"lightmodel.shade vs plain transcription, n = {n:.0e} points, {repeats} interleaved runs each")
    print(_engine_note())
    print("ratio = median transcription time / median time, [bootstrap 95% interval]; the transcription is "
          "single-threaded NumPy whatever LIGHTMODEL_THREADS says.")
    contenders: dict[str, Callable[..., np.ndarray]] = {"shade": shade}
    if kernel.available():
        contenders["numpy path"] = _shade_with("numpy")
    head = f"{'threads':>7s} {'dtype':8s} {'lights':>6s} {'transcr. Mpt/s':>15s}"
    for name in contenders:
        head += f" | {name + ' Mpt/s':>17s} {'ratio':>6s} {'95% interval':>15s}"
    print(head)
    for t in threads:
        with _Threads(t):
            for dtype in (np.float32, np.float64):
                for n_lights in (1, 4):
                    args = _scene(n, n_lights, dtype)
                    times = _interleaved({"transcription": transcription, **contenders}, args, repeats)
                    mp = np.median(times["transcription"])
                    row = f"{t:7d} {np.dtype(dtype).name:8s} {n_lights:6d} {n / mp / 1e6:15.2f}"
                    for name in contenders:
                        ms = np.median(times[name])
                        lo, hi = _bootstrap_ratio(times["transcription"], times[name], rng)
                        row += f" | {n / ms / 1e6:17.2f} {mp / ms:6.2f} [{lo:5.2f}, {hi:5.2f}]"
                    print(row, flush=True)
    print(f"\ndiffuse-only scene (specular 0) against the full one, float32, 4 lights, {3 * repeats} interleaved "
          "runs each: ratio = median full time / median diffuse-only time")
    for t in threads:
        with _Threads(t):
            args = _scene(n, 4, np.float32)
            diffuse = (args[0], args[1], args[2].replace(specular=0.0), args[3], args[4])

            def full(*_: object, args: _Scene = args) -> np.ndarray:
                return shade(*args[:4], eye=args[4])

            def diff(*_: object, diffuse: _Scene = diffuse) -> np.ndarray:
                return shade(*diffuse[:4], eye=diffuse[4])

            times = _interleaved({"full": full, "diffuse": diff}, (), 3 * repeats)  # short calls: more runs
            mf, md = np.median(times["full"]), np.median(times["diffuse"])
            lo, hi = _bootstrap_ratio(times["full"], times["diffuse"], rng)
            print(f"  threads {t}: full {n / mf / 1e6:6.2f} Mpt/s, diffuse-only {n / md / 1e6:6.2f} Mpt/s, "
                  f"ratio {mf / md:5.2f} [{lo:5.2f}, {hi:5.2f}]", flush=True)
    print("\npeak memory beyond inputs and output (tracemalloc), float32, 4 lights")
    for m in memory_sizes:
        args = _scene(m, 4, np.float32)
        out_bytes = m * 3 * 4
        tracemalloc.start()
        shade(*args[:4], eye=args[4])
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        print(f"  n = {m:.0e}: peak {peak / 1e6:8.1f} MB, of which output {out_bytes / 1e6:7.1f} MB -> "
              f"extra {(peak - out_bytes) / 1e6:6.1f} MB")


def _random_block(kind: str, chunk: int, block_id: Any = None) -> np.ndarray:
    """Rows of block ``block_id[0]`` of a reproducible random point set (``kind``: points or normals)."""
    i = block_id[0]
    rng = np.random.default_rng([i, 0 if kind == "points" else 1])
    if kind == "points":
        return rng.uniform(-1, 1, (chunk, 3)).astype(np.float32)
    return rng.normal(size=(chunk, 3)).astype(np.float32)


def _disk_scene() -> tuple[Material, list[Light], np.ndarray]:
    _, _, material, lights, eye = _scene(1, 4, np.float32)
    return material, lights, eye


def _dask_write(folder: str, n: int, chunk: int) -> None:
    import dask.array as da

    blocks = n // chunk
    for kind in ("points", "normals"):
        arr = da.map_blocks(_random_block, kind, chunk, dtype=np.float32, chunks=((chunk,) * blocks, (3,)))
        da.to_npy_stack(os.path.join(folder, kind), arr)


def _dask_light(folder: str) -> None:
    """Light the point set in ``folder`` into ``folder/colours``; print seconds and peak RSS (MB) as JSON."""
    import json
    import resource

    import dask.array as da

    material, lights, eye = _disk_scene()
    points = da.from_npy_stack(os.path.join(folder, "points"), mmap_mode="r")
    normals = da.from_npy_stack(os.path.join(folder, "normals"), mmap_mode="r")
    t0 = time.perf_counter()
    colours = shade(points, normals, material, lights, eye=eye)
    da.to_npy_stack(os.path.join(folder, "colours"), colours)
    seconds = time.perf_counter() - t0
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux
    print(json.dumps({"seconds": seconds, "peak_rss_mb": rss, "points": int(points.shape[0])}))


def bench_dask_disk(n: int = 100_000_000, folder: str | None = None, chunk: int = 1_000_000,
                    keep: bool = False) -> int:
    """Light ``n`` float32 points stored on disk (a dask npy stack, memory-mapped) and report peak RSS.

    Three steps, each in its own process so that each peak is its own: write
    random points and normals (1.2 GB each at 1e8), light them with
    :func:`lightmodel.shade` on the dask arrays into a third stack, and check a
    few blocks against the in-memory ``shade`` of the same rows.
    """
    import json
    import shutil
    import subprocess
    import tempfile

    n = (n // chunk) * chunk
    own = folder is None
    folder = folder or tempfile.mkdtemp(prefix="lightmodel-dask-disk-")
    os.makedirs(folder, exist_ok=True)
    env = dict(os.environ, LIGHTMODEL_THREADS=os.environ.get("LIGHTMODEL_THREADS", "1"))

    def child(code: str) -> str:
        res = subprocess.run([sys.executable, "-c", f"from lightmodel.tools.bench import micro as bench; {code}"],
                             env=env, capture_output=True, text=True)
        if res.returncode:
            raise RuntimeError(f"{code} failed:\n{res.stderr}")
        return res.stdout

    try:
        print(f"lm.shade on dask arrays from disk: n = {n:.0e} float32 points in blocks of {chunk:.0e}, in {folder}")
        t0 = time.perf_counter()
        child(f"bench._dask_write({folder!r}, {n}, {chunk})")
        print(f"  wrote points and normals ({2 * n * 12 / 1e9:.1f} GB) in {time.perf_counter() - t0:.0f} s")
        stats = json.loads(child(f"bench._dask_light({folder!r})").strip().splitlines()[-1])
        print(f"  lit {stats['points']:.0e} points into colours ({n * 12 / 1e9:.1f} GB) in {stats['seconds']:.0f} s "
              f"({stats['points'] / stats['seconds'] / 1e6:.1f} Mpt/s including disk), "
              f"peak RSS {stats['peak_rss_mb']:.0f} MB")
        material, lights, eye = _disk_scene()
        blocks = n // chunk
        for i in sorted({0, blocks // 2, blocks - 1}):
            pts = np.load(os.path.join(folder, "points", f"{i}.npy"))
            nrm = np.load(os.path.join(folder, "normals", f"{i}.npy"))
            got = np.load(os.path.join(folder, "colours", f"{i}.npy"))
            same = np.array_equal(got, shade(pts, nrm, material, lights, eye=eye))
            print(f"  block {i}: {'equal to' if same else 'DIFFERENT FROM'} the in-memory shade of its rows")
            if not same:
                return 1
        return 0
    finally:
        if own and not keep:
            shutil.rmtree(folder, ignore_errors=True)


_COMPILE_CHILD = r"""
import os, sys, time, json
os.environ["MESA_SHADER_CACHE_DISABLE"] = "true"
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
import numpy as np, pyvista as pv, lightmodel as lm
n, shading = int(sys.argv[1]), sys.argv[2]
rng = np.random.default_rng(n)
lights = [lm.AmbientLight(0.1)] + [lm.PointLight(tuple(rng.normal(size=3) * 3), intensity=1.0 / n)
                                   for _ in range(n)]
pl = pv.Plotter(off_screen=True, window_size=(400, 400))
a = pl.add_mesh(pv.Sphere(theta_resolution=60, phi_resolution=60), smooth_shading=True)
t0 = time.perf_counter(); pl.ren_win.Render(); t1 = time.perf_counter()  # VTK's own first frame
pl.ren_win.Render(); t2 = time.perf_counter()                            # and a warm one
lit = lm.apply(a, lm.Material(diffuse=0.8, specular=0.3, shininess=20), lights, shading=shading,
               backend="shader")
t3 = time.perf_counter(); pl.ren_win.Render(); t4 = time.perf_counter()  # compile + first lit frame
pl.ren_win.Render(); t5 = time.perf_counter()
print(json.dumps({"vtk_first": t1 - t0, "vtk_warm": t2 - t1, "apply": t3 - t2, "lit_first": t4 - t3,
                  "lit_warm": t5 - t4, "failed": lit.implementation.failed, "backend": lit.backend}))
pl.close()
"""


def bench_compile(counts: Iterable[int] = (1, 10, 50, 100, 250, 500, 900),
                  shadings: Iterable[str] = ("phong", "gouraud"), repeats: int = 3) -> int:
    """Compile cost against the number of point lights, cold (``MESA_SHADER_CACHE_DISABLE``).

    Each measurement is a fresh process: the first frame after ``apply`` (compile, link and
    draw) minus a warm lit frame of the same process, i.e. the one-off cost of the variant;
    medians of ``repeats``.
    """
    import json
    import subprocess

    print(f"compile + link + first frame of a 60x60 sphere at 400x400, cold shader cache, median of {repeats}")
    print(f"{'lights':>7} {'shading':>8} {'first lit frame s':>18} {'one-off s':>10} {'warm frame ms':>14}")
    for n in counts:
        for shading in shadings:
            runs = []
            for _ in range(repeats):
                out = subprocess.run([sys.executable, "-c", _COMPILE_CHILD, str(n), shading], capture_output=True,
                                     text=True, check=True, timeout=600)
                runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
            if any(r["failed"] or r["backend"] != "shader" for r in runs):
                raise RuntimeError(f"{n} lights, {shading}: the shader did not compile ({runs})")
            first = float(np.median([r["lit_first"] for r in runs]))
            warm = float(np.median([r["lit_warm"] for r in runs]))
            print(f"{n:>7} {shading:>8} {first:>18.2f} {first - warm:>10.2f} {warm * 1e3:>14.1f}", flush=True)
    return 0


_BACKEND_CHILD = r"""
import os, sys, time, json, resource
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
import numpy as np, pyvista as pv, lightmodel as lm
n, shading, mode, moves, kit = int(float(sys.argv[1])), sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5] == "kit"
res = max(3, int(round(np.sqrt(n))))
mesh = pv.Sphere(theta_resolution=res, phi_resolution=res)
pl = pv.Plotter(off_screen=True, window_size=(800, 600), lighting="light_kit" if kit else "none")
if not kit:
    pl.add_light(pv.Light(position=(0, 0, 5), light_type="scene light"))  # keeps VTK's lit path
if mode == "vtk-colours":  # VTK showing per-vertex colours that change on every move, as the backend's do
    colours = np.zeros((mesh.n_points, 3), np.uint8)
    mesh.point_data["c"] = colours
    actor = pl.add_mesh(mesh, scalars="c", rgb=True, lighting=False)
    varr = mesh.point_data.GetArray("c")
else:
    actor = pl.add_mesh(mesh, smooth_shading=shading != "flat", color="tan", specular=0.4, specular_power=30)
lights = None if kit else [lm.AmbientLight(0.1)] + [
    lm.PointLight((3.0 * np.cos(a), 2.0, 3.0 * np.sin(a)), intensity=0.4) for a in np.linspace(0, 5, 4)]
if mode == "numpy":
    lm.apply(actor, None, lights, shading=shading, backend="numpy")
pl.ren_win.Render()
first = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
times = []
for k in range(moves):
    pl.camera.azimuth = 3.0
    if mode == "vtk-colours":
        colours[:] = k % 256
        varr.Modified()
    t0 = time.perf_counter(); pl.ren_win.Render(); times.append(time.perf_counter() - t0)
print(json.dumps({"points": mesh.n_points, "times": times, "first_frame_rss_mb": first,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
pl.close()
"""


def _child(code: str, *args: object, timeout: float = 1800) -> Any:
    import json
    import subprocess

    out = subprocess.run([sys.executable, "-c", code, *map(str, args)], capture_output=True, text=True,
                         timeout=timeout)
    if out.returncode != 0:
        raise RuntimeError(f"benchmark child failed ({args}):\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def bench_numpy_backend(sizes: Iterable[int] = (1_000_000, 10_000_000), moves: int = 9, rounds: int = 3) -> int:
    """The NumPy backend against VTK's own rendering of the same actor.

    Camera moves (azimuth steps) at 800x600: the median frame of the NumPy backend minus VTK's
    own median frame for the same mesh, VTK and lightmodel processes interleaved (``rounds``
    pairs), with a bootstrap 95 % interval of the difference; Gouraud and flat, 4 world-fixed
    point lights, and pyvista's light kit (camera lights: everything is view-dependent). Then
    the peak RSS of each process (VTK alone, and with the NumPy backend attached).
    """
    rng = np.random.default_rng(0)
    print(f"NumPy backend vs VTK's own frame, 800x600, {moves} camera moves x {rounds} interleaved rounds")
    print("extra ms: median NumPy-backend frame minus median VTK frame [bootstrap 95 %]; memory: peak RSS in MB after "
          "apply and the first frame, and after the moves")
    print(f"{'points':>9} {'shading':>8} {'lights':>9} {'VTK ms':>8} {'NumPy ms':>9} {'extra ms [95%]':>22} "
          f"{'VTK MB':>7} {'NumPy MB':>8} {'ratio':>5} | {'moved: VTK':>10} {'NumPy':>6} {'ratio':>5}")
    for n in sizes:
        for shading in ("gouraud", "flat"):
            for kit in ("points", "kit"):
                if n > 2_000_000 and kit == "kit":
                    continue
                v: list[float] | np.ndarray
                m: list[float] | np.ndarray
                v, m, fv, fm, rv, rm = [], [], [], [], [], []
                for _ in range(rounds):
                    a = _child(_BACKEND_CHILD, n, shading, "vtk", moves, kit)
                    b = _child(_BACKEND_CHILD, n, shading, "numpy", moves, kit)
                    v += a["times"]
                    m += b["times"]
                    fv.append(a["first_frame_rss_mb"])
                    fm.append(b["first_frame_rss_mb"])
                    rv.append(a["peak_rss_mb"])
                    rm.append(b["peak_rss_mb"])
                v, m = np.array(v), np.array(m)
                boot = [np.median(rng.choice(m, len(m))) - np.median(rng.choice(v, len(v))) for _ in range(2000)]
                lo, hi = np.percentile(boot, [2.5, 97.5]) * 1e3
                extra = (np.median(m) - np.median(v)) * 1e3
                print(f"{a['points']:>9} {shading:>8} {('4 points' if kit == 'points' else 'light kit'):>9} "
                      f"{np.median(v) * 1e3:>8.0f} {np.median(m) * 1e3:>9.0f} {extra:>8.0f} [{lo:>5.0f}, {hi:>5.0f}] "
                      f"{max(fv):>7.0f} {max(fm):>8.0f} {max(fm) / max(fv):>5.2f} | "
                      f"{max(rv):>10.0f} {max(rm):>6.0f} {max(rm) / max(rv):>5.2f}", flush=True)
        c = _child(_BACKEND_CHILD, n, "gouraud", "vtk-colours", moves, "points")
        print(f"{c['points']:>9} VTK alone showing per-vertex colours changed on every move (as the backend's are): "
              f"peak RSS {c['first_frame_rss_mb']:.0f} MB after the first frame, {c['peak_rss_mb']:.0f} MB after "
              f"{moves} moves", flush=True)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``lightmodel bench NAME [options]`` (``argv`` starts with the NAME); returns the exit status."""
    p = OneLineParser(prog="lightmodel bench", description=(__doc__ or "").splitlines()[0],
                                epilog="Without a NAME, lightmodel bench measures the speed/accuracy grid "
                                       "(lightmodel bench --help).")
    p.add_argument("what", choices=MICRO, help="which benchmark")
    p.add_argument("-n", type=float, default=None, help="points (default 1e6; dask-disk: 1e8)")
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--quick", action="store_true", help="fewer points and no 1e7 memory run")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="LIGHTMODEL_THREADS values (default 1 2)")
    p.add_argument("--dir", default=None, help="dask-disk: folder for the stacks, written there and left there "
                   "(nothing is deleted in a folder you name; default: a temporary folder, removed after)")
    p.add_argument("--keep", action="store_true", help="dask-disk: keep the temporary folder")
    a = p.parse_args(argv)
    if a.n is not None and not (math.isfinite(a.n) and a.n >= 1):
        p.error(f"-n must be a number of points, at least 1, got {a.n:g}")
    if a.what == "numpy-backend":
        return bench_numpy_backend(sizes=(int(2e5),) if a.quick else (1_000_000, 10_000_000),
                                   rounds=1 if a.quick else 3)
    if a.what == "compile":
        return bench_compile(counts=(1, 100, 500) if a.quick else (1, 10, 50, 100, 250, 500, 900),
                             repeats=1 if a.quick else 3)
    if a.what == "dask-disk":
        n = int(a.n) if a.n is not None else 100_000_000
        if not a.quick and n < 1_000_000:
            p.error(f"dask-disk writes blocks of 1e6 points: -n must be at least 1e6, got {n:g}")
        return bench_dask_disk(int(1e7) if a.quick else n, a.dir, keep=a.keep)
    if a.quick:
        bench_shade(int(2e5), repeats=3, memory_sizes=(int(1e6),), threads=a.threads)
    else:
        bench_shade(int(a.n) if a.n is not None else 1_000_000, repeats=a.repeats, threads=a.threads)
    return 0
