"""Colour parsing for materials and lights.

Defines
-------
as_rgb
    Normalise a user's colour (scalar grey, RGB triple, colour name or hex
    string) to an RGB tuple in [0, 1], raising a clear error naming the
    parameter otherwise.

temperature_to_rgb
    The colour of a light of a given correlated colour temperature (CCT), as
    sRGB display values normalised to a largest channel of 1.
srgb_to_linear, linear_to_srgb
    The sRGB transfer function (IEC 61966-2-1) and its inverse, for the
    opt-in linear-light workflow.

Colour names and hex strings are parsed with :class:`pyvista.Color`, so every
name pyvista knows (``'tab:blue'``, ``'light_blue'``, ``'#ff8800'``) works here.

References
----------
Kang, B., Moon, O., Hong, C., Lee, H., Cho, B., & Kim, Y. (2002). Design of
advanced color temperature control system for HDTV applications. Journal of
the Korean Physical Society, 41(6), 865-871 (the CCT → xy approximation of
colour-science's ``CCT_to_xy(method="Kang 2002")``).
IEC 61966-2-1:1999, Multimedia systems and equipment - Colour measurement and
management - Part 2-1: Default RGB colour space - sRGB.
"""

from __future__ import annotations

import functools
import numbers
import warnings
from types import ModuleType
from typing import Any, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "as_rgb",
    "check_unit_interval",
    "check_finite_scalar",
    "temperature_to_rgb",
    "srgb_to_linear",
    "linear_to_srgb",
    "TEMPERATURE_RANGE",
    "RGB",
    "ColorLike",
]

#: An RGB colour: three floats in [0, 1].
RGB: TypeAlias = tuple[float, float, float]

#: What a colour parameter accepts: a grey level, an RGB triple (any array_like of 3 numbers) or a
#: colour name / hex string.
ColorLike: TypeAlias = float | str | ArrayLike

#: Correlated colour temperatures (kelvin) that :func:`temperature_to_rgb` accepts
#: (the domain of Kang et al.'s approximation of the Planckian locus).
TEMPERATURE_RANGE = (1667.0, 25000.0)


def _named_color(value: str, name: str) -> RGB:
    import pyvista

    try:
        rgb = pyvista.Color(value).float_rgb
    except ValueError as exc:
        raise ValueError(
            f"{name}={value!r} is not a colour pyvista knows "
            "(use a name such as 'white' or 'tab:blue', a hex string such as "
            "'#ff8800', a number in [0, 1] or an RGB triple)"
        ) from exc
    return float(rgb[0]), float(rgb[1]), float(rgb[2])


def check_finite_scalar(value: object, name: str, *, minimum: float | None = None) -> float:
    """Return ``value`` as a float, checking it is a finite real number.

    Parameters
    ----------
    value : float
        The value given by the user.
    name : str
        The parameter's name, used in the error message.
    minimum : float, optional
        Smallest allowed value (inclusive).

    Examples
    --------
    >>> check_finite_scalar(2, "intensity", minimum=0.0)
    2.0
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {value!r} ({type(value).__name__})")
    v = float(value)
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if minimum is not None and v < minimum:
        raise ValueError(f"{name} must be >= {minimum:g}, got {value!r}")
    return v


def check_unit_interval(rgb: RGB, name: str, original: object) -> RGB:
    """Check every channel of ``rgb`` is finite and in [0, 1]."""
    for c in rgb:
        if not np.isfinite(c):
            raise ValueError(f"{name}={original!r} has a non-finite channel")
        if c < 0.0 or c > 1.0:
            raise ValueError(f"{name}={original!r} has a channel outside [0, 1]")
    return rgb


def as_rgb(value: ColorLike, name: str) -> RGB:
    """Normalise a colour or coefficient to an RGB tuple in [0, 1].

    Parameters
    ----------
    value : float, sequence of 3 floats, or str
        A grey level, an RGB triple, or a colour name / hex string understood by
        :class:`pyvista.Color`.
    name : str
        The parameter's name, used in error messages.

    Returns
    -------
    tuple of float
        ``(r, g, b)``, each in [0, 1].

    Raises
    ------
    TypeError
        For values that are not numbers, triples or strings.
    ValueError
        For unknown colour names, wrong lengths, NaN/Inf or channels outside
        [0, 1].

    Examples
    --------
    >>> as_rgb(0.5, "diffuse")
    (0.5, 0.5, 0.5)
    >>> as_rgb("red", "diffuse")
    (1.0, 0.0, 0.0)
    >>> as_rgb((0.1, 0.2, 0.3), "specular")
    (0.1, 0.2, 0.3)
    """
    if isinstance(value, str):
        return _named_color(value, name)
    if isinstance(value, bool):
        raise TypeError(f"{name} must be a number, an RGB triple or a colour name, got {value!r}")
    if isinstance(value, numbers.Real):
        v = float(value)
        return check_unit_interval((v, v, v), name, value)
    from .inputs import real_array, show

    what = "a number, an RGB triple or a colour name"
    if isinstance(value, (numbers.Complex, np.bool_)) and not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be {what}, got {show(value)} ({type(value).__name__})")
    arr = real_array(value, name, what=what, finite=False)
    if arr.dtype == np.bool_ or (isinstance(value, np.ndarray) and value.dtype == np.bool_):
        raise TypeError(f"{name} must be {what}, got {show(value)}")
    if arr.shape != (3,):
        raise ValueError(f"{name} must be a single number or 3 numbers (RGB), got {show(value)} with shape "
                         f"{arr.shape}")
    rgb = (float(arr[0]), float(arr[1]), float(arr[2]))
    return check_unit_interval(rgb, name, value)


def import_colour() -> ModuleType:
    """colour-science, imported without its notice about optional SciPy features.

    Without SciPy, colour-science puts a ``unittest.mock`` stand-in into
    ``sys.modules["scipy"]``, which the user's other code (pyvista's opacity
    transfer functions, numba) would then import as if it were SciPy. The stand-in
    is taken out again: colour's own modules keep what they bound, nothing else sees it.
    """
    import sys
    from unittest import mock

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*SciPy.*")
        import colour
    for name in [n for n in sys.modules if n == "scipy" or n.startswith("scipy.")]:
        if isinstance(sys.modules[name], mock.Mock):
            del sys.modules[name]
    return colour


@functools.lru_cache(maxsize=256)
def _temperature_rgb(cct: float) -> RGB:
    colour = import_colour()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        xy = colour.temperature.CCT_to_xy(cct, method="Kang 2002")
        rgb = np.asarray(colour.XYZ_to_RGB(colour.xy_to_XYZ(xy), "sRGB", apply_cctf_encoding=False), dtype=float)
    rgb = np.clip(rgb, 0.0, None)  # warm temperatures lie outside the sRGB gamut (negative blue)
    top = int(np.argmax(rgb))
    rgb /= rgb[top]
    enc = np.clip(linear_to_srgb(rgb), 0.0, 1.0)
    enc[top] = 1.0  # exactly, not 1 - 1 ulp after encoding
    return float(enc[0]), float(enc[1]), float(enc[2])


def temperature_to_rgb(temperature: float, name: str = "temperature") -> RGB:
    """The colour of a light of correlated colour temperature ``temperature``.

    The chromaticity of the Planckian radiator at that temperature (Kang et
    al. 2002, through colour-science) is converted to linear sRGB (D65, no
    chromatic adaptation, so 6500 K is close to white and lower temperatures
    are orange), clipped to the gamut, scaled so its largest channel is 1, and
    encoded with the sRGB transfer function: display values, the same kind of
    numbers as every other lightmodel colour.

    Parameters
    ----------
    temperature : float
        Kelvin, in :data:`TEMPERATURE_RANGE` (1667 to 25000).
    name : str, optional
        The parameter's name, for error messages.

    Returns
    -------
    tuple of float
        ``(r, g, b)`` in [0, 1], largest channel 1.

    Examples
    --------
    >>> [round(c, 3) for c in temperature_to_rgb(3200)]
    [1.0, 0.746, 0.478]
    >>> max(temperature_to_rgb(10000))
    1.0
    """
    t = check_finite_scalar(temperature, name)
    lo, hi = TEMPERATURE_RANGE
    if not lo <= t <= hi:
        raise ValueError(f"{name} must be a colour temperature from {lo:g} K to {hi:g} K, got {temperature!r}")
    return _temperature_rgb(t)


def srgb_to_linear(values: ArrayLike) -> NDArray[Any]:
    """Decode sRGB display values in [0, 1] to linear light (IEC 61966-2-1).

    colour-science's ``eotf_sRGB``; the dtype of an array input is kept.

    Examples
    --------
    >>> round(float(srgb_to_linear(0.5)), 6)
    0.214041
    >>> srgb_to_linear([0.0, 1.0]).tolist()
    [0.0, 1.0]
    """
    v = np.asarray(values, dtype=float) if not isinstance(values, np.ndarray) else values
    return np.asarray(import_colour().models.eotf_sRGB(v), dtype=v.dtype)


def linear_to_srgb(values: ArrayLike) -> NDArray[Any]:
    """Encode linear light in [0, 1] to sRGB display values (IEC 61966-2-1).

    colour-science's ``eotf_inverse_sRGB``; the dtype of an array input is kept.

    Examples
    --------
    >>> round(float(linear_to_srgb(0.214041)), 4)
    0.5
    """
    v = np.asarray(values, dtype=float) if not isinstance(values, np.ndarray) else values
    return np.asarray(import_colour().models.eotf_inverse_sRGB(v), dtype=v.dtype)
