"""Colour differences between rendered images, through colour-science.

Defines
-------
delta_e_image
    CIEDE2000 per pixel between two sRGB images (uint8 or float in [0, 1]).
summarize
    Mean, 95th percentile and maximum of a ΔE image over a mask.
covered_mask
    Pixels that differ from the background colour in either image.
compare
    CIEDE2000 statistics (mean, 95th percentile, max) between a render and a
    reference (:func:`lightmodel.render_reference`,
    :func:`lightmodel.render_analytic`) over the pixels both cover.
erode, to_float_rgb
    A mask without its silhouette pixels; an image as float RGB in [0, 1].

Everything here works on images already made (arrays); rendering them, and
the references, are other modules' jobs.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .color import import_colour

__all__ = ["delta_e_image", "summarize", "covered_mask", "compare", "erode", "to_float_rgb"]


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


def compare(image: ArrayLike, reference: ArrayLike, mask: ArrayLike | None = None, *, quantize: bool = True,
            return_image: bool = False) -> dict[str, Any]:
    """CIEDE2000 of a render against a reference over the pixels both cover.

    Parameters
    ----------
    image : array_like, (H, W, 3[+1])
        uint8 or float in [0, 1].
    reference : array_like, (H, W, 3)
        A reference from :func:`lightmodel.render_reference` or
        :func:`lightmodel.render_analytic`.
    mask : array_like of bool, optional
        Pixels to compare (default: not background in either image).
    quantize : bool
        Round a float reference to 8 bits first, as the render was, so that
        identical lighting gives ΔE = 0.
    return_image : bool
        Also return the ΔE image under ``"de"``.

    Returns
    -------
    dict
        ``de_mean``, ``de_p95``, ``de_max``, ``pixels``, and ``rgb_within_2``:
        the fraction of compared pixels whose largest channel difference is at
        most 2/255.

    Examples
    --------
    >>> import numpy as np
    >>> a = np.zeros((2, 2, 3)); a[0, 0] = 0.5
    >>> compare(a, a)["de_max"]
    0.0
    """
    img = np.asarray(image)
    ref = np.asarray(reference)
    if img.ndim == 3 and img.shape[2] == 4:
        img = img[..., :3]
    if np.issubdtype(img.dtype, np.integer):
        img8 = img.astype(np.int64)
    else:
        img8 = np.round(np.clip(img, 0, 1) * 255).astype(np.int64)
    ref8 = np.round(np.clip(to_float_rgb(ref), 0, 1) * 255).astype(np.int64)
    if mask is None:
        mask = covered_mask(img8, ref8)
    mask = np.asarray(mask, dtype=bool)
    reff = ref8 / 255.0 if quantize else to_float_rgb(ref)
    de = delta_e_image(img8 / 255.0, reff)
    s = summarize(de, mask)
    diff = np.abs(img8 - ref8).max(axis=-1)
    within = float((diff[mask] <= 2).mean()) if mask.any() else float("nan")
    out = {"de_mean": s["mean"], "de_p95": s["p95"], "de_max": s["max"], "pixels": s["pixels"],
           "rgb_within_2": within}
    if return_image:
        out["de"] = de
    return out
