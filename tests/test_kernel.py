"""The compiled kernel (lightmodel.kernel) against the NumPy model, the definition.

Both are bounded by the same derived error bound against the exact value
(``sweeps.tolerance``; tests/test_model.py runs its oracle sweeps on both
engines), so they may differ by at most twice that bound. The sweeps here add
what the oracle sweep does not draw: per-point colours, the partial terms, spot
lights and attenuation.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lightmodel as lm
from lightmodel import kernel, model
from tests.support.scalar_reference import shade_point
from tests.support.scenes import lit_points
from tests.support.sweeps import EPS32, EPS64, near_terminator, scenes, tolerance


def run(engine, points, normals, material, lights, eye=None, view_direction=None, colors=None, terms="all"):
    args = model._validate(points, normals, material, lights, eye, view_direction, colors)
    return model._run(*args, terms=terms, engine=engine)


def test_kernel_is_available_here():
    # The test extra installs numba (through the ``fast`` extra): the kernel must really be tested.
    assert kernel.available()


# ----------------------------------------------------------------------------- property sweeps
@st.composite
def falloff_scenes(draw):
    """The oracle sweep's scenes, with point lights turned into spots or attenuated lights, and colours."""
    pts, normals, m, lights, eye = draw(scenes())
    centre = pts.mean(axis=0)
    scale = max(float(np.ptp(pts, axis=0).max()), 1e-6)
    out = []
    for light in lights:
        if light.kind == "point":
            how = draw(st.sampled_from(["plain", "spot", "attenuated"]))
            common = dict(ambient=light.La, diffuse=light.Ld, specular=light.Ls, intensity=light.intensity)
            if how == "spot":
                aim = centre - np.array(light.position)
                if np.abs(aim).max() == 0:
                    aim = np.array([0.0, 0.0, -1.0])
                axis = aim / np.abs(aim).max() + np.array(draw(st.tuples(*[st.floats(-0.5, 0.5)] * 3)))
                light = lm.SpotLight(light.position, tuple(axis), cone_angle=draw(st.floats(5, 80)),
                                     exponent=draw(st.sampled_from([0.0, 0.5, 1.0, 8.0, 64.0])), **common)
            elif how == "attenuated":
                # terms are 0 or >= ATTENUATION_MIN (lm.PointLight refuses 0 < a < 1e-300): no subnormal draws
                term = st.one_of(st.just(0.0), st.floats(1e-6, 1))
                att = (draw(st.floats(0.5, 2)), draw(term) / scale, draw(term) / scale**2)
                light = lm.PointLight(light.position, attenuation=att, **common)
        out.append(light)
    colors = np.array(draw(st.lists(st.tuples(*[st.floats(0, 1)] * 3), min_size=len(pts), max_size=len(pts))))
    return pts, normals, m, out, eye, colors


def falloff_tolerance(pts, m, lights, origin, eps):
    """``sweeps.tolerance`` with each spot or attenuated light counted as a point light of a larger intensity.

    An attenuated light's factor is at most 1/a0 and has the relative error of
    the distance (about that of its direction); a spot's factor ``cd^e`` moves
    by at most ``max(e, e/cos(cone))`` times the direction error of L. Scaling
    the light's intensity by ``fmax·(2 + e/cos(cone))`` covers both.
    """
    proxies = []
    for l in lights:
        if l.kind in ("point", "spot"):
            fmax = 1.0 / l.attenuation[0]
            e = getattr(l, "exponent", 0.0) / math.cos(math.radians(getattr(l, "cone_angle", 0.0)))
            proxies.append(lm.PointLight(l.position, ambient=l.La, diffuse=l.Ld, specular=l.Ls,
                                         intensity=l.intensity * fmax * (2 + e)))
        else:
            proxies.append(l)
    return tolerance(pts, m, proxies, origin, eps)


def near_cone_edge(pts, lights, eps):
    """Points whose −L·axis equals cos(cone) within rounding: inside/outside may flip there."""
    out = np.zeros(len(pts), bool)
    for l in lights:
        if l.kind != "spot":
            continue
        D = pts - np.asarray(l.position)
        d = np.linalg.norm(D, axis=1)
        a = np.asarray(l.direction) / np.linalg.norm(l.direction)
        cd = np.divide(D @ a, d, out=np.zeros_like(d), where=d > 0)
        kappa = 1 + np.linalg.norm(pts, axis=1) / np.maximum(d, 1e-300)
        out |= np.abs(cd - math.cos(math.radians(l.cone_angle))) < 1e4 * eps * kappa
    return out


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(falloff_scenes(), st.sampled_from(["all", "view_independent", "view_dependent"]), st.booleans())
def test_kernel_matches_numpy_model(scene, terms, parallel):
    pts, normals, m, lights, eye, colors = scene
    kw = dict(view_direction=(-0.3, 0.2, -1.0)) if parallel else dict(eye=eye)
    origin = pts.mean(axis=0) if parallel else eye
    for dtype, eps in ((np.float64, EPS64), (np.float32, EPS32)):
        p, n = pts.astype(dtype), normals.astype(dtype)
        want = run("numpy", p, n, m, lights, colors=colors, terms=terms, **kw)
        got = run("numba", p, n, m, lights, colors=colors, terms=terms, **kw)
        assert got.dtype == want.dtype == dtype
        assert np.all(np.isfinite(got))
        tol = 2 * falloff_tolerance(p.astype(float), m, lights, origin, eps)
        if terms != "all":  # unclamped partial terms: the bound is relative to the term's size
            tol = tol * np.maximum(1.0, np.abs(want).max(axis=1))
        err = np.abs(got - want).max(axis=1)
        exempt = near_terminator(p.astype(float), n.astype(float), lights, eps) | near_cone_edge(
            p.astype(float), lights, eps)
        assert np.all((err <= tol) | exempt), (err, tol)


# ----------------------------------------------------------------------------- fixed cases
@pytest.fixture
def scene(rng):
    return lit_points(rng)


def test_rows_in_every_block_match_the_scalar_oracle(scene):
    pts, nrm, col, m, lights = scene
    plain = [l for l in lights if l.kind != "spot"]  # the oracle has no spots
    got = run("numba", pts, nrm, m, plain, eye=(0, 0, 5), colors=col)
    for i in [0, 1, 511, 512, 513, model.CHUNK - 1, model.CHUNK, model.CHUNK + 1, len(pts) - 1]:
        np.testing.assert_allclose(got[i], shade_point(pts[i], nrm[i], m, plain, eye=(0, 0, 5), color=col[i]),
                                   atol=1e-12)


def test_memory_layouts_and_dtypes_give_the_same_result(scene):
    pts, nrm, col, m, lights = scene
    ref = run("numba", pts, nrm, m, lights, eye=(0, 0, 5), colors=col)
    np.testing.assert_allclose(ref, run("numpy", pts, nrm, m, lights, eye=(0, 0, 5), colors=col), atol=1e-12)
    fortran = [np.asfortranarray(a) for a in (pts, nrm, col)]
    assert np.array_equal(run("numba", *fortran[:2], m, lights, eye=(0, 0, 5), colors=fortran[2]), ref)
    wide = [np.repeat(a, 2, axis=0)[::2] for a in (pts, nrm, col)]  # strided views
    assert not wide[0].flags.c_contiguous
    assert np.array_equal(run("numba", *wide[:2], m, lights, eye=(0, 0, 5), colors=wide[2]), ref)
    # float16 points and normals give float32, integer ones float64, as on the NumPy path.
    h = [a[:1000].astype(np.float16) for a in (pts, nrm)]
    for a, b in [(h, None), ([np.rint(pts[:1000] * 3).astype(np.int32), np.rint(nrm[:1000] * 3).astype(np.int64)],
                             None)]:
        got, want = run("numba", *a, m, lights, eye=(0, 0, 5)), run("numpy", *a, m, lights, eye=(0, 0, 5))
        assert got.dtype == want.dtype
        np.testing.assert_allclose(got, want, atol=1e-5)


def test_threads_give_identical_results(scene, monkeypatch):
    pts, nrm, col, m, lights = scene
    out = {}
    for threads in ("1", "3"):
        monkeypatch.setenv("LIGHTMODEL_THREADS", threads)
        out[threads] = run("numba", pts.astype(np.float32), nrm.astype(np.float32), m, lights, eye=(0, 0, 5),
                           colors=col)
    assert np.array_equal(out["1"], out["3"])


def test_inputs_not_modified(scene):
    pts, nrm, col, m, lights = scene
    arrays = [pts.astype(np.float32), nrm.astype(np.float32), col]
    copies = [a.copy() for a in arrays]
    run("numba", arrays[0], arrays[1], m, lights, eye=(0, 0, 5), colors=arrays[2])
    assert all(np.array_equal(a, b) for a, b in zip(arrays, copies))


def test_cache_lives_outside_the_package():
    run("numba", np.zeros((4, 3)), np.ones((4, 3)), lm.Material(), lm.PointLight((0, 0, 1)), eye=(0, 0, 2))
    package = Path(kernel.__file__).resolve().parent
    for dt in (np.float32, np.float64):
        disp = kernel._kernel(np.dtype(dt))
        path = Path(disp.stats.cache_path).resolve()
        assert package not in path.parents and path != package
    assert not [p for p in package.rglob("*") if p.suffix in (".nbi", ".nbc")]


def test_without_numba_shade_uses_numpy():
    # A fresh interpreter in which numba cannot be imported: shade still works (NumPy path),
    # and asking for the kernel explicitly says what to install.
    code = (
        "import sys; sys.modules['numba'] = None\n"
        "import os, numpy as np, lightmodel as lm\n"
        "from lightmodel import kernel\n"
        "assert not kernel.available()\n"
        "out = lm.shade([[0, 0, 0]], [[0, 0, 1]], lm.Material(ambient=0.1, diffuse=0.5, specular=0.25, shininess=10),"
        " lm.PointLight((0, 0, 1), ambient=1.0), eye=(0, 0, 5))\n"
        "print(out.round(6).tolist())\n"
        "os.environ['LIGHTMODEL_ENGINE'] = 'numba'\n"
        "try:\n"
        "    lm.shade([[0, 0, 0]], [[0, 0, 1]], lm.Material(), lm.PointLight((0, 0, 1)), eye=(0, 0, 5))\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    env = dict(os.environ, LIGHTMODEL_ENGINE="auto")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.strip().splitlines()
    assert lines[0] == "[[0.85, 0.85, 0.85]]"
    assert "LIGHTMODEL_ENGINE='numba' needs numba" in lines[1] and "lightmodel[fast]" in lines[1]
