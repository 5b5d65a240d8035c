"""``lightmodel explore``: lightmodel beside VTK's lighting, live, in a web page (trame).

Usage::

    lightmodel explore [SCENE.toml | MESH_FILE | --example NAME] [--port N] [--no-browser]
                       [--save PATH] [--force] [--host HOST]

Serves a page on 127.0.0.1 (a free port unless ``--port``) and prints its URL,
which carries a secret made for this run: only that page can drive the
explorer (a WebSocket from another site, or without the secret, is refused).
It opens a browser on that URL when there is a display (``--no-browser``
never does). ``--host`` listens elsewhere, only when given (``TRAME_ARGS`` and
trame's other settings do not change it): then anyone who can reach the
address and learns the URL controls the explorer. The page shows the scene lit by lightmodel beside the same scene lit by VTK's
built-in lighting (its closest equivalent: see the notes under the views),
rendered on the server (lightmodel's shaders run there) with one camera for
both: drag either view.

Controls: the material's ka, kd, ks (colour and coefficient), shininess
(0, or a log scale from 0.1 to 1e6) and specular model (phong or blinn); the
lights (type, position or direction, La, Ld, Ls, intensity, colour
temperature, frame; a hemisphere light's sky and ground colours and up;
add and remove); shading
(lightmodel's default, phong, gouraud, flat, auto with its ΔE tolerance),
backend and colour space. Readouts: the frame time of each view; the
CIEDE2000 mean/p95/max of the lightmodel view against its per-pixel NumPy
reference (computed after the controls rest, never while they move); the
mode ``auto`` picks; the size of the shader variant. "Save scene" writes a
scene file that ``lightmodel render`` draws as the lightmodel view is drawn
(camera included), to ``--save PATH`` or ``./lightmodel-scene.toml`` in the
folder it was started from (the page cannot choose another); an existing
file is replaced only once the page's "Replace it" confirms it, or with
``--force``.

Needs the ``explore`` extra (``pip install 'lightmodel[explore]'``): without
it, one line saying so and exit status 2. A bad scene or mesh file is reported
as ``lightmodel render`` reports it (one line, exit status 2).

Defines
-------
main
    The command line.
EXTRA_PACKAGES
    What the ``explore`` extra installs: a missing one is reported as the
    extra, in one line.
"""

from __future__ import annotations

import argparse
import errno
import os
import socket
import sys
from collections.abc import Sequence
from pathlib import Path

from lightmodel import scenefile

__all__ = ["main", "EXTRA_PACKAGES"]

#: The top-level packages the ``explore`` extra brings (a missing one is named as the extra).
EXTRA_PACKAGES = ("trame", "trame_server", "trame_client", "trame_common", "trame_vuetify", "trame_pyvista",
                  "trame_vtk", "trame_rca", "wslink", "aiohttp", "msgpack")
EXTRA_HINT = "pip install 'lightmodel[explore]'"


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="lightmodel explore", description=__doc__.split("\n\n")[0])
    p.add_argument("scene", nargs="?", help="a scene file (.toml, as `lightmodel render` reads) or a mesh file")
    p.add_argument("--example", metavar="NAME",
                   help=f"a bundled scene or a built-in mesh instead ({scenefile.examples_help()})")
    p.add_argument("--port", type=int, default=0, help="the port on 127.0.0.1 (default: a free one)")
    p.add_argument("--no-browser", action="store_true",
                   help="do not open a browser (the default without a display)")
    p.add_argument("--save", metavar="PATH", type=Path, default=None,
                   help="where Save scene writes (default: ./lightmodel-scene.toml); the page cannot change it")
    p.add_argument("--force", action="store_true",
                   help="let Save scene replace an existing file without asking in the page")
    p.add_argument("--host", default=None,
                   help="listen on this interface instead of 127.0.0.1 (e.g. 0.0.0.0): anyone who can reach it "
                        "and learns the URL controls the explorer")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``lightmodel explore``; returns the exit status.

    Examples
    --------
    >>> main(["--example", "teapot"])
    2
    """
    from lightmodel.scenefile import SceneError

    args = _parser().parse_args(sys.argv[1:] if argv is None else argv)
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    if args.scene is None and args.example is None:
        args.example = "sphere"
    if args.scene is not None and args.example is not None:
        print("lightmodel explore: give a scene or mesh file, or --example NAME, not both", file=sys.stderr)
        return 2
    if not 0 <= args.port <= 65535:
        print(f"lightmodel explore: --port must be 0..65535, got {args.port}", file=sys.stderr)
        return 2
    if args.host is not None and not args.host.strip():
        print("lightmodel explore: --host must name an interface, got ''", file=sys.stderr)
        return 2
    from .saving import DEFAULT_NAME, SaveTarget, check_target

    save = Path.cwd() / DEFAULT_NAME if args.save is None else args.save
    problem = None if args.save is None else check_target(save)  # the default is checked when the page saves
    if problem is not None:
        print(f"lightmodel explore: {problem}", file=sys.stderr)
        return 2
    try:
        from .app import serve  # imports trame
    except ModuleNotFoundError as exc:
        if (exc.name or "").split(".")[0] not in EXTRA_PACKAGES:
            raise
        print(f"lightmodel explore: needs the explore extra, {EXTRA_HINT} (no module {exc.name!r})",
              file=sys.stderr)
        return 2
    try:
        from .scene import scene_from_argument

        scene = scene_from_argument(args.scene, example=args.example)
    except SceneError as exc:
        print(f"lightmodel: {exc}", file=sys.stderr)
        return 2
    from lightmodel.glcheck import NoOpenGL, require_opengl

    try:
        require_opengl()  # before the server starts: no OpenGL is one line, not a crash in the first render
    except NoOpenGL as exc:
        print(f"lightmodel explore: {exc}", file=sys.stderr)
        return 2
    open_browser = not args.no_browser and bool(os.environ.get("DISPLAY") or sys.platform in ("darwin", "win32"))
    try:
        serve(scene, port=args.port, host=args.host, save=SaveTarget(save, force=args.force),
              open_browser=open_browser)
    except OSError as exc:  # binding: the port taken or not allowed, the --host unknown or not this machine's
        if not isinstance(exc, socket.gaierror) and exc.errno not in (errno.EADDRINUSE, errno.EADDRNOTAVAIL,
                                                                       errno.EACCES):
            raise
        where = f"{args.host or '127.0.0.1'}:{args.port}"
        print(f"lightmodel explore: cannot listen on {where} (--host/--port): {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    return 0
