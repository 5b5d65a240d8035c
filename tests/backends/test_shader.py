"""Rendering tests of the shader backend (lightmodel/backends/shader.py).

Every test renders offscreen through VTK's EGL path (Mesa llvmpipe in CI) with
the ``plotter`` fixture (conftest.py) or the ``offscreen_plotter`` helper (tests/support/render.py):
under ``CI=true`` a missing OpenGL context fails, never skips.

References
----------
* VTK's own lighting, set up equivalently (Phong acceptance).
* ``lm.shade`` evaluated per vertex (Gouraud) or per face (flat) and drawn as
  unlit colours by VTK: what a NumPy backend shows.
* ``lm.shade`` evaluated per pixel on a plane whose pixel positions are known
  exactly (extreme cases).

Tolerances are derived in the docstrings of the tests that use them.
"""

from __future__ import annotations

import warnings
from types import SimpleNamespace

import numpy as np
import pytest
import pyvista as pv  # noqa: E402 - a runtime dependency: never skip without it
import vtk

import lightmodel as lm
from lightmodel.backends.shader import BackendUnavailable, ShaderBackend
from lightmodel.metrics import covered_mask, delta_e_image, erode, summarize
from lightmodel.shaders import glsl, variant_key
from tests.support.render import offscreen_plotter
from tests.support.scenes import (
    SCENE_LIGHTS,
    SCENE_MATERIAL,
    compare,
    pixel_points,
    plane_scene,
    scene_camera,
    snap,
    sphere,
)

SIZE = (200, 200)


# --------------------------------------------------------------------------- helpers
def vtk_lights(pl):
    """Two coloured scene lights: directional and positional (cone 120: no spot)."""
    pl.remove_all_lights()
    l1 = pv.Light(position=(1, 1.5, 2), focal_point=(0, 0, 0), color=(1.0, 0.85, 0.6), intensity=0.8,
                  light_type="scene light")
    l2 = pv.Light(position=(-3, 1, 3), focal_point=(0, 0, 0), color=(0.55, 0.7, 1.0), intensity=0.7,
                  positional=True, cone_angle=120, light_type="scene light")
    l2.attenuation_values = (1, 0, 0)
    pl.add_light(l1)
    pl.add_light(l2)
    return [l1, l2]


def equivalent_lights(vlights):
    """lightmodel lights equal to VTK's: Ld = Ls = colour, intensity, La = 0, + one AmbientLight."""
    out = [lm.AmbientLight(1.0)]
    for vl in vlights:
        rgb = vl.diffuse_color.float_rgb
        if vl.positional:
            out.append(lm.PointLight(vl.position, diffuse=rgb, specular=rgb, intensity=vl.intensity))
        else:
            d = np.subtract(vl.focal_point, vl.position)
            out.append(lm.DirectionalLight(d, diffuse=rgb, specular=rgb, intensity=vl.intensity))
    return out


def equivalent_material(prop, scalars=False):
    p = prop
    if scalars:  # VTK multiplies the coefficients by the mapped colour
        return lm.Material(ambient=p.GetAmbient(), diffuse=p.GetDiffuse(),
                           specular=p.GetSpecular() * np.array(p.GetSpecularColor()),
                           shininess=p.GetSpecularPower())
    return lm.Material(ambient=p.GetAmbient() * np.array(p.GetAmbientColor()),
                       diffuse=p.GetDiffuse() * np.array(p.GetDiffuseColor()),
                       specular=p.GetSpecular() * np.array(p.GetSpecularColor()),
                       shininess=p.GetSpecularPower())


MESH_KW = dict(color=(0.8, 0.55, 0.35), ambient=0.15, diffuse=0.65, specular=0.35, specular_power=40,
               smooth_shading=True)


def vtk_vs_lightmodel(build, shading="phong", scalars=False):
    """Render ``build(pl) -> actor`` with VTK's lighting and with lightmodel's, same view."""
    imgs = []
    for use_lm in (False, True):
        pl = offscreen_plotter(SIZE)
        try:
            vl = vtk_lights(pl)
            actor = build(pl)
            pl.camera_position = [(0.3, 0.4, 4.0), (0, 0, 0), (0, 1, 0)]
            if use_lm:
                ShaderBackend(actor, pl.renderer, equivalent_material(actor.GetProperty(), scalars),
                              equivalent_lights(vl), shading)
            imgs.append(snap(pl))
        finally:
            pl.close()
    return imgs


# --------------------------------------------------------------------------- Phong vs VTK
class TestPhongMatchesVTK:
    """Phong shader vs VTK's built-in lighting set up equivalently.

    Acceptance: |ΔRGB| <= 2/255 on 99.5% of covered pixels, mean CIEDE2000 < 0.5.
    """

    @staticmethod
    def check(imgs):
        mean_de, frac, _ = compare(*imgs)
        assert mean_de < 0.5, mean_de
        assert frac >= 0.995, frac

    def test_sphere(self):
        self.check(vtk_vs_lightmodel(lambda pl: pl.add_mesh(sphere(), **MESH_KW)))

    def test_scaled_rotated_actor(self):
        def build(pl):
            a = pl.add_mesh(sphere(), **MESH_KW)
            a.scale = (1.4, 0.6, 1.0)
            a.orientation = (25, -40, 10)
            a.position = (0.1, -0.1, 0.2)
            return a

        self.check(vtk_vs_lightmodel(build))

    @pytest.mark.parametrize("interpolate_before_map", [True, False])
    def test_scalar_coloured(self, interpolate_before_map):
        def build(pl):
            m = sphere()
            m["height"] = m.points[:, 1]
            kw = dict(MESH_KW)
            kw.pop("color")
            return pl.add_mesh(m, scalars="height", cmap="viridis", show_scalar_bar=False,
                               interpolate_before_map=interpolate_before_map, **kw)

        self.check(vtk_vs_lightmodel(build, scalars=True))

    def test_cell_scalars(self):
        def build(pl):
            m = sphere(30)
            m.cell_data["id"] = np.arange(m.n_cells) % 7
            kw = dict(MESH_KW)
            kw.pop("color")
            return pl.add_mesh(m, scalars="id", cmap="tab10", show_scalar_bar=False, **kw)

        self.check(vtk_vs_lightmodel(build, scalars=True))

    def test_back_faces_lit_with_flipped_normal(self):
        """Two-sided lighting: a plane seen from behind (normals pointing away)."""

        def build(pl):
            plane = pv.Plane(center=(0, 0, 0), direction=(0, 0, -1), i_size=2.5, j_size=2.5,
                             i_resolution=20, j_resolution=20).triangulate().compute_normals()
            assert plane.point_data["Normals"][:, 2].max() < 0  # facing away from the camera at +z
            return pl.add_mesh(plane, **MESH_KW)

        self.check(vtk_vs_lightmodel(build))

    def test_translucent(self):
        self.check(vtk_vs_lightmodel(lambda pl: pl.add_mesh(sphere(), opacity=0.5, **MESH_KW)))


# --------------------------------------------------------------------------- vs the NumPy model
def numpy_per_point_image(mesh, material, lights):
    """What a NumPy per-point (Gouraud) backend shows: lm.shade at the vertices, drawn unlit."""
    pl = offscreen_plotter(SIZE)
    try:
        scene_camera(pl)
        eye = pl.camera.position
        rgb = lm.shade(mesh.points, mesh.point_data["Normals"], material, lights, eye=eye)
        m = mesh.copy()
        m["rgb"] = (np.clip(rgb, 0, 1) * 255).round().astype(np.uint8)
        pl.add_mesh(m, scalars="rgb", rgb=True, lighting=False, smooth_shading=True)
        return snap(pl)
    finally:
        pl.close()


def numpy_per_face_image(mesh, material, lights):
    """What a NumPy flat backend shows: lm.shade at the face centres with face normals."""
    pl = offscreen_plotter(SIZE)
    try:
        scene_camera(pl)
        m = mesh.compute_normals(cell_normals=True, point_normals=False)
        centres = m.cell_centers().points
        rgb = lm.shade(centres, m.cell_data["Normals"], material, lights, eye=pl.camera.position)
        m.cell_data["rgb"] = (np.clip(rgb, 0, 1) * 255).round().astype(np.uint8)
        pl.add_mesh(m, scalars="rgb", rgb=True, lighting=False, preference="cell")
        return snap(pl)
    finally:
        pl.close()


def shader_image(mesh, material, lights, shading, **kw):
    pl = offscreen_plotter(SIZE)
    try:
        scene_camera(pl)
        actor = pl.add_mesh(mesh, **kw)
        ShaderBackend(actor, pl.renderer, material, lights, shading)
        return snap(pl)
    finally:
        pl.close()


def numpy_backend_image(mesh, material, lights, shading, **kw):
    """The lead's NumPy backend (lightmodel/backends/numpy.py) on the same view."""
    from lightmodel.backends.numpy import NumpyBackend

    pl = offscreen_plotter(SIZE)
    try:
        scene_camera(pl)
        actor = pl.add_mesh(mesh, **kw)
        NumpyBackend(actor, pl.renderer, material, lights, shading)
        return snap(pl)
    finally:
        pl.close()


def test_gouraud_matches_numpy_per_point():
    """Per-vertex lighting interpolated: the NumPy per-point backend's image (mean ΔE < 0.5).

    Differences: NumPy's colours are rounded to 8 bits and clamped per vertex
    before VTK interpolates them; the shader interpolates the unclamped light
    sums and clamps per fragment (so that a colour c sampled per fragment can
    multiply them). Where a channel exceeds 1 at a vertex (the red channel of
    this highlight) the shader is brighter between vertices: measured mean
    ΔE 0.25, max 13/255 at the highlight.
    """
    mesh = sphere(40)
    a = shader_image(mesh, SCENE_MATERIAL, SCENE_LIGHTS, "gouraud", color="white")
    b = numpy_backend_image(mesh, SCENE_MATERIAL, SCENE_LIGHTS, "gouraud", color="white")
    mean_de, _, _ = compare(a, b)
    assert mean_de < 0.5, mean_de
    # and the same against lm.shade drawn directly
    mean_de, _, _ = compare(a, numpy_per_point_image(mesh, SCENE_MATERIAL, SCENE_LIGHTS))
    assert mean_de < 0.5, mean_de


def test_gouraud_scalar_colours_per_fragment_match_numpy():
    """Colour-mapped (pyvista's default: colour per fragment from a texture) Gouraud vs NumPy per point."""
    mesh = sphere(40)
    mesh["h"] = mesh.points[:, 1]
    kw = dict(scalars="h", cmap="coolwarm", show_scalar_bar=False, smooth_shading=True)
    mat = SCENE_MATERIAL.replace(diffuse=0.6, ambient=0.15)
    a = shader_image(mesh, mat, SCENE_LIGHTS, "gouraud", **kw)
    b = numpy_backend_image(mesh, mat, SCENE_LIGHTS, "gouraud", **kw)
    mean_de, _, _ = compare(a, b)
    assert mean_de < 0.5, mean_de


def test_flat_matches_numpy_flat_directional_diffuse():
    """Flat with directional lights and ks = 0: exact on both sides (mean ΔE < 0.5)."""
    mesh = sphere(24)
    mat = SCENE_MATERIAL.replace(specular=0)
    lights = [lm.AmbientLight(0.4), lm.DirectionalLight((-1, -1, -2)), lm.DirectionalLight((2, -0.5, -1), diffuse=0.5)]
    a = shader_image(mesh, mat, lights, "flat", color="white")
    b = numpy_backend_image(mesh, mat, lights, "flat", color="white")
    mean_de, _, _ = compare(a, b)
    assert mean_de < 0.5, mean_de
    mean_de, _, _ = compare(a, numpy_per_face_image(mesh, mat, lights))
    assert mean_de < 0.5, mean_de


def test_flat_with_point_light_and_specular_differs_from_numpy_flat():
    """With point lights and specular, L and V vary across a face: shown, not bounded."""
    mesh = sphere(12)
    a = shader_image(mesh, SCENE_MATERIAL, SCENE_LIGHTS, "flat", color="white")
    b = numpy_per_face_image(mesh, SCENE_MATERIAL, SCENE_LIGHTS)
    mean_de, _, _ = compare(a, b)
    print(f"flat shader vs NumPy per-face, point light + specular: mean dE = {mean_de:.2f}")
    assert mean_de > 0.05


def test_gouraud_back_faces_pick_the_back_side_sums():
    """Gouraud two-sided: on a plane seen from behind with a directional diffuse light
    (constant over the plane) Gouraud and Phong agree exactly."""
    plane = pv.Plane(direction=(0, 0, -1), i_size=2, j_size=2, i_resolution=8, j_resolution=8)
    plane = plane.triangulate().compute_normals()
    mat = lm.Material(ambient=0.1, diffuse=0.7)
    lights = [lm.AmbientLight(0.3), lm.DirectionalLight((0.3, 0.2, -1))]
    g = shader_image(plane, mat, lights, "gouraud", color="white")
    p = shader_image(plane, mat, lights, "phong", color="white")
    mask = covered_mask(g, p)
    assert np.abs(g.astype(int) - p)[mask].max() <= 1
    # lit from the viewer's side, i.e. the flipped normal: brighter than ambient alone
    assert g[mask].mean() > 255 * (0.1 * 0.3 + 0.3)


def test_gouraud_and_phong_differ_on_coarse_sphere():
    """A tight highlight on a coarse sphere: per-vertex lighting misses or smears it."""
    mesh = pv.Sphere(theta_resolution=10, phi_resolution=10)
    mat = lm.Material(ambient=0.05, diffuse=0.5, specular=1.0, shininess=200)
    lights = [lm.AmbientLight(1.0), lm.DirectionalLight((-0.3, -0.4, -1))]
    g = shader_image(mesh, mat, lights, "gouraud", color="white")
    p = shader_image(mesh, mat, lights, "phong", color="white")
    mask = covered_mask(g, p)
    de = summarize(delta_e_image(g, p), mask)
    print(f"gouraud vs phong, coarse sphere, ns=200: mean dE {de['mean']:.2f}, max {de['max']:.1f}")
    assert de["max"] > 20 and de["mean"] > 0.5


# --------------------------------------------------------------------------- precision
def test_far_from_origin_renders_like_at_origin():
    """A mesh 1e7 from the origin (float64 points), camera following: mean ΔE < 1."""
    offset = np.array([1e7, -2e7, 0.5e7])
    imgs = []
    for shift in (np.zeros(3), offset):
        mesh = sphere(40)
        mesh.points = mesh.points.astype(np.float64) + shift
        lights = [lm.AmbientLight(0.3), lm.PointLight(shift + (3, 2, 4)), lm.DirectionalLight((-1, -1, -2))]
        pl = offscreen_plotter(SIZE)
        try:
            actor = pl.add_mesh(mesh, color="white")
            pl.camera_position = [tuple(shift + (0.5, 0.8, 4.0)), tuple(shift), (0, 1, 0)]
            pl.camera.view_angle = 30
            pl.renderer.ResetCameraClippingRange()
            ShaderBackend(actor, pl.renderer, SCENE_MATERIAL, lights, "phong")
            imgs.append(snap(pl))
        finally:
            pl.close()
    mean_de, _, _ = compare(*imgs)
    assert mean_de < 1.0, mean_de


def test_zero_scale_axis_lit_like_a_disc():
    """An actor scaled to 0 along z renders as evenly lit as a disc (mean ΔE < 2).

    VTK's own normal matrix (inverse-transpose) is infinite here; lm.normal_matrix
    maps every normal to ±z.
    """
    mat = lm.Material(ambient=0.1, diffuse=0.7, specular=0.3, shininess=20)
    lights = [lm.AmbientLight(0.5), lm.DirectionalLight((-0.5, -0.5, -1))]
    imgs = []
    for flattened in (True, False):
        pl = offscreen_plotter(SIZE)
        try:
            if flattened:
                actor = pl.add_mesh(sphere(60), color="white")
                actor.scale = (1, 1, 0)
            else:
                disc = pv.Disc(inner=0, outer=1.0, r_res=30, c_res=120).compute_normals()
                actor = pl.add_mesh(disc, color="white")
            pl.camera_position = [(0, 0, 4), (0, 0, 0), (0, 1, 0)]
            pl.enable_parallel_projection()
            ShaderBackend(actor, pl.renderer, mat, lights, "phong")
            imgs.append(snap(pl))
        finally:
            pl.close()
    flat_img, disc_img = imgs
    assert np.isfinite(flat_img).all()
    mean_de, _, _ = compare(flat_img, disc_img)
    assert mean_de < 2.0, mean_de
    # evenly lit: no speckles (all interior pixels within a few levels of the median;
    # the rim is antialiased)
    px = flat_img[erode(covered_mask(flat_img, disc_img), 3)].astype(int)
    assert np.abs(px - np.median(px, axis=0)).max() <= 3


# --------------------------------------------------------------------------- detach
@pytest.mark.parametrize("smooth", [False, True])
@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_detach_restores_vtk_pixel_for_pixel(plotter, smooth, shading):
    vtk_lights(plotter)
    actor = plotter.add_mesh(sphere(30), smooth_shading=smooth, show_edges=False, color="tan", specular=0.3)
    plotter.camera_position = [(0.3, 0.4, 4.0), (0, 0, 0), (0, 1, 0)]
    before = snap(plotter)
    interp = actor.GetProperty().GetInterpolation()
    b = ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, shading)
    during = snap(plotter)
    assert (during != before).any()
    b.detach()
    after = snap(plotter)
    assert actor.GetProperty().GetInterpolation() == interp
    assert (after == before).all()


# --------------------------------------------------------------------------- extremes
@pytest.mark.parametrize(
    "name,material,lights",
    [
        ("shininess 0", lm.Material(ambient=0.1, diffuse=0.4, specular=0.3, shininess=0),
         [lm.AmbientLight(0.5), lm.PointLight((0.3, 0.2, 1.0))]),
        ("shininess 1e6", lm.Material(ambient=0.1, diffuse=0.4, specular=1.0, shininess=1e6),
         [lm.AmbientLight(0.5), lm.PointLight((0.05, 0.03, 2.0))]),
        ("shininess 1e5", lm.Material(ambient=0.1, diffuse=0.4, specular=1.0, shininess=1e5),
         [lm.AmbientLight(0.5), lm.PointLight((0.05, 0.03, 2.0))]),
        ("shininess 1e3", lm.Material(ambient=0.1, diffuse=0.4, specular=1.0, shininess=1e3),
         [lm.AmbientLight(0.5), lm.PointLight((0.2, 0.1, 2.0))]),
        # the largest shininess that gets GLSL's pow (needs_precise_specular), a tight highlight
        ("shininess 4900", lm.Material(ambient=0.1, diffuse=0.4, specular=1.0, shininess=4900),
         [lm.AmbientLight(0.5), lm.PointLight((0.05, 0.03, 2.0))]),
        ("grazing", lm.Material(ambient=0.1, diffuse=0.8, specular=0.5, shininess=10),
         [lm.AmbientLight(0.5), lm.DirectionalLight((1, 0, -1e-3))]),
        ("light on the surface", lm.Material(ambient=0.1, diffuse=0.8, specular=0.5, shininess=10),
         [lm.AmbientLight(0.5), lm.PointLight((0.1, 0.05, 0.0))]),
        ("zero normals", lm.Material(ambient=0.3, diffuse=0.8, specular=0.5, shininess=10),
         [lm.AmbientLight(0.5), lm.PointLight((0.0, 0.0, 1.0))]),
    ],
)
def test_extremes_match_shade_per_pixel(name, material, lights):
    """Finite, no speckles, and within 2/255 of ``lm.shade`` at each pixel centre.

    Tolerance: the framebuffer rounds to 8 bits (<= 0.5/255 against the float
    reference rounded the same way, so 1 level where the exact value falls
    near a rounding boundary); the float32 evaluation adds less than a quarter
    level: positions interpolated in float32 carry ~1e-7 relative error and
    the robust specular form keeps the factor's error near sqrt(ns)·eps
    (6e-5 at ns = 1e6); llvmpipe's exp/log approximations are ~1e-6 relative.
    So 1 level plus 1 for the exp/log and interpolation slack: 2/255. Pixels
    near the plane's edges (partial coverage) are left out.

    For ns >= 4900 the view is narrowed (10 degrees) so that the highlight
    spans several pixels and is compared too; measured: at most 1 level off
    everywhere, where ``pow(dot(V, R), ns)`` (VTK's form) is 13 levels off at
    the peak for ns = 1e6 and 2 for ns = 1e5. Both specular forms are
    compared: ``pow(1 - q/2, ns)`` up to ns = 4900 (its own error there at most
    ``pow_specular_error(4900)``, under half a level) and the precise form from
    ns ~ 5000 on (1e5, 1e6).
    """
    zero = name == "zero normals"
    pl = offscreen_plotter(SIZE)
    try:
        actor = pl.add_mesh(plane_scene(zero), color="white")
        pl.camera_position = [(0, 0, 3), (0, 0, 0), (0, 1, 0)]
        pl.camera.view_angle = 10 if material.ns >= 4900 else 40
        b = ShaderBackend(actor, pl.renderer, material, lights, "phong")
        assert b.key.precise_specular is (material.ns >= 1e5)  # the form compiled for this shininess
        img = snap(pl)
        P, eye = pixel_points(pl, img.shape[:2])
    finally:
        pl.close()
    inside = (np.abs(P[..., 0]) < 1.2 - 0.04) & (np.abs(P[..., 1]) < 1.2 - 0.04)
    normals = np.zeros_like(P) if zero else np.broadcast_to([0.0, 0.0, 1.0], P.shape)
    ref = lm.shade(P[inside], normals[inside], material, lights, eye=eye)
    ref8 = np.round(ref * 255)
    got = img[inside].astype(float)
    diff = np.abs(got - ref8).max(axis=-1)
    if material.ns >= 4900:  # the highlight is resolved and compared
        spec = lm.shade(P[inside], normals[inside], material.replace(specular=0), lights, eye=eye)
        assert (np.abs(ref - spec).max(axis=-1) > 0.02).sum() >= 3
    assert np.isfinite(img).all()
    assert diff.max() <= 2, (name, diff.max())
    if zero:  # ambient only everywhere: ka·ΣLa
        assert (np.abs(got - round(0.3 * 0.5 * 255)) <= 1).all()


# --------------------------------------------------------------------------- variants
def test_pruned_variant_omits_specular_code():
    diffuse_only = glsl(lm.Material(diffuse=0.8, specular=0.0), [lm.AmbientLight(0.2), lm.PointLight((1, 2, 3))])
    full = glsl(lm.Material(diffuse=0.8, specular=0.5, shininess=10), [lm.PointLight((1, 2, 3))])
    def code(src):  # without comments
        return "\n".join(line.split("//")[0] for line in src.splitlines())

    for stage in ("vertex", "fragment"):
        for word in ("pow(", "exp", "log", "lm_specular", "lm_ks", "lm_ns"):
            assert word not in code(diffuse_only[stage])
    # ns = 10: GLSL's pow, guarded (tolerance.needs_precise_specular); ns = 1e6: the precise form
    assert "pow(" in code(full["fragment"]) and "exp2(" not in code(full["fragment"])
    precise = glsl(lm.Material(diffuse=0.8, specular=0.5, shininess=1e6), [lm.PointLight((1, 2, 3))])
    assert "exp2(" in code(precise["fragment"]) and "pow(" not in code(precise["fragment"])
    assert "#define LM_SPECULAR_PRECISE 1" in precise["fragment"]
    # a light whose every contribution is zero is not compiled in
    k = variant_key(lm.Material(diffuse=0.8), [lm.PointLight((0, 0, 1)), lm.PointLight((0, 0, 1), intensity=0)])
    assert k.lights == ("point",)


def _program_count(actor):
    return None


def test_moving_light_does_not_recompile(plotter):
    """100 frames with a light moved every frame: one program, and the image changes."""
    actor = plotter.add_mesh(sphere(30), color="white")
    mat = SCENE_MATERIAL
    lights = [lm.AmbientLight(0.2), lm.PointLight((2, 2, 3))]
    b = ShaderBackend(actor, plotter.renderer, mat, lights, "phong")
    first = snap(plotter)
    mtime = actor.GetShaderProperty().GetShaderMTime()
    for i in range(100):
        t = 2 * np.pi * i / 100
        b.update(mat, [lights[0], lm.PointLight((3 * np.cos(t), 2, 3 * np.sin(t)))])
        plotter.render_window.Render()
    last = snap(plotter)
    assert b.compilations == 1
    assert actor.GetShaderProperty().GetShaderMTime() == mtime
    assert (first != last).any()


def test_structural_change_selects_another_variant(plotter):
    actor = plotter.add_mesh(sphere(30), color="white")
    b = ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL.replace(specular=0), [lm.PointLight((2, 2, 3))], "phong")
    snap(plotter)
    snap(plotter)
    assert b.compilations == 1
    b.update(SCENE_MATERIAL, [lm.PointLight((2, 2, 3))], "phong")  # specular appears
    snap(plotter)
    assert b.compilations == 2 and b.key.specular
    b.update(SCENE_MATERIAL, [lm.PointLight((2, 2, 3)), lm.DirectionalLight((0, 0, -1))], "gouraud")
    img = snap(plotter)
    assert b.compilations == 3 and b.key.shading == "gouraud"
    assert img.mean() > 5


@pytest.mark.parametrize("loop", ["unrolled", "loop"])
def test_loop_styles_render_the_same(loop):
    lights = SCENE_LIGHTS + [lm.DirectionalLight((1, -1, -1), diffuse=0.3), lm.PointLight((-2, 1, 2), intensity=0.5)]
    imgs = []
    for style in ("unrolled", loop):
        pl = offscreen_plotter(SIZE)
        try:
            scene_camera(pl)
            actor = pl.add_mesh(sphere(30), color="white")
            ShaderBackend(actor, pl.renderer, SCENE_MATERIAL, lights, "phong", loop=style)
            imgs.append(snap(pl))
        finally:
            pl.close()
    assert np.abs(imgs[0].astype(int) - imgs[1]).max() <= 1


# --------------------------------------------------------------------------- coexistence
def test_show_edges_and_gouraud_with_geometry_shader(plotter):
    """Surface edges make VTK add a geometry shader: varyings are passed through."""
    scene_camera(plotter)
    actor = plotter.add_mesh(sphere(16), color="white", show_edges=True, edge_color="red")
    for shading in ("phong", "gouraud", "flat"):
        b = ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, shading)
        img = snap(plotter).astype(int)
        assert not b.failed
        red = (img[..., 0] > 150) & (img[..., 1] < 60) & (img[..., 2] < 60)
        assert red.sum() > 200, shading  # the edges are still drawn
        lit = img[~red & covered_mask(img)]
        assert lit.mean() > 30
        b.detach()


def test_picking_still_works(plotter):
    scene_camera(plotter)
    actor = plotter.add_mesh(sphere(30), color="white")
    ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong")
    snap(plotter)
    picker = vtk.vtkCellPicker()
    assert picker.Pick(100, 100, 0, plotter.renderer)
    assert picker.GetActor() is actor
    sel = vtk.vtkHardwareSelector()
    sel.SetRenderer(plotter.renderer)
    sel.SetArea(95, 95, 105, 105)
    res = sel.Select()
    assert res.GetNumberOfNodes() >= 1


def test_several_actors_own_materials_and_several_renderers():
    pl = offscreen_plotter((300, 150), shape=(1, 2))
    try:
        pl.set_background("black")
        actors = []
        for col, colour in enumerate([(1, 0.2, 0.2), (0.2, 0.3, 1.0)]):
            pl.subplot(0, col)
            a1 = pl.add_mesh(sphere(20).translate((-1.2, 0, 0)), color="white")
            a2 = pl.add_mesh(sphere(20).translate((1.2, 0, 0)), color="white")
            pl.camera_position = [(0, 0, 7), (0, 0, 0), (0, 1, 0)]
            ShaderBackend(a1, pl.renderer, lm.Material(ambient=0.1, diffuse=colour), [lm.AmbientLight(0.5),
                          lm.DirectionalLight((0, 0, -1))], "phong")
            ShaderBackend(a2, pl.renderer, lm.Material(diffuse=0.3, specular=0.6, shininess=30),
                          [lm.PointLight((0, 0, 5))], "gouraud")
            actors += [a1, a2]
        img = snap(pl).astype(int)
        left, right = img[:, :150], img[:, 150:]
        # renderer 0's first sphere is red, renderer 1's blue; second spheres grey
        assert left[:, :75, 0].max() > 200 and left[:, :75, 2].max() < 120
        assert right[:, :75, 2].max() > 200 and right[:, :75, 0].max() < 120
        assert left[:, 75:].max() > 100 and np.ptp(left[:, 75:][left[:, 75:].sum(-1) > 0], axis=-1).max() <= 2
    finally:
        pl.close()


def test_flat_pyvista_default_and_phong_on_flat_property(plotter):
    """pyvista's add_mesh default (flat interpolation) works in every mode."""
    scene_camera(plotter)
    actor = plotter.add_mesh(sphere(20), color="white")  # smooth_shading=False
    assert actor.GetProperty().GetInterpolation() == 0
    for shading in ("flat", "phong", "gouraud"):
        b = ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, shading)
        img = snap(plotter)
        assert not b.failed and img.mean() > 5
        b.detach()
        assert actor.GetProperty().GetInterpolation() == 0


def test_plain_vtk_actor_and_mapper(plotter):
    """A plain vtkActor with vtkPolyDataMapper: the raw vtkShaderProperty path."""
    src = vtk.vtkSphereSource()
    src.SetThetaResolution(30)
    src.SetPhiResolution(30)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(src.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    plotter.renderer.AddActor(actor)
    scene_camera(plotter)
    before = snap(plotter)
    b = ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong")
    img = snap(plotter)
    assert (img != before).any() and img.mean() > 5
    assert b.compilations >= 1
    b.detach()
    assert (snap(plotter) == before).all()


# --------------------------------------------------------------------------- refusal and fallback
def test_which_actors_the_shader_backend_takes(plotter):
    """Every kind pyvista draws with VTK's polydata mappers is taken; PBR is refused."""
    mb = pv.MultiBlock([sphere(10), sphere(10).translate((2, 0, 0))])
    a = plotter.add_mesh(mb)
    ShaderBackend(a, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "vtk").detach()
    a = plotter.add_mesh(sphere(10), style="points", render_points_as_spheres=True)
    ShaderBackend(a, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong").detach()
    tex = pv.numpy_to_texture(np.zeros((4, 4, 3), dtype=np.uint8))
    a = plotter.add_mesh(sphere(10).texture_map_to_sphere(), texture=tex)
    ShaderBackend(a, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong").detach()
    a = plotter.add_mesh(sphere(10), pbr=True)
    with pytest.raises(BackendUnavailable, match="PBR"):
        ShaderBackend(a, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong")
    nonormals = pv.Sphere()
    nonormals.point_data.clear()
    a = plotter.add_mesh(nonormals)
    user = a.GetMapper()
    with pytest.warns(RuntimeWarning, match="computed them on an internal copy"):
        b = ShaderBackend(a, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong")
    assert a.GetMapper() is not user and "Normals" not in nonormals.point_data  # the user's mesh untouched
    b.detach()
    assert a.GetMapper() is user
    ShaderBackend(a, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "flat").detach()  # flat needs none
    ShaderBackend(a, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "vtk").detach()  # VTK's normal
    with pytest.raises(ValueError, match="shading"):
        ShaderBackend(a, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "toon")


def test_no_vtk_light_draws_unlit_as_vtk():
    """With no VTK light on, VTK compiles its unlit path; lightmodel's code is skipped there."""
    imgs = []
    for use in (False, True):
        pl = offscreen_plotter(SIZE, lighting="none")
        try:
            a = pl.add_mesh(sphere(10), color="tan", ambient=0.2)
            if use:
                b = ShaderBackend(a, pl.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "vtk", own_lights=False)
            pl.render()
            imgs.append(snap(pl))
            if use:
                assert not b.failed
                b.detach()
        finally:
            pl.close()
    assert imgs[0].mean() > 5 and np.array_equal(imgs[0], imgs[1])


def test_compile_failure_warns_and_falls_back(plotter, broken_fragment_shader):
    """A program that does not compile: one warning with the log, on_failure(log), re-rendered."""
    scene_camera(plotter)
    actor = plotter.add_mesh(sphere(20), color="white")
    calls = []

    def on_failure(log):
        calls.append(log)
        # what lm.apply does: another backend takes over (here: VTK's own lighting, already restored)

    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        b = ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong", on_failure=on_failure)
        img = snap(plotter)
    assert len(calls) == 1 and "this_does_not_compile" in calls[0]
    msgs = [str(x.message) for x in w if "did not compile" in str(x.message)]
    assert len(msgs) == 1
    assert b.failed and not b.attached
    assert img[covered_mask(img)].mean() > 20  # the actor is drawn (by VTK), not black or missing
    assert not actor.GetShaderProperty().HasFragmentShaderCode()


# --------------------------------------------------------------------------- through lm.apply
def test_apply_auto_falls_back_to_numpy_on_compile_failure(plotter, broken_fragment_shader):
    """lm.apply(backend="auto"): the shader's on_failure hands over to the NumPy backend."""
    scene_camera(plotter)
    actor = plotter.add_mesh(sphere(20), color="white", smooth_shading=True)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        lit = lm.apply(actor, SCENE_MATERIAL, SCENE_LIGHTS, shading="gouraud", renderer=plotter.renderer)
        assert lit.backend == "shader"
        img = snap(plotter)
    assert lit.backend == "numpy"
    assert any("did not compile" in str(x.message) for x in w)
    ref = numpy_backend_image(sphere(20), SCENE_MATERIAL, SCENE_LIGHTS, "gouraud", color="white",
                              smooth_shading=True)
    mean_de, _, _ = compare(img, ref)
    assert mean_de < 0.5, mean_de


def test_apply_and_remove_with_the_shader_backend(plotter):
    scene_camera(plotter)
    actor = plotter.add_mesh(sphere(20), color="white")
    before = snap(plotter)
    lit = lm.apply(actor, SCENE_MATERIAL, SCENE_LIGHTS, shading="phong", renderer=plotter.renderer)
    assert lit.backend == "shader"
    assert (snap(plotter) != before).any()
    lm.remove(actor)
    assert (snap(plotter) == before).all()


# --------------------------------------------------------------------------- more coexistence
def test_users_own_replacements_are_kept_and_conflicts_refused(plotter):
    scene_camera(plotter)
    actor = plotter.add_mesh(sphere(20), color="white")
    # the user's own replacement on a tag lightmodel does not use
    actor.add_shader_replacement("fragment", "//VTK::TCoord::Impl", "//VTK::TCoord::Impl\n  // user's\n")
    b = ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong")
    assert not b.failed and snap(plotter).mean() > 5
    b.detach()
    assert "_user" in actor._shader_replacements and "lightmodel" not in actor._shader_replacements
    # a user's replacement after VTK's lighting conflicts with lightmodel's: refused, nothing left
    actor.add_shader_replacement("fragment", "//VTK::Light::Impl", "//VTK::Light::Impl\n", replace_first=False)
    with pytest.raises(BackendUnavailable, match="conflicts"):
        ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong")
    assert "lightmodel" not in actor._shader_replacements
    assert len(actor._shader_replacements["_user"]) == 2
    assert actor.GetShaderProperty().GetFragmentCustomUniforms().GetNumberOfUniforms() == 0


@pytest.mark.parametrize("shading", ["flat", "phong"])
def test_parallel_projection_matches_vtk_diffuse(shading):
    """Under parallel projection V = (0, 0, 1) (VTK keeps -vertexVC); without specular both agree."""

    def build(pl):
        pl.enable_parallel_projection()
        kw = dict(MESH_KW, specular=0.0, smooth_shading=(shading == "phong"))
        return pl.add_mesh(sphere(24), **kw)

    mean_de, frac, _ = compare(*vtk_vs_lightmodel(build, shading=shading))
    assert mean_de < 0.5 and frac >= 0.995, (mean_de, frac)


def test_flat_matches_vtk_flat_with_specular_and_point_light():
    """Flat per fragment is VTK's flat: face normal from derivatives, L and V per fragment."""

    def build(pl):
        return pl.add_mesh(sphere(16), **dict(MESH_KW, smooth_shading=False))

    mean_de, frac, _ = compare(*vtk_vs_lightmodel(build, shading="flat"))
    assert mean_de < 0.5 and frac >= 0.995, (mean_de, frac)


# --------------------------------------------------------------------------- camera-frame lights
KIT_CAMERAS = [[(1.5, 2, 2.5), (0, 0, 0), (0, 0, 1)], [(-3.0, 0.5, 1.0), (0, 0, 0.2), (0, 0, 1)],
               [(0.2, -1.2, -2.0), (0, 0, 0), (0, 1, 0)]]


def _follow_camera(backend, setup=None, move=None):
    """Images (one per camera of KIT_CAMERAS, or per step of ``move``) of one plotter with VTK's
    lighting (backend None) or lm.apply reading the renderer's lights (camera lights included), and
    what the lighting was before the plotter closed (closing releases it): backend, compilations, lights."""
    pl = offscreen_plotter(SIZE)
    try:
        if setup is not None:
            setup(pl)
        actor = pl.add_mesh(sphere(60), **MESH_KW)
        pl.camera_position = KIT_CAMERAS[0]
        lit = None
        if backend is not None:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                lit = lm.apply(actor, shading="gouraud" if backend == "numpy" else "phong", backend=backend)
        imgs = []
        for step in (move or KIT_CAMERAS):
            if move is None:
                pl.camera_position = step
            else:
                step(pl.camera)
            pl.renderer.ResetCameraClippingRange()
            imgs.append(snap(pl))
        seen = None if lit is None else SimpleNamespace(
            backend=lit.backend, lights=lit.lights,
            implementation=SimpleNamespace(compilations=getattr(lit.implementation, "compilations", None)))
        return imgs, seen
    finally:
        pl.close()


def test_light_kit_follows_the_camera_like_vtk():
    """pyvista's default light kit (a headlight and four camera lights), camera moved twice:
    |ΔRGB| <= 2/255 on 99.5 % of covered pixels at every position, one program (before camera
    lights were placed per render: mean 5/255, max 81/255; measured now: max 0/255)."""
    ref, _ = _follow_camera(None)
    got, lit = _follow_camera("shader")
    assert lit.backend == "shader" and lit.implementation.compilations == 1
    assert all(light.frame == "camera" for light in lit.lights[1:])
    for a, b in zip(ref, got, strict=True):
        mean_de, frac, worst = compare(a, b)
        assert frac >= 0.995 and mean_de < 0.5, (mean_de, frac, worst)


def test_numpy_backend_light_kit_follows_the_camera():
    """The NumPy backend places camera lights per render too (lights_in_world): per vertex vs
    VTK's per fragment, mean ΔE < 0.5 at every camera position (measured 0.25)."""
    ref, _ = _follow_camera(None)
    got, lit = _follow_camera("numpy")
    assert lit.backend == "numpy"
    for a, b in zip(ref, got, strict=True):
        mean_de, _, _ = compare(a, b)
        assert mean_de < 0.5, mean_de
    assert (got[0] != got[1]).any()


def test_camera_light_positions_scale_with_the_camera_distance():
    """A positional camera light (pyvista's "camera light", lengths in units of the distance to the
    focal point): moving the focal point along the view axis leaves the view matrix unchanged but
    moves the light; the shader follows as VTK does."""

    def setup(pl):
        pl.remove_all_lights()
        pl.add_light(pv.Light(position=(0.4, 0.3, 0.9), focal_point=(0, 0, 0), positional=True, cone_angle=120,
                              light_type="camera light"))

    moves = [lambda cam: None, lambda cam: cam.SetDistance(cam.GetDistance() * 0.55),
             lambda cam: cam.SetDistance(cam.GetDistance() * 3.0)]
    ref, _ = _follow_camera(None, setup, moves)
    got, lit = _follow_camera("shader", setup, moves)
    assert isinstance(lit.lights[1], lm.PointLight) and lit.lights[1].frame == "camera"
    assert (ref[0] != ref[1]).any()
    for a, b in zip(ref, got, strict=True):
        mean_de, frac, worst = compare(a, b)
        assert frac >= 0.995 and mean_de < 0.5, (mean_de, frac, worst)


def test_camera_lights_placed_only_when_needed(plotter, monkeypatch):
    """lights_in_world runs only for scenes with camera lights, and only when the camera moved."""
    import lightmodel.backends.shader as shader_mod

    calls = []
    real = shader_mod.lights_in_world
    monkeypatch.setattr(shader_mod, "lights_in_world", lambda lights, cam: calls.append(1) or real(lights, cam))
    scene_camera(plotter)
    actor = plotter.add_mesh(sphere(20), color="white", smooth_shading=True)
    b = ShaderBackend(actor, plotter.renderer, SCENE_MATERIAL, SCENE_LIGHTS, "phong")  # world lights only
    for _ in range(3):
        snap(plotter)
    plotter.camera.azimuth = 30
    snap(plotter)
    assert calls == []
    b.update(SCENE_MATERIAL, SCENE_LIGHTS + [lm.DirectionalLight((0, 0, -1), frame="camera")])
    for _ in range(3):
        snap(plotter)
    assert len(calls) == 1  # once after the update; unchanged camera: nothing
    plotter.camera.azimuth = 60
    snap(plotter)
    snap(plotter)
    assert len(calls) == 2


def test_closing_the_plotter_releases_the_error_watch():
    """A plotter closed with lightmodel still applied frees the backend and its VTK error observer."""
    import gc

    import lightmodel.backends.shader as shader_mod

    gc.collect()  # backends of earlier tests, not yet collected, release the watch first
    before = shader_mod._WATCH._users
    pl = pv.Plotter(off_screen=True, window_size=(64, 64))
    actor = pl.add_mesh(sphere(10), smooth_shading=True)
    lm.apply(actor, SCENE_MATERIAL, SCENE_LIGHTS, backend="shader")
    pl.screenshot(return_img=True)
    assert shader_mod._WATCH._users == before + 1
    pl.close()
    del actor, pl
    gc.collect()
    assert shader_mod._WATCH._users == before


# --------------------------------------------------------------------------- the light limit
def _many_lights(n, seed=0):
    rng = np.random.default_rng(seed)
    return [lm.AmbientLight(0.1)] + [lm.PointLight(tuple(rng.normal(size=3) * 3), intensity=1.5 / n)
                                     for _ in range(n)]


@pytest.mark.parametrize("shading", ["phong", "gouraud"])
def test_500_distinct_point_lights_render_as_the_model(shading):
    """500 lights: one fixed-count loop over a uniform array, the image as the per-pixel reference."""
    pl = offscreen_plotter((120, 120))
    try:
        actor = pl.add_mesh(pv.Sphere(theta_resolution=40, phi_resolution=40), smooth_shading=True)
        pl.ren_win.Render()  # the context's own uniform limit is known from the first render on
        lit = lm.apply(actor, lm.Material(diffuse=0.8, specular=0.3, shininess=20), _many_lights(500),
                       shading=shading, backend="shader")
        pl.ren_win.Render()
        img = pl.screenshot(return_img=True)
        assert not lit.implementation.failed
        ref = np.round(lm.render_reference(pl, shading=shading) * 255).astype(np.uint8)
        de = summarize(delta_e_image(img, ref), erode(covered_mask(img, ref), 2))
        assert de["mean"] < 0.5 and img.std() > 5, de
    finally:
        pl.close()


def test_the_light_limit_comes_from_the_context_and_auto_uses_numpy():
    from lightmodel.backends.shader import GL_MIN_UNIFORM_COMPONENTS, UNIFORM_RESERVE, uniform_limit

    pl = offscreen_plotter((64, 64))
    try:
        actor = pl.add_mesh(pv.Sphere(), smooth_shading=True)
        assert uniform_limit(pl.renderer) == (GL_MIN_UNIFORM_COMPONENTS,
                                              "the OpenGL minimum, before the window's first render")
        fits = (GL_MIN_UNIFORM_COMPONENTS - UNIFORM_RESERVE) // 16
        with pytest.raises(BackendUnavailable, match=rf"{fits + 1} lights need .* {GL_MIN_UNIFORM_COMPONENTS}"):
            lm.apply(actor, SCENE_MATERIAL, _many_lights(fits + 1)[1:], backend="shader")
        assert lm.lighting_of(actor) is None
        assert lm.apply(actor, SCENE_MATERIAL, _many_lights(fits)[1:], backend="shader").backend == "shader"
        lm.remove(actor)
        pl.ren_win.Render()
        limit, where = uniform_limit(pl.renderer)
        assert limit >= GL_MIN_UNIFORM_COMPONENTS and "GL_MAX_FRAGMENT_UNIFORM_COMPONENTS" in where
        too_many = (limit - UNIFORM_RESERVE) // 16 + 1
        with pytest.warns(RuntimeWarning, match=f"{too_many} lights need"):
            lit = lm.apply(actor, SCENE_MATERIAL, _many_lights(too_many)[1:])
        assert lit.backend == "numpy"
        lm.remove(actor)
        lit = lm.apply(actor, SCENE_MATERIAL, _many_lights(4)[1:])
        assert lit.backend == "shader"
        with pytest.warns(RuntimeWarning, match="using the NumPy backend"):  # grown past it later: NumPy
            lm.apply(actor, SCENE_MATERIAL, _many_lights(too_many)[1:], shading="gouraud")
        assert lit.backend == "numpy"
    finally:
        pl.close()


def test_an_unlit_variant_compiles():
    """A material with no diffuse or specular (lights=() in the key) still compiles: no undeclared uniform."""
    pl = offscreen_plotter((64, 64))
    try:
        actor = pl.add_mesh(sphere(10), color="red", ambient=0.3, diffuse=0.0, specular=0.0)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a compile failure warns
            lit = lm.apply(actor)
            assert lit.implementation.key.lights == () or not lit.implementation.key.lit
            pl.ren_win.Render()
        assert lit.backend == "shader" and not lit.implementation.failed
    finally:
        pl.close()
