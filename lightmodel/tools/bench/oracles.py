"""The oracles of the property sweeps: checks of the model and of the backends against each other.

``lightmodel bench`` runs them at run time (:mod:`lightmodel.tools.bench.sweeps`);
the test suite's property-based tests use them too.

Defines
-------
check_shade_extremes
    Properties of :func:`lightmodel.shade` on extreme input (finite, in
    [0, 1], float32 within its bound of float64).
render_case
    A small sphere scene for the cross-backend sweeps.
check_render_agreement
    The shader against the NumPy backend (Gouraud) or
    :func:`lightmodel.render_reference` (Phong) on one case.
on_cutoff, needle, singular_pixels
    The cases and pixels where rounding alone decides a colour, excluded
    from the comparisons, each with the reason.
strategies
    The hypothesis strategies of the sweeps (shininess; render cases).
"""

from __future__ import annotations

from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from ...options import Shading
from ...tolerance import RENDER_FRACTION, RENDER_TOL
from .window import grab

#: A render case of the cross-backend sweeps (see :func:`render_case`).
Case = dict[str, Any]

__all__ = ["check_shade_extremes", "render_case", "check_render_agreement", "on_cutoff", "needle",
           "singular_pixels", "strategies", "CUTOFF_NDL"]


def check_shade_extremes(points: ArrayLike, normals: ArrayLike, material: Any, lights: Any,
                         eye: ArrayLike | None = None, view_direction: ArrayLike | None = None) -> list[str]:
    """Properties of :func:`lightmodel.shade` on extreme input; returns a list of failures (empty: passed).

    * float64 and float32 results are finite and in [0, 1];
    * float32 agrees with float64 within :func:`lightmodel.tolerance.shade_f32_tolerance`
      at every point and channel: the bound rounding can explain there, from
      the conditioning of each light and view vector, the shininess, the
      coefficients and intensities (it admits the whole specular term where
      float32 may put N·L on the other side of 0, and the whole term of a
      light or eye exactly on the point).
    """
    from ...model import shade
    from ...tolerance import shade_f32_tolerance

    problems = []
    kw = {"eye": eye} if eye is not None else {"view_direction": view_direction}
    out64 = shade(np.asarray(points, np.float64), np.asarray(normals, np.float64), material, lights, **kw)
    out32 = shade(np.asarray(points, np.float32), np.asarray(normals, np.float32), material, lights, **kw)
    for name, out in (("float64", out64), ("float32", out32)):
        if not np.all(np.isfinite(out)):
            problems.append(f"{name}: non-finite output {out[~np.isfinite(out)][:3]}")
        elif out.min() < 0 or out.max() > 1:
            problems.append(f"{name}: output outside [0, 1]: {out.min()}..{out.max()}")
    if problems:
        return problems
    tol = shade_f32_tolerance(points, normals, material, lights, **kw)
    d = np.abs(out64 - out32.astype(np.float64))
    ratio = d / tol
    if ratio.max() > 1:
        i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        problems.append(f"float32 differs from float64 by {d[i, j]:.3g} > tolerance {tol[i, j]:.3g} "
                        f"at point {i}, channel {j}")
    return problems


def _transform(scale: Any, angle: float, axis: Any, offset: Any) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    k = np.asarray(axis, float)
    k = k / np.linalg.norm(k)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    R = np.eye(3) + s * K + (1 - c) * K @ K
    M = np.eye(4)
    M[:3, :3] = R @ np.diag(scale)
    M[:3, 3] = offset
    return M


def render_case(case: Case, window: int = 64) -> tuple[Any, Any, np.ndarray, Any, list[Any]]:
    """A small sphere scene for the cross-backend sweeps.

    ``case``: dict with ``scale`` (3 signed numbers: mirrored when their
    product is negative, near-singular when one is tiny against the others),
    ``angle`` and ``axis`` (rotation), ``offset`` (translation, up to ±1e8),
    ``ns`` (shininess), ``light`` (``"grazing"``, ``"surface"``: a point light
    exactly on a vertex, or ``"far"``), ``parallel`` (camera projection).

    Returns ``(plotter, mesh, M, material, lights)`` with the camera fitted to
    the transformed sphere; the caller adds actors and closes the plotter.
    """
    import pyvista as pv

    from ...analytic import Sphere
    from ...scene import AmbientLight, DirectionalLight, Light, Material, PointLight

    mesh = Sphere(1.0).mesh(400)
    sc = np.abs(np.asarray(case["scale"], float))
    if sc.min() < 1e-2 * sc.max():
        # A closed surface squashed this thin has two layers closer than the depth buffer resolves: which one
        # shows is decided by depth rounding and draw order, not lighting. Keep one layer (a hemisphere).
        axis = np.eye(3)[int(np.argmin(sc))]
        keep = mesh.points @ axis >= -1e-9
        mesh = mesh.extract_points(keep, adjacent_cells=False).extract_surface(algorithm="dataset_surface")
        mesh.point_data.active_normals_name = "Normals"
        mesh.GetPointData().SetActiveScalars(None)
    M = _transform(case["scale"], case["angle"], case["axis"], case["offset"])
    wp = mesh.points @ M[:3, :3].T + M[:3, 3]
    center = M[:3, 3].copy()
    radius = float(np.abs(np.asarray(case["scale"])).max())
    view = np.array([0.3, 0.4, 1.0]) / np.linalg.norm([0.3, 0.4, 1.0])
    lights: list[Light]
    if case["light"] == "grazing":
        # directional light perpendicular to the viewing direction: N·L crosses 0 on the visible silhouette band
        lights = [DirectionalLight(tuple(-np.cross(view, [0.0, 1.0, 0.0])), intensity=0.5)]
    elif case["light"] == "surface":
        lights = [PointLight(tuple(wp[int(np.argmax(wp @ view))]), intensity=0.5)]
    else:
        lights = [PointLight(tuple(center + radius * np.array([3.0, 4.0, 5.0])), intensity=0.5)]
    lights = [AmbientLight(1.0)] + lights + [DirectionalLight((-0.2, -0.3, -1.0), intensity=0.5)]
    # ka·La + kd·ΣLd + ks·ΣLs ≤ 1: no clipping, so per-vertex clamping (NumPy) equals per-fragment clamping (GLSL)
    material = Material(ambient=0.1, diffuse=(0.5, 0.4, 0.3), specular=0.4, shininess=case["ns"])
    pl = pv.Plotter(off_screen=True, window_size=[window, window])
    pl.ren_win.SetMultiSamples(0)
    pl.set_background((0.0, 0.0, 0.0))
    pl.camera.position = tuple(center + 4.5 * radius * view)
    pl.camera.focal_point = tuple(center)
    pl.camera.up = (0.0, 1.0, 0.0)
    if case.get("parallel"):
        pl.camera.parallel_projection = True
        pl.camera.parallel_scale = 1.3 * radius
    return pl, mesh, M, material, lights


def on_cutoff(case: Case) -> bool:
    """Whether a case sits on the specular cut-off over an area: a flattened (near-singular) surface with a
    light in its plane has N·L = 0 at every point, so float32 rounding alone decides at every pixel whether
    that light's specular term ``ks·Ls·I·max(V·R, 0)^ns`` (R = −L there) is on. With a point light on one of
    its vertices (``"surface"``) V·R = −V·L takes any value, so the jump is visible at any ns; with the
    ``"grazing"`` light, perpendicular to the view, V·R ≈ 0 and the jump is visible for ns < 1 only
    (``test_cutoff_case_is_float32_rounding``). Such cases are excluded from the cross-backend sweeps
    (hypothesis ``assume``; counted as skipped in the bench).

    A point light on a vertex of a surface that is not flattened is not excluded: it is singular at that
    vertex only (its neighbours see the light at N·L ≈ −0.1, well off the cut-off), whose pixels
    :func:`singular_pixels` takes out of the Gouraud comparison."""
    sc = np.abs(np.asarray(case["scale"], float))
    flat = sc.min() < 1e-2 * sc.max()
    return bool(flat and (case["light"] == "surface" or (case["light"] == "grazing" and case["ns"] < 1)))


def needle(case: Case) -> bool:
    """Whether a case collapses the sphere onto a line (two axes under 1e-2 of the largest).

    Its triangles are then slivers (aspect down to 1e-6) covering a few pixels at most. The GPU computes
    their barycentric coordinates in float32 with a relative error of about u/aspect (6e-2 at 1e-6), while
    :func:`render_reference` intersects each pixel's ray with the triangle in float64, so interpolated
    normals, hence per-fragment colours, differ by rounding alone (3 levels on the one pixel of
    ``scale=(1e-8, 1e-14, 1e-14)``). Excluded from the per-fragment comparison only; the Gouraud one
    interpolates colours with the same rasteriser on both sides and keeps them."""
    sc = np.sort(np.abs(np.asarray(case["scale"], float)))
    return bool(sc[1] < 1e-2 * sc[2])


#: |N·L| (float64) below which the shader's float32 (normal matrix, normals, light vectors: a few u each,
#: times the conditioning of a flattened normal matrix) may put a vertex on the other side of the cut-off.
CUTOFF_NDL = 1e-5


def singular_pixels(pl: Any, mesh: Any, M: np.ndarray, lights: Any, shape: tuple[int, int],
                    material: Any = None) -> np.ndarray:
    """Pixels whose Gouraud colour depends on a vertex at a discontinuity of the model, where rounding
    alone decides its colour. Two kinds of vertex:

    * a vertex exactly at a point light: L = unit(P_light − P) is undefined there. The model (and the
      NumPy backend, in float64) takes L = 0, no diffuse or specular term, while the shader's float32
      P_light − P is rounding noise of about u·|P_view| (the two sides of the subtraction come from the
      CPU in float64 and from the GPU's MCVCMatrix in float32), whose direction, hence N·L and the vertex
      colour, rounding decides: up to kd·Ld·I + ks·Ls·I apart. Moving the light 1e-3 of the radius off
      the vertex brings every pixel back within 1 level (``test_light_on_a_vertex_is_singular_there_only``).
    * a vertex on the specular cut-off, |N·L| < :data:`CUTOFF_NDL` in float64 (the poles of the sphere
      under the ``"grazing"`` light, N·L = 2e-17): the specular term of that light, up to ks·Ls·I (all
      of it at ns = 0), is on or off as float32 rounds N·L. Only where ks·Ls·I reaches 1/255.

    Per-vertex shading spreads such a vertex's colour over its triangles (about 1 % of a 64×64 view of
    the 400-vertex sphere). Returns a boolean (H, W) mask of the pixels those triangles cover (dilated by
    one pixel), empty when no vertex is at a discontinuity.
    """
    from matplotlib.path import Path as MPath

    from ...scene import DirectionalLight, PointLight
    from ...transforms import normal_matrix

    h, w = shape
    mask = np.zeros((h, w), bool)
    wp = np.asarray(mesh.points, float) @ M[:3, :3].T + M[:3, 3]
    flagged = np.zeros(len(wp), bool)
    normals = mesh.point_data.get("Normals")
    N = None
    if normals is not None:
        N = np.asarray(normals, float) @ normal_matrix(M).T
        n = np.linalg.norm(N, axis=1, keepdims=True)
        N = np.divide(N, n, out=np.zeros_like(N), where=n > 0)
    cam = pl.camera
    if cam.parallel_projection:
        V_all = -np.asarray(cam.direction, float)
    else:
        V_all = np.asarray(cam.position, float) - wp
        V_all /= np.maximum(np.linalg.norm(V_all, axis=1, keepdims=True), 1e-300)
    for light in lights:
        if isinstance(light, PointLight):
            D = np.asarray(light.position, float) - wp
            flagged |= np.all(D == 0, axis=1)
        elif isinstance(light, DirectionalLight):
            D = np.broadcast_to(-np.asarray(light.direction, float), wp.shape)
        else:
            continue
        if N is None:
            continue
        dl = np.linalg.norm(D, axis=1)
        L = D / np.where(dl > 0, dl, 1)[:, None]
        ndl = np.einsum("ij,ij->i", N, L)
        near = (np.abs(ndl) < CUTOFF_NDL) & (dl > 0)
        if not near.any():
            continue
        # the jump: ks·Ls·I·max(V·R, 0)^ns (0^0 = 1), in levels of 255
        R = 2 * ndl[:, None] * N - L
        V = V_all[near] if V_all.ndim == 2 else V_all[None]
        vr = np.maximum(np.einsum("ij,ij->i", np.broadcast_to(V, R[near].shape), R[near]), 0)
        ks = np.max(np.asarray(material.ks) * np.asarray(light.Ls)) if material is not None else 1.0
        ns = material.ns if material is not None else 0.0
        jump = 255 * light.intensity * ks * (np.ones_like(vr) if ns == 0 else vr**ns)
        idx = np.flatnonzero(near)
        flagged[idx[jump >= 1]] = True
    on = np.flatnonzero(flagged)
    if not len(on):
        return mask
    tri_mesh = mesh if mesh.is_all_triangles else mesh.triangulate()
    faces = tri_mesh.faces.reshape(-1, 4)[:, 1:]
    ren = pl.renderer
    cols, rows = np.meshgrid(np.arange(w), np.arange(h))
    centres = np.c_[cols.ravel(), rows.ravel()]
    for tri in faces[np.isin(faces, on).any(axis=1)]:
        xy = []
        for p in wp[tri]:
            ren.SetWorldPoint(*p, 1.0)
            ren.WorldToDisplay()
            x, y, _ = ren.GetDisplayPoint()
            xy.append((x, h - 1 - y))  # image rows run top to bottom
        mask |= MPath(xy).contains_points(centres, radius=1e-9).reshape(h, w)
    if mask.any():  # one pixel of margin: pixel centres against rasterisation rules
        m = mask.copy()
        m[1:] |= mask[:-1]
        m[:-1] |= mask[1:]
        m[:, 1:] |= mask[:, :-1]
        m[:, :-1] |= mask[:, 1:]
        mask = m
    return mask


def check_render_agreement(case: Case, mode: str, window: int = 64) -> tuple[list[str], dict[str, Any]]:
    """Shader against NumPy on one case: ``mode="gouraud"`` compares the per-vertex shader with the NumPy
    backend's per-point colours; ``mode="phong"`` the per-fragment shader with :func:`render_reference`.

    Passes when every NumPy value is finite and in [0, 1] and at least
    :data:`RENDER_FRACTION` of the pixels either covers are within
    :data:`RENDER_TOL` levels of 255 in every channel. Returns
    ``(failures, stats)``.
    """
    import vtk

    from ... import lighting as lmlight
    from ...metrics import covered_mask
    from ...reference import render_reference

    pl, mesh, M, material, lights = render_case(case, window)
    problems: list[str] = []
    stats: dict[str, Any] = {}
    try:
        vm = vtk.vtkMatrix4x4()
        for i in range(4):
            for j in range(4):
                vm.SetElement(i, j, M[i, j])
        a = pl.add_mesh(mesh, color="white", smooth_shading=True)
        a.SetUserMatrix(vm)
        pl.renderer.ResetCameraClippingRange()
        lit = lmlight.apply(a, material, lights, shading=cast(Shading, mode), backend="shader")
        if lit.backend != "shader":
            problems.append(f"shader backend unavailable (got {lit.backend})")
            return problems, stats
        shader_img = grab(pl)
        if mode == "phong":
            ref = render_reference(pl)
            if not (np.all(np.isfinite(ref)) and ref.min() >= 0 and ref.max() <= 1):
                problems.append("render_reference: values not finite or outside [0, 1]")
            other = np.round(ref * 255).astype(np.uint8)
        else:
            b = pl.add_mesh(mesh, color="white", smooth_shading=True)
            b.SetUserMatrix(vm)
            lmlight.apply(b, material, lights, shading="gouraud", backend="numpy")
            a.SetVisibility(False)
            other = grab(pl)
            lmlight.remove(b)
        lmlight.remove(a)
        mask = covered_mask(shader_img, other, background=np.zeros(3, np.uint8))
        d = np.abs(shader_img.astype(int) - other.astype(int)).max(axis=-1)
        singular = np.zeros_like(mask)
        if mode == "gouraud":
            singular = singular_pixels(pl, mesh, M, lights, mask.shape, material) & mask
            mask &= ~singular
        n = int(mask.sum())
        within = float((d[mask] <= RENDER_TOL).mean()) if n else 1.0
        stats = {"pixels": n, "within": within, "max_diff": int(d[mask].max()) if n else 0,
                 "singular_pixels": int(singular.sum()),
                 "singular_max_diff": int(d[singular].max()) if singular.any() else 0}
        if n and within < RENDER_FRACTION:
            problems.append(f"{mode}: only {within:.4f} of {n} pixels within {RENDER_TOL}/255 "
                            f"(max {stats['max_diff']})")
    finally:
        pl.close()
    return problems, stats



def strategies() -> dict[str, Any]:
    from hypothesis import strategies as st

    ns = st.one_of(st.sampled_from([0.0, 1e-3, 0.5, 1.0, 128.0, 1e3, 1e4, 1e6]),
                   st.floats(0, 1e6, allow_nan=False, allow_infinity=False))
    mag = st.sampled_from([1e-8, 1e-4, 1.0, 1e3])
    sign = st.sampled_from([1.0, -1.0])
    squash = st.sampled_from([1.0, 1.0, 0.3, 1e-6])

    @st.composite
    def case(draw: Any) -> Case:
        s = draw(mag)
        scale = [s * draw(sign) * draw(squash) for _ in range(3)]
        scale[0] = s * draw(sign)  # at least one axis at full size
        offset_mag = draw(st.sampled_from([0.0, 1.0, 1e3, 1e6])) * s
        if s >= 1:
            offset_mag = draw(st.sampled_from([0.0, 10.0, 1e4, 1e8]))
        direction = draw(st.sampled_from([(1, 0, 0), (0.6, -0.8, 0), (0.3, 0.5, -0.81)]))
        return dict(scale=tuple(scale), angle=draw(st.floats(0, 2 * np.pi)),
                    axis=draw(st.sampled_from([(0, 0, 1), (1, 1, 0), (0.2, -0.5, 0.8)])),
                    offset=tuple(offset_mag * np.asarray(direction, float)), ns=draw(ns),
                    light=draw(st.sampled_from(["far", "grazing", "surface"])),
                    parallel=draw(st.booleans()))

    return {"ns": ns, "case": case()}

