"""The NumPy backend on points, lines, points drawn as spheres, lines drawn as tubes, and empty meshes.

Points and lines with normals are lit per point (Gouraud, as VTK lights them from their
normal: no back side). Without normals, points drawn as spheres and lines drawn as tubes are
lit per point with the normal VTK's impostor has at each one's middle (towards the eye, across
the line), again at every camera move; plain points and lines without normals (VTK draws them
unlit), and ``shading="flat"``, are refused with ``BackendUnavailable`` naming why, before
anything changes. An empty mesh is a
no-op that keeps its binding, and is lit once it has points.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from lightmodel.backends import BackendUnavailable
from tests.support.render import grab, offscreen_plotter

# ka + kd·(N·L) with N·L = 1 (the light shines straight down the normal), no specular: 0.1 + 0.6 = 0.7
MAT = lm.Material(ambient=0.1, diffuse=0.6, specular=0.0)
LIGHTS = [lm.AmbientLight(1.0), lm.DirectionalLight((0, 0, -1))]
EXPECTED = round(0.7 * 255)


def _points(normals=True):
    mesh = pv.PolyData(np.array([[0.0, 0.0, 0.0]]))
    if normals:
        mesh.point_data.active_normals = np.array([[0.0, 0.0, 1.0]])
    return mesh


def _line(normals=True):
    mesh = pv.Line((-1.0, 0.0, 0.0), (1.0, 0.0, 0.0), resolution=8)
    if normals:
        mesh.point_data.active_normals = np.tile([0.0, 0.0, 1.0], (mesh.n_points, 1))
    return mesh


KINDS = {
    "points": (_points, {"point_size": 24}),
    "points as spheres": (_points, {"point_size": 24, "render_points_as_spheres": True}),
    "lines": (_line, {"line_width": 24}),
    "lines as tubes": (_line, {"line_width": 24, "render_lines_as_tubes": True}),
}


def _plotter(kind, normals=True):
    make, kw = KINDS[kind]
    pl = offscreen_plotter((64, 64))
    actor = pl.add_mesh(make(normals), color="white", **kw)
    pl.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]
    return pl, actor


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("shading", ["vtk", "gouraud", "auto"])
def test_points_and_lines_with_normals_are_lit_per_point(kind, shading):
    """The centre pixel is ka + kd for a light down the normal, computed by hand (0.7 → 178/179)."""
    pl, actor = _plotter(kind)
    lit = lm.apply(actor, MAT, LIGHTS, shading=shading, backend="numpy")
    img = grab(pl)
    assert lit.backend == "numpy" and lit.implementation.shading == "gouraud"
    assert pl.renderer.GetActors().GetNumberOfItems() == 1  # no back side for points and lines
    centre = img[32, 32].astype(int)
    assert np.abs(centre - EXPECTED).max() <= 1, centre
    pl.close()


@pytest.mark.parametrize("kind", ["points as spheres", "lines as tubes"])
def test_spheres_and_tubes_without_normals_take_the_normal_at_their_middle(kind):
    """Eye on the axis: N = (0, 0, 1), 0.7; eye moved to (3, 0, 4): a sphere's N = (0.6, 0, 0.8), so
    0.1 + 0.6·0.8 = 0.58 → 148, a tube along x keeps N = (0, 0, 1) (0.7) - by hand."""
    pl, actor = _plotter(kind, normals=False)
    lit = lm.apply(actor, MAT, LIGHTS, backend="numpy")
    assert np.abs(grab(pl)[32, 32].astype(int) - EXPECTED).max() <= 1
    pl.camera_position = [(3, 0, 4), (0, 0, 0), (0, 1, 0)]
    moved = round((0.1 + 0.6 * 0.8) * 255) if kind == "points as spheres" else EXPECTED
    assert np.abs(grab(pl)[32, 32].astype(int) - moved).max() <= 1
    assert lit.backend == "numpy"
    pl.close()


@pytest.mark.parametrize("kind", ["points", "lines"])
def test_without_normals_it_refuses_naming_why_and_changes_nothing(kind):
    pl, actor = _plotter(kind, normals=False)
    before = grab(pl)
    mapper, prop = actor.GetMapper(), actor.GetProperty()
    with pytest.raises(BackendUnavailable, match="no point normals"):
        lm.apply(actor, MAT, LIGHTS, backend="numpy")
    assert lm.lighting_of(actor) is None and actor.GetMapper() is mapper and actor.GetProperty() is prop
    assert np.array_equal(grab(pl), before)
    assert lm.apply(actor).backend == "shader"  # the default draws them as VTK does
    pl.close()


@pytest.mark.parametrize("kind", list(KINDS))
def test_flat_on_points_and_lines_refuses_naming_the_cells(kind):
    pl, actor = _plotter(kind)
    with pytest.raises(BackendUnavailable, match=r"shading='flat' lights per face.*use shading='gouraud'"):
        lm.apply(actor, MAT, LIGHTS, shading="flat", backend="numpy")
    assert lm.lighting_of(actor) is None
    pl.close()


def test_a_flat_property_on_points_is_lit_per_point():
    """shading='vtk' with pyvista's default flat interpolation: per face on faces, per point here."""
    pl, actor = _plotter("points")
    assert actor.prop.interpolation.name == "FLAT"
    assert lm.apply(actor, MAT, LIGHTS, backend="numpy").implementation.shading == "gouraud"
    pl.close()


@pytest.mark.parametrize("backend", ["numpy", "shader"])
def test_an_empty_mesh_is_a_no_op_that_keeps_its_binding(backend):
    pl = offscreen_plotter((64, 64))
    mesh = pv.PolyData()
    actor = pv.Actor(mapper=pv.DataSetMapper(mesh))
    pl.add_actor(actor)
    pl.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # (the shader backend says it computes normals on an internal copy, which follows the mesh)
        warnings.filterwarnings("ignore", "lightmodel: shading='gouraud' interpolates point normals")
        lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend=backend)
        empty = grab(pl)
    assert lm.lighting_of(actor) is lit and lit.backend == backend
    assert (empty == empty[0, 0]).all()  # nothing drawn
    mesh.copy_from(pv.Plane(i_resolution=2, j_resolution=2))  # and it lights what comes later
    img = grab(pl)
    assert lm.lighting_of(actor) is lit
    assert np.abs(img[32, 32].astype(int) - EXPECTED).max() <= 1
    pl.close()


@pytest.mark.parametrize("kind", list(KINDS) + ["empty"])
def test_never_an_attribute_error(kind):
    """Every kind, with and without normals, every shading: lit, or refused with a reason and nothing bound."""
    pl = offscreen_plotter((32, 32))
    outcomes = set()
    for normals in (True, False):
        for shading in ("vtk", "gouraud", "flat", "phong", "auto"):
            if kind == "empty":
                actor = pl.add_actor(pv.Actor(mapper=pv.DataSetMapper(pv.PolyData())))[0]
            else:
                make, kw = KINDS[kind]
                actor = pl.add_mesh(make(normals), **kw)
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    lit = lm.apply(actor, backend="numpy", shading=shading)
                grab(pl)
                assert lit.backend == "numpy"
                outcomes.add("lit")
            except (BackendUnavailable, ValueError) as exc:
                assert str(exc) and lm.lighting_of(actor) is None
                outcomes.add(type(exc).__name__)
            pl.remove_actor(actor)
    assert "lit" in outcomes
    pl.close()
