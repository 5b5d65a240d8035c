"""Tests of lightmodel/reference.py and analytic.py: the per-pixel NumPy reference and the analytic surfaces.

Acceptance (issue 6): ``render_reference`` agrees with the Phong shader to
|ΔRGB| <= 2/255 on at least 99.5 % of covered pixels. Anti-aliasing is off
in every plotter here (``SetMultiSamples(0)``): a per-pixel reference does not
blend edges.
"""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter
from lightmodel.analytic import Sphere, Superquadric, Torus, render_analytic
from lightmodel.metrics import compare
from lightmodel.reference import fan_triangles, render_reference

import pyvista as pv  # noqa: E402 - a runtime dependency: never skip without it

MATERIAL = lm.Material(ambient=0.15, diffuse=(0.7, 0.5, 0.35), specular=0.45, shininess=60)
LIGHTS = [lm.AmbientLight(0.8), lm.PointLight((3, 4, 5), intensity=0.7), lm.DirectionalLight((1, -1, -1), intensity=0.4)]


def plotter(size=(120, 120)):
    pl = offscreen_plotter(size)
    pl.ren_win.SetMultiSamples(0)
    pl.set_background((0.05, 0.05, 0.08))
    return pl


def look(pl, position=(3, 2.5, 4)):
    pl.camera_position = [position, (0, 0, 0), (0, 1, 0)]
    pl.renderer.ResetCameraClippingRange()


@pytest.mark.parametrize("surface", [Sphere(), Torus(1.0, 0.4), Superquadric((1, 0.8, 0.6), 0.5, 0.7)],
                         ids=["sphere", "torus", "superquadric"])
@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_matches_shader(surface, shading):
    """The reference's mode equals the shader's mode: 2/255 on 99.5 % of covered pixels."""
    pl = plotter()
    try:
        a = pl.add_mesh(surface.mesh(1500), smooth_shading=True)
        look(pl)
        lit = lm.apply(a, MATERIAL, LIGHTS, shading=shading, backend="shader")
        assert lit.backend == "shader"
        img = grab(pl)
        ref, info = render_reference(pl, shading=shading, return_info=True)
        c = compare(img, ref, info["mask"])
        assert info["pixels"] > 2000
        assert c["rgb_within_2"] >= 0.995, c
    finally:
        pl.close()


def test_transformed_actor_parallel_camera_and_scalars():
    """A scaled, rotated, translated actor with cell colours and a parallel camera."""
    pl = plotter()
    try:
        mesh = Sphere().mesh(800)
        mesh.cell_data["rgb"] = (np.random.default_rng(1).uniform(0.3, 1, (mesh.n_cells, 3)) * 255).astype(np.uint8)
        a = pl.add_mesh(mesh, scalars="rgb", rgb=True, smooth_shading=True, preference="cell")
        a.scale = (1.5, 0.7, 1.0)
        a.orientation = (20, 30, 10)
        a.position = (0.3, -0.2, 0.1)
        look(pl)
        pl.camera.parallel_projection = True
        pl.camera.parallel_scale = 1.6
        lm.apply(a, MATERIAL, LIGHTS, shading="phong", backend="shader")
        img = grab(pl)
        ref, info = render_reference(pl, return_info=True)
        assert compare(img, ref, info["mask"])["rgb_within_2"] >= 0.995
    finally:
        pl.close()


def test_background_and_occluders():
    """Uncovered pixels are the background; an actor lightmodel does not light hides what is behind it."""
    pl = plotter()
    try:
        a = pl.add_mesh(Sphere().mesh(600), smooth_shading=True)
        pl.add_mesh(pv.Cube(center=(0, 0, 1.5), x_length=0.6, y_length=0.6, z_length=0.6), color="red")
        look(pl, (0, 0, 5))
        lm.apply(a, MATERIAL, LIGHTS, backend="shader")
        img = grab(pl)
        ref, info = render_reference(pl, return_info=True)
        bg = np.asarray(pl.renderer.GetBackground())
        assert np.allclose(ref[0, 0], bg)
        centre = ref[60, 60]
        assert not info["mask"][60, 60], "the cube covers the centre"
        assert np.allclose(centre * 255, img[60, 60], atol=2)  # taken from the render
        bgref = render_reference(pl, others="background")
        assert np.allclose(bgref[60, 60], bg)
    finally:
        pl.close()


def test_numpy_backend_actor_is_read_without_its_back_actor():
    pl = plotter()
    try:
        a = pl.add_mesh(Sphere().mesh(600), smooth_shading=True)
        look(pl)
        lm.apply(a, MATERIAL, LIGHTS, shading="gouraud", backend="numpy")
        ref, info = render_reference(pl, return_info=True)
        assert info["pixels"] > 2000
        assert np.isfinite(ref).all()
    finally:
        pl.close()


def test_bad_arguments():
    pl = plotter()
    try:
        with pytest.raises(ValueError, match="shading"):
            render_reference(pl, shading="pbr")
        with pytest.raises(ValueError, match="others"):
            render_reference(pl, others="x")
    finally:
        pl.close()
    with pytest.raises(TypeError):
        render_reference(object())


# --------------------------------------------------------------------------- analytic surfaces
@pytest.mark.parametrize("surface", [Sphere(1.3), Torus(1.0, 0.3), Superquadric((1, 0.7, 0.5), 0.4, 0.8)])
def test_mesh_lies_on_the_surface_with_its_normals(surface):
    m = surface.mesh(3000)
    assert 2000 < m.n_points < 4500
    assert np.abs(surface.implicit(m.points)).max() < 1e-6
    n = m.point_data["Normals"]
    assert np.allclose(np.linalg.norm(n, axis=1), 1)
    # outward: moving along the normal leaves the solid
    assert (surface.implicit(m.points + 1e-3 * n) > 0).all()
    tris, _ = fan_triangles(m)
    assert len(tris) == m.n_cells


@pytest.mark.parametrize("surface", [Sphere(1.3), Torus(1.0, 0.3), Superquadric((1, 0.7, 0.5), 0.4, 0.8)])
def test_intersection_is_on_the_surface_and_first(surface, rng):
    o = rng.normal(size=(400, 3))
    o = 6 * o / np.linalg.norm(o, axis=1, keepdims=True)
    target = rng.uniform(-0.8, 0.8, (400, 3))
    d = target - o
    t = surface.intersect(o, d)
    hit = np.isfinite(t)
    assert hit.sum() > 50
    p = o[hit] + t[hit, None] * d[hit]
    assert np.abs(surface.implicit(p)).max() < 1e-8
    # nothing before the hit: samples on [0, t) are outside
    for frac in (0.25, 0.5, 0.9, 0.999):
        q = o[hit] + (frac * t[hit])[:, None] * d[hit]
        assert (surface.implicit(q) > 0).all()


def test_torus_rays_through_the_hole_miss():
    t = Torus(1.0, 0.3).intersect(np.array([[0.0, 0.0, 5.0]]), np.array([[0.0, 0.0, -1.0]]))
    assert np.isnan(t[0])


def test_analytic_reference_converges_to_phong_on_fine_meshes():
    """Per-fragment Phong on finer meshes approaches the analytic image (ΔE mean falls)."""
    pl = plotter((96, 96))
    try:
        s = Sphere()
        errs = []
        for n in (150, 1500, 15000):
            a = pl.add_mesh(s.mesh(n), smooth_shading=True)
            look(pl)
            lm.apply(a, MATERIAL, LIGHTS, shading="phong", backend="shader")
            img = grab(pl)
            truth, tinfo = render_analytic(pl, {a: s}, return_info=True)
            _, rinfo = render_reference(pl, return_info=True)
            both = tinfo["mask"] & rinfo["mask"]
            errs.append(compare(img, truth, both)["de_mean"])
            lm.remove(a)
            pl.remove_actor(a)
        assert errs[0] > errs[1] > errs[2]
        assert errs[2] < 0.5
    finally:
        pl.close()


def test_analytic_needs_lighting():
    pl = plotter((32, 32))
    try:
        s = Sphere()
        a = pl.add_mesh(s.mesh(200))
        look(pl)
        with pytest.raises(ValueError, match="material"):
            render_analytic(pl, {a: s})
    finally:
        pl.close()


def test_superquadric_and_torus_reject_bad_parameters():
    with pytest.raises(ValueError):
        Torus(1.0, 2.0)
    with pytest.raises(ValueError):
        Superquadric(e1=0.0)


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_the_reference_does_not_depend_on_the_backend_attached(shading):
    """render_reference reads the user's mesh and mapper, also while the NumPy backend draws
    through internal ones (and ignores its internal back-face actor)."""
    refs = {}
    for backend in ("shader", "numpy"):
        pl = offscreen_plotter((80, 80))
        mesh = pv.Sphere(theta_resolution=16, phi_resolution=16)
        mesh["z"] = mesh.points[:, 2]
        actor = pl.add_mesh(mesh, scalars="z", smooth_shading=True)
        lm.apply(actor, lm.Material(diffuse=0.8, specular=0.3, shininess=10), lm.PointLight((2, 3, 4)),
                 shading="gouraud", backend=backend)
        pl.ren_win.Render()
        refs[backend] = lm.render_reference(pl, shading=shading)
        pl.close()
    assert refs["shader"].std() > 0.05
    np.testing.assert_allclose(refs["numpy"], refs["shader"], atol=1e-9)
