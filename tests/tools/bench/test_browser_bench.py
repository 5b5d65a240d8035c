"""The browser frame-time bench's command line and summary (lightmodel.tools.bench.browser); it measures nothing here."""

from __future__ import annotations

import math

import pytest

from lightmodel.tools.bench import browser


@pytest.mark.parametrize("argv, message", [
    (["--runs", "3"], "--runs must be at least 7 (a bootstrap interval of the median needs them), got 3"),
    (["--runs", "-5"], "--runs must be at least 7 (a bootstrap interval of the median needs them), got -5"),
])
def test_bad_counts_are_one_line_and_exit_2(argv, message, capsys):
    with pytest.raises(SystemExit) as info:
        browser.main(argv)
    err = capsys.readouterr().err
    assert info.value.code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_no_cost_ratio_where_the_baseline_costs_nothing():
    """A baseline frame no dearer than the empty one has no shading cost to divide by: no inf or NaN."""
    s = browser.summarize({"vtkjs": [5.0, 5.0], "phong": [6.0, 6.0], "empty": [5.0, 5.0]})
    assert "cost_ratio" not in s["phong"] and s["phong"]["ratio"] == pytest.approx(1.2)
    assert all(math.isfinite(v) for v in s["phong"].values())
