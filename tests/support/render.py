"""Offscreen rendering for the tests: plotters through VTK's EGL path, and the OpenGL check.

Under ``CI=true`` a missing OpenGL context fails the run (a silently skipped
rendering test would hide a broken install); elsewhere those tests skip with
the reason (``fail_or_skip``, which the fixed-function oracle's check uses too).
"""

from __future__ import annotations

import os

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import pytest

_GL_STATE: dict = {}


def in_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


def _probe_gl() -> str | None:
    """None when an offscreen OpenGL context renders, else the reason it does not."""
    if "reason" not in _GL_STATE:
        try:
            import pyvista as pv

            pl = pv.Plotter(off_screen=True, window_size=(16, 16))
            pl.add_mesh(pv.Sphere(theta_resolution=4, phi_resolution=4))
            img = pl.screenshot(return_img=True)
            pl.close()
            _GL_STATE["reason"] = None if img is not None and img.size else "screenshot came back empty"
        except Exception as exc:  # pragma: no cover - depends on the machine
            _GL_STATE["reason"] = f"{type(exc).__name__}: {exc}"
    return _GL_STATE["reason"]


def require_gl() -> None:
    """Fail (CI) or skip (elsewhere) when no OpenGL context can be had."""
    reason = _probe_gl()
    if reason is None:
        return
    fail_or_skip(f"no offscreen OpenGL context: {reason}")


def fail_or_skip(msg: str) -> None:
    """Fail the test under ``CI=true`` (a rendering test must not skip there), skip it elsewhere."""
    if in_ci():
        pytest.fail(msg + " (CI=true: rendering tests must not skip)")
    pytest.skip(msg)


def offscreen_plotter(window_size=(200, 200), **kwargs):
    """A pyvista Plotter rendering offscreen, after checking OpenGL works."""
    require_gl()
    import pyvista as pv

    return pv.Plotter(off_screen=True, window_size=window_size, **kwargs)


def grab(pl):
    """Render ``pl`` now and return its image.

    pyvista's ``screenshot`` returns the cached image once the plotter has been
    shown, and ``render`` does nothing before the first show: doing both always
    gives a fresh frame.
    """
    pl.render()
    return pl.screenshot(return_img=True)
