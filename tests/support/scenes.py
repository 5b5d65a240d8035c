"""Scenes, images and comparisons shared by the rendering tests of both backends.

``snap`` renders and reads back RGB; ``compare`` gives (mean ΔE2000, fraction of
covered pixels within 2/255, max |ΔRGB|); ``plane_scene``/``pixel_points`` are the
plane z = 0 whose world position under each pixel is known exactly, and
``plane_differences`` compares the shader there with ``lm.shade`` per pixel.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv  # noqa: E402 - a runtime dependency: never skip without it

import lightmodel as lm
from lightmodel.backends.shader import ShaderBackend
from lightmodel.metrics import covered_mask, delta_e_image, summarize
from tests.support.render import offscreen_plotter


def snap(pl) -> np.ndarray:
    """Render now and return the RGB image."""
    pl.render_window.Render()
    return np.asarray(pl.screenshot(return_img=True))[..., :3].copy()


def compare(a, b):
    """(mean ΔE2000, fraction of covered pixels with max |ΔRGB| <= 2/255, max |ΔRGB|)."""
    mask = covered_mask(a, b)
    assert mask.sum() > 500, "the object covers too few pixels"
    de = summarize(delta_e_image(a, b), mask)
    d = np.abs(a.astype(int) - b.astype(int)).max(axis=-1)
    return de["mean"], float((d[mask] <= 2).mean()), int(d[mask].max())


def sphere(res=60):
    return pv.Sphere(radius=1.0, theta_resolution=res, phi_resolution=res)


def scene_camera(pl):
    pl.camera_position = [(0.5, 0.8, 4.0), (0, 0, 0), (0, 1, 0)]
    pl.camera.view_angle = 30.0


SCENE_MATERIAL = lm.Material(ambient=(0.1, 0.1, 0.12), diffuse=(0.55, 0.4, 0.3), specular=0.3, shininess=20)
SCENE_LIGHTS = [lm.AmbientLight(0.5), lm.DirectionalLight((-1, -1, -2), diffuse=(1, 0.9, 0.8)),
                lm.PointLight((3, 2, 4), diffuse=(0.5, 0.6, 0.8), specular=(0.6, 0.6, 0.6), intensity=0.8)]


def plane_scene(normals_zero=False):
    """A 2x2 plane z = 0 seen by a perspective camera at (0, 0, 3): positions per pixel are exact."""
    plane = pv.Plane(center=(0, 0, 0), direction=(0, 0, 1), i_size=2.4, j_size=2.4, i_resolution=4, j_resolution=4)
    plane = plane.triangulate().compute_normals()
    if normals_zero:
        plane.point_data["Normals"] = np.zeros((plane.n_points, 3), dtype=np.float32)
    return plane


def pixel_points(pl, shape):
    """World points on z = 0 under each pixel centre (the ray through it)."""
    h, w = shape
    cam = pl.camera
    eye = np.array(cam.position)
    view_angle = np.radians(cam.view_angle)
    ys, xs = np.mgrid[0:h, 0:w]
    # image rows are top-down; normalised device coordinates of pixel centres
    ndc_x = (xs + 0.5) / w * 2 - 1
    ndc_y = 1 - (ys + 0.5) / h * 2
    t = np.tan(view_angle / 2)
    d = np.stack([ndc_x * t * w / h, ndc_y * t, -np.ones_like(ndc_x, dtype=float)], axis=-1)
    s = -eye[2] / d[..., 2]
    return eye + d * s[..., None], eye


def plane_differences(material, lights, shading, color_space="srgb"):
    """|ΔRGB| (in 1/255) between the shader on the plane z = 0 and lm.shade at each pixel centre."""
    pl = offscreen_plotter((200, 200))
    try:
        pl.camera_position = [(0, 0, 3), (0, 0, 0), (0, 1, 0)]
        pl.camera.view_angle = 30
        actor = pl.add_mesh(plane_scene(), color="white")
        ShaderBackend(actor, pl.renderer, material, lights, shading, color_space=color_space)
        img = snap(pl)
        P, eye = pixel_points(pl, img.shape[:2])
    finally:
        pl.close()
    inside = (np.abs(P[..., 0]) < 1.16) & (np.abs(P[..., 1]) < 1.16)
    normals = np.broadcast_to([0.0, 0.0, 1.0], P.shape)
    ref = lm.shade(P[inside], normals[inside], material, lights, eye=eye, color_space=color_space)
    assert np.isfinite(img).all()
    return np.abs(img[inside].astype(float) - np.round(ref * 255)).max(axis=-1)


def lit_points(rng, n=70_001):
    """Random points, normals and colours under one light of each kind (a spot with attenuation too).

    The default n is more than one chunk (``model.CHUNK``) and many kernel blocks, with a ragged last block.
    Returns ``(points, normals, colours, material, lights)``.
    """
    pts = rng.uniform(-1, 1, (n, 3))
    nrm = rng.normal(size=(n, 3))
    col = rng.uniform(0, 1, (n, 3))
    m = lm.Material(ambient=0.1, diffuse=0.6, specular=0.4, shininess=12)
    lights = [lm.AmbientLight(0.3), lm.PointLight((2, 2, 2)), lm.DirectionalLight((0, 1, -1), intensity=0.5),
              lm.SpotLight((0, 0, 4), (0, 0, -1), cone_angle=20, exponent=2, attenuation=(1, 0.1, 0.01))]
    return pts, nrm, col, m, lights
