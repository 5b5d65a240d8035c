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
side_planes
    The four side planes of a view frustum (left, right, bottom, top) from
    its world-to-clip matrix.

Why the inverse-transpose: a normal n is the coefficient vector of the tangent
plane, n·v = 0 for every tangent v. After v' = M v, the plane's coefficients
must satisfy n'·(M v) = 0, so n' = M⁻ᵀ n (lecture notes, "What about
normals?"). Only the direction of n' matters, so any positive multiple of M⁻ᵀ
works: the cofactor matrix ``cof(M) = det(M)·M⁻ᵀ`` needs no division and stays
finite when det(M) = 0.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .inputs import real_array

__all__ = ["normal_matrix", "vtk_to_numpy_matrix", "actor_matrix", "camera_view_matrix", "side_planes"]


def _upper3x3(m: ArrayLike, name: str = "m") -> NDArray[np.float64]:
    a = real_array(m, name, shapes=((3, 3), (4, 4)), what="a 3×3 or 4×4 real matrix")
    return a[:3, :3]


#: Entries of A within 2**±_SAFE_EXPONENT keep the exact cofactor: its products
#: of two entries stay far from float64's overflow (2**1024) and subnormals (2**-1022).
_SAFE_EXPONENT = 200


def normal_matrix(m: ArrayLike, *, name: str = "m") -> NDArray[np.float64]:
    """The matrix that transforms normals for the model(-view) matrix ``m``.

    Parameters
    ----------
    m : array_like, shape (4, 4) or (3, 3)
        A model or model-view matrix (column vectors: ``p' = m @ p``); for a
        4×4 only the upper 3×3 matters (translation does not move normals).
        Real and finite; any scale float64 holds (1e-300 to 1e300) works.
    name : str, optional
        What ``m`` is, for the error messages (callers pass their public
        name, e.g. "the actor's model matrix").

    Returns
    -------
    ndarray, shape (3, 3)
        ``sign(det A)·cof(A)`` for the upper 3×3 ``A``, which equals
        ``|det A|·(A⁻¹)ᵀ``: the inverse-transpose up to a positive scale.
        Transformed normals need normalising afterwards (as any normal does).
        Where the largest entry of ``A`` is beyond 2**±200 (where the
        cofactor's products would overflow or lose precision in subnormals),
        ``A`` is first scaled by a power of two bringing it into [1, 2):
        the result is then an exact power-of-two multiple of the above, with
        the same directions.

    Raises
    ------
    TypeError
        For complex numbers or non-numbers (naming ``name``).
    ValueError
        For a ragged list, a shape other than 3×3 or 4×4, NaN or inf.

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

    A uniform scale of 1e300 (the cofactor alone would be 1e600, inf):

    >>> n = normal_matrix(np.diag([1e300, 1e300, 1e300])) @ [0.0, 0.6, 0.8]
    >>> (n / np.linalg.norm(n)).round(12).tolist()
    [0.0, 0.6, 0.8]
    """
    a = _upper3x3(m, name)
    top = float(np.abs(a).max())
    if top > 0.0:
        exponent = np.frexp(top)[1] - 1  # top = f·2**exponent, f in [1, 2)
        if abs(exponent) > _SAFE_EXPONENT:
            a = np.ldexp(a, -exponent)  # exact: a power of two
    # Cofactor matrix: row i is the cross product of the other two rows, which is
    # exactly det(A)·inv(A).T, computed without any division.
    cof = np.empty((3, 3))
    cof[0] = np.cross(a[1], a[2])
    cof[1] = np.cross(a[2], a[0])
    cof[2] = np.cross(a[0], a[1])
    det = float(a[0] @ cof[0])
    return -cof if det < 0 else cof


def vtk_to_numpy_matrix(matrix: Any) -> NDArray[np.float64]:
    """A vtkMatrix4x4 or vtkMatrix3x3 as a NumPy array.

    Examples
    --------
    >>> import vtk
    >>> vtk_to_numpy_matrix(vtk.vtkMatrix4x4()).tolist()[0]
    [1.0, 0.0, 0.0, 0.0]
    """
    size = 4 if matrix.IsA("vtkMatrix4x4") else 3
    return np.array([[matrix.GetElement(i, j) for j in range(size)] for i in range(size)])


def actor_matrix(actor: Any) -> NDArray[np.float64]:
    """The actor's model matrix (position, orientation, scale, origin and user matrix)."""
    return vtk_to_numpy_matrix(actor.GetMatrix())


def camera_view_matrix(camera: Any) -> NDArray[np.float64]:
    """The camera's world-to-view (model-view without the model) matrix."""
    return vtk_to_numpy_matrix(camera.GetViewTransformMatrix())


def side_planes(clip: ArrayLike) -> NDArray[np.float64]:
    """The left, right, bottom and top planes of the frustum of a world-to-clip matrix, as (4, 4) rows.

    A point x is drawn only where ``-w <= x_clip <= w`` and ``-w <= y_clip <= w``, with
    ``(x_clip, y_clip, z_clip, w) = clip·(x, 1)``: that is ``(r3 ± r0)·(x, 1) >= 0`` and
    ``(r3 ± r1)·(x, 1) >= 0`` for the matrix's rows r. Each row ``(a, b, c, d)`` is scaled so
    that ``(a, b, c)`` is a unit vector pointing inward: ``a·x + b·y + c·z + d`` is the signed
    distance to the plane. The near and far planes are left out (VTK fits them to the scene).
    A degenerate row (zero normal) is returned as ``(0, 0, 0, 1)``: it keeps everything.

    Examples
    --------
    >>> planes = side_planes(np.eye(4))  # clip = world: the slab |x|, |y| <= 1
    >>> planes.tolist()
    [[1.0, 0.0, 0.0, 1.0], [-1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0], [0.0, -1.0, 0.0, 1.0]]
    """
    m = real_array(clip, "clip", shape=(4, 4))
    rows = np.array([m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1]])
    length = np.linalg.norm(rows[:, :3], axis=1)
    out = np.zeros((4, 4))
    out[:, 3] = 1.0
    ok = length > 0
    out[ok] = rows[ok] / length[ok, None]
    return out
