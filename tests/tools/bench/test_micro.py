"""lightmodel.tools.bench.micro: the micro-benchmarks behind ``lightmodel bench NAME``, and where
``python -m lightmodel.bench`` went."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import lightmodel as lm
from lightmodel.tools.bench import cli, micro
from lightmodel.tools.bench.names import MICRO


def test_a_micro_benchmark_name_runs_that_benchmark(monkeypatch):
    seen = []

    def spy(**kwargs):
        seen.append(kwargs)
        return 7  # an exit status of its own, handed back unchanged

    monkeypatch.setattr(micro, "bench_compile", spy)
    assert cli.main(["compile", "--quick"]) == 7
    assert seen == [{"counts": (1, 100, 500), "repeats": 1}]


def test_a_micro_benchmark_has_its_own_help(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["shade", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: lightmodel bench ") and "{" + ",".join(MICRO) + "}" in out


def test_the_grid_help_names_the_micro_benchmarks(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    assert ",".join(MICRO) in "".join(capsys.readouterr().out.split())  # argparse wraps the line anywhere


def test_the_transcription_is_the_model_it_is_measured_against():
    """The baseline computes what lm.shade computes (float64: to rounding), on the benchmark's own scene."""
    points, normals, material, lights, eye = micro._scene(500, 4, np.float64)
    expected = lm.shade(points, normals, material, lights, eye=eye)
    assert np.abs(micro.transcription(points, normals, material, lights, eye) - expected).max() < 1e-12


def test_shade_benchmark_prints_its_table(capsys):
    micro.bench_shade(2000, repeats=1, memory_sizes=(2000,), threads=(1,))
    out = capsys.readouterr().out
    rows = [ln.split() for ln in out.splitlines() if ln.split()[:1] == ["1"]]
    assert [(r[1], r[2]) for r in rows] == [("float32", "1"), ("float32", "4"), ("float64", "1"), ("float64", "4")]
    assert all(float(r[3]) > 0 for r in rows)  # transcription points/s
    assert "n = 2e+03: peak" in out


@pytest.mark.parametrize("argv", [["shade"], ["compile", "--quick"], []])
def test_python_m_lightmodel_bench_says_where_it_went(argv, tmp_path):
    res = subprocess.run([sys.executable, "-m", "lightmodel.bench", *argv], capture_output=True, text=True,
                         cwd=tmp_path, timeout=120)
    assert res.returncode == 2 and res.stdout == ""
    lines = res.stderr.splitlines()
    assert len(lines) == 1 and f"lightmodel bench {(argv or ['shade'])[0]}" in lines[0]
    assert list(tmp_path.iterdir()) == []  # nothing written


@pytest.mark.parametrize("argv, words", [
    (["dask-disk", "-n", "5"], "dask-disk writes blocks of 1e6 points: -n must be at least 1e6, got 5"),
    (["shade", "-n", "nan"], "-n must be a number of points, at least 1, got nan"),
    (["shade", "-n", "0"], "-n must be a number of points, at least 1, got 0"),
])
def test_a_bad_point_count_is_one_line_before_anything_runs(argv, words, capsys):
    with pytest.raises(SystemExit) as e:
        micro.main(argv)
    err = capsys.readouterr().err
    assert e.value.code == 2 and words in err and len(err.strip().splitlines()) == 1


def test_dask_disk_takes_the_count_it_is_given(monkeypatch):
    seen = []
    monkeypatch.setattr(micro, "bench_dask_disk", lambda n, folder, keep: seen.append((n, folder, keep)) or 0)
    assert micro.main(["dask-disk", "-n", "1e6"]) == 0 and micro.main(["dask-disk"]) == 0
    assert seen == [(1_000_000, None, False), (100_000_000, None, False)]


def test_an_unknown_benchmark_name_lists_the_names(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["shde"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and len(err.strip().splitlines()) == 1
    assert "no benchmark named 'shde': a NAME is one of " + ", ".join(MICRO) in err
