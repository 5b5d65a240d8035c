"""The gallery's web pages, from the HTML templates shipped beside this module.

The markup lives in ``templates/`` (:class:`string.Template` files, read with
:mod:`importlib.resources`); Python fills in escaped values and repeats
fragments. ``write_index`` also copies the page's stylesheet and script into
``static/`` of the output folder.

Defines
-------
write_index
    ``index.html`` (and the extra pages) for scene results.
scene_html
    One scene's section: panels (click to enlarge), a before/after slider
    (VTK ↔ lightmodel), agreement statements, statistics and exact values.
html_table, page
    A table and a stand-alone page in the gallery's style.
extra_page, EXTRA_PAGES
    The hook for more pages linked from the index (the Trade-offs page from
    ``lightmodel bench`` output is one).

Examples
--------
>>> print(html_table("t", ["a", "b"], [[1, "<2>"]]))
<table class="stats"><caption>t</caption><thead><tr><th>a</th><th>b</th></tr></thead><tbody><tr><td>1</td><td>&lt;2&gt;</td></tr></tbody></table>
"""

from __future__ import annotations

import csv
import html
import json
from collections.abc import Callable, Iterable, Sequence
from functools import cache
from importlib.resources import files
from pathlib import Path
from string import Template
from typing import Any
from urllib.parse import quote, unquote

import numpy as np

from . import outdir
from .findings import bench_findings
from .images import DE_SCALE
from .render import TIMED_FRAMES

__all__ = ["write_index", "scene_html", "html_table", "page", "source_html", "extra_page", "EXTRA_PAGES", "tradeoffs_page",
           "STATIC_FILES"]

#: Files of ``templates/`` copied into ``static/`` of every gallery.
STATIC_FILES = ("style.css", "gallery.js")

Link = tuple[str, str]
PageBuilder = Callable[[Path, Path], "Link | None"]


@cache
def _template(name: str) -> Template:
    return Template((files(__package__) / "templates" / name).read_text(encoding="utf-8"))


def _fill(template: str, **values: object) -> str:
    return _template(template).substitute(**{k: str(v) for k, v in values.items()}).rstrip("\n")


_MARK = "<!-- fragment: "


@cache
def _fragments() -> dict[str, Template]:
    """The pieces of ``templates/fragments.html``, by name."""
    text = (files(__package__) / "templates" / "fragments.html").read_text(encoding="utf-8")
    out = {}
    for chunk in text.split(_MARK)[1:]:
        name, _, body = chunk.partition(" -->\n")
        out[name] = Template(body.rstrip("\n"))
    return out


def _frag(fragment: str, **values: object) -> str:
    """A named piece of ``fragments.html`` filled with ``values`` (already escaped where they are text)."""
    return _fragments()[fragment].substitute(**{k: str(v) for k, v in values.items()})


def _esc(s: object) -> str:
    return html.escape(str(s))


def _num(v: Any, digits: int = 2) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "–"
    return f"{v:.{digits}f}"


def html_table(title: str, columns: Sequence[object], rows: Iterable[Sequence[object]], note: str = "") -> str:
    """A table of escaped cells, with an optional caption and a note under it."""
    head = "".join(_frag("th", text=_esc(c)) for c in columns)
    body = "".join(_frag("tr", cells="".join(_frag("td", text=_esc(c)) for c in r)) for r in rows)
    cap = _frag("caption", text=_esc(title)) if title else ""
    tail = _frag("note", text=_esc(note)) if note else ""
    return _fill("table.html", caption=cap, head=head, rows=body, note=tail)


def source_html(text: str) -> str:
    """A scene's source text, escaped, as the body of its page."""
    return _frag("source", text=_esc(text))


def page(title: str, body: str, back: str = "index.html", static: str = "static") -> str:
    """A stand-alone page with the gallery's style, a link back and ``body`` (HTML)."""
    return _fill("page.html", title=_esc(title), back=_esc(back), body=body, static=_esc(static)) + "\n"


def _copy_static(out: Path) -> None:
    for name in STATIC_FILES:
        outdir.write_bytes(out, f"static/{name}", (files(__package__) / "templates" / name).read_bytes())


# --------------------------------------------------------------------------- one scene
def _size(p: dict, which: str, scale: float) -> str:
    wh = p.get(f"{which}_size")
    if not wh:
        return ""
    return f' width="{round(wh[0] * scale)}" height="{round(wh[1] * scale)}"'


#: Panels are shown this much larger than their pixel size; a click shows them at up to the window's size.
PANEL_SCALE = 1.25
#: The before/after slider shows its two images this much larger (pixelated: pixels stay visible).
COMPARE_SCALE = 2.0


def _panel_html(p: dict, scene_dir: str) -> str:
    badge = ""
    if p["error"]:
        badge = _frag("badge", kind="failed", text="failed")
    elif p["relation"]:
        badge = _frag("badge", kind=_esc(p["relation"]), text=_esc(p["relation"]))
    imgs = ""
    if p["image"]:
        imgs += _fill("image.html", src=_esc(f"{scene_dir}/{quote(p['image'])}"), alt=_esc(p["label"]), cls="",
                      size=_size(p, "image", PANEL_SCALE))
    if p["heatmap"]:
        imgs += _fill("image.html", src=_esc(f"{scene_dir}/{quote(p['heatmap'])}"), cls=' class="de"',
                      alt=_esc(f"ΔE2000 of {p['label']} against {p['compare_to']}"),
                      size=_size(p, "heatmap", PANEL_SCALE))
    cap = _frag("label", text=_esc(p["label"])) + badge
    if p["stats"]:
        s = p["stats"]
        cap += _frag("stats_line", target=_esc(p["compare_to"]), mean=_num(s["mean"]), p95=_num(s["p95"]),
                     max=_num(s["max"]))
    if p["ms"] is not None:
        cap += _frag("ms_line", ms=_num(p["ms"], 1), what=_esc(p["ms_label"]))
    if p["note"]:
        cap += _frag("line", text=_esc(p["note"]))
    for n in p["notes"]:
        cap += _frag("line_italic", text=_esc(n))
    if p["error"]:
        cap += _frag("error", text=_esc(p["error"]))
    return _fill("panel.html", cls=' class="failed"' if p["error"] else "", key=_esc(p["key"]), images=imgs,
                 caption=cap)


def _stats_table(panels: list[dict]) -> str:
    rows = []
    for p in panels:
        s = p["stats"] or {}
        rows.append([
            p["label"],
            p["compare_to"] or ("(reference)" if p["relation"] == "reference" else ""),
            _num(s.get("mean")), _num(s.get("p95")), _num(s.get("max")),
            (_num(p["ms"], 1) + (" (NumPy)" if p["ms_label"] != "frame" else "")) if p["ms"] is not None else "–",
            "failed" if p["error"] else (p["relation"] or ""),
        ])
    return html_table("", ["panel", "compared with", "mean ΔE", "p95 ΔE", "max ΔE", "ms/frame", ""], rows)


def _agreement_html(panels: list[dict]) -> str:
    out = ""
    for p in panels:
        s = p["stats"]
        if p["relation"] == "equivalent" and s:
            out += _frag("agree", label=_esc(p["label"]), target=_esc(p["compare_to"]), mean=_num(s["mean"]),
                         p95=_num(s["p95"]), max=_num(s["max"]), pixels=s["pixels"],
                         levels=_frag("levels", levels=s["levels"]) if "levels" in s else "")
        elif p["relation"] == "differs" and p["note"]:
            fig = _frag("differ_figures", mean=_num(s["mean"]), p95=_num(s["p95"])) if s else ""
            out += _frag("differ", label=_esc(p["label"]), figures=fig, note=_esc(p["note"]))
    return out


def compare_pair(res: dict) -> tuple[dict, dict, dict] | None:
    """A VTK built-in panel and the lightmodel shader panel of the same shading and section (``KEY``
    and its ``lm-`` twin, e.g. ``vtk-gouraud`` and ``lm-gouraud``), both rendered, of one view and size:
    ``(vtk, lm, section)``. A pair whose lightmodel panel differs from VTK's on purpose comes first
    (the slider then shows what the page is about), else the first pair.

    Examples
    --------
    >>> def p(key, relation=None):
    ...     return {"key": key, "image": key + ".png", "section": 0, "image_size": (4, 2), "relation": relation}
    >>> res = {"panels": [p("vtk-phong"), p("vtk-gouraud"), p("lm-phong"), p("lm-gouraud", "differs")],
    ...        "sections": [{"title": "S"}]}
    >>> [x["key"] for x in compare_pair(res)[:2]]
    ['vtk-gouraud', 'lm-gouraud']
    """
    panels = res.get("panels", [])
    by_key = {p["key"]: p for p in panels}
    pairs = []
    for p in panels:
        if "vtk-" not in p["key"] or not p["image"]:
            continue
        twin = by_key.get(p["key"].replace("vtk-", "lm-", 1))
        if twin is not None and twin["image"] and twin["section"] == p["section"] \
                and twin.get("image_size") == p.get("image_size"):
            pairs.append((p, twin))
    if not pairs:
        return None
    vtk, lm = next(((v, t) for v, t in pairs if t.get("relation") == "differs"), pairs[0])
    sections = res.get("sections", [])
    return vtk, lm, sections[vtk["section"]] if vtk["section"] < len(sections) else {"title": ""}


def split_at_difference(before: Path, after: Path) -> int:
    """Where the slider starts, in percent of the width: the middle of the columns where the two
    images differ (weighted by how much), so both sides of the line show the same part of the view;
    50 where they are the same, unreadable or of different sizes.

    Examples
    --------
    >>> import tempfile
    >>> from PIL import Image
    >>> d = Path(tempfile.mkdtemp())
    >>> a, b = Image.new("RGB", (100, 10)), Image.new("RGB", (100, 10))
    >>> b.paste((255, 255, 255), (10, 0, 30, 10))
    >>> a.save(d / "a.png"); b.save(d / "b.png")
    >>> split_at_difference(d / "a.png", d / "b.png")
    20
    """
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(before) as a, Image.open(after) as b:
            x, y = np.asarray(a.convert("RGB"), float), np.asarray(b.convert("RGB"), float)
    except (OSError, UnidentifiedImageError):
        return 50
    if x.shape != y.shape:
        return 50
    weight = np.abs(x - y).sum(axis=(0, 2))
    if not weight.sum() > 0:
        return 50
    centre = float((weight * (np.arange(weight.size) + 0.5)).sum() / weight.sum())
    return int(np.clip(round(100 * centre / weight.size), 5, 95))


def _compare_html(res: dict, scene_dir: str, root: Path | None = None) -> str:
    pair = compare_pair(res)
    if pair is None:
        return ""
    vtk, lm, sec = pair
    wh = vtk.get("image_size") or (320, 320)
    files = None if root is None else root / unquote(scene_dir)  # scene_dir is URL-encoded
    pos = 50 if files is None else split_at_difference(files / vtk["image"], files / lm["image"])
    return _fill("compare.html", before=_esc(f"{scene_dir}/{quote(vtk['image'])}"),
                 after=_esc(f"{scene_dir}/{quote(lm['image'])}"),
                 before_label=_esc(vtk["label"]), after_label=_esc(lm["label"]), pos=pos,
                 size=_size(vtk, "image", COMPARE_SCALE), width=round(wh[0] * COMPARE_SCALE),
                 section=_esc(sec.get("title") or res["title"]))


def scene_html(res: dict, scene_dir: str, root: Path | None = None) -> str:
    """One scene's section of the index page (``root``: the folder ``scene_dir`` is relative to, where
    the slider's images are read to place its line; without it the line starts in the middle)."""
    failed = res["status"] != "ok"
    badges = " " + _frag("badge", kind="failed", text="failed") if failed else ""
    if res.get("stale"):
        badges += " " + _frag("badge", kind="reference", text="from an earlier run")
    h = ""
    if res.get("description"):
        h += _frag("desc", text=_esc(res["description"]))
    meta = []
    if res.get("source"):
        meta.append(_frag("source_link", href=_esc(res["source"])))
    if res.get("seconds") is not None:
        meta.append(f"rendered in {res['seconds']:.1f} s")
    if meta:
        h += _frag("note", text=" · ".join(meta))
    if res.get("error"):
        h += _frag("error", text=_esc(res["error"]))
    for n in res.get("notes", []):
        h += _frag("note", text=_esc(n))
    h += _compare_html(res, scene_dir, root)
    panels = res.get("panels", [])
    for i, sec in enumerate(res.get("sections", [])):
        ps = [p for p in panels if p["section"] == i]
        if sec["title"]:
            h += _frag("h3", text=_esc(sec["title"]))
        if sec["text"]:
            h += _frag("desc", text=_esc(sec["text"]))
        if ps:
            h += _frag("grid", panels="".join(_panel_html(p, scene_dir) for p in ps))
            h += _agreement_html(ps)
            h += _stats_table(ps)
        h += sec.get("extra_html", "")
        if sec["values"]:
            h += _frag("values", text=_esc(sec["values"]))
    return _fill("scene.html", cls="scene failed" if failed else "scene", name=_esc(res["name"]),
                 title=_esc(res["title"]), badges=badges, content=h)


_GROUPS = (("VTK built-in", "VTK built-in"), ("lightmodel shader", "lightmodel shader"),
           ("lightmodel NumPy backend", "NumPy backend"))


def _summary_html(results: list[dict]) -> str:
    """Agreement at a glance: per scene and renderer, the worst ΔE among panels configured equivalent."""
    rows: list[list[object]] = []
    for r in results:
        eq = [p for p in r.get("panels", []) if p["relation"] == "equivalent" and p["stats"]]
        row: list[object] = [r["title"], r["status"]]
        for prefix, _ in _GROUPS:
            ps = [p for p in eq if p["label"].startswith(prefix)]
            if ps:
                row.append(" / ".join(_num(max(p["stats"][k] for p in ps)) for k in ("mean", "p95", "max")))
            else:
                row.append("–")
        row.append(sum(p["relation"] == "differs" for p in r.get("panels", [])))
        rows.append(row)
    cols = ["scene", "status"] + [f"{name}: mean / p95 / max ΔE" for _, name in _GROUPS] + ["panels that differ on purpose"]
    return _frag("summary", table=html_table("", cols, rows))


# --------------------------------------------------------------------------- extra pages (hook)
#: Page builders: ``fn(out_dir, bench_dir) -> (link title, relative href) | None``.
EXTRA_PAGES: list[PageBuilder] = []


def extra_page(fn: PageBuilder) -> PageBuilder:
    """Register a page builder; it returns ``(title, href)`` when its page was written, else None."""
    EXTRA_PAGES.append(fn)
    return fn


def _csv_table(path: Path, max_rows: int = 200) -> str:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return ""
    note = f"first {max_rows} of {len(rows) - 1} rows" if len(rows) - 1 > max_rows else ""
    return html_table(path.name, rows[0], rows[1 : max_rows + 1], note)


def _bench_summary(results: dict) -> str:
    """The benchmark's measured findings (``results.json``) as HTML: statements, then the tables behind them."""
    out = _frag("grid_intro")
    settings = results.get("settings", {})
    if settings:
        out += _frag("grid_settings", sizes=_esc(settings.get("sizes")), shininess=_esc(settings.get("shininess")),
                     window=_esc(settings.get("window")), scenes=_esc(settings.get("scenes")),
                     quick=" (quick run)" if settings.get("quick") else "",
                     seconds=_num(results.get("seconds", {}).get("total"), 0))
    found = bench_findings(results)
    if found:
        out += _frag("findings", items="".join(_frag("li", text=_esc(s)) for s in found))
    rows = []
    for scene, shape in results.get("shape", {}).items():
        if shape:
            rows.append([scene, shape["gouraud_error_falls_with_tessellation"],
                         shape["gouraud_error_rises_with_shininess"], shape["phong_error_at_most_gouraud"],
                         _num(shape["phong_over_gouraud_frame_time_median"])])
    if rows:
        out += html_table("Shape of the trade, counted", ["scene", "Gouraud error falls with tessellation",
                                                         "Gouraud error rises with shininess",
                                                         "Phong error ≤ Gouraud's", "Phong / Gouraud frame time"],
                          rows)
    ext = {k: v for k, v in results.get("extremes", {}).items() if isinstance(v, dict) and "tried" in v}
    if ext:
        out += html_table("Property-based sweeps at the extremes (hypothesis)", ["sweep", "tried", "failed"],
                          [[k, v["tried"], v["failed"]] for k, v in ext.items()])
    return out


#: Where the Trade-offs page goes, beside the index; without benchmark results the index says how to make them.
TRADEOFFS_HREF = "tradeoffs.html"


@extra_page
def tradeoffs_page(out: Path, bench: Path) -> Link | None:
    """The "Trade-offs" page, when the benchmark has written ``pareto.png`` (and tables) in ``bench``."""
    png = bench / "pareto.png"
    if not png.is_file():
        return None
    body = ""
    js = bench / "results.json"
    if js.is_file():
        body += _bench_summary(json.loads(js.read_text(encoding="utf-8")))
    for img in sorted(bench.glob("*.png")):
        outdir.write_bytes(out, f"tradeoffs/{img.name}", img.read_bytes())
        body += _frag("bench_figure", src=_esc(f"tradeoffs/{quote(img.name)}"), name=_esc(img.name), alt=_esc(img.stem))
    for csvf in sorted(bench.glob("*.csv")):
        outdir.write_bytes(out, f"tradeoffs/{csvf.name}", csvf.read_bytes())
        body += _csv_table(csvf) + _frag("file_link", href=_esc(f"tradeoffs/{quote(csvf.name)}"), name=_esc(csvf.name))
    for jsf in sorted(bench.glob("*.json")):
        outdir.write_bytes(out, f"tradeoffs/{jsf.name}", jsf.read_bytes())
        body += _frag("file_link", href=_esc(f"tradeoffs/{quote(jsf.name)}"), name=_esc(jsf.name))
    outdir.write_text(out, TRADEOFFS_HREF, page("Trade-offs: speed against accuracy", body))
    return ("Trade-offs", TRADEOFFS_HREF)


# --------------------------------------------------------------------------- the index
def write_index(out: Path, results: list[dict], *, bench: Path, elapsed: float | None = None) -> Path:
    """Write ``index.html``, the extra pages and ``static/`` for scene results; returns the index's path."""
    out.mkdir(parents=True, exist_ok=True)
    _copy_static(out)
    links = [link for fn in EXTRA_PAGES if (link := fn(out, bench))]
    nav = "".join(_frag("nav_scene", name=_esc(quote(r["name"])), cls=" class=failed" if r["status"] != "ok" else "",
                        title=_esc(r["title"])) for r in results)
    nav += "".join(_frag("nav_page", href=_esc(href), title=_esc(t)) for t, href in links)
    n_failed = sum(r["status"] != "ok" for r in results)
    summary = f"{len(results)} scenes, {n_failed} failed." if n_failed else f"{len(results)} scenes."
    if elapsed is not None:
        summary += f" Built in {elapsed:.0f} s."
    body = "" if any(href == TRADEOFFS_HREF for _, href in links) else _frag("no_tradeoffs", bench=_esc(str(bench)))
    body += _summary_html(results) + "".join(scene_html(r, f"scenes/{quote(r['name'])}", out) for r in results)
    text = _fill("index.html", de_scale=f"{DE_SCALE:g}", timed_frames=TIMED_FRAMES, summary=_esc(summary), nav=nav,
                 body=body) + "\n"
    return outdir.write_text(out, "index.html", text)
