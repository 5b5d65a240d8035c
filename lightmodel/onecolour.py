"""Whether a rendered image shows anything of its lighting: one colour, and its likely cause, in one line.

Defines
-------
single_colour_note
    A one-line note on an image whose mesh (or the whole image) is one
    colour: black (no light switched on, or none reaching what the camera
    sees), saturated white, or the background's colour; None otherwise.

This is the one place that decides it, for ``lightmodel render`` (which
passes the pixels the mesh covers, read from the depth buffer) and for
``lightmodel gallery`` (its panels' masks). The API says nothing of it: an
image of one colour is no error, and a warning would break scripts that turn
warnings into errors.

Examples
--------
>>> import numpy as np
>>> img = np.full((6, 6, 3), 40, np.uint8)
>>> drawn = np.zeros((6, 6), bool); drawn[1:5, 1:5] = True
>>> img[drawn] = 0
>>> print(single_colour_note(img, drawn))
the mesh is one colour, #000000: no light reaches the surfaces the camera sees (behind them, or outside a spot light's cone)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from .scene import Light

__all__ = ["single_colour_note"]

#: Channels further apart than this (of 255) make two colours.
_SAME_COLOUR = 2


def single_colour_note(image: NDArray[np.uint8], drawn: NDArray[np.bool_] | None = None,
                       lights: Sequence[Light] | None = None) -> str | None:
    """One line when an image says nothing of its lighting (None otherwise), naming the likely cause.

    That is: the whole image is one colour, or every pixel of the mesh in it
    (``drawn``, without its one-pixel rim) is black, or every channel of every
    pixel of the mesh saturates (white). A mesh of one other colour (a flat
    face seen head-on) is not flagged. ``lights``: the scene's lights (None:
    pyvista's light kit, or not known), to tell "no light switched on" from
    "no light reaches".

    Examples
    --------
    >>> import numpy as np
    >>> print(single_colour_note(np.zeros((4, 4, 3), np.uint8)))
    the image is one colour, #000000: no light reaches the surfaces the camera sees (behind them, or outside a spot light's cone)
    >>> single_colour_note(np.arange(48, dtype=np.uint8).reshape(4, 4, 3)) is None
    True
    """
    import numpy as np

    rgb = np.asarray(image)[..., :3]
    if rgb.size == 0:
        return None
    flat = rgb.reshape(-1, 3)
    whole = bool(np.all(np.ptp(flat, axis=0) <= _SAME_COLOUR))
    mesh = flat
    if drawn is not None and not whole:
        inner = np.asarray(drawn, dtype=bool).copy()
        inner[1:, :] &= drawn[:-1, :]
        inner[:-1, :] &= drawn[1:, :]
        inner[:, 1:] &= drawn[:, :-1]
        inner[:, :-1] &= drawn[:, 1:]
        mesh = rgb[inner if inner.any() else np.asarray(drawn, dtype=bool)]
        if mesh.size == 0 or np.any(np.ptp(mesh, axis=0) > _SAME_COLOUR):
            return None
    colour = np.median(mesh, axis=0).round().astype(int)
    hex_ = "#" + "".join(f"{int(c):02x}" for c in colour)
    what = "the image is one colour" if whole else "the mesh is one colour"
    if np.all(colour >= 255 - _SAME_COLOUR):
        return (f"{what}, {hex_}: every value saturates (lower the lights' intensity or the material's "
                "ambient, diffuse and specular)")
    if np.all(colour <= _SAME_COLOUR) or whole:
        from .plan import light_plan
        from .scene import Material

        # no light gives a diffuse or specular term to a white surface
        if lights is not None and not light_plan(Material(diffuse=1.0, specular=1.0), lights).lit:
            cause = "no light is switched on besides ambient light (add a point, directional or spot light)"
        elif np.all(colour <= _SAME_COLOUR):
            cause = "no light reaches the surfaces the camera sees (behind them, or outside a spot light's cone)"
        else:
            cause = "the mesh is drawn in the background's colour"
        return f"{what}, {hex_}: {cause}"
    return None
