"""``lightmodel gallery``: build the bundled gallery, or a gallery of your own scenes.

Usage::

    lightmodel gallery [SCENE ...] [--out DIR] [--bench DIR] [--jobs N]

With no ``SCENE`` every bundled scene is rendered. A ``SCENE`` is a bundled
scene's name (or part of one), a scene script (``*.py``), a scene file
(``*.toml``, the ``lightmodel render`` format) or any mesh file
:func:`pyvista.read` opens. Output goes to ``--out`` (default
``./build/gallery``): ``index.html`` with its images; the Trade-offs page
appears when ``--bench`` (default ``./build/bench``) holds ``lightmodel
bench`` output. Exit status 1 when a scene failed (the page says why).

Defines
-------
main
    The command line.
run_script
    The entry point of a scene script run on its own.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from .pages import write_index
from .runner import SCENE_TIMEOUT, build, earlier_results, render_scene
from .sources import SCRIPT_SUFFIX, bundled_scenes, discover, select

__all__ = ["main", "run_script"]


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="lightmodel gallery", description=(__doc__ or "").split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="SCENE: a bundled scene's name or part of one, a scene script (.py), a scene "
                                        "file (.toml) or a mesh file pyvista.read opens.")
    ap.add_argument("scenes", nargs="*", metavar="SCENE", help="what to render (default: every bundled scene)")
    ap.add_argument("--out", default=str(Path("build") / "gallery"), help="output folder (default ./build/gallery)")
    ap.add_argument("--only", action="append", help="bundled scene names (or parts of names), comma-separated")
    ap.add_argument("--jobs", type=int, default=1,
                    help="scenes rendered at once (default 1, so frame times are not disturbed)")
    ap.add_argument("--bench", default=str(Path("build") / "bench"),
                    help="lightmodel bench output for the Trade-offs page (default ./build/bench)")
    ap.add_argument("--scenes", dest="scenes_dir", help="a folder of scene scripts to use instead of the bundled ones")
    ap.add_argument("--timeout", type=float, default=SCENE_TIMEOUT, help="seconds per scene")
    ap.add_argument("--page-only", action="store_true",
                    help="render nothing: rewrite the pages from the scene results already in --out")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    return ap


def _choose(a: argparse.Namespace, library: list[Path]) -> list[Path]:
    """The sources asked for: files named on the command line, and bundled scenes by name."""
    if not library and not a.scenes and not a.only:
        raise SystemExit(f"gallery: no scene scripts found in {a.scenes_dir}")
    files, names = [], list(a.only or [])
    for token in a.scenes:
        p = Path(token)
        if p.is_file():
            files.append(p.resolve())
        elif p.suffix and p.suffix != SCRIPT_SUFFIX or os.sep in token:
            raise SystemExit(f"gallery: no such file: {token}")
        else:
            names.append(token)
    chosen = select(library, names) if names else ([] if files else list(library))
    return list(dict.fromkeys([*chosen, *files]))


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``lightmodel gallery``; returns the exit status (0: every scene rendered)."""
    a = _parser().parse_args(argv)
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")  # offscreen without X
    out = Path(a.out).resolve()
    if a.worker:
        render_scene(Path(a.worker), out)
        return 0
    library = discover(Path(a.scenes_dir)) if a.scenes_dir else bundled_scenes()
    chosen = _choose(a, library)
    if a.page_only:
        results = earlier_results(out, chosen, set())
        for r in results:
            r.pop("stale", None)
        index = write_index(out, results, bench=Path(a.bench))
        print(f"gallery: wrote {index} from {len(results)} earlier scene results", file=sys.stderr)
        return 0 if all(r["status"] == "ok" for r in results) else 1
    own = any(p not in library for p in chosen)
    index, results = build(out, chosen, bench=Path(a.bench), jobs=a.jobs, timeout=a.timeout,
                           keep=() if own else library)
    failed = [r["name"] for r in results if r["status"] != "ok"]
    print(f"gallery: wrote {index}", file=sys.stderr)
    if failed:
        print(f"gallery: {len(failed)} scene(s) failed: {', '.join(failed)} (see the page)", file=sys.stderr)
        return 1
    return 0


def run_script(path: str, argv: Sequence[str] | None = None) -> None:
    """Entry point of a scene script run on its own: render that scene into the gallery folder."""
    args = list(sys.argv[1:] if argv is None else argv)
    raise SystemExit(main([str(Path(path).resolve()), *args]))
