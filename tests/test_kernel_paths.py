"""The compiled kernel's own paths (lightmodel.kernel): what the NumPy model does not have.

* the float64 ``log1p`` and ``exp`` polynomials of the specular factor, against NumPy's
  (correctly rounded to within an ulp) over their whole input ranges;
* the diffuse-only point-light path (N·D/|D| without L), against the NumPy model over the
  oracle sweep with the specular terms switched off, lights on and far from the surface included;
* the specular factor on every lane of a block (most points in the lobe) and on the points
  gathered (few), and factors below float32's smallest normal number flushed to 0;
* float32 points less the plan's origin as hi + lo in float32: within the float32 bound of the
  kernel's float64 subtraction of the same values, next to a far origin included;
* the frustum test (``in_view``) and the largest polygon's extent, against NumPy.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

import lightmodel as lm
from lightmodel import kernel, model
from lightmodel.plan import light_plan
from tests.support.sweeps import EPS32, EPS64, near_terminator, scenes, tolerance

ULP64 = np.finfo(np.float64).eps


def test_log1p_polynomial_within_three_ulp(rng):
    # within 2 ulp where first measured, 2.13 on an AMD EPYC (whether multiply-adds are fused): 3 holds for both
    log1p_block, _ = kernel.simd_math()
    h = np.concatenate([rng.uniform(0, 1, 100_000), 10.0 ** rng.uniform(-300, 0, 100_000),
                        [0.0, 5e-324, 1e-300, 0.5, 1 - 2**-53, np.nextafter(1.0, 0.0)]])
    x = -h[h < 1]
    out, scratch = np.empty_like(x), np.empty_like(x)
    log1p_block(x, out, scratch, len(x))
    want = np.log1p(x)
    nz = want != 0
    assert np.all(out[~nz] == 0)
    rel = np.abs(out[nz] - want[nz]) / np.abs(want[nz])
    assert rel.max() <= 3 * ULP64, rel.max() / ULP64


def test_exp_polynomial_within_one_ulp_and_zero_below_minus_700(rng):
    _, exp_block = kernel.simd_math()
    y = np.concatenate([-(10.0 ** rng.uniform(-300, np.log10(700), 200_000)), [0.0, -0.0, -699.999, -700.0, -701.0,
                                                                               -1e300]])
    y0 = y.copy()
    out, scratch = np.empty_like(y), np.empty_like(y)
    exp_block(y, out, scratch, len(y))
    assert np.array_equal(y, y0)
    live = y > -700
    assert np.all(out[~live] == 0)
    want = np.exp(y[live])
    rel = np.abs(out[live] - want) / want
    assert rel.max() <= 1.5 * ULP64, rel.max() / ULP64


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_diffuse_only_lights_match_the_numpy_model(scene):
    pts, normals, m, lights, eye = scene
    m = m.replace(specular=0.0)
    for dtype, eps in ((np.float64, EPS64), (np.float32, EPS32)):
        p, n = pts.astype(dtype), normals.astype(dtype)
        args = model._validate(p, n, m, lights, eye, None, None)
        want = model._run(*args, terms="all", engine="numpy")
        got = model._run(*args, terms="all", engine="numba")
        tol = 2 * tolerance(p.astype(float), m, lights, eye, eps)
        err = np.abs(got - want).max(axis=1)
        exempt = near_terminator(p.astype(float), n.astype(float), lights, eps)
        assert np.all((err <= tol) | exempt), (err.max(), tol.min())


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_diffuse_only_light_on_the_surface_and_far_away(dtype):
    """|D|² outside the fast path's range (0, huge, tiny): the robust unit vector, as the NumPy model."""
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1e-30, 0], [3e18, 0, 0], [0.5, 0.5, 0]] * 200, dtype=dtype)
    nrm = np.tile(np.array([[0, 0, 1], [0, 1, 1], [1, 0, 1], [0, 0, 1], [1, 1, 1]], dtype=dtype), (200, 1))
    lights = [lm.PointLight((0, 0, 0)), lm.PointLight((0, 0, 1e-30)), lm.PointLight((-3e18, 0, 3e18))]
    m = lm.Material(ambient=0.1, diffuse=0.8, specular=0.0)
    args = model._validate(pts, nrm, m, lights, (0, 0, 5), None, None)
    want = model._run(*args, terms="all", engine="numpy")
    got = model._run(*args, terms="all", engine="numba")
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, want, atol=64 * np.finfo(dtype).eps)


def _plane(n: int, facing: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Points on z = 0 near the origin; a fraction ``facing`` of the normals point up, the rest down."""
    pts = np.column_stack([rng.uniform(-0.5, 0.5, (n, 2)), np.zeros(n)])
    nrm = np.tile([0.0, 0.0, 1.0], (n, 1)) + rng.normal(scale=0.05, size=(n, 3))
    nrm[rng.uniform(size=n) >= facing, 2] *= -1
    return pts, nrm


@pytest.mark.parametrize("two_sided", [False, True])
@pytest.mark.parametrize("facing", [1.0, 0.1], ids=["all lanes", "gathered"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_specular_on_all_lanes_and_on_gathered_points(rng, facing, dtype, two_sided):
    """Light and eye above a plane: every up-facing point is in the lobe, every down-facing one is not."""
    pts, nrm = _plane(4096, facing, rng)
    m = lm.Material(ambient=0.0, diffuse=0.0, specular=1.0, shininess=40)
    lights, eye = [lm.PointLight((0.2, 0, 3))], (-0.2, 0, 3)
    p, n = pts.astype(dtype), nrm.astype(dtype)
    eps = EPS32 if dtype == np.float32 else EPS64
    tol = 2 * tolerance(pts, m, lights, np.array(eye), eps)
    if two_sided:
        front, back = model.shade_sides(p, n, m, lights, eye=eye, terms="view_dependent")
        for got, sign in ((front, 1), (back, -1)):
            want = model.shade_terms(pts, sign * nrm, m, lights, eye=eye, terms="view_dependent")
            assert np.all(np.abs(got - want).max(axis=1) <= tol)
    else:
        args = model._validate(p, n, m, lights, eye, None, None)
        want = model._run(*args, terms="view_dependent", engine="numpy")
        got = model._run(*args, terms="view_dependent", engine="numba")
        assert np.all(np.abs(got - want).max(axis=1) <= tol)
        assert (got[nrm[:, 2] > 0] > 0).all() and (got[nrm[:, 2] < 0] == 0).all()  # the lobe, and nothing else


def test_factors_below_the_smallest_normal_number_are_zero(rng):
    """(V·R)^ns under float32's tiny (1.2e-38) is 0, not a subnormal: no subnormal reaches the sums."""
    pts, nrm = _plane(4096, 1.0, rng)
    tiny = np.finfo(np.float32).tiny
    t = np.radians(33)
    d = (-np.sin(t), 0.0, -np.cos(t))  # light and viewer along one direction, 33° off the normal: V·R ≈ 0.4
    for ns in (60.0, 95.0, 100.0, 110.0, 200.0):  # (V·R)^ns from 1e-24 to 1e-80, through the subnormals
        m = lm.Material(ambient=0.0, diffuse=0.0, specular=1.0, shininess=ns)
        got = model.shade_terms(pts.astype(np.float32), nrm.astype(np.float32), m, lm.DirectionalLight(d),
                                view_direction=d, terms="view_dependent")
        assert np.all((got == 0) | (got >= tiny)), ns
        want = model.shade_terms(pts, nrm, m, lm.DirectionalLight(d), view_direction=d, terms="view_dependent")
        assert np.all(np.abs(got - want) <= 2 * tiny + 1e-4 * want), ns


@pytest.mark.parametrize("scale", [1.0, 1e4, 1.6e7, 1e30])
def test_float32_points_less_the_origin_in_float32(rng, scale):
    """Float32 points less the origin as hi + lo in float32: within the float32 bound.

    The same points given as float64 take the kernel's float64 subtraction (the reference,
    rounded once). The origin (the eye) is no float32 value, and half the points lie on the
    float32 grid next to it, where P − o is smallest and its error matters most; the others
    are far from it or huge (their differences round, or overflow float32, in both).
    """
    n = 20_000
    eye = np.array([0.37, -0.11, 2.0]) * scale + 0.3
    near = eye.astype(np.float32) + rng.integers(-3, 4, (n // 2, 3)) * np.spacing(eye.astype(np.float32))
    pts32 = np.concatenate([near, rng.uniform(-1, 1, (n - n // 2, 3)) * scale]).astype(np.float32)
    pts32[-6:] = [[0, 0, 0], [3e38, -3e38, 1], [-3e38, 3e38, -1], [1e-30, -1e-45, 0], [1, 2, 3], [scale, 0, 0]]
    nrm = rng.normal(size=(n, 3)).astype(np.float32)
    m = lm.Material(ambient=0.1, diffuse=0.7, specular=0.5, shininess=25)
    lights = [lm.PointLight(tuple(np.array([0.5, 0.2, 1.3]) * scale + 0.7)), lm.PointLight((0.1, 0.2, 0.3))]
    packed = kernel.pack(light_plan(m, lights), np.float32, eye, None)
    assert np.array_equal(packed.origin, eye) and pts32.dtype == np.float32
    p64 = pts32.astype(np.float64)
    tol = 2 * tolerance(p64, m, lights, eye, EPS32)
    finite = np.isfinite(p64 - eye).all(axis=1) & (np.abs(p64).max(axis=1) < 1e38)
    for terms in ("all", "view_independent", "view_dependent"):
        a, b = np.empty((n, 3), np.float32), np.empty((n, 3), np.float32)
        kernel.evaluate(packed, pts32, nrm, None, terms, a)
        kernel.evaluate(packed, p64, nrm, None, terms, b)
        err = np.abs(a.astype(float) - b).max(axis=1)
        assert np.all(err[finite] <= tol[finite]), (terms, err[finite].max())
        assert np.array_equal(np.isfinite(a), np.isfinite(b))


def test_compiled_kernel_is_reused_by_the_next_process():
    """The on-disk cache hits in a new process (the kernel is a closure over jitted helpers; numba's own key of
    such a closure changes in every process, so the first shade of every process compiled for seconds)."""
    import subprocess
    import sys

    p = np.random.rand(10, 3).astype(np.float32)
    lm.shade(p, p, lm.Material(specular=0.5), lm.PointLight((0, 0, 3)), eye=(0, 0, 5))  # compiled and saved here
    assert kernel._kernel(np.dtype(np.float32)).stats.cache_path  # a cache is in use
    code = ("import numpy as np, lightmodel as lm\nfrom lightmodel import kernel\n"
            "p = np.random.rand(10, 3).astype(np.float32)\n"
            "lm.shade(p, p, lm.Material(specular=0.5), lm.PointLight((0, 0, 3)), eye=(0, 0, 5))\n"
            "s = kernel._kernel(np.dtype(np.float32)).stats\n"
            "print(sum(s.cache_hits.values()), sum(s.cache_misses.values()))\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert run.stdout.split()[-2:] == ["1", "0"]  # loaded, not compiled again


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_in_view_against_numpy(rng, dtype):
    pts = rng.uniform(-3, 3, (50_000, 3)).astype(dtype)
    pts[:3] = np.nan, np.inf, -np.inf
    planes = rng.normal(size=(4, 4))
    planes[:, :3] /= np.linalg.norm(planes[:, :3], axis=1, keepdims=True)
    keep, count = kernel.in_view(pts, planes, 0.3)
    with np.errstate(invalid="ignore"):
        want = (pts.astype(np.float64) @ planes[:, :3].T + planes[:, 3] >= -0.3).all(axis=1)
    assert np.array_equal(keep, want) and count == want.sum()
    assert not keep[:3].any()
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        kernel.in_view(pts[:, :2], planes, 0.3)


def test_largest_polygon_against_numpy(rng):
    pts = rng.uniform(-1, 1, (500, 3))
    sizes = rng.integers(3, 7, 300)
    offsets = np.r_[0, np.cumsum(sizes)]
    conn = rng.integers(0, len(pts), offsets[-1])
    want = max(np.linalg.norm(pts[conn[a:b]].max(axis=0) - pts[conn[a:b]].min(axis=0))
               for a, b in zip(offsets[:-1], offsets[1:], strict=True))
    assert kernel.largest_polygon(pts.astype(np.float32), offsets, conn) == pytest.approx(want, rel=1e-6)
    assert kernel.largest_polygon(pts, np.array([0]), np.zeros(0, np.int64)) == 0.0
