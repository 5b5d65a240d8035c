"""Exports of lightmodel actors carry baked per-vertex colours (lightmodel.export)."""

from __future__ import annotations

import base64
import json
import warnings

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from lightmodel import export
from lightmodel.export import BAKED_ARRAY, actor_colors, baked, baked_plotter, current_colors, lightmodel_actors

MATERIAL = lm.Material(ambient=0.1, diffuse="tab:orange", specular=0.5, shininess=20)
LIGHTS = (lm.AmbientLight(0.3), lm.PointLight((2, 1, 3)), lm.DirectionalLight((0, 0, -1), intensity=0.3, frame="camera"))


def _gltf_accessor(doc, index, path):
    """Decode a glTF accessor (inline base64 or external .bin buffers) to a NumPy array."""
    acc = doc["accessors"][index]
    view = doc["bufferViews"][acc["bufferView"]]
    uri = doc["buffers"][view["buffer"]]["uri"]
    if uri.startswith("data:"):
        raw = base64.b64decode(uri.split(",", 1)[1])
    else:
        raw = (path.parent / uri).read_bytes()
    dtype = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}[acc["componentType"]]
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[acc["type"]]
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    count = acc["count"] * width
    return np.frombuffer(raw, dtype=dtype, count=count, offset=start).reshape(acc["count"], width)


@pytest.fixture
def scene(plotter):
    plotter.camera_position = [(0, -4, 2), (0, 0, 0), (0, 0, 1)]
    actor = plotter.add_mesh(pv.Sphere(theta_resolution=24, phi_resolution=24), smooth_shading=True)
    lm.apply(actor, MATERIAL, LIGHTS, shading="gouraud", backend="numpy")
    plotter.render_window.Render()
    return plotter, actor


def _expected(plotter, actor):
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24)
    cam = plotter.camera
    return lm.shade(mesh.points, mesh.point_data["Normals"], MATERIAL, lm.lights_in_world(LIGHTS, cam),
                    eye=cam.position)


@pytest.mark.parametrize("inline", [True, False])
def test_gltf_carries_baked_colours(scene, tmp_path, inline):
    plotter, actor = scene
    expected = _expected(plotter, actor)
    path = tmp_path / "scene.gltf"
    export._WARNED.clear()
    with pytest.warns(UserWarning, match="baked"):
        plotter.export_gltf(str(path), inline_data=inline)
    doc = json.loads(path.read_text())
    prim = doc["meshes"][0]["primitives"][0]
    colours = _gltf_accessor(doc, prim["attributes"]["COLOR_0"], path)[:, :3].astype(float) / 255
    positions = _gltf_accessor(doc, prim["attributes"]["POSITION"], path)
    assert len(colours) == len(expected)
    # the exporter keeps the point order (positions are rotated into glTF's y-up frame)
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24)
    assert np.abs(np.linalg.norm(positions, axis=1) - np.linalg.norm(mesh.points, axis=1)).max() < 1e-5
    assert np.abs(colours - expected).max() <= 0.5 / 255 + 1e-6
    mat = doc["materials"][prim["material"]]
    assert "KHR_materials_unlit" in mat["extensions"] and "KHR_materials_unlit" in doc["extensionsUsed"]
    assert mat["pbrMetallicRoughness"]["baseColorFactor"][:3] == [1.0, 1.0, 1.0]


def test_export_leaves_actor_as_it_was(scene, tmp_path):
    plotter, actor = scene
    before = plotter.screenshot(return_img=True).copy()
    lit = lm.lighting_of(actor)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plotter.export_gltf(str(tmp_path / "a.gltf"))
    after_lit = lm.lighting_of(actor)
    assert after_lit is not None and after_lit.material == lit.material and after_lit.shading == "gouraud"
    plotter.render_window.Render()
    np.testing.assert_array_equal(plotter.screenshot(return_img=True), before)


def test_warns_once(scene, tmp_path):
    plotter, _ = scene
    export._WARNED.clear()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        plotter.export_gltf(str(tmp_path / "a.gltf"))
        plotter.export_gltf(str(tmp_path / "b.gltf"))
    assert sum("baked" in str(w.message) for w in caught) == 1


def test_plain_plotter_exports_as_before(plotter, tmp_path):
    export.install_export_hooks()
    plotter.add_mesh(pv.Sphere(), color="red")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        plotter.export_gltf(str(tmp_path / "plain.gltf"))
    assert not any("lightmodel" in str(w.message) for w in caught)
    doc = json.loads((tmp_path / "plain.gltf").read_text())
    assert "COLOR_0" not in doc["meshes"][0]["primitives"][0]["attributes"]
    assert "extensionsUsed" not in doc


def test_component_export_and_scalars(plotter, tmp_path):
    mesh = pv.Sphere()
    mesh["z"] = mesh.points[:, 2]
    actor = plotter.lightmodel.add_mesh(mesh, scalars="z", cmap="viridis", shading="gouraud", backend="numpy")
    plotter.render_window.Render()
    colours = current_colors(actor)
    # with scalars the mapped colours multiply ambient and diffuse: they vary along z
    assert np.ptp(colours, axis=0).max() > 0.3
    export._WARNED.clear()
    with pytest.warns(UserWarning):
        plotter.lightmodel.export_gltf(str(tmp_path / "c.gltf"))
    doc = json.loads((tmp_path / "c.gltf").read_text())
    prim = doc["meshes"][0]["primitives"][0]
    got = _gltf_accessor(doc, prim["attributes"]["COLOR_0"], tmp_path / "c.gltf")[:, :3] / 255
    assert np.abs(got - colours).max() <= 0.5 / 255 + 1e-6


def test_baked_context_manager(scene):
    plotter, actor = scene
    with baked_plotter(plotter) as actors:
        assert actors == (actor,)
        assert lm.lighting_of(actor) is None
        assert actor.mapper.GetArrayName() == BAKED_ARRAY and not actor.prop.lighting
    assert lm.lighting_of(actor) is not None
    assert lightmodel_actors(plotter) == {actor: lm.lighting_of(actor)}


def test_baked_plain_actor_restores_everything(plotter):
    actor = plotter.add_mesh(pv.Sphere(), color="red", specular=0.3)
    plotter.render_window.Render()
    before = plotter.screenshot(return_img=True).copy()
    with baked({actor: (MATERIAL, (lm.AmbientLight(),), plotter.renderer)}):
        plotter.render_window.Render()
        shown = plotter.screenshot(return_img=True)
        assert (shown != before).any()
    assert actor.prop.specular == pytest.approx(0.3) and actor.prop.diffuse_color == pv.Color("red")
    plotter.render_window.Render()
    np.testing.assert_array_equal(plotter.screenshot(return_img=True), before)


def test_actor_colors_two_sided(plotter):
    plane = pv.Plane(direction=(0, 0, 1), i_resolution=2, j_resolution=2)
    actor = plotter.add_mesh(plane)
    plotter.camera_position = [(0, 0, -5), (0, 0, 0), (0, 1, 0)]  # looking at the back face
    material, lights = lm.Material(diffuse=0.5), [lm.PointLight((0, 0, -5))]
    assert actor_colors(actor, plotter.renderer, material, lights).max() == 0  # front side only
    colours = actor_colors(actor, plotter.renderer, material, lights, two_sided=True)
    assert colours.min() > 0.45  # lit with the flipped normal, as VTK does


def test_gltf_bakes_in_the_actors_colour_space(plotter, tmp_path):
    plotter.camera_position = [(0, -4, 2), (0, 0, 0), (0, 0, 1)]
    actor = plotter.add_mesh(pv.Sphere(theta_resolution=24, phi_resolution=24), smooth_shading=True)
    lm.apply(actor, MATERIAL, LIGHTS, shading="gouraud", backend="shader", color_space="linear")
    plotter.render_window.Render()
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24)
    cam = plotter.camera
    want = lm.shade(mesh.points, mesh.point_data["Normals"], MATERIAL, lm.lights_in_world(LIGHTS, cam),
                    eye=cam.position, color_space="linear")
    srgb = lm.shade(mesh.points, mesh.point_data["Normals"], MATERIAL, lm.lights_in_world(LIGHTS, cam),
                    eye=cam.position)
    assert np.abs(want - srgb).max() > 0.05  # the two really differ
    path = tmp_path / "linear.gltf"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plotter.export_gltf(str(path))
    doc = json.loads(path.read_text())
    prim = doc["meshes"][0]["primitives"][0]
    colours = _gltf_accessor(doc, prim["attributes"]["COLOR_0"], path)[:, :3].astype(float) / 255
    assert np.abs(colours - want).max() <= 0.5 / 255 + 1e-6
    lit = lm.lighting_of(actor)
    assert lit is not None and lit.color_space == "linear" and lit.backend == "shader"


def test_handle_stays_valid_across_an_export(plotter, tmp_path):
    actor = plotter.add_mesh(pv.Sphere(), smooth_shading=True, color="tan")
    vtk_img = plotter.screenshot(return_img=True).copy()
    lit = lm.apply(actor, MATERIAL, LIGHTS, shading="gouraud", backend="numpy")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plotter.export_gltf(str(tmp_path / "s.gltf"))
    assert lm.lighting_of(actor) is lit and lit.backend == "numpy"
    lit.remove()
    assert lm.lighting_of(actor) is None and actor.GetMapper() is lit.user_mapper
    plotter.render()
    assert np.array_equal(plotter.screenshot(return_img=True), vtk_img)
