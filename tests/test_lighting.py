"""lm.apply's own behaviour: defaults read from pyvista, in-place updates, shading="auto"."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter

MAT = lm.Material(ambient=0.1, diffuse=0.8, specular=0.5, shininess=30)
LIGHTS = (lm.AmbientLight(0.3), lm.PointLight((2, 2, 3)))


def test_material_none_follows_later_property_changes():
    pl = offscreen_plotter()
    actor = pl.add_mesh(pv.Sphere(), smooth_shading=True, color="white", specular=0.0)
    lit = lm.apply(actor, None, LIGHTS, shading="gouraud", backend="numpy")
    grab(pl)
    assert lit.material.ks == (0.0, 0.0, 0.0)
    actor.prop.specular = 0.7  # what a pyvista slider does
    grab(pl)
    assert lit.material.ks == pytest.approx((0.7, 0.7, 0.7))
    assert lit.implementation.material == lit.material
    pl.close()


def test_lights_none_follow_the_renderer():
    pl = offscreen_plotter()
    pl.remove_all_lights()
    light = pv.Light(position=(0, 0, 5), light_type="scene light", intensity=0.5)
    light.positional = True
    light.cone_angle = 90
    pl.add_light(light)
    actor = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    lit = lm.apply(actor, MAT, None, shading="gouraud", backend="numpy")
    grab(pl)
    before = lit.lights
    light.intensity = 1.0
    grab(pl)
    assert lit.lights != before
    assert any(getattr(l, "intensity", None) == 1.0 for l in lit.lights)
    pl.close()


def test_apply_again_updates_in_place():
    pl = offscreen_plotter()
    actor = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    first = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    assert pl.renderer.GetActors().GetNumberOfItems() == 2  # the actor and one back-face helper
    second = lm.apply(actor, MAT.replace(diffuse="red"), LIGHTS, shading="flat", backend="numpy")
    assert second is first and first.shading == "flat"
    assert pl.renderer.GetActors().GetNumberOfItems() == 1  # flat triangles: one actor shows both sides
    lm.remove(actor)
    assert lm.lighting_of(actor) is None
    pl.close()


@pytest.mark.parametrize("resolution, shininess, tolerance, expected",
                         [(6, 200.0, 1.0, "phong"), (50, 1.0, 1.0, "gouraud"), (200, 1.0, 2.0, "flat")])
def test_auto_shading_resolves(resolution, shininess, tolerance, expected):
    # A coarse sphere with a tight highlight needs Phong; a dull one is fine per vertex; a
    # fine dull one with a looser tolerance is fine per face.
    pl = offscreen_plotter()
    actor = pl.add_mesh(pv.Sphere(theta_resolution=resolution, phi_resolution=resolution), smooth_shading=True)
    lit = lm.apply(actor, MAT.replace(shininess=shininess, specular=0.8 if expected == "phong" else 0.0),
                   LIGHTS, shading="auto", backend="auto", tolerance=tolerance)
    assert lit.requested_shading == "auto"
    assert lit.shading == expected
    img = grab(pl)
    assert np.isfinite(img).all()
    pl.close()


def test_bad_tolerance():
    pl = offscreen_plotter()
    actor = pl.add_mesh(pv.Sphere())
    with pytest.raises(ValueError, match="tolerance must be >= 0"):
        lm.apply(actor, MAT, LIGHTS, shading="auto", tolerance=-1)
    pl.close()


def test_failed_apply_leaves_no_observer():
    pl = offscreen_plotter(lighting="none")  # lightmodel's own lights need a VTK light on (lit path)
    actor = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    before = pl.renderer.HasObserver("StartEvent")
    with pytest.raises(lm.BackendUnavailable):
        lm.apply(actor, MAT, LIGHTS, backend="shader")
    assert pl.renderer.HasObserver("StartEvent") == before
    assert lm.lighting_of(actor) is None
    pl.close()


def test_prop_edit_to_an_internal_override_value_reaches_the_user():
    pl = offscreen_plotter()
    actor = pl.add_mesh(pv.Sphere(), smooth_shading=True, specular=0.8, ambient=0.2)
    lit = lm.apply(actor, shading="gouraud", backend="numpy")
    grab(pl)
    actor.prop.specular = 0.0  # the internal property already draws with specular 0
    actor.prop.ambient = 0.0
    grab(pl)
    assert lit.user_property.GetSpecular() == 0.0 and lit.user_property.GetAmbient() == 0.0
    assert lit.material.ks == (0.0, 0.0, 0.0) and lit.material.ka == (0.0, 0.0, 0.0)
    pl.close()
