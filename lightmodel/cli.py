"""The ``lightmodel`` command line.

Usage::

    lightmodel render (SCENE.toml | --example NAME) OUTPUT.png [--window-size W H] [--shading S]
                      [--backend B] [--color-space C] [--tolerance T] [-q]
    lightmodel gallery [...]        # lightmodel.tools.gallery.main
    lightmodel bench [...]          # lightmodel.tools.bench.main
    lightmodel explore [...]        # lightmodel.tools.explore.main
    lightmodel --help

The scene file's format, checks and limits are those of
:mod:`lightmodel.scenefile`; ``lightmodel render --help`` shows them.

``render`` ends in one of two ways: the image, one line ``lightmodel: wrote
OUTPUT (W×H)`` on stdout (``-q``: nothing) and exit status 0, or one line
``lightmodel: FILE: line N: [table] key: problem`` on stderr and exit status 2
(a TOML syntax error, an unknown key, an invalid value, a limit passed, a mesh
file that cannot be read, no working OpenGL); no traceback. What VTK prints
while rendering becomes one-line warnings, and an image that shows nothing of
its lighting (one colour) one note. Exit status 1 is kept for lightmodel's own
bugs (one line too, asking for a report).

Importing this module loads neither VTK nor pyvista: ``--help`` is quick,
and a command loads what it uses.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import textwrap
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from . import scenefile
from .glcheck import NoOpenGL, require_opengl
from .options import BACKENDS, COLOR_SPACES, SHADINGS
from .scenefile import EXAMPLES, LIMITS, SceneError, example_scene, load_scene, render_scene
from .argparsing import OneLineParser

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

__all__ = ["main", "SceneError", "load_scene", "render_scene", "EXAMPLES", "require_opengl"]


# --------------------------------------------------------------------------- entry point
#: What pyvista's screenshot writes.
_IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")


def _render_help() -> str:
    doc = scenefile.__doc__
    fmt = doc[doc.index("Top-level keys"):doc.index("Keys left out")].rstrip()
    lim = LIMITS
    limits = (
        "Limits (on what costs time and memory; each message that applies names its limit):\n"
        f"  scene file bytes      at most {lim['scene file bytes']}\n"
        f"  mesh vertices         at most {lim['mesh vertices']} (an example's options or a mesh file)\n"
        f"  resolution per axis   at most {lim['resolution per axis']} (each integer option of an example)\n"
        f"  window side           8 to {lim['window side']} pixels, and at most {lim['window pixels']} "
        "window pixels\n"
        f"  lights                at most {lim['lights']} [[lights]] per scene\n"
        f"  mesh file seconds     at most {lim['mesh file seconds']} s to read a mesh file (in a child process)\n"
        f"  mesh file memory      at most {lim['mesh file memory'] >> 30} GiB more for reading it\n"
        f"  coordinate            positions and points within ±{lim['coordinate']:g}\n"
    )
    mesh_files = doc[doc.index("Mesh files\n"):doc.index("Bundled scenes\n")].rstrip().replace("``", "")
    examples = ("Examples (--example NAME)\n-------------------------\n"
                + textwrap.fill(scenefile.examples_help(), 100) + "\n"
                "A bundled scene renders as its file says; a built-in mesh with the defaults above.")
    exit_doc = ("Exit status: 0, the image and one line naming it (-q: none), or 2 and one line on stderr naming "
                "the file,\nthe line, the [table] key and the problem (also: no working OpenGL). An image of one "
                "colour, which\nshows nothing of its lighting, gets a one-line note naming the likely cause "
                "(still exit 0).")
    return (f"A scene file (TOML)\n-------------------\n{fmt}\n\n{mesh_files}\n\n{examples}\n\n{limits}\n"
            f"{exit_doc}")


def _parser() -> argparse.ArgumentParser:
    p = OneLineParser(
        prog="lightmodel",
        description="The classic ambient/diffuse/specular lighting model on VTK/PyVista meshes.",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    r = sub.add_parser("render", help="render a scene file (TOML) to a PNG image",
                       description="Render a scene file (TOML), or a bundled example, to a PNG image.", epilog=_render_help(),
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("scene", nargs="?", help="the scene file (.toml)")
    r.add_argument("output_file", nargs="?", metavar="OUTPUT", help="the PNG file to write (or -o)")
    r.add_argument("-o", "--output", help="the PNG file to write (an existing file is replaced, whole; a symbolic link is refused)")
    r.add_argument("--example", metavar="NAME",
                   help="a bundled scene or a built-in mesh instead of a scene file (listed below)")
    r.add_argument("-q", "--quiet", action="store_true", help="do not print the name of the file written")
    r.add_argument("--window-size", nargs=2, type=int, metavar=("W", "H"), help="override window_size")
    r.add_argument("--shading", choices=SHADINGS, help="override shading (lightmodel.apply's)")
    r.add_argument("--backend", choices=BACKENDS, help="override backend")
    r.add_argument("--color-space", choices=COLOR_SPACES, help="override color_space")
    r.add_argument("--tolerance", type=float, help="override tolerance (ΔE2000, for shading auto)")
    sub.add_parser("gallery", help="build the gallery (lightmodel.tools.gallery)", add_help=False)
    sub.add_parser("bench", help="run the benchmarks (lightmodel.tools.bench)", add_help=False)
    sub.add_parser("explore", help="an interactive page: lightmodel beside VTK's lighting (lightmodel.tools.explore)",
                   add_help=False)
    return p


def _render(args: argparse.Namespace) -> int:
    if args.example is not None:  # `render --example NAME OUT.png`: the one positional is the output
        if args.scene is not None and args.output_file is not None:
            raise SceneError("--example", "give a scene file or --example NAME, not both")
        args.output_file = args.output_file or args.scene
        args.scene = f"--example {args.example}"
    elif args.scene is None:
        raise SceneError("render", "no scene: give a scene file (.toml) or --example NAME")
    if args.output and args.output_file:
        raise SceneError(args.scene, "give the output file once (OUTPUT or -o/--output), not both")
    output = args.output or args.output_file
    if not output:
        raise SceneError(args.scene, "no output file: give OUTPUT or -o/--output")
    scene = example_scene(args.example) if args.example is not None else load_scene(args.scene)
    if args.window_size:
        try:
            scene["window_size"] = scenefile.check_window_size(list(args.window_size))
        except ValueError as exc:
            raise SceneError(args.scene, f"--window-size: {exc}") from None
    overrides = {"shading": args.shading, "backend": args.backend, "color_space": args.color_space}
    if args.tolerance is not None:
        if not 0 <= args.tolerance <= 100:  # NaN fails too
            raise SceneError(args.scene, f"--tolerance must be a number from 0 to 100 (ΔE2000), got {args.tolerance}")
        overrides["tolerance"] = args.tolerance
    for key, value in overrides.items():
        if value is not None:
            scene[key] = scene["apply"][key] = value
    out = Path(output)
    if out.is_symlink():
        raise SceneError(args.scene, f"the output {scenefile.one_line(out, 120)} is a symbolic link: render never "
                                     "writes through one (name the file itself)")
    if not out.parent.is_dir():
        raise SceneError(args.scene, f"the output folder {scenefile.one_line(out.parent, 120)} does not exist")
    if out.is_dir():
        raise SceneError(args.scene, f"the output {scenefile.one_line(out, 120)} is a folder, not a file name")
    if out.exists() and not out.is_file():
        raise SceneError(args.scene, f"the output {scenefile.one_line(out, 120)} is not a regular file "
                                     "(a named pipe, a device, a socket)")
    if out.suffix.lower() not in _IMAGE_SUFFIXES:
        raise SceneError(args.scene, f"the output {scenefile.one_line(out.name, 80)} must end in "
                                     f"{', '.join(_IMAGE_SUFFIXES)}")
    if not os.access(out.parent, os.W_OK) or (out.exists() and not os.access(out, os.W_OK)):
        raise SceneError(args.scene, f"cannot write {scenefile.one_line(out, 120)}: permission denied")
    require_opengl()  # before the first window: no OpenGL is one line, not VTK's crash
    logged = scenefile.LogRecords()
    root = logging.getLogger()
    root.addHandler(logged)
    notes: list[str] = []
    try:
        with scenefile.CapturedStderr() as captured, warnings.catch_warnings(record=True) as caught:
            img = _render_to(scene, out, notes)
    finally:
        root.removeHandler(logged)
    for w in caught[:3]:
        _print(f"lightmodel: warning: {scenefile.one_line(w.message, 260)}")
    printed = [scenefile.vtk_report(captured.text) or scenefile.one_line(captured.text, 200)] if captured.text.strip() \
        else []
    messages = [m for m in logged.errors + logged.warnings + printed if m]
    if messages:
        more = f" (and {len(messages) - 1} more)" if len(messages) > 1 else ""
        _print(f"lightmodel: warning: VTK: {scenefile.one_line(messages[0], 200)}{more}")
    for note in notes:
        _print(f"lightmodel: note: {scenefile.one_line(out, 100)}: {scenefile.one_line(note, 180)}")
    if not args.quiet:
        height, width = img.shape[:2]
        _print(f"lightmodel: wrote {scenefile.one_line(out, 200)} ({width}×{height})", sys.stdout)
    return 0


def _render_to(scene: dict[str, Any], out: Path, notes: list[str]) -> NDArray[np.uint8]:
    """Render ``scene`` into ``out``: written under a temporary name in its folder, then renamed into place.

    So a killed run leaves no half image under ``out``'s name, and a link planted at ``out`` since it was
    checked is replaced, never written through. An existing regular file ``out`` is replaced (as ``cp`` would).
    """
    import tempfile

    fd, tmp = tempfile.mkstemp(dir=out.parent, prefix=f".{out.stem}.", suffix=out.suffix)  # the suffix: the format
    try:
        mask = os.umask(0)
        os.umask(mask)
        os.fchmod(fd, 0o666 & ~mask)  # the mode a plain file gets (mkstemp's is 0600)
        os.close(fd)
        img = render_scene(scene, tmp, notes=notes)
        os.replace(tmp, out)
        return img
    finally:
        if os.path.lexists(tmp):
            os.unlink(tmp)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (also for ``sys.exit``).

    Examples
    --------
    >>> main(["--help"])  # doctest: +ELLIPSIS
    usage: lightmodel ...
    0
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    _quiet_other_libraries()
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        # No X server: render offscreen through EGL instead of failing on X.
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    if argv and argv[0] in ("gallery", "bench", "explore"):
        import importlib

        module = importlib.import_module(f"lightmodel.tools.{argv[0]}")
        return int(module.main(argv[1:]) or 0)
    def one_line_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                         file: TextIO | None = None, line: str | None = None) -> None:
        _print(f"lightmodel: warning: {scenefile.one_line(message, 260)}")

    previous, warnings.showwarning = warnings.showwarning, one_line_warning
    try:
        return _main(argv)
    finally:
        warnings.showwarning = previous


class _MatplotlibCacheNotice(logging.Filter):
    """Drops matplotlib's notice that it made a temporary cache folder (HOME not writable): it asks nothing of
    a lightmodel user, and a command's stderr is one line per problem."""

    def filter(self, record: logging.LogRecord) -> bool:
        msg = str(record.msg)
        return not (msg.startswith("mkdir -p failed for path") or msg.startswith("Matplotlib created a temporary"))


def _quiet_other_libraries() -> None:
    """Keep other libraries' notices about their own set-up off stderr (installed once per process)."""
    logger = logging.getLogger("matplotlib")
    if not any(isinstance(f, _MatplotlibCacheNotice) for f in logger.filters):
        logger.addFilter(_MatplotlibCacheNotice())


def _print(text: str, file: TextIO | None = None) -> None:
    """One line on stderr (or ``file``), whatever characters the terminal's encoding lacks."""
    file = sys.stderr if file is None else file
    enc = getattr(file, "encoding", None) or "utf-8"
    print(text.encode(enc, "backslashreplace").decode(enc, "replace"), file=file)


def _main(argv: Sequence[str]) -> int:
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return _render(args)
    except SceneError as exc:
        _print(f"lightmodel: {exc}")
        return 2
    except NoOpenGL as exc:
        _print(f"lightmodel: {scenefile.one_line(exc, 280)}")
        return 2
    except KeyboardInterrupt:  # pragma: no cover
        return 130
    except Exception as exc:  # noqa: BLE001 - a bug of lightmodel's: still one line, and status 1
        problem = scenefile.one_line(f"{type(exc).__name__}: {exc}", 200)
        _print(f"lightmodel: {scenefile.one_line(args.scene, 100)}: internal error (please report it): {problem}")
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
