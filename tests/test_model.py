"""lm.shade against hand-worked values, the degenerate cases, and a scalar oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lightmodel as lm
from lightmodel.model import shade_terms
from tests.support.scalar_reference import shade_point
from tests.support.sweeps import EPS32, EPS64, near_terminator, scenes, tolerance

UP = [[0.0, 0.0, 1.0]]


@pytest.fixture(autouse=True, params=["numpy", "numba"])
def engine(request, monkeypatch):
    """Every test here runs on the NumPy code (the definition) and on the compiled kernel."""
    monkeypatch.setenv("LIGHTMODEL_ENGINE", request.param)
    return request.param
ORIGIN = [[0.0, 0.0, 0.0]]


def one(material, lights, **kw):
    kw.setdefault("eye", (0, 0, 10))
    return lm.shade(ORIGIN, UP, material, lights, **kw)[0]


# ----------------------------------------------------------------------------- hand-worked values
class TestHandWorked:
    def test_head_on(self):
        # N = L = V = z: diffuse 0.5·1, specular 0.25·1^10, ambient 0.1·1 (light La = 1).
        m = lm.Material(ambient=0.1, diffuse=0.5, specular=0.25, shininess=10)
        np.testing.assert_allclose(one(m, lm.PointLight((0, 0, 3), ambient=1)), [0.85] * 3, atol=1e-12)

    def test_sixty_degrees_diffuse(self):
        # N·L = cos 60° = 0.5, so I = kd·Ld·0.5.
        m = lm.Material(diffuse=(0.8, 0.4, 0.2))
        light = lm.PointLight((math.sin(math.pi / 3) * 7, 0, math.cos(math.pi / 3) * 7))
        np.testing.assert_allclose(one(m, light), [0.4, 0.2, 0.1], atol=1e-12)

    def test_sixty_degrees_specular(self):
        # L at 60° from N: R = (-sin 60°, 0, cos 60°). Viewer on the normal: V·R = cos 60° = 0.5.
        m = lm.Material(diffuse=0.0, specular=1.0, shininess=3)
        light = lm.DirectionalLight((-math.sin(math.pi / 3), 0, -0.5))
        np.testing.assert_allclose(one(m, light), [0.125] * 3, atol=1e-12)
        # Viewer along L: V·R = cos 120° < 0, so no specular.
        eye = (10 * math.sin(math.pi / 3), 0, 5)
        assert one(m, light, eye=eye).tolist() == [0.0, 0.0, 0.0]

    def test_viewer_on_reflection_direction(self):
        # Light from 45° on +x, viewer along the mirror direction (45° on -x): V·R = 1 exactly.
        m = lm.Material(diffuse=0.0, specular=(0.3, 0.6, 0.9), shininess=500)
        light = lm.DirectionalLight((-1, 0, -1))
        np.testing.assert_allclose(one(m, light, eye=(-5, 0, 5)), [0.3, 0.6, 0.9], atol=1e-12)
        # 10° off the mirror direction: V·R = cos 10°, factor cos(10°)^ns.
        a = math.radians(45 + 10)
        got = one(m.replace(shininess=20), light, eye=(-5 * math.sin(a), 0, 5 * math.cos(a)))
        np.testing.assert_allclose(got, np.array([0.3, 0.6, 0.9]) * math.cos(math.radians(10)) ** 20, rtol=1e-12)

    def test_light_behind_surface(self):
        m = lm.Material(ambient=0.2, diffuse=1.0, specular=1.0, shininess=1)
        got = one(m, [lm.AmbientLight(0.5), lm.PointLight((0, 0, -3))])
        np.testing.assert_allclose(got, [0.1] * 3, atol=1e-12)

    def test_two_lights_sum(self):
        m = lm.Material(diffuse=0.5)
        a = lm.DirectionalLight((0, 0, -1), diffuse=(0.2, 0.4, 0.6))
        b = lm.PointLight((0, 0, 2), diffuse=(0.6, 0.2, 0.0))
        np.testing.assert_allclose(one(m, [a, b]), [0.4, 0.3, 0.3], atol=1e-12)

    def test_ambient_light_and_intensity(self):
        m = lm.Material(ambient=(0.5, 0.25, 1.0), diffuse=0.0)
        np.testing.assert_allclose(one(m, lm.AmbientLight((1, 1, 0.5), intensity=0.4)), [0.2, 0.1, 0.2], atol=1e-12)

    def test_intensity_scales_all_terms(self):
        m = lm.Material(ambient=0.1, diffuse=0.2, specular=0.1, shininess=3)
        light = lm.PointLight((0, 0, 1), ambient=1.0)
        np.testing.assert_allclose(one(m, light.replace(intensity=2.0)), 2 * one(m, light), atol=1e-12)

    def test_colors_multiply_ka_kd_not_ks(self):
        m = lm.Material(ambient=0.2, diffuse=0.4, specular=0.3, shininess=2)
        light = lm.PointLight((0, 0, 1), ambient=1.0)
        got = lm.shade(ORIGIN, UP, m, light, eye=(0, 0, 4), colors=[[1.0, 0.5, 0.0]])[0]
        np.testing.assert_allclose(got, [0.6 + 0.3, 0.3 + 0.3, 0.0 + 0.3], atol=1e-12)

    def test_clamped_at_one(self):
        m = lm.Material(ambient=1, diffuse=1, specular=1)
        got = one(m, [lm.PointLight((0, 0, 1), ambient=1), lm.AmbientLight()])
        assert got.tolist() == [1.0, 1.0, 1.0]

    def test_parallel_viewer(self):
        # view_direction (0, 0, -1): V = +z whatever the point.
        m = lm.Material(diffuse=0, specular=1, shininess=1)
        light = lm.DirectionalLight((0, 0, -1))
        got = lm.shade([[100.0, -50.0, 3.0]], UP, m, light, view_direction=(0, 0, -1))
        np.testing.assert_allclose(got, [[1, 1, 1]], atol=1e-12)


# ----------------------------------------------------------------------------- degenerate cases
class TestDegenerate:
    M = lm.Material(ambient=0.25, diffuse=0.5, specular=0.5, shininess=8)
    LIGHTS = (lm.AmbientLight(1.0), lm.PointLight((1, 2, 3)))

    def test_zero_normal_gives_ambient_only(self):
        got = lm.shade(ORIGIN, [[0, 0, 0]], self.M, self.LIGHTS, eye=(0, 0, 5))
        np.testing.assert_allclose(got, [[0.25] * 3])

    @pytest.mark.parametrize("dtype", [np.float32, np.float64])
    @pytest.mark.parametrize("length", [1e-30, 1e-12, 1.0, 1e12, 1e30])
    def test_normal_of_any_length(self, dtype, length):
        n = np.array([[0.6, 0.0, 0.8]], dtype=dtype) * dtype(length)
        ref = lm.shade(ORIGIN, [[0.6, 0.0, 0.8]], self.M, self.LIGHTS, eye=(0, 0, 5))
        got = lm.shade(np.zeros((1, 3), dtype), n, self.M, self.LIGHTS, eye=(0, 0, 5))
        assert got.dtype == dtype
        np.testing.assert_allclose(got, ref, atol=1e-6)

    def test_subnormal_normal(self):
        n = np.array([[0.0, 0.0, 1e-40]], dtype=np.float32)  # subnormal in float32
        got = lm.shade(np.zeros((1, 3), np.float32), n, self.M, self.LIGHTS, eye=(0, 0, 5))
        ref = lm.shade(ORIGIN, UP, self.M, self.LIGHTS, eye=(0, 0, 5))
        np.testing.assert_allclose(got, ref, atol=1e-6)

    def test_light_at_point_drops_diffuse_and_specular(self):
        got = lm.shade([[1, 2, 3]], UP, self.M, self.LIGHTS, eye=(0, 0, 5))
        np.testing.assert_allclose(got, [[0.25] * 3])

    def test_eye_at_point_drops_specular(self):
        light = lm.DirectionalLight((0, 0, -1))
        got = lm.shade(ORIGIN, UP, self.M, light, eye=(0, 0, 0))
        np.testing.assert_allclose(got, [[0.5] * 3])

    def test_shininess_zero_factor_one_where_lit_even_eye_on_point(self):
        m = self.M.replace(shininess=0)
        light = lm.DirectionalLight((0, -1, -1))
        for eye in [(0, 0, 0), (0, 0, 5), (0, -5, -0.1)]:
            got = lm.shade(ORIGIN, UP, m, light, eye=eye)
            np.testing.assert_allclose(got, [[min(1, 0.5 * math.sqrt(0.5) + 0.5)] * 3])
        # ...and no specular where N·L <= 0.
        got = lm.shade(ORIGIN, UP, m, lm.DirectionalLight((0, 0, 1)), eye=(0, 0, 5))
        np.testing.assert_allclose(got, [[0, 0, 0]])

    def test_huge_shininess_is_finite_and_peaks(self):
        m = lm.Material(diffuse=0, specular=1, shininess=1e6)
        light = lm.DirectionalLight((-1, 0, -1))
        for dtype in (np.float32, np.float64):
            pts = np.zeros((3, 3), dtype)
            nrm = np.tile(np.array([0, 0, 1], dtype), (3, 1))
            got = lm.shade(pts, nrm, m, light, eye=(-5, 0, 5))
            assert np.all(np.isfinite(got))
            np.testing.assert_allclose(got, 1.0, atol=2e-4)
            off = lm.shade(pts, nrm, m, light, eye=(-5, 0.2, 5))
            assert np.all(off < 1e-30)

    def test_grazing_light(self):
        m = lm.Material(diffuse=1, specular=1, shininess=50)
        for z in (1e-7, 0.0, -1e-7):
            got = lm.shade(ORIGIN, UP, m, lm.DirectionalLight((-1, 0, -z)), eye=(5, 0, 1e-3))
            assert np.all(np.isfinite(got)) and np.all((got >= 0) & (got <= 1))
            if z <= 0:
                assert np.all(got == 0)

    def test_far_from_origin_float32(self):
        # Points 1e7 from the origin in float32 keep their lighting (positions are taken relative
        # to the eye in float64 before rounding). The offsets are integers, so the float32
        # points are exact (the ulp at 1e7 is 1) and any error comes from the evaluation.
        off = np.array([1e7, -1e7, 1e7])
        m = lm.Material(diffuse=0.5, specular=0.5, shininess=30)
        pts = np.array([[3.0, 1.0, 0.0], [-2.0, 4.0, 0.0]])
        nrm = np.array([[0.1, 0.0, 1.0], [0.0, 0.2, 1.0]])
        light, eye = lm.PointLight((10, 10, 20)), np.array([5.0, -5.0, 30.0])
        # Without the float64 shift, eye − P in float32 would still be exact here, but
        # L = P_light − P is too: so check against a float32 evaluation of the same
        # geometry at the origin as well, and an eye that is not representable.
        eye = eye + 0.3
        ref = lm.shade(pts, nrm, m, light, eye=eye)
        far = lm.shade((pts + off).astype(np.float32), nrm.astype(np.float32), m,
                       lm.PointLight(tuple(np.array(light.position) + off)), eye=eye + off)
        np.testing.assert_allclose(far, ref, atol=2e-6)

    def test_inputs_not_modified(self):
        pts = np.array([[1.0, 2.0, 3.0]])
        nrm = np.array([[0.0, 0.0, 7.0]])
        col = np.array([[0.5, 0.5, 0.5]])
        copies = pts.copy(), nrm.copy(), col.copy()
        lm.shade(pts, nrm, self.M, self.LIGHTS, eye=(0, 0, 9), colors=col)
        for a, b in zip((pts, nrm, col), copies):
            assert np.array_equal(a, b)

    def test_dtypes(self):
        for dt, want in [(np.float32, np.float32), (np.float64, np.float64), (np.int64, np.float64)]:
            got = lm.shade(np.zeros((2, 3), dt), np.ones((2, 3), dt), self.M, self.LIGHTS, eye=(0, 0, 5))
            assert got.dtype == want
        assert lm.shade(np.zeros((0, 3)), np.zeros((0, 3)), self.M, self.LIGHTS, eye=(0, 0, 1)).shape == (0, 3)

    def test_float32_matches_float64(self, rng):
        n = 5000
        pts = rng.uniform(-2, 2, (n, 3))
        nrm = rng.normal(size=(n, 3))
        col = rng.uniform(0, 1, (n, 3))
        lights = [lm.AmbientLight(0.3), lm.PointLight((3, 1, 4), diffuse="orange"), lm.DirectionalLight((1, -1, -1))]
        m = lm.Material(ambient=0.2, diffuse=0.7, specular=0.6, shininess=40)
        a = lm.shade(pts, nrm, m, lights, eye=(0, 0, 8), colors=col)
        b = lm.shade(pts.astype(np.float32), nrm.astype(np.float32), m, lights, eye=(0, 0, 8), colors=col)
        assert b.dtype == np.float32
        np.testing.assert_allclose(b, a, atol=2e-5)

    def test_many_points_span_chunks(self, rng):
        # More points than one chunk, and rows in every chunk match the scalar oracle.
        n = 70_001
        pts = rng.uniform(-1, 1, (n, 3))
        nrm = rng.normal(size=(n, 3))
        m = lm.Material(ambient=0.1, diffuse=0.6, specular=0.4, shininess=12)
        lights = [lm.AmbientLight(), lm.PointLight((2, 2, 2)), lm.PointLight((-2, 0, 1), intensity=0.5)]
        got = lm.shade(pts, nrm, m, lights, eye=(0, 0, 5))
        for i in [0, 1, 16383, 16384, 40000, n - 1]:
            np.testing.assert_allclose(got[i], shade_point(pts[i], nrm[i], m, lights, eye=(0, 0, 5)), atol=1e-12)


def test_terms_add_up(rng):
    n = 300
    pts, nrm, col = rng.normal(size=(n, 3)), rng.normal(size=(n, 3)), rng.uniform(0, 1, (n, 3))
    m = lm.Material(ambient=0.2, diffuse=0.5, specular=0.5, shininess=5)
    lights = [lm.AmbientLight(0.5), lm.PointLight((1, 1, 1)), lm.DirectionalLight((0, 1, -1))]
    a = shade_terms(pts, nrm, m, lights, terms="view_independent", colors=col)
    s = shade_terms(pts, nrm, m, lights, eye=(0, 0, 4), terms="view_dependent", colors=col)
    np.testing.assert_allclose(np.clip(a + s, 0, 1), lm.shade(pts, nrm, m, lights, eye=(0, 0, 4), colors=col), atol=1e-12)


# ----------------------------------------------------------------------------- bad input
class TestBadInput:
    M = lm.Material()
    L = lm.PointLight((0, 0, 1))

    @pytest.mark.parametrize("name, value, words", [
        ("LIGHTMODEL_THREADS", "four", "LIGHTMODEL_THREADS must be a positive whole number"),
        ("LIGHTMODEL_THREADS", "0", "LIGHTMODEL_THREADS must be a positive whole number"),
        ("LIGHTMODEL_ENGINE", "gpu", "LIGHTMODEL_ENGINE must be one of 'auto', 'numba', 'numpy'"),
    ])
    def test_bad_environment_named_with_its_value(self, monkeypatch, name, value, words):
        monkeypatch.setenv(name, value)
        with pytest.raises(ValueError) as info:
            lm.shade([[0, 0, 0]], [[0, 0, 1]], self.M, self.L, eye=(0, 0, 5))
        assert words in str(info.value) and repr(value) in str(info.value)


    @pytest.mark.parametrize(
        "kwargs, exc, words",
        [
            (dict(points=[[0, 0]], normals=[[0, 0, 1]]), ValueError, "points must have shape (n, 3)"),
            (dict(points=[[0, 0, 0]], normals=[[0, 0, 1], [0, 0, 1]]), ValueError, "same length"),
            (dict(points=[[np.nan, 0, 0]], normals=[[0, 0, 1]]), ValueError, "points[0, 0] is nan"),
            (dict(points=[[0, 0, 0]], normals=[[0, np.inf, 1]]), ValueError, "normals[0, 1] is inf"),
            (dict(points=[["a", "b", "c"]], normals=[[0, 0, 1]]), TypeError, "points must be a real numeric"),
            (dict(colors=[[0.5, 2.0, 0.5]]), ValueError, "colors[0, 1] is 2.0"),
            (dict(colors=[[0.5, 0.5, 0.5]] * 2), ValueError, "colors must have one row per point"),
            (dict(eye=None), ValueError, "exactly one of eye"),
            (dict(view_direction=(0, 0, -1)), ValueError, "exactly one of eye"),
            (dict(eye=None, view_direction=(0, 0, 0)), ValueError, "view_direction must not be the zero vector"),
            (dict(eye=(0, 0, np.nan)), ValueError, "eye must be finite"),
            (dict(eye=(0, 0)), ValueError, "eye must be 3 numbers"),
            (dict(material="shiny"), TypeError, "material must be a lightmodel.Material"),
            (dict(lights=[lm.AmbientLight(), "sun"]), TypeError, "lights[1]"),
        ],
    )
    def test_errors_name_parameter_and_value(self, kwargs, exc, words):
        args = dict(points=[[0, 0, 0]], normals=[[0, 0, 1]], material=self.M, lights=self.L, eye=(0, 0, 5))
        args.update(kwargs)
        with pytest.raises(exc) as info:
            lm.shade(args.pop("points"), args.pop("normals"), args.pop("material"), args.pop("lights"), **args)
        assert words in str(info.value)


# ----------------------------------------------------------------------------- property-based
# The engine fixture sets an environment variable once per engine; it holds for every example.
@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(scenes(), st.booleans())
def test_property_matches_scalar_oracle(scene, parallel):
    pts, normals, m, lights, eye = scene
    kw = dict(view_direction=tuple(-np.array([0.3, -0.2, 1.0]))) if parallel else dict(eye=eye)
    ref = np.array([shade_point(p, n, m, lights, **({"eye": eye} if not parallel else {"view_direction": kw["view_direction"]}))
                    for p, n in zip(pts, normals)])
    v_pts = pts if not parallel else pts  # same points
    tol_eye = eye if not parallel else pts.mean(axis=0)  # origin for κ (parallel: V is exact)
    for dtype, eps in ((np.float64, EPS64), (np.float32, EPS32)):
        p = v_pts.astype(dtype)
        got = lm.shade(p, normals.astype(dtype), m, lights, **kw)
        assert got.dtype == dtype
        assert np.all(np.isfinite(got)) and np.all((got >= 0) & (got <= 1))
        # The oracle sees the same rounded inputs.
        ref_d = ref if dtype == np.float64 else np.array(
            [shade_point(a, b, m, lights, **({"eye": eye} if not parallel else {"view_direction": kw["view_direction"]}))
             for a, b in zip(p.astype(float), normals.astype(dtype).astype(float))])
        tol = tolerance(p.astype(float), m, lights, tol_eye, eps)
        err = np.abs(got - ref_d).max(axis=1)
        # Exactly grazing cases flip the N·L > 0 test within rounding: allow the full
        # specular term there (the oracle and the model disagree only on the sign of ~0).
        assert np.all((err <= tol) | near_terminator(p.astype(float), normals, lights, eps)), (err, tol)


# ----------------------------------------------------------------------------- values checked where read
N_CHECKED = 2 * lm.model.KERNEL_CHUNK + 1000  # three kernel calls, on two threads


@pytest.fixture(scope="module")
def arrays():
    rng = np.random.default_rng(5)
    return (rng.uniform(-1, 1, (N_CHECKED, 3)).astype(np.float32),
            rng.normal(size=(N_CHECKED, 3)).astype(np.float32),
            rng.uniform(0, 1, (N_CHECKED, 3)).astype(np.float32))


class TestValuesCheckedWhereRead:
    """With the kernel, values are checked as it reads them; the error is the NumPy engine's, whatever is read."""

    @pytest.fixture(autouse=True)
    def two_threads(self, monkeypatch):
        monkeypatch.setenv("LIGHTMODEL_THREADS", "2")

    SCENES = {
        "point light, specular": (lm.Material(specular=0.5), [lm.PointLight((1, 2, 3))], dict(eye=(0, 0, 5))),
        "point light, diffuse": (lm.Material(specular=0.0), [lm.PointLight((1, 2, 3))], dict(eye=(0, 0, 5))),
        # neither positions nor (for view_dependent terms) colours are read by the kernel here
        "directional, diffuse": (lm.Material(specular=0.0), [lm.DirectionalLight((0, 0, -1))],
                                 dict(view_direction=(0, 0, -1))),
    }

    @pytest.mark.parametrize("scene", SCENES)
    @pytest.mark.parametrize("terms", ["all", "view_independent", "view_dependent"])
    @pytest.mark.parametrize("name, col, value", [("points", 2, np.nan), ("normals", 0, -np.inf),
                                                 ("colors", 1, np.nan), ("colors", 2, 1.25)])
    def test_first_bad_row_named(self, arrays, scene, terms, name, col, value):
        material, lights, kw = self.SCENES[scene]
        rows = {"points": 0, "normals": 1, "colors": 2}
        bad = [a.copy() for a in arrays]
        last = N_CHECKED - 7  # in the last call; a later row of the same kind must not be the one named
        bad[rows[name]][last, col] = value
        bad[rows[name]][last + 3, col] = value
        words = f"{name}[{last}, {col}] is {value}"
        with pytest.raises(ValueError) as info:
            shade_terms(*bad[:2], material, lights, colors=bad[2], terms=terms, **kw)
        assert words in str(info.value)

    def test_points_before_normals_before_colors(self, arrays):
        bad = [a.copy() for a in arrays]
        bad[2][10, 0] = 2.0
        bad[1][20, 1] = np.nan
        bad[0][30, 2] = np.inf
        with pytest.raises(ValueError, match=r"points\[30, 2\] is inf"):
            lm.shade(*bad[:2], lm.Material(), lm.PointLight((1, 2, 3)), eye=(0, 0, 5), colors=bad[2])
        bad[0][30, 2] = 0.0
        with pytest.raises(ValueError, match=r"normals\[20, 1\] is nan"):
            lm.shade(*bad[:2], lm.Material(), lm.PointLight((1, 2, 3)), eye=(0, 0, 5), colors=bad[2])

    def test_bad_input_left_unchanged(self, arrays):
        bad = [a.copy() for a in arrays]
        bad[1][-1, 0] = np.nan
        before = [a.copy() for a in bad]
        with pytest.raises(ValueError):
            lm.shade(*bad[:2], lm.Material(), lm.PointLight((1, 2, 3)), eye=(0, 0, 5), colors=bad[2])
        for a, b in zip(bad, before):
            np.testing.assert_array_equal(a, b)
