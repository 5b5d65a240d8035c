"""Conversions from pyvista/VTK properties and lights (lightmodel.convert, lightmodel.frames)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import pyvista as pv
import vtk

import lightmodel as lm
from lightmodel.convert import (
    lights_from_renderer,
    lights_from_vtk,
    material_from_actor,
    material_from_add_mesh_kwargs,
    material_from_property,
    scalars_shown,
)
from lightmodel.frames import camera_light_matrix, has_camera_lights, lights_in_world

from tests.support.render import offscreen_plotter


def _snap(pl):
    pl.render_window.Render()  # screenshot() alone does not re-render before show()
    return pl.screenshot(return_img=True)


# --------------------------------------------------------------------------- materials
class TestMaterialFromProperty:
    def test_products_of_coefficients_and_colours(self):
        prop = vtk.vtkProperty()
        prop.SetAmbient(0.2), prop.SetAmbientColor(1, 0.5, 0)
        prop.SetDiffuse(0.8), prop.SetDiffuseColor(0.5, 1, 0.25)
        prop.SetSpecular(0.5), prop.SetSpecularColor(1, 1, 0)
        prop.SetSpecularPower(33)
        m = material_from_property(prop)
        assert m.ka == pytest.approx((0.2, 0.1, 0.0))
        assert m.kd == pytest.approx((0.4, 0.8, 0.2))
        assert m.ks == pytest.approx((0.5, 0.5, 0.0))
        assert m.ns == 33

    def test_vtk_defaults_are_material_defaults(self):
        assert material_from_property(vtk.vtkProperty()) == lm.Material()

    def test_pyvista_property_and_classmethod(self):
        prop = pv.Property(color="red", ambient=0.3, specular=0.5, specular_power=12)
        m = lm.material_from_property(prop)
        assert m == material_from_property(prop)
        assert m.ka == (0.3, 0.0, 0.0) and m.ks == (0.5, 0.0, 0.0) and m.ns == 12

    def test_scalars_make_colours_white(self):
        prop = pv.Property(color="red", ambient=0.3, diffuse=0.7, specular=0.5)
        m = material_from_property(prop, scalars=True)
        assert m.ka == (0.3,) * 3 and m.kd == (0.7,) * 3
        assert m.ks == (0.5, 0.0, 0.0)  # the specular colour stays the property's

    def test_out_of_range_colours_are_clipped(self):
        prop = vtk.vtkProperty()
        prop.SetDiffuseColor(2.0, -1.0, 0.5)
        assert material_from_property(prop).kd == (1.0, 0.0, 0.5)

    def test_pbr_warns(self):
        prop = pv.Property(interpolation="pbr")
        with pytest.warns(UserWarning, match="PBR"):
            material_from_property(prop)

    def test_not_a_property(self):
        with pytest.raises(TypeError, match="vtkProperty"):
            material_from_property("red")


class TestMaterialFromAddMeshKwargs:
    CASES = [
        {},
        {"color": "tan"},
        {"color": "red", "ambient": 0.2, "specular": 0.5, "specular_power": 20},
        {"diffuse": 0.5, "color": (0.1, 0.2, 0.3)},
        {"specular": 1.0, "specular_power": 128, "show_edges": True},
    ]

    @pytest.mark.parametrize("kwargs", CASES)
    def test_matches_what_add_mesh_builds(self, kwargs):
        pl = offscreen_plotter()
        try:
            actor = pl.add_mesh(pv.Sphere(), **kwargs)
            assert material_from_add_mesh_kwargs(**kwargs) == material_from_property(actor.prop)
        finally:
            pl.close()

    def test_pyvista_defaults(self):
        m = material_from_add_mesh_kwargs()
        assert m.ka == (0, 0, 0) and m.ks == (0, 0, 0) and m.ns == 100
        assert m.kd == pytest.approx(pv.Color(pv.global_theme.color).float_rgb)

    def test_specular_color_keyword(self):
        m = material_from_add_mesh_kwargs(color="white", specular=0.5, specular_color="blue")
        assert m.ks == (0.0, 0.0, 0.5) and m.kd == (1.0, 1.0, 1.0)

    def test_scalars(self):
        m = material_from_add_mesh_kwargs(scalars="z", color="red", ambient=0.2)
        assert m.kd == (1.0, 1.0, 1.0) and m.ka == (0.2, 0.2, 0.2)

    def test_pbr_rejected(self):
        with pytest.raises(ValueError, match="pbr"):
            material_from_add_mesh_kwargs(pbr=True)


class TestScalarsShown:
    def test_detects_scalars(self, plotter):
        mesh = pv.Sphere()
        mesh["z"] = mesh.points[:, 2]
        with_scalars = plotter.add_mesh(mesh, scalars="z")
        plain = plotter.add_mesh(pv.Sphere(center=(3, 0, 0)), color="red")
        assert scalars_shown(with_scalars) and not scalars_shown(plain)
        assert material_from_actor(with_scalars).kd == (1.0, 1.0, 1.0)
        assert material_from_actor(plain).kd == (1.0, 0.0, 0.0)

    def test_still_user_mapper_under_numpy_backend(self, plotter):
        mesh = pv.Sphere()
        mesh["z"] = mesh.points[:, 2]
        actor = plotter.add_mesh(mesh, scalars="z")
        plain = plotter.add_mesh(pv.Sphere(center=(3, 0, 0)), color="red")
        lm.apply(actor, shading="gouraud", backend="numpy")
        lm.apply(plain, shading="gouraud", backend="numpy")
        _snap(plotter)
        assert scalars_shown(actor) and not scalars_shown(plain)
        assert lm.lighting_of(plain).material.kd == (1.0, 0.0, 0.0)


# --------------------------------------------------------------------------- lights
class TestLightsFromVtk:
    def test_directional_scene_light(self):
        light = pv.Light(position=(1, 2, 3), focal_point=(1, 2, 0), intensity=0.5, color="orange",
                         light_type="scene light")
        out = lights_from_vtk(light)
        assert isinstance(out, lm.DirectionalLight)
        assert out.direction == (0.0, 0.0, -3.0) and out.frame == "world"
        assert out.La == (0, 0, 0) and out.Ld == out.Ls == pv.Color("orange").float_rgb
        assert out.intensity == 0.5

    def test_point_light(self):
        light = pv.Light(position=(0, 0, 4), positional=True, cone_angle=90, attenuation_values=(1, 0.5, 0.25),
                         light_type="scene light")
        out = lights_from_vtk(light)
        assert type(out) is lm.PointLight
        assert out.position == (0, 0, 4) and out.attenuation == (1, 0.5, 0.25)

    def test_positional_default_is_a_spot(self):
        light = pv.Light(position=(0, 0, 4), focal_point=(0, 0, 1), positional=True, exponent=3,
                         light_type="scene light")
        out = lights_from_vtk(light)
        assert isinstance(out, lm.SpotLight)
        assert out.cone_angle == 30 and out.exponent == 3 and out.direction == (0, 0, -3)

    def test_switched_off_and_degenerate(self):
        off = pv.Light(light_type="scene light")
        off.switch_off()
        assert lights_from_vtk(off) is None
        zero = pv.Light(position=(1, 1, 1), focal_point=(1, 1, 1), light_type="scene light")
        assert lights_from_vtk(zero) is None
        bad = pv.Light(positional=True, cone_angle=90, attenuation_values=(0, 0, 0), light_type="scene light")
        with pytest.warns(UserWarning, match="attenuation"):
            assert lights_from_vtk(bad) is None

    def test_attenuation_terms_below_the_smallest_are_dropped(self):
        """A term under 1e-300 adds nothing to VTK's a0 + a1·d + a2·d²; alone it is no attenuation at all."""
        tiny = pv.Light(positional=True, cone_angle=90, attenuation_values=(1, 1e-320, 0), light_type="scene light")
        assert lights_from_vtk(tiny).attenuation == (1.0, 0.0, 0.0)
        only = pv.Light(positional=True, cone_angle=90, attenuation_values=(1e-320, 0, 0), light_type="scene light")
        with pytest.warns(UserWarning, match=r"attenuation \(1e-320, 0\.0, 0\.0\) is not usable"):
            assert lights_from_vtk(only) is None

    def test_bright_colour_moves_into_intensity(self):
        light = vtk.vtkLight()
        light.SetDiffuseColor(2.0, 1.0, 0.0)
        light.SetIntensity(0.5)
        out = lights_from_vtk(light)
        assert out.Ld == (1.0, 0.5, 0.0) and out.intensity == 1.0

    def test_headlight_and_camera_light_are_camera_frame(self):
        head = lights_from_vtk(pv.Light(light_type="headlight", intensity=0.7))
        assert head.frame == "camera" and head.direction == (0, 0, -1) and head.intensity == 0.7
        cam = lights_from_vtk(pv.Light(position=(0.3, 0.7, 0.6), light_type="camera light"))
        assert cam.frame == "camera" and cam.direction == pytest.approx((-0.3, -0.7, -0.6))

    def test_not_following_the_camera_uses_world_positions(self):
        light = pv.Light(position=(0.3, 0.7, 0.6), light_type="camera light")
        out = lights_from_vtk(light, follow_camera=False)
        assert out.frame == "world" and out.direction == pytest.approx((-0.3, -0.7, -0.6))

    def test_not_a_light(self):
        with pytest.raises(TypeError, match="vtkLight"):
            lights_from_vtk(lm.PointLight((0, 0, 1)))


class TestLightsFromRenderer:
    def test_default_light_kit(self, plotter):
        lights = lights_from_renderer(plotter.renderer)
        assert lights[0] == lm.AmbientLight(1.0)
        assert len(lights) == 6
        assert all(isinstance(l, lm.DirectionalLight) and l.frame == "camera" for l in lights[1:])
        assert sum(l.intensity for l in lights[1:]) == pytest.approx(
            sum(l.intensity for l in plotter.renderer.lights)
        )

    def test_cached_until_a_light_changes(self, plotter):
        first = lights_from_renderer(plotter.renderer)
        assert lights_from_renderer(plotter.renderer) is first
        plotter.renderer.lights[1].intensity = 0.1
        second = lights_from_renderer(plotter.renderer)
        assert second is not first and second[2].intensity == 0.1

    def test_no_lights(self):
        pl = offscreen_plotter(lighting="none")
        try:
            # only VTK's ambient term (lm.apply draws such a renderer's actors unlit, as VTK)
            assert lights_from_renderer(pl.renderer) == (lm.AmbientLight(1.0),)
        finally:
            pl.close()


# --------------------------------------------------------------------------- frames
class TestFrames:
    def test_matrix_places_camera_and_focal_point(self):
        cam = pv.Camera()
        cam.position, cam.focal_point, cam.up = (3, -2, 5), (1, 1, 1), (0, 0, 1)
        m = camera_light_matrix(cam)
        assert (m @ [0, 0, 1, 1])[:3] == pytest.approx((3, -2, 5))
        assert (m @ [0, 0, 0, 1])[:3] == pytest.approx((1, 1, 1))

    def test_world_lights_untouched_and_free(self):
        lights = (lm.AmbientLight(), lm.PointLight((1, 2, 3)))
        assert lights_in_world(lights, None) is lights
        assert not has_camera_lights(lights)

    def test_camera_lights_need_a_camera(self):
        with pytest.raises(ValueError, match="camera"):
            lights_in_world([lm.PointLight((0, 0, 1), frame="camera")], None)

    def test_shade_rejects_camera_lights(self):
        with pytest.raises(ValueError, match="lights_in_world"):
            lm.shade([[0, 0, 0]], [[0, 0, 1]], lm.Material(), lm.DirectionalLight((0, 0, -1), frame="camera"),
                     eye=(0, 0, 1))

    def test_matches_vtk_after_a_render(self, plotter):
        """Positions and directions of camera lights and headlights, as VTK places them."""
        plotter.remove_all_lights()
        vtk_lights = [
            pv.Light(light_type="headlight"),
            pv.Light(position=(0.3, 0.7, 0.6), focal_point=(0.1, 0, 0), light_type="camera light"),
            pv.Light(position=(0.5, -0.2, 2.0), focal_point=(0, 0, 0.5), light_type="camera light",
                     positional=True, cone_angle=40),
        ]
        for light in vtk_lights:
            plotter.add_light(light)
        plotter.add_mesh(pv.Sphere())
        plotter.camera_position = [(4, -3, 2.5), (0.5, 0.2, 0), (0, 0, 1)]
        _snap(plotter)  # VTK updates the light transforms while rendering
        world = lights_in_world(lights_from_renderer(plotter.renderer), plotter.camera)[1:]
        for vl, ll in zip(vtk_lights, world, strict=True):
            p, f = np.array(vl.GetTransformedPosition()), np.array(vl.GetTransformedFocalPoint())
            d = (f - p) / np.linalg.norm(f - p)
            assert np.asarray(ll.direction) / np.linalg.norm(ll.direction) == pytest.approx(d, abs=1e-9)
            if hasattr(ll, "position"):
                assert ll.position == pytest.approx(p, abs=1e-9)


# --------------------------------------------------------------------------- end to end
def _render(setup, use_lightmodel, **kwargs):
    pl = offscreen_plotter((160, 160))
    try:
        setup(pl)
        actor = pl.add_mesh(pv.Sphere(theta_resolution=80, phi_resolution=80), smooth_shading=True, **kwargs)
        pl.camera_position = [(1.5, 2, 2.5), (0, 0, 0), (0, 0, 1)]
        if use_lightmodel:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                lm.apply(actor, shading="gouraud", backend="numpy")
        return _snap(pl).astype(int)
    finally:
        pl.close()


def _only(*lights):
    def setup(pl):
        pl.remove_all_lights()
        for light in lights:
            pl.add_light(light)

    return setup


SETUPS = {
    "light kit": lambda pl: None,
    "camera light + headlight": lambda pl: _only(
        pv.Light(position=(0.3, 0.7, 0.6), light_type="camera light"),
        pv.Light(light_type="headlight", intensity=0.3),
    )(pl),
    "attenuated point light": lambda pl: _only(
        pv.Light(position=(1, 1, 2), light_type="scene light", positional=True, cone_angle=90,
                 attenuation_values=(0.5, 0.3, 0.1)),
    )(pl),
    "spot light": lambda pl: _only(
        pv.Light(position=(0.6, 0.8, 1.5), focal_point=(0, 0, 0), light_type="scene light", positional=True,
                 cone_angle=20, exponent=4),
        pv.Light(light_type="headlight", intensity=0.2),
    )(pl),
}


@pytest.mark.parametrize("name", SETUPS)
def test_default_material_and_lights_reproduce_vtk(name):
    """VTK's own lighting vs lightmodel reading the same property and lights.

    Per-vertex NumPy lighting differs from VTK's per-fragment lighting only
    between vertices, at most a few levels on this fine sphere (and at the hard
    edge of a spot cone).
    """
    kwargs = dict(color="tan", ambient=0.2, specular=0.5, specular_power=20)
    vtk_img = _render(SETUPS[name], False, **kwargs)
    lm_img = _render(SETUPS[name], True, **kwargs)
    diff = np.abs(vtk_img - lm_img)
    assert np.percentile(diff, 99) <= 6, name
    assert diff.mean() < 0.5, name
