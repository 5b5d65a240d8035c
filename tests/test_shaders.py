"""Tests of the variant key and the GLSL assembly (lightmodel/shaders/); no OpenGL needed."""

from __future__ import annotations

import re

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.shaders import (
    SHADINGS,
    VariantKey,
    assemble,
    contributing_lights,
    glsl,
    light_groups,
    light_uniform,
    uniform_values,
    variant_key,
)
from lightmodel.tolerance import HALF_LEVEL, U32, needs_precise_specular, pow_specular_error

MAT = lm.Material(ambient=0.1, diffuse=(0.6, 0.5, 0.4), specular=0.3, shininess=20)
LIGHTS = [lm.AmbientLight(0.2), lm.PointLight((1, 2, 3)), lm.DirectionalLight((0, 0, -1), diffuse=0.5)]


def code_only(src: str) -> str:
    return "\n".join(line.split("//")[0] for line in src.splitlines())


class TestVariantKey:
    def test_structure(self):
        k = variant_key(MAT, LIGHTS, "phong")
        assert k.lights == ("point", "directional")
        assert k.ambient and k.diffuse and k.specular
        assert k.shading == "phong"

    def test_values_do_not_change_the_key(self):
        k = variant_key(MAT, LIGHTS, "gouraud")
        moved = [LIGHTS[0], lm.PointLight((-5, 0, 1), intensity=3), lm.DirectionalLight((1, 1, -1), diffuse=0.9)]
        other = MAT.replace(shininess=500, diffuse=0.2)
        assert variant_key(other, moved, "gouraud") == k

    def test_terms_pruned(self):
        assert not variant_key(MAT.replace(specular=0), LIGHTS).specular
        assert not variant_key(MAT.replace(ambient=0), LIGHTS).ambient
        assert not variant_key(MAT, [lm.PointLight((0, 0, 1), ambient=0)] ).ambient
        only_ambient = variant_key(MAT, [lm.AmbientLight(1.0)])
        assert only_ambient.lights == () and not only_ambient.lit
        # a light with zero intensity, or whose colours meet zero coefficients, is left out
        k = variant_key(MAT.replace(specular=0), [lm.PointLight((0, 0, 1), diffuse=0, specular=1)])
        assert k.lights == ()
        assert variant_key(MAT, [lm.PointLight((0, 0, 1), intensity=0)]).lights == ()

    def test_shared_colour(self):
        assert variant_key(MAT, LIGHTS).shared_colour is False  # the directional light has Ld != Ls
        same = [lm.PointLight((1, 2, 3), diffuse=0.7, specular=0.7)]
        assert variant_key(MAT, same).shared_colour

    def test_bad_input(self):
        with pytest.raises(ValueError, match="shading"):
            variant_key(MAT, LIGHTS, "toon")
        with pytest.raises(ValueError, match="loop"):
            VariantKey("phong", (), True, True, False, loop="spiral")
        with pytest.raises(TypeError):
            variant_key("not a material", LIGHTS)

    def test_contributing_lights_order(self):
        used = contributing_lights(MAT, LIGHTS + [lm.PointLight((0, 0, 0), intensity=0)])
        assert used == [LIGHTS[1], LIGHTS[2]]


#: LIGHTS with a spot (attenuated), an attenuated point light and a camera-frame spot
FALLOFF_LIGHTS = LIGHTS + [
    lm.SpotLight((0, 1, 4), (0, -1, -4), cone_angle=20, exponent=2, attenuation=(1, 0.1, 0.01)),
    lm.PointLight((2, 0, 1), attenuation=(0.5, 0, 0.2)),
    lm.SpotLight((0, 0, 1), (0, 0, -1), frame="camera"),
]


class TestAssembly:
    @pytest.mark.parametrize("shading", SHADINGS)
    @pytest.mark.parametrize("loop", ["unrolled", "loop"])
    @pytest.mark.parametrize("material", [MAT, MAT.replace(specular=0), MAT.replace(diffuse=0), MAT.replace(ambient=0)])
    @pytest.mark.parametrize("lights,color_space", [(LIGHTS, "srgb"), (FALLOFF_LIGHTS, "linear"),
                                                    ([lm.HemisphereLight(sky=0.7)], "srgb"),
                                                    (LIGHTS + [lm.HemisphereLight(ground=0.3)], "linear")])
    def test_declared_uniforms_are_the_used_ones(self, shading, loop, material, lights, color_space):
        key = variant_key(material, lights, shading, loop=loop, color_space=color_space)
        a = assemble(key)
        vals = uniform_values(material, lights, key)
        for stage in ("vertex", "fragment"):
            code = code_only("\n".join(r.code for r in a["replacements"] if r.stage == stage))
            used = set(re.findall(r"\blm_(?:dir|pt|fo|hemi|ka|kd|ks|ns|kaLa|La|nm\d)\b", code))
            declared = set(a["uniforms"][stage])
            assert used == declared, (stage, used ^ declared)
            # the view as compiled for (the key's parallel and mirror): defined where used, never uniforms
            for name in set(re.findall(r"\blm_(?:parallel|mirror)\b", code)):
                assert f"#define {name} 0" in code and name not in declared, (stage, name)
            for name in declared:  # every declared uniform gets a value (static or per render)
                assert name in vals or re.match(r"lm_nm\d$", name), name
                typ = a["uniforms"][stage][name]
                if typ.startswith("mat4["):  # a light array: one mat4 per light, two per fall-off light
                    assert vals[name].shape == (int(typ[5:-1]), 4, 4)

    def test_falloff_key(self):
        key = variant_key(MAT, FALLOFF_LIGHTS, color_space="linear")
        assert key.lights == ("point", "directional", "spot", "point", "spot")
        assert key.attenuated == (2, 3) and key.color_space == "linear"
        assert key.falloff(2) and key.falloff(3) and key.falloff(4) and not key.falloff(0)
        with pytest.raises(ValueError, match="attenuated"):
            VariantKey("phong", ("directional",), True, True, False, attenuated=(0,))
        with pytest.raises(ValueError, match="color_space"):
            VariantKey("phong", (), True, True, False, color_space="gamma")

    @pytest.mark.parametrize("loop", ["unrolled", "loop"])
    def test_falloff_lights_get_the_falloff_array_in_both_loop_styles(self, loop):
        key = variant_key(MAT, FALLOFF_LIGHTS, "phong", loop=loop)
        assert light_groups(key) == {"dir": [1], "pt": [0], "fo": [2, 3, 4]}
        fs = code_only(glsl(MAT, FALLOFF_LIGHTS, "phong", loop=loop)["fragment"])
        assert "vec3 lm_toL = lm_m[0].xyz - P;" in fs and "lm_attenuation(" in fs and "lm_spot(" in fs
        vals = uniform_values(MAT, FALLOFF_LIGHTS, key)
        assert light_uniform(vals, key, 3)["cone"] == (-2.0, 0.0)  # a point light: no cone
        assert light_uniform(vals, key, 4)["att"] == (1.0, 0.0, 0.0)  # a spot of constant attenuation

    def test_the_source_does_not_grow_with_the_light_count(self):
        """Lights are uniform arrays read in fixed-count loops: 500 lights compile the same code as 5."""
        few = [lm.PointLight((i, 1.0, 2.0)) for i in range(5)]
        many = [lm.PointLight((i, 1.0, 2.0)) for i in range(500)]
        a, b = (code_only(glsl(MAT, ls, s)["fragment"]) for ls, s in ((few, "phong"), (many, "phong")))
        assert re.sub(r"(?<![.\w])5\b", "N", a) == re.sub(r"(?<![.\w])500\b", "N", b)

    def test_diffuse_only_has_no_transcendentals(self):
        src = glsl(MAT.replace(specular=0), LIGHTS, "phong")
        for stage in ("vertex", "fragment", "geometry"):
            c = code_only(src[stage])
            for word in ("pow(", "exp", "log", "lm_specular"):
                assert word not in c

    def test_pow_only_in_the_cheap_specular_form(self):
        for shading in SHADINGS:
            for ns, precise in ((20.0, False), (1e6, True)):
                src = glsl(MAT.replace(shininess=ns), LIGHTS, shading)
                light = code_only(src["vertex" if shading == "gouraud" else "fragment"])
                assert ("exp2(" in light, "pow(" in light) == (precise, not precise), (shading, ns)
                assert ("#define LM_SPECULAR_PRECISE 1" in light) == precise
                assert all("pow(" not in code_only(src[s]) and "exp2(" not in code_only(src[s])
                           for s in ("vertex", "fragment", "geometry") if s != ("vertex" if shading == "gouraud"
                                                                               else "fragment"))

    def test_gouraud_lights_in_the_vertex_shader(self):
        src = glsl(MAT, LIGHTS, "gouraud")
        vs, fs = code_only(src["vertex"]), code_only(src["fragment"])
        assert "lm_specular(" in vs and "lm_specular(" not in fs
        assert "gl_FrontFacing" in fs  # the side is picked per fragment
        for v in ("lm_Df", "lm_Db", "lm_Sf", "lm_Sb"):
            assert f"out vec3 {v}VSOutput" in vs
        assert "lm_DfGSOutput" in src["geometry"]  # passed through VTK's edge geometry shader

    def test_phong_and_flat_light_in_the_fragment_shader(self):
        for shading in ("phong", "flat"):
            src = glsl(MAT, LIGHTS, shading)
            assert "lm_specular(" in code_only(src["fragment"])
            assert "lm_specular(" not in code_only(src["vertex"])
        assert "dFdx" in glsl(MAT, LIGHTS, "flat")["fragment"]

    def test_unrolled_writes_each_light(self):
        lights = [lm.DirectionalLight((0, 0, -1))] * 4
        unrolled = code_only(glsl(MAT, lights, "phong", loop="unrolled")["fragment"])
        looped = code_only(glsl(MAT, lights, "phong", loop="loop")["fragment"])
        # one call of the lobe per light, plus the function's definition
        # (twice: the back-side branch exists under LM_BOTH_SIDES, defined in Gouraud's vertex shader only)
        assert unrolled.count("lm_lobe(") == 2 * 4 + 1 and "const int k = 3;" in unrolled
        assert looped.count("lm_lobe(") == 2 * 1 + 1 and "k < 4" in looped
        # the lobe is one function: lm_specular is defined once and called once, in it
        assert unrolled.count("lm_specular(") == looped.count("lm_specular(") == 2

    def test_the_vtk_light_tag_is_kept_and_lighting_goes_after_vtk(self):
        # render passes (shadows, SSAO) hook //VTK::Light::Impl: lightmodel keeps the tag and
        # puts its lighting after VTK's (replace_first=False), keeping VTK's normal code
        for shading in SHADINGS:
            reps = assemble(variant_key(MAT, LIGHTS, shading))["replacements"]
            light = [r for r in reps if r.stage == "fragment" and r.tag == "//VTK::Light::Impl"]
            assert len(light) == 1 and not light[0].replace_first
            assert light[0].code.startswith("//VTK::Light::Impl\n")
            assert not any(r.tag in ("//VTK::Normal::Impl", "//VTK::Depth::Impl") for r in reps)
            for r in reps:  # every tag lightmodel replaces first is kept for VTK and the passes
                if r.replace_first and r.tag.startswith("//VTK::"):
                    assert r.tag in r.code, (shading, r.tag)


class TestSpecularForm:
    """Which specular form a variant compiles: ``pow`` unless it may err by more than half a level."""

    def test_threshold_by_hand(self):
        # pow(x, ns) = exp2(ns·log2(x)): x = 1 − q/2 rounded (relative u) and log2 off by 2^-21 move the
        # factor at the peak (f = 1) by expm1(ns·(u + ln 2·2^-21)), plus 16u; that reaches 0.5/255 where
        # ns·(5.960e-8 + 3.305e-7) = ln(1 + 1.9608e-3 − 9.5e-7), i.e. ns ≈ 1.9580e-3 / 3.9012e-7 ≈ 5019
        assert abs(U32 - 5.960e-8) < 1e-11 and HALF_LEVEL == 0.5 / 255
        assert abs(pow_specular_error(5019.0) - HALF_LEVEL) < 2e-6
        assert abs(pow_specular_error(0.0) - 16 * U32) < 1e-15
        assert abs(pow_specular_error(128.0) - (128 * 3.9012e-7 + 9.5e-7)) < 1e-8  # 0.013 of a level
        for ns in (0.0, 1e-3, 1.0, 20.0, 128.0, 1000.0, 4900.0):
            assert not needs_precise_specular(ns), ns
        for ns in (5100.0, 1e4, 1e5, 1e6, 1e30):
            assert needs_precise_specular(ns), ns
        with pytest.raises(ValueError, match="ns"):
            pow_specular_error(-1.0)

    @pytest.mark.parametrize("shading", SHADINGS)
    @pytest.mark.parametrize("ns,precise", [(0.0, False), (30.0, False), (128.0, False), (4900.0, False),
                                            (5100.0, True), (1e6, True)])
    def test_key_from_the_shininess(self, shading, ns, precise):
        key = variant_key(MAT.replace(shininess=ns), LIGHTS, shading)
        assert key.precise_specular is precise
        assert key != variant_key(MAT.replace(shininess=5100.0 if not precise else 30.0), LIGHTS, shading)

    def test_no_specular_term_no_form(self):
        assert not variant_key(MAT.replace(specular=0, shininess=1e6), LIGHTS).precise_specular
        assert not variant_key(MAT.replace(shininess=1e6), [lm.AmbientLight()]).precise_specular

    def test_vtk_material_is_pow(self):
        """VTK's specularPower (the per-fragment ns with ``vtk_material``) is clamped to 128 by vtkProperty."""
        import vtk

        p = vtk.vtkProperty()
        p.SetSpecularPower(1e6)
        assert p.GetSpecularPower() == 128.0
        assert not variant_key(MAT.replace(shininess=128.0), LIGHTS, "vtk", vtk_material=True).precise_specular
        assert not variant_key(MAT.replace(shininess=1e6), LIGHTS, "vtk", vtk_material=True).precise_specular

    def test_vtk_material_is_the_dot_form_and_unit_ambient(self):
        """The drop-in's key (VTK's material, VTK's lights: ambient exactly 1): V·R itself and VTK's
        ambientColor with no product; any other ambient light keeps the uniform lm_La."""
        vtk_lights = [lm.AmbientLight(1.0), lm.DirectionalLight((0, 0, -1)), lm.PointLight((1, 2, 3))]
        key = variant_key(MAT, vtk_lights, "vtk", vtk_material=True)
        assert key.dot_specular and key.unit_ambient and not key.precise_specular
        src = glsl_of(key)
        assert "#define LM_SPECULAR_DOT 1" in src and "#define LM_UNIT_AMBIENT 1" in src
        assert "lm_La" not in code_only(src) and "float c = dot(V, R);" in src
        for ambient in (lm.AmbientLight(0.5), lm.AmbientLight(intensity=1.0 + 1e-6), lm.AmbientLight((1.0, 1.0, 0.9))):
            dim = variant_key(MAT, [ambient] + vtk_lights[1:], "vtk", vtk_material=True)
            assert dim.dot_specular and not dim.unit_ambient, ambient
            assert "lm_La" in code_only(glsl_of(dim)) and "lm_La" in assemble(dim)["uniforms"]["fragment"]
        # 1 + 1e-9 is 1.0 as a float32 uniform: the product would change nothing
        assert variant_key(MAT, [lm.AmbientLight(intensity=1.0 + 1e-9)] + vtk_lights[1:], "vtk",
                           vtk_material=True).unit_ambient
        for shading in ("phong", "flat", "gouraud", "vtk"):  # lightmodel's material: the |V - R|^2 forms
            other = variant_key(MAT, vtk_lights, shading)
            assert not other.dot_specular and not other.unit_ambient
            assert "#define LM_SPECULAR_DOT" not in glsl_of(other) and "#define LM_UNIT_AMBIENT" not in glsl_of(other)
        assert not variant_key(MAT.replace(specular=0), vtk_lights, "vtk", vtk_material=True).dot_specular
        with pytest.raises(ValueError, match="one at most"):
            VariantKey("phong", ("point",), True, True, True, precise_specular=True, dot_specular=True)
        with pytest.raises(ValueError, match="vtk_material"):
            VariantKey("phong", ("point",), True, True, True, unit_ambient=True)

    @pytest.mark.parametrize("ns", [0.0, 1.0, 20.0, 128.0])
    def test_dot_form_transcribed(self, ns):
        """The dot form in float32 (V·R rounded as float32 products and sums, NumPy's correctly rounded
        power): within a few ulp of 1 per unit of ns of the exact factor of the same vectors, under
        0.01 of a display level at VTK's largest power, 128."""
        rng = np.random.default_rng(3)
        v = rng.normal(size=(20000, 3))
        v /= np.linalg.norm(v, axis=1, keepdims=True)
        r = v + rng.normal(size=v.shape) * np.geomspace(1e-8, 2.0, len(v))[:, None]  # from the peak to V.R < 0
        r /= np.linalg.norm(r, axis=1, keepdims=True)
        v32, r32 = v.astype(np.float32), r.astype(np.float32)
        c64 = np.einsum("ij,ij->i", v32.astype(float), r32.astype(float))  # the same vectors, exactly
        with np.errstate(invalid="ignore", divide="ignore"):
            exact = np.where(c64 > 0, np.power(np.maximum(c64, 0), ns), 1.0 if ns == 0 else 0.0)
        got = glsl_specular_dot(v32, r32, ns)
        assert np.isfinite(got).all() and (c64 <= 0).any() and (c64 > 1 - 1e-7).any()
        err = np.abs(got - exact)
        assert err.max() <= ns * 4 * U32 + 16 * U32, (ns, err.max())
        assert err.max() < 0.01 * HALF_LEVEL * 2, ns

    @pytest.mark.parametrize("ns", [0.0, 1e-3, 0.5, 1.0, 20.0, 128.0, 1e3, 4900.0])
    def test_pow_form_transcribed(self, ns):
        """The cheap form in float32 (NumPy's correctly rounded power: the rounding of x = 1 − q/2 and
        the guards; GLSL's log2 error is the rest of the bound) within pow_specular_error of exact."""
        h = np.concatenate([np.geomspace(1e-12, 1, 4000, endpoint=False), np.linspace(0, 1.5, 3001)])
        with np.errstate(invalid="ignore", divide="ignore"):
            exact = np.where(h < 1, np.exp(ns * np.log1p(-np.minimum(h, 1))), 1.0 if ns == 0 else 0.0)
        got = glsl_specular_pow(h, ns)
        assert np.isfinite(got).all()
        # q = 2h rounded to float32 moves h by u·h: the lobe moves by ns·u·h·f <= u/e·... < 1e-6 here
        assert np.abs(got - exact).max() <= pow_specular_error(ns) + 1e-6, ns
        assert glsl_specular_pow(np.array([1.0, 2.0]), ns).tolist() == ([1.0, 1.0] if ns == 0 else [0.0, 0.0])


def glsl_specular_pow(h, ns):
    """NumPy float32 transcription of lm_specular's pow form (glsl/specular.glsl), from h."""
    q = np.float32(2) * np.asarray(h, np.float32)
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        f = np.power(np.maximum(np.float32(1) - np.float32(0.5) * q, np.float32(1e-30)), np.float32(ns))
    return np.where(q < 2.0, f, 1.0 if ns == 0 else 0.0).astype(np.float32)


def glsl_specular_dot(v, r, ns):
    """NumPy float32 transcription of lm_specular's dot form (glsl/specular.glsl), from float32 V and R."""
    c = (v[:, 0] * r[:, 0] + v[:, 1] * r[:, 1]) + v[:, 2] * r[:, 2]  # float32 throughout
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        f = np.power(np.maximum(c, np.float32(1e-30)), np.float32(ns))
    return np.where(c > 0, f, 1.0 if ns == 0 else 0.0).astype(np.float32)


def glsl_of(key):
    """The fragment code of a key (every replacement), as assembled."""
    return "\n".join(r.code for r in assemble(key)["replacements"] if r.stage == "fragment")


def glsl_specular(h, ns):
    """NumPy float32 transcription of lm_specular's precise form (glsl/specular.glsl), from h."""
    h = np.float32(h)
    q = np.float32(2) * h
    series = -q * (np.float32(0.72134752) + q * (np.float32(0.18033688) + q * np.float32(0.060112293)))
    with np.errstate(divide="ignore", invalid="ignore"):
        l2 = np.where(q < 0.0625, series, np.log2(np.maximum(np.float32(1) - np.float32(0.5) * q, np.float32(1e-30))))
        f = np.exp2(np.float32(ns) * l2)
    return np.where(q < 2.0, f, 1.0 if ns == 0 else 0.0).astype(np.float32)


class TestSpecularFormula:
    """The GLSL specular factor, transcribed to NumPy float32, against exact float64 (1-h)^ns."""

    @pytest.mark.parametrize("ns", [0.0, 1e-3, 1.0, 20.0, 128.0, 1e3, 1e4, 1e6])
    def test_accuracy(self, ns):
        h = np.concatenate([np.geomspace(1e-12, 1, 4000, endpoint=False), np.linspace(0, 1.5, 3001)])
        with np.errstate(invalid="ignore", divide="ignore"):
            exact = np.where(h < 1, np.exp(ns * np.log1p(-np.minimum(h, 1))), 1.0 if ns == 0 else 0.0)
        got = glsl_specular(h, ns)
        assert np.isfinite(got).all()
        err = np.abs(got - exact)
        # float32: the factor's error is bounded by ~(1 + sqrt(ns))·eps, plus the series' truncation
        # (< ns·h^4/4·1.44 where q < 1/16) and log2's rounding (ns·1e-7 where 1 - h is used); the
        # factor itself is below 1e-9 wherever ns·h > 21, so the error is capped by it too
        assert err.max() < 1e-4, (ns, err.max(), h[err.argmax()])

    def test_zero_pow_zero(self):
        assert glsl_specular(np.array([0.0, 0.5, 1.0, 2.0]), 0.0).tolist() == [1.0, 1.0, 1.0, 1.0]
        assert glsl_specular(np.array([1.0, 2.0]), 5.0).tolist() == [0.0, 0.0]


def test_assembly_is_made_once_per_key_and_handed_out_as_copies():
    """The second assembly of a key is the first one's code, and changing what a caller got changes
    nothing for the next caller."""
    import importlib

    assembly = importlib.import_module("lightmodel.shaders.assemble")  # the module (the package exports the function)

    key = variant_key(lm.Material(specular=0.5), [lm.PointLight((0, 0, 3))], "phong")
    assembly._assembled.cache_clear()
    first = assembly.assemble(key)
    first["replacements"].clear()
    first["uniforms"]["fragment"].clear()
    second = assembly.assemble(key)
    assert assembly._assembled.cache_info().hits == 1
    assert second["replacements"] and second["uniforms"]["fragment"]
    assembly._assembled.cache_clear()
    assert assembly.assemble(key) == second  # made again from the templates: the same code
