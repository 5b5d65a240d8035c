"""The soak script's cycles leave nothing behind (lightmodel.tools.bench.soak).

Every cycle kind runs a warm-up (a tenth of its cycles) and then 200 cycles, counted as the soak
script counts them (its 1000 cycles open 100 plotters: here 20, half of them never rendered). Live
VTK objects, the renderer's props (the open plotters for the plotter kind) and lightmodel's
bindings must be the same after as after the warm-up, and the traced memory less than 1 MB more.
A cycle renders real frames (a 64 x 64 window): about 30 ms of CPU (a plotter about 150 ms), so
the file takes about a minute and a half of one core; ``make test`` spreads the test files over
the cores. ``python -m lightmodel.tools.bench.soak`` runs 1000 of each.
"""

from __future__ import annotations

import pytest

from lightmodel.tools.bench import soak
from tests.support.render import require_gl

CYCLES = 200


@pytest.mark.parametrize("kind", list(soak.KINDS))
def test_a_kind_of_cycle_leaves_nothing_behind(kind):
    require_gl()
    r = soak.run(kind, CYCLES)
    assert r.cycles == (CYCLES if kind != "plotters" else CYCLES // 10)
    assert r.end.vtk_objects == r.warm.vtk_objects
    assert r.end.props == r.warm.props
    assert r.end.bindings == r.warm.bindings == 0
    assert r.end.traced_mb - r.warm.traced_mb < 1.0
    assert r.flat


def test_the_command_line_refuses_a_bad_cycle_count(capsys):
    with pytest.raises(SystemExit) as info:
        soak.main(["--cycles", "0"])
    assert info.value.code == 2
    assert "--cycles must be at least 1, got 0" in capsys.readouterr().err


def test_the_command_line_prints_one_row_per_kind(capsys, tmp_path):
    require_gl()
    results = soak.main(["--cycles", "3", "--only", "apply/remove numpy", "--json", str(tmp_path / "s.json")])
    out = capsys.readouterr().out.splitlines()
    assert [r.kind for r in results] == ["apply/remove numpy"]
    assert len(out) == 2 and out[1].startswith("apply/remove numpy") and out[1].endswith("flat")
    assert (tmp_path / "s.json").read_text().count('"kind"') == 1
