"""normal_matrix, checked against normals recomputed from transformed geometry; side_planes against clip coordinates."""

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


@pytest.mark.parametrize("bad, exc, words", [
    (np.eye(2), ValueError, "m must have shape (3, 3) or (4, 4), got shape (2, 2)"),
    (np.eye(5), ValueError, "got shape (5, 5)"),
    ("abc", TypeError, "m must be a 3×3 or 4×4 real matrix, got 'abc'"),
    (np.full((4, 4), np.nan), ValueError, "m must be finite"),
    (np.eye(3) * (1 + 1j), TypeError, "m must be real numbers, got complex values"),
    ([[1, 0, 0], [0, 1, 0], [0, 1j, 1]], TypeError, "complex"),
    ([[1, 0, 0], [0, 1], [0, 0, 1]], ValueError, "m must be a regular array"),
])
def test_bad_matrix(bad, exc, words):
    with pytest.raises(exc) as info:
        lm.normal_matrix(bad)
    assert words in str(info.value)


def test_errors_name_the_callers_parameter_and_stay_short():
    with pytest.raises(ValueError, match="^the actor's model matrix must be finite") as info:
        lm.normal_matrix(np.full((4, 4), np.inf), name="the actor's model matrix")
    with pytest.raises(ValueError) as info:
        lm.normal_matrix(np.zeros((1000, 1000)))
    assert len(str(info.value)) < 200  # the value is shown truncated, never whole


def _angle(a, b):
    """Angles between rows of a and b (atan2 of |a×b| and a·b: accurate near 0)."""
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("ij,ij->i", a, b))


SCALES = [10.0 ** e for e in range(-300, 301, 20)] + [1e-300, 1e300, 2.0 ** -997, 2.0 ** 996]


@pytest.mark.parametrize("name", [n for n in MATRICES if "singular" not in n] + ["near-singular 1e-12"])
def test_uniform_scale_over_the_float64_range(name, rng):
    """s·A lights like A for s from 1e-300 to 1e300: directions within 1e-12 rad."""
    A = MATRICES[name]
    n = rng.normal(size=(200, 3))
    want = _unit(n @ lm.normal_matrix(A).T)
    for s in SCALES:
        got = n @ lm.normal_matrix(s * A).T
        assert np.all(np.isfinite(got)), s
        assert np.all(np.linalg.norm(got, axis=1) > 0), s
        assert _angle(got, want).max() < 1e-12, (name, s)


def test_non_uniform_scale_over_the_float64_range(rng):
    """diag(s, s, 1)·R: normals (nx/s, ny/s, nz) after R, i.e. unit(R n ∘ (1, 1, s)), computed independently."""
    R = _rotation((1, 2, 3), 0.7)
    n = _unit(rng.normal(size=(200, 3)))
    for s in SCALES:
        A = np.diag([s, s, 1.0]) @ R
        got = n @ lm.normal_matrix(A).T
        # (diag(s, s, 1) R)^-T = diag(1/s, 1/s, 1) R, up to the positive factor s: diag(1, 1, s) R
        rn = n @ R.T
        big = max(1.0, s)
        want = _unit(rn * (np.array([1.0, 1.0, s]) / big))
        assert np.all(np.isfinite(got)), s
        assert _angle(got, want).max() < 1e-12, s


def test_ordinary_matrices_keep_the_exact_cofactor():
    """No rescaling inside 2**±200: the documented sign(det)·cof, e.g. diag(2, 1, 1) -> diag(1, 2, 2)."""
    assert lm.normal_matrix(np.diag([2.0, 1.0, 1.0]) * 2.0 ** 90).tolist() == \
        (np.diag([1.0, 2.0, 2.0]) * 2.0 ** 180).tolist()
    # beyond, an exact power-of-two multiple of it: A scaled into [1, 2) first
    assert lm.normal_matrix(np.diag([2.0, 1.0, 1.0]) * 2.0 ** 300).tolist() == \
        (np.diag([1.0, 2.0, 2.0]) * 2.0 ** -2).tolist()
    big = lm.normal_matrix(np.eye(3) * 1e300)
    assert np.all(np.isfinite(big)) and np.allclose(big / big[0, 0], np.eye(3), atol=0)


def test_user_matrix_not_modified():
    M = np.diag([1e300, 2e300, 3e300, 1.0])
    before = M.copy()
    lm.normal_matrix(M)
    assert np.array_equal(M, before)


@pytest.mark.parametrize("parallel", [False, True])
def test_side_planes_keep_what_projects_inside_the_clip_square(rng, parallel):
    """Against the clip coordinates themselves: |x_clip| <= w and |y_clip| <= w, for a VTK camera."""
    import vtk

    from lightmodel.transforms import side_planes, vtk_to_numpy_matrix

    cam = vtk.vtkCamera()
    cam.SetPosition(3, -2, 5)
    cam.SetFocalPoint(0.5, 0.2, -0.3)
    cam.SetViewUp(0.1, 1, 0.2)
    cam.SetViewAngle(35)
    cam.SetWindowCenter(0.2, -0.1)
    cam.SetParallelProjection(parallel)
    cam.SetParallelScale(1.7)
    cam.SetClippingRange(0.5, 50)
    clip = vtk_to_numpy_matrix(cam.GetCompositeProjectionTransformMatrix(1.6, -1, 1))
    pts = rng.uniform(-6, 6, (20_000, 3))
    h = np.c_[pts, np.ones(len(pts))] @ clip.T
    w = h[:, 3]
    inside = (np.abs(h[:, 0]) <= w) & (np.abs(h[:, 1]) <= w)
    planes = side_planes(clip)
    assert np.allclose(np.linalg.norm(planes[:, :3], axis=1), 1)
    dist = pts @ planes[:, :3].T + planes[:, 3]
    margin = 1e-9 * 6
    assert np.all((dist >= -margin).all(axis=1)[inside])
    assert not np.any((dist > margin).all(axis=1)[~inside])
    assert 0.05 < inside.mean() < 0.95


def test_side_planes_reject_a_bad_matrix():
    from lightmodel.transforms import side_planes

    with pytest.raises(ValueError, match="clip"):
        side_planes(np.eye(3))
    with pytest.raises(ValueError, match="clip"):
        side_planes(np.full((4, 4), np.nan))
    assert side_planes(np.zeros((4, 4))).tolist() == [[0, 0, 0, 1]] * 4  # degenerate: keeps everything
