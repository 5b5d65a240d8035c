"""The ``lightmodel`` command line: scene files, good and bad."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from conftest import require_gl
from lightmodel import cli

SCENES = Path(__file__).resolve().parent.parent / "scenes"


def _run(args, capsys):
    code = cli.main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def _write(tmp_path, text, name="scene.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text).lstrip())
    return path


# --------------------------------------------------------------------------- good files
@pytest.mark.parametrize("scene", sorted(p.name for p in SCENES.glob("*.toml")))
def test_example_scenes_render(scene, tmp_path, capsys):
    require_gl()
    out = tmp_path / "out.png"
    code, _, err = _run(["render", SCENES / scene, "-o", out, "--window-size", "96", "72"], capsys)
    assert code == 0, err
    from PIL import Image

    img = np.asarray(Image.open(out))
    assert img.shape[:2] == (72, 96) and np.ptp(img) > 50


def test_scene_options_are_applied(tmp_path, capsys):
    require_gl()
    path = _write(tmp_path, """
        shading = "flat"
        backend = "numpy"
        window_size = [64, 48]
        background = "black"

        [mesh]
        example = "cube"

        [material]
        ambient = 0.0
        diffuse = "red"

        [[lights]]
        type = "directional"
        direction = [0, 0, -1]
        frame = "camera"

        [camera]
        position = [0, 0, 5]
        focal_point = [0, 0, 0]
        view_up = [0, 1, 0]
        parallel_projection = true
    """)
    scene = cli.load_scene(path)
    assert scene["shading"] == "flat" and scene["lights"][0].frame == "camera"
    img = cli.render_scene(scene, tmp_path / "o.png")
    assert img.shape[:2] == (48, 64)
    centre = img[24, 32].astype(int)
    assert centre[0] > 240 and centre[1] < 10 and centre[2] < 10  # the face towards the camera, head-on
    assert tuple(img[0, 0][:3]) == (0, 0, 0)


def test_mesh_path_relative_to_scene(tmp_path, capsys):
    require_gl()
    import pyvista as pv

    (tmp_path / "meshes").mkdir()
    pv.Sphere().save(tmp_path / "meshes" / "ball.vtp")
    path = _write(tmp_path, """
        window_size = [40, 40]
        [mesh]
        path = "meshes/ball.vtp"
    """)
    code, _, err = _run(["render", path, "-o", tmp_path / "b.png"], capsys)
    assert code == 0, err and (tmp_path / "b.png").exists()


def test_help(capsys):
    code, out, _ = _run(["--help"], capsys)
    assert code == 0 and "render" in out and "gallery" in out and "bench" in out
    code, out, _ = _run(["render", "--help"], capsys)
    assert code == 0 and "scene" in out and "--output" in out


def test_no_command_prints_help(capsys):
    code, out, _ = _run([], capsys)
    assert code == 2 and "usage" in out


def test_console_script_no_traceback(tmp_path):
    exe = shutil.which("lightmodel", path=str(Path(sys.executable).parent))
    assert exe, "the lightmodel console script is installed beside the interpreter"
    bad = _write(tmp_path, "[material]\ndiffuse = 2\n")
    proc = subprocess.run([exe, "render", str(bad), "-o", str(tmp_path / "x.png")], capture_output=True, text=True,
                          timeout=120, env=dict(os.environ))
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.strip().count("\n") == 0
    assert "[material] diffuse" in proc.stderr and "line 2" in proc.stderr


def test_subcommand_slots(monkeypatch, capsys):
    import types

    calls = []
    fake = types.ModuleType("lightmodel.bench_cli")
    fake.main = lambda argv: calls.append(("bench", argv)) or 0
    monkeypatch.setitem(sys.modules, "lightmodel.bench_cli", fake)
    import lightmodel.gallery as gallery

    monkeypatch.setattr(gallery, "main", lambda argv: calls.append(("gallery", argv)) or 3)
    assert cli.main(["bench", "shade", "--n", "10"]) == 0
    assert cli.main(["gallery", "--only", "x"]) == 3
    assert calls == [("bench", ["shade", "--n", "10"]), ("gallery", ["--only", "x"])]


# --------------------------------------------------------------------------- bad files
BAD = {
    "syntax": ("[material]\ndiffuse = = 0.5\n", ["TOML syntax error", "line 2"]),
    "syntax at end": ("[material]\ndiffuse = [0.5, 0.5\n", ["TOML syntax error", "line 2", "end of the file"]),
    "unknown top key": ('shadding = "phong"\n', ["shadding", "unknown key", "line 1"]),
    "bad shading": ('shading = "smooth"\n', ["shading", "phong, gouraud, flat", "line 1"]),
    "bad backend": ('backend = "cuda"\n', ["backend", "auto, shader, numpy"]),
    "window size": ("window_size = [0, 10]\n", ["window_size", "from 8 to 8192", "got 0"]),
    "background": ('background = "notacolour"\n', ["background", "colour"]),
    "material key": ("[material]\nambient = 0.1\nshine = 3\n", ["[material] shine", "unknown key", "line 3",
                                                                  "shininess"]),
    "material value": ("[material]\n\ndiffuse = 1.5\n", ["[material] diffuse", "line 3", "[0, 1]"]),
    "material colour": ('[material]\nspecular = "blurple"\n', ["[material] specular", "blurple"]),
    "shininess": ("[material]\nshininess = -1\n", ["shininess", "in [0, 1e+06]", "got -1"]),
    "light type": ('[[lights]]\ntype = "laser"\n', ["lights #1", "laser", "directional, headlight"]),
    "light missing type": ("[[lights]]\nposition = [1, 2, 3]\n", ["lights #1", "type"]),
    "light key": ('[[lights]]\ntype = "point"\nposition = [0, 0, 1]\n\n[[lights]]\ntype = "point"\n'
                  'position = [1, 1, 1]\nradius = 2\n', ["radius", "unknown key", "line 8"]),
    "light missing position": ('[[lights]]\ntype = "point"\n', ["lights #1", "position"]),
    "light both colours": ('[[lights]]\ntype = "point"\nposition = [0, 0, 1]\ndiffuse = "red"\n'
                           'temperature = 3000\n', ["lights #1", "temperature"]),
    "spot cone": ('[[lights]]\ntype = "spot"\nposition = [0, 0, 1]\ndirection = [0, 0, -1]\ncone_angle = 120\n',
                  ["cone_angle", "90"]),
    "mesh example": ('[mesh]\nexample = "teapot"\n', ["[mesh] example", "teapot", "sphere"]),
    "mesh missing file": ('[mesh]\npath = "nope.stl"\n', ["[mesh] path", "no such mesh file"]),
    "mesh both": ('[mesh]\nexample = "sphere"\npath = "a.stl"\n', ["[mesh]", "exactly one"]),
    "mesh options": ('[mesh]\nexample = "sphere"\noptions = { radiuss = 2 }\n', ["options", "radiuss"]),
    "camera": ("[camera]\nposition = [1, 2]\n", ["[camera] position", "3 numbers", "line 2"]),
    "camera key": ("[camera]\nfov = 30\n", ["[camera] fov", "unknown key"]),
    "camera zoom": ("[camera]\nzoom = -1\n", ["[camera] zoom", "in [0.001, 1000]", "got -1"]),
}


@pytest.mark.parametrize("name", BAD)
def test_bad_files(name, tmp_path, capsys):
    text, expected = BAD[name]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    code, out, err = _run(["render", path, "-o", tmp_path / "x.png"], capsys)
    assert code == 2, (name, err)
    assert err.startswith(f"lightmodel: {path}"), err
    assert err.count("\n") == 1 and "Traceback" not in err
    for part in expected:
        assert part in err, (name, part, err)
    assert not (tmp_path / "x.png").exists()


def test_missing_file(tmp_path, capsys):
    code, _, err = _run(["render", tmp_path / "absent.toml", "-o", tmp_path / "x.png"], capsys)
    assert code == 2 and "absent.toml" in err and "cannot read" in err


def test_missing_output_folder(tmp_path, capsys):
    path = _write(tmp_path, '[mesh]\nexample = "sphere"\n')
    code, _, err = _run(["render", path, "-o", tmp_path / "no" / "x.png"], capsys)
    assert code == 2 and "does not exist" in err


def test_output_required(tmp_path, capsys):
    code, _, err = _run(["render", tmp_path / "s.toml"], capsys)
    assert code == 2 and "--output" in err
