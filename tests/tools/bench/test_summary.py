"""lightmodel.tools.bench.summary: the Pareto front and the shape counts, on hand-made rows."""

from __future__ import annotations

from lightmodel.tools.bench import summary


def test_pareto_front():
    assert summary.pareto_front([1, 2, 3], [3, 2, 1]) == [0, 1, 2]
    assert summary.pareto_front([1, 2, 3], [1, 2, 3]) == [0]
    assert summary.pareto_front([2, 1, 3], [1, 5, float("nan")]) == [1, 0]


def _row(shading, v, ns, de, ms=1.0):
    return {"backend": "shader", "reference": "analytic", "scene": "s", "shading": shading, "vertices": v,
            "shininess": ns, "de_max": de, "de_p95": de, "ms_per_frame": ms, "auto": False}


def test_shape_counts_follow_the_rows():
    rows = [_row("gouraud", 100, 10.0, 4.0), _row("gouraud", 1000, 10.0, 1.0),  # falls with tessellation
            _row("gouraud", 100, 1000.0, 3.0), _row("gouraud", 1000, 1000.0, 5.0),  # rises: no, at 100; yes at 1000
            _row("phong", 100, 10.0, 0.5, 2.0), _row("phong", 1000, 10.0, 0.5, 2.0),
            _row("phong", 100, 1000.0, 0.6, 2.0), _row("phong", 1000, 1000.0, 6.0, 2.0)]
    shape = summary.shape_summary(rows)["s"]
    assert shape["gouraud_error_falls_with_tessellation"] == "1/2 shininess values"
    assert shape["gouraud_error_rises_with_shininess"] == "1/2 sizes"
    assert shape["phong_error_at_most_gouraud"] == "3/4 (size, shininess) points"
    assert shape["phong_over_gouraud_frame_time_median"] == 2.0
