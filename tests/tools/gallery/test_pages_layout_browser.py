"""The gallery page fits the screen (headless Chromium): no sideways scrolling, every image whole on screen.

Measured at 1280 and 1920 px wide on :data:`tests.support.gallery.SUBSET` (scene 05, whose 480×300
panels beside their heatmaps are wider than a 1280 px window at their display size): the document's
scroll width is the window's, and every panel image and heatmap (its colour bar on its right edge)
lies inside the window at its own aspect ratio.
"""

from __future__ import annotations

import pytest

from tests.support.browser import chromium, serve_directory

#: Each image's box on screen, its natural size, and the window's and the document's widths.
MEASURE = """() => ({
  inner: window.innerWidth, scroll: document.documentElement.scrollWidth,
  images: Array.from(document.querySelectorAll("figure img, .compare img")).map(i => {
    const r = i.getBoundingClientRect();
    return {src: i.getAttribute("src"), heatmap: i.classList.contains("de"), left: r.left, right: r.right,
            width: r.width, height: r.height, nw: i.naturalWidth, nh: i.naturalHeight};
  }),
})"""


@pytest.mark.parametrize("width", [1280, 1920])
def test_no_page_scrolls_sideways_and_every_heatmap_is_whole(gallery_subset, width, tmp_path):
    index, results = gallery_subset
    assert results[0]["status"] == "ok"
    with serve_directory(index.parent) as url, chromium() as browser:
        page = browser.page(width, 900)
        page.goto(f"{url}/{index.name}")
        page.wait_for_load_state("load")
        m = page.evaluate(MEASURE)
        page.screenshot(path=tmp_path / f"gallery_{width}.png", full_page=True)
        assert browser.blocked == []
    print(f"{width} px: screenshot in {tmp_path}")
    assert m["inner"] == width and m["scroll"] <= m["inner"], m["scroll"]
    heatmaps = [i for i in m["images"] if i["heatmap"]]
    assert len(heatmaps) >= 2 and len(m["images"]) >= 8, m["images"]
    for i in m["images"]:
        assert i["nw"] > 0 and i["width"] > 0, i  # loaded and shown
        assert 0 <= i["left"] and i["right"] <= m["inner"], i  # inside the window: a heatmap's colour bar too
        assert i["height"] / i["width"] == pytest.approx(i["nh"] / i["nw"], rel=0.03), i  # scaled, not squeezed
