"""lightmodel gallery as an attacker would run it: what it imports, where it writes, what it deletes,
what it leaves running, and how it refuses (exit 2, one line, nothing changed).

Most scenes here render nothing (a script that only adds a note), so a run costs one worker's start-up.
"""

from __future__ import annotations

import hashlib
import html
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

from lightmodel import scenefile as sf
from lightmodel.tools import gallery as g
from lightmodel.tools.gallery import outdir, runner
from tests.support.gallery import page_links
from tests.support.render import require_gl

NOTE_SCENE = '''
"""A scene that only notes"""


def build(scene):
    scene.note("rendered nothing, on purpose")
'''

PLANTED = '''
import pathlib
pathlib.Path({marker!r}).write_text("the planted module ran")
raise SystemExit(7)
'''


def _tree(root: Path) -> dict[str, str]:
    """Every path below ``root`` (links as links) with a hash of what it holds."""
    out = {}
    for p in sorted(root.rglob("*")):
        rel = str(p.relative_to(root))
        if p.is_symlink():
            out[rel] = "link -> " + os.readlink(p)
        elif p.is_file():
            out[rel] = hashlib.sha256(p.read_bytes()).hexdigest()
        else:
            out[rel] = "folder"
    return out


def _cli(args, *, cwd, env=None, timeout=180):
    """``python -P -m lightmodel.tools.gallery`` (as the ``lightmodel`` script runs: nothing from ``cwd``)."""
    e = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow", **(env or {}))
    return subprocess.run([sys.executable, "-P", "-m", "lightmodel.tools.gallery", *map(str, args)], cwd=cwd, env=e,
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture
def note_scene(tmp_path):
    d = tmp_path / "scenes"
    d.mkdir()
    (d / "01_note.py").write_text(NOTE_SCENE)
    return d / "01_note.py"


@pytest.fixture
def made(tmp_path, note_scene):
    """A gallery folder as a run of the note scene leaves it (written here: no scene runs)."""
    out = outdir.prepare(tmp_path / "out", force=False)
    outdir.write_text(out, "index.html", "<title>lightmodel gallery</title>")
    outdir.write_text(out, "src/01_note.html", "source")
    outdir.write_text(out, "scenes/01_note/result.json", json.dumps({"name": "01_note", "panels": []}))
    return out


def _refused(capsys, args, *words):
    rc = g.main([str(a) for a in args])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert err.count("\n") == 1 and err.startswith("gallery: "), err
    for w in words:
        assert w in err, err
    return err


# --------------------------------------------------------------------------- only its own code
def test_planted_modules_in_out_and_in_the_working_folder_do_not_run(made, note_scene, tmp_path):
    marker_out, marker_cwd = tmp_path / "ran-from-out", tmp_path / "ran-from-cwd"
    (made / "numpy.py").write_text(PLANTED.format(marker=str(marker_out)))
    (made / "lightmodel.py").write_text(PLANTED.format(marker=str(marker_out)))
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    (cwd / "numpy.py").write_text(PLANTED.format(marker=str(marker_cwd)))
    r = _cli([note_scene, "--out", made, "--bench", tmp_path / "nobench"], cwd=cwd)
    assert r.returncode == 0, r.stderr[-2000:]
    assert not marker_out.exists() and not marker_cwd.exists()
    assert json.loads((made / "scenes" / "01_note" / "result.json").read_text())["status"] == "ok"


def test_worker_command_and_environment_import_nothing_relative(tmp_path, monkeypatch):
    out = tmp_path / "out"
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(["", "relative/dir", "/abs/dir", str(out / "inside")]))
    env = runner.worker_env(out)
    assert env["PYTHONPATH"].split(os.pathsep)[0] == "/abs/dir"
    assert all(Path(p).is_absolute() and out not in Path(p).parents for p in env["PYTHONPATH"].split(os.pathsep))
    cmd = runner.worker_command(tmp_path / "s.py", out, 5.0)
    assert cmd[:3] == [sys.executable, "-P", "-c"] and cmd[cmd.index("--parent") + 1] == str(os.getpid())


# --------------------------------------------------------------------------- which folder it writes into
def test_foreign_folder_refused_and_left_as_it_was(tmp_path, note_scene, capsys):
    mine = tmp_path / "mine"
    (mine / "scenes" / "01_note").mkdir(parents=True)
    (mine / "scenes" / "01_note" / "notes.txt").write_text("my notes")
    (mine / "index.html").write_text("my page")
    before = _tree(mine)
    _refused(capsys, [note_scene, "--out", mine], "--out", "did not write", "--force")
    assert _tree(mine) == before


def test_force_empties_a_foreign_folder_below_itself_only(tmp_path, note_scene):
    mine, outside = tmp_path / "mine", tmp_path / "outside"
    (mine / "sub").mkdir(parents=True)
    (mine / "sub" / "old.txt").write_text("old")
    outside.mkdir()
    (outside / "keep.txt").write_text("keep")
    (mine / "link").symlink_to(outside)
    (mine / "sub" / "filelink").symlink_to(outside / "keep.txt")
    before = _tree(outside)
    assert g.main([str(note_scene), "--out", str(mine), "--force", "--bench", str(tmp_path / "nobench")]) == 0
    assert _tree(outside) == before
    assert not (mine / "sub").exists() and not (mine / "link").exists()
    assert (mine / "index.html").is_file() and (mine / outdir.MARKER).is_file()


def test_force_never_empties_the_working_folder_or_what_it_reads(tmp_path, note_scene, capsys, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    (work / "project.txt").write_text("mine")
    monkeypatch.chdir(work)
    _refused(capsys, [note_scene, "--out", ".", "--force"], "--out", "working folder")
    _refused(capsys, [note_scene, "--out", tmp_path, "--force"], "--out", "above the working folder")
    monkeypatch.chdir("/")
    _refused(capsys, [note_scene, "--out", tmp_path, "--force"], "--out", "which this run reads")
    assert (work / "project.txt").read_text() == "mine" and note_scene.is_file()


def test_root_and_home_are_refused_whatever_they_hold(tmp_path, monkeypatch):
    home = tmp_path / "home"
    (home / "x").mkdir(parents=True)
    (home / outdir.MARKER).write_text(outdir._MARKER_TEXT)  # even marked as a gallery
    monkeypatch.setenv("HOME", str(home))
    for folder, why in ((Path("/"), "root of the file system"), (home, "home folder"),
                        (tmp_path, "above your home folder")):
        for force in (False, True):
            with pytest.raises(outdir.OutputFolderError, match=why):
                outdir.prepare(folder, force=force)
    assert sorted(p.name for p in home.iterdir()) == sorted([outdir.MARKER, "x"])


def test_layout_of_the_versions_before_the_marker_is_accepted(tmp_path):
    old = tmp_path / "build" / "gallery"
    (old / "static").mkdir(parents=True)
    (old / "scenes" / "01_x").mkdir(parents=True)
    (old / "index.html").write_text("<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">"
                                    "<title>lightmodel gallery</title>\n")
    assert outdir.prepare(old, force=False) == old.resolve()
    assert (old / outdir.MARKER).is_file()
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "index.html").write_text("<title>lightmodel gallery</title>")
    (tmp_path / "other" / "thesis.tex").write_text("mine")
    with pytest.raises(outdir.OutputFolderError, match="did not write"):
        outdir.prepare(tmp_path / "other", force=False)


def test_out_a_file_or_unwritable_is_one_line_naming_it(tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("x")
    r = _cli(["--out", afile, "--page-only"], cwd=tmp_path)  # the command itself: no traceback
    assert (r.returncode, r.stderr) == (2, f"gallery: --out {afile} is a file, not a folder\n")
    unwritable = tmp_path / "ro"
    unwritable.mkdir()
    unwritable.chmod(0o555)
    if os.geteuid() == 0:  # root writes where a mode allows nothing: take a folder no one may make
        unwritable = Path("/sys/lightmodel-gallery-test")
    try:
        _refused(capsys, ["--out", afile / "sub", "--page-only"], f"--out {afile / 'sub'}: cannot use it")
        _refused(capsys, ["--out", unwritable, "--page-only"], f"--out {unwritable}")
    finally:
        (tmp_path / "ro").chmod(0o755)
    assert afile.read_text() == "x" and not (tmp_path / "ro" / outdir.MARKER).exists()


# --------------------------------------------------------------------------- never through a link
@pytest.mark.parametrize("planted", ["src", "scenes", "src/01_note.html", "scenes/01_note/result.json"])
def test_links_inside_out_refused_and_nothing_outside_changes(made, note_scene, tmp_path, capsys, planted):
    outside = tmp_path / "outside"
    (outside / "src").mkdir(parents=True)
    (outside / "scenes" / "01_note").mkdir(parents=True)
    (outside / "scenes" / "01_note" / "notes.txt").write_text("keep")
    (outside / "src" / "01_note.html").write_text("victim")
    (outside / "scenes" / "01_note" / "result.json").write_text("victim")
    target = made / planted
    if target.is_dir():
        import shutil

        shutil.rmtree(target)
    else:
        target.unlink()
    target.symlink_to(outside / planted)
    before, inside = _tree(outside), _tree(made)
    _refused(capsys, [note_scene, "--out", made, "--bench", tmp_path / "nobench"], "--out", "symbolic link")
    assert _tree(outside) == before and _tree(made) == inside


def test_writer_refuses_links_it_meets_while_writing(tmp_path):
    root, outside = tmp_path / "out", tmp_path / "outside"
    root.mkdir()
    outside.mkdir()
    (root / "scenes").symlink_to(outside)
    (root / "page.html").symlink_to(outside / "victim.html")
    for path in ("scenes/x/a.png", "page.html", root / "scenes" / "b.png"):
        with pytest.raises(outdir.OutputFolderError, match="symbolic link"):
            outdir.write_bytes(root, path, b"data")
    for path in ("../escape.txt", tmp_path / "escape.txt", "a/../../escape.txt"):
        with pytest.raises(outdir.OutputFolderError):
            outdir.write_bytes(root, path, b"data")
    with pytest.raises(outdir.OutputFolderError, match="symbolic link"):
        outdir.remove_files(root, "scenes", ["a.png"])
    assert list(outside.iterdir()) == [] and not (tmp_path / "escape.txt").exists()


def test_writes_are_renamed_into_place(tmp_path, monkeypatch):
    """A write that dies half-way leaves the old file whole and no new name that looks complete."""
    root = tmp_path / "out"
    outdir.write_text(root.mkdir() or root, "index.html", "old page")

    def dies(*a, **k):
        raise KeyboardInterrupt  # as a kill between writing and renaming

    monkeypatch.setattr(os, "replace", dies)
    with pytest.raises(KeyboardInterrupt):
        outdir.write_text(root, "index.html", "new page")
    with pytest.raises(KeyboardInterrupt):
        outdir.write_text(root, "scenes/x/new.png", "half")
    assert (root / "index.html").read_text() == "old page"
    assert sorted(p.name for p in root.rglob("*") if p.is_file()) == ["index.html"]


def test_files_of_the_user_in_a_scene_folder_are_kept(made, note_scene, tmp_path):
    sdir = made / "scenes" / "01_note"
    (sdir / "notes.txt").write_text("my notes")
    (sdir / "panel.png").write_bytes(b"an image an earlier run wrote")
    (made / "scenes" / "keep.txt").write_text("mine")
    (sdir / "result.json").write_text(json.dumps({"panels": [{"image": "panel.png", "heatmap": "../keep.txt"}]}))
    (sdir / f"{outdir.TEMP_PREFIX}123-abcd").write_text("left by a killed run")
    assert g.main([str(note_scene), "--out", str(made), "--bench", str(tmp_path / "nobench")]) == 0
    assert sorted(p.name for p in sdir.iterdir()) == ["notes.txt", "result.json"]
    assert (made / "scenes" / "keep.txt").read_text() == "mine"  # a name with a folder in it removes nothing


# --------------------------------------------------------------------------- names in links
def test_scene_names_with_hash_and_question_mark_are_url_encoded(tmp_path):
    d = tmp_path / "scenes"
    d.mkdir()
    (d / "01_a#b?c.py").write_text(NOTE_SCENE)
    out = tmp_path / "out"
    assert g.main([str(d / "01_a#b?c.py"), "--out", str(out), "--bench", str(tmp_path / "nobench")]) == 0
    hrefs = page_links((out / "index.html").read_text(encoding="utf-8"))
    src = [h for h in hrefs if h.startswith("src/")]
    assert src == ["src/01_a%23b%3Fc.html"]
    assert (out / unquote(urlparse(src[0]).path)).is_file()
    assert "#01_a%23b%3Fc" in hrefs


# --------------------------------------------------------------------------- workers end with their parent
def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def _wait_for(cond, limit: float = 120.0) -> bool:
    """Poll ``cond`` until it holds, up to ``limit`` seconds (a guard against hanging, not a measurement)."""
    end = time.monotonic() + limit
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(0.1)
    return cond()


def test_kill_9_of_the_parent_leaves_no_worker(tmp_path):
    started = tmp_path / "started"
    (tmp_path / "01_sleep.py").write_text(f'''
"""A scene that sleeps"""
import os, pathlib, time


def build(scene):
    pathlib.Path({str(started)!r}).write_text(str(os.getpid()))
    time.sleep(600)
''')
    # the killed parent cannot remove its workers' (empty) working folder: let it be made in tmp_path
    (tmp_path / "tmp").mkdir()
    env = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow", TMPDIR=str(tmp_path / "tmp"))
    parent = subprocess.Popen([sys.executable, "-P", "-m", "lightmodel.tools.gallery", str(tmp_path / "01_sleep.py"),
                               "--out", str(tmp_path / "out"), "--timeout", "600"], cwd=tmp_path, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        assert _wait_for(lambda: started.exists() and started.read_text().isdigit()), "the scene never started"
        worker = int(started.read_text())
        assert _alive(worker)
        parent.send_signal(signal.SIGKILL)
        parent.wait()
        assert _wait_for(lambda: not _alive(worker), 60), "the worker outlived its parent"
    finally:
        parent.kill()
        if started.exists() and started.read_text().isdigit() and _alive(int(started.read_text())):
            os.kill(int(started.read_text()), signal.SIGKILL)


def _processes_naming(text: str) -> list[int]:
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit() and d.name != str(os.getpid()):
            try:
                cmd = (d / "cmdline").read_bytes()
            except OSError:
                continue
            if text.encode() in cmd and _alive(int(d.name)):
                pids.append(int(d.name))
    return pids


def test_the_time_limit_stops_the_scene_and_its_process(tmp_path):
    script = tmp_path / "01_forever.py"
    script.write_text('"""A scene that never ends"""\nimport time\n\n\ndef build(scene):\n    time.sleep(600)\n')
    out = tmp_path / "out"
    try:
        assert g.main([str(script), "--out", str(out), "--timeout", "2", "--bench", str(tmp_path / "nobench")]) == 1
        res = json.loads((out / "scenes" / "01_forever" / "result.json").read_text())
        assert res["status"] == "failed" and res["error"].startswith("stopped after 2 s")
        assert _processes_naming(str(script)) == []
    finally:
        for pid in _processes_naming(str(script)):
            os.kill(pid, signal.SIGKILL)


def test_what_a_scene_leaves_running_is_stopped_with_it(tmp_path):
    pidfile = tmp_path / "grandchild"
    (tmp_path / "01_orphan.py").write_text(f'''
"""A scene that leaves a process behind"""
import pathlib, subprocess


def build(scene):
    pathlib.Path({str(pidfile)!r}).write_text(str(subprocess.Popen(["sleep", "600"]).pid))
''')
    try:
        assert g.main([str(tmp_path / "01_orphan.py"), "--out", str(tmp_path / "out"),
                       "--bench", str(tmp_path / "nobench")]) == 0
        pid = int(pidfile.read_text())
        assert _wait_for(lambda: not _alive(pid), 60)
    finally:
        if pidfile.exists() and _alive(int(pidfile.read_text())):
            os.kill(int(pidfile.read_text()), signal.SIGKILL)


# --------------------------------------------------------------------------- sources that are not files
def test_fifo_folder_and_device_named_as_what_they_are(tmp_path, capsys):
    os.mkfifo(tmp_path / "pipe.ply")
    (tmp_path / "dir.ply").mkdir()
    (tmp_path / "dir.py").mkdir()
    out = tmp_path / "out"
    for src, what in ((tmp_path / "pipe.ply", "is a named pipe (FIFO), not a mesh file"),
                      (tmp_path / "dir.ply", "is a folder, not a mesh file"),
                      (tmp_path / "dir.py", "is a folder, not a scene script"),
                      ("/dev/zero", "is a device, not a mesh file")):
        err = _refused(capsys, [src, "--out", out], str(src), what)
        assert err == f"gallery: {sf.file_problem(src, 'scene script' if str(src).endswith('.py') else 'mesh file')}\n"
    assert not out.exists()


def test_bad_meshes_are_read_by_the_guarded_reader_and_named_on_the_page(tmp_path):
    import pyvista as pv

    huge = tmp_path / "huge.ply"
    huge.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 400000000\nproperty float x\n"
                     b"property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                     b"end_header\n")
    ok = tmp_path / "ok.ply"
    pv.Sphere().save(ok)
    trunc = tmp_path / "trunc.ply"
    trunc.write_bytes(ok.read_bytes()[: ok.stat().st_size // 2])
    out = tmp_path / "out"
    assert g.main([str(huge), str(trunc), "--out", str(out), "--bench", str(tmp_path / "nobench")]) == 1
    errors = {n: json.loads((out / "scenes" / n / "result.json").read_text())["error"]
              for n in ("huge-ply", "trunc-ply")}
    assert "declares 400000000 vertices, more than the limit" in errors["huge-ply"]
    for e in errors.values():
        assert "exited with status" not in e and "killed by" not in e, e  # the worker lived to say it
    # lightmodel render's words, from the one reader
    with pytest.raises(sf.MeshFileError) as huge_error:
        sf.read_mesh_file(huge)
    assert errors["huge-ply"].splitlines()[0] == f"MeshFileError: {huge_error.value}"
    assert errors["trunc-ply"].startswith("MeshFileError: cannot read 'trunc.ply': "), errors["trunc-ply"]
    text = html.unescape((out / "index.html").read_text(encoding="utf-8"))
    assert "'huge.ply' declares 400000000 vertices" in text and "cannot read 'trunc.ply'" in text


# --------------------------------------------------------------------------- images of one colour
def test_a_panel_of_one_colour_gets_renders_note_told_the_sections_lights(tmp_path):
    """No OpenGL needed: a panel whose render hands back an image without a mask (as VTK's panels do)."""
    import numpy as np

    import lightmodel as lm
    from lightmodel.tools.gallery.views import BACKGROUND, Camera, Rendered, Surface, View, sphere

    bg = np.round(np.asarray(BACKGROUND) * 255).astype(np.uint8)
    img = np.zeros((12, 12, 3), np.uint8) + bg
    img[3:9, 3:9] = 0  # the mesh: black, its rim too
    surface = Surface(sphere(4), lm.Material())
    off = View([surface], [lm.PointLight((0, 0, 5), intensity=0.0)], Camera((0, 0, 4), (0, 0, 0)))
    kit = off.replace(lights=[lm.PointLight((0, 0, 5))])
    notes = {}
    for case, views in (("switched off", [off]), ("lights differ", [off, kit]), ("no views", [])):
        s = g.Scene(case.replace(" ", "_"), tmp_path / case.replace(" ", "_"))
        s.section("one", views=views)
        notes[case] = s.panel("p", "p", lambda: Rendered(img.copy(), 1.0)).notes
    expected = sf.single_colour_note(img, (img != bg).any(axis=-1), off.lights)
    assert notes["switched off"] == [expected]
    assert expected.startswith("the mesh is one colour, #000000: no light is switched on besides ambient light")
    assert notes["lights differ"] == notes["no views"] == [sf.single_colour_note(img, (img != bg).any(axis=-1))]
    assert "no light reaches the surfaces the camera sees" in notes["no views"][0]


DARK_SCENE = '''
"""A sphere no light reaches"""
import lightmodel as lm
from lightmodel.tools.gallery import Camera, Surface, View, render_reference, sphere

VIEW = View([Surface(sphere(12), lm.Material(ambient=0.0, diffuse=(0.9, 0.4, 0.1), specular=0.5))],
            [lm.PointLight((2, 3, 5), intensity=0.0)], Camera((0, 0, 4.5), (0, 0, 0)), window_size=(40, 40))


def build(scene):
    scene.section("sphere", views=[VIEW])
    scene.panel("ref-phong", "NumPy reference", lambda: render_reference(VIEW, "phong"), reference=True)
'''


def test_an_image_of_one_colour_is_one_line_and_still_exit_0(tmp_path, capsys):
    require_gl()
    (tmp_path / "01_dark.py").write_text(DARK_SCENE)
    out = tmp_path / "out"
    assert g.main([str(tmp_path / "01_dark.py"), "--out", str(out), "--bench", str(tmp_path / "nobench")]) == 0
    lines = [ln for ln in capsys.readouterr().err.splitlines() if "one colour" in ln or "black" in ln]
    assert len(lines) == 1 and lines[0].startswith("gallery: 01_dark: ref-phong.png: "), lines
    # lightmodel render's note, told of the section's lights: the one point light is switched off
    cause = "the mesh is one colour, #000000: no light is switched on besides ambient light"
    assert cause in lines[0]
    assert cause in (out / "index.html").read_text(encoding="utf-8")
