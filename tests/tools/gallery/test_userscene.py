"""lightmodel.tools.gallery.userscene: a gallery scene from a scene TOML and from a bare mesh file."""

from __future__ import annotations

import csv
import warnings

import pytest

from lightmodel.tools.gallery import runner, userscene
from tests.support.render import require_gl

TOML = """
window_size = [200, 100]

[mesh]
example = "sphere"
options = { theta_resolution = 24, phi_resolution = 24 }

[material]
ambient = 0.1
diffuse = [0.2, 0.5, 0.9]
specular = 0.6
shininess = 60

[[lights]]
type = "ambient"

[[lights]]
type = "point"
position = [2.5, 3.0, 4.0]

[camera]
position = [0.0, 0.0, 4.0]
focal_point = [0.0, 0.0, 0.0]
"""


@pytest.fixture
def small(monkeypatch):
    monkeypatch.setattr(userscene, "MAX_PANEL", (96, 96))
    monkeypatch.setattr(userscene, "ROUNDS", 2)


def _rows(res_dir):
    with open(res_dir / "speed_accuracy.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_scene_file_keeps_its_values_and_is_scaled_to_fit(small, tmp_path):
    require_gl()
    src = tmp_path / "my.toml"
    src.write_text(TOML)
    res = runner.render_scene(src, tmp_path / "g")
    assert res["status"] == "ok", res["error"] or [p["error"] for p in res["panels"] if p["error"]]
    assert res["name"] == "my-toml" and res["notes"] == []  # its own material and lights: nothing chosen for it
    assert "PointLight(position=(2.5, 3.0, 4.0)" in res["sections"][0]["values"]
    panel = {p["key"]: p for p in res["panels"]}["phong-lm-phong"]
    assert tuple(panel["image_size"]) == (96, 48)  # 200×100 scaled into 96×96
    assert panel["stats"]["p95"] < 1.0  # the shader agrees with the per-pixel model


def test_mesh_file_is_framed_and_gets_speed_and_accuracy(small, tmp_path):
    require_gl()
    import pyvista as pv

    mesh = tmp_path / "mesh.vtp"
    pv.Sphere(theta_resolution=10, phi_resolution=10).translate((5, -2, 1)).save(mesh)
    res = runner.render_scene(mesh, tmp_path / "g")
    assert res["status"] == "ok", res["error"] or [p["error"] for p in res["panels"] if p["error"]]
    assert [s["title"] for s in res["sections"]] == ["Phong", "Gouraud", "flat", "Speed and accuracy"]
    assert any("material: none" in n for n in res["notes"]) and any("lights: none" in n for n in res["notes"])
    panels = {p["key"]: p for p in res["panels"]}
    assert panels["phong-ref-phong"]["stats"] is None and panels["phong-lm-phong"]["stats"]["pixels"] > 1000  # framed
    rows = _rows(tmp_path / "g" / "scenes" / "mesh-vtp")
    assert {(r["shading"], r["backend"]) for r in rows} == {
        ("phong", "vtk"), ("phong", "shader"), ("gouraud", "shader"), ("flat", "shader"), ("gouraud", "numpy"),
        ("flat", "numpy")}
    by = {(r["shading"], r["backend"]): r for r in rows}
    assert float(by[("phong", "shader")]["de_p95"]) < 1.0
    # on a 10×10 sphere per-face lighting is farther from per-pixel Phong than per-fragment Phong is
    assert float(by[("flat", "shader")]["de_mean"]) > float(by[("phong", "shader")]["de_mean"])
    assert all(float(r["ms_per_frame"]) > 0 for r in rows)


def test_unreadable_mesh_is_a_failed_scene_naming_the_file(tmp_path):
    bad = tmp_path / "broken.vtp"
    bad.write_text("not a mesh")
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        res = runner.render_scene(bad, tmp_path / "g")
    assert [str(w.message) for w in seen] == []  # read in the guarded child: nothing of the reader's reaches here
    assert res["status"] == "failed"
    assert res["error"].splitlines()[0] == ("MeshFileError: cannot read 'broken.vtp': vtkXMLDataParser: Error parsing "
                                            "XML in stream at line 1, column 0, byte index 0: syntax error")


def _render_camera(path, monkeypatch):
    """The camera ``lightmodel render`` drew the scene with, and its image."""
    import lightmodel.scenefile as sf
    import lightmodel.scenefile.render as sf_render  # where render_scene looks drawn_mask up

    seen = {}
    real = sf_render.drawn_mask

    def spy(pl):
        c = pl.camera
        seen.update(position=c.position, focal_point=c.focal_point, up=c.up, view_angle=c.view_angle)
        return real(pl)

    monkeypatch.setattr(sf_render, "drawn_mask", spy)
    img = sf.render_scene(sf.load_scene(path), path.with_suffix(".png"))
    return seen, img


CAMERAS = {
    "position and focal point": "[camera]\nposition = [0.5, 1.0, 4.0]\nfocal_point = [0.1, 0.0, 0.0]\n",
    "none": "",
    "view_up and zoom only": "[camera]\nview_up = [0, 1, 0]\nzoom = 1.5\n",
    "position only": "[camera]\nposition = [3.0, -2.0, 1.0]\n",
}


@pytest.mark.parametrize("camera", list(CAMERAS), ids=list(CAMERAS))
def test_a_scene_file_is_framed_by_the_camera_render_gives_it(camera, tmp_path, monkeypatch):
    require_gl()
    import numpy as np

    src = tmp_path / "my.toml"
    src.write_text(TOML.split("[camera]")[0] + CAMERAS[camera])
    seen, _ = _render_camera(src, monkeypatch)
    view, _ = userscene.view_of(src)
    got = view.camera
    assert np.allclose(got.position, seen["position"], atol=1e-9)
    assert np.allclose(got.focal_point, seen["focal_point"], atol=1e-9)
    assert np.allclose(got.view_up, seen["up"], atol=1e-9) and got.view_angle == pytest.approx(seen["view_angle"])
    assert tuple(view.window_size) == (200, 100)  # within MAX_PANEL: the panel is render's window


def test_the_lightmodel_panel_is_renders_image_on_the_gallery_background(tmp_path, monkeypatch):
    """The scene's own shading, drawn by the gallery's lightmodel panel and by ``lightmodel render``
    on the gallery's background: the same picture."""
    require_gl()
    from lightmodel.metrics import delta_e_image, summarize
    from lightmodel.tools.gallery.render import screenshot, setup_lightmodel
    from lightmodel.tools.gallery.views import BACKGROUND

    src = tmp_path / "own.toml"
    src.write_text(f'shading = "gouraud"\nbackground = {list(BACKGROUND)}\n' + TOML.replace(
        "theta_resolution = 24, phi_resolution = 24", "theta_resolution = 12, phi_resolution = 12")
        .replace("position = [0.0, 0.0, 4.0]", "position = [0.6, 0.9, 1.9]"))
    _, rendered = _render_camera(src, monkeypatch)
    view, _ = userscene.view_of(src)
    pl = setup_lightmodel(view, "gouraud")
    try:
        panel = screenshot(pl)
    finally:
        pl.close()
    assert panel.shape == rendered.shape == (100, 200, 3)
    drawn = (rendered != rendered[0, 0]).any(axis=2)
    assert drawn.mean() > 0.2  # the ball fills a good part of the window
    de = summarize(delta_e_image(panel / 255.0, rendered[..., :3] / 255.0))
    assert de["mean"] < 0.5 and de["p95"] < 1.0, de
    # a different shading is visibly different: the comparison can tell
    pl = setup_lightmodel(view, "flat")
    try:
        other = screenshot(pl)
    finally:
        pl.close()
    assert summarize(delta_e_image(other / 255.0, rendered[..., :3] / 255.0), drawn)["mean"] > 1.0
