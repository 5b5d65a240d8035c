"""What lightmodel does per frame, and what it skips: the skips never leave a stale picture.

Per render, the drop-in reads VTK's state again only where VTK's modification times say it
changed (``Lighting._read_at``), the shader backend reads the camera only where its times
changed, and both skip hidden actors. Each test here makes a change those shortcuts must
see and compares the next frame with a fresh ``lm.apply`` made after the change (pixel for
pixel), or with the value worked by hand. The fragment block takes VTK's normal as VTK
normalised it where VTK's source says so (``LM_UNIT_N``): tested on its source and on zero
normals, where that normal is NaN.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
import vtk

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter
from tests.support.scenes import plane_scene


def _scene(smooth: bool):
    mesh = pv.Sphere(theta_resolution=20, phi_resolution=20)
    mesh["z"] = mesh.points[:, 2]
    pl = offscreen_plotter((80, 80))
    actor = pl.add_mesh(mesh, scalars="z", cmap="viridis", show_scalar_bar=False, specular=0.5,
                        specular_power=15, smooth_shading=smooth)
    pl.camera_position = [(0, -2.5, 1.5), (0, 0, 0), (0, 0, 1)]
    return pl, actor, mesh


def _hide_change_show(pl, actor, mesh):
    actor.visibility = False
    pl.render_window.Render()  # skipped for the hidden actor
    actor.prop.color = "tab:red"
    actor.prop.specular = 1.0
    actor.mapper.SetScalarVisibility(False)
    actor.visibility = True


def _light_recoloured(pl, actor, mesh):
    light = pl.renderer.lights[0]
    light.diffuse_color = (1.0, 0.2, 0.1)
    light.specular_color = (0.1, 0.2, 1.0)


def _mesh_swapped(pl, actor, mesh):
    actor.mapper.SetInputData(pv.Sphere(theta_resolution=20, phi_resolution=20, center=(0.1, 0, 0)))


def _camera_moved(pl, actor, mesh):
    pl.camera.azimuth = 40


def _actor_turned(pl, actor, mesh):
    actor.orientation = (0, 0, 70)


CHANGES = {
    "hidden, changed, shown": _hide_change_show,
    "light recoloured": _light_recoloured,
    "mesh swapped": _mesh_swapped,
    "camera moved": _camera_moved,
    "actor turned": _actor_turned,
}


@pytest.mark.parametrize("smooth", [True, False], ids=["smooth shading (a pipeline)", "flat (the mesh itself)"])
@pytest.mark.parametrize("name", list(CHANGES))
def test_a_change_between_quiet_frames_shows_at_the_next(name, smooth):
    """Several unchanged frames first (the shortcuts taken), then the change: the next frame is
    the frame of an ``lm.apply`` made after the change, and differs from the frame before."""
    change = CHANGES[name]
    pl, actor, mesh = _scene(smooth)
    lm.apply(actor)
    for _ in range(3):
        before = grab(pl)
    change(pl, actor, mesh)
    later = grab(pl)
    pl.close()

    pl, actor, mesh = _scene(smooth)
    change(pl, actor, mesh)
    lm.apply(actor)
    first = grab(pl)
    pl.close()
    assert not np.array_equal(later, before), "the change shows"
    assert np.array_equal(later, first)


def test_sync_reads_a_hidden_actor_without_rendering():
    pl, actor, _mesh = _scene(False)
    actor.mapper.SetScalarVisibility(False)
    lit = lm.apply(actor)
    grab(pl)
    actor.visibility = False
    actor.prop.color = (0.2, 0.4, 0.6)
    pl.render_window.Render()
    assert lit.material.kd != pytest.approx(np.multiply(actor.prop.diffuse, (0.2, 0.4, 0.6)))  # skipped
    lit.sync()
    assert lit.material.kd == pytest.approx(np.multiply(actor.prop.diffuse, (0.2, 0.4, 0.6)))
    pl.close()


def _fragment_source(pl, actor) -> str:
    grab(pl)  # the first render makes the mapper's OpenGL mapper
    poly = lm.lighting_of(actor).implementation._poly
    sources: list[str] = []

    @vtk.calldata_type(vtk.VTK_OBJECT)
    def on_shader(_obj, _event, program):
        sources.append(program.GetFragmentShader().GetSource())

    tag = poly.AddObserver(vtk.vtkCommand.UpdateShaderEvent, on_shader)
    grab(pl)
    poly.RemoveObserver(tag)
    return sources[-1]


def test_vtk_normal_taken_as_vtk_normalised_it_only_where_it_did():
    """Point normals: VTK's Normal::Impl normalises, and the block takes its normal as it is.
    Without point normals (flat faces from derivatives) the define is absent: lightmodel
    normalises."""
    pl = offscreen_plotter((40, 40))
    smooth = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    lm.apply(smooth)
    src = _fragment_source(pl, smooth)
    assert "#define LM_UNIT_N 1" in src
    assert src.index("normalize(normalVCVSOutput);") < src.index("#define LM_UNIT_N 1")
    pl.close()
    pl = offscreen_plotter((40, 40))
    bare = pv.Sphere()
    bare.clear_data()  # no point normals: VTK takes the face's from derivatives
    flat = pl.add_mesh(bare)
    flat.prop.interpolation = "phong"  # VTK's Phong without point normals
    lm.apply(flat)
    assert "#define LM_UNIT_N" not in _fragment_source(pl, flat)
    pl.close()


def _zero_normal_plane():
    pl = offscreen_plotter((60, 60))
    pl.remove_all_lights()
    pl.add_light(pv.Light(position=(0, 0, 1), focal_point=(0, 0, 0), light_type="scene light"))
    actor = pl.add_mesh(plane_scene(True), color="white", ambient=0.3, diffuse=0.8, specular=0.5,
                        specular_power=10)
    pl.camera_position = [(0, 0, 3), (0, 0, 0), (0, 1, 0)]
    return pl, actor


def test_zero_normals_light_nothing_but_the_ambient():
    """VTK normalises a zero normal to NaN; lightmodel's N.L > 0 tests turn it into no diffuse and
    no specular light: ka·ΣLa everywhere (0.3 of white under an ambient light of 1), never black,
    never a NaN."""
    pl, actor = _zero_normal_plane()
    lm.apply(actor, lm.Material(ambient=0.3, diffuse=0.8, specular=0.5, shininess=10),
             [lm.AmbientLight(1.0), lm.DirectionalLight((0, 0, -1))], shading="phong")
    src = _fragment_source(pl, actor)
    img = grab(pl).astype(float)
    pl.close()
    assert "#define LM_UNIT_N 1" in src
    centre = img[20:40, 20:40, :3]
    assert (np.abs(centre - round(0.3 * 255)) <= 1).all(), np.unique(centre)


def test_zero_normals_in_the_drop_in_draw_as_vtk_draws_them():
    pl, actor = _zero_normal_plane()
    vtk_img = grab(pl)
    lm.apply(actor)
    img = grab(pl)
    pl.close()
    assert np.abs(img.astype(int) - vtk_img).max() <= 1


def test_nothing_observes_a_frame_end_once_the_program_compiled():
    """The window's EndEvent is observed only until the first render compiled the program (and
    again when a VTK error arrives): a quiet frame runs no lightmodel code at its end."""
    pl, actor, _mesh = _scene(True)
    win = pl.render_window
    grab(pl)
    before = win.HasObserver("EndEvent")
    lm.apply(actor)
    assert win.HasObserver("EndEvent") == before  # armed at a render's start, until its end
    grab(pl)
    grab(pl)
    assert win.HasObserver("EndEvent") == before
    pl.close()


def test_a_program_failing_after_quiet_frames_is_still_caught(monkeypatch):
    """Once nothing observes the frame's end, a later variant that does not compile (here: a
    light added, so a new program) is still found at the end of that render: VTK's error arms the
    check. Another backend then draws the actor, as at a first-frame failure."""
    import dataclasses

    import lightmodel.backends.shader as shader_mod

    pl, actor, _mesh = _scene(True)
    lit = lm.apply(actor)
    for _ in range(3):
        grab(pl)
    real = shader_mod.assemble

    def broken(key):
        a = real(key)
        a["replacements"] = [dataclasses.replace(r, code=r.code + "\n  this_does_not_compile;\n")
                             if r.stage == "fragment" and r.tag == "//VTK::Light::Impl" else r
                             for r in a["replacements"]]
        return a

    monkeypatch.setattr(shader_mod, "assemble", broken)
    pl.add_light(pv.Light(position=(1, 1, 1), light_type="scene light"))
    with pytest.warns(RuntimeWarning, match="did not compile"):
        img = grab(pl)
    assert lit.backend in ("numpy", "vtk")  # the shader gave way (lm.apply's fallback order)
    assert img.std() > 5  # drawn, not blank
    pl.close()
