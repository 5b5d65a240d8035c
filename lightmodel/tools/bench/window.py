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

__all__ = ["read_window", "grab", "frame_ms"]


def read_window(win: Any) -> np.ndarray:
    """The RGB pixels of a render window after a render, row 0 at the top, uint8 (the back buffer)."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Modified()
    w2i.Update()
    img = w2i.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)
    return a[::-1, :, :3].copy()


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
