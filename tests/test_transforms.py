"""normal_matrix, checked against normals recomputed from transformed geometry."""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm


def _rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def _triangles(rng, n=50):
    return rng.normal(size=(n, 3, 3))


def _face_normals(tri):
    return np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


MATRICES = {
    "rotation": _rotation((1, 2, 3), 0.7),
    "non-uniform scale": np.diag([3.0, 0.5, 1.5]),
    "shear": np.array([[1.0, 0.8, 0.0], [0.0, 1.0, 0.3], [0.0, 0.0, 1.0]]),
    "mirror": np.diag([-1.0, 1.0, 1.0]) @ _rotation((0, 1, 1), 0.4),
    "rotate+scale": _rotation((0, 0, 1), 1.1) @ np.diag([2.0, 1.0, 0.25]),
    "near-singular 1e-12": np.diag([1.0, 1.0, 1e-12]) @ _rotation((1, 0, 0), 0.3),
}


@pytest.mark.parametrize("name", list(MATRICES))
def test_matches_normals_of_transformed_geometry(name, rng):
    A = MATRICES[name]
    tri = _triangles(rng)
    n = _face_normals(tri)
    moved = tri @ A.T
    want = _unit(_face_normals(moved))
    # Mirroring reverses the winding, so the recomputed normal flips: compare with the
    # orientation-preserving definition (outward stays outward) by undoing that flip.
    if np.linalg.det(A) < 0:
        want = -want
    M = np.eye(4)
    M[:3, :3] = A
    M[:3, 3] = (5, -2, 7)  # translation does not matter
    got = _unit(n @ lm.normal_matrix(M).T)
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_is_positive_multiple_of_inverse_transpose():
    for name, A in MATRICES.items():
        if "singular" in name:
            continue
        N = lm.normal_matrix(A)
        scale = abs(np.linalg.det(A))
        np.testing.assert_allclose(N, scale * np.linalg.inv(A).T, atol=1e-12, err_msg=name)


def test_singular_scale_zero_flattens_normals_to_axis(rng):
    A = np.diag([1.0, 1.0, 0.0]) @ _rotation((0, 0, 1), 0.5)
    n = rng.normal(size=(100, 3))
    got = n @ lm.normal_matrix(A).T
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got[:, :2], 0, atol=1e-15)
    np.testing.assert_array_equal(np.sign(got[:, 2]), np.sign(n[:, 2]))  # top stays up, bottom down
    # The inverse-transpose would be inf/NaN here.
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.inv(A)


def test_rank_one_maps_to_zero():
    got = lm.normal_matrix(np.diag([1.0, 0.0, 0.0]))
    assert np.array_equal(got, np.zeros((3, 3)))


@pytest.mark.parametrize("bad, exc", [(np.eye(2), ValueError), (np.eye(5), ValueError), ("abc", TypeError),
                                      (np.full((4, 4), np.nan), ValueError)])
def test_bad_matrix(bad, exc):
    with pytest.raises(exc, match="m must be"):
        lm.normal_matrix(bad)
