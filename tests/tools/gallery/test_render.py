"""lightmodel.tools.gallery.render: the NumPy reference panel against VTK's equivalent built-in lighting."""

from __future__ import annotations

import pytest

from lightmodel.tools import gallery as g
from tests.support.render import require_gl


def test_reference_renderer_agrees_with_vtk():
    require_gl()
    import lightmodel as lm
    from lightmodel import metrics

    view = g.View([g.Surface(g.sphere(20), lm.Material(ambient=0.1, diffuse=0.7, specular=0.5, shininess=40))],
                  [lm.AmbientLight(1.0), lm.PointLight((2, 3, 5)), lm.DirectionalLight((1, 0, -1), diffuse=0.3,
                                                                                         specular=0.3)],
                  g.Camera((0, 0, 4.5), (0, 0, 0)), window_size=(120, 120))
    ref = g.render_reference(view, "phong")
    vtk = g.render_vtk(view, "phong", time_it=False)
    assert ref.mask.sum() > 3000
    stats = metrics.summarize(metrics.delta_e_image(ref.image, vtk.image), ref.mask)
    assert stats["p95"] < 0.5 and stats["max"] < 2.0


def test_shading_outside_the_model_modes_is_refused_by_name():
    import lightmodel as lm

    view = g.View([g.Surface(g.sphere(8), lm.Material())], [lm.AmbientLight()])
    with pytest.raises(ValueError, match="shading='vtk'"):
        g.render_reference(view, "vtk")
