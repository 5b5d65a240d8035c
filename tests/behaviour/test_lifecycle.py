"""A lifecycle that cannot leak: attach completes or undoes everything, detach leaves nothing.

Failures are injected at each step of attaching and updating both backends; the
plotter must then be exactly as it was: the actor's mapper and property (and its
interpolation), the renderer's actors and view props, the observers of the
renderer, its window and the mapper, the actor's shader replacements and custom
uniforms. After ``pl.remove_actor``, ``pl.clear`` and ``pl.close`` nothing of
lightmodel's is left, in the style of pyvista's own garbage-collection check.
"""

from __future__ import annotations

import gc
import warnings

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter

MAT = lm.Material(ambient=0.1, diffuse=0.7, specular=0.3, shininess=20)
LIGHTS = [lm.AmbientLight(0.2), lm.PointLight((2.0, 3.0, 4.0))]


def observers(obj) -> int:
    """How many observers ``obj`` has (VTK tags count up from 1; removed ones answer None)."""
    probe = obj.AddObserver("NoEvent", lambda *a: None)
    obj.RemoveObserver(probe)
    return sum(obj.GetCommand(t) is not None for t in range(1, probe))


def state(pl, actor) -> dict:
    ren = pl.renderer
    sp = actor.GetShaderProperty()
    mapper = actor.GetMapper()
    return {
        "mapper": mapper.GetAddressAsString("vtkObject"),
        "property": actor.GetProperty().GetAddressAsString("vtkObject"),
        "interpolation": actor.GetProperty().GetInterpolation(),
        "lighting": actor.GetProperty().GetLighting(),
        "actors": ren.GetActors().GetNumberOfItems(),
        "view props": ren.GetViewProps().GetNumberOfItems(),
        "renderer observers": observers(ren),
        "window observers": observers(pl.ren_win),
        "mapper observers": observers(mapper),
        "uniforms": sp.GetFragmentCustomUniforms().GetNumberOfUniforms()
        + sp.GetVertexCustomUniforms().GetNumberOfUniforms(),
        "replacements": {k: len(v) for k, v in getattr(actor, "_shader_replacements", {}).items() if v},
        "lighting_of": lm.lighting_of(actor),
    }


def _scene():
    pl = offscreen_plotter((96, 96))
    actor = pl.add_mesh(pv.Sphere(theta_resolution=16, phi_resolution=16), smooth_shading=True)
    pl.render()
    return pl, actor


class Boom(RuntimeError):
    pass


SHADER_STEPS = ["_check_actor", "plan", "assemble", "add_replacement", "ShaderBackend._set_view_uniforms",
                "ShaderBackend._observe", "ShaderBackend._hook_poly_mapper"]
NUMPY_STEPS = ["_surface_of", "NumpyBackend._build_geometry", "NumpyBackend._mapped_colors",
               "NumpyBackend._make_mapper", "NumpyBackend._sync_property", "NumpyBackend._evaluate",
               "NumpyBackend.refresh", "draw_through"]


def _inject(monkeypatch, module, step, when=None):
    """Make ``module.step`` raise (only for calls where ``when(*args)`` holds, if given)."""
    target = module
    name = step
    if "." in step:
        cls, name = step.split(".")
        target = getattr(module, cls)
    real = getattr(target, name)

    def boom(*a, **k):
        if when is None or when(*a, **k):
            raise Boom(step)
        return real(*a, **k)

    monkeypatch.setattr(target, name, boom)


def _flat(*a, **k):
    """The call is for the new (flat) settings: a shading argument, or a backend whose shading is flat."""
    return "flat" in a or getattr(a[0], "shading", None) == "flat" if a else False


@pytest.mark.parametrize("step", SHADER_STEPS)
def test_a_failed_shader_attach_leaves_the_plotter_as_it_was(monkeypatch, step):
    import lightmodel.backends.shader as mod

    pl, actor = _scene()
    before = state(pl, actor)
    _inject(monkeypatch, mod, step)
    with pytest.raises(Boom):
        lm.apply(actor, MAT, LIGHTS, backend="shader")
    assert state(pl, actor) == before
    monkeypatch.undo()
    lm.apply(actor, MAT, LIGHTS, backend="shader")  # and it works afterwards
    pl.render()
    lm.remove(actor)
    assert state(pl, actor) == before
    pl.close()


@pytest.mark.parametrize("step", NUMPY_STEPS)
def test_a_failed_numpy_attach_leaves_the_plotter_as_it_was(monkeypatch, step):
    import lightmodel.backends.numpy as mod

    pl, actor = _scene()
    before = state(pl, actor)
    _inject(monkeypatch, mod, step)
    with pytest.raises(Boom):
        lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    assert state(pl, actor) == before
    pl.close()


@pytest.mark.parametrize("backend,step", [("shader", "ShaderBackend._install"), ("shader", "plan"),
                                          ("numpy", "NumpyBackend._evaluate"),
                                          ("numpy", "NumpyBackend._build_geometry")])
def test_a_failed_update_keeps_the_lighting_that_was_there(monkeypatch, backend, step):
    import lightmodel.backends.numpy as npmod
    import lightmodel.backends.shader as shmod

    pl, actor = _scene()
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend=backend)
    pl.render()
    img = pl.screenshot(return_img=True)
    attached = state(pl, actor)
    _inject(monkeypatch, shmod if backend == "shader" else npmod, step, when=_flat)
    with pytest.raises(Boom):  # a structural change (shading) goes through the failing step
        lm.apply(actor, MAT.replace(specular=0.9), LIGHTS, shading="flat", backend=backend)
    monkeypatch.undo()
    assert lm.lighting_of(actor) is lit and lit.backend == backend and lit.shading == "gouraud"
    after = state(pl, actor)
    for k in ("actors", "view props", "renderer observers", "window observers", "uniforms", "replacements"):
        assert after[k] == attached[k], k
    pl.render()
    assert np.array_equal(pl.screenshot(return_img=True), img)
    pl.close()


def test_a_nan_point_on_the_numpy_backend_is_refused_cleanly():
    pl = offscreen_plotter((96, 96))
    mesh = pv.Sphere()
    mesh.points[3] = np.nan
    actor = pl.add_mesh(mesh, smooth_shading=True)
    pl.render()
    before = state(pl, actor)
    with pytest.raises(ValueError, match="points"):
        lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    assert state(pl, actor) == before
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pl.render()  # no Traceback from an observer left behind
    pl.close()


@pytest.mark.parametrize("backend", ["shader", "numpy"])
@pytest.mark.parametrize("how", ["remove_actor", "clear"])
def test_a_removed_actor_leaves_nothing_behind(backend, how):
    pl = offscreen_plotter((96, 96))
    mesh = pv.Sphere()
    mesh["z"] = mesh.points[:, 2]
    actor = pl.add_mesh(mesh, scalars="z", smooth_shading=True)
    pl.render()
    empty_observers = observers(pl.renderer)
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend=backend)
    pl.ren_win.Render()
    assert pl.scalar_bars
    if how == "remove_actor":
        pl.remove_actor(actor)
    else:
        pl.clear()
    pl.ren_win.Render()  # (pyvista's render() does nothing before the first show)
    assert lm.lighting_of(actor) is None and lit.backend is None
    assert pl.renderer.GetActors().GetNumberOfItems() == 0  # no ghost back-face actor
    assert observers(pl.renderer) <= empty_observers
    assert not pl.scalar_bars  # the scalar bar followed the user's mapper
    assert actor.GetMapper() is lit.user_mapper
    pl.close()


@pytest.mark.parametrize("backend", ["shader", "numpy"])
def test_closing_the_plotter_keeps_no_vtk_object_alive(backend):
    """pyvista's own check: after close and a collection, no VTK object made since is still referenced."""

    def is_vtk(o):
        try:
            return type(o).__name__.startswith("vtk")
        except ReferenceError:  # pragma: no cover
            return False

    gc.collect()
    before = {id(o) for o in gc.get_objects() if is_vtk(o)}
    pl = offscreen_plotter((96, 96))
    actor = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend=backend)
    lm.apply(pl.add_mesh(pv.Cube(center=(2, 0, 0))))
    pl.render()
    pl.close()
    del actor, pl
    gc.collect()
    after = [type(o).__name__ for o in gc.get_objects() if is_vtk(o) and id(o) not in before]
    assert after == []


def test_no_class_per_apply():
    pl, actor = _scene()
    classes = set()
    for k in range(20):
        lit = lm.apply(actor, MAT.replace(shininess=10 + k), LIGHTS, shading="gouraud", backend="numpy")
        classes.add(type(lit.implementation._prop))
        lm.remove(actor)
    assert len(classes) == 1
    pl.close()


def test_a_link_failure_moves_the_actor_and_lighting_of_says_where(broken_fragment_shader):
    """A shader that does not link at its first render: NumPy draws it, and lighting_of says so."""
    pl, actor = _scene()
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud")
    assert lit.backend == "shader"
    with pytest.warns(RuntimeWarning, match="did not compile"):
        pl.ren_win.Render()
    assert lm.lighting_of(actor) is lit and lit.backend == "numpy"
    img = pl.screenshot(return_img=True)
    assert img.mean() > 5
    pl.close()


# --------------------------------------------------------------------------- leaving the renderer
def _numpy_or_shader_actor(pl, backend):
    mesh = pv.Sphere(theta_resolution=12, phi_resolution=12)
    mesh["z"] = mesh.points[:, 2]
    actor = pl.add_mesh(mesh, scalars="z", smooth_shading=True)
    lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend=backend)
    return actor


@pytest.mark.parametrize("backend", ["shader", "numpy"])
@pytest.mark.parametrize("how", ["remove_actor", "clear", "RemoveActor"])
def test_leaving_the_renderer_releases_at_once_without_a_render(backend, how):
    """No render after the removal: the observers, the back-face actor and the binding are gone at once."""
    from lightmodel.bindings import bound, key

    pl = offscreen_plotter((64, 64))
    mesh = pv.Sphere(theta_resolution=12, phi_resolution=12)
    actor = pl.add_mesh(mesh, smooth_shading=True)
    if backend == "numpy":
        pl.render()  # whether it rendered before or not makes no difference; test both backends' paths
    empty = {"renderer": observers(pl.renderer), "window": observers(pl.ren_win),
             "props": observers(pl.renderer.GetViewProps())}
    user_prop, user_mapper = actor.GetProperty(), actor.GetMapper()
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend=backend)
    address = key(actor)
    assert observers(pl.renderer.GetViewProps()) == empty["props"] + 1
    {"remove_actor": lambda: pl.remove_actor(actor), "clear": pl.clear,
     "RemoveActor": lambda: pl.renderer.RemoveActor(actor)}[how]()
    assert bound(address) is None and lm.lighting_of(actor) is None and lit.backend is None
    assert pl.renderer.GetActors().GetNumberOfItems() == 0  # no back-face actor left
    assert observers(pl.renderer) == empty["renderer"]
    assert observers(pl.ren_win) == empty["window"]
    assert observers(pl.renderer.GetViewProps()) == empty["props"]
    assert actor.GetProperty() is user_prop and actor.GetMapper() is user_mapper
    assert actor.GetShaderProperty().GetFragmentCustomUniforms().GetNumberOfUniforms() == 0
    assert not {k: v for k, v in getattr(actor, "_shader_replacements", {}).items() if v}
    pl.close()


@pytest.mark.parametrize("backend", ["shader", "numpy", "vtk"])
@pytest.mark.parametrize("rendered", [True, False])
def test_closing_frees_the_binding_and_every_vtk_object(backend, rendered):
    """pl.close, rendered or never: nothing of lightmodel's is referenced; the actor itself is deleted."""
    from lightmodel.bindings import bound, key

    gc.collect()
    pl = offscreen_plotter((64, 64))
    if backend == "vtk":
        actor = pl.add_text("lightmodel")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            lm.apply(actor)
    else:
        actor = _numpy_or_shader_actor(pl, backend)
    assert lm.lighting_of(actor).backend == backend  # the return value was not kept
    if rendered:
        pl.screenshot(return_img=True)
    address = key(actor)
    deleted = []
    actor.AddObserver("DeleteEvent", lambda *_: deleted.append(True))
    pl.close()
    assert bound(address) is None
    del actor, pl
    gc.collect()
    assert deleted == [True]


def test_an_actor_added_back_is_drawn_by_vtk_until_applied_again():
    """The decision: removal is lm.remove. Added back, VTK draws it (pixel for pixel) and lighting_of is None."""
    pl = offscreen_plotter((64, 64))
    actor = pl.add_mesh(pv.Sphere(theta_resolution=12, phi_resolution=12), smooth_shading=True, specular=0.5)
    vtk_image = pl.screenshot(return_img=True)
    lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    lit_image = grab(pl)
    assert not np.array_equal(lit_image, vtk_image)
    pl.remove_actor(actor)
    pl.add_actor(actor)
    assert lm.lighting_of(actor) is None
    assert np.array_equal(grab(pl), vtk_image)
    lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    assert np.array_equal(grab(pl), lit_image)
    pl.close()


def test_lighting_of_answers_without_the_return_value_for_every_kind():
    """Strongly held while the prop is in its renderer: shader, NumPy, and the kinds left to VTK."""
    pl = offscreen_plotter((64, 64))
    kinds = {
        "shader": pl.add_mesh(pv.Sphere(theta_resolution=8, phi_resolution=8)),
        "numpy": pl.add_mesh(pv.Cube(center=(2, 0, 0))),
        "vtk": pl.add_mesh(pv.Sphere(center=(4, 0, 0)), pbr=True),
        "text": pl.add_text("a label"),
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for kind, prop in kinds.items():
            lm.apply(prop, backend="numpy" if kind == "numpy" else "auto")
    gc.collect()
    assert {k: lm.lighting_of(p).backend for k, p in kinds.items()} == {
        "shader": "shader", "numpy": "numpy", "vtk": "vtk", "text": "vtk"}
    pl.screenshot(return_img=True)
    pl.remove_actor(kinds["text"])
    assert lm.lighting_of(kinds["text"]) is None and lm.lighting_of(kinds["vtk"]).backend == "vtk"
    pl.close()


def test_renderer_must_hold_the_actor():
    """renderer= another viewport: ValueError naming both, and nothing changed."""
    pl = offscreen_plotter((64, 64), shape=(1, 2))
    pl.subplot(0, 0)
    actor = pl.add_mesh(pv.Sphere(theta_resolution=8, phi_resolution=8))
    other = pl.renderers[1]
    before, other_observers = state(pl, actor), observers(other)
    with pytest.raises(ValueError, match="does not hold the actor") as info:
        lm.apply(actor, renderer=other)
    assert other.GetAddressAsString("vtkObject") in str(info.value)
    assert actor.GetAddressAsString("vtkObject") in str(info.value)
    assert state(pl, actor) == before and observers(other) == other_observers
    assert lm.lighting_of(lm.apply(actor, renderer=pl.renderers[0]).actor).renderer is pl.renderers[0]
    pl.close()
