"""Warnings that point at the user's line, however deep lightmodel is called from.

Defines
-------
warn
    ``warnings.warn`` with the stack level of the first frame outside
    lightmodel, its pyvista plugin, pyvista, VTK and trame: a warning raised
    while trame serialises a view, or in a render observer, names the line of
    the user's script that led there.

Python 3.12's ``skip_file_prefixes`` does the same by file name; this works
by module name on every supported Python.
"""

from __future__ import annotations

import sys
import warnings
from types import FrameType

__all__ = ["warn", "INTERNAL"]

#: Top-level packages whose frames are never "the user's line".
INTERNAL = frozenset({"lightmodel", "lightmodel_pyvista", "pyvista", "vtk", "vtkmodules", "trame", "trame_vtk",
                      "trame_pyvista", "trame_client", "trame_server", "wslink", "importlib", "contextlib",
                      "functools"})


def _stacklevel() -> int:
    """The ``stacklevel``, for ``warnings.warn`` in :func:`warn`, of the first frame outside :data:`INTERNAL`."""
    frame: FrameType | None = sys._getframe(2)  # the caller of warn()
    level = 2
    while frame is not None and str(frame.f_globals.get("__name__", "")).split(".")[0] in INTERNAL:
        frame = frame.f_back
        level += 1
    return level if frame is not None else 2


def warn(message: str, category: type[Warning] = RuntimeWarning) -> None:
    """Warn with ``message``, attributed to the first line outside lightmodel, pyvista, VTK and trame.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     warn("lightmodel: an example")
    >>> caught[0].category.__name__, str(caught[0].message)
    ('RuntimeWarning', 'lightmodel: an example')
    """
    warnings.warn(message, category, stacklevel=_stacklevel())
