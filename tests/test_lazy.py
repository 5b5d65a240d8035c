"""lm.shade on dask arrays: lazy, equal to the in-memory result, validated per block."""

from __future__ import annotations

import dask
import dask.array as da
import numpy as np
import pytest
from distributed import Client, LocalCluster

import lightmodel as lm
from lightmodel.model import shade_terms

N = 1_000_000


@pytest.fixture(scope="module")
def big():
    rng = np.random.default_rng(7)
    pts = rng.uniform(-1, 1, (N, 3)).astype(np.float32)
    nrm = rng.normal(size=(N, 3)).astype(np.float32)
    col = rng.uniform(0, 1, (N, 3))
    m = lm.Material(ambient=0.1, diffuse=(0.8, 0.6, 0.4), specular=0.5, shininess=30)
    lights = [lm.AmbientLight(0.2), lm.PointLight((4, 0, 3), temperature=3500),
              lm.SpotLight((0, 0, 4), (0, 0.1, -1), cone_angle=25, exponent=2, attenuation=(1, 0.05, 0.01)),
              lm.DirectionalLight((1, -1, -1), intensity=0.5)]
    ref = lm.shade(pts, nrm, m, lights, eye=(0, 0, 6), colors=col)
    return pts, nrm, col, m, lights, ref


def lazy(big, point_chunks=131_072, other_chunks=200_000):
    pts, nrm, col, m, lights, _ = big
    return lm.shade(da.from_array(pts, chunks=(point_chunks, 3)), da.from_array(nrm, chunks=(other_chunks, 3)), m,
                    lights, eye=(0, 0, 6), colors=da.from_array(col, chunks=(other_chunks // 3, 3)))


def test_lazy_result_follows_the_point_chunks(big):
    out = lazy(big)
    assert isinstance(out, da.Array)
    assert out.shape == (N, 3) and out.dtype == np.float32
    assert out.chunks == (da.from_array(big[0], chunks=(131_072, 3)).chunks[0], (3,))


def test_threaded_scheduler_equals_in_memory(big):
    got = lazy(big).compute(scheduler="threads")
    assert got.dtype == np.float32
    assert np.array_equal(got, big[-1])


def test_distributed_cluster_equals_in_memory(big):
    # The scene crosses a TCP connection to the scheduler: it must travel as plain values.
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, protocol="tcp", host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster):
        got = lazy(big, point_chunks=250_000).compute()
    assert np.array_equal(got, big[-1])


def test_numpy_inputs_mixed_with_dask_and_partial_terms(big):
    pts, nrm, col, m, lights, _ = big
    n = 50_000
    P = da.from_array(pts[:n], chunks=(9_999, 3))
    for terms in ("view_independent", "view_dependent"):
        want = shade_terms(pts[:n], nrm[:n], m, lights, eye=(0, 0, 6), colors=col[:n], terms=terms)
        got = shade_terms(P, nrm[:n], m, lights, eye=(0, 0, 6), colors=col[:n], terms=terms)
        assert np.array_equal(got.compute(scheduler="sync"), want)
    want = lm.shade(pts[:n], nrm[:n], m, lights, eye=(0, 0, 6), color_space="linear")
    assert np.array_equal(lm.shade(P, nrm[:n], m, lights, eye=(0, 0, 6), color_space="linear").compute(), want)


@pytest.mark.parametrize("name, row, col", [("points", 654_321, 1), ("normals", 999_999, 2), ("colors", 3, 0)])
def test_nan_raises_at_compute_naming_parameter_and_row(big, name, row, col):
    pts, nrm, colors, m, lights, _ = big
    arrays = {"points": pts.copy(), "normals": nrm.copy(), "colors": colors.copy()}
    arrays[name][row, col] = np.nan
    out = lm.shade(da.from_array(arrays["points"], chunks=(100_000, 3)), da.from_array(arrays["normals"]), m, lights,
                   eye=(0, 0, 6), colors=da.from_array(arrays["colors"], chunks=(300_000, 3)))
    # Building the graph looked at no point; computing it does.
    with pytest.raises(ValueError) as info:
        out.compute(scheduler="threads")
    assert f"{name} must be finite; {name}[{row}, {col}] is nan" in str(info.value)


def test_scene_errors_raise_when_the_graph_is_built(big):
    pts, nrm, _, m, lights, _ = big
    P = da.from_array(pts, chunks=(100_000, 3))
    with pytest.raises(ValueError, match="exactly one of eye"):
        lm.shade(P, nrm, m, lights)
    with pytest.raises(TypeError, match="lights\\[1\\]"):
        lm.shade(P, nrm, m, [lm.AmbientLight(), "sun"], eye=(0, 0, 6))
    with pytest.raises(ValueError, match="normals must have shape \\(n, 3\\)"):
        lm.shade(P, da.zeros((N, 2), chunks=(100_000, 2)), m, lights, eye=(0, 0, 6))
    with pytest.raises(ValueError, match="points and normals must have the same length"):
        lm.shade(P, nrm[:10], m, lights, eye=(0, 0, 6))


def test_inputs_not_modified(big):
    pts, nrm, col, m, lights, _ = big
    copies = pts.copy(), nrm.copy(), col.copy()
    with dask.config.set(scheduler="threads"):
        lazy(big).compute()
    assert all(np.array_equal(a, b) for a, b in zip((pts, nrm, col), copies, strict=True))
