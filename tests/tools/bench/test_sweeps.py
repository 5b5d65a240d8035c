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
