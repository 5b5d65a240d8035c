"""Gouraud's two fragment paths: the intensity summed per vertex, or the light sums times c.

Where VTK's colour is the property's alone (no scalars, colour texture or cell colours, and no
backface property recolouring the back) the colour c is 1 on every fragment, and Gouraud's
fragment stage reads the intensity summed per vertex with c = 1 (``LM_UNIFORM_C``, without
``LM_BACK_C``); elsewhere it reads the light sums and multiplies the colour in per fragment. The
ladder is linear in the sums, so both paths draw the same picture where c = 1: tested here on
scenes that reach each path with c = 1 (white scalars, a white backface property), on both sides
of an open bowl, with and without VTK's geometry shader (surface edges). Which path a scene takes
is read from the compiled source.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
import vtk

import lightmodel as lm
from lightmodel.metrics import covered_mask
from tests.support.render import grab, offscreen_plotter

MATERIAL = lm.Material(ambient=0.15, diffuse=0.65, specular=0.5, shininess=20)
LIGHTS = [lm.AmbientLight(0.5), lm.DirectionalLight((-0.4, -0.6, -1.0)),
          lm.PointLight((2.0, 1.0, 1.5), diffuse=(0.4, 0.5, 0.9), specular=(0.4, 0.5, 0.9))]


def _bowl() -> pv.PolyData:
    """A hemisphere open towards the camera: outer (front) and inner (back) faces both in view."""
    return pv.Sphere(theta_resolution=24, phi_resolution=24).clip(normal=(0, 0, 1), invert=True)


#: the camera looking into the bowl (mostly its inner faces: back faces) or at it from outside (front)
EYES = {"inside": (0.6, 1.2, 3.2), "outside": (0.6, 1.2, -3.2)}


def _draw(how: str, *, edges: bool = False, shading: str = "gouraud", eye: str = "inside") -> tuple[np.ndarray, str]:
    """The bowl lit by lightmodel (Gouraud by default), coloured ``how``; (image, compiled fragment
    source)."""
    mesh = _bowl()
    pl = offscreen_plotter((120, 120))
    pl.set_background("black")
    kw: dict = dict(smooth_shading=True, show_edges=edges, edge_color="red")
    if how == "plain":
        actor = pl.add_mesh(mesh, color="white", **kw)
    elif how == "white rgb":
        mesh["rgb"] = np.full((mesh.n_points, 3), 255, dtype=np.uint8)
        actor = pl.add_mesh(mesh, scalars="rgb", rgb=True, **kw)
    elif how == "white back":
        actor = pl.add_mesh(mesh, color="white", backface_params=dict(color="white", diffuse=1.0), **kw)
    elif how == "point scalars":
        mesh["h"] = mesh.points[:, 1]
        actor = pl.add_mesh(mesh, scalars="h", show_scalar_bar=False, **kw)
    elif how == "point scalars per vertex":
        mesh["h"] = mesh.points[:, 1]
        actor = pl.add_mesh(mesh, scalars="h", show_scalar_bar=False, interpolate_before_map=False, **kw)
    elif how == "cell scalars":
        mesh.cell_data["k"] = np.arange(mesh.n_cells, dtype=float)
        actor = pl.add_mesh(mesh, scalars="k", show_scalar_bar=False, **kw)
    elif how == "texture":
        mesh = mesh.texture_map_to_sphere()
        tex = pv.Texture(np.full((4, 4, 3), 255, dtype=np.uint8))
        actor = pl.add_mesh(mesh, texture=tex, **kw)
    else:
        raise AssertionError(how)
    pl.camera_position = [EYES[eye], (0, 0, 0), (0, 1, 0)]
    lm.apply(actor, MATERIAL, LIGHTS, shading=shading)
    grab(pl)  # the first render makes the mapper's OpenGL mapper
    sources: list[str] = []

    @vtk.calldata_type(vtk.VTK_OBJECT)
    def on_shader(_obj, _event, program):
        sources.append(program.GetFragmentShader().GetSource())

    poly = lm.lighting_of(actor).implementation._poly
    tag = poly.AddObserver(vtk.vtkCommand.UpdateShaderEvent, on_shader)
    img = grab(pl)[..., :3].astype(int)
    poly.RemoveObserver(tag)
    pl.close()
    return img, sources[-1]


def _summed(src: str) -> bool:
    return "#define LM_UNIFORM_C 1" in src and "#define LM_BACK_C 1" not in src


@pytest.mark.parametrize("how, summed", [
    ("plain", True), ("texture", True),  # VTK's texture multiplies the lit colour after: c stays 1
    ("point scalars", False), ("point scalars per vertex", False), ("cell scalars", False),
    ("white rgb", False), ("white back", False),
])
def test_the_summed_intensity_is_read_only_where_the_colour_is_the_propertys(how, summed):
    _, src = _draw(how)
    assert _summed(src) is summed
    assert "#define LM_SUMMED 1" in src  # (the switch itself, compiled in both cases)


@pytest.mark.parametrize("eye", sorted(EYES))
@pytest.mark.parametrize("other", ["white rgb", "white back"])
@pytest.mark.parametrize("edges", [False, True], ids=["vs", "gs"])
def test_both_paths_draw_the_same_where_c_is_one(other, edges, eye):
    """The bowl in white by the summed path and by the light sums times c = 1 (white scalars per
    vertex; a white backface property with diffuse 1, so c = 1 on the back too): the same image
    within one display level, seen from inside (inner faces: back faces) and outside (front faces). Rounding alone separates them:
    the sums path adds the ambient and multiplies kd and ks per fragment, the summed path per
    vertex before interpolating (float32, ~1e-7 relative)."""
    a, src_a = _draw("plain", edges=edges, eye=eye)
    b, src_b = _draw(other, edges=edges, eye=eye)
    assert _summed(src_a) and not _summed(src_b)
    assert ("in vec4 vertexVCGSOutput;" in src_a) is edges  # VTK's geometry shader carries the sums
    _same(a, b)


def _same(a, b):
    mask = covered_mask(a, b)
    assert mask.sum() > 3000
    assert np.abs(a - b)[mask].max() <= 1
    # the picture has both sides and a highlight: a test that can fail
    assert a[mask].max() >= 250 and a[mask].min() < 120


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_a_backface_property_keeps_the_back_drawn_under_lightmodels_material(shading):
    """VTK sets the back's uniforms (its opacity among them) only where the program reads
    ``ambientIntensityBF``; lightmodel's own material reads none of VTK's colours, so without
    ``color_fs``'s read the back's opacity stayed 0 and every back fragment was discarded (the
    inside of the bowl vanished). A white backface property with diffuse 1 (c = 1 on the back)
    draws what no backface property draws, and the inside covers as many pixels as VTK's own."""
    a, _ = _draw("plain", shading=shading)
    b, src = _draw("white back", shading=shading)
    assert "#define LM_BACK_C 1" in src
    _same(a, b)
    mesh = _bowl()
    pl = offscreen_plotter((120, 120))
    pl.set_background("black")
    pl.add_mesh(mesh, color="white", smooth_shading=True, backface_params=dict(color="white", diffuse=1.0))
    pl.camera_position = [(0.6, 1.2, 3.2), (0, 0, 0), (0, 1, 0)]
    vtk_img = grab(pl)[..., :3].astype(int)
    pl.close()
    assert covered_mask(b).sum() == covered_mask(vtk_img).sum()


@pytest.mark.parametrize("normal", [0.0, np.nan], ids=["zero", "nan"])
@pytest.mark.parametrize("how", ["plain", "point scalars"], ids=["summed", "sums"])
def test_gouraud_lights_a_zero_or_nan_normal_with_the_ambient_alone(normal, how):
    """The light block has no branch: |N.L| is taken as 0 where N.L is 0 or NaN, and the specular
    factor only where |N.L| is not 0. A plane whose normals are all 0 (lightmodel's normalise
    gives 0) or all NaN (likewise: its length test fails) gets ka·ΣLa exactly on both paths:
    0.3 of the colour under an ambient light of 1, never black, never a NaN."""
    from tests.support.scenes import plane_scene

    plane = plane_scene(True)
    plane.point_data["Normals"] = np.full((plane.n_points, 3), normal, dtype=np.float32)
    pl = offscreen_plotter((60, 60))
    pl.set_background("black")
    if how == "plain":
        actor = pl.add_mesh(plane, color="white")
    else:  # a colour map whose every entry is white: c = 1 per fragment, by the sums path
        plane["h"] = plane.points[:, 0]
        actor = pl.add_mesh(plane, scalars="h", cmap=["white", "white"], show_scalar_bar=False)
    pl.camera_position = [(0, 0, 3), (0, 0, 0), (0, 1, 0)]
    lm.apply(actor, lm.Material(ambient=0.3, diffuse=0.8, specular=0.5, shininess=10),
             [lm.AmbientLight(1.0), lm.DirectionalLight((0, 0, -1)), lm.PointLight((0.2, 0.1, 1.0))],
             shading="gouraud")
    img = grab(pl)[..., :3].astype(int)
    pl.close()
    centre = img[20:40, 20:40]
    assert (np.abs(centre - round(0.3 * 255)) <= 1).all(), np.unique(centre)
