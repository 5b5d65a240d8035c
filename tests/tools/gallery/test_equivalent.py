"""lightmodel.tools.gallery.equivalent: VTK's closest configuration, and what it cannot express."""

from __future__ import annotations

import pytest

from lightmodel.tools import gallery as g


def test_vtk_equivalent_folds_ambient_and_names_what_vtk_cannot_do():
    import lightmodel as lm

    m = lm.Material(ambient=0.5, diffuse=(0.2, 0.4, 0.6), specular=0.3, shininess=500)
    lights = [lm.AmbientLight(0.4), lm.PointLight((0, 0, 5), ambient=0.2, diffuse="red", specular="blue")]
    prop, vl, notes = g.vtk_equivalent(m, lights)
    assert prop["ambient_color"] == pytest.approx((0.3, 0.3, 0.3))  # ka·ΣLa
    assert prop["specular_power"] == 128
    assert vl[0]["kind"] == "positional" and vl[0]["color"] == (1.0, 0.0, 0.0)
    assert any("128" in n for n in notes) and any("Ls" in n for n in notes)
    _, _, none = g.vtk_equivalent(m.replace(shininess=20), [lm.AmbientLight(), lm.DirectionalLight((0, 0, -1))])
    assert none == []
    _, _, blinn = g.vtk_equivalent(m.replace(shininess=20, specular_model="blinn"), [lm.DirectionalLight((0, 0, -1))])
    assert len(blinn) == 1 and "blinn lobe max(N·H, 0)^ns" in blinn[0] and "not expressed" in blinn[0]
    matte = lm.Material(specular=0.0, specular_model="blinn")  # no specular term: nothing lost
    assert g.vtk_equivalent(matte, [lm.DirectionalLight((0, 0, -1))])[2] == []


def test_a_hemisphere_light_becomes_its_mean_ambient_colour_and_a_note():
    import lightmodel as lm

    m = lm.Material(ambient=(0.5, 1.0, 0.25), diffuse=0.5)
    sky, ground = (0.2, 0.6, 1.0), (0.4, 0.2, 0.0)
    lights = [lm.HemisphereLight(sky, ground, up=(0, 1, 0), intensity=0.5), lm.AmbientLight(0.1),
              lm.DirectionalLight((0, 0, -1))]
    prop, vl, notes = g.vtk_equivalent(m, lights)
    # ka·(0.5·(sky + ground)/2 + 0.1), by hand: (0.5·0.25, 1.0·0.3, 0.25·0.35)
    assert prop["ambient_color"] == pytest.approx((0.125, 0.3, 0.0875))
    assert [v["kind"] for v in vl] == ["directional"]  # no VTK light for it
    assert len(notes) == 1 and "no hemisphere light" in notes[0]
    even = [lm.HemisphereLight(0.3, 0.3), lm.DirectionalLight((0, 0, -1))]  # sky = ground: a constant, exactly
    assert g.vtk_equivalent(m, even)[2] == []


def test_vtk_relation_names_vtk_gouraud_as_per_fragment():
    import lightmodel as lm

    view = g.View([g.Surface(g.sphere(8), lm.Material(shininess=20))], [lm.AmbientLight(), lm.PointLight((0, 0, 5))])
    assert g.vtk_relation(view, "phong") == {"equivalent": True}
    assert "per fragment" in g.vtk_relation(view, "gouraud")["differs"]
