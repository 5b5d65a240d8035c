"""The pyvista plugin: ``pl.lightmodel`` and ``mesh.lightmodel`` through the installed entry points."""

from __future__ import annotations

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
from tests.support.render import offscreen_plotter, require_gl

# A user's script: pyvista only, never ``import lightmodel``.
SCRIPT = textwrap.dedent(
    """
    import json, sys, warnings
    warnings.simplefilter("ignore")
    import pyvista as pv

    out = {}
    mesh = pv.Sphere()
    mesh.point_data.clear()  # no normals: the accessor computes them on a copy
    colours = mesh.lightmodel.shade(eye=(0, 0, 5))
    out["accessor_shape"] = list(colours.shape)
    out["accessor_centre"] = float(colours[mesh.find_closest_point((0, 0, 0.5))][0])
    out["mesh_untouched"] = "Normals" not in mesh.point_data
    out["imported_by_accessor"] = "lightmodel" in sys.modules

    pl = pv.Plotter(off_screen=True, window_size=(96, 96))
    actor = pl.lightmodel.add_mesh(pv.Sphere(), color="red", specular=0.4, specular_color="white",
                                   shading="gouraud", backend="numpy")
    img = pl.screenshot(return_img=True)
    lit = sys.modules["lightmodel"].lighting_of(actor)
    out["backend"] = lit.backend
    out["material_kd"] = list(lit.material.kd)
    out["material_ks"] = list(lit.material.ks)
    out["n_lights"] = len(pl.lightmodel.lights)
    out["actors"] = len(pl.lightmodel.actors)
    centre = img[48, 48].astype(int)
    out["red"] = bool(centre[0] > 150 and centre[1] < 120 and centre[2] < 120)
    pl.lightmodel.remove(actor)
    out["removed"] = sys.modules["lightmodel"].lighting_of(actor) is None
    actor2 = pl.lightmodel.add_mesh(pv.Cube(center=(2, 0, 0)), shading="flat", backend="numpy")
    pl.screenshot(return_img=True)
    pl.close()
    out["released_on_close"] = sys.modules["lightmodel"].lighting_of(actor2) is None
    print("RESULT" + json.dumps(out))
    """
)


def test_script_without_import_lightmodel(tmp_path):
    require_gl()
    path = tmp_path / "user_script.py"
    path.write_text(SCRIPT)
    assert "import lightmodel" not in SCRIPT
    env = dict(os.environ)
    env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    proc = subprocess.run([sys.executable, str(path)], capture_output=True, text=True, timeout=240, cwd=tmp_path,
                          env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT"))
    out = json.loads(line[len("RESULT"):])
    assert out["accessor_shape"] == [842, 3]
    assert out["accessor_centre"] == pytest.approx(1.0)  # white light at the eye, head-on
    assert out["mesh_untouched"]
    assert out["backend"] == "numpy"
    assert out["material_kd"] == [1.0, 0.0, 0.0] and out["material_ks"] == [0.4, 0.4, 0.4]
    assert out["n_lights"] == 6  # the ambient light + pyvista's five-light kit
    assert out["actors"] == 1 and out["red"]
    assert out["removed"] and out["released_on_close"]


def test_entry_points_are_declared():
    from importlib.metadata import entry_points

    comps = {e.name: e.value for e in entry_points(group="pyvista.plotter_components")}
    accs = {e.name: e.value for e in entry_points(group="pyvista.accessors")}
    assert comps.get("lightmodel") == "lightmodel_pyvista.component"
    assert accs.get("lightmodel") == "lightmodel_pyvista.accessor"


class TestComponent:
    def test_explicit_material_and_lights(self, plotter):
        m = lm.Material(diffuse="tab:green", specular=0.3, shininess=10)
        lights = [lm.AmbientLight(0.1), lm.PointLight((2, 2, 3))]
        actor = plotter.lightmodel.add_mesh(pv.Sphere(), material=m, lights=lights, shading="gouraud",
                                            backend="numpy")
        plotter.screenshot(return_img=True)
        lit = lm.lighting_of(actor)
        assert lit.material == m and lit.lights == tuple(lights)

    def test_apply_again_updates(self, plotter):
        actor = plotter.add_mesh(pv.Sphere())
        plotter.lightmodel.apply(actor, shading="gouraud", backend="numpy")
        first = lm.lighting_of(actor)
        plotter.lightmodel.apply(actor, shading="flat", backend="numpy")
        assert lm.lighting_of(actor) is first and first.shading == "flat"

    def test_lights_follow_the_plotter(self, plotter):
        plotter.remove_all_lights()
        plotter.add_light(pv.Light(position=(0, 0, 5), light_type="scene light", intensity=0.5))
        lights = plotter.lightmodel.lights
        assert lights == (lm.AmbientLight(1.0), lm.DirectionalLight((0, 0, -5), 0.0, 1.0, 1.0, 0.5))
        assert plotter.lightmodel.world_lights == lights

    @pytest.mark.parametrize("backend", ["shader", "numpy"])
    def test_material_follows_property_changes(self, plotter, backend):
        actor = plotter.lightmodel.add_mesh(pv.Sphere(), color="white", shading="gouraud", backend=backend)
        plotter.screenshot(return_img=True)
        actor.prop.specular = 0.7
        plotter.render_window.Render()  # screenshot() alone does not re-render before show()
        assert lm.lighting_of(actor).material.ks == (0.7, 0.7, 0.7)

    def test_shade_actor(self, plotter):
        actor = plotter.lightmodel.add_mesh(pv.Sphere(), color="white", shading="gouraud", backend="numpy")
        plotter.screenshot(return_img=True)
        colours = plotter.lightmodel.shade_actor(actor)
        assert colours.shape == (842, 3) and 0 <= colours.min() and colours.max() <= 1
        assert lm.lighting_of(actor) is not None  # put back


class TestAccessor:
    def test_matches_shade(self):
        mesh = pv.Sphere()
        m = lm.Material(ambient=0.1, diffuse=0.5, specular=0.5, shininess=10)
        lights = [lm.AmbientLight(0.2), lm.PointLight((1, 2, 3))]
        got = mesh.lightmodel.shade(m, lights, eye=(0, 0, 4))
        want = lm.shade(mesh.points, mesh.point_data["Normals"], m, lights, eye=(0, 0, 4))
        np.testing.assert_allclose(got, want)

    def test_camera_and_camera_lights(self):
        mesh = pv.Plane(direction=(0, 0, 1))
        cam = pv.Camera()
        cam.position, cam.focal_point = (0, 0, 5), (0, 0, 0)
        head = lm.DirectionalLight((0, 0, -1), frame="camera")
        colours = mesh.lightmodel.shade(lm.Material(diffuse=0.5), head, camera=cam)
        assert colours == pytest.approx(np.full((mesh.n_points, 3), 0.5))

    def test_volumetric_dataset(self):
        grid = pv.ImageData(dimensions=(4, 4, 4))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            colours = grid.lightmodel.shade(eye=(10, 10, 10))
        assert colours.shape == (64, 3) and np.all(np.isfinite(colours))

    def test_needs_a_viewer(self):
        with pytest.raises(ValueError, match="eye"):
            pv.Sphere().lightmodel.shade()


def test_close_releases_observers():
    pl = offscreen_plotter()
    actor = pl.lightmodel.add_mesh(pv.Sphere(), shading="gouraud", backend="numpy")
    pl.screenshot(return_img=True)
    renderer = pl.renderer
    assert renderer.HasObserver("StartEvent")
    pl.close()
    assert lm.lighting_of(actor) is None


class TestForwarding:
    """``pl.lightmodel.add_mesh``/``apply`` take every keyword of ``lm.apply``, with its defaults."""

    def test_every_keyword_of_apply(self):
        import inspect

        from lightmodel_pyvista.component import APPLY_KEYWORDS, LightModelComponent

        apply_params = inspect.signature(lm.apply).parameters
        assert set(APPLY_KEYWORDS) == set(apply_params) - {"actor", "renderer"}
        for method in (LightModelComponent.add_mesh, LightModelComponent.apply):
            params = inspect.signature(method).parameters
            for name in APPLY_KEYWORDS:
                assert params[name].default == apply_params[name].default, (method, name)

    def test_default_shading_is_apply_s(self, plotter):
        import inspect

        actor = plotter.lightmodel.add_mesh(pv.Sphere())
        assert lm.lighting_of(actor).shading == inspect.signature(lm.apply).parameters["shading"].default

    def test_tolerance_and_color_space_reach_apply(self, plotter):
        actor = plotter.lightmodel.add_mesh(pv.Sphere(), smooth_shading=True, shading="auto", tolerance=3.5,
                                            color_space="linear", backend="numpy")
        lit = lm.lighting_of(actor)
        assert lit.tolerance == 3.5 and lit.color_space == "linear" and lit.backend == "numpy"

    def test_apply_rejects_unknown_keywords(self, plotter):
        actor = plotter.add_mesh(pv.Sphere())
        with pytest.raises(TypeError, match="shadin"):
            plotter.lightmodel.apply(actor, shadin="phong")
        assert lm.lighting_of(actor) is None


@pytest.mark.parametrize("bad", [dict(shading="smooth"), dict(backend="gpu"), dict(color_space="cmyk"),
                                 dict(material="not a material"), dict(shading="auto", tolerance=-1.0)])
def test_failed_add_mesh_leaves_no_actor(plotter, bad):
    plotter.add_mesh(pv.Cube(center=(3, 0, 0)))
    actors = dict(plotter.renderer.actors)
    bars = dict(plotter.scalar_bars)
    props = plotter.renderer.GetViewProps().GetNumberOfItems()
    mesh = pv.Sphere()
    mesh["z"] = mesh.points[:, 2]
    with pytest.raises((TypeError, ValueError)):
        plotter.lightmodel.add_mesh(mesh, scalars="z", **bad)  # scalars: add_mesh adds a scalar bar too
    assert dict(plotter.renderer.actors) == actors
    assert dict(plotter.scalar_bars) == bars
    assert plotter.renderer.GetViewProps().GetNumberOfItems() == props
    assert plotter.lightmodel.actors == ()
