"""lightmodel.scenefile: the checks, the limits and the mesh-file reader, piece by piece."""

from __future__ import annotations

import inspect
import textwrap
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from lightmodel import scenefile as sf
from lightmodel.options import BACKENDS, COLOR_SPACES, SHADINGS
from lightmodel.scenefile import meshes

SCENES = Path(__file__).resolve().parent.parent / "scenes"


def _scene(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).lstrip())
    return p


# --------------------------------------------------------------------------- limits admit what must be admitted
def test_limits_admit_the_bundled_scenes_and_the_benchmark_sizes():
    for p in SCENES.glob("*.toml"):
        sf.load_scene(p)  # raises SceneError otherwise
    # bench_render's 1e7-vertex sphere and the largest benchmark window
    r = int(round(np.sqrt(10_000_000)))
    assert sf.example_options("sphere", {"theta_resolution": r, "phi_resolution": r + 2})
    assert sf.check_window_size([3840, 2160]) == (3840, 2160)
    assert sf.LIMITS["mesh vertices"] >= 10_000_000


@pytest.mark.parametrize("name", sorted(meshes._VERTEX_BOUNDS))
def test_vertex_bounds_bound_the_meshes_made(name, rng):
    """The bound checked before building is at least the vertex count of the mesh built."""
    keywords = sf.example_keywords(name)
    ints = [k for k, (kind, _) in keywords.items() if kind == "int"]
    module, func = sf.EXAMPLES[name]
    fn = getattr(pv, func)
    for _ in range(6):
        opts = {k: int(rng.integers(0, 7 if k == "nsub" else 60)) for k in ints}
        if name == "sphere" and rng.random() < 0.5:
            opts.update(start_phi=10.0, end_theta=200.0)
        kwargs = sf.example_options(name, opts)
        full = {k: d for k, (_, d) in keywords.items()}
        full.update(kwargs)
        made = fn(**kwargs).n_points
        assert meshes._VERTEX_BOUNDS[name](full) >= made, (name, opts, made)


@pytest.mark.parametrize("name", sorted(sf.EXAMPLES))
def test_example_keywords_follow_the_signature(name):
    """Every keyword of the example's function is settable (so a pyvista change shows up here)."""
    module, func = sf.EXAMPLES[name]
    fn = getattr(__import__(module, fromlist=[func]), func)
    params = {k for k, p in inspect.signature(fn).parameters.items() if p.kind != p.VAR_KEYWORD}
    if name == "torus":
        params |= set(inspect.signature(pv.surface_from_para).parameters) - {"parametric_function"}
    assert set(sf.example_keywords(name)) == params


# --------------------------------------------------------------------------- options pass through
@pytest.mark.parametrize("key, values", [("shading", SHADINGS), ("backend", BACKENDS),
                                         ("color_space", COLOR_SPACES)])
def test_every_option_of_lm_apply_is_accepted_and_passed_on(key, values, tmp_path):
    for value in values:
        scene = sf.load_scene(_scene(tmp_path, f'{key} = "{value}"\ntolerance = 2.5\n'))
        assert scene["apply"] == {key: value, "tolerance": 2.5}
    scene = sf.load_scene(_scene(tmp_path, "window_size = [64, 48]\n"))
    assert scene["apply"] == {}  # absent keys take lm.apply's defaults


# --------------------------------------------------------------------------- messages
def test_error_line_is_capped_whatever_the_path_and_key(tmp_path):
    long = tmp_path / ("d" * 150)
    long.mkdir()
    p = long / "s.toml"
    p.write_text(f'[material]\n"{"k" * 500}" = 1\n')
    with pytest.raises(sf.SceneError) as info:
        sf.load_scene(p)
    line = f"lightmodel: {info.value}"
    assert len(line) <= sf.MAX_MESSAGE and "\n" not in line
    assert "s.toml" in line and "[material]" in line and "unknown key" in line


def test_values_are_shown_short():
    assert sf.show(list(range(10 ** 6))) == "[0, 1, 2, 3, 4, 5, ...]"
    deep = [1]
    for _ in range(5000):
        deep = [deep]
    assert len(sf.show(deep)) < 20
    assert sf.show("a\nb\x00c") == "'a\\nb\\x00c'"
    assert sf.one_line("a\n\tb\u202e") == "a b\\u202e"


def test_camera_problems_by_hand():
    assert sf.camera_problem((0, 0, 1), (0, 0, 1))
    assert sf.camera_problem((1e10, 0, 0), (1e10 + 1e-3, 0, 0))  # relative separation 1e-13
    assert sf.camera_problem((0, 0, 5e-12), (0, 0, 0)) is None  # a tiny scene is fine
    assert sf.camera_problem((0, 0, 5), (0, 0, 0), (1e-9, 0, 1)) is not None  # 1e-9 rad off the view axis
    assert sf.camera_problem((0, 0, 5), (0, 0, 0), (1e-3, 0, 1)) is None


# --------------------------------------------------------------------------- mesh files
def _ply(tmp_path, body: str, name="m.ply"):
    p = tmp_path / name
    p.write_bytes(body.encode())
    return p


PLY_HEAD = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n" \
           "element face {faces}\nproperty list uchar int vertex_indices\nend_header\n"


def test_mesh_file_read_in_a_child_equals_pyvista(tmp_path):
    ball = pv.Sphere(theta_resolution=10, phi_resolution=8)
    for ext in (".vtp", ".ply", ".stl", ".obj", ".vtk"):
        p = tmp_path / f"ball{ext}"
        ball.save(p)
        got = sf.read_mesh_file(p)
        want = pv.read(p)
        if not isinstance(want, pv.PolyData):
            want = want.extract_surface(algorithm="dataset_surface")
        np.testing.assert_array_equal(np.asarray(got.points), np.asarray(want.points))
        assert got.n_cells == want.n_cells


@pytest.mark.parametrize("name, body, words", [
    ("zero-point faces.ply", PLY_HEAD.format(faces=2) + "0 0 0\n1 0 0\n0 1 0\n0\n0\n", "fewer than 3 points"),
    ("ids past the end.ply", PLY_HEAD.format(faces=1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n", "do not exist"),
    ("nan.ply", PLY_HEAD.format(faces=1) + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "not finite"),
    ("flat.ply", PLY_HEAD.format(faces=1) + "0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", "zero area"),
    ("garbage.stl", "\x00\x01garbage", "STL"),
    ("empty.vtp", "", ""),
])
def test_broken_mesh_files_give_one_line(tmp_path, name, body, words):
    with pytest.raises(sf.MeshFileError) as info:
        sf.read_mesh_file(_ply(tmp_path, body, name))
    msg = str(info.value)
    assert msg and "\n" not in msg and len(msg) < sf.MAX_MESSAGE and words in msg


def test_a_header_declaring_billions_is_refused_before_reading(tmp_path, capsys):
    p = _ply(tmp_path, PLY_HEAD.replace("vertex 3", "vertex 4000000000").format(faces=1) + "0 0 0\n", "big.ply")
    s = _scene(tmp_path, '[mesh]\npath = "big.ply"\n')
    with pytest.raises(sf.SceneError, match="declares 4000000000 vertices, more than the limit of 10000000"):
        sf.load_scene(s)
    assert sf.declared_vertices(p) == 4_000_000_000


def test_reader_past_its_time_is_stopped(tmp_path):
    p = tmp_path / "ball.vtp"
    pv.Sphere().save(p)
    with pytest.raises(sf.MeshFileError, match="ran past the limit of 1e-06 s"):
        sf.read_mesh_file(p, timeout=1e-6)


def test_cells_problem_accepts_every_example():
    for name in sf.EXAMPLES:
        module, func = sf.EXAMPLES[name]
        mesh = getattr(__import__(module, fromlist=[func]), func)()
        if not isinstance(mesh, pv.PolyData):
            mesh = mesh.extract_surface(algorithm="dataset_surface")
        assert sf.cells_problem(mesh) is None, name
        assert sf.mesh_problem(mesh) is None, name


# --------------------------------------------------------------------------- where mesh paths lead
def test_mesh_paths_start_from_the_scene_files_folder_and_may_leave_it(tmp_path, monkeypatch):
    """Relative to the scene file (not the current folder); ``..`` and absolute paths allowed (README, --help)."""
    (tmp_path / "meshes").mkdir()
    (tmp_path / "scenes").mkdir()
    (tmp_path / "elsewhere").mkdir()
    ball = pv.Sphere(theta_resolution=7, phi_resolution=5)
    ball.save(tmp_path / "meshes" / "ball.vtp")
    monkeypatch.chdir(tmp_path / "elsewhere")  # the current folder plays no part
    for path in ("../meshes/ball.vtp", str(tmp_path / "meshes" / "ball.vtp")):
        scene = sf.load_scene(_scene(tmp_path / "scenes", f'[mesh]\npath = "{path}"\n'))
        assert scene["mesh"].n_points == ball.n_points
    (tmp_path / "elsewhere" / "meshes").mkdir()
    ball.save(tmp_path / "elsewhere" / "meshes" / "ball.vtp")  # beside the current folder: not looked at
    with pytest.raises(sf.SceneError, match=r"line 2: \[mesh\] path: no such mesh file: '.*/meshes/ball\.vtp'"):
        sf.load_scene(_scene(tmp_path / "scenes", '[mesh]\npath = "meshes/ball.vtp"\n'))


def test_what_is_not_a_mesh_file_is_named_for_what_it_is(tmp_path):
    import os

    fifo = tmp_path / "pipe.ply"
    os.mkfifo(fifo)  # nobody writes to it: opening it to read would wait for ever
    folder = tmp_path / "folder.vtp"
    folder.mkdir()
    (tmp_path / "link.stl").symlink_to("/dev/zero")
    for path, words in ((fifo, "is a named pipe (FIFO), not a mesh file"), (folder, "is a folder, not a mesh file"),
                        (tmp_path / "link.stl", "is a device, not a mesh file"),
                        ("/dev/null", "is a device, not a mesh file"), (tmp_path / "gone.ply", "no such mesh file")):
        with pytest.raises(sf.MeshFileError) as info:
            sf.read_mesh_file(path)
        assert words in str(info.value) and str(path) in str(info.value), (path, info.value)
    s = _scene(tmp_path, '[mesh]\npath = "pipe.ply"\n')
    with pytest.raises(sf.SceneError, match=r"line 2: \[mesh\] path: '.*pipe\.ply' is a named pipe \(FIFO\)"):
        sf.load_scene(s)


def test_a_scene_file_that_is_not_a_file_is_named_without_waiting(tmp_path):
    import os

    os.mkfifo(tmp_path / "pipe.toml")  # nobody writes to it: a blocking open would wait for ever
    (tmp_path / "folder.toml").mkdir()
    for name, kind in (("pipe.toml", "a named pipe (FIFO)"), ("folder.toml", "a folder")):
        with pytest.raises(sf.SceneError) as info:
            sf.load_scene(tmp_path / name)
        assert str(info.value) == f"{tmp_path / name}: {kind}, not a scene file"
    with pytest.raises(sf.SceneError, match=r"gone\.toml: cannot read the scene file: No such file or directory"):
        sf.load_scene(tmp_path / "gone.toml")


BINARY_PLY = (b"ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
              b"property float z\nelement face 500\nproperty list uchar int vertex_indices\nend_header\n")


@pytest.mark.parametrize("body, words", [
    (BINARY_PLY + b"\x00" * 40, "cannot read 'cut.ply': "),  # the data stops after 3 of 1000 vertices
    (BINARY_PLY.replace(b"vertex 1000", b"vertex 400000000") + b"\x00" * 12,
     "'cut.ply' declares 400000000 vertices, more than the limit of 10000000 mesh vertices"),
])
def test_truncated_and_huge_ply_end_in_one_line(tmp_path, body, words):
    """The gallery's workers read mesh files through this too: neither crashes the caller."""
    p = tmp_path / "cut.ply"
    p.write_bytes(body)
    with pytest.raises(sf.MeshFileError) as info:
        sf.read_mesh_file(p)
    msg = str(info.value)
    assert msg.startswith(words) and "\n" not in msg and len(msg) < sf.MAX_MESSAGE, msg


def test_declared_vertices_reads_only_regular_files(tmp_path):
    import os

    os.mkfifo(tmp_path / "p")
    assert sf.declared_vertices(tmp_path / "p") == 0  # no wait for a writer
    assert sf.declared_vertices("/dev/zero") == 0


# --------------------------------------------------------------------------- an image that shows no lighting
def _block(background, inside, rim=None):
    img = np.full((12, 16, 3), background, np.uint8)
    drawn = np.zeros((12, 16), bool)
    drawn[2:10, 3:13] = True
    img[drawn] = rim if rim is not None else inside
    img[3:9, 4:12] = inside  # the mesh's inside; its one-pixel rim may blend with the background
    return img, drawn


def test_single_colour_notes_name_the_likely_cause():
    import lightmodel as lm

    img, drawn = _block(255, (0, 0, 0), rim=(128, 128, 128))  # a black mesh, antialiased rim, on white
    assert sf.single_colour_note(img, drawn).startswith("the mesh is one colour, #000000: no light reaches")
    note = sf.single_colour_note(img, drawn, [lm.AmbientLight()])
    assert note.endswith("no light is switched on besides ambient light (add a point, directional or spot light)")
    img, drawn = _block(0, (255, 255, 255))
    assert "every value saturates" in sf.single_colour_note(img, drawn, [lm.PointLight((0, 0, 1))])
    img, drawn = _block(0, (255, 0, 0))  # a flat red face seen head-on: one colour, and meant
    assert sf.single_colour_note(img, drawn) is None
    img, drawn = _block(0, (0, 0, 0))
    img[5, 6] = (9, 9, 9)  # one lit pixel is lighting
    assert sf.single_colour_note(img, drawn) is None
    grey = np.full((8, 8, 3), 77, np.uint8)  # the mesh drawn in the background's colour
    assert sf.single_colour_note(grey, np.ones((8, 8), bool)).endswith("the mesh is drawn in the background's colour")


# --------------------------------------------------------------------------- the material's specular model
@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_specular_model_is_passed_to_the_material(model, tmp_path):
    scene = sf.load_scene(_scene(tmp_path, f'[material]\nspecular = 0.5\nspecular_model = "{model}"\n'))
    assert scene["material"].specular_model == model
    assert sf.load_scene(_scene(tmp_path, "[material]\nspecular = 0.5\n"))["material"].specular_model == "phong"


@pytest.mark.parametrize("value, shown", [('"Blinn"', "'Blinn'"), ('"cook-torrance"', "'cook-torrance'"),
                                          ('""', "''"), ("3", "3"), ("nan", "nan"), ("true", "True"),
                                          ('["blinn"]', "['blinn']"), ("{ model = 1 }", "{'model': 1}")])
def test_a_bad_specular_model_names_the_key_the_choices_and_the_value(value, shown, tmp_path):
    p = _scene(tmp_path, f"[material]\nspecular = 0.5\nspecular_model = {value}\n")
    with pytest.raises(sf.SceneError) as info:
        sf.load_scene(p)
    assert str(info.value) == f"{p}: line 3: [material] specular_model: must be one of phong, blinn, got {shown}"


# --------------------------------------------------------------------------- hemisphere lights
def test_a_hemisphere_light_takes_every_parameter_and_the_colours_other_lights_take(tmp_path):
    import lightmodel as lm

    scene = sf.load_scene(_scene(tmp_path, """
        [[lights]]
        type = "hemisphere"
        sky = "lightskyblue"
        ground = [0.3, 0.25, 0.2]
        up = [0, 1, 0]
        intensity = 0.75
        frame = "camera"

        [[lights]]
        type = "hemisphere"
        sky = "#ff8800"
        ground = 0.5

        [[lights]]
        type = "hemisphere"
        """))
    assert scene["lights"] == (
        lm.HemisphereLight(sky="lightskyblue", ground=(0.3, 0.25, 0.2), up=(0, 1, 0), intensity=0.75, frame="camera"),
        lm.HemisphereLight(sky=(1.0, 0x88 / 255, 0.0), ground=(0.5, 0.5, 0.5)),
        lm.HemisphereLight())  # the defaults: a white sky over a black ground, up = +z, in the world


@pytest.mark.parametrize("key, value, problem", [
    ("sky", '"blurple"', "not a colour pyvista knows: 'blurple' (a name such as 'white', a hex string such as "
                         "'#ff8800', a number in [0, 1] or 3 numbers in [0, 1])"),
    ("sky", "1.5", "must be a colour value in [0, 1], got 1.5"),
    ("sky", "nan", "must be finite, got nan"),
    ("ground", "[0.1, 0.2]", "must be a colour (a name, a hex string, a number in [0, 1] or 3 numbers in [0, 1]), "
                             "got [0.1, 0.2] (array)"),
    ("ground", "[0.1, -0.2, 0.3]", "must be each colour channel in [0, 1], got -0.2"),
    ("ground", "true", "must be a colour (a name, a hex string, a number in [0, 1] or 3 numbers in [0, 1]), "
                       "got True (boolean)"),
    ("up", "[0, 0, 0]", "must not be the zero vector, got [0, 0, 0]"),
    ("up", "[0, nan, 1]", "must be finite, got [0, nan, 1]"),
    ("up", "[0, inf, 1]", "must be finite, got [0, inf, 1]"),
    ("up", '"z"', "must be a list of 3 numbers, got 'z'"),
    ("up", "[0, 1]", "must be a list of 3 numbers, got [0, 1]"),
    ("intensity", "-1", "must be a number in [0, 1e+06], got -1"),
    ("intensity", "nan", "must be finite, got nan"),
    ("intensity", '"bright"', "must be a number, got 'bright' (string)"),
    ("frame", '"screen"', "must be one of world, camera, got 'screen'"),
    ("diffuse", "0.5", "unknown key (valid: frame, ground, intensity, sky, up)"),
    ("temperature", "3000", "unknown key (valid: frame, ground, intensity, sky, up)"),
])
def test_a_bad_hemisphere_value_names_the_light_the_key_and_the_value(key, value, problem, tmp_path):
    p = _scene(tmp_path, f'[[lights]]\ntype = "ambient"\n\n[[lights]]\ntype = "hemisphere"\n{key} = {value}\n')
    with pytest.raises(sf.SceneError) as info:
        sf.load_scene(p)
    assert str(info.value) == f"{p}: line 6: [lights #2] {key}: {problem}"


def test_the_light_types_listed_include_hemisphere(tmp_path):
    p = _scene(tmp_path, '[[lights]]\ntype = "sky"\n')
    with pytest.raises(sf.SceneError, match=r"\[lights #1\] type: unknown light type 'sky' \(valid: ambient, "
                                            r"directional, headlight, hemisphere, point, spot\)"):
        sf.load_scene(p)


def test_a_tiny_up_is_a_direction_and_a_huge_one_is_past_the_limit(tmp_path):
    import lightmodel as lm

    scene = sf.load_scene(_scene(tmp_path, '[[lights]]\ntype = "hemisphere"\nsky = 0.75\nup = [1e-300, 0, 0]\n'))
    rgb = lm.shade([[0, 0, 0]], [[1, 0, 0]], lm.Material(ambient=1.0, diffuse=0.0), scene["lights"], eye=(5, 0, 0))
    assert rgb.tolist() == [[0.75, 0.75, 0.75]]  # facing up (+x): the sky
    p = _scene(tmp_path, '[[lights]]\ntype = "hemisphere"\nup = [1e300, 1e300, 0]\n')
    with pytest.raises(sf.SceneError, match=r"line 3: \[lights #1\] up: coordinates must be within ±1e\+18"):
        sf.load_scene(p)


def test_the_format_shown_in_the_help_is_a_scene_file_that_loads(tmp_path):
    """``lightmodel render --help`` shows the package's format block: pasted into a file, it loads as described."""
    import lightmodel as lm

    doc = sf.__doc__
    start = doc.index("Top-level keys come first, then tables::") + len("Top-level keys come first, then tables::")
    text = textwrap.dedent(doc[start:doc.index("Keys left out")]).strip() + "\n"
    scene = sf.load_scene(_scene(tmp_path, text))
    assert scene["material"] == lm.Material(ambient=0.1, diffuse="tab:blue", specular=0.5, shininess=40,
                                            specular_model="phong")
    assert scene["lights"] == (lm.PointLight((5, 5, 5), temperature=3200),
                               lm.HemisphereLight("lightskyblue", (0.3, 0.25, 0.2), up=(0, 0, 1)))
