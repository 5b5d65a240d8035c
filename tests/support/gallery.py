"""The gallery subset the gallery's tests build: one bundled scene that exercises every kind of panel."""

from __future__ import annotations

from pathlib import Path

SUBSET = ["05_separate_light_colours"]


def build_subset(out: Path):
    """:data:`SUBSET` built into ``out`` (no benchmark results): ``(index, results)``."""
    from lightmodel.tools import gallery as g
    from lightmodel.tools.gallery import sources

    return g.build(out, sources.select(sources.bundled_scenes(), SUBSET), bench=out / "no-bench")
