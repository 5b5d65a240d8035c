"""Colour differences between rendered images, through colour-science.

Defines
-------
delta_e_image
    CIEDE2000 per pixel between two sRGB images (uint8 or float in [0, 1]).
summarize
    Mean, 95th percentile and maximum of a ΔE image over a mask.
covered_mask
    Pixels that differ from the background colour in either image.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .color import import_colour

__all__ = ["delta_e_image", "summarize", "covered_mask", "erode", "to_float_rgb"]


def to_float_rgb(img: ArrayLike) -> np.ndarray:
    """An (H, W, 3[+1]) image as float64 RGB in [0, 1] (alpha dropped)."""
    a = np.asarray(img)
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ValueError(f"img must have shape (H, W, 3) or (H, W, 4), got {a.shape}")
    a = a[..., :3]
    if np.issubdtype(a.dtype, np.integer):
        return a.astype(np.float64) / 255.0
    return a.astype(np.float64)


def delta_e_image(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """CIEDE2000 between two sRGB images, per pixel (colour-science).

    Examples
    --------
    >>> import numpy as np
    >>> a = np.zeros((1, 2, 3)); b = a.copy(); b[0, 1] = 1.0
    >>> delta_e_image(a, b).round(1).tolist()
    [[0.0, 100.0]]
    """
    colour = import_colour()
    a, b = to_float_rgb(a), to_float_rgb(b)
    if a.shape != b.shape:
        raise ValueError(f"images differ in shape: {a.shape} and {b.shape}")
    lab_a = colour.XYZ_to_Lab(colour.sRGB_to_XYZ(a))
    lab_b = colour.XYZ_to_Lab(colour.sRGB_to_XYZ(b))
    return np.asarray(colour.delta_E(lab_a, lab_b, method="CIE 2000"))


def covered_mask(*images: ArrayLike, background: ArrayLike | None = None) -> np.ndarray:
    """Pixels that are not background in any of ``images``.

    ``background`` defaults to the colour of the top-left pixel of the first image.
    """
    imgs = [np.asarray(i)[..., :3] for i in images]
    bg = imgs[0][0, 0] if background is None else np.asarray(background)
    mask = np.zeros(imgs[0].shape[:2], dtype=bool)
    for i in imgs:
        mask |= np.any(i != bg, axis=-1)
    return mask


def summarize(de: np.ndarray, mask: ArrayLike | None = None) -> dict[str, Any]:
    """Mean, 95th percentile and max of a ΔE image over ``mask`` (all pixels by default)."""
    vals = np.asarray(de)[np.asarray(mask, bool)] if mask is not None else np.asarray(de).ravel()
    if vals.size == 0:
        return {"mean": float("nan"), "p95": float("nan"), "max": float("nan"), "pixels": 0}
    return {
        "mean": float(vals.mean()),
        "p95": float(np.percentile(vals, 95)),
        "max": float(vals.max()),
        "pixels": int(vals.size),
    }


def erode(mask: ArrayLike, n: int = 1) -> np.ndarray:
    """Pixels of ``mask`` whose 4-connected neighbours within ``n`` steps are all in it.

    Leaves out silhouette pixels, where coverage differs between renderers.

    Examples
    --------
    >>> import numpy as np
    >>> m = np.zeros((5, 5), bool); m[1:4, 1:4] = True
    >>> int(erode(m).sum())
    1
    """
    m = np.asarray(mask, dtype=bool).copy()
    for _ in range(n):
        m[1:] &= m[:-1].copy()
        m[:-1] &= m[1:].copy()
        m[:, 1:] &= m[:, :-1].copy()
        m[:, :-1] &= m[:, 1:].copy()
    return m
