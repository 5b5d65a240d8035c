"""Scene scale invariance: the same scene scaled by s (mesh, lights and camera) is the same image.

Every shading mode of both backends, at scene scales from 1e-12 to 1e12, against the scale-1 image:
mean CIEDE2000 below 0.5 and no pixel more than 2/255 off (pixels both images cover, silhouettes
left out). The model is scale-free (unit vectors only) and so must its evaluations be: no
underflowing derivative, squared length or normal matrix at either end.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from lightmodel.metrics import covered_mask, delta_e_image, erode, summarize
from tests.support.render import offscreen_plotter

SCALES = [1e-12, 1e-9, 1e-6, 1e6, 1e9, 1e12]
MODES = [("shader", "vtk"), ("shader", "phong"), ("shader", "gouraud"), ("shader", "flat"),
         ("numpy", "gouraud"), ("numpy", "flat")]


def _image(scale, backend, shading):
    pl = offscreen_plotter((96, 96))
    try:
        pl.background_color = "black"
        mesh = pv.Sphere(theta_resolution=20, phi_resolution=20).rotate_y(17).scale(scale)
        actor = pl.add_mesh(mesh, smooth_shading=shading != "flat")
        pl.camera_position = [tuple(scale * np.array([0.4, 0.8, 3.0])), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
        pl.reset_camera_clipping_range()
        material = lm.Material(ambient=0.1, diffuse=0.7, specular=0.4, shininess=30)
        lights = [lm.AmbientLight(0.2), lm.PointLight(tuple(scale * np.array([1.5, 2.0, 3.0]))),
                  lm.DirectionalLight((-1.0, 0.5, -0.5), intensity=0.4)]
        lit = lm.apply(actor, material, lights, shading=shading, backend=backend)
        assert lit.backend == backend
        pl.ren_win.Render()
        return pl.screenshot(return_img=True)
    finally:
        pl.close()


_BASE: dict = {}


@pytest.mark.parametrize("scale", SCALES)
@pytest.mark.parametrize("backend,shading", MODES)
def test_a_scaled_scene_is_the_same_image(backend, shading, scale):
    key = (backend, shading)
    if key not in _BASE:
        _BASE[key] = _image(1.0, backend, shading)
    base, img = _BASE[key], _image(scale, backend, shading)
    mask = erode(covered_mask(base, img, background=np.zeros(3, np.uint8)), 1)
    assert mask.sum() > 500 and base[mask].std() > 10  # a lit sphere, not a flat disc
    de = summarize(delta_e_image(base, img), mask)
    diff = np.abs(base.astype(int) - img.astype(int)).max(axis=2)[mask]
    assert de["mean"] < 0.5 and diff.max() <= 2, (de, int(diff.max()))
