"""Arrays from users: checked once, with errors naming the public parameter.

Defines
-------
real_array
    A user's array_like as a float64 NumPy array, refusing complex numbers
    (which NumPy would silently truncate to their real part), ragged nested
    lists, non-numbers, wrong shapes and NaN/inf, each with a message naming
    the parameter and showing the value truncated.
show
    A short one-line representation of a user's value, for error messages
    (long arrays and deep nesting are cut, never echoed whole).

Examples
--------
>>> real_array([1, 2, 3], "position", shape=(3,)).tolist()
[1.0, 2.0, 3.0]
>>> real_array([1, 2j, 3], "position")
Traceback (most recent call last):
...
TypeError: position must be real numbers, got complex values [1, 2j, 3]
"""

from __future__ import annotations

import numbers
import reprlib

import numpy as np
from numpy.typing import NDArray

__all__ = ["real_array", "show"]

_short = reprlib.Repr()
_short.maxlevel, _short.maxlist, _short.maxtuple, _short.maxdict = 2, 6, 6, 4
_short.maxstring, _short.maxother, _short.maxlong = 40, 40, 24


def show(value: object, limit: int = 60) -> str:
    """A short, one-line representation of a user's value (long values truncated).

    NumPy arrays show their shape and dtype and their first values.

    Examples
    --------
    >>> show(list(range(1000)))
    '[0, 1, 2, 3, 4, 5, ...]'
    >>> show([[[[1]]]])
    '[[[...]]]'
    >>> show(float("nan"))
    'nan'
    >>> show(np.zeros((1000, 3)))
    'array of shape (1000, 3), float64: [0.0, 0.0, 0.0, ...]'
    """
    if isinstance(value, np.ndarray):
        flat = value.ravel()[:3].tolist()
        more = ", ..." if value.size > 3 else ""
        text = f"array of shape {value.shape}, {value.dtype}: [{', '.join(map(repr, flat))}{more}]"
    else:
        text = _short.repr(value)
    text = " ".join(text.split())
    if not text.isprintable():
        text = "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def real_array(value: object, name: str, *, shape: tuple[int, ...] | None = None,
               shapes: tuple[tuple[int, ...], ...] = (), finite: bool = True,
               what: str = "real numbers") -> NDArray[np.float64]:
    """``value`` as a float64 array, or a clear error naming ``name``.

    Parameters
    ----------
    value : array_like
        The user's value (not modified; a copy is made only where needed).
    name : str
        The public name of the parameter, used in every message.
    shape : tuple, optional
        The required shape; ``-1`` matches any length along that axis.
    shapes : tuple of tuples, optional
        Alternatively, the accepted shapes.
    finite : bool, optional
        Refuse NaN and ±inf (default).
    what : str, optional
        What the parameter holds, for the messages ("a 3×3 or 4×4 matrix").

    Raises
    ------
    TypeError
        For complex numbers, strings, objects and other non-numbers.
    ValueError
        For ragged nested lists, a wrong shape, or (``finite``) NaN/inf.

    Examples
    --------
    >>> real_array([[1, 2, 3], [4, 5]], "points")
    Traceback (most recent call last):
    ...
    ValueError: points must be a regular array (every row the same length), got ragged [[1, 2, 3], [4, 5]]
    >>> real_array(np.eye(4), "m", shapes=((3, 3), (4, 4))).shape
    (4, 4)
    """
    if isinstance(value, np.ndarray):
        arr = value
    else:
        try:
            arr = np.asarray(value)
        except ValueError as exc:
            if "inhomogeneous" in str(exc) or "sequence" in str(exc):
                raise ValueError(f"{name} must be a regular array (every row the same length), got ragged "
                                 f"{show(value)}") from None
            raise TypeError(f"{name} must be {what}, got {show(value)}") from None
        except (TypeError, OverflowError, RecursionError):
            raise TypeError(f"{name} must be {what}, got {show(value)}") from None
    if np.iscomplexobj(arr):
        raise TypeError(f"{name} must be real numbers, got complex values {show(value)}")
    if arr.dtype == object:
        items = arr.ravel()
        if any(isinstance(v, numbers.Complex) and not isinstance(v, numbers.Real) for v in items):
            raise TypeError(f"{name} must be real numbers, got complex values {show(value)}")
        if not all(isinstance(v, numbers.Real) for v in items):
            raise TypeError(f"{name} must be {what}, got {show(value)}")
        try:
            arr = arr.astype(np.float64)
        except (TypeError, ValueError, OverflowError):
            raise TypeError(f"{name} must be {what}, got {show(value)}") from None
    elif not (np.issubdtype(arr.dtype, np.number) or arr.dtype == np.bool_):
        raise TypeError(f"{name} must be {what}, got {show(value)} ({arr.dtype})")
    wanted = (shape,) if shape is not None else tuple(shapes)
    if wanted and not any(len(s) == arr.ndim and all(w in (-1, n) for w, n in zip(s, arr.shape, strict=False)) for s in wanted):
        shown = " or ".join("(" + ", ".join("n" if w == -1 else str(w) for w in s) + ("," if len(s) == 1 else "")
                            + ")" for s in wanted)
        raise ValueError(f"{name} must have shape {shown}, got shape {arr.shape}: {show(value)}")
    arr = np.asarray(arr, dtype=np.float64)
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf), got {show(value)}")
    return arr
