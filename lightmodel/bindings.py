"""Which props lightmodel lights: the one registry, below every module that asks.

Defines
-------
lighting_of
    The :class:`lightmodel.Lighting` on a prop, or None.
bind, unbind, bound
    Record, forget or look up a prop's lighting (:mod:`lightmodel.lighting` does).

The registry is keyed by the VTK object (its address), not by the Python
wrapper, and holds each :class:`lightmodel.Lighting` strongly: ``lm.apply(prop)``
without keeping the result still leaves ``lm.lighting_of(prop)`` answering, for
every kind of prop, those left to VTK included (``backend == "vtk"``). A
Lighting holds its prop and renderer, so an address cannot be reused while it
is recorded here; it is forgotten the moment the prop leaves its renderer
(``pl.remove_actor``, ``pl.clear``, ``pl.close``, ``renderer.RemoveActor``: a
``ModifiedEvent`` of the renderer's prop collection, watched by
:mod:`lightmodel.lighting`), and by :func:`lightmodel.remove`. The reference
renderer, ``shading="auto"`` and the exporters read it here, so none of them
imports :mod:`lightmodel.lighting`.
"""

from __future__ import annotations

from typing import Any

__all__ = ["lighting_of", "bind", "unbind", "bound", "key", "count"]

# prop address -> its Lighting (strong: released when the prop leaves its renderer, or by remove)
_BINDINGS: dict[str, Any] = {}


def key(prop: Any) -> str:
    """The registry's key for ``prop``: the address of its VTK object."""
    return prop.GetAddressAsString("vtkObject")


def bind(prop: Any, lighting: Any) -> None:
    """Record ``lighting`` as what lightmodel put on ``prop``."""
    _BINDINGS[key(prop)] = lighting


def unbind(prop: Any, lighting: Any) -> None:
    """Forget ``prop``'s lighting if it is ``lighting``."""
    k = key(prop)
    if _BINDINGS.get(k) is lighting:
        del _BINDINGS[k]


def count() -> int:
    """How many props hold a binding now (the soak's measure of what is left behind)."""
    return len(_BINDINGS)


def bound(address: str) -> Any:
    """The Lighting recorded for the VTK object at ``address`` (suspended ones included), or None."""
    return _BINDINGS.get(address)


def lighting_of(prop: Any) -> Any:
    """The :class:`lightmodel.Lighting` lightmodel put on ``prop``, or None.

    Its ``backend`` is the one really drawing: ``"shader"``, ``"numpy"``, or
    ``"vtk"`` (left to VTK's own rendering: PBR actors, text, volumes...). It
    answers as long as the prop is in the renderer it was lit in, whether or
    not the caller kept :func:`lightmodel.apply`'s return value. None after
    :func:`lightmodel.remove`, after a failed :func:`lightmodel.apply`, and
    once the prop left its renderer (``pl.remove_actor``, ``pl.clear``,
    ``pl.close``): an actor added back with ``pl.add_actor`` is drawn by VTK
    until :func:`lightmodel.apply` is called again.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.add_mesh(pv.Sphere())
    >>> lm.lighting_of(actor) is None
    True
    >>> _ = lm.apply(actor)
    >>> lm.lighting_of(actor).backend
    'shader'
    >>> _ = pl.remove_actor(actor)
    >>> lm.lighting_of(actor) is None
    True
    >>> pl.close()
    """
    lit = _BINDINGS.get(key(prop))
    if lit is None or lit.backend is None:
        return None
    return lit
