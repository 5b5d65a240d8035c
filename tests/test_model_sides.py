"""Both sides of a surface in one evaluation (lightmodel.model.shade_sides), and the 8-bit colours the
NumPy backend shows (lightmodel.kernel.to_bytes).

The back side is defined as the model with the normals flipped: ``shade_sides`` must equal
``shade_terms(points, normals)`` and ``shade_terms(points, -normals)`` — bit for bit on the compiled
kernel, whose one pass shares the unit vectors and specular factors between the sides, and on the
NumPy path. Then the float32 working dtype against float64 within the float32 bound.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lightmodel as lm
from lightmodel import kernel, model
from lightmodel.model import shade_sides, shade_terms
from tests.support.scenes import lit_points
from tests.support.sweeps import EPS32, near_terminator, scenes, tolerance

ENGINES = ["numpy", "numba"]


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("terms", ["all", "view_independent", "view_dependent"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("viewer", ["eye", "parallel"])
def test_sides_equal_two_evaluations_bit_for_bit(rng, monkeypatch, engine, terms, dtype, viewer):
    monkeypatch.setenv("LIGHTMODEL_ENGINE", engine)
    pts, nrm, col, m, lights = lit_points(rng)
    pts, nrm = pts.astype(dtype), nrm.astype(dtype)
    kw = {"eye": (0.3, -0.2, 5.0)} if viewer == "eye" else {"view_direction": (0.1, 0.2, -1.0)}
    front, back = shade_sides(pts, nrm, m, lights, colors=col, terms=terms, **kw)
    assert front.dtype == back.dtype == dtype
    assert np.array_equal(front, shade_terms(pts, nrm, m, lights, colors=col, terms=terms, **kw))
    assert np.array_equal(back, shade_terms(pts, -nrm, m, lights, colors=col, terms=terms, **kw))
    # Not the same picture: the sides differ wherever a light is on one side only.
    assert not np.array_equal(front, back)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("terms", ["all", "view_independent", "view_dependent"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("viewer", ["eye", "parallel"])
def test_facing_side_is_the_side_whose_normal_faces_the_viewer(rng, monkeypatch, engine, terms, dtype, viewer):
    """shade_facing: the front where N·(eye − P) >= 0 (N·V for a parallel viewer), else the back; bit for bit."""
    monkeypatch.setenv("LIGHTMODEL_ENGINE", engine)
    pts, nrm, col, m, lights = lit_points(rng)
    pts, nrm = pts.astype(dtype), nrm.astype(dtype)
    eye, vd = np.array([0.3, -0.2, 5.0]), np.array([0.1, 0.2, -1.0])
    kw = {"eye": eye} if viewer == "eye" else {"view_direction": vd}
    rgb, facing = model.shade_facing(pts, nrm, m, lights, colors=col, terms=terms, **kw)
    assert rgb.dtype == dtype and facing.dtype == np.bool_ and facing.shape == (len(pts),)
    d = (nrm.astype(float) * ((eye - pts) if viewer == "eye" else -vd)).sum(axis=1)  # slow, in float64
    clear = np.abs(d) > 1e-5 * np.linalg.norm(nrm, axis=1) * (np.linalg.norm(eye - pts, axis=1) if viewer == "eye" else 1)
    assert np.array_equal(facing[clear], d[clear] >= 0)
    assert 0 < facing.sum() < len(pts)  # both sides occur
    want = shade_terms(pts, np.where(facing[:, None], nrm, -nrm), m, lights, colors=col, terms=terms, **kw)
    assert np.array_equal(rgb, want)


def test_facing_needs_a_viewer():
    with pytest.raises(ValueError, match="needs eye or view_direction"):
        model.shade_facing([[0, 0, 0]], [[0, 0, 1]], lm.Material(), lm.PointLight((0, 0, 1)),
                           terms="view_independent")


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes(), st.sampled_from(["all", "view_dependent"]))
def test_kernel_sides_over_the_oracle_sweep(scene, terms):
    """Every scene of the oracle sweep (degenerate normals, lights on the surface, ns from 0 to 1e6)."""
    pts, normals, m, lights, eye = scene
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("LIGHTMODEL_ENGINE", "numba")
        for dt in (np.float32, np.float64):
            p, n = pts.astype(dt), normals.astype(dt)
            front, back = shade_sides(p, n, m, lights, eye=eye, terms=terms)
            assert np.array_equal(front, shade_terms(p, n, m, lights, eye=eye, terms=terms))
            assert np.array_equal(back, shade_terms(p, -n, m, lights, eye=eye, terms=terms))


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_float32_working_dtype_within_the_float32_bound(scene):
    """``dtype=float32`` on float64 points: within the float32 bound of the float64 result.

    Normals are rounded to float32 (a component below float32's range is 0 there), so the
    float64 result is taken with those rounded normals; positions keep float64 up to the origin.
    """
    pts, normals, m, lights, eye = scene
    want = shade_terms(pts, normals.astype(np.float32).astype(np.float64), m, lights, eye=eye, terms="all")
    got, _ = shade_sides(pts, normals, m, lights, eye=eye, dtype=np.float32)
    assert got.dtype == np.float32
    tol = tolerance(pts, m, lights, eye, EPS32)
    exempt = near_terminator(pts, normals, lights, EPS32)  # N·L within rounding of 0: the side may flip
    err = np.abs(got - want).max(axis=1)
    assert np.all((err <= tol) | exempt), (err.max(), tol.min())


def test_validate_false_still_checks_the_small_inputs_and_the_shapes(rng):
    pts, nrm, col, m, lights = lit_points(rng, 10)
    with pytest.raises(ValueError, match="eye"):
        shade_sides(pts, nrm, m, lights, eye=(np.nan, 0, 1), validate=False)
    with pytest.raises(ValueError, match="normals"):
        shade_sides(pts, nrm[:5], m, lights, eye=(0, 0, 1), validate=False)
    with pytest.raises(ValueError, match="normals"):
        shade_sides(pts, np.array([[np.nan, 0, 1]] * 10), m, lights, eye=(0, 0, 1))  # validated by default
    with pytest.raises(ValueError, match="dtype"):
        shade_sides(pts, nrm, m, lights, eye=(0, 0, 1), dtype=np.int32)
    with pytest.raises(ValueError, match="terms"):
        shade_sides(pts, nrm, m, lights, eye=(0, 0, 1), terms="specular")


def test_linear_light_sides(rng):
    pts, nrm, col, m, lights = lit_points(rng, 1000)
    front, back = shade_sides(pts, nrm, m, lights, eye=(0, 0, 5), colors=col, color_space="linear")
    assert np.array_equal(front, lm.shade(pts, nrm, m, lights, eye=(0, 0, 5), colors=col, color_space="linear"))
    assert np.array_equal(back, lm.shade(pts, -nrm, m, lights, eye=(0, 0, 5), colors=col, color_space="linear"))


# ----------------------------------------------------------------------------- 8-bit colours
def bytes_by_hand(a, b):
    """The definition, one value at a time: float32 sum, clamp, times 255, round half to even."""
    out = np.empty(a.shape, np.uint8)
    for idx in np.ndindex(a.shape):
        v = min(max(np.float32(a[idx] + b[idx]), np.float32(0)), np.float32(1)) * np.float32(255)
        out[idx] = int(np.rint(v))
    return out


@pytest.mark.parametrize("fused", [True, False])
def test_to_bytes(rng, monkeypatch, fused):
    if not fused:
        monkeypatch.setattr(kernel, "available", lambda: False)
    a = rng.uniform(-0.3, 1.3, (2000, 3)).astype(np.float32)
    b = rng.uniform(-0.2, 0.6, (2000, 3))
    a[:20] = (np.arange(20, dtype=np.float32) * np.float32(0.5 / 255))[:, None]  # near halves
    b[:20] = 0.0
    out = np.full(a.shape, 7, np.uint8)
    kernel.to_bytes(a, b, out)
    assert np.array_equal(out, bytes_by_hand(a, b))
    with pytest.raises(ValueError, match="uint8"):
        kernel.to_bytes(a, b, np.empty(a.shape, np.float32))


def test_engines_agree_on_sides(rng, monkeypatch):
    pts, nrm, col, m, lights = lit_points(rng, 5000)
    got = {}
    for engine in ENGINES:
        monkeypatch.setenv("LIGHTMODEL_ENGINE", engine)
        got[engine] = shade_sides(pts, nrm, m, lights, eye=(0, 0, 5), colors=col)
    for side in (0, 1):
        np.testing.assert_allclose(got["numba"][side], got["numpy"][side], atol=1e-12)
    assert model.ENGINES == ("auto", "numba", "numpy")
