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

from tests.support.render import require_gl
from lightmodel import cli
from lightmodel.options import BACKENDS, COLOR_SPACES, SHADINGS
from lightmodel.scenefile import LIMITS
from lightmodel.scenefile.load import _ZOOM

# the limits the messages name, read from the source that checks them
_MAX_LIGHTS = LIMITS["lights"]
_SIDE, _PIXELS, _VERTICES = LIMITS["window side"], LIMITS["window pixels"], LIMITS["mesh vertices"]
_RESOLUTION, _COORDINATE = LIMITS["resolution per axis"], LIMITS["coordinate"]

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
    fake = types.ModuleType("lightmodel.tools.bench")
    fake.main = lambda argv: calls.append(("bench", argv)) or 0
    monkeypatch.setitem(sys.modules, "lightmodel.tools.bench", fake)
    import lightmodel.tools.gallery as gallery

    monkeypatch.setattr(gallery, "main", lambda argv: calls.append(("gallery", argv)) or 3)
    assert cli.main(["bench", "shade", "--n", "10"]) == 0
    assert cli.main(["gallery", "--only", "x"]) == 3
    assert calls == [("bench", ["shade", "--n", "10"]), ("gallery", ["--only", "x"])]


# --------------------------------------------------------------------------- bad files
BAD = {
    "syntax": ("[material]\ndiffuse = = 0.5\n", ["TOML syntax error", "line 2"]),
    "syntax at end": ("[material]\ndiffuse = [0.5, 0.5\n", ["TOML syntax error", "line 2", "end of the file"]),
    "unknown top key": ('shadding = "phong"\n', ["shadding", "unknown key", "line 1"]),
    "bad shading": ('shading = "smooth"\n', ["shading", ", ".join(SHADINGS), "line 1"]),
    "bad backend": ('backend = "cuda"\n', ["backend", ", ".join(BACKENDS)]),
    "window size": ("window_size = [0, 10]\n", ["window_size", f"from 8 to {_SIDE}", "got 0"]),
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
    "mesh both": ('[mesh]\nexample = "sphere"\npath = "a.stl"\n', ["[mesh]", "not both"]),
    "mesh options": ('[mesh]\nexample = "sphere"\noptions = { radiuss = 2 }\n', ["options", "radiuss"]),
    "camera": ("[camera]\nposition = [1, 2]\n", ["[camera] position", "3 numbers", "line 2"]),
    "camera key": ("[camera]\nfov = 30\n", ["[camera] fov", "unknown key"]),
    "camera zoom": ("[camera]\nzoom = -1\n", ["[camera] zoom", f"in [{_ZOOM[0]:g}, {_ZOOM[1]:g}]", "got -1"]),
    # hardening: every value checked, every message one line that names the key
    "camera nan": ("[mesh]\nexample = \"sphere\"\n[camera]\nposition = [0, nan, 3]\n",
                   ["line 4: [camera] position: must be finite, got [0, nan, 3]"]),
    "camera inf": ("[camera]\nfocal_point = [0, 0, -inf]\n", ["[camera] focal_point", "finite"]),
    "camera at focal point": ("[camera]\nposition = [1, 2, 3]\nfocal_point = [1, 2, 3]\n",
                              ["[camera] position", "is at the focal_point"]),
    "view_up along the view": ("[camera]\nposition = [0, 0, 5]\nfocal_point = [0, 0, 0]\nview_up = [0, 0, 2]\n",
                               ["line 4: [camera] view_up", "parallel to the view direction"]),
    "view_up zero": ("[camera]\nview_up = [0, 0, 0]\n", ["[camera] view_up", "zero vector"]),
    "camera huge": ("[camera]\nposition = [1e300, 0, 0]\n", ["[camera] position", f"±{_COORDINATE:g}",
                                                              "the limit on coordinates"]),
    "camera looks away": ("[mesh]\nexample = \"sphere\"\n[camera]\nposition = [0, 0, 5]\n"
                          "focal_point = [0, 0, 10]\n", ["[camera]", "behind the camera"]),
    "camera off to the side": ("[camera]\nposition = [100, 0, 5]\nfocal_point = [100, 0, 0]\nview_up = [0, 1, 0]\n",
                               ["[camera]", "outside the camera's view"]),
    "not utf-8": (b"shading = \"phong\"\n# caf\xe9\n", ["line 2", "not UTF-8", "0xe9"]),
    "deep nesting": ("x = " + "[" * 5000 + "]" * 5000 + "\n", ["nested too deeply"]),
    "huge array": ("[material]\ndiffuse = [" + ", ".join(["0.5"] * 200_000) + "]\n",
                   ["line 2: [material] diffuse", "must be a colour", "0.5, 0.5", "..."]),
    "huge string": ("background = \"" + "x" * 100_000 + "\"\n", ["line 1: background", "not a colour", "xxx...xxx"]),
    "unicode key": ("[material]\n\"diffüse\" = 0.5\n", ['[material] "diffüse"', "unknown key"]),
    "bad colour one line": ('[mesh]\ncolor = "blurple"\n', ["[mesh] color", "not a colour pyvista knows"]),
    "color_space": ('color_space = "cmyk"\n', ["line 1: color_space", "srgb, linear", "'cmyk'"]),
    "tolerance": ("tolerance = nan\n", ["tolerance", "finite"]),
    "tolerance type": ('tolerance = "low"\n', ["tolerance", "must be a number"]),
    "window too big": (f"window_size = [{_SIDE + 1}, 100]\n", ["window_size", f"from 8 to {_SIDE}"]),
    "window pixels": (f"window_size = [{_SIDE}, {_SIDE}]\n", ["window_size", f"limit of {_PIXELS} pixels"]),
    "window float": ("window_size = [64.0, 48]\n", ["window_size", "no decimal point"]),
    "too many lights": ('[[lights]]\ntype = "ambient"\n' * (_MAX_LIGHTS + 1),
                        ["lights", f"{_MAX_LIGHTS + 1} lights", f"limit of {_MAX_LIGHTS} lights"]),
    "light position nan": ('[[lights]]\ntype = "point"\nposition = [0, nan, 1]\n',
                           ["lights #1] position", "finite"]),
    "light intensity": ('[[lights]]\ntype = "ambient"\nintensity = inf\n', ["lights #1] intensity", "finite"]),
    "headlight direction": ('[[lights]]\ntype = "headlight"\ndirection = [0, 0, 1]\n',
                            ["lights #1] direction", "unknown key"]),
    "hemisphere up zero": ('[[lights]]\ntype = "hemisphere"\nup = [0, 0, 0]\n',
                           ["line 3: [lights #1] up", "must not be the zero vector"]),
    "hemisphere sky": ('[[lights]]\ntype = "hemisphere"\nsky = "blurple"\n', ["[lights #1] sky", "blurple"]),
    "specular model": ('[material]\nspecular_model = "cook-torrance"\n',
                       ["line 2: [material] specular_model", "phong, blinn", "'cook-torrance'"]),
    "lights not tables": ("lights = [1, 2]\n", ["lights", "array of tables"]),
    "table not a table": ("camera = 3\n", ["camera", "must be a table"]),
    "option unknown": ('[mesh]\nexample = "cone"\noptions = { radiuss = 2 }\n',
                       ["[mesh] options", "unknown option 'radiuss' for 'cone'", "resolution"]),
    "option type": ('[mesh]\nexample = "sphere"\noptions = { theta_resolution = "many" }\n',
                    ["[mesh] options", "theta_resolution", "must be an integer"]),
    "option nan": ('[mesh]\nexample = "sphere"\noptions = { radius = nan }\n', ["[mesh] options", "radius",
                                                                                  "finite"]),
    "option negative radius": ('[mesh]\nexample = "sphere"\noptions = { radius = -1 }\n', ["radius", f"in (0, {_COORDINATE:g}]", "got -1"]),
    "option resolution limit": ('[mesh]\nexample = "sphere"\noptions = { phi_resolution = 65536 }\n',
                                ["[mesh] options", "phi_resolution", f"from 0 to {_RESOLUTION}",
                                 "limit on mesh resolution per axis"]),
    "option vertex limit": ('[mesh]\nexample = "sphere"\noptions = { theta_resolution = 4000, '
                            'phi_resolution = 4000 }\n', ["[mesh] options", "15992002 vertices",
                                                           f"limit of {_VERTICES} mesh vertices"]),
    "option choice": ('[mesh]\nexample = "sphere"\noptions = { tessellation = "quads" }\n',
                      ["tessellation", "triangle, phi_theta"]),
    "example takes no options": ('[mesh]\nexample = "airplane"\noptions = { scale = 2 }\n',
                                 ["[mesh] options", "takes no options"]),
    "mesh empty": ('[mesh]\nexample = "sphere"\noptions = { end_theta = 0.0 }\n', ["[mesh] options", "empty"]),
    "mesh opacity": ('[mesh]\nopacity = 0\n', ["[mesh] opacity", "[0.00392157, 1]"]),
    "mesh opacity tiny": ('[mesh]\nopacity = 1e-300\n', ["[mesh] opacity", "visible in 8 bits"]),
    "mesh cmap": ('[mesh]\ncmap = "nocmap"\n', ["[mesh] cmap", "not a colormap"]),
    "mesh scalars": ('[mesh]\nscalars = "temperature"\n', ["[mesh] scalars", "has no array 'temperature'"]),
    "mesh path type": ("[mesh]\npath = 3\n", ["[mesh] path", "must be the name of a mesh file"]),
    "mesh path unknown format": ('[mesh]\npath = "bad.toml"\n', ["[mesh] path", "no reader for '.toml'"]),
    "mesh file options": ('[mesh]\npath = "bad.toml"\noptions = { a = 1 }\n', ["[mesh] options",
                                                                                "a mesh file takes none"]),
}


@pytest.mark.parametrize("name", BAD)
def test_bad_files(name, tmp_path, capsys):
    text, expected = BAD[name]
    path = tmp_path / "bad.toml"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    code, out, err = _run(["render", path, "-o", tmp_path / "x.png"], capsys)
    assert code == 2, (name, err)
    assert err.startswith(f"lightmodel: {path}"), err
    assert err.count("\n") == 1 and "Traceback" not in err and len(err) <= 301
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


def test_grey_numbers_are_colours_for_pyvista_keys_too(tmp_path, capsys):
    require_gl()
    path = _write(tmp_path, """
        window_size = [32, 24]
        background = 0
        [mesh]
        color = 1
    """)
    scene = cli.load_scene(path)
    assert scene["background"] == [0, 0, 0] and scene["mesh_kwargs"]["color"] == [1, 1, 1]
    code, _, err = _run(["render", path, tmp_path / "g.png"], capsys)
    assert code == 0, err


def test_output_positional_or_option(tmp_path, capsys):
    path = _write(tmp_path, "window_size = [32, 24]\n")
    code, _, err = _run(["render", path, tmp_path / "a.png", "-o", tmp_path / "b.png"], capsys)
    assert code == 2 and "not both" in err and err.count("\n") == 1
    code, _, err = _run(["render", path], capsys)
    assert code == 2 and "no output file" in err


@pytest.mark.parametrize("option, values", [("--shading", SHADINGS), ("--backend", BACKENDS),
                                            ("--color-space", COLOR_SPACES)])
def test_cli_options_accept_every_value_of_lm_apply(option, values, tmp_path, capsys, monkeypatch):
    seen = []

    def render_scene(scene, out, notes=None):
        seen.append(dict(scene["apply"]))
        return np.zeros((24, 32, 3), np.uint8)

    monkeypatch.setattr(cli, "render_scene", render_scene)
    monkeypatch.setattr(cli, "require_opengl", lambda: None)
    path = _write(tmp_path, "window_size = [32, 24]\n")
    for value in values:
        code, _, err = _run(["render", path, tmp_path / "x.png", option, value, "--tolerance", "3"], capsys)
        assert code == 0, err
        assert seen[-1] == {option[2:].replace("-", "_"): value, "tolerance": 3.0}
    code, _, err = _run(["render", path, tmp_path / "x.png", option, "nonsense"], capsys)
    assert code == 2 and err.count("\n") == 1 and "invalid choice" in err
    code, _, err = _run(["render", path, tmp_path / "x.png", "--tolerance", "nan"], capsys)
    assert code == 2 and "--tolerance" in err


def test_render_help_names_the_limits(capsys):
    code, out, _ = _run(["render", "--help"], capsys)
    assert code == 0
    for words in (str(_VERTICES), str(_RESOLUTION), str(_SIDE), str(_PIXELS), f"{_MAX_LIGHTS} [[lights]]", "mesh file seconds", "color_space",
                  "tolerance", "Exit status"):
        assert words in out, words


@pytest.mark.parametrize("shading", SHADINGS)
def test_every_shading_renders_from_a_scene_file(shading, tmp_path, capsys):
    require_gl()
    path = _write(tmp_path, f"""
        shading = "{shading}"
        window_size = [48, 36]
        [material]
        diffuse = "tab:blue"
        [[lights]]
        type = "point"
        position = [2, 2, 3]
    """)
    code, _, err = _run(["render", path, tmp_path / "s.png"], capsys)
    assert code == 0, err
    from PIL import Image

    img = np.asarray(Image.open(tmp_path / "s.png"))
    assert np.ptp(img[..., :3]) > 30


def test_mesh_file_that_crashes_vtk_ends_in_one_line(tmp_path, capsys):
    """Faces of zero points segfault VTK's filters in-process; read in the child, they are one line."""
    (tmp_path / "zero.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                                       "end_header\n0 0 0\n1 0 0\n0 1 0\n0\n0\n")
    path = _write(tmp_path, '[mesh]\npath = "zero.ply"\n')
    code, _, err = _run(["render", path, tmp_path / "z.png"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "line 2: [mesh] path: cannot read 'zero.ply': the mesh has 2 faces with fewer than 3 points" in err


def test_output_must_be_a_writable_image_file(tmp_path, capsys):
    path = _write(tmp_path, "window_size = [32, 24]\n")
    for out, words in ((tmp_path, "is a folder"), (tmp_path / "x.txt", "must end in .png")):
        code, _, err = _run(["render", path, out], capsys)
        assert code == 2 and words in err and err.count("\n") == 1, err


def test_a_backend_that_cannot_draw_the_scene_is_one_line(tmp_path, capsys):
    require_gl()
    # (per-fragment Phong on a mesh without normals no longer fails on the shader backend: the normals
    # are computed on a copy; the NumPy backend's refusal of per-fragment lighting is the case here)
    path = _write(tmp_path, """
        shading = "phong"
        backend = "numpy"
        window_size = [32, 24]
        [mesh]
        example = "airplane"
    """)
    code, _, err = _run(["render", path, tmp_path / "a.png"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "line 1: shading:" in err and "NumPy backend does not do" in err


@pytest.mark.parametrize("ring", [5000, 1000000])
def test_a_camera_inside_the_mesh_that_sees_nothing_is_refused(ring, tmp_path, capsys):
    """The bounding box is in view, no fragment is drawn: no blank image, one line naming [camera]."""
    require_gl()
    path = _write(tmp_path, f"""
        window_size = [64, 48]
        shading = "gouraud"
        backend = "numpy"
        [mesh]
        example = "torus"
        options = {{ ringradius = {ring} }}
        [camera]
        position = [0, -3, 1]
        focal_point = [0, 0, 0]
        view_up = [0, 0, 1]
    """)
    code, _, err = _run(["render", path, tmp_path / "t.png"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "[camera]: nothing of the mesh is in the camera's view" in err
    assert not (tmp_path / "t.png").exists()


def test_a_mesh_lit_to_the_background_colour_is_an_image(tmp_path, capsys):
    """White on white is drawn (depth is written): an image, exit 0."""
    require_gl()
    path = _write(tmp_path, """
        window_size = [64, 48]
        background = "white"
        [material]
        ambient = 1.0
        [[lights]]
        type = "ambient"
    """)
    code, _, err = _run(["render", path, tmp_path / "w.png"], capsys)
    assert code == 0, err
    from PIL import Image

    assert np.all(np.asarray(Image.open(tmp_path / "w.png"))[..., :3] == 255)
    assert err == f"lightmodel: note: {tmp_path / 'w.png'}: the image is one colour, #ffffff: every value saturates " \
                  "(lower the lights' intensity or the material's ambient, diffuse and specular)\n"


@pytest.mark.parametrize("lights, cause", [
    ('[[lights]]\ntype = "ambient"\n', "no light is switched on besides ambient light"),
    ('[[lights]]\ntype = "directional"\ndirection = [0, 0, 1]\n',  # from behind the camera's view of the mesh
     "no light reaches the surfaces the camera sees"),
])
def test_a_mesh_no_light_reaches_is_an_image_and_a_note(lights, cause, tmp_path, capsys):
    require_gl()
    path = _write(tmp_path, """
        window_size = [64, 48]
        [material]
        ambient = 0.0
        [camera]
        position = [0, 0, 5]
        focal_point = [0, 0, 0]
        view_up = [0, 1, 0]
    """ + lights)
    code, out, err = _run(["render", path, tmp_path / "d.png"], capsys)
    assert code == 0 and out == f"lightmodel: wrote {tmp_path / 'd.png'} (64×48)\n"
    assert err.count("\n") == 1 and err.startswith(f"lightmodel: note: {tmp_path / 'd.png'}: the mesh is one colour, "
                                                   "#000000: ") and cause in err, err


def test_render_names_the_file_it_wrote_unless_quiet(tmp_path, capsys):
    require_gl()
    code, out, err = _run(["render", "--example", "sphere_point", tmp_path / "a.png", "--window-size", "48", "36"],
                          capsys)
    assert code == 0 and out == f"lightmodel: wrote {tmp_path / 'a.png'} (48×36)\n" and err == ""
    code, out, err = _run(["render", "--example", "ant", "-o", tmp_path / "b.png", "-q", "--window-size", "48", "36"],
                          capsys)
    assert code == 0 and out == "" and err == "" and (tmp_path / "b.png").stat().st_size > 0


def test_render_example_names_are_listed_and_checked(tmp_path, capsys):
    from lightmodel.scenefile import EXAMPLES, bundled_scenes

    code, out, _ = _run(["render", "--help"], capsys)
    listing = " ".join(out[out.index("Examples (--example NAME)"):].split())
    assert code == 0 and all(f"{name}," in listing or f"{name} " in listing or f"{name};" in listing
                             for name in [*bundled_scenes(), *EXAMPLES])
    assert sorted(bundled_scenes()) == sorted(p.stem for p in SCENES.glob("*.toml"))  # every scenes/*.toml
    assert not set(bundled_scenes()) & set(EXAMPLES)  # a name means one thing
    code, _, err = _run(["render", "--example", "teapot", tmp_path / "t.png"], capsys)
    assert code == 2 and err.startswith("lightmodel: --example: unknown example 'teapot' (bundled scenes: ")
    code, _, err = _run(["render", tmp_path / "s.toml", "--example", "ant", tmp_path / "t.png"], capsys)
    assert code == 2 and "unrecognized arguments" in err and err.count("\n") == 1
    code, _, err = _run(["render", tmp_path / "s.toml", "--example", "ant", "-o", tmp_path / "t.png"], capsys)
    assert code == 2 and "not both" in err


def test_matplotlib_cache_notice_stays_off_stderr(tmp_path):
    """HOME not usable (here: a file): matplotlib warns that it made a temporary cache; render says nothing."""
    require_gl()
    home = tmp_path / "home"
    home.write_text("not a folder")
    env = {k: v for k, v in os.environ.items() if k not in ("MPLCONFIGDIR", "XDG_CONFIG_HOME", "XDG_CACHE_HOME")}
    proc = subprocess.run([sys.executable, "-m", "lightmodel.cli", "render", "--example", "cube", "-q",
                           "--window-size", "32", "24", str(tmp_path / "c.png")], capture_output=True, text=True,
                          timeout=300, env=env | {"HOME": str(home)}, cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == "" and proc.stdout == "", proc.stderr


def test_the_command_line_loads_neither_vtk_nor_pyvista_for_help():
    script = textwrap.dedent("""
        import sys
        import lightmodel as lm
        from lightmodel import cli
        for argv in (["--help"], ["render", "--help"], ["bench", "--help"]):
            try:
                cli.main(argv)
            except SystemExit:
                pass
        print(sorted(m for m in sys.modules if m.split(".")[0] in ("vtk", "vtkmodules", "pyvista")))
        print(set(lm.__all__) <= set(dir(lm)), lm.Material.__name__, "lightmodel.lighting" in sys.modules)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-2:] == ["[]", "True Material True"]  # loaded on first use of a name


def test_the_api_stays_silent_about_a_one_colour_image(tmp_path):
    """render_scene warns nothing (scripts may turn warnings into errors); notes come only when asked for."""
    require_gl()
    import warnings

    path = _write(tmp_path, 'window_size = [32, 24]\n[material]\nambient = 1.0\n[[lights]]\ntype = "ambient"\n')
    scene = cli.load_scene(path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        cli.render_scene(scene, tmp_path / "a.png")
        notes: list[str] = []
        cli.render_scene(scene, tmp_path / "b.png", notes=notes)
    assert notes == ["the image is one colour, #ffffff: every value saturates (lower the lights' intensity or the "
                     "material's ambient, diffuse and specular)"]
