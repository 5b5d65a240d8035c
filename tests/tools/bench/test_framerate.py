"""lightmodel.tools.bench.framerate: the contenders run (no time is asserted)."""

from __future__ import annotations

import numpy as np

from lightmodel.tools.bench import framerate
from tests.support.render import require_gl


def test_dropin_and_shadow_rows_run():
    """``dropin`` is plain ``lm.apply`` on the drawn actor, on the shader backend, with and without VTK's
    shadow pass; each contender gets one frame time per run."""
    require_gl()
    for shadows in (False, True):
        times, comps, covered = framerate.run_grid_point(300, (64, 48), 2, ["empty", "vtk", "vtk-again", "phong", "dropin"],
                                                         runs=2, frames=1, shadows=shadows)
        assert set(times) == {"empty", "vtk", "vtk-again", "phong", "dropin"}
        assert all(len(t) == 2 and np.isfinite(t).all() for t in times.values())
        # one program each; VTK's shadow pass draws each actor with programs of its own too (the same for both)
        assert comps["dropin"] == comps["phong"] and (comps["dropin"] == 1) is not shadows
        assert 0 < covered < 64 * 48


def test_bootstrap_interval_holds_the_median():
    m, lo, hi = framerate.bootstrap_median_ci([1.0, 2.0, 3.0, 4.0, 100.0])
    assert m == 3.0 and lo <= m <= hi and hi <= 100.0
