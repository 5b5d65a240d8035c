"""``lightmodel bench``: measure the speed/accuracy grid into ``--out`` (default ``./build/bench``).

``lightmodel bench NAME [...]`` runs one of the micro-benchmarks instead
(NAME one of :data:`~lightmodel.tools.bench.names.MICRO`: ``shade``,
``compile``, ``numpy-backend``, ``dask-disk``; see
:mod:`lightmodel.tools.bench.micro`), which print their figures and write
nothing.

The property sweeps at the end need hypothesis (the ``bench`` extra). Without
it, a run measures the grid, says in one line that the sweeps were skipped
and how to add them, and exits 0; asking for them (``--examples N``, N > 0)
without it is exit status 2 and one line naming the extra, before anything is
measured.

Defines
-------
main
    The command line (see :mod:`lightmodel.tools.bench.grid` for what is
    measured and :func:`lightmodel.tools.bench.campaign.run` for the files;
    a first argument naming a micro-benchmark goes to
    :func:`lightmodel.tools.bench.micro.main`).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from ...argparsing import OneLineParser
from .names import MICRO, SCENES

__all__ = ["main"]

#: The one line a run without hypothesis prints before measuring.
SKIPPED = ("lightmodel bench: the property sweeps are skipped (they need hypothesis: pip install "
           "'lightmodel[bench]'); measuring the grid only")


def _parser() -> argparse.ArgumentParser:
    p = OneLineParser(prog="lightmodel bench", description=(__doc__ or "").splitlines()[0],
                                epilog="The property sweeps need the 'bench' extra (pip install 'lightmodel[bench]'); "
                                       "without it they are skipped, with one line saying so. "
                                       f"lightmodel bench NAME [...] runs one micro-benchmark instead, NAME one of "
                                       f"{', '.join(MICRO)} (lightmodel bench NAME --help).")
    p.add_argument("--quick", action="store_true",
                   help="fewer sizes and scenes: about 20 s on 2 idle CPU cores with Mesa's llvmpipe (measured "
                        "15-18 s), several minutes on a busy machine")
    p.add_argument("--out", default=str(Path("build") / "bench"), help="output folder (default ./build/bench)")
    p.add_argument("--sizes", type=float, nargs="+", help="target vertex counts")
    p.add_argument("--shininess", type=float, nargs="+")
    p.add_argument("--scenes", nargs="+", choices=SCENES)
    p.add_argument("--window", type=int, nargs=2, metavar=("W", "H"))
    p.add_argument("--rounds", type=int, help="interleaved timing rounds (median over them)")
    p.add_argument("--examples", type=int,
                   help="hypothesis examples per property sweep (0: no sweeps; more than 0 needs the 'bench' extra)")
    p.add_argument("--tolerance", type=float, default=1.0, help="ΔE tolerance of shading='auto' (default 1)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``lightmodel bench``; returns the exit status (2: an option or an extra asked for is missing).

    With a first argument in :data:`~lightmodel.tools.bench.names.MICRO`, that micro-benchmark runs
    (:func:`lightmodel.tools.bench.micro.main`) instead of the grid.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in MICRO:
        from .micro import main as micro

        return micro(argv)
    parser = _parser()
    if argv and not argv[0].startswith("-"):
        parser.error(f"no benchmark named {argv[0]!r}: a NAME is one of {', '.join(MICRO)}; "
                     "without one, lightmodel bench measures the grid")
    a = parser.parse_args(argv)
    if a.examples is not None and a.examples < 0:
        parser.error(f"--examples must be 0 or more, got {a.examples}")
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")  # offscreen without X
    from ...glcheck import NoOpenGL, require_opengl
    from .sweeps import MissingExtra, require_hypothesis

    examples = a.examples
    if examples != 0:
        try:
            require_hypothesis()
        except MissingExtra as exc:
            if examples is not None:  # asked for: say so before measuring anything
                print(f"lightmodel bench: {exc}", file=sys.stderr)
                return 2
            print(SKIPPED, file=sys.stderr)
            examples = 0
    try:
        require_opengl()
    except NoOpenGL as exc:
        print(f"lightmodel bench: {exc}", file=sys.stderr)
        return 2
    from .campaign import run

    try:
        run(Path(a.out), quick=a.quick, sizes=None if a.sizes is None else [int(s) for s in a.sizes],
            shininess=a.shininess, scenes=a.scenes, window=a.window, rounds=a.rounds, examples=examples,
            tolerance=a.tolerance, progress=sys.stderr.isatty())
    except MissingExtra as exc:
        print(f"lightmodel bench: {exc}", file=sys.stderr)
        return 2
    return 0
