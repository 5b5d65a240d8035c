"""The property sweeps ``lightmodel bench`` ends with, counted case by case.

Defines
-------
extremes_sweep
    Run the sweeps of the model at the extremes and of the backends against
    each other (the oracles of :mod:`lightmodel.tools.bench.oracles`) with
    hypothesis, counting the cases tried and failed.
require_hypothesis
    Raise :class:`MissingExtra`, naming the extra to install, when
    hypothesis is not importable.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from .oracles import check_render_agreement, check_shade_extremes, needle, on_cutoff, strategies

__all__ = ["extremes_sweep", "require_hypothesis", "MissingExtra"]


#: The module the sweeps need (``require_hypothesis`` imports it by this name).
HYPOTHESIS = "hypothesis"


class MissingExtra(RuntimeError):
    """A part of a tool needs an optional dependency that is not installed; the message names the extra."""


def require_hypothesis() -> None:
    """Raise :class:`MissingExtra` unless hypothesis can be imported."""
    try:
        importlib.import_module(HYPOTHESIS)
    except ImportError:
        raise MissingExtra("the property sweeps of lightmodel bench need hypothesis, in the 'bench' extra: "
                           "pip install 'lightmodel[bench]' (or run with --examples 0 to measure the grid only)"
                           ) from None


def extremes_sweep(examples: int = 25, render_examples: int | None = None,
                   log: Callable[[str], object] = print) -> dict[str, Any]:
    """Run the property sweeps with hypothesis and count cases: ``{name: {"tried", "failed", "first_failure"}}``.

    Every example is run to the end (a failing one is counted, not raised),
    so ``tried`` is the number of cases hypothesis generated.
    """
    require_hypothesis()
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    from ...scene import AmbientLight, DirectionalLight, Material, PointLight

    strat = strategies()
    render_examples = max(1, examples // 3) if render_examples is None else render_examples
    results: dict[str, Any] = {}

    def record(name: str, problems: list[str], case: dict[str, Any]) -> None:
        r = results.setdefault(name, {"tried": 0, "failed": 0, "first_failure": None})
        r["tried"] += 1
        if problems:
            r["failed"] += 1
            if r["first_failure"] is None:
                r["first_failure"] = {"case": repr(case), "problems": problems}

    cfg = settings(max_examples=examples, deadline=None, database=None, derandomize=True,
                   suppress_health_check=list(HealthCheck))

    @cfg
    @given(ns=strat["ns"], coord=st.sampled_from([0.0, 1.0, 1e4, 1e8, -1e8]), scale=st.sampled_from([1e-8, 1e-3, 1.0]),
           grazing=st.floats(-1e-3, 1e-3), seed=st.integers(0, 2**31 - 1))
    def shade_sweep(ns: float, coord: float, scale: float, grazing: float, seed: int) -> None:
        rng = np.random.default_rng(seed)
        n = 64
        base = np.array([coord, -coord / 2, coord / 3])
        P = base + scale * rng.normal(size=(n, 3))
        N = rng.normal(size=(n, 3))
        N[:4] = 0.0  # zero normals
        N[4:8] *= 1e-30  # tiny (degenerate) normals
        N[8:12] *= 1e30
        light_dir = np.array([0.0, 0.0, -1.0])
        N[12:20] = np.array([1.0, 0.0, grazing])  # grazing: N·L = -grazing
        lights = [AmbientLight(0.3), DirectionalLight(tuple(light_dir), intensity=0.7),
                  PointLight(tuple(P[20]), intensity=0.5),  # a light on the surface point 20
                  PointLight(tuple(base + scale * np.array([2.0, 3.0, 4.0])), intensity=0.5)]
        eye = P[21].copy()  # the eye on the surface point 21
        m = Material(ambient=0.2, diffuse=0.7, specular=0.8, shininess=ns)
        case = dict(ns=ns, coord=coord, scale=scale, grazing=grazing, seed=seed)
        record("shade: finite, in [0,1], float32 ~ float64", check_shade_extremes(P, N, m, lights, eye=eye), case)
        record("shade (viewer at infinity)", check_shade_extremes(P, N, m, lights, view_direction=(0.0, 0.3, -1.0)),
               case)

    rcfg = settings(max_examples=render_examples, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))

    @rcfg
    @given(case=strat["case"])
    def render_sweep(case: dict[str, Any]) -> None:
        if on_cutoff(case):
            results.setdefault("skipped (on the specular cut-off, see on_cutoff)", {"cases": 0})["cases"] += 1
            return
        for mode in ("gouraud", "phong"):
            if mode == "phong" and needle(case):
                results.setdefault("skipped phong (collapsed to a line, see needle)", {"cases": 0})["cases"] += 1
                continue
            problems, _ = check_render_agreement(case, mode)
            record(f"shader {mode} vs NumPy {'per-point' if mode == 'gouraud' else 'render_reference'}",
                   problems, case)

    t0 = time.perf_counter()
    shade_sweep()
    render_sweep()
    for name, r in results.items():
        if "cases" in r:
            log(f"  {name}: {r['cases']} cases")
        else:
            log(f"  {name}: {r['tried']} cases tried, {r['failed']} failed"
                + (f"; first: {r['first_failure']['problems'][0]}" if r["failed"] else ""))
    results["seconds"] = round(time.perf_counter() - t0, 1)
    return results
