"""lm.HemisphereLight on the shader backend: Phong, flat and Gouraud against the NumPy model.

Rendered offscreen through VTK's EGL path (Mesa llvmpipe in CI); under ``CI=true`` a missing
OpenGL context fails, never skips (tests/conftest.py). References as in the engine-agreement
tests of tests/backends/test_shader.py: ``lm.shade`` at each pixel of a plane whose pixel
positions are known exactly (Phong, flat), and the NumPy backend on a sphere (Gouraud, flat).
"""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.backends.numpy import NumpyBackend
from lightmodel.backends.shader import ShaderBackend
from lightmodel.shaders import assemble, uniform_values, variant_key
from tests.support.render import offscreen_plotter
from tests.support.scenes import compare, pixel_points, plane_scene, scene_camera, snap, sphere

SIZE = (200, 200)
HEMI = lm.HemisphereLight(sky=(0.3, 0.6, 1.0), ground=(0.5, 0.3, 0.1), up=(0.6, 0.3, 0.8), intensity=0.9)
MAT = lm.Material(ambient=0.8, diffuse=0.4, specular=0.3, shininess=20)


def test_the_variant():
    key = variant_key(MAT, [HEMI])
    assert key.hemispheres == 1 and key.ambient and key.lights == ()
    a = assemble(key)
    assert a["uniforms"]["fragment"]["lm_hemi"] == "mat4[1]" and "lm_ka" in a["uniforms"]["fragment"]
    v = uniform_values(MAT, [HEMI], key)
    np.testing.assert_allclose(v["lm_hemi"][0, 1, :3], np.array(HEMI.sky) * 0.9)
    np.testing.assert_allclose(v["lm_hemi"][0, 2, :3], np.array(HEMI.ground) * 0.9)
    # Gouraud lights per vertex even with no diffuse or specular light: both sides' sums
    g = assemble(variant_key(MAT, [HEMI], "gouraud"))
    vertex = "\n".join(r.code for r in g["replacements"] if r.stage == "vertex")
    assert "lm_hemi" in g["uniforms"]["vertex"] and "#define lm_parallel 0" in vertex


@pytest.mark.parametrize("shading", ["phong", "flat"])
def test_per_pixel_matches_shade(shading):
    """Within 2/255 of ``lm.shade`` at each pixel centre (the tolerance of test_shader.py's
    extreme cases), with a point light beside the hemisphere light."""
    lights = [HEMI, lm.PointLight((0.3, 0.2, 1.5), diffuse=0.6)]
    pl = offscreen_plotter(SIZE)
    try:
        actor = pl.add_mesh(plane_scene(), color="white")
        pl.camera_position = [(0, 0, 3), (0, 0, 0), (0, 1, 0)]
        pl.camera.view_angle = 40
        ShaderBackend(actor, pl.renderer, MAT, lights, shading)
        img = snap(pl)
        P, eye = pixel_points(pl, img.shape[:2])
    finally:
        pl.close()
    inside = (np.abs(P[..., 0]) < 1.2 - 0.04) & (np.abs(P[..., 1]) < 1.2 - 0.04)
    normals = np.broadcast_to([0.0, 0.0, 1.0], P.shape)[inside]
    ref = np.round(lm.shade(P[inside], normals, MAT, lights, eye=eye) * 255)
    diff = np.abs(img[inside].astype(float) - ref).max(axis=-1)
    assert diff.max() <= 2, diff.max()
    # the hemisphere term is there: without it the image is darker by ka·La(N)
    without = np.round(lm.shade(P[inside], normals, MAT, lights[1:], eye=eye) * 255)
    assert (img[inside].astype(float) - without).min() > 40


def _images(mesh, material, lights, shading):
    out = []
    for backend in (ShaderBackend, NumpyBackend):
        pl = offscreen_plotter(SIZE)
        try:
            scene_camera(pl)
            actor = pl.add_mesh(mesh, color="white")
            backend(actor, pl.renderer, material, lights, shading)
            out.append(snap(pl))
        finally:
            pl.close()
    return out


def test_gouraud_hemisphere_alone_matches_the_numpy_backend():
    """Per vertex, interpolated, with no other light (the variant has no diffuse or specular
    term): the NumPy backend's Gouraud image, mean ΔE < 0.5 (as Phong's lobe in test_shader.py)."""
    a, b = _images(sphere(40), MAT, [HEMI], "gouraud")
    mean_de, _, _ = compare(a, b)
    assert mean_de < 0.5, mean_de
    assert np.ptp(a.reshape(-1, 3), axis=0).max() > 60  # the sphere shades from sky to ground


def test_flat_matches_the_numpy_backend():
    """Per face, with a directional diffuse light and no specular: the face's normal decides both
    terms, exactly as the NumPy backend's flat shading (mean ΔE < 0.5)."""
    lights = [HEMI, lm.DirectionalLight((-1, -1, -2), diffuse=0.5)]
    a, b = _images(sphere(24), MAT.replace(specular=0), lights, "flat")
    mean_de, _, _ = compare(a, b)
    assert mean_de < 0.5, mean_de
