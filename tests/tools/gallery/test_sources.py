"""lightmodel.tools.gallery.sources: bundled scenes found as package data, scripts run without writing
bytecode, names chosen on the command line."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

import pytest

from lightmodel.tools.gallery import sources


def test_bundled_scenes_are_the_package_data():
    found = sources.bundled_scenes()
    root = files(sources.SCENES_PACKAGE)
    assert found and all(p.parent == Path(str(root)) for p in found)
    assert [p.name for p in found] == sorted(p.name for p in Path(str(root)).glob("[!_]*.py"))
    assert all(sources.doc_parts(sources.docstring_of(p))[0] for p in found)  # each has a title


def test_script_loads_without_writing_beside_it(tmp_path):
    s = tmp_path / "01_x.py"
    s.write_text('"""Title. here\n\nWhat it shows."""\n\n\ndef build(scene):\n    scene.note("hi")\n')
    src = sources.load_source(s)
    assert (src.name, src.title, src.description) == ("01_x", "Title. here", "What it shows.")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["01_x.py"]


def test_script_without_build_is_refused_by_name(tmp_path):
    s = tmp_path / "02_y.py"
    s.write_text('"""No build"""\n')
    with pytest.raises(AttributeError, match="02_y.py defines no build"):
        sources.load_source(s)


def test_names_of_other_files_keep_their_kind():
    assert sources.source_name(Path("a/my.toml")) == "my-toml"
    assert sources.source_name(Path("a/mesh.VTP")) == "mesh-vtp"
    assert sources.source_name(Path("a/01_s.py")) == "01_s"


def test_select_by_part_of_a_name_without_repeats():
    lib = [Path("01_gouraud.py"), Path("02_frog.py"), Path("03_frogs.py")]
    assert sources.select(lib, ["02_frog", "frog,01"]) == [Path("02_frog.py"), Path("03_frogs.py"), Path("01_gouraud.py")]
    with pytest.raises(sources.SourceError, match="01_gouraud, 02_frog, 03_frogs"):
        sources.select(lib, ["nothing"])
