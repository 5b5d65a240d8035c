"""Property-based sweeps over extreme input, across backends (hypothesis).

Domains: shininess 0..1e6, grazing light (N·L crossing 0), zero, tiny and huge
normals, lights exactly on the surface and the eye on the surface, coordinates
up to ±1e8 and scales down to 1e-8, float32 against float64, mirrored and
near-singular (one axis 1e-6 of the others) actor transforms, parallel and
perspective cameras.

Properties:

* :func:`lightmodel.shade` output is finite and in [0, 1] in float32 and
  float64, and float32 agrees with float64 within ``bench_cli.F32_TOL`` where
  the model is continuous (see ``check_shade_extremes``).
* The per-vertex shader (``shading="gouraud"``) agrees with the NumPy
  backend's per-point colours, and the per-fragment shader (``"phong"``) with
  :func:`lightmodel.render_reference`: at least ``RENDER_FRACTION`` (99.5 %)
  of covered pixels within ``RENDER_TOL`` (2) levels of 255. That is the
  documented float32 tolerance: the shader computes in float32 what NumPy
  computes in float64; 8-bit results differ by at most one level except
  where a pixel sits on a discontinuity (the specular cut-off at N·L = 0).
  Cases on that cut-off everywhere (a flattened surface with a light in its
  plane and ns < 1, ``bench_cli.on_cutoff``) are excluded; the one found,
  ``scale=(-1e-8, 1e-14, 1e-8), ns=0, light="grazing"``, is kept below as
  ``test_cutoff_case_is_float32_rounding`` to show what differs there.

The same checks run in ``lightmodel bench``, which reports the cases tried and
failed. Example counts are small (windows 64×64) to keep the suite fast.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

import lightmodel as lm
from conftest import require_gl
from lightmodel import bench_cli
from lightmodel.bench_cli import check_render_agreement, check_shade_extremes, on_cutoff

STRAT = bench_cli._strategies()
FAST = settings(max_examples=50, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
RENDER = settings(max_examples=25, deadline=None, database=None,
                  suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

MIRRORED = dict(scale=(1.0, -1.0, 1.0), angle=0.4, axis=(0, 0, 1), offset=(0.0, 0.0, 0.0), ns=50.0, light="far",
                parallel=False)
NEAR_SINGULAR = dict(MIRRORED, scale=(1.0, 1.0, 1e-6), angle=0.3, axis=(1, 1, 0))
FAR = dict(MIRRORED, scale=(1.0, 1.0, 1.0), offset=(1e8, -5e7, 3e7), ns=1e6, light="grazing")
TINY = dict(MIRRORED, scale=(1e-8, 1e-8, -1e-8), offset=(1e-2, 0.0, 0.0), ns=0.0, light="surface", parallel=True)


@FAST
@given(ns=STRAT["ns"], coord=st.sampled_from([0.0, 1.0, 1e4, 1e8, -1e8]), scale=st.sampled_from([1e-8, 1e-3, 1.0]),
       grazing=st.floats(-1e-3, 1e-3), seed=st.integers(0, 2**31 - 1), at_infinity=st.booleans())
@example(ns=1e6, coord=1e8, scale=1e-3, grazing=0.0, seed=1, at_infinity=False)
@example(ns=0.0, coord=-1e8, scale=1e-8, grazing=1e-300, seed=2, at_infinity=True)
def test_shade_is_finite_in_range_and_float32_matches_float64(ns, coord, scale, grazing, seed, at_infinity):
    rng = np.random.default_rng(seed)
    n = 48
    base = np.array([coord, -coord / 2, coord / 3])
    P = base + scale * rng.normal(size=(n, 3))
    N = rng.normal(size=(n, 3))
    N[:4] = 0.0
    N[4:8] *= 1e-30
    N[8:12] *= 1e30
    N[12:20] = np.array([1.0, 0.0, grazing])
    lights = [lm.AmbientLight(0.3), lm.DirectionalLight((0.0, 0.0, -1.0), intensity=0.7),
              lm.PointLight(tuple(P[20]), intensity=0.5),  # exactly on point 20
              lm.PointLight(tuple(base + scale * np.array([2.0, 3.0, 4.0])), intensity=0.5)]
    m = lm.Material(ambient=0.2, diffuse=0.7, specular=0.8, shininess=ns)
    kw = {"view_direction": (0.0, 0.3, -1.0)} if at_infinity else {"eye": P[21].copy()}  # eye on point 21
    assert check_shade_extremes(P, N, m, lights, **kw) == []


@pytest.mark.parametrize("mode", ["gouraud", "phong"])
@pytest.mark.parametrize("case", [MIRRORED, NEAR_SINGULAR, FAR, TINY], ids=["mirrored", "near-singular", "far", "tiny"])
def test_named_extremes_shader_matches_numpy(mode, case):
    require_gl()
    problems, stats = check_render_agreement(case, mode)
    assert problems == [], (problems, stats)
    assert stats["pixels"] > 200


@RENDER
@given(case=STRAT["case"])
def test_gouraud_shader_matches_numpy_per_point(case):
    require_gl()
    assume(not on_cutoff(case))
    problems, stats = check_render_agreement(case, "gouraud")
    assert problems == [], (problems, stats, case)


@RENDER
@given(case=STRAT["case"])
def test_phong_shader_matches_render_reference(case):
    require_gl()
    assume(not on_cutoff(case))
    problems, stats = check_render_agreement(case, "phong")
    assert problems == [], (problems, stats, case)


def test_cutoff_case_is_float32_rounding():
    """The excluded case: N·L = 0 exactly in float64 at every point, ±1e-8 in the shader's float32, so
    with ns = 0 the specular term (ks·Ls = 0.2, 51 levels) is on for some pixels: the shader and NumPy
    differ only by those levels, nowhere else."""
    require_gl()
    case = dict(scale=(-1e-08, 1e-14, 1e-08), angle=0.0, axis=(0, 0, 1), offset=(0.0, 0.0, 0.0), ns=0.0,
                light="grazing", parallel=False)
    assert on_cutoff(case)
    problems, stats = check_render_agreement(case, "gouraud")
    assert stats["max_diff"] <= 52  # ks·Ls·255 + 1 level of rounding
    assert not on_cutoff(dict(case, ns=1.0))
    assert check_render_agreement(dict(case, ns=1.0), "gouraud")[0] == []
