"""lm.HemisphereLight in the NumPy model and the kernel: hand-worked values and the formula.

``La(N) = intensity·(sky·(1 + N·û)/2 + ground·(1 − N·û)/2)``, û = unit(up), contributes
``ka·La(N)`` per channel (times the per-point colour, as ambient light), no diffuse or specular.
"""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.plan import light_plan


@pytest.fixture(params=["numpy", "numba"])
def engine(request, monkeypatch):
    monkeypatch.setenv("LIGHTMODEL_ENGINE", request.param)
    return request.param


class TestLight:
    def test_values_and_defaults(self):
        h = lm.HemisphereLight()
        assert (h.sky, h.ground, h.up, h.intensity, h.frame) == ((1.0,) * 3, (0.0,) * 3, (0.0, 0.0, 1.0), 1.0, "world")
        assert lm.HemisphereLight(sky="white", ground="#ff0000").ground == (1.0, 0.0, 0.0)
        assert lm.HemisphereLight(up=(0, 2, 0)).replace(intensity=3).up == (0.0, 2.0, 0.0)

    @pytest.mark.parametrize("kw,match", [({"up": (0, 0, 0)}, "up must not be the zero vector"),
                                          ({"sky": 1.5}, "sky"), ({"ground": "nocolour"}, "ground"),
                                          ({"intensity": -1}, "intensity"), ({"frame": "screen"}, "frame")])
    def test_bad_values_are_refused_by_name(self, kw, match):
        with pytest.raises(ValueError, match=match):
            lm.HemisphereLight(**kw)

    def test_in_the_plan_as_its_own_group(self):
        p = light_plan(lm.Material(ambient=0.5), [lm.HemisphereLight(sky=0.8, ground=0.2, intensity=2)])
        (h,) = p.hemisphere
        assert p.lit == () and p.La == (0.0, 0.0, 0.0)  # not a constant ambient term
        assert h.sky == pytest.approx((1.6,) * 3) and h.ka_ground == pytest.approx((0.2,) * 3)
        assert light_plan(lm.Material(ambient=0.0), [lm.HemisphereLight()]).hemisphere == ()


class TestHandWorked:
    """sky 0.8, ground 0.2, intensity 1, ka 0.5 (kd and ks play no part): up +z.

    N = +z: N·û = 1, La = sky = 0.8, I = 0.4. N = −z: La = ground, I = 0.1.
    N = +x: N·û = 0, La = (0.8 + 0.2)/2 = 0.5, I = 0.25. N at 60° from up: N·û = 1/2,
    La = 0.8·3/4 + 0.2·1/4 = 0.65, I = 0.325. A zero normal: N·û = 0, as N = +x.
    """

    MAT = lm.Material(ambient=0.5, diffuse=0.9, specular=0.9)
    LIGHT = lm.HemisphereLight(sky=0.8, ground=0.2)
    NORMALS = [[0, 0, 1], [0, 0, -3], [2, 0, 0], [np.sin(np.pi / 3), 0, 0.5], [0, 0, 0]]
    WANT = [0.4, 0.1, 0.25, 0.325, 0.25]

    def test_values(self, engine):
        out = lm.shade(np.zeros((5, 3)), self.NORMALS, self.MAT, self.LIGHT, eye=(0, 0, 5))
        np.testing.assert_allclose(out, np.repeat(np.array(self.WANT)[:, None], 3, axis=1), atol=1e-12)

    def test_beside_a_constant_ambient_and_a_point_light(self, engine):
        # + ka·0.1 (ambient light) + kd·max(N·L, 0) with L = +z: 0.05 + 0.9 for N = +z
        lights = [lm.AmbientLight(0.1), self.LIGHT, lm.PointLight((0, 0, 2), specular=0.0)]
        out = lm.shade([[0, 0, 0]], [[0, 0, 1]], self.MAT.replace(diffuse=0.5), lights, eye=(0, 0, 5))
        np.testing.assert_allclose(out, [[0.4 + 0.05 + 0.5] * 3], atol=1e-12)

    def test_colours_multiply_it_as_ambient(self, engine):
        out = lm.shade([[0, 0, 0]], [[0, 0, 1]], self.MAT, self.LIGHT, eye=(0, 0, 5), colors=[[1.0, 0.5, 0.0]])
        np.testing.assert_allclose(out, [[0.4, 0.2, 0.0]], atol=1e-12)

    def test_two_sided(self, engine):
        front, back = lm.model.shade_sides(np.zeros((5, 3)), self.NORMALS, self.MAT, self.LIGHT, eye=(0, 0, 5))
        np.testing.assert_allclose(back[:3, 0], [0.1, 0.4, 0.25], atol=1e-12)  # the back is lit with −N
        rgb, facing = lm.model.shade_facing(np.zeros((5, 3)), self.NORMALS, self.MAT, self.LIGHT, eye=(0, 0, 5))
        np.testing.assert_array_equal(rgb, np.where(facing[:, None], front, back))
        assert facing[:2].tolist() == [True, False]

    def test_view_dependent_part_is_zero(self, engine):
        out = lm.shade_terms([[0, 0, 0]], [[0, 0, 1]], self.MAT, self.LIGHT, eye=(0, 0, 5), terms="view_dependent")
        assert out.tolist() == [[0.0, 0.0, 0.0]]

    def test_camera_frame(self, engine):
        # up = +z in the camera frame, camera on +x looking at the origin: the sky is at +x in the world
        cam = lm.frames.camera_light_matrix(_camera((10, 0, 0)))
        (placed,) = lm.lights_in_world([self.LIGHT.replace(frame="camera")], cam)
        np.testing.assert_allclose(placed.up, (1, 0, 0), atol=1e-12)
        out = lm.shade([[0, 0, 0]], [[1, 0, 0]], self.MAT, placed, eye=(10, 0, 0))
        np.testing.assert_allclose(out, [[0.4] * 3], atol=1e-12)


def _camera(position):
    import pyvista as pv

    cam = pv.Camera()
    cam.position, cam.focal_point, cam.up = position, (0, 0, 0), (0, 0, 1)
    return cam


def hemisphere_formula(normals, ka, lights):
    """ka·Σ i·(sky·(1 + N·û)/2 + ground·(1 − N·û)/2) per point, from the formula (NumPy, float64)."""
    n = np.asarray(normals, float)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    N = np.divide(n, length, out=np.zeros_like(n), where=length > 0)
    out = np.zeros((len(n), 3))
    for h in lights:
        u = np.asarray(h.up, float) / np.linalg.norm(h.up)
        t = N @ u
        out += h.intensity * (np.outer((1 + t) / 2, h.sky) + np.outer((1 - t) / 2, h.ground))
    return np.clip(np.asarray(ka) * out, 0, 1)


@pytest.mark.parametrize("seed", range(3))
def test_random_normals_against_the_formula(engine, seed):
    rng = np.random.default_rng(seed)
    lights = [lm.HemisphereLight(sky=rng.uniform(0, 1, 3), ground=rng.uniform(0, 1, 3), up=rng.normal(size=3),
                                 intensity=float(rng.uniform(0.2, 1.5))) for _ in range(2)]
    ka = rng.uniform(0, 0.6, 3)
    normals = rng.normal(size=(500, 3)) * rng.uniform(1e-3, 1e3, (500, 1))
    out = lm.shade(rng.normal(size=(500, 3)), normals, lm.Material(ambient=ka, diffuse=0.7, specular=0.4), lights,
                   eye=(1, 2, 9))
    np.testing.assert_allclose(out, hemisphere_formula(normals, ka, lights), atol=1e-12)
    # float32 too, within float32's rounding
    out32 = lm.shade(rng.normal(size=(500, 3)).astype(np.float32), normals.astype(np.float32),
                     lm.Material(ambient=ka), lights, eye=(1, 2, 9))
    np.testing.assert_allclose(out32, hemisphere_formula(normals, ka, lights), atol=1e-6)


def test_linear_colour_space_decodes_sky_and_ground(engine):
    lin = ((0.5 + 0.055) / 1.055) ** 2.4  # IEC 61966-2-1
    out = lm.shade([[0, 0, 0]], [[0, 0, 1]], lm.Material(ambient=1.0), lm.HemisphereLight(sky=0.5),
                   eye=(0, 0, 5), color_space="linear")
    lm_lin = lm.color.linear_to_srgb(lin)
    np.testing.assert_allclose(out, [[lm_lin] * 3], atol=1e-9)


def test_dask_blocks_light_it_as_in_memory(engine):
    import dask.array as da

    rng = np.random.default_rng(7)
    P, Nrm = rng.normal(size=(3000, 3)), rng.normal(size=(3000, 3))
    mat = lm.Material(ambient=0.4, diffuse=0.5, specular=0.3, shininess=12, specular_model="blinn")
    lights = [lm.HemisphereLight(sky="skyblue", ground="saddlebrown", up=(0, 1, 0)), lm.PointLight((1, 2, 3))]
    lazy = lm.shade(da.from_array(P, chunks=(700, 3)), da.from_array(Nrm, chunks=(700, 3)), mat, lights, eye=(0, 0, 6))
    np.testing.assert_array_equal(lazy.compute(), lm.shade(P, Nrm, mat, lights, eye=(0, 0, 6)))
