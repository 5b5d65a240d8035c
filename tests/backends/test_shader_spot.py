"""Spot lights and attenuation on the shader backend (lightmodel/glsl/falloff.glsl).

References: ``lm.shade`` per pixel on a plane whose pixel positions are known
exactly (Phong and flat: the plane's face normal is its normal), the NumPy
backend per vertex (Gouraud), and VTK's own positional lights set up
equivalently (a pyvista ``Light(positional=True)`` with cone angle 30 and
attenuation, converted by :func:`lightmodel.convert.lights_from_renderer`).
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv  # noqa: E402 - a runtime dependency: never skip without it

import lightmodel as lm
from lightmodel.backends.numpy import NumpyBackend
from lightmodel.backends.shader import ShaderBackend
from lightmodel.convert import lights_from_renderer, material_from_actor
from lightmodel.shaders import glsl, light_groups, light_uniform, uniform_values, variant_key
from tests.support.render import offscreen_plotter
from tests.support.scenes import compare, plane_differences, snap, sphere


def code_only_src(src: str) -> str:
    return "\n".join(line.split("//")[0] for line in src.splitlines())

MAT = lm.Material(ambient=0.1, diffuse=(0.8, 0.6, 0.5), specular=0.5, shininess=30)
#: a spot with attenuation and exponent, an attenuated point light, a spot with exponent 0
#: (constant inside the cone), all on the plane z = 0 seen from (0, 0, 3); the cones' hard
#: edges cross the image.
LIGHTS = [
    lm.AmbientLight(0.3),
    lm.SpotLight((0.3, 0.2, 1.5), (-0.3, -0.2, -1.5), cone_angle=30, exponent=3, attenuation=(0.5, 0.3, 0.4)),
    lm.PointLight((-0.8, 0.5, 0.7), diffuse=(0.5, 0.6, 1.0), attenuation=(0.2, 0.0, 1.0)),
    lm.SpotLight((-0.5, -0.6, 1.0), (0.3, 0.4, -1), cone_angle=20, exponent=0, diffuse="orange"),
]


# --------------------------------------------------------------------------- variants
class TestVariant:
    def test_no_falloff_code_without_attenuation_or_spots(self):
        plain = [lm.AmbientLight(0.2), lm.PointLight((1, 2, 3)), lm.DirectionalLight((0, 0, -1)),
                 lm.PointLight((0, 1, 2), attenuation=(2.0, 0.0, 0.0))]  # constant: folded into the colour
        key = variant_key(MAT, plain)
        assert key.attenuated == () and "spot" not in key.lights
        for shading in ("phong", "gouraud", "flat"):
            src = glsl(MAT, plain, shading)
            for stage in ("vertex", "fragment", "geometry"):
                c = code_only_src(src[stage])
                # (the specular factor's pow, ns < 5000, is not fall-off code: the spot's is pow(max(cd, ...)))
                for word in ("lm_attenuation", "lm_spot", "lm_fo", "pow(max(cd"):
                    assert word not in c, (shading, stage, word)

    def test_constant_attenuation_is_folded(self):
        lights = [lm.PointLight((0, 1, 2), diffuse=0.8, attenuation=(2.0, 0.0, 0.0))]
        key = variant_key(MAT, lights)
        vals = uniform_values(MAT, lights, key)
        assert light_uniform(vals, key, 0)["Ld"] == pytest.approx((0.4, 0.4, 0.4))
        assert light_uniform(vals, key, 0)["Ls"] == pytest.approx((0.5, 0.5, 0.5))

    def test_only_the_lights_that_need_it(self):
        key = variant_key(MAT, LIGHTS)
        assert key.lights == ("spot", "point", "spot") and key.attenuated == (0, 1)
        for shading, stage in (("phong", "fragment"), ("flat", "fragment"), ("gouraud", "vertex")):
            c = code_only_src(glsl(MAT, LIGHTS, shading)[stage])
            assert c.count("lm_attenuation(") == 1 + 1  # the fall-off loop + the definition
            assert c.count("lm_spot(") == 1 + 1
        assert light_groups(key) == {"dir": [], "pt": [], "fo": [0, 1, 2]}
        vals = uniform_values(MAT, LIGHTS, key)
        assert light_uniform(vals, key, 2)["att"] == (1.0, 0.0, 0.0)  # the second spot has no attenuation

    def test_structure_in_the_key_values_in_uniforms(self):
        k = variant_key(MAT, LIGHTS)
        moved = [LIGHTS[0], LIGHTS[1].replace(position=(1, 1, 1), cone_angle=10, exponent=7,
                                               attenuation=(1, 2, 3)),
                 LIGHTS[2].replace(attenuation=(0.1, 0.0, 4.0)), LIGHTS[3].replace(direction=(0, 0, -1))]
        assert variant_key(MAT, moved) == k
        assert variant_key(MAT, [LIGHTS[0], LIGHTS[1].replace(attenuation=(1, 0, 0))] + LIGHTS[2:]) != k


# --------------------------------------------------------------------------- vs lm.shade
@pytest.mark.parametrize("shading", ["phong", "flat"])
def test_per_fragment_matches_shade(shading):
    """Within 2/255 at 99.95 % of the 40000 pixels (measured: all, max 1/255), hard cone edges
    included: float32 against float64 can only flip a pixel whose centre lies within ~1e-7 of
    cos(cone angle), where the cut-off jumps."""
    d = plane_differences(MAT, LIGHTS, shading)
    print(f"{shading} spot/attenuation vs lm.shade: max {d.max():.0f}/255, within 1/255 {(d <= 1).mean():.4f}")
    assert (d <= 2).mean() >= 0.9995, d.max()


def test_light_on_the_surface_with_zero_constant_attenuation_is_finite():
    """a0 = 0 and the light on the plane: 1/0 at the light, guarded (the model gives 0 there)."""
    lights = [lm.AmbientLight(0.3), lm.PointLight((0.05, 0.02, 0.0), attenuation=(0.0, 1.0, 0.0)),
              lm.SpotLight((0.1, 0.1, 0.0), (0, 0, -1), cone_angle=0.0, exponent=2)]
    d = plane_differences(MAT, lights, "phong")
    assert d.max() <= 2


def test_gouraud_matches_the_numpy_backend():
    """Per vertex on both sides (mean ΔE < 0.5; measured 0.21 on this scene)."""
    lights = [lm.AmbientLight(0.3),
              lm.SpotLight((1, 1.5, 3), (-1, -1.5, -3), cone_angle=15, exponent=2, attenuation=(0.5, 0.1, 0.05)),
              lm.PointLight((-2, 1, 2), diffuse=(0.5, 0.6, 1.0), attenuation=(0.2, 0.0, 0.2))]
    imgs = []
    for backend in (ShaderBackend, NumpyBackend):
        pl = offscreen_plotter((200, 200))
        try:
            pl.camera_position = [(0.5, 0.8, 4.0), (0, 0, 0), (0, 1, 0)]
            actor = pl.add_mesh(sphere(40), color="white", smooth_shading=True)
            backend(actor, pl.renderer, MAT, lights, "gouraud")
            imgs.append(snap(pl))
        finally:
            pl.close()
    mean_de, _, _ = compare(*imgs)
    assert mean_de < 0.5, mean_de


# --------------------------------------------------------------------------- vs VTK
def vtk_spot(pl):
    """A pyvista positional light: cone angle 30 (pyvista's default), exponent 2, attenuation."""
    pl.remove_all_lights()
    light = pv.Light(position=(1.0, 1.5, 2.5), focal_point=(0, 0, 0), positional=True, cone_angle=30,
                     exponent=2, light_type="scene light", intensity=1.5, color=(1.0, 0.9, 0.8))
    light.attenuation_values = (0.5, 0.3, 0.2)
    pl.add_light(light)


MESH_KW = dict(color="tan", ambient=0.1, diffuse=0.8, specular=0.4, specular_power=30, smooth_shading=True)


@pytest.mark.parametrize("surface", ["sphere", "plane"])
def test_matches_vtk_positional_light(surface):
    """|ΔRGB| <= 2/255 on 99.5 % of covered pixels (measured: identical images, max 0/255)."""
    mesh = sphere(80) if surface == "sphere" else pv.Plane(i_size=4, j_size=4, i_resolution=40,
                                                             j_resolution=40).triangulate().compute_normals()
    cam = [(1.5, 2, 2.5), (0, 0, 0), (0, 0, 1)] if surface == "sphere" else [(0.5, -3, 4), (0, 0, 0), (0, 0, 1)]
    imgs = []
    for use_lm in (False, True):
        pl = offscreen_plotter((200, 200))
        try:
            vtk_spot(pl)
            actor = pl.add_mesh(mesh, **MESH_KW)
            pl.camera_position = cam
            if use_lm:
                lights = lights_from_renderer(pl.renderer)
                assert isinstance(lights[1], lm.SpotLight) and lights[1].attenuation == (0.5, 0.3, 0.2)
                b = ShaderBackend(actor, pl.renderer, material_from_actor(actor), lights, "phong")
                assert b.key.lights == ("spot",) and b.key.attenuated == (0,)
            imgs.append(snap(pl))
        finally:
            pl.close()
    mean_de, frac, worst = compare(*imgs)
    print(f"spot vs VTK ({surface}): mean dE {mean_de:.3f}, within 2/255 {frac:.4f}, max {worst}/255")
    assert frac >= 0.995 and mean_de < 0.5


def test_moving_spot_and_camera_spot_do_not_recompile():
    """Position, axis, cone and exponent are uniforms; a camera-frame spot follows the camera."""
    pl = offscreen_plotter((160, 160))
    try:
        actor = pl.add_mesh(sphere(30), color="white", smooth_shading=True)
        pl.camera_position = [(0, 0, 4), (0, 0, 0), (0, 1, 0)]
        spot = lm.SpotLight((0.0, 0.0, 1.0), (0, 0, -1), cone_angle=12, exponent=1, frame="camera")
        b = ShaderBackend(actor, pl.renderer, MAT, [lm.AmbientLight(0.2), spot], "phong")
        first = snap(pl)
        pl.camera_position = [(4, 0, 0), (0, 0, 0), (0, 0, 1)]  # the spot comes along
        turned = snap(pl)
        assert (turned != first).any()
        b.update(MAT, [lm.AmbientLight(0.2), lm.SpotLight((4, 0, 0), (-1, 0, 0), cone_angle=12, exponent=1)])
        assert np.abs(snap(pl).astype(int) - turned).max() <= 1  # where the world-frame spot would be
        b.update(MAT, [lm.AmbientLight(0.2), spot.replace(cone_angle=25, exponent=4, position=(0.1, 0, 1))])
        changed = snap(pl)
        assert (changed != turned).any() and b.compilations == 1
    finally:
        pl.close()


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_loop_styles_with_falloff_lights_render_the_same(shading):
    """Plain lights in loops, fall-off lights written out after them: same image as unrolled."""
    lights = [lm.AmbientLight(0.2), lm.DirectionalLight((-1, -1, -2), diffuse=0.5), lm.PointLight((3, 2, 4)),
              lm.SpotLight((1, 1.5, 3), (-1, -1.5, -3), cone_angle=20, attenuation=(0.5, 0.1, 0.05)),
              lm.PointLight((-2, 1, 2), attenuation=(0.2, 0.0, 0.2))]
    imgs = []
    for loop in ("unrolled", "loop"):
        pl = offscreen_plotter((120, 120))
        try:
            pl.camera_position = [(0.5, 0.8, 4.0), (0, 0, 0), (0, 1, 0)]
            actor = pl.add_mesh(sphere(24), color="white", smooth_shading=True)
            b = ShaderBackend(actor, pl.renderer, MAT, lights, shading, loop=loop)
            imgs.append(snap(pl))
            assert not b.failed
        finally:
            pl.close()
    assert imgs[0].mean() > 20 and np.abs(imgs[0].astype(int) - imgs[1]).max() <= 1
