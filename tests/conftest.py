"""Fixtures only: the helpers they use are in tests/support/ (test modules import those, never this file)."""

from __future__ import annotations

import os
import sys

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import numpy as np
import pytest
from hypothesis import settings as _hypothesis_settings

from tests.support.gallery import build_subset
from tests.support.render import in_ci, offscreen_plotter, require_gl

# CI runs every property-based test on a fixed, reproducible sequence of examples; on a
# developer's machine they explore new ones on every run.
_hypothesis_settings.register_profile("ci", derandomize=True, database=None)
if in_ci():
    _hypothesis_settings.load_profile("ci")


@pytest.fixture(autouse=True)
def _warnings_said_once_are_said_again_per_test(monkeypatch):
    """lightmodel says some warnings once per process; each test starts as a fresh process would, so
    a test that expects one does not depend on which tests ran before it in the same worker."""
    lighting = sys.modules.get("lightmodel.lighting")
    if lighting is not None:
        monkeypatch.setattr(lighting, "_WARNED", set())


@pytest.fixture(autouse=True, scope="session")
def _close_plotters_at_end():
    """Close every plotter a test left open, while VTK is still alive (quiet exit)."""
    yield
    try:
        import pyvista as pv

        pv.close_all()
    except Exception:  # pragma: no cover
        pass


@pytest.fixture(scope="session")
def gallery_subset(tmp_path_factory):
    """``tests.support.gallery.SUBSET`` built once for the session: ``(index, results)``; tests only read it."""
    require_gl()
    return build_subset(tmp_path_factory.mktemp("gallery"))


@pytest.fixture
def plotter():
    pl = offscreen_plotter()
    yield pl
    pl.close()


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


@pytest.fixture
def broken_fragment_shader(monkeypatch):
    """Every variant's fragment lighting gets a line that does not compile."""
    import lightmodel.backends.shader as shader_mod

    real = shader_mod.assemble

    def broken(key):
        import dataclasses

        a = real(key)  # new Replacements: the ones assemble hands out are shared by every actor of the key
        a["replacements"] = [dataclasses.replace(r, code=r.code + "\n  this_does_not_compile;\n")
                             if r.stage == "fragment" and r.tag == "//VTK::Light::Impl" else r
                             for r in a["replacements"]]
        return a

    monkeypatch.setattr(shader_mod, "assemble", broken)
