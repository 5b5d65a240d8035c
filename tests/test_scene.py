"""Material and light construction, immutability and validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

import lightmodel as lm


class TestMaterial:
    def test_vtk_defaults(self):
        m = lm.Material()
        assert (m.ambient, m.diffuse, m.specular, m.shininess) == ((0, 0, 0), (1, 1, 1), (0, 0, 0), 1.0)

    def test_forms_of_colour(self):
        m = lm.Material(ambient=0.25, diffuse="tab:blue", specular="#ff8000", shininess=12)
        assert m.ambient == (0.25, 0.25, 0.25)
        assert m.diffuse == pytest.approx((31 / 255, 119 / 255, 180 / 255))
        assert m.specular == pytest.approx((1.0, 128 / 255, 0.0))
        assert (m.ka, m.kd, m.ks, m.ns) == (m.ambient, m.diffuse, m.specular, m.shininess)

    def test_immutable_and_replace(self):
        m = lm.Material(diffuse=0.5)
        with pytest.raises(AttributeError):
            m.diffuse = (1, 1, 1)
        assert m.replace(shininess=3).shininess == 3 and m.shininess == 1
        assert m == lm.Material(diffuse=0.5) and hash(m) == hash(lm.Material(diffuse=0.5))

    @pytest.mark.parametrize(
        "kwargs, exc, words",
        [
            (dict(diffuse=1.5), ValueError, "diffuse=1.5 has a channel outside [0, 1]"),
            (dict(ambient=(0.1, -0.1, 0.1)), ValueError, "ambient=(0.1, -0.1, 0.1)"),
            (dict(specular=(0.1, math.nan, 0.1)), ValueError, "non-finite"),
            (dict(diffuse=(0.1, 0.2)), ValueError, "diffuse must be a single number or 3 numbers"),
            (dict(diffuse="not-a-colour"), ValueError, "diffuse='not-a-colour' is not a colour"),
            (dict(diffuse=None), TypeError, "diffuse must be a number"),
            (dict(diffuse=True), TypeError, "diffuse must be a number"),
            (dict(shininess=-1), ValueError, "shininess must be >= 0, got -1"),
            (dict(shininess=math.inf), ValueError, "shininess must be finite"),
            (dict(shininess="high"), TypeError, "shininess must be a real number, got 'high'"),
        ],
    )
    def test_bad_values(self, kwargs, exc, words):
        with pytest.raises(exc) as info:
            lm.Material(**kwargs)
        assert words in str(info.value)


class TestLights:
    def test_point(self):
        l = lm.PointLight((1, 2, 3), ambient=0.1, diffuse="red", specular=(0, 1, 0), intensity=2)
        assert l.position == (1, 2, 3) and l.La == (0.1,) * 3 and l.Ld == (1, 0, 0) and l.Ls == (0, 1, 0)
        assert l.intensity == 2.0 and l.kind == "point"

    def test_directional_defaults(self):
        l = lm.DirectionalLight((0, 0, -1))
        assert (l.La, l.Ld, l.Ls, l.intensity) == ((0, 0, 0), (1, 1, 1), (1, 1, 1), 1.0)

    def test_ambient(self):
        l = lm.AmbientLight()
        assert l.La == (1, 1, 1) and l.Ld == (0, 0, 0) and l.Ls == (0, 0, 0)

    @pytest.mark.parametrize(
        "make, exc, words",
        [
            (lambda: lm.DirectionalLight((0, 0, 0)), ValueError, "direction must not be the zero vector"),
            (lambda: lm.PointLight((0, 0)), ValueError, "position must be 3 numbers"),
            (lambda: lm.PointLight((0, 0, math.nan)), ValueError, "position must be finite"),
            (lambda: lm.PointLight(("a", 0, 0)), TypeError, "position must be 3 real numbers"),
            (lambda: lm.PointLight((0, 0, 1), intensity=-1), ValueError, "intensity must be >= 0, got -1"),
            (lambda: lm.PointLight((0, 0, 1), intensity=math.inf), ValueError, "intensity must be finite"),
            (lambda: lm.AmbientLight(2.0), ValueError, "ambient=2.0 has a channel outside [0, 1]"),
            (lambda: lm.DirectionalLight((0, 0, 1), diffuse="nope"), ValueError, "diffuse='nope'"),
        ],
    )
    def test_bad_values(self, make, exc, words):
        with pytest.raises(exc) as info:
            make()
        assert words in str(info.value)

    def test_immutable(self):
        with pytest.raises(AttributeError):
            lm.PointLight((0, 0, 1)).position = (1, 1, 1)


@pytest.mark.parametrize(
    "make, exc, words",
    [
        (lambda: lm.PointLight((1j, 0, 0)), TypeError, "position must be real numbers, got complex values"),
        (lambda: lm.SpotLight((0, 0, 1), (0, 0, -1 + 1j)), TypeError, "direction must be real numbers, got complex"),
        (lambda: lm.DirectionalLight([[0, 0], [1]]), ValueError, "direction must be a regular array"),
        (lambda: lm.PointLight((0, 0, 1), attenuation=(1, 0, 2j)), TypeError, "attenuation must be real numbers"),
        (lambda: lm.Material(diffuse=(0.5j, 0, 0)), TypeError, "diffuse must be real numbers, got complex values"),
        (lambda: lm.Material(specular=0.5j), TypeError, "specular must be a number, an RGB triple or a colour name"),
        (lambda: lm.PointLight((0, 0, 1), diffuse=(1, None, 0)), TypeError, "diffuse must be a number"),
        (lambda: lm.PointLight((0, 0, 1), intensity=2j), TypeError, "intensity must be a real number"),
    ],
)
def test_complex_and_ragged_input_refused_naming_the_parameter(make, exc, words):
    with pytest.raises(exc) as info:
        make()
    assert words in str(info.value)


def test_huge_values_are_echoed_truncated():
    import numpy as np

    for make in (lambda v: lm.PointLight(v), lambda v: lm.Material(diffuse=v),
                 lambda v: lm.PointLight((0, 0, 1), attenuation=v)):
        for value in (list(range(100_000)), np.zeros(100_000), [[[[[[1]]]]]] * 1000):
            with pytest.raises((TypeError, ValueError)) as info:
                make(value)
            assert len(str(info.value)) < 200, str(info.value)[:300]


@pytest.mark.parametrize("attenuation", [(1e-320, 0, 0), (1e-320, 1e-320, 0), (0, 0, 5e-310)])
def test_an_attenuation_term_too_small_to_invert_is_refused(attenuation):
    """1/1e-320 overflows to inf, and inf * 0 (a point facing away) would put NaN in the colours."""
    with pytest.raises(ValueError, match=r"attenuation terms must be 0 or at least 1e-300 .* got \(") as info:
        lm.PointLight((0, 0, 1), attenuation=attenuation)
    assert "overflow" in str(info.value)


def test_the_smallest_attenuation_accepted_lights_finitely():
    """At the bound the colours stay finite, lit and unlit points alike (clamped to 1 where lit)."""
    light = lm.PointLight((0, 0, 1), attenuation=(1e-300, 0, 0))
    rgb = lm.shade([[0, 0, 0], [0, 0, 0], [0, 0, 0]], [[0, 0, 1], [0, 0, -1], [1, 0, 0]], lm.Material(), [light],
                   eye=(0, 0, 5))
    assert np.all(np.isfinite(rgb))
    assert np.allclose(rgb[0], 1.0)
