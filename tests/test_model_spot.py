"""Spot lights, attenuation, camera frames, colour temperature and the linear-light workflow in the NumPy model."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lightmodel as lm
from lightmodel import model
from lightmodel.color import linear_to_srgb, srgb_to_linear, temperature_to_rgb
from lightmodel.plan import light_plan
from lightmodel.scene import ATTENUATION_MIN

UP = [[0.0, 0.0, 1.0]]
MAT = lm.Material(diffuse=1.0)


def _one(light, p=(0.0, 0.0, 0.0), n=(0.0, 0.0, 1.0), material=MAT, **kw):
    kw.setdefault("eye", (0.0, 0.0, 10.0))
    return lm.shade([p], [n], material, light, **kw)[0]


def _slow(light, p, n):
    """Scalar diffuse-only transcription of VTK's positional light."""
    p, n = np.asarray(p, float), np.asarray(n, float) / np.linalg.norm(n)
    v = np.asarray(light.position, float) - p
    d = np.linalg.norm(v)
    L = v / d
    a0, a1, a2 = light.attenuation
    f = 1 / (a0 + a1 * d + a2 * d * d)
    if isinstance(light, lm.SpotLight):
        axis = np.asarray(light.direction, float) / np.linalg.norm(light.direction)
        cd = float(-L @ axis)
        f *= cd**light.exponent if cd >= math.cos(math.radians(light.cone_angle)) else 0.0
    return min(1.0, f * max(0.0, float(n @ L)))


class TestAttenuation:
    def test_hand_values(self):
        light = lm.PointLight((0, 0, 2), attenuation=(1, 0.5, 0.25))
        assert _one(light)[0] == pytest.approx(1 / (1 + 1 + 1))
        light = lm.PointLight((0, 0, 2), attenuation=(0, 0, 1))
        assert _one(light)[0] == pytest.approx(0.25)

    def test_ambient_is_not_attenuated(self):
        light = lm.PointLight((0, 0, 100), ambient=0.5, diffuse=0, specular=0, attenuation=(0, 0, 1))
        assert _one(light, material=lm.Material(ambient=1.0, diffuse=0))[0] == pytest.approx(0.5)

    def test_specular_attenuated_too(self):
        m = lm.Material(diffuse=0, specular=1, shininess=1)
        plain = _one(lm.PointLight((0, 0, 2)), material=m)[0]
        att = _one(lm.PointLight((0, 0, 2), attenuation=(2, 0, 0)), material=m)[0]
        assert att == pytest.approx(plain / 2)

    def test_light_on_the_point_with_zero_constant_term(self):
        light = lm.PointLight((0, 0, 0), attenuation=(0, 1, 0))
        out = _one(light, material=lm.Material(ambient=0.1, specular=1))
        assert np.all(np.isfinite(out)) and out[0] == pytest.approx(0.0)

    def test_far_light_in_float32(self):
        light = lm.PointLight((0, 0, 1e30), attenuation=(0, 0, 1))
        out = lm.shade(np.zeros((1, 3), np.float32), np.array(UP, np.float32), MAT, light, eye=(0, 0, 1))
        assert out.dtype == np.float32 and np.all(np.isfinite(out)) and out[0, 0] == 0

    @pytest.mark.parametrize("bad", [(0, 0, 0), (-1, 0, 0), (1, 0), (1, np.nan, 0), "x"])
    def test_invalid(self, bad):
        with pytest.raises((TypeError, ValueError), match="attenuation"):
            lm.PointLight((0, 0, 1), attenuation=bad)


class TestSpot:
    def test_inside_and_outside_the_cone(self):
        spot = lm.SpotLight((0, 0, 1), (0, 0, -1), cone_angle=60, exponent=2)
        pts = [[0, 0, 0], [1, 0, 0], [3, 0, 0]]
        out = lm.shade(pts, UP * 3, MAT, spot, eye=(0, 0, 5))[:, 0]
        c45 = math.cos(math.pi / 4)
        assert out == pytest.approx([1.0, c45**2 * c45, 0.0])

    def test_exponent_zero_is_a_hard_cone(self):
        spot = lm.SpotLight((0, 0, 1), (0, 0, -1), cone_angle=50, exponent=0)
        out = lm.shade([[1, 0, 0], [2, 0, 0]], UP * 2, MAT, spot, eye=(0, 0, 5))[:, 0]
        assert out == pytest.approx([math.cos(math.pi / 4), 0.0])

    def test_direction_length_does_not_matter(self):
        a = _one(lm.SpotLight((0, 0, 1), (0, 0, -1e-20)), p=(0.2, 0.1, 0))
        b = _one(lm.SpotLight((0, 0, 1), (0, 0, -1e20)), p=(0.2, 0.1, 0))
        assert a == pytest.approx(b)

    @settings(max_examples=60, deadline=None)
    @given(
        st.tuples(*[st.floats(-3, 3)] * 2),
        st.floats(1, 89),
        st.floats(0, 20),
        # a term is 0 or at least ATTENUATION_MIN (smaller ones are refused: 1/attenuation overflows)
        st.tuples(st.floats(0.01, 2), *[st.just(0.0) | st.floats(ATTENUATION_MIN, 2)] * 2),
    )
    def test_against_scalar_transcription(self, xy, cone, exponent, att):
        spot = lm.SpotLight((0.1, -0.2, 2), (0.2, 0.1, -1), cone_angle=cone, exponent=exponent, attenuation=att)
        p = (xy[0], xy[1], 0.0)
        assert _one(spot, p=p)[0] == pytest.approx(_slow(spot, p, (0, 0, 1)), abs=1e-9)

    def test_float32_agrees(self):
        rng = np.random.default_rng(1)
        p = rng.uniform(-2, 2, (500, 3))
        n = rng.normal(size=(500, 3))
        spot = lm.SpotLight((0, 0, 3), (0, 0, -1), cone_angle=35, exponent=3, attenuation=(1, 0.1, 0.05))
        m = lm.Material(ambient=0.1, diffuse=0.7, specular=0.5, shininess=20)
        a = lm.shade(p, n, m, spot, eye=(1, 1, 5))
        b = lm.shade(p.astype(np.float32), n.astype(np.float32), m, spot, eye=(1, 1, 5))
        # far from the cone's edge the two agree to float32 rounding
        axis_cos = ((p - [0, 0, 3]) @ [0, 0, -1]) / np.linalg.norm(p - [0, 0, 3], axis=1)
        away = np.abs(axis_cos - math.cos(math.radians(35))) > 1e-4
        assert np.abs(a - b)[away].max() < 1e-5

    @pytest.mark.parametrize("kw", [{"cone_angle": 90}, {"cone_angle": -1}, {"exponent": -1}, {"cone_angle": np.inf}])
    def test_invalid(self, kw):
        with pytest.raises(ValueError):
            lm.SpotLight((0, 0, 1), (0, 0, -1), **kw)

    def test_zero_direction(self):
        with pytest.raises(ValueError, match="direction"):
            lm.SpotLight((0, 0, 1), (0, 0, 0))


class TestPaysNothing:
    def test_plain_lights_stay_batched(self):
        lights = [lm.PointLight((0, 0, 1)), lm.PointLight((1, 0, 1)), lm.DirectionalLight((0, 0, -1))]
        plan = model._Evaluation(light_plan(MAT, lights), np.array([0, 0, 5.0]), None, np.dtype(np.float64))
        assert len(plan.groups) == 2 and all(g.extra is None for g in plan.groups)

    def test_fading_lights_get_their_own_group(self):
        lights = [lm.PointLight((0, 0, 1)), lm.PointLight((1, 0, 1), attenuation=(1, 1, 0)),
                  lm.SpotLight((0, 0, 2), (0, 0, -1))]
        plan = model._Evaluation(light_plan(MAT, lights), np.array([0, 0, 5.0]), None, np.dtype(np.float64))
        assert sorted(g.extra is None for g in plan.groups) == [False, False, True]

    def test_constant_attenuation_is_folded(self):
        # (a0, 0, 0) is 1/a0 at every point: folded into the colours, the light stays batched
        lights = [lm.PointLight((0, 0, 1), attenuation=(4, 0, 0)), lm.PointLight((1, 0, 1))]
        plan = light_plan(MAT, lights)
        assert [type(t).__name__ for t in plan.lit] == ["PointTerm", "PointTerm"]
        assert plan.lit[0].Ld == (0.25, 0.25, 0.25) and plan.lit[0].d == tuple(0.25 * k for k in MAT.kd)

    def test_default_attenuation_equals_plain(self):
        rng = np.random.default_rng(2)
        p, n = rng.normal(size=(100, 3)), rng.normal(size=(100, 3))
        m = lm.Material(ambient=0.1, diffuse=0.6, specular=0.4, shininess=8)
        a = lm.shade(p, n, m, lm.PointLight((2, 1, 3), attenuation=(1, 0, 0)), eye=(0, 0, 6))
        b = lm.shade(p, n, m, lm.PointLight((2, 1, 3)), eye=(0, 0, 6))
        np.testing.assert_array_equal(a, b)


class TestFrameOption:
    def test_values(self):
        assert lm.PointLight((0, 0, 1)).frame == "world"
        assert lm.DirectionalLight((0, 0, -1), frame="camera").frame == "camera"
        assert lm.AmbientLight().frame == "world"
        with pytest.raises(ValueError, match="frame"):
            lm.PointLight((0, 0, 1), frame="view")

    def test_headlight_follows_camera(self):
        import pyvista as pv

        cam = pv.Camera()
        cam.position, cam.focal_point, cam.up = (0, -5, 0), (0, 0, 0), (0, 0, 1)
        head = lm.PointLight((0, 0, 1), frame="camera")
        world = lm.lights_in_world([head], cam)[0]
        assert world.position == pytest.approx((0, -5, 0)) and world.frame == "world"
        spot = lm.SpotLight((0, 0, 1), (0, 0, -1), frame="camera")
        world = lm.lights_in_world([spot], cam)[0]
        assert world.direction == pytest.approx((0, 1, 0)) and world.cone_angle == 30


class TestTemperature:
    def test_warm_cool_white(self):
        warm, white, cool = temperature_to_rgb(2700), temperature_to_rgb(6500), temperature_to_rgb(15000)
        assert warm[0] == 1 and warm[2] < 0.5
        assert min(white) > 0.95
        assert cool[2] == 1 and cool[0] < 1
        for rgb in (warm, white, cool):
            assert max(rgb) == 1.0 and min(rgb) >= 0

    def test_matches_colour_science(self):
        import colour

        xy = colour.temperature.CCT_to_xy(4000, method="Kang 2002")
        rgb = np.clip(colour.XYZ_to_sRGB(colour.xy_to_XYZ(xy), apply_cctf_encoding=False), 0, None)
        expected = colour.cctf_encoding(rgb / rgb.max(), function="sRGB")
        assert temperature_to_rgb(4000) == pytest.approx(tuple(expected), abs=1e-6)

    def test_on_lights(self):
        light = lm.PointLight((0, 0, 1), temperature=3200)
        assert light.Ld == light.Ls == temperature_to_rgb(3200) and light.temperature == 3200
        assert lm.DirectionalLight((0, 0, -1), temperature=5000).Ld == temperature_to_rgb(5000)
        assert lm.AmbientLight(temperature=2000, intensity=0.2).La == temperature_to_rgb(2000)
        assert "temperature=3200.0" in repr(light) and "diffuse" not in repr(light)

    def test_both_is_an_error(self):
        with pytest.raises(ValueError, match="temperature"):
            lm.PointLight((0, 0, 1), diffuse="red", temperature=3200)
        with pytest.raises(ValueError, match="temperature"):
            lm.AmbientLight(0.5, temperature=3200)

    def test_replace(self):
        light = lm.PointLight((0, 0, 1), temperature=3200)
        assert light.replace(intensity=2).temperature == 3200
        assert light.replace(temperature=6000).Ld == temperature_to_rgb(6000)
        red = light.replace(diffuse="red")
        assert red.temperature is None and red.Ld == (1, 0, 0) and red.Ls == light.Ls
        assert lm.PointLight((0, 0, 1), diffuse="red").replace(temperature=4000).Ls == temperature_to_rgb(4000)

    @pytest.mark.parametrize("bad", [1000, 30000, np.nan, "warm"])
    def test_out_of_range(self, bad):
        with pytest.raises((TypeError, ValueError), match="temperature"):
            temperature_to_rgb(bad)


class TestLinearLight:
    def test_transfer_functions_round_trip_and_match_colour(self):
        import colour

        x = np.linspace(0, 1, 101)
        assert srgb_to_linear(x) == pytest.approx(colour.cctf_decoding(x, function="sRGB"), abs=1e-12)
        assert linear_to_srgb(srgb_to_linear(x)) == pytest.approx(x, abs=1e-12)

    def test_fully_lit_keeps_its_colour(self):
        m = lm.Material(diffuse="tab:orange")
        out = _one(lm.DirectionalLight((0, 0, -1)), material=m, color_space="linear")
        assert out == pytest.approx(m.kd, abs=1e-9)

    def test_half_light_is_brighter_on_screen(self):
        light = lm.DirectionalLight((-math.sin(math.pi / 3), 0, -math.cos(math.pi / 3)))  # N·L = 0.5
        srgb = _one(light)[0]
        lin = _one(light, color_space="linear")[0]
        assert srgb == pytest.approx(0.5) and lin == pytest.approx(float(linear_to_srgb(0.5)))

    def test_colours_and_terms(self):
        c = np.array([[0.5, 0.25, 1.0]])
        m = lm.Material(ambient=0.2, diffuse=0.6, specular=0.3, shininess=5)
        args = ([[0, 0, 0]], UP, m, [lm.AmbientLight(0.3), lm.PointLight((1, 0, 2))])
        full = lm.shade(*args, eye=(0, 0, 3), colors=c, color_space="linear")
        a = lm.shade_terms(*args, eye=(0, 0, 3), colors=c, terms="view_independent", color_space="linear")
        s = lm.shade_terms(*args, eye=(0, 0, 3), colors=c, terms="view_dependent", color_space="linear")
        assert full == pytest.approx(linear_to_srgb(np.clip(a + s, 0, 1)), abs=1e-12)

    def test_float32_stays_float32(self):
        out = lm.shade(np.zeros((2, 3), np.float32), np.array(UP * 2, np.float32), MAT, lm.PointLight((0, 0, 1)),
                       eye=(0, 0, 1), color_space="linear")
        assert out.dtype == np.float32

    def test_invalid(self):
        with pytest.raises(ValueError, match="color_space"):
            _one(lm.PointLight((0, 0, 1)), color_space="rec709")
