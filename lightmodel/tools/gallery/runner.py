"""Rendering scenes into a gallery folder: each in its own process, with progress, then the pages.

Defines
-------
render_scene
    Render one scene source into ``out/scenes/<name>`` in this process and
    return its result (what :func:`lightmodel.tools.gallery.pages.write_index`
    shows); a failing scene is a result with ``status="failed"`` and its
    traceback, shown on the page (and the command exits 1).
build
    Render sources, each in a subprocess (a crash or hang fails that scene
    only), and write the index; results of unchanged scenes left in the
    folder by earlier runs are kept.
earlier_results
    Those earlier results.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import IO, Any

from .pages import page, source_html, write_index
from .scene import Scene
from .sources import digest, doc_parts, docstring_of, load_source, source_name

__all__ = ["render_scene", "build", "earlier_results", "SCENE_TIMEOUT", "worker_env"]

#: Seconds a scene may take before it is stopped and reported as failed.
SCENE_TIMEOUT = 300.0


def _error_text(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}\n\n{traceback.format_exc(limit=8)}"


def _source_page(name: str, title: str, text: str, out: Path) -> str:
    rel = f"src/{name}.html"
    (out / "src").mkdir(parents=True, exist_ok=True)
    (out / rel).write_text(page(title, source_html(text), back="../index.html", static="../static"), encoding="utf-8")
    return rel


def render_scene(path: Path, out: Path) -> dict[str, Any]:
    """Render one scene source (script, scene file or mesh) into ``out/scenes/<name>`` and return its result."""
    path = Path(path).resolve()
    name = source_name(path)
    sdir = out / "scenes" / name
    if sdir.exists():
        shutil.rmtree(sdir)
    sdir.mkdir(parents=True)
    t0 = time.perf_counter()
    title, desc = doc_parts(docstring_of(path))
    text = path.read_text(encoding="utf-8", errors="replace") if path.suffix in (".py", ".toml") else path.name
    try:
        src = load_source(path)
    except Exception as exc:  # noqa: BLE001 - a scene that does not load is a failed scene on the page
        res = Scene(name, sdir, title=title or name, description=desc).result()
        res["status"], res["error"] = "failed", _error_text(exc)
    else:
        title, text = src.title, src.text
        scene = Scene(name, sdir, title=src.title, description=src.description)
        try:
            src.build(scene)
            res = scene.result()
        except Exception as exc:  # noqa: BLE001 - a scene that raises is a failed scene on the page
            res = scene.result()
            res["status"], res["error"] = "failed", _error_text(exc)
    res["seconds"] = time.perf_counter() - t0
    res["script_hash"] = digest(path)
    res["source"] = _source_page(name, title or name, text, out)
    (sdir / "result.json").write_text(json.dumps(res, indent=1, default=float), encoding="utf-8")
    return res


def _failed_result(path: Path, out: Path, error: str, seconds: float) -> dict[str, Any]:
    name = source_name(path)
    title, desc = doc_parts(docstring_of(path))
    text = path.read_text(encoding="utf-8", errors="replace") if path.suffix in (".py", ".toml") else path.name
    return {
        "name": name, "title": title or name, "description": desc, "status": "failed",
        "error": error, "notes": [], "sections": [], "panels": [], "seconds": seconds,
        "script_hash": digest(path), "source": _source_page(name, title or name, text, out),
    }


def worker_env() -> dict[str, str]:
    """The environment of a scene's process: this one's, rendering offscreen through EGL unless told otherwise."""
    env = dict(os.environ)
    env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    return env


def _run_workers(paths: list[Path], out: Path, jobs: int, timeout: float) -> list[dict[str, Any]]:
    """Each scene in its own Python process, ``jobs`` at a time, with a progress bar (rich) on stderr."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    results: dict[Path, dict[str, Any]] = {}
    pending = list(paths)
    running: list[tuple[Path, subprocess.Popen[bytes], float, IO[bytes]]] = []
    env = worker_env()
    console = Console(stderr=True)
    with Progress(TextColumn("gallery"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  TextColumn("{task.description}"), console=console) as progress:
        task = progress.add_task("starting", total=len(paths))
        while pending or running:
            while pending and len(running) < jobs:
                s = pending.pop(0)
                log: IO[bytes] = tempfile.TemporaryFile()
                proc = subprocess.Popen(
                    [sys.executable, "-m", "lightmodel.tools.gallery", "--worker", str(s), "--out", str(out)],
                    stdout=log, stderr=subprocess.STDOUT, env=env, cwd=str(out),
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
                rj = out / "scenes" / source_name(s) / "result.json"
                if rc == 0 and rj.is_file():
                    res = json.loads(rj.read_text(encoding="utf-8"))
                else:
                    why = f"stopped after {timeout:.0f} s" if rc is None else f"the scene's process exited with status {rc}"
                    res = _failed_result(s, out, f"{why}\n\n{tail}", elapsed)
                    rj.parent.mkdir(parents=True, exist_ok=True)
                    rj.write_text(json.dumps(res, indent=1), encoding="utf-8")
                results[s] = res
                progress.console.print(f"gallery: {res['name']} {res['status']} ({elapsed:.1f} s)")
                progress.update(task, advance=1, description=res["name"])
    return [results[s] for s in paths]


def earlier_results(out: Path, paths: Sequence[Path], fresh: set[str]) -> list[dict[str, Any]]:
    """Results left in ``out`` by earlier runs, for sources not in ``fresh`` whose bytes are unchanged."""
    keep = []
    for s in paths:
        name = source_name(s)
        if name in fresh:
            continue
        rj = out / "scenes" / name / "result.json"
        if not rj.is_file():
            continue
        res = json.loads(rj.read_text(encoding="utf-8"))
        if res.get("script_hash") == digest(s):
            res["stale"] = True
            keep.append(res)
    return keep


def build(out: Path, paths: Sequence[Path], *, bench: Path, jobs: int = 1, timeout: float = SCENE_TIMEOUT,
          keep: Sequence[Path] = ()) -> tuple[Path, list[dict[str, Any]]]:
    """Render ``paths`` (each in a subprocess) and write the index; returns ``(index, results)``.

    ``keep``: further sources whose earlier results in ``out`` are shown too (marked "from an earlier run")
    when their files are unchanged; the page lists them in the order of ``keep``.
    """
    t0 = time.perf_counter()
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    results = _run_workers(list(paths), out, max(1, jobs), timeout)
    fresh = {r["name"] for r in results}
    allres = results + earlier_results(out, keep, fresh)
    order: dict[str, int] = {}
    for s in [*keep, *paths]:
        order.setdefault(source_name(s), len(order))
    allres.sort(key=lambda r: order.get(r["name"], 1 << 30))
    index = write_index(out, allres, bench=Path(bench), elapsed=time.perf_counter() - t0)
    return index, results
