"""The gallery page as headless Chromium shows it (Playwright driving the system Chromium, offline):
images on screen, the before/after slider moving between VTK's and lightmodel's image, click to enlarge."""

from __future__ import annotations

import io
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from lightmodel.tools import gallery as g
from tests.support.render import fail_or_skip

CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


def _chromium() -> str:
    exe = os.environ.get("LIGHTMODEL_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None and Path("/usr/bin/chromium").is_file():
        exe = "/usr/bin/chromium"
    if exe is None:
        fail_or_skip("Chromium not found: install it with `apt-get install -y chromium` (Debian) to run this test")
    return exe


def _playwright():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        fail_or_skip("playwright is not installed (the 'dev' extra: pip install -e '.[dev]')")
    return sync_playwright


def _png(data: bytes) -> np.ndarray:
    from PIL import Image

    with Image.open(io.BytesIO(data)) as im:
        return np.asarray(im.convert("RGB")).astype(int)


def _colourful_pixels(img: np.ndarray, min_saturation: float = 0.3) -> int:
    rgb = img[..., :3].astype(float) / 255
    mx, mn = rgb.max(axis=-1), rgb.min(axis=-1)
    sat = np.where(mx > 0.05, (mx - mn) / np.maximum(mx, 1e-9), 0)
    return int((sat > min_saturation).sum())


@pytest.fixture(scope="module")
def page(gallery_subset):
    exe = _chromium()
    sync_playwright = _playwright()
    index, results = gallery_subset  # tests.support.gallery.SUBSET, built once for the session
    assert results[0]["status"] == "ok"
    blocked: list[str] = []

    def offline(route):
        url = route.request.url
        if url.startswith("file:") or url.startswith("http://127.0.0.1"):
            route.continue_()
        else:
            blocked.append(url)
            route.abort()

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        try:
            pg = browser.new_page(viewport={"width": 1400, "height": 1000})
            pg.route("**/*", offline)
            pg.goto(index.resolve().as_uri())
            pg.wait_for_load_state("load")
            yield pg, index, results[0], blocked
        finally:
            browser.close()


def test_page_shows_its_images(page):
    pg, _, _, blocked = page
    img = _png(pg.screenshot(full_page=True))
    flat = img.reshape(-1, 3)
    assert (flat != flat[0]).any(axis=1).sum() > 10000, "the screenshot is blank"
    # The rendered panels (orange/purple spheres, magma heatmaps) must show: many saturated pixels,
    # far more than the page's own coloured badges and links could give.
    assert _colourful_pixels(img) > 20000, "the screenshot shows no images"
    broken = pg.evaluate("Array.from(document.images).filter(i => i.src && !(i.complete && i.naturalWidth > 0))"
                         ".map(i => i.src)")
    assert broken == [] and blocked == []


def test_slider_moves_between_vtk_and_lightmodel(page):
    from PIL import Image

    pg, index, res, _ = page
    vtk, lm, _ = g.pages.compare_pair(res)
    sdir = index.parent / "scenes" / res["name"]
    frame = pg.locator(".compare .frame").first
    slider = pg.locator(".compare input[type=range]").first
    shots = {}
    for value in ("0", "100"):
        slider.fill(value)
        shots[value] = _png(frame.screenshot())[1:-1, 1:-1]  # inside the frame's 1 px border
    h, w = shots["0"].shape[:2]

    def shown(key):  # the panel PNG as the page draws it: scaled to the frame, nearest neighbour
        with Image.open(sdir / key["image"]) as im:
            return np.asarray(im.convert("RGB").resize((w, h), Image.NEAREST)).astype(int)

    a, b = shown(vtk), shown(lm)
    where = np.abs(a - b).max(axis=-1) > 24  # the pixels where VTK's and lightmodel's images differ
    where[: h // 5] = False  # under the labels
    assert where.sum() > 200
    for value, near, far in (("100", a, b), ("0", b, a)):
        d_near = np.abs(shots[value] - near)[where].mean()
        d_far = np.abs(shots[value] - far)[where].mean()
        assert d_near < 0.25 * d_far, (value, d_near, d_far)
    slider.fill("50")


def test_click_enlarges_and_closes(page):
    pg, _, _, _ = page
    thumb = pg.locator("figure a.zoom img").first
    small = thumb.bounding_box()["width"]
    href = pg.locator("figure a.zoom").first.get_attribute("href")
    thumb.click()
    dialog = pg.locator("dialog#zoom")
    assert dialog.evaluate("d => d.open")
    big = pg.locator("dialog#zoom img")
    assert big.get_attribute("src") == href
    assert big.bounding_box()["width"] > 1.5 * small
    big.click()
    assert not dialog.evaluate("d => d.open")
