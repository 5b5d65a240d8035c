"""lightmodel.tools.gallery.pages: the Trade-offs hook, extra pages, the page's static files and
its before/after pair, all from results written here (no rendering)."""

from __future__ import annotations

import json
from importlib.resources import files
from pathlib import Path
from urllib.parse import unquote, urlparse

from lightmodel.tools import gallery as g
from lightmodel.tools.gallery import pages
from tests.support.gallery import page_links


def _local_targets(page: Path):
    links = page_links(page.read_text(encoding="utf-8"))
    return [(link, (page.parent / unquote(urlparse(link).path)).resolve()) for link in links
            if not urlparse(link).scheme and not link.startswith("#")]


def _panel(key, section=0, image=True, relation=None):
    return {"key": key, "label": key, "section": section, "image": f"{key}.png" if image else None, "heatmap": None,
            "compare_to": None, "stats": None, "ms": None, "ms_label": "frame", "relation": relation, "note": "",
            "notes": [], "error": None, "error_detail": None, "image_size": [40, 30], "heatmap_size": None}


def _result(panels):
    return {"name": "s", "title": "S", "description": "", "status": "ok", "error": None, "notes": [],
            "sections": [{"title": "first", "text": "", "values": "", "reference": None, "extra_html": ""},
                         {"title": "second", "text": "", "values": "", "reference": None, "extra_html": ""}],
            "panels": panels}


def test_tradeoffs_page_when_bench_output_exists(tmp_path):
    from PIL import Image

    bench = tmp_path / "bench"
    bench.mkdir()
    Image.new("RGB", (40, 30), (200, 30, 30)).save(bench / "pareto.png")
    (bench / "pareto.csv").write_text("backend,shading,ms,dE_p95\nshader,phong,12.5,0.1\nnumpy,gouraud,40,0.9\n")
    out = tmp_path / "out"
    index = g.write_index(out, [], bench=bench)
    text = index.read_text(encoding="utf-8")
    assert 'href="tradeoffs.html"' in text and "Trade-offs" in text
    page = out / "tradeoffs.html"
    links = _local_targets(page)
    assert links and all(p.is_file() for _, p in links)
    assert "shader" in page.read_text(encoding="utf-8")  # the table


def test_extra_page_hook_is_extensible(tmp_path):
    @g.extra_page
    def _demo(out, bench):
        (out / "demo.html").write_text("<p>demo</p>")
        return ("Demo", "demo.html")

    try:
        text = g.write_index(tmp_path, [], bench=tmp_path / "none").read_text(encoding="utf-8")
        assert 'href="demo.html"' in text
    finally:
        g.EXTRA_PAGES.remove(_demo)


def test_static_files_are_copied_and_linked(tmp_path):
    index = g.write_index(tmp_path, [], bench=tmp_path / "none")
    for name in pages.STATIC_FILES:
        shipped = files("lightmodel.tools.gallery").joinpath("templates", name).read_bytes()
        assert (tmp_path / "static" / name).read_bytes() == shipped
    targets = dict(_local_targets(index))
    assert "static/style.css" in targets and "static/gallery.js" in targets
    assert all(p.is_file() for p in targets.values())


def test_compare_pair_is_the_first_vtk_and_lightmodel_panels_of_one_section():
    res = _result([_panel("ref-phong"), _panel("vtk-phong"), _panel("x-vtk-flat", 1), _panel("lm-phong", 1),
                   _panel("x-lm-flat", 1)])
    vtk, lm, sec = pages.compare_pair(res)  # vtk-phong's twin is in another section: the next pair
    assert (vtk["key"], lm["key"], sec["title"]) == ("x-vtk-flat", "x-lm-flat", "second")
    html = pages.scene_html(res, "scenes/s")
    assert html.count('class="compare"') == 1 and 'src="scenes/s/x-vtk-flat.png"' in html
    assert 'width="80" height="60"' in html  # the slider shows the 40×30 images at twice their size


def test_no_slider_without_a_pair():
    assert pages.compare_pair(_result([_panel("vtk-phong"), _panel("lm-phong", image=False)])) is None
    assert 'class="compare"' not in pages.scene_html(_result([_panel("vtk-phong")]), "scenes/s")


def test_tradeoffs_page_states_the_measured_findings(tmp_path):
    from PIL import Image

    bench = tmp_path / "bench"
    bench.mkdir()
    Image.new("RGB", (40, 30), (200, 30, 30)).save(bench / "pareto.png")
    shape = {"gouraud_error_falls_with_tessellation": "1/2 shininess values",
             "gouraud_error_rises_with_shininess": "3/3 sizes", "phong_error_at_most_gouraud": "0/6 (size, shininess) points",
             "phong_over_gouraud_frame_time_median": 1.5, "vertices": [100, 1000, 10000],
             "de_max_by_shading_and_shininess": {}}
    (bench / "results.json").write_text(json.dumps({"shape": {"torus": shape}}))
    g.write_index(tmp_path / "out", [], bench=bench)
    text = (tmp_path / "out" / "tradeoffs.html").read_text(encoding="utf-8")
    assert "fell from the coarsest to the finest mesh at 1 of the 2 shininess values" in text
    assert "at every one of the 3 sizes" in text and "at none of the 6 (size, shininess) points" in text
    assert "does not depend on shininess" not in text and "silhouette" not in text  # no fixed claims


def test_the_index_says_when_the_tradeoffs_page_is_missing_and_how_to_make_it(tmp_path):
    import html
    import re

    page_html = g.write_index(tmp_path / "out", [], bench=tmp_path / "no bench").read_text(encoding="utf-8")
    text = html.unescape(re.sub(r"<[^>]+>", "", page_html))
    assert "No Trade-offs page" in text and f"no benchmark results in {tmp_path / 'no bench'}" in text
    assert "make bench" in text and "lightmodel bench --quick --out DIR" in text and "--bench DIR" in text
    assert not (tmp_path / "out" / pages.TRADEOFFS_HREF).exists()


def test_no_missing_note_when_the_tradeoffs_page_is_made(tmp_path):
    from PIL import Image

    bench = tmp_path / "bench"
    bench.mkdir()
    Image.new("RGB", (40, 30), (200, 30, 30)).save(bench / "pareto.png")
    text = g.write_index(tmp_path / "out", [], bench=bench).read_text(encoding="utf-8")
    assert f'href="{pages.TRADEOFFS_HREF}"' in text and "No Trade-offs page" not in text


def test_the_slider_prefers_the_pair_where_lightmodel_differs_on_purpose():
    differs = dict(_panel("lm-gouraud"), relation="differs")
    res = _result([_panel("vtk-phong"), _panel("vtk-gouraud"), _panel("lm-phong"), differs])
    vtk, lm, _ = pages.compare_pair(res)  # the same view and size, the shading the page talks about
    assert (vtk["key"], lm["key"]) == ("vtk-gouraud", "lm-gouraud")
    assert pages.compare_pair(_result([_panel("vtk-phong"), _panel("lm-phong")]))[1]["key"] == "lm-phong"
