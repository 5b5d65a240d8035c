"""lightmodel.backends.numpy on camera moves: only the work the view needs.

Without a specular term nothing depends on the eye, so a camera move changes no colour array
(VTK re-uploads nothing); with one, both sides' colours follow the eye and equal lm.shade's.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
from vtk.util.numpy_support import vtk_to_numpy

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter

LIGHTS = (lm.AmbientLight(0.3), lm.PointLight((3, 2, 4)), lm.DirectionalLight((1, 0, -1), intensity=0.5))


def _arrays(lit):
    return lit.implementation._arrays


def test_without_specular_a_camera_move_touches_no_colour():
    pl = offscreen_plotter()
    actor = pl.add_mesh(pv.Sphere(theta_resolution=24, phi_resolution=24), smooth_shading=True)
    lit = lm.apply(actor, lm.Material(ambient=0.2, diffuse=0.7, specular=0.0), LIGHTS, shading="gouraud",
                   backend="numpy")
    before = grab(pl)
    ev = lit.implementation.evaluations
    mtimes = {k: v[1].GetMTime() for k, v in _arrays(lit).items()}
    colours = {k: v[0].copy() for k, v in _arrays(lit).items()}
    pl.camera.azimuth = 40
    pl.ren_win.Render()
    assert ev["specular"] == 0
    assert {k: v[1].GetMTime() for k, v in _arrays(lit).items()} == mtimes
    assert all(np.array_equal(v[0], colours[k]) for k, v in _arrays(lit).items())
    assert not np.array_equal(grab(pl), before)  # the view did move
    pl.close()


def test_with_specular_both_sides_follow_the_eye():
    pl = offscreen_plotter()
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24)
    actor = pl.add_mesh(mesh, smooth_shading=True)
    mat = lm.Material(ambient=0.2, diffuse=0.6, specular=0.6, shininess=15)
    lit = lm.apply(actor, mat, LIGHTS, shading="gouraud", backend="numpy")
    grab(pl)
    spec = lit.implementation.evaluations["specular"]
    pl.camera.azimuth = 40
    pl.ren_win.Render()
    assert lit.implementation.evaluations["specular"] == spec + 1
    P, N = mesh.points, mesh.point_data["Normals"]
    eye = pl.camera.position
    for name, sign in (("lightmodel_front", 1), ("lightmodel_back", -1)):
        got = vtk_to_numpy(_arrays(lit)[name][1]) / 255.0
        want = lm.shade(P, sign * N, mat, LIGHTS, eye=eye)
        np.testing.assert_allclose(got, want, atol=0.5 / 255 + 1e-6)
    pl.close()
