"""lightmodel.tools.bench.sweeps: a sweep that cannot run is an error naming the extra, never an empty result."""

from __future__ import annotations

import pytest

from lightmodel.tools.bench import campaign, cli, sweeps


@pytest.fixture
def no_hypothesis(monkeypatch):
    monkeypatch.setattr(sweeps, "HYPOTHESIS", "hypothesis_is_not_installed")  # what the sweeps import


def test_missing_hypothesis_names_the_extra(no_hypothesis):
    with pytest.raises(sweeps.MissingExtra, match=r"hypothesis.*lightmodel\[bench\]"):
        sweeps.extremes_sweep(1)


def test_run_stops_before_measuring(no_hypothesis, tmp_path):
    with pytest.raises(sweeps.MissingExtra):
        campaign.run(tmp_path / "out", examples=1)
    assert not (tmp_path / "out").exists()  # nothing measured, nothing written


def test_command_says_so_and_exits_2(no_hypothesis, tmp_path, capsys):
    assert cli.main(["--out", str(tmp_path / "out"), "--examples", "1"]) == 2
    err = capsys.readouterr().err
    assert "pip install 'lightmodel[bench]'" in err and "--examples 0" in err



def test_quick_run_writes_its_grid_then_fails_naming_the_extra(no_hypothesis, tmp_path):
    import json

    out = tmp_path / "out"
    with pytest.raises(sweeps.MissingExtra, match=r"lightmodel\[bench\]"):
        campaign.run(out, quick=True, sizes=[400], scenes=["sphere"], shininess=[10], rounds=1, window=(64, 64),
                     examples=1, log=lambda *_: None)
    assert (out / "results.csv").read_text().count("\n") > 1  # the measured grid is kept
    extremes = json.loads((out / "results.json").read_text())["extremes"]
    assert "lightmodel[bench]" in extremes["not_run"]


def test_a_plain_install_measures_the_grid_and_says_the_sweeps_were_skipped(no_hypothesis, monkeypatch, capsys,
                                                                           tmp_path):
    from lightmodel import glcheck

    runs = []
    monkeypatch.setattr(campaign, "run", lambda out, **kw: runs.append(kw))  # what the command asks for
    monkeypatch.setattr(glcheck, "require_opengl", lambda: None)
    assert cli.main(["--quick", "--out", str(tmp_path / "q")]) == 0
    assert cli.main(["--out", str(tmp_path / "f")]) == 0
    assert [(r["quick"], r["examples"]) for r in runs] == [(True, 0), (False, 0)]
    err = capsys.readouterr().err
    assert err == 2 * (cli.SKIPPED + "\n") and "pip install 'lightmodel[bench]'" in cli.SKIPPED
    assert cli.main(["--quick", "--examples", "3", "--out", str(tmp_path / "e")]) == 2  # asked for: refused first
    assert len(runs) == 2 and "lightmodel[bench]" in capsys.readouterr().err


def test_with_hypothesis_the_sweeps_run_by_default(monkeypatch, tmp_path):
    from lightmodel import glcheck

    runs = []
    monkeypatch.setattr(campaign, "run", lambda out, **kw: runs.append(kw))
    monkeypatch.setattr(glcheck, "require_opengl", lambda: None)
    assert cli.main(["--quick", "--out", str(tmp_path / "q")]) == 0
    assert runs[0]["examples"] is None  # the grid's own count (QUICK: 8)
