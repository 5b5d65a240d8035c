"""Drop-in, later: every VTK state of the drop-in table changed after ``lm.apply`` is followed at the next render.

For each change, two fresh plotters: one applies, renders, then makes the change; the
other makes the change, then applies. Their next frames must be identical, pixel for
pixel (and differ from the frame before the change, so the change is visible).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter


def _open_shell() -> pv.PolyData:
    """A bowl: half a sphere, seen from above, its inside (back faces) in view."""
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24).clip("z")
    mesh["z"] = mesh.points[:, 2]
    return mesh


def _backface_changed(pl, actor):
    actor.backface_prop.color = "green"
    actor.backface_prop.specular = 1.0
    actor.backface_prop.specular_power = 10


def _no_scalars(pl, actor):
    actor.mapper.SetScalarVisibility(False)  # VTK ignores the backface property where scalars are shown


def _add_light(pl, actor):
    light = pv.Light(position=(-2, 1, 1), color="red", intensity=0.6, positional=True, cone_angle=120)
    pl.add_light(light)


def _lone_headlight(pl, actor):
    pl.remove_all_lights()
    pl.add_light(pv.Light(light_type="headlight"))


def _lights_off(pl, actor):
    for light in pl.renderer.lights:
        light.switch_off()


def _points_as_spheres(pl, actor):
    actor.prop.style = "points"
    actor.prop.render_points_as_spheres = True
    actor.prop.point_size = 7


def _lines_as_tubes(pl, actor):
    actor.prop.style = "wireframe"
    actor.prop.render_lines_as_tubes = True
    actor.prop.line_width = 5


#: name -> (prepare before the plotter's first frame, the change made after or before apply)
CHANGES = {
    "backface property created": (_no_scalars, _backface_changed),
    "backface property changed": (lambda pl, a: (_no_scalars(pl, a), setattr(a.backface_prop, "color", "blue")),
                                  _backface_changed),
    "specular": (None, lambda pl, a: setattr(a.prop, "specular", 0.8)),
    "colour": (None, lambda pl, a: setattr(a.prop, "color", "tab:red")),
    "flat to phong": (None, lambda pl, a: setattr(a.prop, "interpolation", "phong")),
    "phong to flat": (lambda pl, a: setattr(a.prop, "interpolation", "phong"),
                      lambda pl, a: setattr(a.prop, "interpolation", "flat")),
    "lighting off": (None, lambda pl, a: setattr(a.prop, "lighting", False)),
    "lights switched off": (None, _lights_off),
    "light added": (None, _add_light),
    "scalars shown": (lambda pl, a: a.mapper.SetScalarVisibility(False), lambda pl, a: a.mapper.SetScalarVisibility(True)),
    "wireframe": (None, lambda pl, a: setattr(a.prop, "style", "wireframe")),
    "points": (None, lambda pl, a: (setattr(a.prop, "style", "points"), setattr(a.prop, "point_size", 5))),
    "points as spheres": (None, _points_as_spheres),
    "a lone headlight": (None, _lone_headlight),
    "lines as tubes": (None, _lines_as_tubes),
    "edges shown": (None, lambda pl, a: setattr(a.prop, "show_edges", True)),
    "shadows": (None, lambda pl, a: pl.enable_shadows()),
    "mirrored": (None, lambda pl, a: setattr(a, "scale", (-1, 1, 1))),
    "PBR on": (None, lambda pl, a: setattr(a.prop, "interpolation", "pbr")),
    "PBR off": (lambda pl, a: setattr(a.prop, "interpolation", "pbr"),
                lambda pl, a: setattr(a.prop, "interpolation", "phong")),
}


def _plotter(prepare):
    pl = offscreen_plotter((96, 96))
    actor = pl.add_mesh(_open_shell(), scalars="z", cmap="viridis", show_scalar_bar=False, specular=0.4,
                        specular_power=20, smooth_shading=False)
    pl.camera_position = [(0, -1.2, 1.6), (0, 0, -0.1), (0, 0, 1)]
    if prepare is not None:
        prepare(pl, actor)
    return pl, actor


@pytest.mark.parametrize("name", list(CHANGES))
def test_a_change_after_apply_draws_as_applying_after_the_change(name):
    prepare, change = CHANGES[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # PBR: "drawn by VTK's own lighting"
        pl, actor = _plotter(prepare)
        lit = lm.apply(actor)
        before = grab(pl)
        change(pl, actor)
        later = grab(pl)
        backend_later = lit.backend
        pl.close()

        pl, actor = _plotter(prepare)
        change(pl, actor)
        lit = lm.apply(actor)
        first = grab(pl)
        backend_first = lit.backend
        pl.close()
    assert backend_later == backend_first
    assert not np.array_equal(later, before), "the change shows"
    assert np.array_equal(later, first)


def test_pbr_switched_on_under_the_numpy_backend_is_left_to_vtk():
    """The NumPy backend draws through an internal property; the user's tells that it became PBR."""
    pl, actor = _plotter(None)
    vtk_pl, vtk_actor = _plotter(None)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lit = lm.apply(actor, backend="numpy")
        grab(pl)
        actor.prop.interpolation = "pbr"
        img = grab(pl)
    vtk_actor.prop.interpolation = "pbr"
    assert lit.backend == "vtk" and actor.GetProperty() is lit.user_property
    assert np.array_equal(img, grab(vtk_pl))
    pl.close()
    vtk_pl.close()
