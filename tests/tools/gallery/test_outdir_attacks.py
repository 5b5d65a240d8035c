"""``--out`` as another user of the machine would plant it: a link where the user's folder is expected.

Another user can make ``/tmp/gallery`` a symbolic link to a folder of the
victim's before the victim runs ``lightmodel gallery --out /tmp/gallery
--force``; resolving the link would empty that folder. No scene runs here.
"""

from __future__ import annotations

from lightmodel.tools import gallery as g
from lightmodel.tools.gallery import outdir


def _project(tmp_path):
    project = tmp_path / "victim_project"
    project.mkdir()
    (project / "thesis.tex").write_text("precious")
    return project


def test_out_that_is_a_link_is_refused_even_with_force(tmp_path, capsys):
    project = _project(tmp_path)
    planted = tmp_path / "shared" / "gallery"
    planted.parent.mkdir()
    planted.symlink_to(project)
    for force in ([], ["--force"]):
        rc = g.main(["--out", str(planted), *force])
        err = capsys.readouterr().err
        assert rc == 2 and err.count("\n") == 1, err
        assert "--out" in err and "symbolic link" in err and str(project) in err, err
        assert sorted(p.name for p in project.iterdir()) == ["thesis.tex"]  # no marker, nothing removed
        assert (project / "thesis.tex").read_text() == "precious"


def test_out_that_is_a_link_to_a_marked_folder_is_refused(tmp_path):
    """Even a link to a real gallery folder: the gallery writes only where it was told, not where a link says."""
    real = outdir.prepare(tmp_path / "real", force=False)
    link = tmp_path / "link"
    link.symlink_to(real)
    try:
        outdir.prepare(link, force=True)
    except outdir.OutputFolderError as exc:
        assert "symbolic link" in str(exc)
    else:
        raise AssertionError("a linked --out was accepted")
    assert sorted(p.name for p in real.iterdir()) == [outdir.MARKER]


def test_a_marker_planted_in_a_folder_does_not_make_it_removable(tmp_path):
    """A marker alone lets the gallery write its own names there; it removes nothing it did not write."""
    folder = _project(tmp_path)
    (folder / outdir.MARKER).write_text("This folder was made by `lightmodel gallery`; planted\n")
    (folder / "scenes" / "x").mkdir(parents=True)
    (folder / "scenes" / "x" / "notes.txt").write_text("keep")
    root = outdir.prepare(folder, force=False)
    assert outdir.remove_files(root, "scenes/x", ["result.json", "../thesis.tex", "notes.txt/.."]) == []
    assert (folder / "thesis.tex").read_text() == "precious" and (folder / "scenes/x/notes.txt").exists()


def test_hard_links_inside_are_replaced_or_unlinked_never_written(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("victim")
    root = outdir.prepare(tmp_path / "out", force=False)
    (root / "scenes" / "x").mkdir(parents=True)
    (root / "scenes" / "x" / "result.json").hardlink_to(victim)
    (root / "scenes" / "x" / "b.png").hardlink_to(victim)
    outdir.write_text(root, "scenes/x/result.json", "{}")
    assert outdir.remove_files(root, "scenes/x", ["b.png"]) == ["b.png"]
    assert victim.read_text() == "victim" and victim.stat().st_nlink == 1
    assert (root / "scenes" / "x" / "result.json").read_text() == "{}"


def test_the_output_folder_swapped_for_a_link_during_a_run_is_refused(tmp_path):
    root = outdir.prepare(tmp_path / "out", force=False)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    root.rename(tmp_path / "moved")
    root.symlink_to(elsewhere)
    for attempt in (lambda: outdir.write_text(root, "scenes/x/result.json", "{}"),
                    lambda: outdir.read_text(root, outdir.MARKER)):
        try:
            attempt()
        except outdir.OutputFolderError as exc:
            assert "symbolic link" in str(exc) and str(root) in str(exc)
        else:
            raise AssertionError("wrote or read through a swapped output folder")
    assert list(elsewhere.iterdir()) == []


def test_an_out_of_another_user_is_refused(tmp_path, monkeypatch, capsys):
    """``/tmp/g`` made (empty) by another user first: they could rewrite the page the gallery leaves there."""
    theirs = tmp_path / "g"
    theirs.mkdir()
    monkeypatch.setattr(outdir.os, "getuid", lambda: theirs.stat().st_uid + 1)  # as seen by someone else
    rc = g.main(["--out", str(theirs)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "--out" in err and "another user" in err, err
    assert list(theirs.iterdir()) == []
