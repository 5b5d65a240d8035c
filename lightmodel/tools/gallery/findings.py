"""Statements the benchmark's measured tables support, worded from the numbers.

The Trade-offs page states only what these functions derive from
``results.json`` (written by ``lightmodel bench``): each sentence carries its
count or its figures, and says "at every", "at none of" or "at k of n" as
the measurements have it. No sentence is fixed text.

Defines
-------
bench_findings
    The sentences, per scene, from the ``shape`` and ``auto`` summaries.
share
    "every one of the n", "none of the n" or "k of the n".

Examples
--------
>>> share(3, 3, "sizes")
'at every one of the 3 sizes'
>>> share(1, 4, "sizes")
'at 1 of the 4 sizes'
>>> shape = {"gouraud_error_falls_with_tessellation": "2/2 shininess values",
...          "gouraud_error_rises_with_shininess": "0/3 sizes",
...          "phong_error_at_most_gouraud": "6/6 (size, shininess) points",
...          "phong_over_gouraud_frame_time_median": 1.04, "vertices": [100, 2000, 40000],
...          "de_max_by_shading_and_shininess": {"gouraud": {"ns=10": [3.1, 1.2, 0.9], "ns=1000": [9.0, 4.0, 1.1]},
...                                              "phong": {"ns=10": [1.0, 0.9, 0.9], "ns=1000": [1.1, 0.9, 0.8]}}}
>>> for s in bench_findings({"shape": {"sphere": shape}}):
...     print(s)
sphere: Gouraud's worst-pixel error (ΔE00 max) fell from the coarsest to the finest mesh at every one of the 2 shininess values (ns=10: 3.1 → 0.9; ns=1000: 9 → 1.1, over 100 to 40000 vertices).
sphere: Gouraud's worst-pixel error rose from the lowest to the highest shininess at none of the 3 sizes.
sphere: Phong's worst-pixel error was at most Gouraud's (+0.05) at every one of the 6 (size, shininess) points.
sphere: across shininess, Phong's worst-pixel error at one mesh size varied by at most 0.1 ΔE00.
sphere: a Phong frame took 1.04× a Gouraud frame (median over the measured points).
"""

from __future__ import annotations

from typing import Any

__all__ = ["bench_findings", "share"]


def share(k: int, n: int, what: str) -> str:
    """How many of ``n`` cases a statement held at, in words."""
    if n and k == n:
        return f"at every one of the {n} {what}"
    if k == 0:
        return f"at none of the {n} {what}"
    return f"at {k} of the {n} {what}"


def _count(text: str) -> tuple[int, int, str]:
    """``"3/4 sizes"`` → ``(3, 4, "sizes")``."""
    frac, _, what = str(text).partition(" ")
    k, _, n = frac.partition("/")
    return int(k), int(n), what


def _g(x: float) -> str:
    return f"{x:.3g}"


def _scene_findings(scene: str, shape: dict[str, Any]) -> list[str]:
    out = []
    table = shape.get("de_max_by_shading_and_shininess", {})
    sizes = shape.get("vertices", [])
    k, n, what = _count(shape["gouraud_error_falls_with_tessellation"])
    detail = ""
    gouraud = table.get("gouraud", {})
    if gouraud and sizes:
        ends = []
        for ns, values in gouraud.items():
            finite = [v for v in values if v == v]  # NaN where a size was not measured at this shininess
            if len(finite) >= 2:
                ends.append(f"{ns}: {_g(finite[0])} → {_g(finite[-1])}")
        if ends:
            detail = f" ({'; '.join(ends)}, over {sizes[0]} to {sizes[-1]} vertices)"
    out.append(f"{scene}: Gouraud's worst-pixel error (ΔE00 max) fell from the coarsest to the finest mesh "
               f"{share(k, n, what)}{detail}.")
    k, n, what = _count(shape["gouraud_error_rises_with_shininess"])
    out.append(f"{scene}: Gouraud's worst-pixel error rose from the lowest to the highest shininess {share(k, n, what)}.")
    k, n, what = _count(shape["phong_error_at_most_gouraud"])
    out.append(f"{scene}: Phong's worst-pixel error was at most Gouraud's (+0.05) {share(k, n, what)}.")
    phong = table.get("phong", {})
    if len(phong) >= 2 and sizes:
        spreads = []
        for i in range(len(sizes)):
            vals = [v[i] for v in phong.values() if i < len(v) and v[i] == v[i]]
            if len(vals) >= 2:
                spreads.append(max(vals) - min(vals))
        if spreads and max(spreads) == 0:
            out.append(f"{scene}: at each mesh size, Phong's worst-pixel error was the same at every shininess "
                       f"(to the table's 0.01 ΔE00).")
        elif spreads:
            out.append(f"{scene}: across shininess, Phong's worst-pixel error at one mesh size varied by at most "
                       f"{_g(max(spreads))} ΔE00.")
    ratio = shape.get("phong_over_gouraud_frame_time_median")
    if isinstance(ratio, (int, float)) and ratio == ratio:
        out.append(f"{scene}: a Phong frame took {_g(ratio)}× a Gouraud frame (median over the measured points).")
    return out


def bench_findings(results: dict[str, Any]) -> list[str]:
    """Sentences about the measured trade, each derived from ``results["shape"]`` or ``results["auto"]``."""
    out: list[str] = []
    for scene, shape in results.get("shape", {}).items():
        if shape:
            out += _scene_findings(scene, shape)
    auto = results.get("auto")
    if auto and auto.get("points"):
        n = int(auto["points"])
        tol = auto.get("tolerance_de_max")
        out.append(f"shading=\"auto\" (tolerance ΔE00 {tol:g}) chose a mode within the tolerance, or Phong, "
                   f"{share(int(auto['choice_within_tolerance_or_phong']), n, 'choices')}; a cheaper mode than its "
                   f"choice was within the tolerance {share(int(auto['a_cheaper_mode_was_within_tolerance']), n, 'choices')}.")
    return out
