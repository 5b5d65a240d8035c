"""What the explorer's page may set, checked on the server: type, range, choices.

Defines
-------
RULES
    Each client-settable state key and the check its value must pass.
check_value
    One value against its key's rule: the value to use, or ``ValueError``
    naming the key, the rule and the value.
Accepted
    The last good value of every key: a change passes its check or is put back
    (with a message for the page), so the server only ever acts on checked
    values.

Everything else in the page's state (readouts, the light list, the save
path and status) is written by the server only and never read back from it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable
from typing import Any

from lightmodel.color import TEMPERATURE_RANGE
from lightmodel.options import BACKENDS, COLOR_SPACES, SHADINGS, SPECULAR_MODELS
from lightmodel.scene import FRAMES

__all__ = ["RULES", "LIGHT_TYPES", "check_value", "Accepted"]

LIGHT_TYPES = ("point", "directional", "spot", "ambient", "hemisphere")

_HEX = re.compile(r"#[0-9a-fA-F]{6}")
Check = Callable[[Any], Any]


def _number(low: float, high: float) -> Check:
    def check(value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"a number from {low:g} to {high:g}")
        if not low <= value <= high:
            raise ValueError(f"from {low:g} to {high:g}")
        return float(value)

    return check


def _choice(options: Iterable[str]) -> Check:
    options = tuple(options)

    def check(value: Any) -> str:
        if not isinstance(value, str) or value not in options:
            raise ValueError(f"one of {', '.join(options)}")
        return value

    return check


def _colour(value: Any) -> str:
    if not isinstance(value, str) or not _HEX.fullmatch(value):
        raise ValueError("a colour #rrggbb")
    return value.lower()


def _flag(value: Any) -> bool:
    if not isinstance(value, bool):
        raise ValueError("true or false")
    return value


def _temperature(value: Any) -> float:
    low, high = TEMPERATURE_RANGE
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not (value == 0 or low <= value <= high):
        raise ValueError(f"0 (the colours) or a temperature from {low:g} to {high:g} K")
    return float(value)


#: Each key the page may set and its check (the ranges are the controls' own).
RULES: dict[str, Check] = {
    **{k: _number(0.0, 1.0) for k in ("ka", "kd", "ks")},
    **{f"{k}_color": _colour for k in ("ka", "kd", "ks")},
    "shininess_zero": _flag,
    "shininess_log": _number(-1.0, 6.0),
    "specular_model": _choice(SPECULAR_MODELS),
    "shading": _choice(SHADINGS),
    "backend": _choice(BACKENDS),
    "color_space": _choice(COLOR_SPACES),
    "tolerance": _number(0.1, 10.0),
    "l_type": _choice(LIGHT_TYPES),
    "l_frame": _choice(FRAMES),
    **{f"l_{k}": _number(-1e6, 1e6) for k in ("px", "py", "pz", "dx", "dy", "dz", "ux", "uy", "uz")},
    **{f"l_{k}": _colour for k in ("La", "Ld", "Ls", "sky", "ground")},
    "l_intensity": _number(0.0, 3.0),
    "l_temperature": _temperature,
    "l_cone_angle": _number(1.0, 89.0),
}


def check_value(key: str, value: Any) -> Any:
    """``value`` as the server uses it, if it passes ``key``'s rule.

    Raises
    ------
    ValueError
        Naming the key, what it must be and the value (shortened).

    Examples
    --------
    >>> check_value("kd", 0.5)
    0.5
    >>> check_value("kd", 7)
    Traceback (most recent call last):
    ...
    ValueError: kd must be from 0 to 1, got 7
    >>> check_value("shading", "smooth")
    Traceback (most recent call last):
    ...
    ValueError: shading must be one of vtk, phong, gouraud, flat, auto, got 'smooth'
    """
    rule = RULES.get(key)
    if rule is None:
        raise ValueError(f"{key} cannot be set by the page")
    try:
        return rule(value)
    except ValueError as exc:
        text = repr(value)
        text = text if len(text) <= 60 else text[:57] + "..."
        raise ValueError(f"{key} must be {exc}, got {text}") from None


class Accepted:
    """The last checked value of each page-settable key.

    Examples
    --------
    >>> a = Accepted({"kd": 0.5, "shading": "phong"})
    >>> a.take({"kd": 0.25, "shading": "phong"})
    ({'kd': 0.25, 'shading': 'phong'}, [], True)
    >>> a.take({"kd": 0.25, "shading": "phong"})  # as it was: nothing to do
    ({'kd': 0.25, 'shading': 'phong'}, [], False)
    >>> a.take({"kd": "lots", "shading": "phong"})
    ({'kd': 0.25, 'shading': 'phong'}, ["kd must be a number from 0 to 1, got 'lots'"], False)
    """

    def __init__(self, initial: dict[str, Any]):
        self.values = dict(initial)

    def take(self, proposed: dict[str, Any]) -> tuple[dict[str, Any], list[str], bool]:
        """The values to act on for ``proposed``, the messages of the rejected ones (kept as they
        were) and whether any accepted value changed.

        A value equal to the last accepted one is kept unchecked (the server
        set it, e.g. from a scene file beyond a slider's range).
        """
        errors: list[str] = []
        changed = False
        for key, value in proposed.items():
            if key in self.values and _same(value, self.values[key]):
                continue
            try:
                self.values[key] = check_value(key, value)
                changed = True
            except ValueError as exc:
                errors.append(str(exc))
        return {key: self.values[key] for key in proposed}, errors, changed

    def set(self, values: dict[str, Any]) -> None:
        """Values the server chose (a light selected, added or removed)."""
        self.values.update(values)


def _same(a: Any, b: Any) -> bool:
    return type(a) is type(b) and a == b or (isinstance(a, (int, float)) and isinstance(b, (int, float))
                                             and not isinstance(a, bool) and not isinstance(b, bool) and a == b)
