"""Blinn's lobe on the shader backend: Phong, flat and Gouraud shading against the NumPy model.

Rendered offscreen through VTK's EGL path (Mesa llvmpipe in CI); under ``CI=true`` a missing
OpenGL context fails, never skips (tests/conftest.py). The references are ``lm.shade`` at each
pixel of a plane whose pixel positions are known exactly (Phong and flat), and the NumPy
backend (Gouraud), as the engine-agreement tests of Phong's lobe do (tests/backends/test_shader.py).
"""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.backends.numpy import NumpyBackend
from lightmodel.backends.shader import ShaderBackend
from lightmodel.shaders import defines, glsl, variant_key
from tests.support.render import offscreen_plotter
from tests.support.scenes import SCENE_LIGHTS, compare, pixel_points, plane_scene, scene_camera, snap, sphere

SIZE = (200, 200)
BLINN = lm.Material(ambient=0.1, diffuse=0.4, specular=0.8, shininess=60, specular_model="blinn")
LIGHTS = [lm.AmbientLight(0.5), lm.PointLight((0.3, 0.2, 1.5)),
          lm.DirectionalLight((0.4, -0.2, -1), diffuse=(0.6, 0.5, 0.4))]


def test_the_key_and_the_define():
    phong, blinn = variant_key(BLINN.replace(specular_model="phong"), LIGHTS), variant_key(BLINN, LIGHTS)
    assert phong != blinn and blinn.specular_model == "blinn"
    assert "LM_BLINN" in defines(blinn) and "LM_BLINN" not in defines(phong)
    # no specular term, no lobe: the same program for both
    assert variant_key(BLINN.replace(specular=0), LIGHTS) == variant_key(
        BLINN.replace(specular=0, specular_model="phong"), LIGHTS)
    src = glsl(BLINN, LIGHTS)["fragment"]
    assert "lm_normalize(L + V)" in src and "2.0 * NdotL * N - L" not in src
    assert "2.0 * NdotL * N - L" in glsl(BLINN.replace(specular_model="phong"), LIGHTS)["fragment"]


@pytest.mark.parametrize("shading", ["phong", "flat"])
def test_per_pixel_matches_shade(shading):
    """Per fragment (Phong) and per face (flat: the plane's face normal is its normal): within
    2/255 of ``lm.shade`` at each pixel centre, the tolerance of the extreme-case tests of
    test_shader.py (8-bit rounding, float32 positions and llvmpipe's pow)."""
    pl = offscreen_plotter(SIZE)
    try:
        actor = pl.add_mesh(plane_scene(), color="white")
        pl.camera_position = [(0, 0, 3), (0, 0, 0), (0, 1, 0)]
        pl.camera.view_angle = 40
        ShaderBackend(actor, pl.renderer, BLINN, LIGHTS, shading)
        img = snap(pl)
        P, eye = pixel_points(pl, img.shape[:2])
    finally:
        pl.close()
    inside = (np.abs(P[..., 0]) < 1.2 - 0.04) & (np.abs(P[..., 1]) < 1.2 - 0.04)
    normals = np.broadcast_to([0.0, 0.0, 1.0], P.shape)[inside]
    ref = np.round(lm.shade(P[inside], normals, BLINN, LIGHTS, eye=eye) * 255)
    diff = np.abs(img[inside].astype(float) - ref).max(axis=-1)
    assert diff.max() <= 2, diff.max()
    # and the highlight is Blinn's: Phong's differs by far more
    phong = np.round(lm.shade(P[inside], normals, BLINN.replace(specular_model="phong"), LIGHTS, eye=eye) * 255)
    assert np.abs(img[inside].astype(float) - phong).max() > 20


def test_gouraud_matches_the_numpy_backend():
    """Per-vertex Blinn, interpolated: the NumPy backend's Gouraud image (mean ΔE < 0.5, as Phong's
    lobe in test_shader.py), both sides lit as the model lights them."""
    mesh = sphere(40)
    images = []
    for backend in (ShaderBackend, NumpyBackend):
        pl = offscreen_plotter(SIZE)
        try:
            scene_camera(pl)
            actor = pl.add_mesh(mesh, color="white")
            backend(actor, pl.renderer, BLINN.replace(shininess=20), SCENE_LIGHTS, "gouraud")
            images.append(snap(pl))
        finally:
            pl.close()
    mean_de, _, _ = compare(*images)
    assert mean_de < 0.5, mean_de
