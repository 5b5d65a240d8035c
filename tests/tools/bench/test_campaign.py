"""lightmodel.tools.bench.campaign: a tiny ``lightmodel bench`` run into a temporary folder, its files and
columns (no timing assertions); the command writes under the current folder."""

from __future__ import annotations

import csv
import json

import pytest

from lightmodel.tools import bench
from lightmodel.tools.bench import cli
from tests.support.render import require_gl


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    require_gl()
    out = tmp_path_factory.mktemp("bench")
    res = bench.run(out, sizes=(100, 600), shininess=(10, 1000), scenes=("sphere",), window=(48, 48), rounds=1,
                        examples=1, log=lambda *_: None)
    return out, res


def test_files_and_columns(tiny):
    out, res = tiny
    for name in ("results.csv", "results.json", "pareto.png"):
        assert (out / name).is_file() and (out / name).stat().st_size > 0
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == bench.COLUMNS
    for col in ("scene", "shading", "backend", "vertices", "shininess", "ms_per_frame", "peak_mb", "de_mean",
                "de_p95", "de_max"):
        assert col in rows[0]
    pairs = {(r["shading"], r["backend"]) for r in rows}
    assert pairs == set(bench.CONTENDERS)
    # VTK only where it does not clamp the power; 2 sizes x 2 shininess x 6 lightmodel pairs + 2 VTK rows
    assert len(rows) == 2 * 2 * 6 + 2
    assert all(float(r["shininess"]) <= bench.VTK_MAX_POWER for r in rows if r["backend"] == "vtk")
    assert all(r["reference"] == "analytic" for r in rows)
    assert all(float(r["de_max"]) >= float(r["de_p95"]) >= 0 for r in rows)
    assert sum(r["auto"] == "True" for r in rows) == 4  # one automatic choice per (size, shininess)


def test_json_copy_and_sweep_counts(tiny):
    out, _ = tiny
    data = json.loads((out / "results.json").read_text())
    assert data["columns"] == bench.COLUMNS
    assert len(data["rows"]) == 26
    sweeps = {k: v for k, v in data["extremes"].items() if isinstance(v, dict) and "tried" in v}
    assert sweeps and all(v["tried"] >= 1 and 0 <= v["failed"] <= v["tried"] for v in sweeps.values())
    assert "sphere" in data["shape"] and "points" in data["auto"]


def test_cli_help(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "--quick" in out and "./build/bench" in out


def test_default_output_is_under_the_current_folder(tmp_path, monkeypatch):
    require_gl()
    monkeypatch.chdir(tmp_path)
    assert cli.main(["--sizes", "100", "--shininess", "10", "--scenes", "sphere", "--window", "32", "32",
                     "--rounds", "1", "--examples", "0"]) == 0
    assert sorted(p.name for p in (tmp_path / "build" / "bench").iterdir()) == ["pareto.png", "results.csv",
                                                                                "results.json"]
