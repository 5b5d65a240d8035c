"""Gouraud with back faces culled: one side lit per vertex (``LM_ONE_SIDE``), the same picture.

With the property's BackfaceCulling on, every face GL draws is a front face as it winds it, so
the back sums Gouraud keeps per vertex are never picked: the variant with ``backface_culling``
lights the one side drawn (the outer, or the inner where the actor's matrix mirrors) and must
draw exactly the two-sided variant's image, which the rest of the suite checks against
``lm.shade``. The shader backend chooses it from the property (BackfaceCulling on, FrontfaceCulling
off), again at the first render after a change; the image tests force its choice either way.
"""

from __future__ import annotations

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.backends import shader as shader_backend
from lightmodel.backends.shader import ShaderBackend
from lightmodel.shaders import SHADINGS, VariantKey, glsl, variant_key
from tests.support.render import offscreen_plotter
from tests.support.scenes import SCENE_LIGHTS, SCENE_MATERIAL, compare, scene_camera, snap, sphere

SIZE = (200, 200)
HEMI = SCENE_LIGHTS + [lm.HemisphereLight(sky=(0.3, 0.35, 0.5), ground=(0.2, 0.15, 0.1), up=(0, 1, 0))]
BACK_NAMES = ("lm_DbVSOutput", "lm_SbVSOutput", "lm_AbVSOutput", "lm_DbGSOutput", "lm_SbGSOutput", "lm_AbGSOutput")


def code_only(src: str) -> str:
    return "\n".join(line.split("//")[0] for line in src.splitlines())


def test_the_culled_key_lights_one_side_in_gouraud_only():
    mat = SCENE_MATERIAL.replace(ambient=0.3)
    two = variant_key(mat, HEMI, "gouraud")
    one = variant_key(mat, HEMI, "gouraud", backface_culling=True)
    assert one.backface_culling and not two.backface_culling and one != two
    src = glsl(mat, HEMI, "gouraud", backface_culling=True)
    assert "#define LM_ONE_SIDE 1" in src["vertex"]
    for stage in ("vertex", "fragment", "geometry"):
        code = code_only(src[stage])
        assert not any(name in code for name in BACK_NAMES), stage
        assert "gl_FrontFacing ?" not in code
    assert "lm_DfVSOutput" in src["vertex"] and "lm_AfVSOutput" in src["vertex"]
    # the side drawn is the inner one where the matrix mirrors: the vertex stage reads lm_mirror
    assert "if (lm_mirror != 0) { N = -N; }" in src["vertex"]
    assert "if (lm_mirror != 0)" not in code_only(glsl(mat, HEMI, "gouraud")["vertex"])
    two_src = glsl(mat, HEMI, "gouraud")
    assert all(name in code_only(two_src["vertex"]) for name in BACK_NAMES[:3])
    # per fragment, one side is lit already: culling changes nothing there
    for shading in SHADINGS:
        if shading != "gouraud":
            assert variant_key(mat, HEMI, shading, backface_culling=True) == variant_key(mat, HEMI, shading)
    with pytest.raises(ValueError, match="gouraud"):
        VariantKey("phong", ("point",), True, True, True, backface_culling=True)


def _image(monkeypatch, mesh, material, lights, one_side, mirror=False, **kw):
    """The shader backend's Gouraud image with back faces culled, its key one- or two-sided."""
    monkeypatch.setattr(ShaderBackend, "_culled", lambda self: one_side)  # the backend's choice, forced
    pl = offscreen_plotter(SIZE)
    try:
        scene_camera(pl)
        actor = pl.add_mesh(mesh, culling="back", **kw)
        if mirror:
            actor.scale = (-1.0, 1.0, 1.0)
        b = ShaderBackend(actor, pl.renderer, material, lights, "gouraud")
        assert b.key.backface_culling is one_side
        return snap(pl)
    finally:
        pl.close()


SCENES = {
    "sphere": dict(mesh=lambda: sphere(40), lights=SCENE_LIGHTS),
    # open: the inner faces turned to the eye are culled, the outer ones drawn
    "open sphere": dict(mesh=lambda: sphere(40).clip((1, 1, 1)), lights=SCENE_LIGHTS),
    # mirrored: GL winds the outer faces turned to the eye as back faces, culls them and draws the
    # far half's inner side, which lightmodel lights with -N
    "mirrored open sphere": dict(mesh=lambda: sphere(40).clip((1, 1, 1)), lights=HEMI, mirror=True),
    "hemisphere light": dict(mesh=lambda: sphere(30), lights=HEMI),
    "edges (geometry shader)": dict(mesh=lambda: sphere(16), lights=SCENE_LIGHTS,
                                    kw=dict(show_edges=True, edge_color="navy")),
}


@pytest.mark.parametrize("name", list(SCENES))
def test_one_side_draws_the_two_sided_picture(monkeypatch, name):
    s = SCENES[name]
    mat = SCENE_MATERIAL.replace(ambient=0.3)
    kw = dict(color="white", smooth_shading=True, **s.get("kw", {}))
    one = _image(monkeypatch, s["mesh"](), mat, s["lights"], True, s.get("mirror", False), **kw)
    two = _image(monkeypatch, s["mesh"](), mat, s["lights"], False, s.get("mirror", False), **kw)
    assert (one.max(axis=-1) > 0).sum() > 2000, "the scene drew too little"
    assert np.array_equal(one, two), int(np.abs(one.astype(int) - two).max())


@pytest.mark.parametrize("clip", [False, True])
def test_one_side_matches_lm_shade_per_vertex(monkeypatch, clip):
    """Against lm.shade at the vertices, drawn unlit and culled the same way: as the two-sided
    variant is checked in test_shader.py (mean ΔE < 0.5; the shader clamps per fragment)."""
    mesh = sphere(40).clip((1, 1, 1)) if clip else sphere(40)
    got = _image(monkeypatch, mesh, SCENE_MATERIAL, SCENE_LIGHTS, True, color="white", smooth_shading=True)
    pl = offscreen_plotter(SIZE)
    try:
        scene_camera(pl)
        m = mesh.compute_normals() if "Normals" not in mesh.point_data else mesh.copy()
        rgb = lm.shade(m.points, m.point_data["Normals"], SCENE_MATERIAL, SCENE_LIGHTS, eye=pl.camera.position)
        m["rgb"] = (np.clip(rgb, 0, 1) * 255).round().astype(np.uint8)
        pl.add_mesh(m, scalars="rgb", rgb=True, lighting=False, smooth_shading=True, culling="back")
        want = snap(pl)
    finally:
        pl.close()
    mean_de, _, _ = compare(got, want)
    assert mean_de < 0.5, mean_de


def test_without_the_flip_a_mirrored_actor_would_be_lit_on_the_wrong_side(monkeypatch):
    """The mirrored scene's check can fail: lighting the outer side (N) of the inner faces drawn
    gives another picture."""
    s = SCENES["mirrored open sphere"]
    mat = SCENE_MATERIAL.replace(ambient=0.3)
    right = _image(monkeypatch, s["mesh"](), mat, s["lights"], True, True, color="white", smooth_shading=True)
    original = shader_backend.assemble

    def unflipped(key):
        a = original(key)
        reps = [r if r.stage != "vertex" else type(r)(r.stage, r.tag, r.code.replace(
            "if (lm_mirror != 0) { N = -N; }", ""), r.replace_first) for r in a["replacements"]]
        assert any("lm_mirror != 0" in r.code for r in a["replacements"] if r.stage == "vertex")
        return {"replacements": reps, "uniforms": a["uniforms"]}

    monkeypatch.setattr(shader_backend, "assemble", unflipped)
    wrong = _image(monkeypatch, s["mesh"](), mat, s["lights"], True, True, color="white", smooth_shading=True)
    assert np.abs(right.astype(int) - wrong).max() > 20


def test_the_backend_follows_the_property_s_culling_at_the_next_render():
    """``lm.apply`` on a culled actor lights one side; culling turned off (or front faces culled
    too) gives the two-sided variant at the next render, and back again; the picture is the one
    the two-sided variant draws with the same culling."""
    pl = offscreen_plotter(SIZE)
    try:
        scene_camera(pl)
        actor = pl.add_mesh(sphere(30).clip((1, 1, 1)), color="white", smooth_shading=True, culling="back")
        lit = lm.apply(actor, SCENE_MATERIAL, SCENE_LIGHTS, shading="gouraud")
        assert lit.implementation.key.backface_culling
        one = snap(pl)
        actor.prop.culling = "none"
        snap(pl)
        assert not lit.implementation.key.backface_culling
        actor.prop.culling = "back"
        again = snap(pl)
        assert lit.implementation.key.backface_culling
        actor.GetProperty().FrontfaceCullingOn()  # both culled: lines and points only (none here)
        snap(pl)
        assert not lit.implementation.key.backface_culling
        lm.apply(actor, SCENE_MATERIAL, SCENE_LIGHTS, shading="phong")  # per fragment: one side anyway
        assert not lit.implementation.key.backface_culling
    finally:
        pl.close()
    assert np.array_equal(one, again)
    assert (one.max(axis=-1) > 0).sum() > 1000
