"""The closed sets of options lightmodel accepts, in one place.

Defines
-------
Shading, SHADINGS
    What :func:`lightmodel.apply` accepts for ``shading``: ``"vtk"`` (the
    default: what VTK draws for the property's interpolation), ``"phong"``
    (per fragment), ``"gouraud"`` (per vertex), ``"flat"`` (per face) and
    ``"auto"`` (the cheapest of flat, Gouraud and Phong within a ΔE tolerance).
DRAWN_SHADINGS
    The shadings a backend draws (``"auto"`` resolved first).
MODEL_SHADINGS
    The shadings the reference renderer and the gallery compare (the model's
    three modes).
Backend, BACKENDS
    ``"auto"``, ``"shader"``, ``"numpy"``.
ColorSpace, COLOR_SPACES
    ``"srgb"`` (light display values, as VTK) or ``"linear"``.
SpecularModel, SPECULAR_MODELS
    A material's specular lobe: ``"phong"`` (``max(V·R, 0)^ns``) or ``"blinn"``
    (``max(N·H, 0)^ns`` with the half vector H = unit(L + V)).

Every other module, the CLI, scene files and the plugin read these tuples;
none keeps its own copy.

Examples
--------
>>> from lightmodel.options import SHADINGS, check_choice
>>> SHADINGS
('vtk', 'phong', 'gouraud', 'flat', 'auto')
>>> check_choice("smooth", "shading", SHADINGS)
Traceback (most recent call last):
...
ValueError: shading='smooth' is not one of 'vtk', 'phong', 'gouraud', 'flat', 'auto'
"""

from __future__ import annotations

from typing import Literal, get_args

__all__ = ["Shading", "SHADINGS", "DRAWN_SHADINGS", "MODEL_SHADINGS", "Backend", "BACKENDS", "ColorSpace",
           "COLOR_SPACES", "SpecularModel", "SPECULAR_MODELS", "check_choice"]

Shading = Literal["vtk", "phong", "gouraud", "flat", "auto"]
SHADINGS: tuple[str, ...] = get_args(Shading)
#: What a backend draws: ``"auto"`` is resolved to one of these before.
DRAWN_SHADINGS: tuple[str, ...] = ("vtk", "phong", "gouraud", "flat")
#: The model's three shading modes (reference images, gallery panels).
MODEL_SHADINGS: tuple[str, ...] = ("phong", "gouraud", "flat")

Backend = Literal["auto", "shader", "numpy"]
BACKENDS: tuple[str, ...] = get_args(Backend)

ColorSpace = Literal["srgb", "linear"]
COLOR_SPACES: tuple[str, ...] = get_args(ColorSpace)

SpecularModel = Literal["phong", "blinn"]
SPECULAR_MODELS: tuple[str, ...] = get_args(SpecularModel)


def check_choice(value: object, name: str, options: tuple[str, ...]) -> None:
    """Raise ``ValueError`` naming ``name`` and the valid options unless ``value`` is one of them."""
    if not isinstance(value, str) or value not in options:
        raise ValueError(f"{name}={value!r} is not one of {', '.join(map(repr, options))}")
