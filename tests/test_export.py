"""Exports of lightmodel actors carry baked per-vertex colours (lightmodel.export)."""

from __future__ import annotations

import base64
import json
import os
import subprocess
import sys
import textwrap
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


# --------------------------------------------------------------------------- vtk.js (trame)
import trame_pyvista  # noqa: E402,F401  (the notebook extra, part of the test extra)


def _vtkjs_scene(plotter):
    """The scene trame serialises for vtk.js (``pl.trame.export_vtksz`` as JSON), and its arrays by hash."""
    doc = json.loads(plotter.trame.export_vtksz(filename=None, format="json"))
    arrays = {}
    dtypes = {"Uint8Array": np.uint8, "Float32Array": np.float32, "Int32Array": np.int32, "Float64Array": np.float64}
    for key, entry in doc["hashes"].items():
        arrays[key] = np.frombuffer(base64.b64decode(entry["content"]), dtype=dtypes[entry["type"]])
    return doc["scene"], arrays


def _objects(node, kind):
    """Every serialised object of type ``kind`` in a vtk.js scene tree."""
    out = [node] if node.get("type") == kind else []
    for dep in node.get("dependencies", []):
        out += _objects(dep, kind)
    return out


def _field(dataset, name, arrays):
    for f in dataset["properties"].get("fields", []):
        if f["name"] == name:
            return arrays[f["hash"]].reshape(-1, f["numberOfComponents"])
    return None


def test_vtkjs_export_carries_baked_colours(scene):
    plotter, actor = scene
    expected = _expected(plotter, actor)
    before = plotter.screenshot(return_img=True).copy()
    export._WARNED.clear()
    with pytest.warns(UserWarning, match="baked"):
        tree, arrays = _vtkjs_scene(plotter)
    (dataset,) = _objects(tree, "vtkPolyData")
    colours = _field(dataset, BAKED_ARRAY, arrays)
    assert colours is not None and colours.shape == expected.shape
    assert np.abs(colours / 255 - expected).max() <= 0.5 / 255 + 1e-6
    (mapper,) = _objects(tree, "vtkMapper")
    assert mapper["properties"]["colorByArrayName"] == BAKED_ARRAY and mapper["properties"]["colorMode"] == 2
    (prop,) = _objects(tree, "vtkOpenGLProperty")
    assert prop["properties"]["lighting"] in (0, False)
    # the actor is back on lightmodel, with the same handle
    assert lm.lighting_of(actor) is not None and lm.lighting_of(actor).shading == "gouraud"
    plotter.render_window.Render()
    np.testing.assert_array_equal(plotter.screenshot(return_img=True), before)


def test_vtkjs_rebakes_at_every_update_with_one_warning(scene):
    plotter, actor = scene
    export._WARNED.clear()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tree1, arrays1 = _vtkjs_scene(plotter)
        plotter.camera.azimuth = 60  # the lighting is re-evaluated for the camera of each update
        plotter.render()
        tree2, arrays2 = _vtkjs_scene(plotter)
    assert sum("baked" in str(w.message) for w in caught) == 1
    (d1,), (d2,) = _objects(tree1, "vtkPolyData"), _objects(tree2, "vtkPolyData")
    assert d1["id"] == d2["id"]  # same dataset for the viewer, new colours
    c2 = _field(d2, BAKED_ARRAY, arrays2) / 255
    assert np.abs(c2 - _field(d1, BAKED_ARRAY, arrays1) / 255).max() > 0.1
    assert np.abs(c2 - _expected(plotter, actor)).max() <= 0.5 / 255 + 1e-6


def test_vtkjs_plain_scene_as_before(plotter):
    plotter.add_mesh(pv.Sphere(), color="red")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tree, arrays = _vtkjs_scene(plotter)
    assert not any("lightmodel" in str(w.message) for w in caught)
    (dataset,) = _objects(tree, "vtkPolyData")
    assert _field(dataset, BAKED_ARRAY, arrays) is None


def test_export_html_is_baked_too(scene, tmp_path):
    plotter, actor = scene
    # pl.trame.export_html and pyvista's deprecated pl.export_html both serialise through trame
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plotter.trame.export_html(tmp_path / "a.html")
        plotter.export_html(tmp_path / "b.html")
    for name in ("a.html", "b.html"):
        page = (tmp_path / name).read_text()
        payload = _embedded_scene(page)
        assert BAKED_ARRAY.encode() in payload


def _embedded_scene(page: str) -> bytes:
    """The vtksz zip embedded in trame-vtk's standalone HTML viewer, unzipped."""
    import io
    import re
    import zipfile

    blobs = re.findall(r"[A-Za-z0-9+/]{4000,}={0,2}", page)
    for blob in blobs:
        try:
            raw = base64.b64decode(blob)
        except ValueError:
            continue
        if raw[:2] == b"PK":
            with zipfile.ZipFile(io.BytesIO(raw)) as z:
                return z.read("index.json")
    raise AssertionError("no embedded vtksz scene found in the page")


def test_hooks_installed_by_importing_the_plugin(tmp_path):
    """A fresh process using ``lm.apply``: importing the plugin installs the vtk.js hooks."""
    code = textwrap.dedent(
        """
        import warnings, pyvista as pv, lightmodel as lm
        from trame_vtk.modules.vtk.protocols.local_rendering import vtkWebLocalRendering as P
        pl = pv.Plotter(off_screen=True)
        lm.apply(pl.add_mesh(pv.Sphere()), backend="numpy", shading="gouraud")
        import lightmodel_pyvista
        print("HOOKED", hasattr(P.get_view_state, "_lightmodel_original"))
        pl.close()
        """
    )
    env = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "HOOKED True" in proc.stdout


def test_live_wasm_view_warns_that_it_shows_vtk_lighting(scene):
    """trame-pyvista's VTK.wasm view redraws without Python: lightmodel says it cannot be baked there."""
    import aiohttp
    from trame.app import get_server
    from trame_pyvista.wasm_view import PyVistaWasmView

    plotter, _ = scene
    with pytest.warns(UserWarning, match="VTK.wasm view .* VTK's own lighting"):
        try:
            PyVistaWasmView(plotter, trame_server=get_server("lightmodel-wasm-test"))
        except aiohttp.ClientError:  # offline: trame-vtklocal could not fetch its wasm bundle; the warning came first
            pass


def test_html_jupyter_backend_is_baked(scene):
    """``jupyter_backend="html"`` embeds an exported vtk.js scene: baked, like export_html."""
    from trame_pyvista.jupyter import show_trame

    plotter, _ = scene
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        widget = show_trame(plotter, mode="html")
    page = widget.value.replace("&quot;", '"').replace("&amp;", "&")
    assert BAKED_ARRAY.encode() in _embedded_scene(page)
