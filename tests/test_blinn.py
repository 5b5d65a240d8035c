"""Blinn's specular lobe (``lm.Material(specular_model="blinn")``) in the NumPy model and the kernel.

References: a worked example by hand, and a slow scalar evaluation of the formula written here
(plain Python ``math``, nothing of lightmodel's), at random points, normals and lights.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.plan import light_plan

ENGINES = ["numpy", "numba"]


@pytest.fixture(params=ENGINES)
def engine(request, monkeypatch):
    monkeypatch.setenv("LIGHTMODEL_ENGINE", request.param)
    return request.param


class TestMaterial:
    def test_default_is_phong(self):
        assert lm.Material().specular_model == "phong"
        assert "specular_model" not in repr(lm.Material())

    def test_refused_by_name(self):
        with pytest.raises(ValueError, match=r"specular_model='torrance' is not one of 'phong', 'blinn'"):
            lm.Material(specular_model="torrance")

    def test_replace_and_equality(self):
        m = lm.Material(specular=0.5, specular_model="blinn")
        assert m.replace(shininess=3).specular_model == "blinn"
        assert m != m.replace(specular_model="phong")
        assert light_plan(m, [lm.PointLight((0, 0, 1))]).specular_model == "blinn"


class TestWorkedExample:
    """N = (0, 0, 1), viewer at infinity on the normal (V = N), a directional light at 45 degrees:
    L = (1, 0, 1)/√2. H = unit(L + V) lies at 22.5 degrees from N, so N·H = cos 22.5° and
    (N·H)^10 = ((1 + cos 45°)/2)^5 = 0.453058 (half-angle formula). With kd = ks = 0.5, ka = 0:
    I = 0.5·cos 45° + 0.5·0.453058 = 0.353553 + 0.226529 = 0.580082.
    Phong instead: R = (−1, 0, 1)/√2, V·R = cos 45°, (V·R)^10 = 1/32: I = 0.353553 + 0.015625.
    """

    MAT = lm.Material(diffuse=0.5, specular=0.5, shininess=10)
    LIGHT = lm.DirectionalLight((-1, 0, -1))

    def shade(self, model):
        return lm.shade([[0, 0, 0]], [[0, 0, 1]], self.MAT.replace(specular_model=model), self.LIGHT,
                        view_direction=(0, 0, -1))

    def test_blinn(self, engine):
        np.testing.assert_allclose(self.shade("blinn"), [[0.580082] * 3], atol=1e-6)

    def test_phong(self, engine):
        np.testing.assert_allclose(self.shade("phong"), [[0.369178] * 3], atol=1e-6)

    def test_only_where_lit(self, engine):
        # the light behind the surface: N·L < 0, no specular term although N·H > 0 for V = N
        out = lm.shade([[0, 0, 0]], [[0, 0, 1]], self.MAT.replace(specular_model="blinn", diffuse=0),
                       lm.DirectionalLight((-1, 0, 0.2)), view_direction=(0, 0, -1))
        assert out.tolist() == [[0.0, 0.0, 0.0]]

    def test_no_half_vector(self, engine):
        # L = -V (the light straight behind the viewer's line, lighting the surface at grazing N·L > 0):
        # L + V = 0, no half vector, N·H taken as 0
        m = self.MAT.replace(specular_model="blinn", diffuse=0)
        n = [[0, 0.6, 0.8]]
        out = lm.shade([[0, 0, 0]], n, m, lm.DirectionalLight((0, 0, -1)), view_direction=(0, 0, 1))
        assert out.tolist() == [[0.0, 0.0, 0.0]]
        # ns = 0: 0^0 = 1 wherever lit
        out = lm.shade([[0, 0, 0]], n, m.replace(shininess=0), lm.DirectionalLight((0, 0, -1)), view_direction=(0, 0, 1))
        np.testing.assert_allclose(out, [[0.5, 0.5, 0.5]])


# --------------------------------------------------------------------------- scalar oracle
def _unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v] if n > 0 else [0.0, 0.0, 0.0]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b, strict=True))


def scalar_blinn(p, n, mat, lights, eye):
    """The model with Blinn's lobe at one point, written from its formula alone."""
    N, V = _unit(n), _unit([e - q for e, q in zip(eye, p, strict=True)])
    out = []
    for c in range(3):
        total = 0.0
        for light in lights:
            i = light.intensity
            total += mat.ambient[c] * light.ambient[c] * i
            if isinstance(light, lm.AmbientLight):
                continue
            f = 1.0
            if isinstance(light, lm.DirectionalLight):
                L = _unit([-d for d in light.direction])
            else:
                to_light = [a - b for a, b in zip(light.position, p, strict=True)]
                L = _unit(to_light)
                d = math.sqrt(_dot(to_light, to_light))
                a0, a1, a2 = light.attenuation
                f = 1.0 / (a0 + a1 * d + a2 * d * d)
                if isinstance(light, lm.SpotLight):
                    cd = -_dot(L, _unit(light.direction))
                    f *= cd ** light.exponent if cd >= math.cos(math.radians(light.cone_angle)) else 0.0
            ndl = _dot(N, L)
            if ndl <= 0:
                continue
            H = _unit([a + b for a, b in zip(L, V, strict=True)])
            nh = max(_dot(N, H), 0.0)
            total += f * i * (mat.diffuse[c] * light.diffuse[c] * ndl + mat.specular[c] * light.specular[c] * nh ** mat.ns)
        out.append(min(max(total, 0.0), 1.0))
    return out


def random_scene(rng):
    lights = [lm.AmbientLight(0.1),
              lm.DirectionalLight(rng.normal(size=3), diffuse=rng.uniform(0, 1, 3), specular=rng.uniform(0, 1, 3)),
              lm.PointLight(rng.normal(size=3) * 3, intensity=0.7),
              lm.PointLight(rng.normal(size=3) * 3, attenuation=(1, 0.2, 0.05)),
              lm.SpotLight(rng.normal(size=3) * 3, rng.normal(size=3), cone_angle=70, exponent=2)]
    mat = lm.Material(ambient=0.2, diffuse=rng.uniform(0, 0.6, 3), specular=rng.uniform(0, 0.6, 3),
                      shininess=float(rng.choice([0.5, 1, 7, 40, 300])), specular_model="blinn")
    return mat, lights


@pytest.mark.parametrize("seed", range(4))
def test_against_the_scalar_formula(engine, seed):
    rng = np.random.default_rng(seed)
    mat, lights = random_scene(rng)
    P = rng.normal(size=(300, 3))
    Nrm = rng.normal(size=(300, 3))
    eye = rng.normal(size=3) * 6
    got = lm.shade(P, Nrm, mat, lights, eye=eye)
    want = np.array([scalar_blinn(p, n, mat, lights, eye) for p, n in zip(P, Nrm, strict=True)])
    np.testing.assert_allclose(got, want, atol=1e-12)
    assert np.abs(got - lm.shade(P, Nrm, mat.replace(specular_model="phong"), lights, eye=eye)).max() > 1e-3


@pytest.mark.parametrize("seed", range(2))
def test_both_sides_and_facing(engine, seed):
    """The back side is the model with -N; the kernel's one pass (one factor per point) gives the same."""
    rng = np.random.default_rng(10 + seed)
    mat, lights = random_scene(rng)
    P, Nrm, eye = rng.normal(size=(200, 3)), rng.normal(size=(200, 3)), rng.normal(size=3) * 6
    front, back = lm.model.shade_sides(P, Nrm, mat, lights, eye=eye)
    np.testing.assert_allclose(front, [scalar_blinn(p, n, mat, lights, eye) for p, n in zip(P, Nrm, strict=True)],
                               atol=1e-12)
    np.testing.assert_allclose(back, [scalar_blinn(p, -n, mat, lights, eye) for p, n in zip(P, Nrm, strict=True)],
                               atol=1e-12)
    rgb, facing = lm.model.shade_facing(P, Nrm, mat, lights, eye=eye)
    np.testing.assert_array_equal(rgb, np.where(facing[:, None], front, back))


def test_float32_within_the_derived_bound(engine):
    """float32 evaluation against float64, within tolerance.shade_f32_tolerance's Blinn bound."""
    from lightmodel.tolerance import shade_f32_tolerance

    rng = np.random.default_rng(5)
    mat, lights = random_scene(rng)
    lights = [lt for lt in lights if not isinstance(lt, lm.SpotLight) and getattr(lt, "attenuation", (1, 0, 0)) == (1, 0, 0)]
    mat = mat.replace(shininess=200)
    P, Nrm, eye = rng.normal(size=(2000, 3)), rng.normal(size=(2000, 3)), rng.normal(size=3) * 6
    a = lm.shade(P.astype(np.float32), Nrm.astype(np.float32), mat, lights, eye=eye)
    b = lm.shade(P.astype(np.float32).astype(float), Nrm.astype(np.float32).astype(float), mat, lights, eye=eye)
    tol = shade_f32_tolerance(P.astype(np.float32), Nrm.astype(np.float32), mat, lights, eye=eye)
    assert np.all(np.abs(a - b) <= tol)
    # the bound is Blinn's own: it is not Phong's for this material
    assert not np.array_equal(tol, shade_f32_tolerance(P.astype(np.float32), Nrm.astype(np.float32),
                                                       mat.replace(specular_model="phong"), lights, eye=eye))
