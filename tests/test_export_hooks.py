"""When lightmodel's export hooks are installed, and what uninstalling them takes off (lightmodel.export).

Importing lightmodel changes nothing outside it; the first successful ``lm.apply``
installs the hooks, so a script that applies and then exports still gets its bake.
Uninstalling removes lightmodel's own layer only: a wrapper another plugin put on
top stays, and lightmodel's, under it, calls straight through. lightmodel's
warnings name the user's line, also when trame's code raised them.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import warnings

import pytest
import pyvista as pv

import lightmodel as lm
from lightmodel import export, lighting
from tests.support.render import require_gl


def _colour_attribute(path) -> bool:
    doc = json.loads(path.read_text())
    return "COLOR_0" in doc["meshes"][0]["primitives"][0]["attributes"]


def test_import_changes_nothing_and_the_first_apply_installs(tmp_path):
    """In a fresh process: `import lightmodel` leaves pyvista, trame and sys.meta_path untouched; lm.apply hooks."""
    require_gl()
    code = textwrap.dedent(
        f"""
        import sys
        import pyvista as pv
        before = (pv.BasePlotter.__dict__["export_gltf"], list(sys.meta_path))
        import lightmodel as lm
        import lightmodel.export, lightmodel.lighting
        print("UNTOUCHED", (pv.BasePlotter.__dict__["export_gltf"], list(sys.meta_path)) == before)
        from trame_vtk.modules.vtk.protocols.local_rendering import vtkWebLocalRendering as P
        print("TRAME UNTOUCHED", not hasattr(P.get_view_state, "_lightmodel_original"))
        pl = pv.Plotter(off_screen=True, window_size=(64, 64))
        lm.apply(pl.add_mesh(pv.Sphere()))
        print("HOOKED", hasattr(pv.BasePlotter.export_gltf, "_lightmodel_original"),
              hasattr(P.get_view_state, "_lightmodel_original"))
        import warnings
        warnings.simplefilter("ignore")
        pl.export_gltf({str(tmp_path / "scene.gltf")!r})
        pl.close()
        """
    )
    env = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "UNTOUCHED True" in proc.stdout
    assert "TRAME UNTOUCHED True" in proc.stdout
    assert "HOOKED True True" in proc.stdout
    assert _colour_attribute(tmp_path / "scene.gltf")  # baked: the script never imported the plugin


def test_a_failed_apply_installs_nothing(monkeypatch):
    installed = []
    monkeypatch.setattr(export, "install_export_hooks", lambda: installed.append(True))
    with pytest.raises(TypeError):
        lm.apply("not an actor")
    assert installed == []


def test_uninstalling_under_another_plugin_makes_lightmodel_a_pass_through(plotter, tmp_path):
    """A plugin wrapped lightmodel's wrapper: uninstalling keeps the plugin, and lightmodel bakes nothing."""
    export.install_export_hooks()
    ours = pv.BasePlotter.__dict__["export_gltf"]
    pyvistas = ours._lightmodel_original
    calls = []

    def plugin(self, *args, **kwargs):  # another plugin's wrapper, installed after lightmodel's
        calls.append(self)
        return ours(self, *args, **kwargs)

    pv.BasePlotter.export_gltf = plugin
    try:
        lm.apply(plotter.add_mesh(pv.Sphere(theta_resolution=8, phi_resolution=8)))
        export._WARNED.clear()
        export.uninstall_export_hooks()
        assert pv.BasePlotter.__dict__["export_gltf"] is plugin
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            plotter.export_gltf(str(tmp_path / "off.gltf"))
        assert calls == [plotter]  # the plugin's code still runs
        assert not _colour_attribute(tmp_path / "off.gltf")  # and lightmodel's bakes nothing
        assert not any("lightmodel" in str(w.message) for w in caught)
        export.install_export_hooks()
        assert pv.BasePlotter.__dict__["export_gltf"] is plugin  # switched back on, not wrapped again
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            plotter.export_gltf(str(tmp_path / "on.gltf"))
        assert calls == [plotter, plotter] and _colour_attribute(tmp_path / "on.gltf")
    finally:
        pv.BasePlotter.export_gltf = ours  # the plugin takes itself off
    export.uninstall_export_hooks()  # lightmodel's on top again: pyvista's own comes back
    assert pv.BasePlotter.__dict__["export_gltf"] is pyvistas
    assert export._AFTER_IMPORT not in sys.meta_path
    export.install_export_hooks()


def test_the_export_warning_names_the_users_line(plotter, tmp_path):
    """Raised inside pyvista (glTF) and inside trame (vtk.js), the warning points at this file
    (color_space="linear": what vtk.js pages cannot draw live, so both exports bake and warn)."""
    lm.apply(plotter.add_mesh(pv.Sphere(theta_resolution=8, phi_resolution=8)), color_space="linear")
    export._WARNED.clear()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        plotter.export_gltf(str(tmp_path / "a.gltf"))
        plotter.export_vtksz(str(tmp_path / "a.vtksz"))
    ours = [w for w in caught if str(w.message).startswith("lightmodel:")]
    assert len(ours) == 2
    assert [w.filename for w in ours] == [__file__, __file__]


def test_the_vtk_kind_warning_names_the_users_line(plotter):
    lighting._WARNED.clear()
    text = plotter.add_text("label")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        lm.apply(text)
    (w,) = [w for w in caught if "drawn by VTK's own lighting" in str(w.message)]
    assert w.filename == __file__
