"""Rendering scenes into a gallery folder: each in its own process, with progress, then the pages.

Each scene runs in a Python process of its own that can import nothing from
the output folder or the working folder (``python -P``, run in a private
temporary folder, ``PYTHONPATH`` without relative entries or entries in the
output folder), in a process group of its own that the parent kills when the
scene runs past its time (or the parent is interrupted), and that dies with
the parent (``PR_SET_PDEATHSIG``; elsewhere an alarm at the scene's time
limit). Everything goes through :mod:`.outdir`: written atomically below the
output folder, through no link. A scene's folder is not deleted whole: before
it renders, the files its earlier result lists (and that result) are removed,
and files the gallery did not write there are left alone.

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
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import IO, Any
from urllib.parse import quote

from . import outdir
from .pages import page, source_html, write_index
from .scene import Scene
from .sources import digest, doc_parts, docstring_of, load_source, source_name

__all__ = ["render_scene", "build", "earlier_results", "SCENE_TIMEOUT", "worker_env", "worker_command",
           "die_with_parent"]

#: Seconds a scene may take before it is stopped and reported as failed.
SCENE_TIMEOUT = 300.0


def _error_text(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}\n\n{traceback.format_exc(limit=8)}"


def _source_page(name: str, title: str, text: str, out: Path) -> str:
    """Write the scene's source page; returns its link (the name URL-encoded: a ``#`` or ``?`` stays a name)."""
    outdir.write_text(out, f"src/{name}.html", page(title, source_html(text), back="../index.html",
                                                     static="../static"))
    return f"src/{quote(name)}.html"


def _written_by_gallery(out: Path, name: str) -> list[str]:
    """The files of ``scenes/<name>/`` its earlier result says the gallery wrote (and that result)."""
    rel = f"scenes/{name}/result.json"
    names = ["result.json", "speed_accuracy.csv"]
    try:
        res = json.loads(outdir.read_text(out, rel)) if outdir.is_file(out, rel) else {}
    except json.JSONDecodeError:
        res = {}
    for p in res.get("panels", []) if isinstance(res, dict) else []:
        if isinstance(p, dict):
            names += [p[k] for k in ("image", "heatmap") if isinstance(p.get(k), str)]
    return names


def render_scene(path: Path, out: Path) -> dict[str, Any]:
    """Render one scene source (script, scene file or mesh) into ``out/scenes/<name>`` and return its result.

    What an earlier run wrote in that folder is removed first (its result first, so a run stopped half-way
    leaves no result that looks complete); anything else in it is left alone.
    """
    path = Path(path).resolve()
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    name = source_name(path)
    sdir = out / "scenes" / name
    earlier = _written_by_gallery(out, name)
    outdir.remove_files(out, sdir, ["result.json"])
    outdir.remove_files(out, sdir, earlier)
    t0 = time.perf_counter()
    title, desc = doc_parts(docstring_of(path))
    text = path.read_text(encoding="utf-8", errors="replace") if path.suffix in (".py", ".toml") else path.name
    try:
        src = load_source(path)
    except Exception as exc:  # noqa: BLE001 - a scene that does not load is a failed scene on the page
        res = Scene(name, sdir, title=title or name, description=desc, root=out).result()
        res["status"], res["error"] = "failed", _error_text(exc)
    else:
        title, text = src.title, src.text
        scene = Scene(name, sdir, title=src.title, description=src.description, root=out)
        try:
            src.build(scene)
            res = scene.result()
        except Exception as exc:  # noqa: BLE001 - a scene that raises is a failed scene on the page
            res = scene.result()
            res["status"], res["error"] = "failed", _error_text(exc)
    res["seconds"] = time.perf_counter() - t0
    res["script_hash"] = digest(path)
    res["source"] = _source_page(name, title or name, text, out)
    outdir.write_text(out, sdir / "result.json", json.dumps(res, indent=1, default=float))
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


def worker_env(out: Path | None = None) -> dict[str, str]:
    """The environment of a scene's process: this one's, rendering offscreen through EGL unless told otherwise,
    with no ``PYTHONPATH`` entry that is relative (found from the working folder) or inside ``out``."""
    env = dict(os.environ)
    env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    keep = []
    for entry in env.get("PYTHONPATH", "").split(os.pathsep):
        p = Path(entry)
        if entry and p.is_absolute() and not (out is not None and (p.resolve() == out or out in p.resolve().parents)):
            keep.append(entry)
    home = _package_home()
    if home is not None and str(home) not in keep and not (out is not None and (home == out or out in home.parents)):
        keep.append(str(home))
    if keep:
        env["PYTHONPATH"] = os.pathsep.join(keep)
    else:
        env.pop("PYTHONPATH", None)
    return env


def _package_home() -> Path | None:
    """The folder this lightmodel was imported from, when that was the working folder (a checkout run with
    ``python -m``): the workers, which run elsewhere, must import the same code."""
    home = Path(__file__).resolve().parents[3]
    cwd = Path.cwd().resolve()
    on_path = any(Path(p or ".").resolve() == cwd for p in sys.path)
    return home if home == cwd and on_path else None


#: What a scene's process runs first, before anything heavy is imported: ask to be killed with the parent
#: (Linux ``PR_SET_PDEATHSIG``), leave at once if the parent is already gone, then run the gallery's worker.
_LAUNCH = (
    "import os, sys\n"
    "try:\n"
    "    import ctypes\n"
    "    ctypes.CDLL(None).prctl(1, 9)\n"
    "except (OSError, AttributeError):\n"
    "    pass\n"
    "if os.getppid() != int(sys.argv[sys.argv.index('--parent') + 1]):\n"
    "    os._exit(3)\n"
    "import runpy\n"
    "runpy.run_module('lightmodel.tools.gallery', run_name='__main__', alter_sys=True)\n"
)


def worker_command(source: Path, out: Path, timeout: float) -> list[str]:
    """The command line of a scene's process: ``python -P`` (nothing imported from its working folder or a
    script's), which asks to die with this process before it imports anything else."""
    return [sys.executable, "-P", "-c", _LAUNCH, "--worker", str(source), "--out", str(out),
            "--timeout", repr(float(timeout)), "--parent", str(os.getpid())]


def die_with_parent(parent: int, timeout: float) -> None:
    """In a scene's process: be killed when the parent ``parent`` dies (Linux ``PR_SET_PDEATHSIG``), and in any
    case once ``timeout`` seconds (and a margin) have passed; exit at once if the parent is already gone."""
    try:
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):  # pragma: no cover - not Linux: the alarm below still holds
        pass
    if os.getppid() != parent:  # the parent died before the request was in place
        os._exit(3)
    if hasattr(signal, "SIGALRM"):
        signal.signal(signal.SIGALRM, signal.SIG_DFL)
        signal.alarm(max(1, int(timeout) + 30))


def _kill_group(proc: subprocess.Popen[bytes]) -> None:
    """Kill a scene's process and everything it started (its process group)."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    if proc.returncode is None:
        proc.kill()
        proc.wait()


def _run_workers(paths: list[Path], out: Path, jobs: int, timeout: float) -> list[dict[str, Any]]:
    """Each scene in its own Python process, ``jobs`` at a time, with a progress bar (rich) on stderr."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    results: dict[Path, dict[str, Any]] = {}
    pending = list(paths)
    running: list[tuple[Path, subprocess.Popen[bytes], float, IO[bytes]]] = []
    env = worker_env(out)
    console = Console(stderr=True)
    home = tempfile.mkdtemp(prefix="lightmodel-gallery-")  # the workers' working folder: nothing to import there
    try:
        with Progress(TextColumn("gallery"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                      TextColumn("{task.description}"), console=console) as progress:
            task = progress.add_task("starting", total=len(paths))
            while pending or running:
                while pending and len(running) < jobs:
                    s = pending.pop(0)
                    log: IO[bytes] = tempfile.TemporaryFile()
                    proc = subprocess.Popen(worker_command(s, out, timeout), stdout=log, stderr=subprocess.STDOUT,
                                            stdin=subprocess.DEVNULL, env=env, cwd=home, process_group=0)
                    running.append((s, proc, time.perf_counter(), log))
                time.sleep(0.05)
                for item in list(running):
                    s, proc, t0, log = item
                    rc = proc.poll()
                    elapsed = time.perf_counter() - t0
                    if rc is None and elapsed < timeout:
                        continue
                    _kill_group(proc)  # on time-out; and whatever the scene left running
                    running.remove(item)
                    log.seek(0)
                    tail = log.read().decode("utf-8", "replace")[-3000:]
                    log.close()
                    res = _collect(s, out, rc, tail, elapsed, timeout)
                    results[s] = res
                    progress.console.print(f"gallery: {res['name']} {res['status']} ({elapsed:.1f} s)",
                                           markup=False, highlight=False, soft_wrap=True)
                    for line in res.get("warnings", []):
                        progress.console.print(f"gallery: {res['name']}: {line}", markup=False, highlight=False,
                                               soft_wrap=True)
                    progress.update(task, advance=1, description=res["name"])
    finally:
        for _, proc, _, log in running:
            _kill_group(proc)
            log.close()
        shutil.rmtree(home, ignore_errors=True)
    return [results[s] for s in paths]


def _collect(s: Path, out: Path, rc: int | None, tail: str, elapsed: float, timeout: float) -> dict[str, Any]:
    """A finished scene's result: the one it wrote, or a failed one saying how its process ended."""
    rel = f"scenes/{source_name(s)}/result.json"
    if rc == 0 and outdir.is_file(out, rel):
        res: dict[str, Any] = json.loads(outdir.read_text(out, rel))
        return res
    if rc is None:
        why = f"stopped after {timeout:.0f} s"
    elif rc < 0:
        why = f"the scene's process was killed by {_signal_name(-rc)}"
    else:
        why = f"the scene's process exited with status {rc}"
    res = _failed_result(s, out, f"{why}\n\n{tail}", elapsed)
    outdir.write_text(out, rel, json.dumps(res, indent=1))
    return res


def _signal_name(sig: int) -> str:
    try:
        return f"{signal.Signals(sig).name} (status {-sig})"
    except ValueError:
        return f"signal {sig}"


def earlier_results(out: Path, paths: Sequence[Path], fresh: set[str]) -> list[dict[str, Any]]:
    """Results left in ``out`` by earlier runs, for sources not in ``fresh`` whose bytes are unchanged."""
    keep = []
    for s in paths:
        name = source_name(s)
        if name in fresh:
            continue
        rel = f"scenes/{name}/result.json"
        if not outdir.is_file(out, rel):
            continue
        try:
            res = json.loads(outdir.read_text(out, rel))
        except json.JSONDecodeError:
            continue
        if res.get("script_hash") == digest(s):
            res["stale"] = True
            keep.append(res)
    return keep


def build(out: Path, paths: Sequence[Path], *, bench: Path, jobs: int = 1, timeout: float = SCENE_TIMEOUT,
          keep: Sequence[Path] = ()) -> tuple[Path, list[dict[str, Any]]]:
    """Render ``paths`` (each in a subprocess) and write the index; returns ``(index, results)``.

    ``out`` must be missing, empty or a folder the gallery made (:func:`lightmodel.tools.gallery.outdir.prepare`;
    :class:`~lightmodel.tools.gallery.outdir.OutputFolderError` else).

    ``keep``: further sources whose earlier results in ``out`` are shown too (marked "from an earlier run")
    when their files are unchanged; the page lists them in the order of ``keep``.
    """
    t0 = time.perf_counter()
    out = outdir.prepare(Path(out), force=False)
    results = _run_workers(list(paths), out, max(1, jobs), timeout)
    fresh = {r["name"] for r in results}
    allres = results + earlier_results(out, keep, fresh)
    order: dict[str, int] = {}
    for s in [*keep, *paths]:
        order.setdefault(source_name(s), len(order))
    allres.sort(key=lambda r: order.get(r["name"], 1 << 30))
    index = write_index(out, allres, bench=Path(bench), elapsed=time.perf_counter() - t0)
    return index, results
