"""``lightmodel bench``: measure the speed/accuracy grid into ``--out`` (default ``./build/bench``).

Defines
-------
main
    The command line (see :mod:`lightmodel.tools.bench.grid` for what is
    measured and :func:`lightmodel.tools.bench.campaign.run` for the files).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from .campaign import run
from .grid import SCENES
from .sweeps import MissingExtra

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="lightmodel bench", description=(__doc__ or "").splitlines()[0])
    p.add_argument("--quick", action="store_true", help="fewer sizes and scenes (1-2 minutes)")
    p.add_argument("--out", default=str(Path("build") / "bench"), help="output folder (default ./build/bench)")
    p.add_argument("--sizes", type=float, nargs="+", help="target vertex counts")
    p.add_argument("--shininess", type=float, nargs="+")
    p.add_argument("--scenes", nargs="+", choices=SCENES)
    p.add_argument("--window", type=int, nargs=2, metavar=("W", "H"))
    p.add_argument("--rounds", type=int, help="interleaved timing rounds (median over them)")
    p.add_argument("--examples", type=int,
                   help="hypothesis examples per property sweep (0: no sweeps; they need the 'bench' extra)")
    p.add_argument("--tolerance", type=float, default=1.0, help="ΔE tolerance of shading='auto' (default 1)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``lightmodel bench``; returns the exit status (2: an option or extra is missing)."""
    a = _parser().parse_args(argv)
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")  # offscreen without X
    try:
        run(Path(a.out), quick=a.quick, sizes=None if a.sizes is None else [int(s) for s in a.sizes],
            shininess=a.shininess, scenes=a.scenes, window=a.window, rounds=a.rounds, examples=a.examples,
            tolerance=a.tolerance, progress=sys.stderr.isatty())
    except MissingExtra as exc:
        print(f"lightmodel bench: {exc}", file=sys.stderr)
        return 2
    return 0
