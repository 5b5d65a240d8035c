"""lightmodel in a real browser: exported HTML and pyvista's trame Jupyter backends in headless Chromium.

The desktop image is the server's own render window (lightmodel's shaders);
the browser's is what Chromium shows: vtk.js drawing lightmodel's GLSL, or the
colours baked where a page cannot take it (exported HTML,
``jupyter_backend="client"``; see lightmodel.webgl), or the image stream of a server
view (``"server"``). Compared by CIEDE2000 over the pixels both cover,
silhouettes left out. The pages are served over 127.0.0.1; every other
request is aborted.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.support.browser import (
    CONTEXT_JS,
    WAIT_S,
    chromium,
    delta_e_covered,
    screenshot,
    serve_directory,
    wait_until_drawn,
)
from tests.support.render import require_gl

#: run as a script by the served-scene tests, imported (lazily: it installs the plugin's hooks) by the others
SCENE_SCRIPT = Path(importlib.util.find_spec("tests.support.browser_scene").origin)
SIZE = (400, 400)


def _save(img, path):
    Image.fromarray(np.asarray(img)).save(path)


def _scene():
    from tests.support import browser_scene

    return browser_scene.scene()


def test_exported_html_matches_the_desktop(tmp_path):
    require_gl()
    from lightmodel import export

    pl, actor = _scene()
    desktop = pl.screenshot(return_img=True).copy()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pl.trame.export_html(tmp_path / "scene.html")
        export.uninstall_export_hooks()  # control: the same export without lightmodel in it
        try:
            pl.trame.export_html(tmp_path / "unbaked.html")
        finally:
            export.install_export_hooks()
    pl.close()
    with chromium() as browser, serve_directory(tmp_path) as base:
        shots = {}
        for name in ("scene", "unbaked"):
            page = browser.page(*SIZE)
            page.goto(f"{base}/{name}.html")
            shots[name] = wait_until_drawn(page)
            _save(shots[name], tmp_path / f"browser_{name}.png")
    _save(desktop, tmp_path / "desktop.png")
    baked = delta_e_covered(desktop, shots["scene"])
    unbaked = delta_e_covered(desktop, shots["unbaked"])
    print(f"exported HTML vs desktop: {baked}; without baking: {unbaked} ({tmp_path})")
    assert baked["pixels"] > 15000  # the sphere covers ~22k pixels of 400x400
    assert baked["mean"] < 1.0 and baked["p95"] < 2.0
    assert unbaked["mean"] > 5.0  # the test sees the difference baking makes
    assert all("127.0.0.1" not in url for url in browser.blocked)


class _ServedScene:
    """``browser_scene.py MODE`` in a subprocess: its page URL and its command line."""

    def __init__(self, mode, out):
        env = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
        self.out = Path(out)
        self.log = self.out / f"{mode}_scene.log"
        with open(self.log, "w") as log:  # a pipe nobody reads could fill and block the scene
            self.proc = subprocess.Popen([sys.executable, str(SCENE_SCRIPT), mode, str(out)],
                                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=log, text=True,
                                         env=env)
        self.url = self._expect("URL")

    def _expect(self, tag):
        for line in self.proc.stdout:
            if line.startswith(tag + " ") or line.strip() == tag:
                return line[len(tag):].strip()
        self.proc.wait(10)
        raise AssertionError(f"scene process ended: {self.log.read_text()[-3000:]}")

    def send(self, command, reply="OK"):
        self.proc.stdin.write(command + "\n")
        self.proc.stdin.flush()
        return self._expect(reply)

    def shot(self, name):
        info = json.loads(self.send(f"shot {name}", "SHOT"))
        return np.asarray(Image.open(self.out / f"{name}.png").convert("RGB")), info

    def close(self):
        if self.proc.poll() is None:
            self.proc.stdin.write("quit\n")
            self.proc.stdin.flush()
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()


@pytest.fixture
def served(tmp_path):
    require_gl()
    scenes = []

    def start(mode):
        s = _ServedScene(mode, tmp_path)
        scenes.append(s)
        return s

    yield start
    for s in scenes:
        s.close()


def _wait_for_change(page, before, timeout_ms=int(WAIT_S * 1000)):
    for _ in range(timeout_ms // 250):
        page.wait_for_timeout(250)
        img = screenshot(page)
        if np.abs(img.astype(int) - before.astype(int)).max() > 40:
            return wait_until_drawn(page)
    raise AssertionError("the page did not change")


def test_client_mode_matches_the_desktop_and_rebakes(served, tmp_path):
    """The client mode draws lightmodel's shaders live (WebGL2), and a browser without WebGL2
    (vtk.js then opens WebGL1, where lightmodel's GLSL ES 3.00 cannot run) shows each live actor's
    baked twin (lightmodel.twins): the desktop's picture at the view's camera, never vtk.js's own
    lighting (pyvista's light kit here, not the scene's lights: far from the desktop). A change in
    Python reaches both at the next update."""
    scene = served("client")
    desktop, info = scene.shot("desktop")
    assert info["backend"] == "shader"
    with chromium() as browser:
        pages = {"webgl2": browser.page(*SIZE), "webgl1": browser.page(*SIZE, webgl2=False)}
        first = {}
        for name, page in pages.items():
            page.goto(scene.url)
            first[name] = wait_until_drawn(page)
            assert page.evaluate(CONTEXT_JS) == name.replace("webgl1", "webgl")
        assert pages["webgl2"].locator("canvas").count() >= 1  # vtk.js draws it, in the browser
        scene.send("diffuse tab:blue")  # a change in Python reaches the views at their next update
        moved = {name: _wait_for_change(page, first[name]) for name, page in pages.items()}
        desktop_moved, _ = scene.shot("desktop_moved")
    for name in pages:
        _save(first[name], tmp_path / f"browser_client_{name}.png")
        _save(moved[name], tmp_path / f"browser_client_{name}_moved.png")
    for name in pages:
        at_start = delta_e_covered(desktop, first[name])
        after = delta_e_covered(desktop_moved, moved[name])
        print(f"client mode ({name}) vs desktop: {at_start}; after a material change in Python: {after} "
              f"({tmp_path})")
        assert at_start["pixels"] > 15000
        assert at_start["mean"] < 1.0 and at_start["p95"] < 2.0, name
        assert after["mean"] < 1.0 and after["p95"] < 2.0, name
    assert delta_e_covered(desktop, desktop_moved)["mean"] > 3.0  # the change shows


def test_exported_pages_open_webgl2_only(tmp_path):
    """Why exports carry no baked twin (lightmodel.twins): their viewer (trame-vtk's static viewer)
    draws nothing without WebGL2, with or without lightmodel. Should it ever fall back to WebGL1,
    this fails, and exports need twins too."""
    import pyvista as pv

    pl = pv.Plotter(off_screen=True, window_size=SIZE)
    pl.add_mesh(pv.Sphere())
    pl.trame.export_html(tmp_path / "plain.html")
    pl.close()
    with chromium() as browser, serve_directory(tmp_path) as base:
        page = browser.page(*SIZE, webgl2=False)
        page.goto(f"{base}/plain.html")
        for _ in range(int(WAIT_S * 4)):
            if any("no WebGL2 context" in m for m in browser.console):
                break
            page.wait_for_timeout(250)
        assert any("no WebGL2 context" in m for m in browser.console), browser.console[-5:]


def test_server_mode_renders_lightmodel_and_follows_the_camera(served, tmp_path):
    scene = served("server")
    desktop, info = scene.shot("desktop")
    with chromium() as browser:
        page = browser.page(*SIZE)
        page.goto(scene.url)
        first = wait_until_drawn(page)
        # drag in the browser: the server's camera turns and lightmodel's shaders render the new view
        page.mouse.move(200, 200)
        page.mouse.down()
        for x in range(200, 330, 10):
            page.mouse.move(x, 200)
            page.wait_for_timeout(30)
        page.mouse.up()
        moved = _wait_for_change(page, first)
        page.wait_for_timeout(1500)  # the still (full quality) image after the interaction
        moved = screenshot(page)
        server_moved, info_moved = scene.shot("server_moved")
    for name, img in (("browser_server", first), ("browser_server_moved", moved)):
        _save(img, tmp_path / f"{name}.png")
    at_start = delta_e_covered(desktop, first)
    after = delta_e_covered(server_moved, moved)
    print(f"server mode vs desktop: {at_start}; after a drag in the browser: {after} ({tmp_path})")
    assert info_moved["backend"] == "shader"
    assert np.linalg.norm(np.subtract(info_moved["position"], info["position"])) > 0.5
    assert at_start["mean"] < 1.5 and after["mean"] < 1.5  # JPEG stream
    assert delta_e_covered(desktop, server_moved)["mean"] > 3.0
