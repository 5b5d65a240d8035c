"""The benchmarks, as a tool: ``lightmodel bench`` (the grid, or one micro-benchmark) and the frame-rate benchmark.

Modules, by job
---------------
grid
    What is measured: the scenes, contenders and one grid point.
campaign
    ``run``: the grid, the sweeps, and the files written under ``--out``.
summary
    The Pareto front, the plot and the shape checks.
sweeps, oracles
    The property sweeps (hypothesis, the ``bench`` extra) and the oracles
    they run, also used by the test suite.
framerate
    Shader frame rates beside VTK's built-in lighting
    (``python -m lightmodel.tools.bench.framerate``).
browser
    Frame times of lightmodel's live vtk.js pages beside vtk.js's own
    lighting, in headless Chromium
    (``python -m lightmodel.tools.bench.browser``).
window
    Pixels and frame times of a render window.
micro
    The micro-benchmarks, ``lightmodel bench shade|compile|numpy-backend|dask-disk``:
    :func:`lightmodel.shade` against a plain transcription, shader compile cost
    against the light count, the NumPy backend against VTK's frame, dask
    arrays from disk.
meshread
    What reading a scene's mesh file in a child process costs, against
    reading it in-process (``python -m lightmodel.tools.bench.meshread``).
cli
    The command line.
names
    The grid's scene names and the micro-benchmarks' names, without VTK (for the command's help).

The names below load on first use (PEP 562), so ``lightmodel bench --help``
imports neither VTK nor pyvista.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .campaign import run
    from .cli import main
    from .grid import COLUMNS, CONTENDERS, VTK_MAX_POWER
    from .summary import pareto_front

__all__ = ["main", "run", "COLUMNS", "CONTENDERS", "VTK_MAX_POWER", "pareto_front"]

#: The module each public name comes from.
_FROM = {"main": "cli", "run": "campaign", "COLUMNS": "grid", "CONTENDERS": "grid", "VTK_MAX_POWER": "grid",
         "pareto_front": "summary"}


def __getattr__(name: str) -> Any:
    if name in _FROM:
        value = getattr(importlib.import_module(f"{__name__}.{_FROM[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
