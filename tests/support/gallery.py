"""The gallery subset the gallery's tests build: one bundled scene that exercises every kind of panel."""

from __future__ import annotations

from html.parser import HTMLParser
from pathlib import Path

SUBSET = ["05_separate_light_colours"]


def build_subset(out: Path):
    """:data:`SUBSET` built into ``out`` (no benchmark results): ``(index, results)``."""
    from lightmodel.tools import gallery as g
    from lightmodel.tools.gallery import sources

    return g.build(out, sources.select(sources.bundled_scenes(), SUBSET), bench=out / "no-bench")


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links: list[str] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("src", "href"):
            if a.get(key) and tag in ("img", "a", "link", "script"):
                self.links.append(a[key])


def page_links(text: str) -> list[str]:
    """Every ``src`` and ``href`` of the page's images, links, style sheets and scripts, in order."""
    p = _Links()
    p.feed(text)
    return p.links
