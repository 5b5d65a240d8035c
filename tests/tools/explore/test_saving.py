"""Where and how "Save scene" writes: one file, whole or not at all, never through a symlink."""

from __future__ import annotations

import os

import pytest

from lightmodel.tools.explore.saving import SaveTarget, check_target


def _names(folder):
    return sorted(p.name for p in folder.iterdir())


def test_a_new_file_then_asked_then_replaced(tmp_path):
    target = SaveTarget(tmp_path / "scene.toml")
    assert target.write("one\n") == "saved" and target.path.read_text() == "one\n"
    assert target.write("two\n") == "exists" and target.path.read_text() == "one\n"
    assert target.write("two\n", replace=True) == "saved" and target.path.read_text() == "two\n"
    assert _names(tmp_path) == ["scene.toml"]  # no temporary file left


def test_force_replaces(tmp_path):
    (tmp_path / "scene.toml").write_text("old\n")
    assert SaveTarget(tmp_path / "scene.toml", force=True).write("new\n") == "saved"
    assert (tmp_path / "scene.toml").read_text() == "new\n"


def test_the_path_is_fixed_when_the_target_is_made(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    target = SaveTarget("scene.toml")
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    target.write("x\n")
    assert (tmp_path / "scene.toml").read_text() == "x\n" and _names(tmp_path / "elsewhere") == []


@pytest.mark.parametrize("dangling", [False, True])
def test_a_symlink_is_refused_not_followed(tmp_path, dangling):
    outside = tmp_path / "outside"
    outside.mkdir()
    victim = outside / "victim.txt"
    if not dangling:
        victim.write_text("keep me\n")
    (tmp_path / "out").mkdir()
    link = tmp_path / "out" / "scene.toml"
    link.symlink_to(victim)
    for force in (False, True):
        with pytest.raises(OSError, match="symlink"):
            SaveTarget(link, force=force).write("scene\n", replace=True)
    assert os.readlink(link) == str(victim)
    assert (victim.read_text() == "keep me\n") if not dangling else not victim.exists()
    assert _names(tmp_path / "out") == ["scene.toml"] and _names(outside) == ([] if dangling else ["victim.txt"])
    assert "symlink" in check_target(link)


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    (tmp_path / "scene.toml").write_text("old\n")

    def full_disk(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(OSError, match="No space"):
        SaveTarget(tmp_path / "scene.toml").write("new\n", replace=True)
    assert (tmp_path / "scene.toml").read_text() == "old\n" and _names(tmp_path) == ["scene.toml"]


def test_a_file_that_appears_meanwhile_is_not_clobbered(tmp_path, monkeypatch):
    """Between the check and the write another program makes the file: it is kept, and the page asks."""
    target = SaveTarget(tmp_path / "scene.toml")
    link = os.link

    def racing_link(src, dst, *args, **kwargs):
        (tmp_path / "scene.toml").write_text("theirs\n")
        return link(src, dst, *args, **kwargs)

    monkeypatch.setattr(os, "link", racing_link)
    assert target.write("mine\n") == "exists"
    assert (tmp_path / "scene.toml").read_text() == "theirs\n" and _names(tmp_path) == ["scene.toml"]


def test_without_hard_links_a_new_file_is_still_written_once(tmp_path, monkeypatch):
    def no_links(src, dst, *args, **kwargs):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "link", no_links)
    target = SaveTarget(tmp_path / "scene.toml")
    assert target.write("one\n") == "saved" and target.write("two\n") == "exists"
    assert (tmp_path / "scene.toml").read_text() == "one\n" and _names(tmp_path) == ["scene.toml"]


def test_the_written_file_has_the_usual_permissions(tmp_path):
    target = SaveTarget(tmp_path / "scene.toml")
    target.write("x\n")
    mask = os.umask(0)
    os.umask(mask)
    assert target.path.stat().st_mode & 0o777 == 0o666 & ~mask


@pytest.mark.parametrize("make, message", [
    (lambda p: p.mkdir(), "is a folder"),
    (lambda p: None, None),
    (lambda p: p.write_text("x"), None),
])
def test_check_target(tmp_path, make, message):
    path = tmp_path / "scene.toml"
    make(path)
    problem = check_target(path)
    assert (problem is None) if message is None else (message in problem and problem.startswith("--save: "))
    assert "no folder" in check_target(tmp_path / "missing" / "scene.toml")
