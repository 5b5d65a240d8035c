"""One value of a scene file checked: numbers, integers, booleans, vectors, choices, colours; the limits.

Defines
-------
LIMITS
    The bounds on what costs time and memory (file size, mesh resolution,
    window size, lights per scene, time and memory to read a mesh file,
    coordinates).
check_number, check_integer, check_boolean, check_vector, check_choice, check_colour, check_colormap
    One value as TOML gives it, returned as lightmodel takes it.
check_window_size
    ``[width, height]`` within the limits.
is_number, type_name
    Whether a TOML value is a number (not a boolean), and its kind in TOML's words.

Each check raises :class:`~lightmodel.scenefile.errors.BadValue` (a
``ValueError``) with the problem in words. It knows nothing of the file, the
line or the key: :mod:`~lightmodel.scenefile.load` attaches those. Colours
and colormaps are checked against pyvista's and matplotlib's own tables
(imported on first use).

Examples
--------
>>> check_vector([1, 2, 3])
(1.0, 2.0, 3.0)
>>> try:
...     check_number(float("nan"))
... except ValueError as e:
...     print(e)
must be finite, got nan
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import Any, TypedDict

from ..inputs import show
from .errors import BadValue

__all__ = ["LIMITS", "check_number", "check_integer", "check_boolean", "check_vector", "check_choice", "check_colour",
           "check_colormap", "check_window_size", "is_number", "type_name"]


_Limits = TypedDict("_Limits", {
    "scene file bytes": int, "mesh vertices": int, "resolution per axis": int, "window side": int,
    "window pixels": int, "lights": int, "mesh file seconds": int, "mesh file memory": int, "coordinate": float,
})

#: Bounds on what costs time and memory. Every bundled scene, the benchmark's
#: meshes (1e7 vertices) and windows (3840×2160) are within them.
LIMITS: _Limits = {
    "scene file bytes": 4 << 20,
    "mesh vertices": 10_000_000,
    "resolution per axis": 4096,
    "window side": 8192,
    "window pixels": 4096 * 4096,
    "lights": 512,
    "mesh file seconds": 120,
    "mesh file memory": 4 << 30,
    "coordinate": 1e18,
}


# --------------------------------------------------------------------------- value checks
def is_number(v: object) -> bool:
    """Whether ``v`` is a TOML integer or float (a boolean is not a number)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_number(v: Any, *, lo: float | None = None, hi: float | None = None, lo_open: bool = False,
                 what: str = "a number") -> float:
    """A finite number in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``), as a float; ``what`` names it in the error."""
    if not is_number(v):
        raise BadValue(f"must be {what}, got {show(v)} ({type_name(v)})")
    x = float(v) if not isinstance(v, int) or abs(v) < 2 ** 63 else math.copysign(math.inf, v)
    if not math.isfinite(x):
        raise BadValue(f"must be finite, got {show(v)}")
    low = lo is not None and (x < lo or (lo_open and x == lo))
    high = hi is not None and x > hi
    if (low or high) and lo is not None and hi is not None:
        raise BadValue(f"must be {what} in {'(' if lo_open else '['}{lo:g}, {hi:g}], got {show(v)}")
    if low:
        raise BadValue(f"must be {'>' if lo_open else '>='} {lo:g}, got {show(v)}")
    if high:
        raise BadValue(f"must be at most {hi:g}, got {show(v)}")
    return x


def check_integer(v: Any, *, lo: int, hi: int, what: str = "an integer") -> int:
    """An integer (no decimal point) from ``lo`` to ``hi``."""
    if isinstance(v, bool) or not isinstance(v, int):
        if isinstance(v, float) and math.isfinite(v) and v.is_integer():
            raise BadValue(f"must be {what} (no decimal point), got {show(v)}")
        raise BadValue(f"must be {what}, got {show(v)} ({type_name(v)})")
    if not lo <= v <= hi:
        raise BadValue(f"must be {what} from {lo} to {hi}, got {show(v)}")
    return v


def check_boolean(v: object) -> bool:
    """``true`` or ``false``."""
    if not isinstance(v, bool):
        raise BadValue(f"must be true or false, got {show(v)} ({type_name(v)})")
    return v


def check_vector(v: Any, n: int = 3, *, limit: float | None = None, nonzero: bool = False) -> tuple[float, ...]:
    """``n`` finite numbers within ±``limit`` (default: the limit on coordinates); ``nonzero``: not all zero."""
    limit = LIMITS["coordinate"] if limit is None else limit
    if not isinstance(v, list) or len(v) != n or not all(is_number(c) for c in v):
        raise BadValue(f"must be a list of {n} numbers, got {show(v)}")
    out: list[float] = []
    for c in v:
        x = float(c) if not isinstance(c, int) or abs(c) < 2 ** 63 else math.inf
        if not math.isfinite(x):
            raise BadValue(f"must be finite, got {show(v)}")
        if abs(x) > limit:
            raise BadValue(f"coordinates must be within ±{limit:g} (the limit on coordinates), got {show(v)}")
        out.append(x)
    if nonzero and not any(out):
        raise BadValue(f"must not be the zero vector, got {show(v)}")
    return tuple(out)


def check_choice(v: object, options: Collection[str]) -> str:
    """One of ``options`` (the error lists them)."""
    if not isinstance(v, str) or v not in options:
        return_options = ", ".join(options)
        raise BadValue(f"must be one of {return_options}, got {show(v)}")
    return v


def check_colour(v: Any, *, unit_interval: bool = True, as_triple: bool = False) -> str | float | list[float]:
    """A colour as the lightmodel API takes it: a number, 3 numbers or a colour name.

    ``as_triple``: a grey number becomes ``[v, v, v]`` (for pyvista, which takes no single numbers).
    """
    if isinstance(v, str):
        if len(v) > 64:
            raise BadValue(f"not a colour pyvista knows: {show(v)}")
        import pyvista as pv

        try:
            pv.Color(v)
        except (ValueError, TypeError):
            raise BadValue(f"not a colour pyvista knows: {show(v)} (a name such as 'white', a hex string "
                           "such as '#ff8800', a number in [0, 1] or 3 numbers in [0, 1])") from None
        return v
    if is_number(v) and unit_interval:
        check_number(v, lo=0.0, hi=1.0, what="a colour value")
        return v if not as_triple else [v, v, v]
    if isinstance(v, list) and len(v) == 3 and all(is_number(c) for c in v):
        for c in v:
            check_number(c, lo=0.0, hi=1.0, what="each colour channel")
        return v
    raise BadValue(f"must be a colour (a name, a hex string, a number in [0, 1] or 3 numbers in [0, 1]), "
                   f"got {show(v)} ({type_name(v)})")


def type_name(v: object) -> str:
    """The kind of a TOML value in TOML's words (``"array"``, ``"table"``...), for error messages."""
    return {bool: "boolean", int: "integer", float: "number", str: "string", list: "array",
            dict: "table"}.get(type(v), type(v).__name__)


def check_window_size(ws: object) -> tuple[int, int]:
    """``[width, height]`` within the limits on window size (raises ``ValueError`` otherwise).

    Examples
    --------
    >>> check_window_size([3840, 2160])
    (3840, 2160)
    """
    side, pixels = LIMITS["window side"], LIMITS["window pixels"]
    if not (isinstance(ws, (list, tuple)) and len(ws) == 2):
        raise BadValue(f"must be two integers [width, height], got {show(ws)}")
    w, h = (check_integer(v, lo=8, hi=side, what="an integer (pixels)") for v in ws)
    if w * h > pixels:
        raise BadValue(f"{w}×{h} is more than the limit of {pixels} pixels")
    return w, h


def check_colormap(v: object) -> str:
    """The name of a colormap matplotlib knows."""
    if not isinstance(v, str) or len(v) > 64:
        raise BadValue(f"must be the name of a colormap, got {show(v)}")
    try:
        import matplotlib

        matplotlib.colormaps[v]
    except ImportError:  # pragma: no cover - matplotlib ships with pyvista's plotting
        return v
    except KeyError:
        raise BadValue(f"not a colormap matplotlib knows: {show(v)}") from None
    return v
