"""lightmodel.glcheck: no working OpenGL is found out before rendering, and said in one line.

VTK itself dies of SIGSEGV on its first render without a usable OpenGL (a bogus
``VTK_DEFAULT_OPENGL_WINDOW``, no EGL vendor); these run the command and the
API in child processes with such an environment.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from lightmodel import glcheck
from tests.support.render import require_gl

BROKEN = {
    "bogus window class": ({"VTK_DEFAULT_OPENGL_WINDOW": "bogus"}, "VTK_DEFAULT_OPENGL_WINDOW=bogus"),
    "no EGL vendor": ({"VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow",
                       "__EGL_VENDOR_LIBRARY_FILENAMES": "/nonexistent.json"}, "EGL found no usable device"),
}


def _env(extra):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    return env | extra


@pytest.mark.parametrize("case", BROKEN)
def test_render_without_opengl_is_exit_2_and_one_line(case, tmp_path):
    extra, cause = BROKEN[case]
    out = tmp_path / "x.png"
    proc = subprocess.run([sys.executable, "-m", "lightmodel.cli", "render", "--example", "sphere", str(out)],
                          capture_output=True, text=True, timeout=300, env=_env(extra), cwd=tmp_path)
    assert proc.returncode == 2, (proc.returncode, proc.stderr)  # VTK's own end would be -11 (SIGSEGV)
    assert proc.stderr.count("\n") == 1 and proc.stdout == "", proc.stderr
    line = proc.stderr
    assert line.startswith("lightmodel: no working OpenGL: a test window crashed (SIGSEGV)"), line
    assert cause in line and "LIBGL_ALWAYS_SOFTWARE=1" in line and "VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow" in line
    assert not out.exists()


def test_gallery_without_opengl_is_exit_2_one_line_and_writes_nothing(tmp_path):
    (tmp_path / "01_tiny.py").write_text('"""A tiny scene"""\n\n\ndef build(scene):\n    scene.note("nothing")\n')
    out = tmp_path / "g"
    proc = subprocess.run([sys.executable, "-m", "lightmodel.cli", "gallery", "--out", str(out),
                           str(tmp_path / "01_tiny.py")], capture_output=True, text=True, timeout=300,
                          env=_env(BROKEN["bogus window class"][0]), cwd=tmp_path)
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    assert proc.stderr.count("\n") == 1 and proc.stdout == "", proc.stderr
    assert proc.stderr.startswith("gallery: no working OpenGL: a test window crashed (SIGSEGV)"), proc.stderr
    assert "VTK_DEFAULT_OPENGL_WINDOW=bogus" in proc.stderr and "LIBGL_ALWAYS_SOFTWARE=1" in proc.stderr
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["01_tiny.py"]


def test_the_api_raises_no_opengl_before_its_first_window(tmp_path):
    script = ("import lightmodel as lm, lightmodel.scenefile as sf\n"
              "try:\n    sf.render_scene(sf.example_scene('sphere'), 'x.png')\n"
              "except lm.NoOpenGL as e:\n    print(isinstance(e, RuntimeError), e)\n")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                          env=_env(BROKEN["bogus window class"][0]), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("True no working OpenGL:") and not (tmp_path / "x.png").exists()


def test_working_opengl_is_checked_once_per_environment(monkeypatch):
    require_gl()
    monkeypatch.setattr(glcheck, "_answers", {})
    monkeypatch.setattr(glcheck, "_driver_loaded", lambda: False)  # probe even though this process rendered
    forks = []
    real_fork = os.fork
    monkeypatch.setattr(os, "fork", lambda: forks.append(1) or real_fork())
    assert glcheck.opengl_problem() is None and glcheck.opengl_problem() is None
    glcheck.require_opengl()
    assert len(forks) == 1
    monkeypatch.setenv("LIBGL_ALWAYS_SOFTWARE", "1")  # a variable that steers the driver: asked again
    assert glcheck.opengl_problem() is None and len(forks) == 2


def test_no_probe_while_this_process_holds_a_context(monkeypatch):
    """Forking beside a live context (its driver's threads) is what the check avoids: it works, here."""
    require_gl()
    import pyvista as pv

    monkeypatch.setattr(glcheck, "_answers", {})
    pl = pv.Plotter(off_screen=True, window_size=(16, 16))
    try:
        pl.add_mesh(pv.Sphere(theta_resolution=4, phi_resolution=4))
        pl.screenshot(return_img=True)
        monkeypatch.setattr(os, "fork", lambda: pytest.fail("forked beside a live context"))
        assert glcheck._driver_loaded() and glcheck.opengl_problem() is None
    finally:
        pl.close()


def test_causes_read_from_what_vtk_printed(monkeypatch):
    monkeypatch.setenv("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    monkeypatch.setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/x.json")
    printed = ("\x1b[0m\x1b[33m(0.4s) vtkEGLRenderWindowInter:263 WARN| Could not initialize a device. Exiting...\n"
               "WARN| Failed to create a vtkOpenGLRenderWindow subclass with "
               "VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow\x1b[0m\n")
    assert glcheck._cause(printed) == (": VTK could not start vtkEGLRenderWindow, EGL found no usable device "
                                       "(__EGL_VENDOR_LIBRARY_FILENAMES=/x.json)")
    assert glcheck._cause("") == ""
