"""Shared fixtures: offscreen plotters through VTK's EGL path.

Under ``CI=true`` a missing OpenGL context fails the run (a silently skipped
rendering test would hide a broken install); elsewhere those tests skip with
the reason.
"""

from __future__ import annotations

import os

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import numpy as np
import pytest
from hypothesis import settings as _hypothesis_settings

# CI runs every property-based test on a fixed, reproducible sequence of examples; on a
# developer's machine they explore new ones on every run.
_hypothesis_settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
    _hypothesis_settings.load_profile("ci")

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
    msg = f"no offscreen OpenGL context: {reason}"
    if in_ci():
        pytest.fail(msg + " (CI=true: rendering tests must not skip)")
    pytest.skip(msg)


def offscreen_plotter(window_size=(200, 200), **kwargs):
    """A pyvista Plotter rendering offscreen, after checking OpenGL works."""
    require_gl()
    import pyvista as pv

    return pv.Plotter(off_screen=True, window_size=window_size, **kwargs)


@pytest.fixture(autouse=True, scope="session")
def _close_plotters_at_end():
    """Close every plotter a test left open, while VTK is still alive (quiet exit)."""
    yield
    try:
        import pyvista as pv

        pv.close_all()
    except Exception:  # pragma: no cover
        pass


@pytest.fixture
def plotter():
    pl = offscreen_plotter()
    yield pl
    pl.close()


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


def grab(pl):
    """Render ``pl`` now and return its image.

    pyvista's ``screenshot`` returns the cached image once the plotter has been
    shown, and ``render`` does nothing before the first show: doing both always
    gives a fresh frame.
    """
    pl.render()
    return pl.screenshot(return_img=True)


@pytest.fixture
def broken_fragment_shader(monkeypatch):
    """Every variant's fragment lighting gets a line that does not compile."""
    import lightmodel.backends.shader as shader_mod

    real = shader_mod.assemble

    def broken(key):
        a = real(key)
        for r in a["replacements"]:
            if r.stage == "fragment" and r.tag == "//VTK::Light::Impl":
                object.__setattr__(r, "code", r.code + "\n  this_does_not_compile;\n")
        return a

    monkeypatch.setattr(shader_mod, "assemble", broken)
