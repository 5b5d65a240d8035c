"""Which actors lightmodel lights: the one registry, below every module that asks.

Defines
-------
lighting_of
    The :class:`lightmodel.Lighting` on an actor, or None.
bind, unbind
    Record or forget an actor's lighting (:mod:`lightmodel.lighting` does).

The registry holds weak references: a Lighting is kept alive by its renderer
observer, so closing the plotter (pyvista removes every observer of its
renderers) frees it, its backend and their references to VTK objects. The
reference renderer, ``shading="auto"`` and the exporters read it here, so none
of them imports :mod:`lightmodel.lighting`.
"""

from __future__ import annotations

import weakref
from typing import Any

__all__ = ["lighting_of", "bind", "unbind"]

# actor address -> weakref to its Lighting
_BINDINGS: dict[str, weakref.ref] = {}


def _key(actor: Any) -> str:
    return actor.GetAddressAsString("vtkObject")


def bind(actor: Any, lighting: Any) -> None:
    """Record ``lighting`` as what lightmodel put on ``actor``."""
    _BINDINGS[_key(actor)] = weakref.ref(lighting)


def unbind(actor: Any, lighting: Any) -> None:
    """Forget ``actor``'s lighting if it is ``lighting`` (or was collected)."""
    ref = _BINDINGS.get(_key(actor))
    if ref is not None and ref() in (lighting, None):
        del _BINDINGS[_key(actor)]


def lighting_of(actor: Any) -> Any:
    """The :class:`lightmodel.Lighting` lightmodel put on ``actor``, or None.

    Its ``backend`` is the one really drawing: ``"shader"``, ``"numpy"``, or
    ``"vtk"`` (left to VTK's own rendering). None after :func:`lightmodel.remove`,
    after a failed :func:`lightmodel.apply`, and once the plotter was closed.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.add_mesh(pv.Sphere())
    >>> lm.lighting_of(actor) is None
    True
    >>> lit = lm.apply(actor)
    >>> lm.lighting_of(actor) is lit
    True
    >>> pl.close()
    """
    key = _key(actor)
    ref = _BINDINGS.get(key)
    lit = None if ref is None else ref()
    if ref is not None and lit is None:
        del _BINDINGS[key]  # its plotter was closed
    if lit is None or lit.actor is not actor or lit.backend is None:
        return None
    return lit
