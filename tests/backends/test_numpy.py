"""lm.apply(..., backend="numpy") on real offscreen plotters, against lm.shade evaluated independently."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter

MAT = lm.Material(ambient=0.2, diffuse=(0.9, 0.6, 0.3), specular=0.5, shininess=20)
LIGHTS = (lm.AmbientLight(0.5), lm.PointLight((3, 2, 4), diffuse=(1, 0.9, 0.8)), lm.DirectionalLight((1, 0, -1), intensity=0.5))


def _front_colors(lit):
    impl = lit.implementation
    arr, _ = impl._arrays["lightmodel_front"]
    return arr.astype(float) / 255


def _analytic_sphere(res=24):
    s = pv.Sphere(radius=1.0, theta_resolution=res, phi_resolution=res)
    s.point_data["Normals"] = s.points / np.linalg.norm(s.points, axis=1, keepdims=True)
    return s


def _rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def test_gouraud_colours_match_shade_for_scaled_rotated_actor():
    pl = offscreen_plotter()
    mesh = _analytic_sphere()
    actor = pl.add_mesh(mesh, smooth_shading=True)
    actor.scale = (2.0, 1.0, 0.5)
    actor.orientation = (20, 35, -10)
    pl.camera_position = [(6, 4, 5), (0, 0, 0), (0, 0, 1)]
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    grab(pl)  # pyvista's first real render (pl.render() is a no-op before it)
    M = np.array([[actor.GetMatrix().GetElement(i, j) for j in range(4)] for i in range(4)])
    A = M[:3, :3]
    u = mesh.points / np.linalg.norm(mesh.points, axis=1, keepdims=True)
    P = mesh.points @ A.T + M[:3, 3]
    N = u @ np.linalg.inv(A)  # (A^-T u)^T: the analytic normal of the transformed ellipsoid
    want = lm.shade(P, N, MAT, LIGHTS, eye=pl.camera.position)
    np.testing.assert_allclose(_front_colors(lit), want, atol=0.5 / 255 + 1e-6)
    back = lit.implementation._arrays["lightmodel_back"][0] / 255
    np.testing.assert_allclose(back, lm.shade(P, -N, MAT, LIGHTS, eye=pl.camera.position), atol=0.5 / 255 + 1e-6)
    pl.close()


def test_rendered_pixels_are_the_computed_colour():
    # A plane facing a parallel camera under a directional light: one colour everywhere.
    pl = offscreen_plotter()
    plane = pv.Plane(i_size=4, j_size=4)
    actor = pl.add_mesh(plane)
    pl.enable_parallel_projection()
    pl.view_xy()
    m = lm.Material(ambient=0.1, diffuse=(0.7, 0.5, 0.2), specular=0.3, shininess=5)
    lights = [lm.AmbientLight(), lm.DirectionalLight((0.3, 0.2, -1))]
    lm.apply(actor, m, lights, shading="gouraud", backend="numpy")
    img = grab(pl)
    want = lm.shade([[0, 0, 0]], [[0, 0, 1]], m, lights, view_direction=pl.camera.direction)[0]
    centre = img[90:110, 90:110].reshape(-1, 3).astype(float)
    np.testing.assert_allclose(centre, np.tile(np.rint(want * 255), (len(centre), 1)), atol=1)
    pl.close()


def test_back_faces_lit_with_flipped_normal():
    pl = offscreen_plotter()
    plane = pv.Plane(i_size=4, j_size=4)  # normal +z
    actor = pl.add_mesh(plane)
    pl.enable_parallel_projection()
    pl.camera_position = [(0, 0, -10), (0, 0, 0), (0, 1, 0)]  # looking at the back
    m = lm.Material(diffuse=(0.2, 0.8, 0.4))
    lights = [lm.DirectionalLight((0, 0, 1))]  # light travels +z: lights the back only
    lm.apply(actor, m, lights, shading="flat", backend="numpy")
    img = grab(pl)
    np.testing.assert_allclose(img[100, 100].astype(float), np.rint(np.array([0.2, 0.8, 0.4]) * 255), atol=1)
    pl.close()


def test_flat_colours_per_face_at_centroid():
    pl = offscreen_plotter()
    mesh = pv.Icosahedron()
    mesh.clear_data()  # pyvista shows its FaceIndex cell scalars otherwise
    actor = pl.add_mesh(mesh)
    lit = lm.apply(actor, MAT, LIGHTS, shading="flat", backend="numpy")
    grab(pl)  # pyvista's first real render (pl.render() is a no-op before it)
    faces = mesh.regular_faces
    tri = mesh.points[faces]
    centroids = tri.mean(axis=1)
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    # One actor draws both sides: each face in the colour of the side the eye sees.
    eye = np.array(pl.camera.position)
    facing = np.einsum("ij,ij->i", normals, eye - centroids) >= 0
    assert 0 < facing.sum() < len(faces)
    want = lm.shade(centroids, np.where(facing[:, None], normals, -normals), MAT, LIGHTS, eye=eye)
    np.testing.assert_allclose(_front_colors(lit), want, atol=0.5 / 255 + 1e-6)
    assert not pl.renderer.HasViewProp(lit.implementation._back)
    pl.close()


def test_scalar_colours_multiply_ka_kd():
    pl = offscreen_plotter()
    mesh = _analytic_sphere(12)
    mesh.point_data["height"] = mesh.points[:, 2]
    actor = pl.add_mesh(mesh, scalars="height", cmap="viridis", smooth_shading=True)
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    grab(pl)  # pyvista's first real render (pl.render() is a no-op before it)
    # The colours VTK's lookup table gives each height (unquantised doubles; the backend
    # reads VTK's 8-bit mapped colours, hence the extra half step of tolerance).
    lut = lit.implementation._user_mapper.GetLookupTable()
    def colour(h):
        rgb = [0.0, 0.0, 0.0]
        lut.GetColor(float(h), rgb)
        return rgb

    c = np.array([colour(h) for h in mesh.point_data["height"]])
    want = lm.shade(mesh.points, mesh.point_data["Normals"], MAT, LIGHTS, eye=pl.camera.position, colors=c)
    np.testing.assert_allclose(_front_colors(lit), want, atol=1.0 / 255 + 1e-6)
    assert np.ptp(c, axis=0).max() > 0.5  # really coloured by data
    pl.close()


def test_remove_restores_pixels_and_leaves_user_objects_alone():
    pl = offscreen_plotter()
    mesh = _analytic_sphere(16)
    mesh.point_data["height"] = mesh.points[:, 2]
    arrays_before = {k: mesh.point_data[k].copy() for k in mesh.point_data}
    actor = pl.add_mesh(mesh, scalars="height", smooth_shading=True, specular=0.3)
    prop, mapper = actor.GetProperty(), actor.GetMapper()
    settings_before = (prop.GetAmbient(), prop.GetDiffuse(), prop.GetSpecular(), prop.GetLighting(),
                       prop.GetInterpolation(), prop.GetBackfaceCulling())
    before = grab(pl)
    lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    lit_img = grab(pl)
    assert not np.array_equal(lit_img, before)
    assert prop.GetLighting() and (prop.GetAmbient(), prop.GetDiffuse()) == settings_before[:2]
    lm.remove(actor)
    after = grab(pl)
    assert np.array_equal(after, before)
    assert actor.GetProperty() is prop and actor.GetMapper() is mapper
    assert settings_before == (prop.GetAmbient(), prop.GetDiffuse(), prop.GetSpecular(), prop.GetLighting(),
                               prop.GetInterpolation(), prop.GetBackfaceCulling())
    assert set(mesh.point_data) == set(arrays_before)
    for k, v in arrays_before.items():
        assert np.array_equal(mesh.point_data[k], v)
    assert pl.renderer.GetActors().GetNumberOfItems() == 1
    lm.remove(actor)  # removing twice does nothing
    pl.close()


def test_prop_edits_while_attached_reach_the_users_property():
    pl = offscreen_plotter()
    actor = pl.add_mesh(pv.Sphere())
    prop = actor.GetProperty()
    lm.apply(actor, MAT, LIGHTS, shading="flat", backend="numpy")
    actor.prop.opacity = 0.5
    grab(pl)  # pyvista's first real render (pl.render() is a no-op before it)
    assert prop.GetOpacity() == 0.5
    lm.remove(actor)
    assert actor.prop.opacity == 0.5
    pl.close()


def test_only_specular_recomputed_when_only_the_camera_moves():
    pl = offscreen_plotter()
    actor = pl.add_mesh(_analytic_sphere(16), smooth_shading=True)
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    grab(pl)  # pyvista's first real render (pl.render() is a no-op before it)
    ev = lit.implementation.evaluations
    full = ev["full"]
    pl.render()  # nothing changed
    assert ev == {"full": full, "specular": ev["specular"]} and ev["full"] == full
    spec = ev["specular"]
    pl.camera.azimuth = 30
    pl.render()
    assert (ev["full"], ev["specular"]) == (full, spec + 1)
    actor.position = (0.5, 0, 0)
    pl.render()
    assert ev["full"] == full + 1
    lm.apply(actor, MAT.replace(diffuse=0.3), LIGHTS, shading="gouraud", backend="numpy")  # in place
    assert ev["full"] == full + 2
    pl.close()


def test_auto_falls_back_to_numpy_when_shader_unavailable(monkeypatch):
    from lightmodel.backends import shader

    class Refusing(shader.ShaderBackend):  # the shader backend, as it is where shaders cannot work
        def __init__(self, *a, **k):
            raise lm.BackendUnavailable("test: no shaders here")

    monkeypatch.setattr(shader, "ShaderBackend", Refusing)
    pl = offscreen_plotter()
    actor = pl.add_mesh(_analytic_sphere(12), smooth_shading=True)
    with pytest.warns(RuntimeWarning, match="no shaders here"):
        lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud")
    assert lit.backend == "numpy"
    with pytest.raises(lm.BackendUnavailable):
        lm.remove(actor)
        lm.apply(actor, MAT, LIGHTS, backend="shader")
    pl.close()


class TestBadInput:
    def test_not_an_actor(self):
        with pytest.raises(TypeError, match="actor must be a pyvista or VTK actor"):
            lm.apply(pv.Sphere(), MAT, LIGHTS)

    @pytest.mark.parametrize("kw, words", [(dict(shading="smooth"), "shading='smooth' is not one of"),
                                           (dict(backend="gpu"), "backend='gpu' is not one of"),
                                           (dict(shading="phong", backend="numpy"), "NumPy backend")])
    def test_bad_choices(self, kw, words):
        pl = offscreen_plotter()
        actor = pl.add_mesh(pv.Sphere())
        with pytest.raises(ValueError, match=words.replace("(", r"\(")):
            lm.apply(actor, MAT, LIGHTS, **kw)
        pl.close()

    def test_bad_material_and_lights(self):
        pl = offscreen_plotter()
        actor = pl.add_mesh(pv.Sphere())
        with pytest.raises(TypeError, match="material must be a lightmodel.Material"):
            lm.apply(actor, {"diffuse": 1}, LIGHTS)
        with pytest.raises(TypeError, match=r"lights\[0\]"):
            lm.apply(actor, MAT, [pv.Light()])
        pl.close()

    def test_actor_not_in_a_plotter(self):
        import vtk

        with pytest.raises(ValueError, match="not in any open pyvista Plotter"):
            lm.apply(vtk.vtkActor(), MAT, LIGHTS)


def test_follows_changes_of_scalars_range_and_points():
    pl = offscreen_plotter()
    mesh = _analytic_sphere(12)
    mesh.point_data["z"] = mesh.points[:, 2]
    actor = pl.add_mesh(mesh, scalars="z", smooth_shading=True, clim=(-0.5, 0.5))
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    grab(pl)
    first = _front_colors(lit).copy()
    # While the NumPy backend is attached the actor draws through an internal mapper: the user's is
    # lit.user_mapper (what pyvista's clim / update_scalar_bar_range change).
    lit.user_mapper.scalar_range = (0.0, 5.0)
    grab(pl)
    assert np.abs(_front_colors(lit) - first).max() > 0.1
    second = _front_colors(lit).copy()
    mesh.points[:] = mesh.points * 2 + 1.0  # moved in place, then marked modified as VTK needs
    mesh.Modified()
    grab(pl)
    moved = lm.shade(mesh.points, mesh.point_data["Normals"], MAT, LIGHTS, eye=pl.camera.position,
                     colors=None)
    assert np.abs(_front_colors(lit) - second).max() > 0.01
    assert _front_colors(lit).shape == moved.shape
    pl.close()


def test_idle_render_modifies_nothing():
    pl = offscreen_plotter()
    actor = pl.add_mesh(_analytic_sphere(12), smooth_shading=True)
    lit = lm.apply(actor, MAT, LIGHTS, shading="gouraud", backend="numpy")
    grab(pl)
    grab(pl)
    impl = lit.implementation
    times = (impl._prop.GetMTime(), impl._back.GetProperty().GetMTime(), impl._back.GetMTime())
    pl.render()
    assert (impl._prop.GetMTime(), impl._back.GetProperty().GetMTime(), impl._back.GetMTime()) == times
    pl.close()
