"""The view a variant is compiled for (the key's ``parallel`` and ``mirror``), followed at the next render.

V's choice between the view axis and the direction to the eye, and the mirror test of
``gl_FrontFacing``, are ``#define``s of the variant (they cost 1-2 % of a drop-in frame as
uniforms). Switching the projection or mirroring the actor after ``lm.apply`` must give, at the
next render, exactly the picture a fresh ``lm.apply`` in that state draws.
"""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm
from tests.support.render import offscreen_plotter
from tests.support.scenes import SCENE_LIGHTS, SCENE_MATERIAL, scene_camera, snap, sphere

SIZE = (160, 160)


def _draw(shading, parallel, mirror, change_after):
    pl = offscreen_plotter(SIZE)
    try:
        scene_camera(pl)
        actor = pl.add_mesh(sphere(30).clip((1, 1, 1)), color="white", smooth_shading=True)
        if not change_after:
            pl.camera.parallel_projection = parallel
            actor.scale = (-1.0, 1.0, 1.0) if mirror else (1.0, 1.0, 1.0)
        lit = lm.apply(actor, None if shading == "vtk" else SCENE_MATERIAL, None if shading == "vtk" else SCENE_LIGHTS,
                       shading=shading)
        snap(pl)
        if change_after:
            pl.camera.parallel_projection = parallel
            actor.scale = (-1.0, 1.0, 1.0) if mirror else (1.0, 1.0, 1.0)
        img = snap(pl)
        key = lit.implementation.key
        assert (key.parallel, key.mirror) == (parallel, mirror)
        return img
    finally:
        pl.close()


@pytest.mark.parametrize("shading, parallel, mirror", [
    ("vtk", True, True), ("phong", True, True), ("gouraud", True, True), ("flat", True, True),
    ("vtk", True, False), ("vtk", False, True), ("gouraud", False, True)])
def test_a_change_after_apply_draws_what_a_fresh_apply_draws(shading, parallel, mirror):
    after = _draw(shading, parallel, mirror, change_after=True)
    fresh = _draw(shading, parallel, mirror, change_after=False)
    assert (fresh.max(axis=-1) > 0).sum() > 1000
    assert np.array_equal(after, fresh), int(np.abs(after.astype(int) - fresh).max())


def test_the_change_shows():
    """The check above can fail: the perspective, unmirrored picture is another one."""
    plain = _draw("phong", False, False, change_after=True)
    changed = _draw("phong", True, True, change_after=True)
    assert np.abs(plain.astype(int) - changed).max() > 20
