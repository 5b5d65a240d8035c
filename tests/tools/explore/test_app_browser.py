"""``lightmodel explore`` in headless Chromium: the page, its controls, its readouts, Save scene."""

from __future__ import annotations

import io
import subprocess
import sys
import time

import numpy as np
import pytest
from PIL import Image

from tests.support.browser import WAIT_S, chromium, delta_e_covered


def _element(page, selector) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(page.locator(selector).screenshot())).convert("RGB"))


def _view(page, name) -> np.ndarray:
    return _element(page, f"#view-{name}")


def _readout(page, needle, not_=None):
    text = page.inner_text("#readout-de")
    return text if needle in text and text != not_ else None


def _not_blank(img) -> bool:
    return np.any(img != img[0, 0], axis=-1).mean() > 0.05


def _until(predicate, page, timeout_s=WAIT_S, what="the page"):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value is not None and value is not False:
            return value
        page.wait_for_timeout(200)
    raise AssertionError(f"{what} did not happen within {timeout_s} s")


def _settled(page, name, previous, timeout_s=WAIT_S):
    """The view once it differs from ``previous`` and stops changing."""
    def changed():
        img = _view(page, name)
        return img if np.abs(img.astype(int) - previous.astype(int)).max() > 25 else None

    img = _until(changed, page, timeout_s, f"a change of the {name} view")
    while True:
        page.wait_for_timeout(400)
        again = _view(page, name)
        if np.array_equal(again, img):
            return img
        img = again


@pytest.fixture(scope="module")
def explore(shared_explorer):
    """The module's explorer on a coarse sphere (the conftest's scene): its URL with the run's secret."""
    return shared_explorer.url, time.perf_counter(), shared_explorer.folder


def _console(page) -> list[tuple[str, str]]:
    messages: list[tuple[str, str]] = []
    page.on("console", lambda m: messages.append((m.type, m.text)))
    return messages


def test_explore_in_a_browser(explore):
    url, started, tmp_path = explore
    assert url.startswith("http://127.0.0.1:")
    assert "secret=" in url
    with chromium() as browser:
        page = browser.page(1100, 900)
        console = _console(page)
        page.goto(url)
        _until(lambda: _not_blank(_view(page, "lightmodel")) and _not_blank(_view(page, "vtk")), page, WAIT_S,
               "a first image in both views")
        assert page.title() == "lightmodel explore"
        assert "secret" not in page.url  # the page takes it out of the address bar
        # every slider shows its value, not only while it is dragged (the scene's values)
        shown = {k: page.inner_text(f"#value-{k}") for k in ("ka", "kd", "ks", "shininess_log", "l_intensity")}
        assert shown == {"ka": "0.10", "kd": "1.00", "ks": "0.90", "shininess_log": f"{np.log10(80):.2f}",
                         "l_intensity": "1.00"}, shown
        first_image_s = time.perf_counter() - started
        page.wait_for_timeout(1500)
        lm_first, vtk_first = _view(page, "lightmodel"), _view(page, "vtk")
        Image.fromarray(lm_first).save(tmp_path / "1_lightmodel.png")
        Image.fromarray(vtk_first).save(tmp_path / "1_vtk.png")
        page.screenshot(path=tmp_path / "1_page.png")
        de_first = _until(lambda: _readout(page, "mean"), page, WAIT_S, "the ΔE readout")

        # the shininess slider (log scale): to its low end, a broad highlight
        slider = page.get_by_role("slider").nth(3)
        slider.focus()
        for _ in range(20):
            slider.press("ArrowLeft")
        lm_broad = _settled(page, "lightmodel", lm_first)
        log_ns = float(page.inner_text("#value-shininess_log"))  # shown after the keys, nothing dragged
        assert log_ns < np.log10(80) - 0.5
        ns_line = page.get_by_text("ns = ").inner_text()
        assert float(ns_line.split("=")[1]) == pytest.approx(10 ** log_ns, rel=1e-3), ns_line
        Image.fromarray(lm_broad).save(tmp_path / "2_lightmodel_low_shininess.png")
        de_broad = _until(lambda: _readout(page, "mean", not_=de_first), page, WAIT_S, "a new ΔE readout")

        # Gouraud on a 10×10 sphere: the highlight changes
        page.locator(".v-select", has_text="shading").first.click()
        page.get_by_role("option", name="gouraud").click()
        lm_gouraud = _settled(page, "lightmodel", lm_broad)
        Image.fromarray(lm_gouraud).save(tmp_path / "3_lightmodel_gouraud.png")
        assert "gouraud" in page.inner_text("#readout-lightmodel")

        page.locator("#save-scene").click()
        _until(lambda: "saved" in page.inner_text("#save-status"), page, WAIT_S, "Save scene")
        page.wait_for_timeout(500)
        view_saved = _view(page, "lightmodel")
        page.screenshot(path=tmp_path / "4_page.png")
        errors = [text for kind, text in console if kind == "error"]
        assert errors == [], errors  # no 405 from trame's launcher probe, nothing from lightmodel's page
    saved = tmp_path / "lightmodel-scene.toml"
    proc = subprocess.run([sys.executable, "-m", "lightmodel.cli", "render", str(saved), "-o",
                           str(tmp_path / "rendered.png")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rendered = np.asarray(Image.open(tmp_path / "rendered.png").convert("RGB"))
    print(f"first image {first_image_s:.1f} s after the page was asked for; readouts: {de_first!r} -> {de_broad!r}; "
          f"screenshots in {tmp_path}")
    # the controls changed the lightmodel view; VTK's view is the other one
    assert np.abs(lm_broad.astype(int) - lm_first.astype(int)).max() > 25
    assert np.abs(lm_gouraud.astype(int) - lm_broad.astype(int)).max() > 25
    assert delta_e_covered(lm_first, vtk_first)["pixels"] > 1000
    # the saved scene drawn by `lightmodel render` is the page's view (a JPEG of it)
    assert rendered.shape == view_saved.shape, (rendered.shape, view_saved.shape)
    match = delta_e_covered(rendered, view_saved)
    print(f"saved scene vs page view: {match}")
    assert match["mean"] < 1.5 and match["p95"] < 3.0
    assert 'shading = "gouraud"' in saved.read_text()


def test_a_page_without_the_secret_gets_nothing(explore):
    url, _, tmp_path = explore
    files = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.suffix != ".err"}
    bare = url.split("?")[0]  # the address without the secret, as another page or a guess would have it
    with chromium() as browser:
        page = browser.page(1100, 900)
        console = _console(page)
        page.goto(bare)
        _until(lambda: any("Authentication failed" in text for _, text in console), page, WAIT_S,
               "the server's refusal")
        page.wait_for_timeout(1000)
        assert page.title() != "lightmodel explore"  # the title comes with the state: none came
        assert page.locator("#view-lightmodel").count() == 0 and page.locator("#slider-kd").count() == 0
        page.screenshot(path=tmp_path / "no_secret.png")
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.suffix != ".err" and p.suffix != ".png"} \
        == {k: v for k, v in files.items() if not k.endswith(".png")}
