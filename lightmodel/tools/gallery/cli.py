"""``lightmodel gallery``: build the bundled gallery, or a gallery of your own scenes.

Usage::

    lightmodel gallery [SCENE ...] [--out DIR] [--force] [--bench DIR] [--jobs N]

With no ``SCENE`` every bundled scene is rendered. A ``SCENE`` is a bundled
scene's name (or part of one), a scene script (``*.py``), a scene file
(``*.toml``, the ``lightmodel render`` format) or any mesh file
:func:`pyvista.read` opens. Output goes to ``--out`` (default
``./build/gallery``): ``index.html`` with its images; the Trade-offs page
appears when ``--bench`` (default ``./build/bench``) holds ``lightmodel
bench`` output.

``--out`` must be missing, empty, or a folder an earlier run made; another
folder is refused unless ``--force`` (which first empties it: see
:mod:`lightmodel.tools.gallery.outdir`). Nothing is written outside it, or
through a link inside it. Exit status 0 when every scene rendered (a line
says when an image came out one colour, and why that is likely), 1 when a
scene failed (the page says why), 2 with one line when the command cannot
run (a refused ``--out``, a source that is not a file, no working OpenGL:
:func:`lightmodel.glcheck.require_opengl`, checked before ``--out`` is
touched or any scene starts).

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

from ...glcheck import NoOpenGL, require_opengl
from .outdir import OutputFolderError, prepare
from .pages import write_index
from .runner import SCENE_TIMEOUT, build, die_with_parent, earlier_results, render_scene
from .sources import SCRIPT_SUFFIX, SourceError, bundled_scenes, check_source, discover, select

__all__ = ["main", "run_script", "MAX_TIMEOUT"]

#: The longest ``--timeout`` (seconds per scene).
MAX_TIMEOUT = 86400.0


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="lightmodel gallery", description=(__doc__ or "").split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="SCENE: a bundled scene's name or part of one, a scene script (.py), a scene "
                                        "file (.toml) or a mesh file pyvista.read opens.")
    ap.add_argument("scenes", nargs="*", metavar="SCENE", help="what to render (default: every bundled scene)")
    ap.add_argument("--out", default=str(Path("build") / "gallery"),
                    help="output folder (default ./build/gallery): missing, empty, or one an earlier run made")
    ap.add_argument("--force", action="store_true",
                    help="empty --out first, even a folder lightmodel gallery did not make (never the working "
                         "folder or one above it, nor one holding the scenes)")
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
    ap.add_argument("--parent", type=int, help=argparse.SUPPRESS)
    return ap


def _choose(a: argparse.Namespace, library: list[Path]) -> list[Path]:
    """The sources asked for: files named on the command line, and bundled scenes by name."""
    if not library and not a.scenes and not a.only:
        raise SourceError(f"no scene scripts found in {a.scenes_dir}")
    files, names = [], list(a.only or [])
    for token in a.scenes:
        p = Path(token)
        looks_like_a_path = os.sep in token or bool(p.suffix) and p.suffix != SCRIPT_SUFFIX
        if looks_like_a_path or os.path.lexists(p) and not p.is_dir():
            files.append(check_source(token))
        else:
            names.append(token)
    chosen = select(library, names) if names else ([] if files else list(library))
    return list(dict.fromkeys([*chosen, *files]))


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``lightmodel gallery``; returns the exit status (0: every scene rendered; 2: refused, one line)."""
    a = _parser().parse_args(argv)
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")  # offscreen without X
    if a.worker:
        if a.parent is not None:
            die_with_parent(a.parent, a.timeout)
        render_scene(Path(a.worker), Path(a.out))
        return 0
    try:
        return _run(a)
    except (OutputFolderError, SourceError, NoOpenGL) as exc:
        print(f"gallery: {exc}", file=sys.stderr)
        return 2


def _run(a: argparse.Namespace) -> int:
    if not (0 < a.timeout <= MAX_TIMEOUT):
        raise SourceError(f"--timeout must be a number of seconds above 0 and at most {MAX_TIMEOUT:g}, got {a.timeout:g}")
    if a.jobs < 1:
        raise SourceError(f"--jobs must be 1 or more, got {a.jobs}")
    if a.force and a.page_only:
        raise OutputFolderError("--force with --page-only would remove the results the pages are made from")
    library = discover(Path(a.scenes_dir)) if a.scenes_dir else bundled_scenes()
    chosen = _choose(a, library)
    inputs = [*chosen, Path(a.bench)] + ([Path(a.scenes_dir)] if a.scenes_dir else [])
    if not a.page_only:
        require_opengl()  # here, in the parent: no OpenGL is one line before --out is touched or a worker starts
    out = prepare(Path(a.out), force=a.force, inputs=inputs)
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
