"""lightmodel.tools.gallery.findings: every sentence follows the measured counts and figures."""

from __future__ import annotations

from lightmodel.tools.gallery.findings import bench_findings, share


def _shape(falls, rises, lower, ratio=1.2):
    return {"gouraud_error_falls_with_tessellation": falls, "gouraud_error_rises_with_shininess": rises,
            "phong_error_at_most_gouraud": lower, "phong_over_gouraud_frame_time_median": ratio,
            "vertices": [100, 1000],
            "de_max_by_shading_and_shininess": {"gouraud": {"ns=10": [2.0, 0.5]},
                                                "phong": {"ns=10": [0.4, 0.3], "ns=1000": [0.9, 0.35]}}}


def test_counts_choose_the_words():
    assert share(0, 5, "x") == "at none of the 5 x"
    assert share(5, 5, "x") == "at every one of the 5 x"
    assert share(2, 5, "x") == "at 2 of the 5 x"


def test_sentences_change_with_the_numbers():
    good = bench_findings({"shape": {"s": _shape("2/2 shininess values", "2/2 sizes", "4/4 points")}})
    bad = bench_findings({"shape": {"s": _shape("0/2 shininess values", "1/2 sizes", "0/4 points", 0.7)}})
    assert good != bad
    assert "fell from the coarsest to the finest mesh at every one of the 2 shininess values (ns=10: 2 → 0.5" in good[0]
    assert "at none of the 2 shininess values" in bad[0]
    assert "at 1 of the 2 sizes" in bad[1] and "at none of the 4 points" in bad[2]
    assert "varied by at most 0.5 ΔE00" in good[3]  # |0.9 - 0.4| at 100 vertices, the larger spread
    assert "0.7× a Gouraud frame" in bad[4]
    same = _shape("2/2 shininess values", "2/2 sizes", "4/4 points")
    same["de_max_by_shading_and_shininess"]["phong"] = {"ns=10": [0.4, 0.3], "ns=1000": [0.4, 0.3]}
    assert "was the same at every shininess" in bench_findings({"shape": {"s": same}})[3]


def test_auto_choices_and_nothing_without_measurements():
    auto = {"points": 4, "choice_within_tolerance_or_phong": 4, "a_cheaper_mode_was_within_tolerance": 1,
            "tolerance_de_max": 1.0}
    (line,) = bench_findings({"auto": auto})
    assert "at every one of the 4 choices" in line and "within the tolerance at 1 of the 4 choices" in line
    assert bench_findings({}) == [] and bench_findings({"shape": {"s": {}}, "auto": {"points": 0}}) == []
