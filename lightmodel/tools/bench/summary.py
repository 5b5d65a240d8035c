"""What the grid's rows add up to: the Pareto front, the plot and the shape checks.

Defines
-------
pareto_front
    The points no other point beats in both time and error.
plot
    ``pareto.png``: time against error, and error against tessellation.
shape_summary
    Checks of the expected shape, as counts and tables, per scene.
auto_summary
    How ``shading="auto"`` fared against the measured errors.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .grid import CONTENDERS

__all__ = ["pareto_front", "plot", "shape_summary", "auto_summary"]


def pareto_front(times: ArrayLike, errors: ArrayLike) -> list[int]:
    """Indices of the points no other point beats in both time and error, by increasing time.

    Examples
    --------
    >>> pareto_front([1, 2, 3, 4], [5, 1, 2, 0.5])
    [0, 1, 3]
    """
    t = np.asarray(times, float)
    e = np.asarray(errors, float)
    order = np.lexsort((e, t))
    front, best = [], np.inf
    for i in order:
        if np.isfinite(e[i]) and np.isfinite(t[i]) and e[i] < best:
            front.append(int(i))
            best = e[i]
    return front


def plot(rows: Sequence[dict[str, Any]], path: Path, tolerance: float) -> None:
    """pareto.png: (a) time against error with the Pareto front and the automatic choices;
    (b) error against tessellation per shading and shininess (the expected shape)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"flat": "tab:orange", "gouraud": "tab:blue", "phong": "tab:green"}
    markers = {"shader": "o", "numpy": "s", "vtk": "^"}
    fig, axes = plt.subplots(1, 2, figsize=(13, 6.0))
    ax = axes[0]
    rs = [r for r in rows if r["reference"] == "analytic"] or rows
    t = np.array([float(r["ms_per_frame"]) for r in rs])
    e = np.array([max(float(r["de_max"]), 1e-3) for r in rs])
    for (shading, backend) in CONTENDERS:
        sel = [i for i, r in enumerate(rs) if r["shading"] == shading and r["backend"] == backend]
        if sel:
            ax.scatter(t[sel], e[sel], c=colours[shading], marker=markers[backend], s=18, alpha=0.65,
                       label=f"{shading} / {backend}")
    front = pareto_front(t, e)
    ax.step(t[front], e[front], where="post", color="k", lw=1.4, zorder=5, label="Pareto front")
    ax.scatter(t[front], e[front], marker="D", facecolors="none", edgecolors="k", s=28, lw=0.9, zorder=5)
    auto = [i for i, r in enumerate(rs) if r["auto"] in (True, "True")]
    ax.scatter(t[auto], e[auto], facecolors="none", edgecolors="red", s=70, lw=1.2,
               label=f"shading='auto' (tol. ΔE {tolerance:g})")
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("ms per frame (shader, vtk) or per evaluation (numpy)")
    ax.set_ylabel("ΔE2000, max over pixels both cover, vs analytic surface")
    ax.set_title("Speed against accuracy (all scenes, sizes, shininess)")
    ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=4)  # below: hides no point
    ax.grid(True, which="both", alpha=0.25)
    ax = axes[1]
    shader = [r for r in rs if r["backend"] == "shader" and r["scene"] == rs[0]["scene"]]
    styles = {1.0: ":", 10.0: "-.", 100.0: "--", 1000.0: "-"}
    for shading in ("flat", "gouraud", "phong"):
        for ns in sorted({float(r["shininess"]) for r in shader}):
            pts = sorted((int(r["vertices"]), max(float(r["de_max"]), 1e-3)) for r in shader
                         if r["shading"] == shading and float(r["shininess"]) == ns)
            if pts:
                x, y = zip(*pts, strict=True)
                ax.plot(x, y, styles.get(ns, "-"), color=colours[shading], marker=".",
                        label=f"{shading}, ns={ns:g}")
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("vertices")
    ax.set_ylabel("ΔE2000, max")
    ax.set_title(f"Error against tessellation ({rs[0]['scene']}, shader backend)")
    ax.legend(fontsize=6.5, ncol=3)
    ax.grid(True, which="both", alpha=0.25)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# =========================================================================== summary
def shape_summary(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Checks of the expected shape, as numbers: per scene (shader backend, analytic reference)."""
    out: dict[str, Any] = {}
    shader = [r for r in rows if r["backend"] == "shader" and r["reference"] == "analytic"]
    for scene in sorted({r["scene"] for r in shader}):
        rs = [r for r in shader if r["scene"] == scene]
        sizes = sorted({r["vertices"] for r in rs})
        nss = sorted({r["shininess"] for r in rs})

        def get(shading: str, v: Any, ns: Any, key: str = "de_p95", rs: list[dict[str, Any]] = rs) -> float:
            for r in rs:
                if r["shading"] == shading and r["vertices"] == v and r["shininess"] == ns:
                    return float(r[key])
            return float("nan")

        def measured(ns: Any, sizes: list[Any] = sizes) -> list[Any]:  # sizes measured at this shininess (the largest meshes run fewer shininess values)
            return [v for v in sizes if np.isfinite(get("gouraud", v, ns))]

        g_falls = [get("gouraud", measured(ns)[-1], ns, "de_max") <= get("gouraud", measured(ns)[0], ns, "de_max")
                   for ns in nss]
        pair = [v for v in sizes if np.isfinite(get("gouraud", v, nss[-1])) and np.isfinite(get("gouraud", v, nss[0]))]
        g_rises = [get("gouraud", v, nss[-1], "de_max") >= get("gouraud", v, nss[0], "de_max") for v in pair]
        p_lower = [get("phong", v, ns, "de_max") <= get("gouraud", v, ns, "de_max") + 0.05
                   for ns in nss for v in measured(ns)]
        table = {f"{shading}": {f"ns={ns:g}": [round(get(shading, v, ns, "de_max"), 2) for v in sizes] for ns in nss}
                 for shading in ("flat", "gouraud", "phong")}
        cost = [get("phong", v, ns, "ms_per_frame") / max(1e-9, get("gouraud", v, ns, "ms_per_frame"))
                for ns in nss for v in measured(ns)]
        out[scene] = {
            "gouraud_error_falls_with_tessellation": f"{sum(g_falls)}/{len(g_falls)} shininess values",
            "gouraud_error_rises_with_shininess": f"{sum(g_rises)}/{len(g_rises)} sizes",
            "phong_error_at_most_gouraud": f"{sum(p_lower)}/{len(p_lower)} (size, shininess) points",
            "phong_over_gouraud_frame_time_median": round(float(np.median(cost)), 3),
            "vertices": sizes,
            "de_max_by_shading_and_shininess": table,
        }
    return out


def auto_summary(rows: Sequence[dict[str, Any]], tolerance: float) -> dict[str, Any]:
    """How the automatic choice fared against the measured errors (shader backend, analytic reference)."""
    groups: dict[tuple[Any, Any, Any], dict[str, dict[str, Any]]] = {}
    for r in rows:
        if r["backend"] == "shader" and r["reference"] == "analytic":
            groups.setdefault((r["scene"], r["vertices"], r["shininess"]), {})[r["shading"]] = r
    met = cheaper = n = 0
    for g in groups.values():
        chosen = [s for s, r in g.items() if r["auto"]]
        if not chosen:
            continue
        n += 1
        c = chosen[0]
        met += float(g[c]["de_max"]) <= tolerance or c == "phong"
        order = ["flat", "gouraud", "phong"]
        cheaper += any(float(g[s]["de_max"]) <= tolerance for s in order[:order.index(c)] if s in g)
    return {"points": n, "choice_within_tolerance_or_phong": met, "a_cheaper_mode_was_within_tolerance": cheaper,
            "tolerance_de_max": tolerance}

