"""``lightmodel explore`` without a browser: its session, its scene files, its command line."""

from __future__ import annotations

import asyncio
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.cli import SceneError, load_scene, render_scene
from lightmodel.tools.explore import main
from lightmodel.tools.explore.scene import light_to_table, scene_from_argument, scene_to_toml
from lightmodel.tools.explore.session import ExploreSession
from tests.support.render import require_gl

COARSE = textwrap.dedent(
    """
    shading = "phong"
    window_size = [240, 200]
    background = "black"

    [mesh]
    example = "sphere"
    options = { theta_resolution = 12, phi_resolution = 12 }
    smooth_shading = true

    [material]
    ambient = 0.1
    diffuse = "tab:blue"
    specular = 0.8
    shininess = 60

    [[lights]]
    type = "ambient"
    ambient = 0.2

    [[lights]]
    type = "point"
    position = [2, 3, 4]
    temperature = 4500

    [[lights]]
    type = "headlight"
    intensity = 0.3

    [camera]
    position = [0, -4, 2]
    focal_point = [0, 0, 0]
    view_up = [0, 0, 1]
    """
)


@pytest.fixture
def coarse(tmp_path):
    path = tmp_path / "coarse.toml"
    path.write_text(COARSE)
    return path


@pytest.fixture
def session(coarse):
    require_gl()
    s = ExploreSession(scene_from_argument(str(coarse)))
    yield s
    s.close()


@pytest.mark.parametrize("light", [
    lm.PointLight((1, 2, 3), ambient=0.1, diffuse="tab:red", specular=0.5, intensity=0.7, attenuation=(1, 0.1, 0)),
    lm.SpotLight((1, 2, 3), (-1, -2, -3), cone_angle=20.0, exponent=3.0, temperature=2900, frame="camera"),
    lm.DirectionalLight((0.1, -0.2, -1.0), diffuse=(0.3, 0.2, 0.1), specular=1 / 3),
    lm.AmbientLight((0.1, 0.2, 0.3), 0.5),
    lm.HemisphereLight((0.1, 0.2, 0.3), 1 / 3, up=(0.1, -2.0, 5.0), intensity=0.7, frame="camera"),
    lm.HemisphereLight(),
])
def test_lights_round_trip_through_scene_files(tmp_path, light):
    s = scene_from_argument(example="cube")
    s.material, s.lights = lm.Material(ambient=1 / 7, diffuse=(0.1, 0.2, 0.3), specular=0.9, shininess=1e5), (light,)
    path = tmp_path / "s.toml"
    path.write_text(scene_to_toml(s))
    loaded = load_scene(path)
    assert loaded["lights"] == (light,) and loaded["material"] == s.material  # exact, not approximate
    assert light_to_table(light)["type"] == {lm.PointLight: "point", lm.SpotLight: "spot",
                                             lm.DirectionalLight: "directional", lm.AmbientLight: "ambient",
                                             lm.HemisphereLight: "hemisphere"}[type(light)]


@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_the_specular_model_round_trips_through_scene_files(tmp_path, model):
    s = scene_from_argument(example="cube")
    s.material = lm.Material(specular=0.5, shininess=33.0, specular_model=model)
    s.lights = (lm.PointLight((1, 2, 3)),)
    path = tmp_path / "s.toml"
    path.write_text(scene_to_toml(s))
    assert f'specular_model = "{model}"' in path.read_text().splitlines()
    assert load_scene(path)["material"] == s.material


def test_saved_scene_renders_exactly_as_the_view(session, tmp_path):
    """The saved file, drawn by `lightmodel render`, against the server's render window (not a JPEG)."""
    session.update(shininess=250.0, shading="gouraud")
    cam = session.lm_plotter.camera
    cam.azimuth = 35.0  # as a drag would leave it
    cam.elevation = 10.0
    view = session.lightmodel_image()
    path = session.save(tmp_path / "saved.toml")
    rendered = render_scene(load_scene(path), tmp_path / "saved.png")
    assert np.mean(np.any(view != view[0, 0], axis=-1)) > 0.1  # the sphere is there
    np.testing.assert_array_equal(rendered[..., :3], view)  # exactly: every pixel
    # and through the command line, as a user runs it
    out = tmp_path / "cli.png"
    proc = subprocess.run([sys.executable, "-m", "lightmodel.cli", "render", str(path), "-o", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    from PIL import Image

    np.testing.assert_array_equal(np.asarray(Image.open(out).convert("RGB")), rendered[..., :3])


def test_controls_change_the_lightmodel_view(session):
    before = session.lightmodel_image()
    session.update(shininess=5.0)
    after = session.lightmodel_image()
    assert np.abs(after.astype(int) - before.astype(int)).max() > 30
    session.update(shading="gouraud")
    gouraud = session.lightmodel_image()
    assert np.abs(gouraud.astype(int) - after.astype(int)).max() > 10  # per vertex on 12×12: a different highlight
    assert lm.lighting_of(session.lm_actor).shading == "gouraud"


def test_a_rejected_value_keeps_the_views_and_says_why(session):
    before = session.lightmodel_image()
    session.update(shading="smooth")
    assert "shading" in session.error and "smooth" in session.error
    assert session.scene.shading == "phong"
    np.testing.assert_array_equal(session.lightmodel_image(), before)
    session.update(shading="flat")
    assert session.error is None


def test_readouts(session):
    r = session.readouts()
    assert r["backend"] == "shader" and r["shading"] == "phong"
    assert r["frame_ms_lightmodel"] > 0 and r["frame_ms_vtk"] > 0
    de = r["delta_e"]
    assert de["pixels"] > 1000 and de["mean"] < 0.5 and de["p95"] <= de["max"]
    code = lm.glsl(session.scene.material, session.scene.lights, "phong")
    assert r["variant_chars"] == sum(len(code[k]) for k in ("vertex", "fragment", "geometry"))
    session.update(shading="auto", tolerance=50.0)
    want = lm.choose_shading(session.lm_actor, session.scene.material, session.scene.lights, 50.0)
    assert session.readouts(reference=False)["auto_choice"] == want


def test_vtk_view_follows_the_material(session):
    session.update(material=lm.Material(ambient=0.0, diffuse="red", specular=0.0, shininess=1.0))
    p = session.vtk_actor.prop
    assert p.diffuse_color == (1.0, 0.0, 0.0) or tuple(p.GetDiffuseColor()) == (1.0, 0.0, 0.0)
    assert session.vtk_plotter.renderer.camera is session.lm_plotter.renderer.camera


def test_vtk_view_of_a_hemisphere_light_is_its_mean_as_ambient(session):
    session.update(material=lm.Material(ambient=0.5, diffuse=0.5),
                   lights=[lm.HemisphereLight((0.2, 0.6, 1.0), (0.4, 0.2, 0.0)), lm.PointLight((1, 2, 3))])
    assert session.error is None
    vtk_lights = list(session.vtk_plotter.renderer.lights)
    assert [tuple(v.position) for v in vtk_lights] == [(1.0, 2.0, 3.0)]  # the point light only
    ambient = session.vtk_actor.GetProperty().GetAmbientColor()
    assert tuple(ambient) == pytest.approx((0.15, 0.2, 0.25))  # ka·(sky + ground)/2, by hand
    assert any("no hemisphere light" in note for note in session.vtk_notes)


@pytest.mark.parametrize("args, message", [
    (["--example", "teapot"], "unknown example 'teapot'"),
    (["nonexistent.ply"], "no such mesh file"),
    (["--port", "70000"], "--port"),
    (["--save", "/nonexistent-folder/scene.toml"], "--save: no folder /nonexistent-folder"),
    (["--save", "/"], "--save: / is a folder"),
    (["--save", "/dev/null"], "--save: /dev/null is not a regular file"),
    (["--host", " "], "--host"),
])
def test_bad_arguments_are_one_line(args, message, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_bad_scene_file_is_reported_as_render_reports_it(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[material]\ndifuse = 0.5\n')
    explore = subprocess.run([sys.executable, "-c", f"from lightmodel.tools.explore import main; "
                              f"raise SystemExit(main([{str(bad)!r}]))"], capture_output=True, text=True, timeout=120)
    render = subprocess.run([sys.executable, "-m", "lightmodel.cli", "render", str(bad), "-o", str(tmp_path / "x.png")],
                            capture_output=True, text=True, timeout=120)
    assert explore.returncode == render.returncode == 2
    assert explore.stderr == render.stderr and "difuse" in explore.stderr


@pytest.fixture
def thread_loop():
    """An event loop of this thread, as the served page has (trame's): the page schedules its slow
    readouts on it. Without it the test would depend on the tests before it (after an
    ``asyncio.run`` the main thread has no current loop)."""
    loop = asyncio.new_event_loop()
    asyncio.set_event_loop(loop)
    yield loop
    asyncio.set_event_loop(None)
    loop.close()


def test_page_controls_drive_the_session(coarse, thread_loop):
    """The page's bindings, without a browser: each control changes its part of the scene, exactly."""
    require_gl()
    from trame.app import get_server

    from lightmodel.tools.explore.app import build
    from lightmodel.tools.explore.saving import SaveTarget

    target = SaveTarget(coarse.parent / "page.toml")
    server, session = build(scene_from_argument(str(coarse)),
                            server=get_server("lightmodel-explore-test", client_type="vue3"), save=target)
    state, ctrl = server.state, server.controller
    try:
        before = session.scene.material
        state.ready()  # the first flush, as the page connects, changes nothing
        assert session.scene.material == before
        with state:
            state.ks = 0.25
        assert session.scene.material == before.replace(specular=0.25)  # ks only; kd and ns as they were
        with state:
            state.specular_model = "blinn"
        assert session.scene.material == before.replace(specular=0.25, specular_model="blinn")
        assert lm.lighting_of(session.lm_actor).material.specular_model == "blinn"  # what the view draws
        n = len(session.scene.lights)
        with state:
            ctrl.add_light()
        with state:
            state.l_type, state.l_dx, state.l_dy, state.l_dz, state.l_temperature = "spot", -1.0, -1.0, -1.0, 3000
        assert session.scene.lights[-1] == lm.SpotLight((3, 3, 3), (-1, -1, -1), temperature=3000)
        with state:
            state.l_type, state.l_sky, state.l_ground, state.l_intensity = "hemisphere", "#3366ff", "#402000", 0.5
            state.l_ux, state.l_uy, state.l_uz = 0.0, 1.0, 0.0
        hemisphere = lm.HemisphereLight((0x33 / 255, 0x66 / 255, 1.0), (0x40 / 255, 0x20 / 255, 0.0), up=(0, 1, 0),
                                        intensity=0.5)
        assert session.scene.lights[-1] == hemisphere  # the colours, up and intensity: no temperature
        assert lm.lighting_of(session.lm_actor).lights[-1] == hemisphere  # what the view draws
        with state:
            state.l_uy = 0.0  # up = (0, 0, 0): refused by HemisphereLight, put back
        assert session.scene.lights[-1] == hemisphere and state.l_uy == 1.0
        assert state.readout_error.startswith(f"ignored: light {n + 1}: ") and "up" in state.readout_error
        ctrl.save_scene()
        assert load_scene(target.path)["lights"][-1] == hemisphere
        target.path.unlink()
        with state:
            ctrl.remove_light()
        assert len(session.scene.lights) == n
        with state:
            state.shading = "gouraud"
        assert lm.lighting_of(session.lm_actor).shading == "gouraud"
        ctrl.save_scene()
        assert state.save_status == f"saved {target.path}" and load_scene(target.path)["shading"] == "gouraud"
        assert load_scene(target.path)["material"] == session.scene.material  # Blinn's lobe saved as shown
        with state:
            state.shading = "flat"
        ctrl.save_scene()  # the file is there now: the page asks first
        assert state.save_confirm and "exists" in state.save_status
        assert load_scene(target.path)["shading"] == "gouraud"
        ctrl.keep_scene()
        assert not state.save_confirm and load_scene(target.path)["shading"] == "gouraud"
        ctrl.replace_scene()  # not asked: nothing
        assert load_scene(target.path)["shading"] == "gouraud"
        ctrl.save_scene()
        ctrl.replace_scene()
        assert load_scene(target.path)["shading"] == "flat" and not state.save_confirm
    finally:
        session.close()


def test_page_values_are_checked_on_the_server(coarse):
    """A value no control sends is put back and named; the scene stays as it was."""
    require_gl()
    from trame.app import get_server

    from lightmodel.tools.explore.app import build

    server, session = build(scene_from_argument(str(coarse)),
                            server=get_server("lightmodel-explore-checks", client_type="vue3"))
    state = server.state
    try:
        state.ready()
        before = session.scene.material, session.scene.lights, session.scene.shading
        for key, bad in (("kd", -1), ("ks_color", "#12345"), ("shading", None), ("shininess_log", "1e3"),
                         ("l_intensity", 99.0), ("l_frame", "screen"), ("light_index", -1), ("light_index", "0"),
                         ("specular_model", "cook-torrance"), ("specular_model", None)):
            previous = state[key]
            with state:
                state[key] = bad
            assert state[key] == previous, key
            assert state.readout_error.startswith("ignored: ") and key in state.readout_error, state.readout_error
        assert (session.scene.material, session.scene.lights, session.scene.shading) == before
    finally:
        session.close()


def test_a_symlink_as_save_is_refused(tmp_path, capsys):
    outside = tmp_path / "outside.txt"
    outside.write_text("keep me")
    (tmp_path / "link.toml").symlink_to(outside)
    assert main(["--save", str(tmp_path / "link.toml")]) == 2
    err = capsys.readouterr().err
    assert "symlink" in err and len(err.strip().splitlines()) == 1
    assert outside.read_text() == "keep me"


# Simulated missing modules, in a fresh interpreter: a finder that refuses them, or None in sys.modules.
_BLOCK = """
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {blocked!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
sys.meta_path.insert(0, Block())
"""


@pytest.mark.parametrize("how", [
    _BLOCK.format(blocked=["trame"]),
    _BLOCK.format(blocked=["trame_vuetify"]),
    _BLOCK.format(blocked=["trame_pyvista", "wslink"]),
    "import sys; sys.modules['trame'] = None\n",
])
def test_without_the_explore_extra_one_line(how, tmp_path):
    code = how + "from lightmodel.cli import main; raise SystemExit(main(['explore', '--example', 'sphere', "\
                 "'--no-browser']))"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "pip install 'lightmodel[explore]'" in lines[0] and "Traceback" not in proc.stderr
    assert proc.stdout == "" and list(tmp_path.iterdir()) == []


def test_without_opengl_explore_is_exit_2_and_one_line(tmp_path):
    # the check runs before the server starts: no port is opened, nothing is written
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["VTK_DEFAULT_OPENGL_WINDOW"] = "bogus"
    proc = subprocess.run([sys.executable, "-m", "lightmodel.cli", "explore", "--no-browser", "--example", "sphere"],
                          capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    assert proc.stderr.count("\n") == 1 and proc.stderr.startswith("lightmodel explore: no working OpenGL"), proc.stderr
    assert "VTK_DEFAULT_OPENGL_WINDOW=bogus" in proc.stderr and list(tmp_path.iterdir()) == []


def test_example_takes_the_bundled_scenes_and_mesh_files_are_read_as_render_reads_them(tmp_path):
    from lightmodel.scenefile import bundled_scenes

    s = scene_from_argument(example="torus_spot")
    want = load_scene(bundled_scenes()["torus_spot"])
    assert s.shading == want["shading"] and s.mesh.n_points == want["mesh"].n_points
    fifo = tmp_path / "pipe.ply"
    os.mkfifo(fifo)
    with pytest.raises(SceneError, match="named pipe"):  # the guarded reader's words, without waiting on the pipe
        scene_from_argument(str(fifo))


def test_the_page_shows_a_scene_files_hemisphere_light_and_specular_model():
    """The bundled hemisphere_blinn scene: the page's controls start from its values, and showing them changes
    nothing (the lights stay exactly as the file gives them until a control is moved)."""
    require_gl()
    from trame.app import get_server

    from lightmodel.scenefile import bundled_scenes
    from lightmodel.tools.explore.app import build

    want = load_scene(bundled_scenes()["hemisphere_blinn"])
    server, session = build(scene_from_argument(example="hemisphere_blinn"),
                            server=get_server("lightmodel-explore-hemisphere", client_type="vue3"))
    state = server.state
    try:
        state.ready()
        assert state.specular_model == "blinn" and state.l_type == "hemisphere"
        assert (state.l_sky, state.l_ground) == ("#87cefa", "#594026")  # lightskyblue; (0.35, 0.25, 0.15) in 8 bits
        assert (state.l_ux, state.l_uy, state.l_uz) == (0.0, 0.0, 1.0)
        assert session.scene.lights == want["lights"] and session.scene.material == want["material"]
        assert lm.lighting_of(session.lm_actor).lights == want["lights"]
    finally:
        session.close()
