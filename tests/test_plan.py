"""The light plan (lightmodel/plan.py): one dispatch on light kinds, read by every engine."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest

import lightmodel as lm
from lightmodel import model, scene
from lightmodel.plan import DirectionalTerm, FalloffTerm, PointTerm, light_plan
from lightmodel.shaders import light_groups, light_uniform, uniform_values, variant_key

PACKAGE = Path(lm.__file__).parent


class OddLight(lm.Light):
    """A light kind of the user's own: nothing in lightmodel knows how to light with it."""

    __slots__ = ()
    _field_names = ()


class TestDispatch:
    def test_unknown_kind_is_refused_by_name(self):
        with pytest.raises(TypeError, match=r"lights\[1\] is a light of kind OddLight, which lightmodel has no plan"):
            light_plan(lm.Material(), [lm.AmbientLight(), OddLight()])

    @pytest.mark.parametrize("engine", ["numpy", "numba"])
    def test_shade_refuses_it(self, engine, monkeypatch):
        monkeypatch.setenv("LIGHTMODEL_ENGINE", engine)
        with pytest.raises(TypeError, match="OddLight"):
            lm.shade([[0, 0, 0]], [[0, 0, 1]], lm.Material(), [OddLight()], eye=(0, 0, 1))

    def test_the_shader_key_refuses_it(self):
        with pytest.raises(TypeError, match="OddLight"):
            variant_key(lm.Material(), [lm.PointLight((0, 0, 1)), OddLight()])

    def test_has_specular_refuses_it(self):
        with pytest.raises(TypeError, match="OddLight"):
            model.has_specular(lm.Material(specular=0.5), [OddLight()])


def _light_classes() -> set[str]:
    """The names of lightmodel's light classes (every subclass of Light in scene.py)."""
    return {name for name, obj in vars(scene).items()
            if isinstance(obj, type) and issubclass(obj, scene.Light) and obj is not scene.Light}


def _isinstance_on_light_kinds(path: Path, kinds: set[str]) -> list[str]:
    hits = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in ("isinstance",
                                                                                                  "issubclass"):
            if len(node.args) < 2:
                continue
            names = {n.id if isinstance(n, ast.Name) else n.attr for n in ast.walk(node.args[1])
                     if isinstance(n, (ast.Name, ast.Attribute))}
            if names & kinds:
                hits.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno}")
    return hits


def test_only_the_plan_tests_a_lights_class():
    """plan.py is the one dispatch on light kinds; the tools are outside the core, and the test
    oracles (under tests/) are independent of it."""
    kinds = _light_classes()
    assert {"PointLight", "SpotLight", "DirectionalLight", "AmbientLight"} <= kinds
    skip = {PACKAGE / "plan.py"}
    hits = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path in skip or (PACKAGE / "tools") in path.parents:
            continue
        hits += _isinstance_on_light_kinds(path, kinds)
    assert hits == []


def test_the_scan_sees_a_dispatch():
    """The scan above finds what it looks for (a check that it can fail)."""
    assert len(_isinstance_on_light_kinds(PACKAGE / "plan.py", _light_classes())) >= 4


class TestFolding:
    def test_colours_times_intensity(self):
        m = lm.Material(ambient=0.5, diffuse=(0.8, 0.4, 0.2), specular=0.5)
        p = light_plan(m, [lm.AmbientLight(0.2, intensity=2),
                           lm.DirectionalLight((0, 0, -1), ambient=0.1, diffuse=(1, 0.5, 0), intensity=0.5)])
        (t,) = p.lit
        assert isinstance(t, DirectionalTerm) and t.index == 1
        assert p.La == pytest.approx((0.45, 0.45, 0.45))  # 0.2·2 + 0.1·0.5
        assert p.kaLa == pytest.approx((0.225, 0.225, 0.225))
        assert t.Ld == (0.5, 0.25, 0.0) and t.Ls == (0.5, 0.5, 0.5)
        assert t.d == pytest.approx((0.4, 0.1, 0.0)) and t.s == pytest.approx((0.25, 0.25, 0.25))
        assert p.any_diffuse and p.any_specular and not p.shared_colour

    def test_lights_without_a_term_are_left_out(self):
        m = lm.Material(diffuse=(1, 0, 0), specular=0.0)
        p = light_plan(m, [lm.PointLight((0, 0, 1), diffuse=(0, 1, 0)), lm.PointLight((0, 0, 2), intensity=0)])
        assert p.lit == () and not p.any_diffuse and not p.any_specular

    def test_groups(self):
        lights = [lm.PointLight((0, 0, 1)), lm.SpotLight((0, 0, 2), (0, 0, -1), cone_angle=60, exponent=2),
                  lm.DirectionalLight((1, 0, 0)), lm.PointLight((0, 1, 0), attenuation=(1, 0.5, 0.25)),
                  lm.PointLight((0, 2, 0), attenuation=(2, 0, 0))]
        p = light_plan(lm.Material(), lights)
        assert [type(t) for t in p.lit] == [PointTerm, FalloffTerm, DirectionalTerm, FalloffTerm, PointTerm]
        spot, att = p.falloff
        assert spot.kind == "spot" and spot.attenuation is None and spot.spot is not None
        assert spot.spot.cos_cut == pytest.approx(0.5) and spot.spot.exponent == 2
        assert att.kind == "point" and att.attenuation == (1, 0.5, 0.25) and att.spot is None
        assert [t.index for t in p.positioned] == [0, 1, 3, 4]

    def test_linear_decodes_every_colour(self):
        p = light_plan(lm.Material(ambient=0.5, diffuse=0.5), [lm.PointLight((0, 0, 1), ambient=0.5, diffuse=0.5)],
                       "linear")
        lin = ((0.5 + 0.055) / 1.055) ** 2.4  # IEC 61966-2-1
        assert p.kd[0] == pytest.approx(lin) and p.lit[0].Ld[0] == pytest.approx(lin)
        assert p.kaLa[0] == pytest.approx(lin * lin)


class TestConstantAttenuation:
    """(a0, 0, 0) divides the diffuse and specular terms by a0 at every point (VTK's
    1/(a0 + a1·d + a2·d²)), never the ambient: folded once, so every engine agrees."""

    LIGHT = lm.PointLight((0, 0, 2), ambient=0.4, attenuation=(4, 0, 0))
    MAT = lm.Material(ambient=0.5, diffuse=0.8, specular=0.0)

    @pytest.mark.parametrize("engine", ["numpy", "numba"])
    def test_model(self, engine, monkeypatch):
        monkeypatch.setenv("LIGHTMODEL_ENGINE", engine)
        # head-on, N·L = 1: ka·La + kd·Ld/a0 = 0.5·0.4 + 0.8/4
        out = lm.shade([[0, 0, 0]], [[0, 0, 1]], self.MAT, self.LIGHT, eye=(0, 0, 5))
        np.testing.assert_allclose(out, [[0.4, 0.4, 0.4]], rtol=1e-12)

    def test_shader_uniforms(self):
        key = variant_key(self.MAT, [self.LIGHT])
        values = uniform_values(self.MAT, [self.LIGHT], key)
        assert light_groups(key)["pt"] == [0] and key.attenuated == ()
        assert light_uniform(values, key, 0)["Ld"] == (0.25, 0.25, 0.25)
        assert values["lm_kaLa"] == pytest.approx((0.2, 0.2, 0.2))

    def test_spot_with_constant_attenuation(self):
        spot = lm.SpotLight((0, 0, 2), (0, 0, -1), cone_angle=45, exponent=0, attenuation=(2, 0, 0))
        out = lm.shade([[0, 0, 0]], [[0, 0, 1]], self.MAT, spot, eye=(0, 0, 5))
        np.testing.assert_allclose(out, [[0.4, 0.4, 0.4]], rtol=1e-12)  # kd/2
        key = variant_key(self.MAT, [spot])
        u = light_uniform(uniform_values(self.MAT, [spot], key), key, 0)
        assert u["Ld"] == (0.5, 0.5, 0.5) and u["att"] == (1.0, 0.0, 0.0)
        assert u["cone"][0] == pytest.approx(math.cos(math.radians(45)))


@pytest.mark.parametrize("backend", ["auto", "numpy"])
def test_apply_refuses_it_and_leaves_the_actor_as_it_was(backend):
    import pyvista as pv

    from tests.support.render import offscreen_plotter

    pl = offscreen_plotter((64, 64))
    try:
        actor = pl.add_mesh(pv.Sphere())
        mapper, uniforms = actor.GetMapper(), actor.GetShaderProperty().GetFragmentCustomUniforms()
        count = uniforms.GetNumberOfUniforms()
        with pytest.raises(TypeError, match="OddLight"):
            lm.apply(actor, lm.Material(), [lm.PointLight((0, 0, 3)), OddLight()], backend=backend)
        assert lm.lighting_of(actor) is None and actor.GetMapper() is mapper
        assert uniforms.GetNumberOfUniforms() == count
    finally:
        pl.close()
