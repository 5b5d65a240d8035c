"""Tests of lightmodel/autoshade.py: the choice of shading mode from a ΔE tolerance."""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter
from lightmodel.autoshade import ORDER, angular_size, choose_shading, predict_error
from lightmodel.analytic import Sphere, render_analytic
from lightmodel.reference import render_reference
from lightmodel.metrics import compare, erode

import pyvista as pv  # noqa: E402 - a runtime dependency: never skip without it

LIGHTS = [lm.AmbientLight(0.5), lm.PointLight((4, 5, 6), intensity=0.6), lm.DirectionalLight((1, -0.6, -1), intensity=0.4)]


def material(ns, ks=0.35):
    return lm.Material(ambient=0.2, diffuse=(0.6, 0.45, 0.3), specular=ks, shininess=ns)


def test_angular_size_of_a_sphere_mesh():
    """θ ≈ the angle subtended by an edge: 2π/(2·nv) for Sphere.mesh's grid."""
    m = Sphere().mesh(5000)  # nv = 50 rings
    th = angular_size(m)
    assert len(th) == m.n_cells
    assert 0.5 * np.pi / 50 < np.percentile(th, 95) < 2.5 * np.pi / 50


def test_angular_size_follows_the_actor_matrix():
    pl = offscreen_plotter((32, 32))
    try:
        a = pl.add_mesh(Sphere().mesh(2000), smooth_shading=True)
        plain = np.percentile(angular_size(a), 95)
        a.scale = (1.0, 1.0, 0.05)  # flattened: normals turn faster on the rim
        assert np.percentile(angular_size(a), 95) > 2 * plain
    finally:
        pl.close()


def test_predictions_order_and_trends():
    coarse, fine = Sphere().mesh(300), Sphere().mesh(30000)
    for ns in (10, 100, 1000):
        e = predict_error(coarse, material(ns), LIGHTS)
        assert e["flat"] >= e["gouraud"] >= e["phong"]
    # more triangles: less error; more shininess: more Gouraud error
    assert predict_error(fine, material(100), LIGHTS)["gouraud"] < predict_error(coarse, material(100), LIGHTS)["gouraud"]
    assert predict_error(coarse, material(1000), LIGHTS)["gouraud"] > predict_error(coarse, material(1), LIGHTS)["gouraud"]
    # no specular term: shininess does not matter
    assert predict_error(coarse, material(1, ks=0), LIGHTS)["gouraud"] == predict_error(coarse, material(1000, ks=0), LIGHTS)["gouraud"]


@pytest.mark.parametrize("tol", [0.0, 1.0, 5.0, 1e9])
def test_choice_is_the_first_mode_within_tolerance(tol):
    m = Sphere().mesh(3000)
    e = predict_error(m, material(100), LIGHTS)
    c = choose_shading(m, material(100), LIGHTS, tol)
    within = [s for s in ORDER if e[s] <= tol]
    assert c == (within[0] if within else "phong")
    if tol == 1e9:
        assert c == "flat"


def test_numpy_backend_never_gets_phong():
    m = Sphere().mesh(200)
    assert choose_shading(m, material(1000), LIGHTS, 0.0, backend="numpy") == "gouraud"
    assert choose_shading(m, material(1000), LIGHTS, 0.0) == "phong"


def test_reads_material_and_lights_from_an_actor():
    pl = offscreen_plotter((32, 32))
    try:
        a = pl.add_mesh(Sphere().mesh(300), smooth_shading=True)
        lm.apply(a, material(1000), LIGHTS, shading="phong", backend="shader")
        assert choose_shading(a) == choose_shading(Sphere().mesh(300), material(1000), LIGHTS)
        b = pl.add_mesh(Sphere().mesh(300), smooth_shading=True)  # not lit by lightmodel: its property and VTK lights
        assert choose_shading(b, tolerance=1e9) == "flat"
    finally:
        pl.close()


def test_bad_input():
    m = Sphere().mesh(100)
    with pytest.raises(ValueError, match="tolerance"):
        choose_shading(m, material(1), LIGHTS, -1)
    with pytest.raises(ValueError, match="backend"):
        choose_shading(m, material(1), LIGHTS, backend="gpu")
    with pytest.raises(ValueError, match="material"):
        choose_shading(m)
    with pytest.raises(TypeError):
        choose_shading("sphere", material(1), LIGHTS)




@pytest.mark.parametrize("size, ns", [(300, 10), (3000, 100), (30000, 1000)])
def test_choice_meets_tolerance_when_measured(size, ns):
    """Measured against the analytic sphere: the chosen mode's max ΔE is within the tolerance (or it is Phong)
    and the prediction for the chosen mode is not below the measurement by more than a factor 3, away from the
    silhouette (2 pixels eroded: the model predicts shading error, not the outline of a polygon)."""
    tol = 3.0
    s = Sphere()
    mesh = s.mesh(size)
    choice = choose_shading(mesh, material(ns), LIGHTS, tol)
    pl = offscreen_plotter((128, 128))
    pl.ren_win.SetMultiSamples(0)
    try:
        a = pl.add_mesh(mesh, smooth_shading=True)
        pl.camera_position = [(1.9, 2.1, 4.2), (0, 0, 0), (0, 1, 0)]
        pl.renderer.ResetCameraClippingRange()
        lm.apply(a, material(ns), LIGHTS, shading=choice, backend="shader")
        img = grab(pl)
        truth, ti = render_analytic(pl, {a: s}, return_info=True)
        _, ri = render_reference(pl, return_info=True)
        measured = compare(img, truth, erode(ti["mask"] & ri["mask"], 2))["de_max"]
        predicted = predict_error(mesh, material(ns), LIGHTS)[choice]
        if choice != "phong":
            assert measured <= tol + 0.5, (choice, measured)
        # below ~1.5 ΔE the measurement is 8-bit rounding of both images (a level or two where a narrow
        # highlight is steep), which the model does not try to predict
        assert predicted * 3 >= measured or measured < 1.5, (choice, predicted, measured)
    finally:
        pl.close()


def test_blinns_lobe_turns_as_fast_as_the_normal():
    """Blinn's ψ (between N and H) turns as fast as the normal, Phong's (between V and R) twice as
    fast: with no diffuse term and no cap reached, Phong's per-pixel prediction is twice Blinn's."""
    mesh = pv.Sphere(theta_resolution=200, phi_resolution=100)
    light = lm.PointLight((3, 3, 3))
    mat = lm.Material(diffuse=0.0, specular=0.3, shininess=50)
    phong = predict_error(mesh, mat, light)
    blinn = predict_error(mesh, mat.replace(specular_model="blinn"), light)
    assert phong["phong"] < 100 * 0.3  # no cap
    assert phong["phong"] == pytest.approx(2 * blinn["phong"], rel=1e-12)
    assert phong["flat"] > blinn["flat"] and phong["gouraud"] > blinn["gouraud"]
