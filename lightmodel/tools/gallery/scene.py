"""A gallery scene: its sections and panels, ΔE2000 against each section's reference, and results.

Defines
-------
Scene
    Collects a scene's panels, their ΔE2000 heatmaps against the scene's
    reference, statistics and frame times; a failing panel is recorded and
    the others still render. A panel whose lit surfaces came out one colour
    (no light switched on or reaching them, or every value saturated) says
    so, with the likely cause, on the page and in one line of the command's
    output (:func:`lightmodel.onecolour.single_colour_note` decides).
Panel, Section
    What the page shows of one image and one group of images.
standard_panels
    The usual panels of a section: the NumPy reference, VTK's built-in
    lighting, and lightmodel's shader and NumPy backends.
"""

from __future__ import annotations

import dataclasses
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from ... import metrics
from ...onecolour import single_colour_note
from . import outdir as _outdir
from .equivalent import describe_views, vtk_relation
from .images import heatmap_image, is_blank, save_png
from .pages import html_table
from .render import render_lightmodel, render_reference, render_vtk
from .views import BACKGROUND, Rendered, View

__all__ = ["Scene", "Panel", "Section", "standard_panels", "NAMES"]


@dataclasses.dataclass
class Panel:
    key: str
    label: str
    section: int
    image: str | None = None
    heatmap: str | None = None
    compare_to: str | None = None
    stats: dict | None = None
    ms: float | None = None
    ms_label: str = "frame"
    relation: str | None = None  # "reference", "equivalent", "differs" or None
    note: str = ""
    notes: list = dataclasses.field(default_factory=list)
    error: str | None = None
    error_detail: str | None = None
    image_size: tuple[int, int] | None = None  # (width, height) in pixels
    heatmap_size: tuple[int, int] | None = None


@dataclasses.dataclass
class Section:
    title: str
    text: str = ""
    values: str = ""
    reference: str | None = None
    extra_html: str = ""


class Scene:
    """Builds one scene's panels into ``outdir`` and records what happened.

    Scripts call :meth:`section`, then :meth:`panel` for each image; the first
    panel of a section marked ``reference=True`` is what the others are
    compared with (ΔE2000), unless a panel names ``compare_to``. Files are
    written below ``root`` (the gallery folder; default ``outdir`` itself)
    through no link, under a temporary name and renamed.
    """

    def __init__(self, name: str, outdir: Path, *, title: str = "", description: str = "",
                 root: Path | None = None):
        self.name = name
        self.outdir = Path(outdir)
        if root is None:
            self.outdir.mkdir(parents=True, exist_ok=True)
            self.outdir = self.outdir.resolve()
        self.root = Path(root).resolve() if root is not None else self.outdir
        self.title = title or name
        self.description = description
        self.sections: list[Section] = []
        self.panels: list[Panel] = []
        self._images: dict[str, tuple[np.ndarray, np.ndarray | None]] = {}
        self.notes: list[str] = []
        self.tables: list[dict] = []
        self._one_colour: list[tuple[str, str]] = []  # (image, cause)
        self._lights: Sequence | None = None  # the current section's lights, where its views share them

    def write_text(self, name: str, text: str) -> Path:
        """Write a file of the scene's own (e.g. a table as CSV) into its folder."""
        return _outdir.write_text(self.root, self.outdir / name, text)

    # ----------------------------------------------------------------- structure
    def section(self, title: str, text: str = "", *, views: Sequence[View] = ()) -> Section:
        """Start a group of panels; ``views`` are listed with their exact values."""
        s = Section(title, text, values=describe_views(views))
        self.sections.append(s)
        self._lights = _shared_lights(views)
        return s

    def note(self, text: str) -> None:
        self.notes.append(text)

    def table(self, title: str, columns: Sequence[str], rows: Sequence[Sequence], note: str = "") -> None:
        """A free-form table in the current section (e.g. shader sizes)."""
        self._current().extra_html += html_table(title, columns, rows, note)

    def _current(self) -> Section:
        if not self.sections:
            self.section("")
        return self.sections[-1]

    # ----------------------------------------------------------------- panels
    def panel(
        self,
        key: str,
        label: str,
        render: Callable[[], Rendered],
        *,
        reference: bool = False,
        compare_to: str | None = None,
        equivalent: bool = False,
        differs: str | None = None,
        note: str = "",
    ) -> Panel:
        """Render one panel (errors are caught and shown on the page).

        Parameters
        ----------
        key : str
            Unique within the scene; used for file names and ``compare_to``.
        label : str
            Caption.
        render : callable
            Returns a :class:`Rendered`; e.g. ``lambda: render_vtk(view)``.
        reference : bool
            This panel is what the section's other panels are compared with.
        compare_to : str, optional
            Compare with this panel instead of the section's reference.
        equivalent : bool
            Configured to be equivalent to what it is compared with: the page
            states the ΔE as an agreement figure.
        differs : str, optional
            Differs on purpose; the reason is shown.
        """
        sec = self._current()
        idx = len(self.sections) - 1
        if any(p.key == key for p in self.panels):
            raise ValueError(f"duplicate panel key {key!r}")
        relation = "reference" if reference else ("equivalent" if equivalent else ("differs" if differs else None))
        p = Panel(key, label, idx, relation=relation, note=differs or note)
        self.panels.append(p)
        try:
            r = render()
            img = np.ascontiguousarray(r.image[..., :3]).astype(np.uint8)
            if is_blank(img):
                raise RuntimeError("the panel rendered blank (one colour everywhere)")
            p.image = f"{key}.png"
            save_png(img, self.outdir / p.image, root=self.root)
            p.image_size = (img.shape[1], img.shape[0])
            p.ms, p.ms_label = r.ms, r.ms_label
            p.notes = [n for n in r.notes if n not in p.note]
            drawn = r.mask if r.mask is not None else (img != _background_rgb()).any(axis=-1)
            cause = single_colour_note(img, drawn, self._lights)
            if cause:
                p.notes.append(cause)
                self._one_colour.append((p.image, cause))
            self._images[key] = (img, r.mask)
        except Exception as exc:  # noqa: BLE001 - reported on the page
            p.error = f"{type(exc).__name__}: {exc}"
            p.error_detail = traceback.format_exc(limit=6)
            if reference:
                sec.reference = key  # compared panels then report the missing reference
            return p
        if reference and sec.reference is None:
            sec.reference = key
            return p
        target = compare_to or sec.reference
        if target and target != key:
            p.compare_to = target
            if target not in self._images:
                p.notes.append(f"no ΔE: the panel it is compared with ({target}) did not render")
            else:
                self._compare(p, target)
        return p

    def _compare(self, p: Panel, target: str) -> None:
        img, mask_a = self._images[p.key]
        ref, mask_b = self._images[target]
        if img.shape != ref.shape:
            p.notes.append(f"no ΔE: sizes differ ({img.shape} vs {ref.shape})")
            return
        mask = metrics.covered_mask(img, ref, background=_background_rgb())
        for m in (mask_a, mask_b):
            if m is not None:
                mask |= m
        de = metrics.delta_e_image(img, ref)
        p.stats = metrics.summarize(de, mask)
        diff = np.abs(img.astype(np.int16) - ref.astype(np.int16))[mask]
        p.stats["levels"] = int(diff.max()) if diff.size else 0  # largest difference, in 8-bit levels
        p.heatmap = f"{p.key}_de.png"
        heat = heatmap_image(de, mask)
        save_png(heat, self.outdir / p.heatmap, root=self.root)
        p.heatmap_size = (heat.shape[1], heat.shape[0])

    def image(self, key: str) -> tuple[np.ndarray, np.ndarray | None] | None:
        """A rendered panel's image and mask (None when it did not render)."""
        return self._images.get(key)

    # ----------------------------------------------------------------- results
    @property
    def failed(self) -> bool:
        return any(p.error for p in self.panels)

    def _warnings(self) -> list[str]:
        """One line when images came out one colour: how many, the first, and its likely cause."""
        if not self._one_colour:
            return []
        image, cause = self._one_colour[0]
        n = len(self._one_colour)
        more = f" (and {n - 1} more image{'s' if n > 2 else ''})" if n > 1 else ""
        return [f"{image}{more}: {cause}"]

    def result(self) -> dict:
        return {
            "name": self.name,
            "title": self.title,
            "description": self.description,
            "status": "failed" if self.failed else "ok",
            "error": None,
            "notes": self.notes,
            "warnings": self._warnings(),
            "sections": [dataclasses.asdict(s) for s in self.sections],
            "panels": [dataclasses.asdict(p) for p in self.panels],
        }



NAMES = {"phong": "Phong", "gouraud": "Gouraud", "flat": "flat"}


def _background_rgb() -> np.ndarray:
    """The panels' background colour, 8-bit RGB."""
    return np.round(np.asarray(BACKGROUND) * 255).astype(np.uint8)


def _shared_lights(views: Sequence[View]) -> tuple | None:
    """The lights every one of ``views`` has (None when there are no views or they differ): what the
    one-colour note is told of a panel's lights."""
    if not views:
        return None
    first = tuple(views[0].lights)
    return first if all(tuple(v.lights) == first for v in views[1:]) else None


def standard_panels(scene: Scene, view: View, shading: str = "phong", *, prefix: str = "", vtk: bool = True,
                    shader: bool = True, numpy: bool = True, reference: bool = True) -> None:
    """The usual panels of a section, all with one shading: the NumPy reference (the section's
    reference), VTK's built-in lighting, and lightmodel's shader and NumPy backends (the NumPy
    backend lights per vertex or per face only: it has no Phong panel)."""
    name = NAMES[shading]
    if reference:
        scene.panel(f"{prefix}ref-{shading}", f"NumPy reference · {name}", lambda: render_reference(view, shading),
                    reference=True)
    if vtk:
        scene.panel(f"{prefix}vtk-{shading}", f"VTK built-in · {name}", lambda: render_vtk(view, shading),
                    **vtk_relation(view, shading))
    if shader:
        scene.panel(f"{prefix}lm-{shading}", f"lightmodel shader · {name}",
                    lambda: render_lightmodel(view, shading, "shader"), equivalent=True)
    if numpy and shading == "gouraud":
        scene.panel(f"{prefix}np-{shading}", f"lightmodel NumPy backend · {name}",
                    lambda: render_lightmodel(view, shading, "numpy"), equivalent=True,
                    note="the NumPy backend interpolates colours clamped per vertex (8-bit vertex colours), the "
                         "shader and the reference interpolate the unclamped sums and clamp per pixel: they part "
                         "where a vertex saturates, in highlights")
    if numpy and shading == "flat":
        scene.panel(f"{prefix}ref-flat-face", "NumPy reference · flat, one colour per face",
                    lambda: render_reference(view, "flat", per_face=True),
                    differs="lit once per face at its centroid, where lightmodel's flat shader lights every "
                            "fragment with the face normal (the specular term varies across a face)")
        scene.panel(f"{prefix}np-{shading}", f"lightmodel NumPy backend · {name}",
                    lambda: render_lightmodel(view, shading, "numpy"), compare_to=f"{prefix}ref-flat-face",
                    equivalent=True, note="compared with the per-face reference")

