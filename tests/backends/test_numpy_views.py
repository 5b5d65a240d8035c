"""lightmodel.backends.numpy on camera moves: only the work the view needs.

Without a specular term nothing depends on the eye, so a camera move changes no colour array
(VTK re-uploads nothing); with one, both sides' colours follow the eye and equal lm.shade's.
Flat triangles are drawn by one actor in the colour of each face's visible side: the same picture
as the two actors, which every other mesh gets. A move lights only the vertices and faces that can
show in the view (frustum culling): the same pictures as lighting all of them, zoomed in, moved
and zoomed back out.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from vtk.util.numpy_support import vtk_to_numpy

import lightmodel as lm
from tests.support.render import grab, offscreen_plotter

LIGHTS = (lm.AmbientLight(0.3), lm.PointLight((3, 2, 4)), lm.DirectionalLight((1, 0, -1), intensity=0.5))


def _arrays(lit):
    return lit.implementation._arrays


def test_without_specular_a_camera_move_touches_no_colour():
    pl = offscreen_plotter()
    actor = pl.add_mesh(pv.Sphere(theta_resolution=24, phi_resolution=24), smooth_shading=True)
    lit = lm.apply(actor, lm.Material(ambient=0.2, diffuse=0.7, specular=0.0), LIGHTS, shading="gouraud",
                   backend="numpy")
    before = grab(pl)
    ev = lit.implementation.evaluations
    mtimes = {k: v[1].GetMTime() for k, v in _arrays(lit).items()}
    colours = {k: v[0].copy() for k, v in _arrays(lit).items()}
    pl.camera.azimuth = 40
    pl.ren_win.Render()
    assert ev["specular"] == 0
    assert {k: v[1].GetMTime() for k, v in _arrays(lit).items()} == mtimes
    assert all(np.array_equal(v[0], colours[k]) for k, v in _arrays(lit).items())
    assert not np.array_equal(grab(pl), before)  # the view did move
    pl.close()


def test_with_specular_both_sides_follow_the_eye():
    pl = offscreen_plotter()
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24)
    actor = pl.add_mesh(mesh, smooth_shading=True)
    mat = lm.Material(ambient=0.2, diffuse=0.6, specular=0.6, shininess=15)
    lit = lm.apply(actor, mat, LIGHTS, shading="gouraud", backend="numpy")
    grab(pl)
    spec = lit.implementation.evaluations["specular"]
    pl.camera.azimuth = 40
    pl.ren_win.Render()
    assert lit.implementation.evaluations["specular"] == spec + 1
    P, N = mesh.points, mesh.point_data["Normals"]
    eye = pl.camera.position
    for name, sign in (("lightmodel_front", 1), ("lightmodel_back", -1)):
        got = vtk_to_numpy(_arrays(lit)[name][1]) / 255.0
        want = lm.shade(P, sign * N, mat, LIGHTS, eye=eye)
        np.testing.assert_allclose(got, want, atol=0.5 / 255 + 1e-6)
    pl.close()


# ----------------------------------------------------------------------------- flat triangles: one actor
FLAT_MAT = lm.Material(ambient=0.2, diffuse=0.7, specular=0.5, shininess=20)
FLAT_LIGHTS = (lm.AmbientLight(0.1), lm.PointLight((3, 2, 3), intensity=0.6),
               lm.PointLight((-3, -1, -2), diffuse=(0.3, 0.5, 1), intensity=0.6))


def _flat_frames(case, one_actor, monkeypatch):
    """Three frames (a view, then the camera moved twice) of a flat-lit sphere; two actors when not ``one_actor``."""
    from lightmodel.backends import numpy as backend

    if not one_actor:  # the two-actor drawing every polygon mesh gets: the reference picture
        monkeypatch.setattr(backend, "_all_triangles", lambda surface: False)
    pl = offscreen_plotter()
    mesh = pv.Sphere(theta_resolution=30, phi_resolution=30, end_phi=100 if case == "open" else 180)
    if case == "colours, no specular":  # each face's own colour: the static part of the faces that turn
        mesh.cell_data["t"] = np.arange(mesh.n_cells) % 7
        actor = pl.add_mesh(mesh, smooth_shading=False, scalars="t", cmap="viridis", show_scalar_bar=False)
    else:
        actor = pl.add_mesh(mesh, smooth_shading=False, color="tan")
    if case == "mirrored":
        actor.scale = (-1, 1, 1.3)
    mat = FLAT_MAT.replace(specular=0.0) if case == "colours, no specular" else FLAT_MAT
    lit = lm.apply(actor, mat, FLAT_LIGHTS, shading="flat", backend="numpy")
    assert lit.implementation._one_actor == one_actor
    assert pl.renderer.HasViewProp(lit.implementation._back) == (not one_actor)
    if case == "inside":
        pl.camera_position = [(0, 0, 0.2), (1, 0.3, 0), (0, 0, 1)]
    elif case == "open":  # into the open hemisphere from below: its inner side
        pl.camera_position = [(0.5, 0.3, -3), (0, 0, 0), (0, 1, 0)]
    elif case == "parallel":
        pl.enable_parallel_projection()
    first = grab(pl)
    pl.camera.azimuth = 25
    pl.ren_win.Render()
    second = grab(pl)
    pl.camera.elevation = 50  # faces at the silhouette turn again
    pl.ren_win.Render()
    frames = np.concatenate([first, second, grab(pl)], axis=1)
    pl.close()
    monkeypatch.undo()
    return frames


@pytest.mark.parametrize("case", ["outside", "mirrored", "inside", "open", "parallel", "colours, no specular"])
def test_flat_triangles_one_actor_draws_the_two_actor_picture(case, monkeypatch):
    one = _flat_frames(case, True, monkeypatch)
    two = _flat_frames(case, False, monkeypatch)
    assert (one != 0).any(axis=2).mean() > 0.1  # the mesh is in the picture
    np.testing.assert_array_equal(one, two)


def test_flat_one_actor_without_specular_uploads_only_when_faces_turn():
    pl = offscreen_plotter()
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24)
    actor = pl.add_mesh(mesh, smooth_shading=False)
    mat = FLAT_MAT.replace(specular=0.0)
    lit = lm.apply(actor, mat, FLAT_LIGHTS, shading="flat", backend="numpy")
    pl.enable_parallel_projection()
    grab(pl)
    arr, varr = _arrays(lit)["lightmodel_front"]
    mtime = varr.GetMTime()
    pl.camera.roll += 30  # about the view axis: with a parallel view no face turns
    pl.ren_win.Render()
    assert varr.GetMTime() == mtime
    pl.camera.azimuth = 40  # faces at the silhouette turn: their visible side changes
    pl.ren_win.Render()
    assert varr.GetMTime() > mtime
    faces = mesh.regular_faces
    tri = mesh.points[faces].astype(float)
    c, n = tri.mean(axis=1), np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    vd = np.array(pl.camera.direction_of_projection) if hasattr(pl.camera, "direction_of_projection") else \
        np.array(pl.camera.GetDirectionOfProjection())
    facing = n @ -vd >= 0
    want = lm.shade(c, np.where(facing[:, None], n, -n), mat, FLAT_LIGHTS, view_direction=vd)
    np.testing.assert_allclose(arr / 255.0, want, atol=0.5 / 255 + 1e-6)
    pl.close()


def test_flat_quads_keep_two_actors_and_switching_shading_moves_the_back_actor():
    pl = offscreen_plotter()
    quads = pl.add_mesh(pv.Plane(i_resolution=4, j_resolution=4), smooth_shading=False)
    lit_q = lm.apply(quads, FLAT_MAT, FLAT_LIGHTS, shading="flat", backend="numpy")
    assert not lit_q.implementation._one_actor and pl.renderer.HasViewProp(lit_q.implementation._back)
    tri = pl.add_mesh(pv.Sphere(), smooth_shading=False)
    lit = lm.apply(tri, FLAT_MAT, FLAT_LIGHTS, shading="flat", backend="numpy")
    impl = lit.implementation
    assert impl._one_actor and not pl.renderer.HasViewProp(impl._back)
    assert not impl._prop.GetBackfaceCulling()
    impl.update(FLAT_MAT, FLAT_LIGHTS, "gouraud")
    grab(pl)
    assert not impl._one_actor and pl.renderer.HasViewProp(impl._back) and impl._prop.GetBackfaceCulling()
    impl.update(FLAT_MAT, FLAT_LIGHTS, "flat")
    grab(pl)
    assert impl._one_actor and not pl.renderer.HasViewProp(impl._back) and not impl._prop.GetBackfaceCulling()
    pl.close()


# ----------------------------------------------------------------------------- frustum culling
def _zoom_frames(shading, mesh, culled, monkeypatch, mat=FLAT_MAT, placed=False, **prop):
    """Frames zoomed in, moved, and zoomed out again; with culling off when not ``culled``.

    ``placed``: the actor scaled, turned and moved, seen in a parallel projection.
    """
    from lightmodel.backends import numpy as backend

    if not culled:
        monkeypatch.setattr(backend, "_CULL_MIN", 1 << 62)
    pl = offscreen_plotter()
    actor = pl.add_mesh(mesh, smooth_shading=shading == "gouraud", color="tan", **prop)
    if placed:
        actor.scale, actor.orientation, actor.position = (3, 1.5, -2), (10, 30, 0), (40, -7, 12)
        pl.enable_parallel_projection()
        pl.reset_camera()
    lit = lm.apply(actor, mat, FLAT_LIGHTS, shading=shading, backend="numpy")
    impl = lit.implementation
    frames, lit_rows = [grab(pl)], []
    pl.camera.zoom(8)
    frames.append(grab(pl))
    lit_rows.append(impl._cache["lit_rows"])
    pl.camera.azimuth = 20
    pl.camera.elevation = 15
    frames.append(grab(pl))
    lit_rows.append(impl._cache["lit_rows"])
    pl.camera.zoom(1 / 8)  # back out: what was culled is in the view again
    frames.append(grab(pl))
    lit_rows.append(impl._cache["lit_rows"])
    n = impl._n
    pl.close()
    monkeypatch.undo()
    return np.concatenate(frames, axis=1), lit_rows, n


CULL_SPHERE = pv.Sphere(theta_resolution=220, phi_resolution=220)  # 48k points, 97k triangles
CULL_PLANE = pv.Plane(i_resolution=200, j_resolution=200).rotate_x(30)  # 40k quads


@pytest.mark.parametrize("shading, mesh, specular, placed", [
    ("gouraud", CULL_SPHERE, 0.5, False),
    ("gouraud", CULL_SPHERE, 0.5, True),  # scaled (mirrored), turned and moved; parallel projection
    ("gouraud", CULL_SPHERE, 0.0, False),  # nothing depends on the eye: every vertex is lit before a move
    ("flat", CULL_SPHERE, 0.5, False),  # one actor
    ("flat", CULL_SPHERE, 0.5, True),
    ("flat", CULL_SPHERE, 0.0, False),
    ("flat", CULL_PLANE, 0.5, False),  # quads: two actors
], ids=["gouraud", "gouraud, placed, parallel", "gouraud, no specular", "flat triangles",
        "flat triangles, placed, parallel", "flat triangles, no specular", "flat quads"])
def test_a_move_lights_only_what_the_view_can_show(shading, mesh, specular, placed, monkeypatch):
    from lightmodel.backends import numpy as backend

    monkeypatch.setattr(backend, "_CULL_KEEP", {False: 0.5, True: 0.5})  # culled whenever it can be
    mat = FLAT_MAT.replace(specular=specular)
    culled, rows, n = _zoom_frames(shading, mesh, True, monkeypatch, mat, placed)
    whole, rows_all, _ = _zoom_frames(shading, mesh, False, monkeypatch, mat, placed)
    if specular:
        assert rows[0] < 0.5 * n and rows[1] < 0.5 * n  # zoomed in: most of the mesh is out of the view
        assert rows[2] == n  # zoomed out: everything is in it
    assert rows_all == [n, n, n]
    assert (culled != 0).any(axis=2).mean() > 0.2
    np.testing.assert_array_equal(culled, whole)


def test_edges_and_small_meshes_are_not_culled(monkeypatch):
    for mesh, prop in ((CULL_SPHERE, {"show_edges": True}), (pv.Sphere(), {})):
        _, rows, n = _zoom_frames("gouraud", mesh, True, monkeypatch, **prop)
        assert rows == [n, n, n]
