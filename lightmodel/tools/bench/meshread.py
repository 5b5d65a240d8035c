"""What reading a scene's mesh file in a child process costs, against reading it in-process.

``lightmodel render`` reads ``[mesh] path`` files in a forked child
(:func:`lightmodel.scenefile.read_mesh_file`), so that a reader crashing on a
malformed file becomes one error line instead of a dead process. The child
reads, checks and writes the mesh to a temporary VTK XML file, which the
parent reads back. This script times that against the same read and checks
done in-process, interleaved, for meshes of several sizes::

    python -m lightmodel.tools.bench.meshread [--runs 9] [--sizes 1000,100000,1000000] [--format .ply]

It prints, per size, the median milliseconds of both and the ratio
child / in-process with a bootstrap 95% interval.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["main", "time_reads"]


def _in_process(path: Path) -> Any:
    from ...scenefile import cells_problem, mesh_problem, read_and_reduce

    mesh = read_and_reduce(path)
    assert cells_problem(mesh) is None and mesh_problem(mesh) is None
    return mesh


def _bootstrap_ratio(a: ArrayLike, b: ArrayLike, n_boot: int = 2000, seed: int = 0) -> tuple[float, float, float]:
    rng = np.random.default_rng(seed)
    x, y = np.asarray(a), np.asarray(b)
    ia = rng.integers(0, len(x), size=(n_boot, len(x)))
    ib = rng.integers(0, len(y), size=(n_boot, len(y)))
    ratios = np.median(x[ia], axis=1) / np.median(y[ib], axis=1)
    return float(np.median(x) / np.median(y)), float(np.percentile(ratios, 2.5)), float(np.percentile(ratios, 97.5))


def time_reads(n_vertices: int, runs: int = 9, fmt: str = ".vtp") -> dict[str, Any]:
    """Wall times (s) of the child-process read and the in-process read of one mesh file, interleaved."""
    import pyvista as pv

    from ...scenefile import read_mesh_file

    r = max(4, int(round(np.sqrt(n_vertices))))
    mesh = pv.Sphere(theta_resolution=r, phi_resolution=r + 2)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"mesh{fmt}"
        mesh.save(path)
        child: list[float] = []
        inproc: list[float] = []
        read_mesh_file(path)  # warm both paths (imports, page cache)
        _in_process(path)
        for _ in range(runs):
            t = time.perf_counter()
            a = read_mesh_file(path)
            child.append(time.perf_counter() - t)
            t = time.perf_counter()
            b = _in_process(path)
            inproc.append(time.perf_counter() - t)
            assert a.n_points == b.n_points
    return {"vertices": mesh.n_points, "child": child, "in_process": inproc}


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m lightmodel.tools.bench.meshread", description=__doc__.split("\n\n")[0])
    p.add_argument("--runs", type=int, default=9)
    p.add_argument("--sizes", default="1000,100000,1000000")
    p.add_argument("--format", default=".vtp", help="the mesh file's extension (.vtp, .ply, .stl, .vtk)")
    a = p.parse_args(argv)
    print(f"{'vertices':>10} {'child ms':>10} {'in-process ms':>14} {'ratio':>7}  95% interval  ({a.format}, "
          f"medians of {a.runs})")
    for n in (int(x) for x in a.sizes.split(",")):
        res = time_reads(n, a.runs, a.format)
        ratio, lo, hi = _bootstrap_ratio(res["child"], res["in_process"])
        child, inproc = 1e3 * np.median(res["child"]), 1e3 * np.median(res["in_process"])
        print(f"{res['vertices']:>10} {child:>10.1f} {inproc:>14.1f} {ratio:>7.2f}  [{lo:.2f}, {hi:.2f}]")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
