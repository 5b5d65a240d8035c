"""Gallery images: PNG files written deterministically and ΔE2000 heatmaps with a colour bar.

Defines
-------
save_png
    An RGB uint8 image as PNG, with no timestamps (re-runs give the same bytes).
heatmap_image
    A ΔE image through a colour map, with a labelled colour bar.
is_blank
    Whether an image is one colour everywhere.
colormap
    A matplotlib colour map by name.

Examples
--------
>>> import numpy as np
>>> de = np.zeros((40, 60)); de[10:20, 10:20] = 5.0
>>> img = heatmap_image(de, np.ones((40, 60), bool))
>>> img.shape, img.dtype.name
((40, 118, 3), 'uint8')
>>> is_blank(np.zeros((4, 4, 3), np.uint8)), is_blank(img)
(True, False)
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from . import outdir

__all__ = ["save_png", "heatmap_image", "is_blank", "colormap", "DE_SCALE"]

#: Heatmaps map ΔE2000 from 0 to this value (and saturate above it).
DE_SCALE = 10.0


def _font(size: int = 11) -> Any:
    """DejaVu Sans from matplotlib's data (it has Greek, for "ΔE")."""
    import matplotlib
    from PIL import ImageFont

    return ImageFont.truetype(str(Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"), size)


def colormap(name: str = "magma") -> Any:
    import matplotlib

    return matplotlib.colormaps[name]


def save_png(img: np.ndarray, path: Path, *, root: Path | None = None) -> None:
    """Write an RGB uint8 image as PNG, deterministically (no timestamps).

    The file is written under a temporary name and renamed, through no link below ``root`` (default: the
    file's own folder), see :func:`lightmodel.tools.gallery.outdir.write_bytes`.
    """
    from PIL import Image

    path = Path(path)
    if root is None:
        root = path.parent.resolve()
        root.mkdir(parents=True, exist_ok=True)
        path = root / path.name
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(img)).save(buf, format="PNG", optimize=False)
    outdir.write_bytes(root, path, buf.getvalue())


def heatmap_image(de: np.ndarray, mask: np.ndarray, scale: float = DE_SCALE) -> np.ndarray:
    """ΔE image through a colour map, outside-mask pixels dark grey, with a colour bar on the right."""
    from PIL import Image, ImageDraw

    cmap = colormap()
    h, w = de.shape
    x = np.clip(np.nan_to_num(de, nan=scale) / scale, 0, 1)
    rgb = (cmap(x)[..., :3] * 255).round().astype(np.uint8)
    rgb[~mask] = (40, 40, 44)
    k = max(1.0, w / 300)  # the page shows panels at most 300 px wide: keep the bar legible there
    bar_w, fs = int(58 * k), int(round(10 * k))
    canvas = Image.new("RGB", (w + bar_w, h), (255, 255, 255))
    canvas.paste(Image.fromarray(rgb), (0, 0))
    top, bottom = int(18 * k), h - int(8 * k)
    ramp = np.linspace(1, 0, bottom - top)[:, None].repeat(int(12 * k), axis=1)
    canvas.paste(Image.fromarray((cmap(ramp)[..., :3] * 255).round().astype(np.uint8)), (w + int(6 * k), top))
    draw = ImageDraw.Draw(canvas)
    font = _font(fs)
    x0 = w + int(18 * k)
    for frac in (0, 0.25, 0.5, 0.75, 1):
        yy = int(round(bottom - 1 - frac * (bottom - top - 1)))
        draw.line([(x0, yy), (x0 + int(3 * k), yy)], fill=(0, 0, 0))
        label = f"{frac * scale:g}" + ("+" if frac == 1 else "")
        draw.text((x0 + int(5 * k), yy - fs // 2 - 1), label, fill=(0, 0, 0), font=font)
    draw.text((w + int(6 * k), int(2 * k)), "ΔE00", fill=(0, 0, 0), font=font)
    return np.asarray(canvas)


def is_blank(img: np.ndarray) -> bool:
    a = np.asarray(img)[..., :3].reshape(-1, 3)
    return bool((a == a[0]).all())
