"""Headless Chromium for the browser tests: the system browser, offline, driven by Playwright.

Playwright (from PyPI) drives the Debian ``chromium`` package's binary; no
browser is ever downloaded (``playwright install`` is never run). Every
request that is not to 127.0.0.1 is aborted and recorded, so a page that
reaches for the network is seen (exported vtk.js pages ask for favicons on
the web). Under ``CI=true`` a missing browser fails the test; elsewhere it
skips with the install hint.
"""

from __future__ import annotations

import contextlib
import os
import shutil

import numpy as np

from tests.support.render import fail_or_skip

CHROMIUM = os.environ.get("LIGHTMODEL_CHROMIUM", "/usr/bin/chromium")
#: How long a browser test waits for something that will happen: a deadline, never a measure of speed,
#: so it is generous enough for a machine with every core busy.
WAIT_S = 120.0
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync"]
INSTALL_HINT = ("needs Chromium and Playwright: `apt-get install -y chromium` and `pip install -e '.[test]'` "
                "(Playwright drives the system Chromium; never run `playwright install`)")


#: Run in every frame before the page's scripts: the page sees a browser without WebGL2 (no
#: ``WebGL2RenderingContext``, which vtk.js tests for, and no "webgl2" context from any canvas).
NO_WEBGL2_JS = """
delete window.WebGL2RenderingContext;
const lmGetContext = HTMLCanvasElement.prototype.getContext;
HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
  return type === "webgl2" ? null : lmGetContext.call(this, type, ...rest);
};
"""
#: The kind of WebGL context the page's (first) canvas has: "webgl2" or "webgl". Ask it only of a
#: page that has drawn: on a canvas without a context, asking makes a WebGL1 one.
CONTEXT_JS = """() => {
  const c = document.querySelector("canvas");
  if (!c) return null;
  if (c.getContext("webgl")) return "webgl";  // null when the canvas holds another kind
  return c.getContext("webgl2") ? "webgl2" : null;
}"""


def require_browser() -> None:
    """Fail under CI, skip elsewhere, unless Playwright and the system Chromium are there."""
    missing = []
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        missing.append("playwright")
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)) and shutil.which(CHROMIUM) is None:
        missing.append(CHROMIUM)
    if missing:
        fail_or_skip(f"browser test: {', '.join(missing)} missing; {INSTALL_HINT}")


def _local(url: str) -> bool:
    return url.split("://", 1)[-1].startswith("127.0.0.1:") or url.startswith(("data:", "blob:", "about:"))


class Browser:
    """One headless Chromium; :meth:`page` opens offline pages of a given size."""

    def __init__(self, playwright):
        self.browser = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        self.blocked: list[str] = []
        self.console: list[str] = []

    def page(self, width: int, height: int, webgl2: bool = True):
        """An offline page; ``webgl2=False``: a browser without WebGL2 (vtk.js then opens WebGL1)."""
        context = self.browser.new_context(viewport={"width": width, "height": height}, device_scale_factor=1)
        context.set_default_timeout(WAIT_S * 1000)  # Playwright's own waits (goto, load, locators): 30 s by default
        if not webgl2:
            context.add_init_script(NO_WEBGL2_JS)

        def route(r):
            if _local(r.request.url):
                r.continue_()
            else:
                self.blocked.append(r.request.url)
                r.abort()

        context.route("**/*", route)
        page = context.new_page()
        page.on("console", lambda m: self.console.append(m.text))
        return page


@contextlib.contextmanager
def chromium():
    """A :class:`Browser` for the duration of the block."""
    require_browser()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = Browser(p)
        try:
            yield b
        finally:
            b.browser.close()


def serve_directory(path):
    """Serve ``path`` over http://127.0.0.1:PORT/ (a free port) for the duration of the block: the
    browser bench's server (lightmodel.tools.bench.browser.serve_folder)."""
    from lightmodel.tools.bench.browser import serve_folder

    return serve_folder(path)


def screenshot(page) -> np.ndarray:
    """The page as an (H, W, 3) uint8 array."""
    import io

    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB"))


def wait_until_drawn(page, background=(0, 0, 0), timeout_s: float = WAIT_S, settle_ms: int = 500) -> np.ndarray:
    """Screenshots until the page shows the scene (its ``background`` in the corner, something else
    on 1 % of it at least) and stops changing."""
    import time

    deadline = time.monotonic() + timeout_s
    last = None
    while time.monotonic() < deadline:
        img = screenshot(page)
        bg = np.asarray(background, dtype=np.uint8)
        drawn = np.abs(img[2, 2].astype(int) - bg).max() <= 3 and np.any(img != bg, axis=-1).mean() > 0.01
        if drawn and last is not None and np.array_equal(img, last):
            return img
        last = img if drawn else None
        page.wait_for_timeout(settle_ms)
    raise AssertionError(f"the page drew nothing stable within {timeout_s} s")


def delta_e_covered(a, b, background=(0, 0, 0), erode_px: int = 2) -> dict:
    """CIEDE2000 mean/p95/max of two images over the pixels both cover, silhouettes left out."""
    from lightmodel.metrics import covered_mask, delta_e_image, erode, summarize

    mask = erode(covered_mask(a, background=background) & covered_mask(b, background=background), erode_px)
    a, b = np.asarray(a)[..., :3], np.asarray(b)[..., :3]
    return summarize(delta_e_image(a[mask][None], b[mask][None]))  # only the pixels compared (0.5 s a 400x400 image)
