"""Colour parsing for materials and lights.

Defines
-------
as_rgb
    Normalise a user's colour (scalar grey, RGB triple, colour name or hex
    string) to an RGB tuple in [0, 1], raising a clear error naming the
    parameter otherwise.

Colour names and hex strings are parsed with :class:`pyvista.Color`, so every
name pyvista knows (``'tab:blue'``, ``'light_blue'``, ``'#ff8800'``) works here.
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = ["as_rgb", "check_unit_interval", "check_finite_scalar"]


def _named_color(value: str, name: str) -> tuple[float, float, float]:
    import pyvista

    try:
        rgb = pyvista.Color(value).float_rgb
    except ValueError as exc:
        raise ValueError(
            f"{name}={value!r} is not a colour pyvista knows "
            "(use a name such as 'white' or 'tab:blue', a hex string such as "
            "'#ff8800', a number in [0, 1] or an RGB triple)"
        ) from exc
    return tuple(float(c) for c in rgb)


def check_finite_scalar(value, name: str, *, minimum: float | None = None) -> float:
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


def check_unit_interval(rgb, name: str, original) -> tuple[float, float, float]:
    """Check every channel of ``rgb`` is finite and in [0, 1]."""
    for c in rgb:
        if not np.isfinite(c):
            raise ValueError(f"{name}={original!r} has a non-finite channel")
        if c < 0.0 or c > 1.0:
            raise ValueError(f"{name}={original!r} has a channel outside [0, 1]")
    return rgb


def as_rgb(value, name: str) -> tuple[float, float, float]:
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
    try:
        arr = np.asarray(value)
    except Exception as exc:  # pragma: no cover - exotic objects
        raise TypeError(f"{name} must be a number, an RGB triple or a colour name, got {value!r}") from exc
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number)) or np.issubdtype(arr.dtype, np.complexfloating):
        raise TypeError(f"{name} must be a number, an RGB triple or a colour name, got {value!r}")
    if arr.shape != (3,):
        raise ValueError(f"{name} must be a single number or 3 numbers (RGB), got {value!r} with shape {arr.shape}")
    rgb = tuple(float(c) for c in arr)
    return check_unit_interval(rgb, name, value)
