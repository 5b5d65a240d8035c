"""``lightmodel render -o`` writes where it was told only: never through a link, never half a file."""

from __future__ import annotations

import os
import stat

from PIL import Image

from lightmodel import cli
from tests.support.render import require_gl

VICTIM = "the user's notes\n"
SMALL = ["--window-size", "48", "40"]


def _run(args, capsys):
    code = cli.main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def _victim(tmp_path):
    victim = tmp_path / "notes.txt"
    victim.write_text(VICTIM)
    return victim


def test_an_output_that_is_a_link_is_refused(tmp_path, capsys):
    victim = _victim(tmp_path)
    out = tmp_path / "out.png"
    out.symlink_to(victim)
    code, stdout, err = _run(["render", "--example", "sphere", out, *SMALL], capsys)
    assert code == 2 and err.count("\n") == 1 and "symbolic link" in err and "out.png" in err, err
    assert victim.read_text() == VICTIM and os.readlink(out) == str(victim)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt", "out.png"]


def test_an_output_that_is_a_named_pipe_is_refused(tmp_path, capsys):
    pipe = tmp_path / "pipe.png"
    os.mkfifo(pipe)
    code, _, err = _run(["render", "--example", "sphere", "-o", pipe, *SMALL], capsys)
    assert code == 2 and err.count("\n") == 1 and "not a regular file" in err, err
    assert stat.S_ISFIFO(os.lstat(pipe).st_mode)


def test_the_image_is_renamed_into_place(tmp_path, capsys):
    require_gl()
    out = tmp_path / "out.png"
    out.write_text("an older image")
    code, stdout, err = _run(["render", "--example", "sphere", "-o", out, *SMALL], capsys)
    assert code == 0, err
    with Image.open(out) as img:
        assert img.format == "PNG" and img.size == (48, 40)
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]  # no temporary file left
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~mask


def test_a_link_planted_while_it_renders_is_replaced_not_followed(tmp_path, capsys, monkeypatch):
    """Another user swaps ``out`` for a link after the check: the rename replaces the link itself."""
    require_gl()
    victim = _victim(tmp_path)
    out = tmp_path / "out.png"
    real = cli.render_scene

    def render_then_plant(scene, output, **kwargs):
        img = real(scene, output, **kwargs)
        out.symlink_to(victim)
        return img

    monkeypatch.setattr(cli, "render_scene", render_then_plant)
    code, _, err = _run(["render", "--example", "sphere", "-o", out, *SMALL], capsys)
    assert code == 0, err
    assert victim.read_text() == VICTIM
    assert not out.is_symlink() and Image.open(out).size == (48, 40)


def test_a_failed_render_leaves_nothing(tmp_path, capsys):
    require_gl()
    scene = tmp_path / "s.toml"
    scene.write_text('[mesh]\nexample = "sphere"\n[camera]\nposition = [0, 0, 10]\nfocal_point = [0, 0, 20]\n')
    out = tmp_path / "out.png"
    code, _, err = _run(["render", scene, "-o", out, *SMALL], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_help_says_what_happens_to_an_existing_output(capsys):
    code, out, _ = _run(["render", "--help"], capsys)
    assert code == 0 and "existing file is replaced" in " ".join(out.split()) and "symbolic link is refused" in \
        " ".join(out.split())
