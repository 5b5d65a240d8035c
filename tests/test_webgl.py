"""lightmodel's shaders for vtk.js pages (lightmodel.webgl), without a browser.

The browser itself is in tests/behaviour/test_browser_live.py; here: vtk.js's
coordinate shift rule, the light placement the replacement code gives (checked
against view coordinates computed from the camera and actor in NumPy), which
actors stay baked and why, and what the serialiser sends on updates.
"""

from __future__ import annotations

import json
import re
import warnings
from types import SimpleNamespace

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from lightmodel import export, webgl
from lightmodel.transforms import vtk_to_numpy_matrix

MATERIAL = lm.Material(ambient=0.1, diffuse="tab:orange", specular=0.6, shininess=30)
LIGHTS = (lm.AmbientLight(0.2), lm.PointLight((2, 3, 4), specular="gold"),
          lm.DirectionalLight((1, 0, -1)), lm.DirectionalLight((0, 0, -1), intensity=0.3, frame="camera"))


class TestShiftScale:
    def test_small_mesh_near_the_origin_is_left_as_it_is(self):
        # d² = 3 (the unit cube): |log10(3)| < 3 and the centre is near
        np.testing.assert_array_equal(webgl.shift_scale([[0, 0, 0], [1, 1, 1]]), np.eye(4))

    @pytest.mark.parametrize("pts", [[[0, 0, 0], [40, 0, 0]],  # d² = 1600 > 1e3
                                     [[0, 0, 0], [0.01, 0.01, 0.01]],  # d² = 3e-4 < 1e-3
                                     [[5000, 0, 0], [5001, 1, 1]]])  # |c|²/d² > 1e6
    def test_far_from_unit_size_or_origin_is_shifted_and_scaled(self, pts):
        p = np.asarray(pts, dtype=float)
        lo, hi = p.min(0), p.max(0)
        r = hi - lo
        s = np.where(r > 0, 1 / np.where(r > 0, r, 1), 1.0)
        m = webgl.shift_scale(p)
        # each coordinate becomes (x - centre) / range, a zero range keeping scale 1
        np.testing.assert_allclose((m @ np.c_[p, np.ones(len(p))].T).T[:, :3], (p - (lo + hi) / 2) * s)

    def test_empty(self):
        np.testing.assert_array_equal(webgl.shift_scale(np.zeros((0, 3))), np.eye(4))


def _scene(plotter, mesh=None, shading="phong", lights=LIGHTS, **apply):
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24) if mesh is None else mesh
    actor = plotter.add_mesh(mesh, smooth_shading=True)
    lm.apply(actor, MATERIAL, lights, shading=shading, **apply)
    plotter.camera_position = [(0, -4, 2), (0, 0, 0), (0, 0, 1)]
    plotter.render()
    return actor


_VEC4 = re.compile(r"lm_(\w+)\[(\d+)\]\[0\]\.xyz = \(MCVCMatrix \* vec4\(([^)]*)\)\)\.xyz;")
_VEC3 = re.compile(r"lm_(\w+)\[(\d+)\]\[0\]\.xyz = lm_normalize\(mat3\(MCVCMatrix\) \* vec3\(([^)]*)\)\);")


def _placed(code, mcvc):
    """What the page computes for each light vector, with vtk.js's MCVCMatrix given."""
    out = {}
    for m in _VEC4.finditer(code):
        out[(m.group(1), int(m.group(2)))] = (mcvc @ np.array([float(x) for x in m.group(3).split(",")]))[:3]
    for m in _VEC3.finditer(code):
        v = mcvc[:3, :3] @ np.array([float(x) for x in m.group(3).split(",")])
        out[(m.group(1), int(m.group(2)))] = v / np.linalg.norm(v)
    return out


#: Where each shading's lights are summed in vtk.js: (stage, tag) of the replacement
LIGHT_STAGE = {"phong": ("Fragment", webgl._LM_LIGHT), "flat": ("Fragment", webgl._LM_LIGHT),
               "gouraud": ("Vertex", "//VTK::Light::Impl")}


def _code(actor, stage, tag):
    (code,) = [r["replacementValue"] for r in webgl.replacements(actor, lm.lighting_of(actor))
               if r["shaderType"] == stage and r["originalValue"] == tag]
    return code


@pytest.mark.parametrize("shading", ["phong", "gouraud"])
@pytest.mark.parametrize("big", [False, True])
def test_world_lights_reach_view_coordinates_through_vtkjs_matrices(plotter, big, shading):
    """A mesh vtk.js shifts and scales (big) on a turned, scaled, mirrored actor: the constants times
    the MCVCMatrix vtk.js passes (view · model · shift-scale⁻¹) give the light vectors lightmodel's
    desktop shader gets (view · world light), in the stage that sums the lights (Gouraud: the vertex
    stage)."""
    mesh = pv.Sphere(radius=60.0 if big else 1.0, center=(300.0, 0, 0) if big else (0, 0, 0))
    actor = _scene(plotter, mesh, shading=shading)
    actor.scale = (-1.5, 1.0, 2.0)
    actor.orientation = (10, 20, 30)
    actor.position = (1, 2, 3)
    plotter.reset_camera()
    plotter.render()
    ss = webgl.shift_scale(mesh.points)
    assert (ss != np.eye(4)).any() == big
    code = _code(actor, *LIGHT_STAGE[shading])
    view = vtk_to_numpy_matrix(plotter.camera.GetViewTransformMatrix())
    model = vtk_to_numpy_matrix(actor.GetMatrix())
    placed = _placed(code, view @ model @ np.linalg.inv(ss))
    point = (view @ np.append(LIGHTS[1].position, 1))[:3]
    towards = view[:3, :3] @ -np.asarray(LIGHTS[2].direction, float)
    np.testing.assert_allclose(placed[("pt", 0)], point, rtol=1e-6, atol=1e-6 * np.abs(point).max())
    np.testing.assert_allclose(placed[("dir", 0)], towards / np.linalg.norm(towards), atol=1e-7)
    # the camera headlight is a constant: no per-frame code for it, towards +z in view coordinates
    assert ("dir", 1) not in placed
    (arrays,) = re.findall(r"mat4 lm_dir\[2\] = mat4\[2\]\((.*)\);", code)
    headlight = [float(x) for x in re.findall(r"mat4\(([^)]*)\)", arrays)[1].split(",")]
    np.testing.assert_array_equal(headlight[:3], [0, 0, 1])


#: What each shading adds to vtk.js's shaders, in the order the replacements apply
_FS = [("Fragment", "//VTK::PositionVC::Dec"), ("Fragment", "//VTK::Light::Impl")]
_HIDE = ("Vertex", "//VTK::PositionVC::Impl")  # beside its twin, the live actor hides without WebGL2
TAGS = {
    "phong": [*_FS, ("Fragment", webgl._VERTEX_VC), ("Fragment", webgl._LM_LIGHT)],
    "flat": [*_FS, ("Fragment", "//VTK::UniformFlow::Impl"), ("Fragment", webgl._VERTEX_VC),
             ("Fragment", webgl._LM_LIGHT)],
    "gouraud": [*_FS, ("Fragment", webgl._VERTEX_VC), ("Vertex", "//VTK::Light::Dec"),
                ("Vertex", "//VTK::Light::Impl"), ("Vertex", webgl._VS_NORMALS), ("Fragment", webgl._LM_LIGHT)],
}


@pytest.mark.parametrize("twinned", [False, True])
@pytest.mark.parametrize("shading", sorted(TAGS))
def test_code_is_guarded_for_webgl2_and_safe_for_vtkjs(plotter, shading, twinned):
    actor = _scene(plotter, shading=shading)
    reps = webgl.replacements(actor, lm.lighting_of(actor), twinned=twinned)
    assert [(r["shaderType"], r["originalValue"]) for r in reps] == TAGS[shading] + [_HIDE] * twinned
    for r in reps:
        assert r["replaceAll"] is False
        code = r["replacementValue"]
        # vtk.js's String.replace expands '$', and its WebGL2 rewrite replaces the word 'varying'
        assert "$" not in code and "varying" not in code
        assert code.count(r["originalValue"]) == 1  # the tag stays for what comes after
        if r["originalValue"] in ("//VTK::PositionVC::Dec", "//VTK::Light::Dec", "//VTK::Light::Impl"):
            assert "#if __VERSION__ >= 300" in code  # WebGL2 only
        if r["originalValue"] == "//VTK::PositionVC::Impl":
            assert "#if __VERSION__ < 300" in code  # WebGL1 only: hidden
    by_tag = {(r["shaderType"], r["originalValue"]): r["replacementValue"] for r in reps}
    # lightmodel's lighting replaces vtk.js's only in a lit WebGL2 program (vtk.js's view position
    # marks it); elsewhere vtk.js's own code is what is compiled
    switch = by_tag["Fragment", "//VTK::Light::Impl"]
    assert switch.index("#if __VERSION__ >= 300 && defined(LM_VERTEX_VC)") < switch.index(webgl._LM_LIGHT) < \
        switch.index("#else") < switch.index("//VTK::Light::Impl") < switch.index("#endif")
    assert by_tag["Fragment", webgl._VERTEX_VC].startswith("#if __VERSION__ >= 300\n#define LM_VERTEX_VC 1\n#endif\n")
    if shading == "flat":  # flat's derivatives are under LM_VERTEX_VC too
        assert by_tag["Fragment", "//VTK::UniformFlow::Impl"].startswith("#ifdef LM_VERTEX_VC\n")


def _declared(code, word):
    return set(re.findall(rf"^{word} vec3 (\w+);$", code, re.MULTILINE))


def test_gouraud_passes_both_sides_sums_from_the_vertex_stage(plotter):
    """Gouraud in vtk.js: lit per vertex where vtk.js uploads point normals (its normal line marks
    it), the four sums written by the vertex stage and read by the fragment stage, picked per side
    there."""
    actor = _scene(plotter, shading="gouraud")
    outs = _declared(_code(actor, "Vertex", "//VTK::Light::Dec"), "out")
    ins = _declared(_code(actor, "Fragment", "//VTK::PositionVC::Dec"), "in")
    assert outs == ins == {"lm_DfVSOutput", "lm_DbVSOutput", "lm_SfVSOutput", "lm_SbVSOutput"}
    vs = _code(actor, "Vertex", "//VTK::Light::Impl")
    assert vs.index("#ifdef LM_VS_NORMALS") < vs.index("vec3 N = lm_normalize(normalVCVSOutput);")
    assert all(f"{name} = " in vs for name in outs)  # written whether lit or not
    assert "#define LM_VS_NORMALS 1" in _code(actor, "Vertex", webgl._VS_NORMALS)
    fs = _code(actor, "Fragment", webgl._LM_LIGHT)
    assert "gl_FrontFacing ? lm_DfVSOutput : lm_DbVSOutput" in fs and "lm_specular" not in fs


def test_flat_takes_the_face_normal_from_derivatives(plotter):
    actor = _scene(plotter, shading="flat")
    assert "dFdx(vertexVC.xyz)" in _code(actor, "Fragment", "//VTK::UniformFlow::Impl")
    assert "#define LM_VERTEX_VC 1" in _code(actor, "Fragment", webgl._VERTEX_VC)
    assert "cross(lm_dPdx, lm_dPdy)" in _code(actor, "Fragment", webgl._LM_LIGHT)
    phong = _code(_scene(plotter, shading="phong"), "Fragment", webgl._LM_LIGHT)
    assert "lm_dPdx" not in phong


def test_mirrored_actor_flips_front_facing(plotter):
    actor = _scene(plotter)
    assert all(r["originalValue"] != "//VTK::Normal::Dec" for r in webgl.replacements(actor, lm.lighting_of(actor)))
    actor.scale = (-1, 1, 1)
    (mirror,) = [r for r in webgl.replacements(actor, lm.lighting_of(actor)) if r["originalValue"] == "//VTK::Normal::Dec"]
    assert "#define gl_FrontFacing (!gl_FrontFacing)" in mirror["replacementValue"]


@pytest.mark.parametrize("setup, reason", [
    (dict(shading="gouraud", backend="numpy"), "the NumPy backend"),
    (dict(shading="gouraud", color_space="linear"), "color_space='linear'"),
    (dict(color_space="linear"), "color_space='linear'"),
    (dict(lights=(lm.PointLight((0, 0, 1), frame="camera"),)), "a camera-frame point or spot light"),
])
def test_what_stays_baked_says_why(plotter, setup, reason):
    actor = _scene(plotter, **setup)
    lit = lm.lighting_of(actor)
    assert reason in webgl.why_baked(actor, lit)
    with pytest.raises(ValueError, match="cannot be drawn live"):
        webgl.replacements(actor, lit)
    assert webgl.view_specific_properties(actor) is None


@pytest.mark.parametrize("shading", ["gouraud", "phong", "flat", "vtk"])
def test_lines_stay_baked(plotter, shading):
    """vtk.js lights lines without lightmodel's normals (Gouraud's vertex stage would draw them black)."""
    spline = pv.Spline(np.c_[np.linspace(-1, 1, 20), np.sin(np.linspace(0, 3, 20)), np.zeros(20)], 40)
    actor = plotter.add_mesh(spline, line_width=4)
    lm.apply(actor, MATERIAL, LIGHTS, shading=shading)
    plotter.render()
    assert webgl.why_baked(actor, lm.lighting_of(actor)) == "lines (vtk.js draws them without lightmodel's normals)"
    assert webgl.view_specific_properties(actor) is None


def test_edges_stay_baked(plotter):
    actor = _scene(plotter)
    assert webgl.why_baked(actor, lm.lighting_of(actor)) is None
    actor.prop.show_edges = True
    assert webgl.why_baked(actor, lm.lighting_of(actor)) == "surface edges"


def test_serialiser_sends_replacements_once_and_again_when_they_change(plotter):
    """Deltas as trame-vtk sends them: the first push, nothing while unchanged, the new code after a
    change in Python, an empty value once the actor is baked or plain again."""
    actor = _scene(plotter)
    serializer = webgl._wrap(lambda parent, mapper, mid, ctx, depth: {"id": mid, "properties": {"a": 1}})
    first, update = SimpleNamespace(ignore_last_dependencies=True), SimpleNamespace(ignore_last_dependencies=False)
    mid = "test-mapper"
    try:
        sent = serializer(actor, actor.GetMapper(), mid, first, 1)["properties"]
        code = json.dumps(sent["viewSpecificProperties"])
        assert "ShaderReplacements" in code and sent["a"] == 1
        assert "viewSpecificProperties" not in serializer(actor, actor.GetMapper(), mid, update, 1)["properties"]
        lm.apply(actor, lm.Material(diffuse="tab:blue", specular=0.6, shininess=30), LIGHTS, shading="phong")
        again = serializer(actor, actor.GetMapper(), mid, update, 1)["properties"]["viewSpecificProperties"]
        assert json.dumps(again) != code
        lm.apply(actor, MATERIAL, LIGHTS, shading="gouraud", color_space="linear")  # baked from now on
        assert serializer(actor, actor.GetMapper(), mid, update, 1)["properties"]["viewSpecificProperties"] == {}
        assert "viewSpecificProperties" not in serializer(actor, actor.GetMapper(), mid, update, 1)["properties"]
    finally:
        webgl._SENT.pop(mid, None)


def test_plain_actor_is_serialised_as_before(plotter):
    actor = plotter.add_mesh(pv.Sphere())
    serializer = webgl._wrap(lambda parent, mapper, mid, ctx, depth: {"id": mid, "properties": {"a": 1}})
    out = serializer(actor, actor.GetMapper(), "plain", SimpleNamespace(ignore_last_dependencies=True), 1)
    assert out == {"id": "plain", "properties": {"a": 1}}


# --------------------------------------------------------------------------- through trame
import trame_pyvista  # noqa: E402,F401  (the notebook extra, part of the test extra)


def _exported(plotter):
    return json.loads(plotter.trame.export_vtksz(filename=None, format="json"))["scene"]


def _mappers(node):
    out = [node] if node.get("type") == "vtkMapper" else []
    for dep in node.get("dependencies", []):
        out += _mappers(dep)
    return out


def test_export_carries_live_shaders_and_baked_context_still_bakes(plotter):
    from trame_vtk.modules.vtk.serializers import registry

    import lightmodel_pyvista  # noqa: F401  (installs the export hooks)

    actor = _scene(plotter)
    export._WARNED.clear()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        (mapper,) = _mappers(_exported(plotter))
        assert not any("lightmodel" in str(w.message) for w in caught)  # nothing baked, nothing to say
        reps = mapper["properties"]["viewSpecificProperties"]["OpenGL"]["ShaderReplacements"]
        assert any("lightmodel" in r["replacementValue"] for r in reps)
        assert mapper["properties"]["colorByArrayName"] != export.BAKED_ARRAY
        # trame's own serialiser is back in its table after the call
        assert "_lightmodel_original" not in registry.SERIALIZERS["vtkMapper"].__dict__
        with plotter.lightmodel.baked():
            (baked,) = _mappers(_exported(plotter))
        assert baked["properties"]["colorByArrayName"] == export.BAKED_ARRAY
        assert not baked["properties"].get("viewSpecificProperties")
        lm.apply(actor, MATERIAL, LIGHTS, shading="gouraud")  # carried live too
        (gouraud,) = _mappers(_exported(plotter))
        assert gouraud["properties"]["viewSpecificProperties"]["OpenGL"]["ShaderReplacements"]
        assert not any("lightmodel" in str(w.message) for w in caught)
        lm.apply(actor, MATERIAL, LIGHTS, shading="gouraud", color_space="linear")  # what vtk.js lacks
        (linear,) = _mappers(_exported(plotter))
    assert linear["properties"]["colorByArrayName"] == export.BAKED_ARRAY
    assert not linear["properties"].get("viewSpecificProperties")
    (w,) = [w for w in caught if "lightmodel" in str(w.message)]  # the one warning, naming why
    assert "not for color_space='linear'" in str(w.message)


def test_one_export_carries_the_live_actors_and_bakes_the_others_with_one_warning(plotter):
    """Gouraud and flat actors go live; beside them a linear-colour-space actor, which vtk.js cannot
    carry, is baked, and the one warning names why."""
    import lightmodel_pyvista  # noqa: F401

    live = {shading: _scene(plotter, pv.Sphere(center=(3 * k, 0, 0)), shading=shading)
            for k, shading in enumerate(("gouraud", "flat"))}
    baked = _scene(plotter, pv.Sphere(center=(0, 3, 0)), shading="phong", color_space="linear")
    export._WARNED.clear()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mappers = _mappers(_exported(plotter))
    assert len(mappers) == 3
    by_code = {}
    for m in mappers:
        reps = m["properties"].get("viewSpecificProperties", {}).get("OpenGL", {}).get("ShaderReplacements", [])
        code = "\n".join(r["replacementValue"] for r in reps)
        kind = next((s for s in live if f"lightmodel: {s} lighting" in code), "baked" if not reps else "?")
        by_code[kind] = m
    assert sorted(by_code) == ["baked", "flat", "gouraud"]
    assert by_code["baked"]["properties"]["colorByArrayName"] == export.BAKED_ARRAY
    assert all(by_code[s]["properties"]["colorByArrayName"] != export.BAKED_ARRAY for s in live)
    (w,) = [w for w in caught if "lightmodel" in str(w.message)]
    assert "not for color_space='linear'" in str(w.message)
    assert lm.lighting_of(baked).color_space == "linear"  # the actor is back on its shaders afterwards


# --------------------------------------------------------------------------- browsers without WebGL2
def _view_state(plotter):
    """The whole scene a client-mode view receives (trame-vtk's get_view_state, as the ``"client"``
    Jupyter backend pushes it; not the standalone export)."""
    from trame_pyvista.jupyter import elegantly_launch
    from trame_pyvista.widgets import PyVistaLocalView, get_server

    server = get_server(pv.global_theme.trame.jupyter_server_name)
    if not server.running:
        elegantly_launch(pv.global_theme.trame.jupyter_server_name)
    view = PyVistaLocalView(plotter, trame_server=server)
    try:
        return view._helper.scene(view._VtkLocalView__view, new_state=True)
    finally:
        view.release_resources()
        plotter._on_render_callbacks.discard(view._plotter_render_callback)


def _code_of(mapper):
    reps = mapper["properties"].get("viewSpecificProperties", {}).get("OpenGL", {}).get("ShaderReplacements", [])
    return "\n".join(r["replacementValue"] for r in reps)


def _props(plotter):
    props = plotter.renderer.GetViewProps()
    return [props.GetItemAsObject(i) for i in range(props.GetNumberOfItems())]


def _baked_colours(mapper):
    from vtk.util.numpy_support import vtk_to_numpy

    return vtk_to_numpy(mapper.GetInput().GetPointData().GetArray(export.BAKED_ARRAY)).copy()


def test_client_view_carries_each_live_actor_with_its_baked_twin(plotter):
    """The live actor hides without WebGL2 and its twin (the bake, unlit) hides with it; the
    renderer is left with the props it had; standalone exports (a WebGL2-only viewer) carry no twin."""
    import lightmodel_pyvista  # noqa: F401

    actor = _scene(plotter)
    actor.orientation = (30, 0, 10)  # the twin takes the actor's whole matrix
    actor.scale = (-1.0, 1.2, 1.0)
    plotter.render()
    before = _props(plotter)
    mappers = _mappers(_view_state(plotter))
    assert _props(plotter) == before
    live = [m for m in mappers if "lightmodel: phong lighting" in _code_of(m)]
    twin = [m for m in mappers if webgl.TWIN_MARK in _code_of(m)]
    assert len(live) == len(twin) == 1 and len(mappers) == 2
    live_code, twin_code = _code_of(live[0]), _code_of(twin[0])
    hide = "gl_Position = vec4(2.0, 2.0, 2.0, 1.0);"  # every vertex outside the clip volume
    assert "#if __VERSION__ < 300\n  // lightmodel: without WebGL2 this actor's baked twin draws it" in live_code
    assert hide in live_code.split("#if __VERSION__ < 300", 1)[1].split("#endif", 1)[0]
    assert hide in twin_code.split("#if __VERSION__ >= 300", 1)[1].split("#endif", 1)[0]
    assert twin_code.startswith("//VTK::PositionVC::Impl\n")  # vtk.js's own position code stays, before it
    assert twin[0]["properties"]["colorByArrayName"] == export.BAKED_ARRAY
    assert live[0]["properties"]["colorByArrayName"] != export.BAKED_ARRAY
    (exported,) = _mappers(_exported(plotter))  # the standalone export: no twin, so no hiding
    assert "lightmodel: phong lighting" in _code_of(exported) and "__VERSION__ < 300" not in _code_of(exported)

    from lightmodel.twins import twins

    with twins(export.lightmodel_actors(plotter)) as (made,):
        np.testing.assert_array_equal(vtk_to_numpy_matrix(made.GetMatrix()), vtk_to_numpy_matrix(actor.GetMatrix()))
        assert not made.GetProperty().GetLighting() and not made.GetPickable()
        got = _baked_colours(made.GetMapper())
    with plotter.lightmodel.baked():  # today's bake, by the baking context
        want = _baked_colours(actor.GetMapper())
    np.testing.assert_array_equal(got, want)
    assert np.ptp(got.astype(int), axis=0).max() > 100  # lit: not one flat colour


def test_twin_is_kept_refilled_and_dropped_with_its_lighting(plotter):
    import gc
    import weakref

    import lightmodel_pyvista  # noqa: F401
    from lightmodel.twins import twins

    actor = _scene(plotter)
    with twins(export.lightmodel_actors(plotter)) as (first,):
        colours = _baked_colours(first.GetMapper())
    lm.apply(actor, lm.Material(diffuse="tab:blue", specular=0.6, shininess=30), LIGHTS, shading="phong")
    with twins(export.lightmodel_actors(plotter)) as (again,):
        assert again is first  # a client view that is updated sees the same twin (same id) ...
        assert not np.array_equal(_baked_colours(again.GetMapper()), colours)  # ... with new colours
        with twins(export.lightmodel_actors(plotter)) as inner:  # a serialisation inside the block
            assert inner == ()
        assert plotter.renderer.HasViewProp(again)  # still there for the enclosing block
    assert not plotter.renderer.HasViewProp(again)
    ref = weakref.ref(first)
    del first, again
    lm.apply(actor, MATERIAL, LIGHTS, color_space="linear")  # baked from now on: no twin
    with twins(export.lightmodel_actors(plotter)) as made:
        assert made == ()
    lit = lm.lighting_of(actor)  # a user's handle keeps the Lighting, not the twin
    lm.remove(actor)
    gc.collect()
    assert ref() is None and lit is not None  # lm.remove dropped it


def _renderer_calls(node):
    if "Renderer" in str(node.get("type")):
        return node.get("calls", [])
    for dep in node.get("dependencies", []):
        found = _renderer_calls(dep)
        if found is not None:
            return found
    return None


def test_an_export_between_updates_leaves_the_client_view_s_twins_accounted_for(plotter):
    """A standalone export shares the trame server (and its record of what views hold) with the
    client views: the next update of a view still takes out the twin the view holds, once its
    actor is baked."""
    from trame_pyvista.jupyter import elegantly_launch
    from trame_pyvista.widgets import PyVistaLocalView, get_server

    import lightmodel_pyvista  # noqa: F401

    actor = _scene(plotter)
    server = get_server(pv.global_theme.trame.jupyter_server_name)
    if not server.running:
        elegantly_launch(pv.global_theme.trame.jupyter_server_name)
    view = PyVistaLocalView(plotter, trame_server=server)  # its first push carries the twin
    try:
        inner = view._VtkLocalView__view
        first = _renderer_calls(view._helper.scene(inner, new_state=False))
        _exported(plotter)  # an export in between
        lm.apply(actor, MATERIAL, LIGHTS, color_space="linear")  # baked from now on: no twin
        calls = _renderer_calls(view._helper.scene(inner, new_state=False))
    finally:
        view.release_resources()
        plotter._on_render_callbacks.discard(view._plotter_render_callback)
    assert first == [] or all(c[0] != "removeViewProp" for c in first)
    removed = [c for c in calls if c[0] == "removeViewProp"]
    assert len(removed) == 1, calls  # the twin leaves the view


def test_no_twin_for_a_hidden_actor_or_an_empty_mesh_and_the_prop_flags_follow(plotter):
    import lightmodel_pyvista  # noqa: F401
    from lightmodel.twins import twins

    shown = _scene(plotter)
    shown.SetUseBounds(False)
    shown.SetForceOpaque(True)
    hidden = _scene(plotter, pv.Sphere(center=(3, 0, 0)))
    hidden.SetVisibility(False)
    plotter.theme.allow_empty_mesh = True  # data not loaded yet, or clipped to nothing
    empty = plotter.add_mesh(pv.PolyData())
    lm.apply(empty, MATERIAL, LIGHTS)
    found = export.lightmodel_actors(plotter)
    assert set(found) == {shown, hidden, empty}
    with twins(found) as made:
        assert len(made) == 1
        (twin,) = made
        assert not twin.GetUseBounds() and twin.GetForceOpaque() and not twin.GetForceTranslucent()
    assert len(_mappers(_view_state(plotter))) == 2  # the shown actor and its twin; the view is served
