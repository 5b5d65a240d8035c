"""``lightmodel bench``'s campaign: the grid measured, summarised, plotted and written.

Defines
-------
run
    Measure the grid (:mod:`lightmodel.tools.bench.grid`), run the property
    sweeps, and write ``results.csv``, ``results.json`` and ``pareto.png``
    into the output folder.
"""

from __future__ import annotations

import csv
import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from .grid import COLUMNS, FULL, QUICK, measure_point, surface_of
from .summary import auto_summary, plot, shape_summary
from .sweeps import MissingExtra, extremes_sweep, require_hypothesis

__all__ = ["run"]


def _points(cfg: dict[str, Any]) -> list[tuple[str, int | None, tuple[float, ...]]]:
    """The grid's (scene, tessellation, shininess values), in the order measured."""
    points = []
    for name in cfg["scenes"]:
        sizes_here = cfg["sizes"] if surface_of(name) is not None else (None,)
        for size in sizes_here:
            nss = tuple(cfg["shininess"])
            if cfg.get("large") and cfg.get("large_shininess") and size is not None and size >= cfg["large"]:
                nss = tuple(ns for ns in nss if ns in cfg["large_shininess"]) or nss
            points.append((name, size, nss))
    return points


def run(out: Path, *, quick: bool = False, sizes: Sequence[int] | None = None,
        shininess: Sequence[float] | None = None, scenes: Sequence[str] | None = None,
        window: Sequence[int] | None = None, rounds: int | None = None, examples: int | None = None,
        tolerance: float = 1.0, log: Callable[[str], object] = print, progress: bool = False) -> dict[str, Any]:
    """Run the benchmark and write results.csv, results.json and pareto.png into ``out``; returns the JSON dict.

    With ``examples`` > 0 (the default of both grids) the property sweeps run last; they need hypothesis
    (:class:`~lightmodel.tools.bench.sweeps.MissingExtra` names the extra), so a run never ends with its
    sweeps silently missing: a full run checks first; a ``quick`` one measures and writes its grid (the
    JSON says the sweeps did not run), then raises. ``progress``: a progress bar (rich) over the grid's points.
    """
    cfg: dict[str, Any] = dict(QUICK if quick else FULL)
    for k, v in dict(sizes=sizes, shininess=shininess, scenes=scenes, window=window, rounds=rounds,
                     examples=examples).items():
        if v is not None:
            cfg[k] = tuple(v) if isinstance(v, (list, tuple)) else v
    missing: MissingExtra | None = None
    if cfg["examples"]:
        try:
            require_hypothesis()
        except MissingExtra as exc:
            if not quick:
                raise  # checked first: a full run does not measure for an hour and then fail
            missing = exc  # --quick measures its grid, writes it, then fails naming the extra
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows: list[dict[str, Any]] = []
    cache: dict[Any, Any] = {}
    log(f"lightmodel bench: scenes {cfg['scenes']}, sizes {cfg['sizes']}, shininess {cfg['shininess']}"
        + (f" (from {cfg['large']} vertices: {cfg['large_shininess']})" if cfg.get("large") else "")
        + f", window {cfg['window']}, {cfg['rounds']} interleaved rounds")
    points = _points(cfg)
    if progress:
        from rich.progress import track

        for name, size, nss in track(points, description="lightmodel bench", transient=True):
            rows += measure_point(name, size, nss, cfg, tolerance, log, cache)
    else:
        for name, size, nss in points:
            rows += measure_point(name, size, nss, cfg, tolerance, log, cache)
    grid_s = time.perf_counter() - t0
    extremes: dict[str, Any] = {}
    if missing is not None:
        extremes = {"not_run": str(missing)}
    elif cfg["examples"]:
        log("property sweeps (hypothesis):")
        extremes = extremes_sweep(cfg["examples"], log=log)
    with open(out / "results.csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=COLUMNS)
        wr.writeheader()
        for r in rows:
            wr.writerow(r)
    result: dict[str, Any] = {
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
        f"property sweeps {extremes.get('seconds', 0)} s)")
    if missing is not None:
        raise missing
    return result
