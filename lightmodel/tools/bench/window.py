"""Pixels and frame times of a render window, for the benchmarks.

Defines
-------
read_window
    The RGB pixels of a render window after a render (row 0 at the top).
grab
    Render, then :func:`read_window`.
frame_ms
    The wall time of one frame (``Render`` then ``WaitForCompletion``), in ms.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ...plumbing import read_window

__all__ = ["read_window", "grab", "frame_ms"]


def grab(pl: Any) -> np.ndarray:
    """Render the plotter's window and read its pixels."""
    pl.ren_win.Render()
    return read_window(pl.ren_win)


def frame_ms(pl: Any) -> float:
    """Milliseconds of one frame of the plotter's window."""
    win = pl.ren_win
    t0 = time.perf_counter()
    win.Render()
    win.WaitForCompletion()
    return 1000 * (time.perf_counter() - t0)
