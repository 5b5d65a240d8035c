"""lightmodel.tools.gallery.runner and .cli: a subset built into a temporary folder, its links and images,
failure reporting, exit status, determinism; nothing written beside the scene scripts."""

from __future__ import annotations

import os
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlparse

import numpy as np
import pytest

from lightmodel.tools import gallery as g
from tests.support.gallery import SUBSET
from tests.support.render import require_gl

TINY_SCENE = '''
"""A tiny scene

One sphere: the reference, VTK and the lightmodel shader.
"""
import lightmodel as lm
from lightmodel.tools.gallery import Camera, Surface, View, run_script, sphere, standard_panels

VIEW = View([Surface(sphere(24), lm.Material(ambient=0.1, diffuse=(0.9, 0.4, 0.1), specular=0.5, shininess=30))],
            [lm.AmbientLight(1.0), lm.PointLight((2, 3, 5))], Camera((0, 0, 4.5), (0, 0, 0)), window_size=(96, 96))


def build(scene):
    scene.section("sphere", views=[VIEW])
    standard_panels(scene, VIEW, "phong", numpy=False)


if __name__ == "__main__":
    run_script(__file__)
'''

BROKEN_SCENE = '''
"""A scene that raises"""


def build(scene):
    raise RuntimeError("this scene is broken on purpose")
'''

CRASHING_SCENE = '''
"""A scene whose process dies"""
import os


def build(scene):
    os._exit(3)
'''


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links: list[str] = []
        self.images: list[str] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img" and a.get("src"):
            self.images.append(a["src"])
            self.links.append(a["src"])
        elif tag == "a" and a.get("href"):
            self.links.append(a["href"])


def _local_targets(page: Path, links):
    out = []
    for link in links:
        u = urlparse(link)
        if u.scheme or link.startswith("#"):
            continue
        out.append((link, (page.parent / unquote(u.path)).resolve()))
    return out


def _parse(page: Path) -> _Links:
    p = _Links()
    p.feed(page.read_text(encoding="utf-8"))
    return p


def _colourful_pixels(img: np.ndarray, min_saturation: float = 0.3) -> int:
    rgb = img[..., :3].astype(float) / 255
    mx, mn = rgb.max(axis=-1), rgb.min(axis=-1)
    sat = np.where(mx > 0.05, (mx - mn) / np.maximum(mx, 1e-9), 0)
    return int((sat > min_saturation).sum())


def _read_png(path: Path) -> np.ndarray:
    from PIL import Image

    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


# --------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def built(gallery_subset):
    return gallery_subset  # built once for the session (the page's browser tests read it too)


@pytest.fixture(scope="module")
def scenes_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("scenes")
    (d / "01_tiny.py").write_text(TINY_SCENE)
    (d / "02_broken.py").write_text(BROKEN_SCENE)
    (d / "03_crash.py").write_text(CRASHING_SCENE)
    return d


@pytest.fixture(scope="module")
def tiny_run(scenes_dir, tmp_path_factory):
    """``--only tiny`` run once (tests only read it): its exit status and the scene folder's files before and after."""
    require_gl()
    before = sorted(p.name for p in scenes_dir.rglob("*"))
    rc = g.main(["--scenes", str(scenes_dir), "--out", str(tmp_path_factory.mktemp("tiny")), "--only", "tiny"])
    return rc, before, sorted(p.name for p in scenes_dir.rglob("*"))


# --------------------------------------------------------------------------- the built subset
class TestBuiltSubset:
    def test_scene_rendered(self, built):
        index, results = built
        assert index.is_file()
        assert [r["name"] for r in results] == SUBSET
        res = results[0]
        assert res["status"] == "ok", res.get("error") or [p["error"] for p in res["panels"] if p["error"]]

    def test_links_point_to_existing_files(self, built):
        index, _ = built
        parsed = _parse(index)
        targets = _local_targets(index, parsed.links)
        assert len(parsed.images) >= 5
        missing = [link for link, path in targets if not path.is_file()]
        assert not missing, f"the page links to files that do not exist: {missing}"
        for link, path in targets:  # and nothing outside the gallery folder
            assert index.parent.resolve() in path.parents, link

    def test_images_are_png_and_not_blank(self, built):
        index, _ = built
        for link, path in _local_targets(index, _parse(index).images):
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", link
            img = _read_png(path)
            flat = img.reshape(-1, 3)
            assert (flat != flat[0]).any(axis=1).sum() > 100, f"{link} is blank"

    def test_panels_colourful_and_heatmaps_present(self, built):
        index, results = built
        sdir = index.parent / "scenes" / SUBSET[0]
        ref = _read_png(sdir / "ref-phong.png")
        assert _colourful_pixels(ref) > 2000
        panels = {p["key"]: p for p in results[0]["panels"]}
        assert panels["lm-phong"]["heatmap"] and (sdir / panels["lm-phong"]["heatmap"]).is_file()

    def test_page_states_agreement_and_reasons(self, built):
        index, results = built
        text = index.read_text(encoding="utf-8")
        assert "Configured equivalent" in text
        assert "Differs on purpose" in text and "Ls =" in text  # VTK ignores the specular colour
        assert "Exact material and light values" in text and "PointLight(position=" in text
        panels = {p["key"]: p for p in results[0]["panels"]}
        assert panels["lm-phong"]["stats"]["p95"] < 1.0  # the shader agrees with the NumPy model
        assert panels["vtk-phong"]["stats"]["max"] > 5.0  # VTK's one colour per light shows in highlights

    def test_no_tradeoffs_link_without_bench(self, built):
        index, _ = built
        assert "tradeoffs.html" not in index.read_text(encoding="utf-8")


# --------------------------------------------------------------------------- failures, determinism, hooks
def test_failed_scenes_reported_and_others_render(scenes_dir, tmp_path):
    require_gl()
    out = tmp_path / "out"
    rc = g.main(["--scenes", str(scenes_dir), "--out", str(out), "--bench", str(tmp_path / "none"), "--jobs", "3"])
    assert rc == 1
    text = (out / "index.html").read_text(encoding="utf-8")
    assert "this scene is broken on purpose" in text
    assert "exited with status 3" in text
    assert text.count('class="scene failed"') == 2
    assert (out / "scenes" / "01_tiny" / "ref-phong.png").is_file()
    assert (out / "scenes" / "01_tiny" / "lm-phong_de.png").is_file()


def test_exit_status_of_the_command(scenes_dir, tmp_path):
    env = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
    cmd = [sys.executable, "-m", "lightmodel.tools.gallery", "--scenes", str(scenes_dir), "--out", str(tmp_path)]
    bad = subprocess.run(cmd + ["--only", "broken"], env=env, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 1 and "02_broken" in bad.stderr
    assert "1/1" in bad.stderr  # the progress bar
    assert "gallery: 02_broken failed" in bad.stderr


def test_exit_status_zero_when_all_scenes_render(tiny_run):
    rc, _, _ = tiny_run
    assert rc == 0


def test_unknown_scene_name_lists_the_scenes(scenes_dir, tmp_path, capsys):
    assert g.main(["--scenes", str(scenes_dir), "--out", str(tmp_path), "--only", "nosuchscene"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "01_tiny, 02_broken, 03_crash" in err


def test_rerun_gives_identical_images(scenes_dir, tmp_path):
    require_gl()
    a = g.render_scene(scenes_dir / "01_tiny.py", tmp_path / "a")
    b = g.render_scene(scenes_dir / "01_tiny.py", tmp_path / "b")
    files = sorted(p.name for p in (tmp_path / "a" / "scenes" / "01_tiny").glob("*.png"))
    assert len(files) >= 4 and a["status"] == b["status"] == "ok"
    for name in files:
        ba = (tmp_path / "a" / "scenes" / "01_tiny" / name).read_bytes()
        bb = (tmp_path / "b" / "scenes" / "01_tiny" / name).read_bytes()
        if ba != bb:
            ia = _read_png(tmp_path / "a" / "scenes" / "01_tiny" / name).astype(int)
            ib = _read_png(tmp_path / "b" / "scenes" / "01_tiny" / name).astype(int)
            d = np.abs(ia - ib).max(axis=-1) if ia.shape == ib.shape else None
            detail = "sizes differ" if d is None else f"{int((d > 0).sum())} pixels differ, by up to {int(d.max())} levels"
            pytest.fail(f"{name} differs between two runs: {detail}")


def test_scene_scripts_leave_nothing_beside_them(tiny_run):
    rc, before, after = tiny_run
    assert rc == 0
    assert after == before  # no __pycache__, no logs


def test_own_script_named_on_the_command_line(scenes_dir, tmp_path):
    require_gl()
    assert g.main([str(scenes_dir / "01_tiny.py"), "--out", str(tmp_path)]) == 0
    text = (tmp_path / "index.html").read_text(encoding="utf-8")
    assert "A tiny scene" in text and "Gouraud against Phong" not in text  # the bundled scenes are not listed


def test_missing_file_is_named(tmp_path, capsys):
    assert g.main(["nothere.vtp", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err == "gallery: no such mesh file: 'nothere.vtp'\n"  # lightmodel render's words
