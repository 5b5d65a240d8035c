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
    assert res["error"].splitlines()[0] == ("SourceError: cannot read 'broken.vtp': vtkXMLDataParser: Error parsing "
                                            "XML in stream at line 1, column 0, byte index 0: syntax error")
