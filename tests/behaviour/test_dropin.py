"""Drop-in conformance: plain ``lm.apply(actor)`` keeps VTK's picture.

Each row of the table builds one pyvista scene twice, in fresh plotters: once as
VTK draws it, once with ``lm.apply(actor)`` (no keyword) on every actor. The
two images are compared by pyvista's own image-regression metric
(``pyvista.compare_images``, error below 500 as pyvista's image tests use) and
by the mean CIEDE2000 over the pixels either image covers (below 1). Each row
records which backend drew each actor; over the table at least 95 % are drawn
by the shader backend (lightmodel's lighting, not VTK's).

VTK's image is the oracle here: lightmodel's defaults claim to reproduce it, and
VTK's shaders share no code with lightmodel's. Mirrored actors are not in the
table (VTK lights them from inside; lightmodel does not): they are checked by
invariance in ``test_mirrored_sphere_is_the_same_sphere``.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from lightmodel.metrics import covered_mask, delta_e_image, erode, summarize
from tests.support.render import offscreen_plotter

SIZE = (240, 240)
#: pyvista's image-regression threshold (pytest-pyvista's default error_value)
PYVISTA_ERROR = 500.0
MEAN_DE = 1.0


def _sphere(n=30):
    return pv.Sphere(theta_resolution=n, phi_resolution=n)


def _no_normals(mesh):
    mesh = mesh.copy()
    mesh.point_data.clear()
    mesh.cell_data.clear()
    return mesh


def _texture():
    u = np.linspace(0, 1, 64)
    img = np.zeros((64, 64, 3), np.uint8)
    img[..., 0] = (255 * u)[None, :]
    img[..., 1] = (255 * u)[:, None]
    img[::8] = 255
    return pv.numpy_to_texture(img)


def _mixed():
    s = _sphere(16)
    lines = pv.Spline(np.c_[np.linspace(-1.2, 1.2, 20), np.sin(np.linspace(0, 6, 20)) * 0.3,
                            np.full(20, 0.8)], 40)
    return s.merge(lines, merge_points=False)


def _scalars(mesh, cell=False):
    mesh = mesh.copy()
    if cell:
        mesh.cell_data["c"] = np.arange(mesh.n_cells) % 7
    else:
        mesh.point_data["z"] = mesh.points[:, 2]
    return mesh


# Each builder adds the scene to a plotter and returns the actors lightmodel is applied to.
# ``plotter`` gives the Plotter keywords, ``after`` a change made after apply (both sides).
ROWS = {
    "flat default": dict(build=lambda pl: [pl.add_mesh(_sphere())]),
    "smooth": dict(build=lambda pl: [pl.add_mesh(_sphere(), smooth_shading=True)]),
    "smooth specular": dict(build=lambda pl: [pl.add_mesh(_sphere(), smooth_shading=True, specular=0.6,
                                                          specular_power=20, color="tan")]),
    "no normals": dict(build=lambda pl: [pl.add_mesh(_no_normals(_sphere()), interpolation="phong")]),
    "lighting off": dict(build=lambda pl: [pl.add_mesh(_sphere(), lighting=False, color="salmon")]),
    "no lights": dict(plotter=dict(lighting="none"), build=lambda pl: [pl.add_mesh(_sphere(), color="gold")]),
    "lights added later": dict(plotter=dict(lighting="none"), build=lambda pl: [pl.add_mesh(_sphere(),
                                                                                           smooth_shading=True)],
                               after=lambda pl: pl.add_light(pv.Light(position=(2, 3, 4), light_type="scene light"))),
    "light switched off later": dict(build=lambda pl: [pl.add_mesh(_sphere(), smooth_shading=True)],
                                     after=lambda pl: pl.renderer.lights[1].switch_off()),
    "light kit": dict(build=lambda pl: [pl.add_mesh(pv.ParametricTorus(), smooth_shading=True, specular=0.3)]),
    "three lights": dict(plotter=dict(lighting="three lights"),
                         build=lambda pl: [pl.add_mesh(pv.ParametricTorus(), smooth_shading=True)]),
    "lone headlight": dict(plotter=dict(lighting="none"),
                           build=lambda pl: (pl.add_light(pv.Light(light_type="headlight")),
                                             [pl.add_mesh(_sphere(), smooth_shading=True)])[1]),
    "scene and camera lights": dict(
        plotter=dict(lighting="none"),
        build=lambda pl: (pl.add_light(pv.Light(position=(3, 1, 2), light_type="scene light", positional=True,
                                                cone_angle=90, attenuation_values=(1, 0.1, 0))),
                          pl.add_light(pv.Light(position=(-1, 1, 1), light_type="camera light", intensity=0.5)),
                          [pl.add_mesh(_sphere(), smooth_shading=True, specular=0.4)])[2]),
    "spot light": dict(plotter=dict(lighting="none"),
                       build=lambda pl: (pl.add_light(pv.Light(position=(0, 0, 3), focal_point=(0.2, 0, 0),
                                                               light_type="scene light", positional=True,
                                                               cone_angle=20, exponent=2)),
                                         [pl.add_mesh(_sphere(60), smooth_shading=True)])[1]),
    "point scalars": dict(build=lambda pl: [pl.add_mesh(_scalars(_sphere()), scalars="z", smooth_shading=True)]),
    "cell scalars": dict(build=lambda pl: [pl.add_mesh(_scalars(_sphere(), cell=True), scalars="c")]),
    "texture": dict(build=lambda pl: [pl.add_mesh(_sphere().texture_map_to_sphere(), texture=_texture(),
                                                  smooth_shading=True)]),
    "backface property": dict(build=lambda pl: (lambda a: (setattr(a, "backface_prop", pv.Property(color="red",
                                                                                                    ambient=0.2)),
                                                           [a])[1])(pl.add_mesh(_sphere().clip("x"),
                                                                                smooth_shading=True))),
    "opacity": dict(build=lambda pl: [pl.add_mesh(_sphere(), opacity=0.5, smooth_shading=True),
                                      pl.add_mesh(pv.Cube(center=(0, 0, -1)), color="green")]),
    "edges": dict(build=lambda pl: [pl.add_mesh(_sphere(16), show_edges=True, edge_color="blue")]),
    "points": dict(build=lambda pl: [pl.add_mesh(pv.PolyData(_sphere(20).points), point_size=6)]),
    "points with normals": dict(build=lambda pl: [pl.add_mesh(_sphere(20), style="points", point_size=6,
                                                              smooth_shading=True)]),
    "spheres": dict(build=lambda pl: [pl.add_mesh(pv.PolyData(_sphere(12).points), render_points_as_spheres=True,
                                                  point_size=18, color="orange")]),
    "lines": dict(build=lambda pl: [pl.add_mesh(_sphere(12).extract_all_edges(), line_width=2)]),
    "tubes": dict(build=lambda pl: [pl.add_mesh(_sphere(10).extract_all_edges(), render_lines_as_tubes=True,
                                                line_width=8, color="teal")]),
    "mixed mesh": dict(build=lambda pl: [pl.add_mesh(_mixed(), line_width=3)]),
    "multiblock": dict(build=lambda pl: [pl.add_composite(pv.MultiBlock([_sphere(), pv.Cube(center=(1.5, 0, 0))]),
                                                          color="w")[0]]),
    "wireframe": dict(build=lambda pl: [pl.add_mesh(_sphere(16), style="wireframe", line_width=2)]),
    "shadows": dict(plotter=dict(lighting="none"),
                    build=lambda pl: (pl.add_light(pv.Light(position=(1, 2, 4), focal_point=(0, 0, 0),
                                                            light_type="scene light", positional=True,
                                                            cone_angle=50)),
                                      pl.enable_shadows(),
                                      [pl.add_mesh(_sphere(), smooth_shading=True),
                                       pl.add_mesh(pv.Plane(center=(0, 0, -1), i_size=5, j_size=5))])[2]),
    "ssao": dict(build=lambda pl: (pl.enable_ssao(radius=0.5),
                                   [pl.add_mesh(_sphere(), smooth_shading=True),
                                    pl.add_mesh(pv.Cube(center=(0.6, 0.6, 0.6)))])[1]),
    "eye-dome lighting": dict(build=lambda pl: (pl.enable_eye_dome_lighting(),
                                                [pl.add_mesh(pv.PolyData(_sphere(24).points), point_size=5)])[1]),
    "parallel projection": dict(build=lambda pl: (pl.enable_parallel_projection(),
                                                  [pl.add_mesh(pv.ParametricTorus(), smooth_shading=True)])[1]),
    "subplots": dict(plotter=dict(shape=(1, 2)),
                     build=lambda pl: [pl.add_mesh(_sphere(), smooth_shading=True),
                                       (pl.subplot(0, 1), pl.add_mesh(pv.Cube(), color="tan"))[1]]),
    "anti-aliasing": dict(build=lambda pl: (pl.enable_anti_aliasing("ssaa"),
                                            [pl.add_mesh(_sphere(), smooth_shading=True)])[1]),
    # llvmpipe draws depth-peeled scenes blank for VTK's own lighting too: the row checks that
    # lightmodel's image stays identical to VTK's, whatever that is
    "depth peeling": dict(allow_blank=True, build=lambda pl: (pl.enable_depth_peeling(),
                                            [pl.add_mesh(_sphere(), opacity=0.6),
                                             pl.add_mesh(pv.Cube(center=(0, 0, -0.8)), opacity=0.6, color="red")])[1]),
}


def _render(row, use):
    pl = offscreen_plotter(SIZE, **row.get("plotter", {}))
    try:
        pl.camera_position = [(3.0, 2.0, 4.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
        actors = row["build"](pl)
        lits = []
        if use:
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # the drop-in lights these kinds: no warning expected
                lits = [lm.apply(a) for a in actors]
        pl.render()
        if "after" in row:
            row["after"](pl)
        pl.render()
        img = pl.screenshot(return_img=True)
        backends = [lm.lighting_of(a).backend if lm.lighting_of(a) else None for a in actors] if use else []
        return img, backends, lits
    finally:
        pl.close()


_SHARE: dict = {}


@pytest.mark.parametrize("name", list(ROWS))
def test_plain_apply_keeps_vtks_picture(name):
    row = ROWS[name]
    vtk_img, _, _ = _render(row, use=False)
    lm_img, backends, _ = _render(row, use=True)
    _SHARE[name] = backends
    error = pv.compare_images(vtk_img, lm_img)
    mask = covered_mask(vtk_img, lm_img)
    de = summarize(delta_e_image(vtk_img, lm_img), mask)
    assert row.get("allow_blank") or mask.sum() > 100, "the scene drew nothing"
    assert error < PYVISTA_ERROR and (de["pixels"] == 0 or de["mean"] < MEAN_DE), (name, error, de, backends)
    assert all(b is not None for b in backends), backends


def test_the_shader_backend_draws_the_table():
    """At least 95 % of the table's actors are lit by lightmodel's shader, not left to VTK."""
    for name in ROWS:
        if name not in _SHARE:
            _SHARE[name] = _render(ROWS[name], use=True)[1]
    drawn = [b for bs in _SHARE.values() for b in bs]
    share = drawn.count("shader") / len(drawn)
    assert share >= 0.95, (share, {k: v for k, v in _SHARE.items() if any(b != "shader" for b in v)})


def test_pbr_is_left_exactly_as_vtk_draws_it():
    imgs = []
    for use in (False, True):
        pl = offscreen_plotter(SIZE)
        actor = pl.add_mesh(_sphere(), pbr=True, metallic=0.5, roughness=0.3, color="gold")
        if use:
            with pytest.warns(RuntimeWarning, match="PBR"):
                lit = lm.apply(actor)
            assert lit.backend == "vtk" and lm.lighting_of(actor) is lit
            assert actor.GetShaderProperty().GetFragmentCustomUniforms().GetNumberOfUniforms() == 0
        pl.render()
        imgs.append(pl.screenshot(return_img=True))
        pl.close()
    assert np.array_equal(imgs[0], imgs[1])


def test_a_volume_is_left_to_vtk_with_one_warning():
    pl = offscreen_plotter(SIZE)
    vol = pl.add_volume(pv.Wavelet(extent=(0, 8, 0, 8, 0, 8)))
    with pytest.warns(RuntimeWarning, match="vtkVolume|drawn by VTK"):
        lit = lm.apply(vol)
    assert lit.backend == "vtk"
    pl.render()
    lm.remove(vol)
    assert lm.lighting_of(vol) is None
    pl.close()


def test_default_shading_follows_the_property_interpolation():
    """shading='vtk': a flat property is lit per face, a smooth one per fragment, switched at any render.

    Checked against lightmodel's per-pixel reference (ray cast in NumPy) of each mode.
    """
    pl = offscreen_plotter(SIZE)
    pl.camera_position = [(3.0, 2.0, 4.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    actor = pl.add_mesh(_sphere(12))  # pyvista's default: flat
    lit = lm.apply(actor, lm.Material(diffuse=0.8, specular=0.5, shininess=20), lm.PointLight((2, 3, 4)))
    shots = {}
    for interpolation in ("flat", "phong", "flat"):
        actor.prop.interpolation = interpolation
        pl.render()
        img = pl.screenshot(return_img=True)
        ref = {m: np.round(lm.render_reference(pl, shading=m) * 255).astype(np.uint8) for m in ("flat", "phong")}
        mask = erode(covered_mask(img, ref["flat"]), 2)  # silhouettes: coverage differs by a pixel
        de = {m: summarize(delta_e_image(img, r), mask)["mean"] for m, r in ref.items()}
        shots.setdefault(interpolation, []).append(de)
    assert lit.shading == "vtk" and lit.backend == "shader"
    for de in shots["flat"]:
        assert de["flat"] < 1.0 < de["phong"], shots
    assert shots["phong"][0]["phong"] < 1.0 < shots["phong"][0]["flat"], shots
    pl.close()


# --------------------------------------------------------------------------- mirrored actors
MIRROR_CASES = [("shader", "vtk"), ("shader", "phong"), ("shader", "gouraud"), ("shader", "flat"),
                ("numpy", "gouraud"), ("numpy", "flat"), ("reference", "phong"), ("reference", "gouraud"),
                ("reference", "flat")]


def _mirror_scene(mirror, backend, shading):
    """A sphere lit from a light in the mirror plane x = 0, seen along -z: mirroring it about x = 0 gives
    the same sphere, so its image is the unmirrored image mirrored left-right."""
    pl = offscreen_plotter((160, 160))  # a VTK light on: lightmodel's own lights replace its effect
    try:
        pl.background_color = "black"
        pl.camera_position = [(0.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
        mesh = pv.Sphere(theta_resolution=48, phi_resolution=48).rotate_x(23)  # rotate_x keeps x -> -x symmetry
        actor = pl.add_mesh(mesh, smooth_shading=True)
        actor.scale = (-1.0, 1.0, 1.0) if mirror else (1.0, 1.0, 1.0)
        material = lm.Material(ambient=0.1, diffuse=0.7, specular=0.4, shininess=30)
        lights = [lm.AmbientLight(0.2), lm.PointLight((0.0, 2.0, 5.0))]
        lit = lm.apply(actor, material, lights, shading="phong" if backend == "reference" else shading,
                       backend="shader" if backend == "reference" else backend)
        assert lit.backend == ("shader" if backend == "reference" else backend)
        pl.render()
        if backend == "reference":
            return np.round(lm.render_reference(pl, shading=shading) * 255).astype(np.uint8)
        return pl.screenshot(return_img=True)
    finally:
        pl.close()


@pytest.mark.parametrize("backend,shading", MIRROR_CASES)
def test_mirrored_sphere_is_the_same_sphere(backend, shading):
    """det(M) < 0 flips which side faces the viewer; lightmodel still lights the outside (VTK does not)."""
    plain = _mirror_scene(False, backend, shading)
    mirrored = _mirror_scene(True, backend, shading)
    back = plain[:, ::-1]
    cp, cm = plain.sum(2) > 0, mirrored.sum(2) > 0
    assert cp.sum() > 1000 and plain[cp].std() > 20  # lit, not flat-coloured
    assert abs(plain[cp].mean() - mirrored[cm].mean()) <= 2.0, (plain[cp].mean(), mirrored[cm].mean())
    mask = covered_mask(back, mirrored, background=np.zeros(3, np.uint8))
    de = summarize(delta_e_image(back, mirrored), mask)
    assert de["mean"] < 1.0, de


def test_vtk_itself_lights_a_mirrored_sphere_from_inside():
    """What the invariance above goes beyond: VTK's own image of the mirrored sphere is far darker."""
    means = []
    for mirror in (False, True):
        pl = offscreen_plotter((160, 160))
        pl.background_color = "black"
        actor = pl.add_mesh(pv.Sphere(theta_resolution=48, phi_resolution=48), smooth_shading=True)
        actor.scale = (-1.0, 1.0, 1.0) if mirror else (1.0, 1.0, 1.0)
        pl.render()
        img = pl.screenshot(return_img=True)
        means.append(img[img.sum(2) > 0].mean())
        pl.close()
    assert means[1] < 0.5 * means[0], means


# --------------------------------------------------------------------------- render passes
def _pass_scene(pl, passes):
    pl.camera_position = [(3.0, 2.0, 4.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    pl.add_light(pv.Light(position=(1, 2, 4), focal_point=(0, 0, 0), light_type="scene light", positional=True,
                          cone_angle=50))
    if "shadows" in passes:
        pl.enable_shadows()
    if "ssao" in passes:
        pl.enable_ssao(radius=0.5)
    return [pl.add_mesh(_sphere(), smooth_shading=True), pl.add_mesh(pv.Plane(center=(0, 0, -1), i_size=5, j_size=5))]


@pytest.mark.parametrize("passes", ["shadows", "ssao"])
def test_render_passes_still_show_under_lightmodel(passes):
    """The pass changes the picture (shadow, occlusion), and it still does with lightmodel's lighting."""
    imgs = {}
    for with_pass in (False, True):
        pl = offscreen_plotter(SIZE, lighting="none")
        actors = _pass_scene(pl, passes if with_pass else "")
        for a in actors:
            assert lm.apply(a).backend == "shader"
        pl.render()
        imgs[with_pass] = pl.screenshot(return_img=True).astype(float)
        pl.close()
    changed = np.abs(imgs[True] - imgs[False]).max(axis=2) > 20
    assert changed.mean() > 0.01, changed.mean()


def test_a_lone_headlight_with_specular_differs_on_purpose():
    """VTK's lone headlight has specular pow(N_z, P) (lighting complexity 1); lightmodel keeps the classic
    max(V·R, 0)^P, a narrower highlight. Within pyvista's threshold, above ΔE 1: listed in the README with
    these figures; lightmodel's image is the model's (its per-pixel reference)."""
    imgs, ref = [], None
    for use in (False, True):
        pl = offscreen_plotter(SIZE, lighting="none")
        pl.add_light(pv.Light(light_type="headlight"))
        pl.camera_position = [(3.0, 2.0, 4.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
        a = pl.add_mesh(_sphere(), smooth_shading=True, specular=0.5, specular_power=20)
        if use:
            lm.apply(a)
        pl.ren_win.Render()
        imgs.append(pl.screenshot(return_img=True))
        if use:
            ref = np.round(lm.render_reference(pl) * 255).astype(np.uint8)
        pl.close()
    mask = covered_mask(*imgs)
    vs_vtk = summarize(delta_e_image(imgs[0], imgs[1]), mask)
    assert pv.compare_images(imgs[0], imgs[1]) < PYVISTA_ERROR
    assert 1.0 < vs_vtk["mean"] < 3.0, vs_vtk  # README: mean 2.0, p95 9.7
    vs_model = summarize(delta_e_image(ref, imgs[1]), erode(mask, 2))
    assert vs_model["mean"] < 0.5, vs_model


@pytest.mark.parametrize("shading", ["phong", "gouraud"])
def test_smooth_shading_on_a_mesh_without_normals_computes_them_on_a_copy(shading):
    """As pyvista's smooth_shading: point normals computed once, on an internal copy; the model's image."""
    mesh = _no_normals(_sphere(24))
    pl = offscreen_plotter(SIZE)
    pl.camera_position = [(3.0, 2.0, 4.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    actor = pl.add_mesh(mesh)
    user = actor.GetMapper()
    with pytest.warns(RuntimeWarning, match="internal copy"):
        lit = lm.apply(actor, lm.Material(diffuse=0.8, specular=0.4, shininess=20), lm.PointLight((2, 3, 4)),
                       shading=shading)
    assert lit.backend == "shader" and lit.user_mapper is user
    pl.ren_win.Render()
    img = pl.screenshot(return_img=True)
    ref = np.round(lm.render_reference(pl, shading=shading) * 255).astype(np.uint8)
    de = summarize(delta_e_image(img, ref), erode(covered_mask(img, ref), 2))
    assert de["mean"] < 0.5, de
    assert len(mesh.point_data) == 0  # the user's mesh is untouched
    lm.remove(actor)
    assert actor.GetMapper() is user
    pl.close()


def _everything(pl):
    mesh = _scalars(_sphere())
    pl.add_mesh(mesh, scalars="z", show_scalar_bar=True)
    pl.add_mesh(pv.Cube(center=(1.6, 0, 0)), color="tan", show_edges=True)
    pl.add_composite(pv.MultiBlock([_scalars(_sphere(12)).translate((0, 1.6, 0))]), scalars="z")
    pl.add_text("lightmodel", font_size=10)
    pl.add_point_labels(np.array([[0.0, 0.0, 1.0]]), ["top"])
    pl.add_legend([["sphere", "red"]])
    pl.add_axes()
    pl.show_bounds()
    pl.add_volume(pv.Wavelet(extent=(0, 6, 0, 6, 0, 6)).scale(0.05).translate((-1.5, -1.5, -1.5)), show_scalar_bar=False)
    return list(pl.renderer.actors.values())


def test_every_prop_pyvista_adds_is_accepted_and_the_picture_kept():
    """lm.apply on every prop of a busy scene (text, labels, legend, axes, bounds, scalar bar, volume,
    composite with scalars): surfaces lit by the shader, the rest left to VTK with one warning per
    kind, no exception, and VTK's picture within pyvista's threshold."""
    imgs = []
    for use in (False, True):
        pl = offscreen_plotter(SIZE)
        pl.camera_position = [(4.0, 3.0, 6.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
        props = _everything(pl)
        if use:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                lits = [lm.apply(p) for p in props]
            kinds = [str(w.message) for w in caught]
            assert len(kinds) == len(set(kinds))  # once per kind
            backends = [lit.backend for lit in lits]
            assert backends.count("shader") >= 3 and set(backends) <= {"shader", "vtk"}, backends
        pl.ren_win.Render()
        imgs.append(pl.screenshot(return_img=True))
        if use:
            for p in props:
                lm.remove(p)
        pl.close()
    assert pv.compare_images(imgs[0], imgs[1]) < PYVISTA_ERROR


def test_gouraud_with_shadows_says_it_draws_no_shadows():
    pl = offscreen_plotter(SIZE, lighting="none")
    actors = _pass_scene(pl, "shadows")
    with pytest.warns(RuntimeWarning, match="without shadows"):
        lit = lm.apply(actors[1], shading="gouraud")
    assert lit.backend == "shader" and lit.implementation.key.shadows == ()
    pl.close()
