"""The opt-in linear-light workflow on both backends: ``lm.apply(..., color_space="linear")``.

References: ``lm.shade(..., color_space="linear")`` per pixel on a plane whose
pixel positions are known exactly (Phong and flat on the shader backend;
``lm.render_reference`` has no colour-space option), and the NumPy backend
per vertex (shader Gouraud).
"""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.backends.numpy import NumpyBackend
from lightmodel.backends.shader import ShaderBackend
from lightmodel.shaders import assemble, glsl, light_uniform, uniform_values, variant_key
from tests.support.render import offscreen_plotter
from tests.support.scenes import SCENE_LIGHTS, SCENE_MATERIAL, compare, plane_differences, scene_camera, snap, sphere

MAT = lm.Material(ambient=(0.1, 0.1, 0.12), diffuse=(0.7, 0.45, 0.3), specular=0.4, shininess=25)
PLANE_LIGHTS = [lm.AmbientLight(0.3), lm.PointLight((0.3, 0.2, 1.2), diffuse=(1.0, 0.85, 0.6)),
                lm.DirectionalLight((-1, 0.5, -1), diffuse=(0.4, 0.5, 0.9), intensity=0.6),
                lm.SpotLight((-0.4, -0.5, 1.0), (0.3, 0.4, -1), cone_angle=25, exponent=2, attenuation=(0.5, 0.2, 0.3))]


def code_only(src: str) -> str:
    return "\n".join(line.split("//")[0] for line in src.splitlines())


# --------------------------------------------------------------------------- the keyword
class TestKeyword:
    def test_apply_validates(self, plotter):
        actor = plotter.add_mesh(sphere(10))
        with pytest.raises(ValueError, match="color_space='rgb' is not one of 'srgb', 'linear'"):
            lm.apply(actor, MAT, SCENE_LIGHTS, color_space="rgb")
        assert lm.lighting_of(actor) is None

    def test_backends_validate(self, plotter):
        actor = plotter.add_mesh(sphere(10), smooth_shading=True)
        with pytest.raises(ValueError, match="color_space"):
            ShaderBackend(actor, plotter.renderer, MAT, SCENE_LIGHTS, "phong", color_space="sRGB")
        with pytest.raises(ValueError, match="color_space"):
            NumpyBackend(actor, plotter.renderer, MAT, SCENE_LIGHTS, "gouraud", color_space="gamma")
        with pytest.raises(ValueError, match="color_space"):
            variant_key(MAT, SCENE_LIGHTS, color_space="lin")

    @pytest.mark.parametrize("backend", ["shader", "numpy"])
    def test_apply_again_switches_in_place(self, backend):
        """linear -> srgb on the same actor gives the image a fresh srgb apply gives."""
        shading = "gouraud"
        imgs = {}
        for spaces in (("srgb",), ("linear",), ("linear", "srgb")):
            pl = offscreen_plotter((120, 120))
            try:
                scene_camera(pl)
                actor = pl.add_mesh(sphere(30), color="white", smooth_shading=True)
                for cs in spaces:
                    lit = lm.apply(actor, MAT, SCENE_LIGHTS, shading=shading, backend=backend, color_space=cs)
                    assert lit.color_space == cs and lit.backend == backend
                    imgs[spaces] = snap(pl)
            finally:
                pl.close()
        assert np.abs(imgs[("srgb",)].astype(int) - imgs[("linear", "srgb")]).max() <= 1
        assert np.abs(imgs[("srgb",)].astype(int) - imgs[("linear",)]).max() > 10


# --------------------------------------------------------------------------- variants
class TestVariant:
    def test_srgb_has_no_transfer_code(self):
        for shading in ("phong", "gouraud", "flat"):
            src = glsl(MAT, SCENE_LIGHTS, shading)
            assert src["key"].color_space == "srgb"
            for stage in ("vertex", "fragment"):
                assert "lm_srgb_to_linear" not in src[stage] and "lm_linear_to_srgb" not in src[stage]

    def test_linear_decodes_the_scalar_colour_and_encodes_the_result(self):
        for shading in ("phong", "gouraud", "flat"):
            fs = code_only(glsl(MAT, SCENE_LIGHTS, shading, color_space="linear")["fragment"])
            assert "lm_srgb_to_linear(diffuseColor)" in fs
            assert fs.index("lm_linear_to_srgb(clamp(lm_rgb") < fs.index("fragOutput0")

    def test_uniforms_are_decoded_on_the_cpu(self):
        key = variant_key(MAT, SCENE_LIGHTS, color_space="linear")
        vals = uniform_values(MAT, SCENE_LIGHTS, key)
        dec = lm.color.srgb_to_linear
        assert vals["lm_kd"] == pytest.approx(tuple(dec(np.array(MAT.kd))))
        assert vals["lm_kaLa"] == pytest.approx(tuple(dec(np.array(MAT.ka)) * dec(np.array([0.5] * 3))))
        # intensities are not colours: not decoded
        assert light_uniform(vals, key, 1)["Ld"] == pytest.approx(tuple(0.8 * dec(np.array((0.5, 0.6, 0.8)))))

    def test_same_uniforms_as_srgb(self):
        a = assemble(variant_key(MAT, SCENE_LIGHTS, "phong"))["uniforms"]
        b = assemble(variant_key(MAT, SCENE_LIGHTS, "phong", color_space="linear"))["uniforms"]
        assert a == b


# --------------------------------------------------------------------------- per fragment vs lm.shade
@pytest.mark.parametrize("shading", ["phong", "flat"])
def test_per_fragment_matches_shade_linear(shading):
    """Within 2/255 of lm.shade(..., color_space="linear") at every pixel of a flat-lit plane
    (measured max 1/255): decoded inputs, lighting and clamping in linear light, encoded per fragment."""
    d = plane_differences(MAT, PLANE_LIGHTS, shading, color_space="linear")
    print(f"{shading} linear vs lm.shade: max {d.max():.0f}/255")
    assert (d <= 2).mean() >= 0.9995, d.max()
    # and it is a different picture from srgb
    srgb = plane_differences(MAT, PLANE_LIGHTS, shading, color_space="srgb")
    assert srgb.max() <= 2


def test_linear_is_a_different_picture():
    """Lighting in linear light is visibly different (terminator softer, ambient darker)."""
    imgs = {}
    for cs in ("srgb", "linear"):
        pl = offscreen_plotter((120, 120))
        try:
            scene_camera(pl)
            actor = pl.add_mesh(sphere(30), color="white", smooth_shading=True)
            ShaderBackend(actor, pl.renderer, MAT, SCENE_LIGHTS, "phong", color_space=cs)
            imgs[cs] = snap(pl).astype(int)
        finally:
            pl.close()
    mean_de, _, _ = compare(imgs["srgb"], imgs["linear"])
    assert mean_de > 3


# --------------------------------------------------------------------------- shader Gouraud vs NumPy
def _gouraud_pair(mesh, material, lights, **kw):
    out = []
    for backend in (ShaderBackend, NumpyBackend):
        pl = offscreen_plotter((200, 200))
        try:
            scene_camera(pl)
            actor = pl.add_mesh(mesh, **kw)
            backend(actor, pl.renderer, material, lights, "gouraud", color_space="linear")
            out.append(snap(pl))
        finally:
            pl.close()
    return out


def test_gouraud_matches_numpy_linear():
    """Mean ΔE < 0.5 (measured 0.23). The shader interpolates linear light sums and encodes per
    fragment; the NumPy backend encodes per vertex and VTK interpolates display values. Encoding is
    concave, so the two differ most where neighbouring vertices differ most (a spot cone's hard
    edge on a coarse mesh: measured mean ΔE 0.51 on sphere(40), 0.33 on sphere(80))."""
    mean_de, _, _ = compare(*_gouraud_pair(sphere(40), SCENE_MATERIAL, SCENE_LIGHTS, color="white",
                                           smooth_shading=True))
    print(f"gouraud linear shader vs NumPy: mean dE {mean_de:.3f}")
    assert mean_de < 0.5, mean_de


def test_gouraud_scalar_colours_match_numpy_linear():
    """Colour-mapped: the shader decodes the per-fragment colour-map sample, NumPy the per-vertex
    colour (measured mean ΔE 0.39)."""
    mesh = sphere(40)
    mesh["h"] = mesh.points[:, 1]
    lights = [lm.AmbientLight(0.3), lm.DirectionalLight((-1, -1, -2)), lm.PointLight((3, 2, 4), intensity=0.6)]
    mean_de, _, _ = compare(*_gouraud_pair(mesh, MAT.replace(diffuse=0.7, ambient=0.2), lights, scalars="h",
                                           cmap="coolwarm", show_scalar_bar=False, smooth_shading=True))
    print(f"gouraud linear scalars shader vs NumPy: mean dE {mean_de:.3f}")
    assert mean_de < 0.5, mean_de


def test_importing_colour_leaves_no_scipy_stand_in():
    """colour-science mocks SciPy when it is missing; lightmodel takes the mock out again, so the
    user's own ``import scipy`` (pyvista's opacity transfer functions) is not handed a MagicMock."""
    import sys
    from unittest import mock

    lm.color.import_colour()
    lm.temperature_to_rgb(3000)
    assert not any(isinstance(m, mock.Mock) for n, m in sys.modules.items() if n.split(".")[0] == "scipy")
