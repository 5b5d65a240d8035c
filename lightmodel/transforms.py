"""Normal transforms and the matrices of actors and cameras.

Defines
-------
normal_matrix
    The 3×3 that maps normals for a model or model-view matrix: the
    inverse-transpose of its upper 3×3 up to a positive scale, computed as
    ``sign(det)·cofactor`` so it stays finite and correct for singular and
    near-singular matrices.
vtk_to_numpy_matrix, actor_matrix, camera_view_matrix
    Matrices of VTK objects as NumPy arrays.

Why the inverse-transpose: a normal n is the coefficient vector of the tangent
plane, n·v = 0 for every tangent v. After v' = M v, the plane's coefficients
must satisfy n'·(M v) = 0, so n' = M⁻ᵀ n (lecture notes, "What about
normals?"). Only the direction of n' matters, so any positive multiple of M⁻ᵀ
works: the cofactor matrix ``cof(M) = det(M)·M⁻ᵀ`` needs no division and stays
finite when det(M) = 0.
"""

from __future__ import annotations

import numpy as np

__all__ = ["normal_matrix", "vtk_to_numpy_matrix", "actor_matrix", "camera_view_matrix"]


def _upper3x3(m, name: str = "m") -> np.ndarray:
    try:
        a = np.asarray(m, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be a 3×3 or 4×4 real matrix, got {m!r}") from exc
    if a.shape not in ((3, 3), (4, 4)):
        raise ValueError(f"{name} must be a 3×3 or 4×4 matrix, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got {m!r}")
    return a[:3, :3]


def normal_matrix(m) -> np.ndarray:
    """The matrix that transforms normals for the model(-view) matrix ``m``.

    Parameters
    ----------
    m : array_like, shape (4, 4) or (3, 3)
        A model or model-view matrix (column vectors: ``p' = m @ p``); for a
        4×4 only the upper 3×3 matters (translation does not move normals).

    Returns
    -------
    ndarray, shape (3, 3)
        ``sign(det A)·cof(A)`` for the upper 3×3 ``A``, which equals
        ``|det A|·(A⁻¹)ᵀ``: the inverse-transpose up to a positive scale.
        Transformed normals need normalising afterwards (as any normal does).

    Notes
    -----
    *Mirroring* (det < 0): the factor sign(det) keeps the result a positive
    multiple of the inverse-transpose, so an outward normal stays outward.
    The cofactor alone would flip every normal of a mirrored actor.

    *Singular* (det = 0, e.g. a scale of 0 along one axis): the inverse does
    not exist but the cofactor does, and it maps every normal onto the
    directions normal to the flattened geometry (for ``diag(1, 1, 0)`` every
    normal becomes ±z, correctly lighting the disc a sphere flattens into). The
    sign is taken as +1 when det is exactly 0; where the cofactor is zero too
    (rank ≤ 1, a surface collapsed to a line or point) normals map to zero,
    and the model treats a zero normal as ambient-only. A near-singular matrix
    (scale 1e-12) gives finite, correctly oriented normals with no division.

    Examples
    --------
    A non-uniform scale: normals scale by the inverse factors.

    >>> import numpy as np
    >>> normal_matrix(np.diag([2.0, 1.0, 1.0])).tolist()
    [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]

    Flattening along z keeps only the z component:

    >>> normal_matrix(np.diag([1.0, 1.0, 0.0])).tolist()
    [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    a = _upper3x3(m)
    # Cofactor matrix: row i is the cross product of the other two rows, which is
    # exactly det(A)·inv(A).T, computed without any division.
    cof = np.empty((3, 3))
    cof[0] = np.cross(a[1], a[2])
    cof[1] = np.cross(a[2], a[0])
    cof[2] = np.cross(a[0], a[1])
    det = float(a[0] @ cof[0])
    return -cof if det < 0 else cof


def vtk_to_numpy_matrix(matrix) -> np.ndarray:
    """A vtkMatrix4x4 or vtkMatrix3x3 as a NumPy array.

    Examples
    --------
    >>> import vtk
    >>> vtk_to_numpy_matrix(vtk.vtkMatrix4x4()).tolist()[0]
    [1.0, 0.0, 0.0, 0.0]
    """
    size = 4 if matrix.IsA("vtkMatrix4x4") else 3
    return np.array([[matrix.GetElement(i, j) for j in range(size)] for i in range(size)])


def actor_matrix(actor) -> np.ndarray:
    """The actor's model matrix (position, orientation, scale, origin and user matrix)."""
    return vtk_to_numpy_matrix(actor.GetMatrix())


def camera_view_matrix(camera) -> np.ndarray:
    """The camera's world-to-view (model-view without the model) matrix."""
    return vtk_to_numpy_matrix(camera.GetViewTransformMatrix())
