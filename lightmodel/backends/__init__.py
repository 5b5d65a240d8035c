"""Backends that put the lighting model on an actor.

Defines
-------
Backend
    The protocol every backend implements (``name``, ``shadings``, attaching
    in the constructor, ``update``, ``detach``).
BackendUnavailable
    Raised by a backend that cannot work for an actor (the reason in words);
    ``lm.apply(..., backend="auto")`` then falls back to the NumPy backend.
VtkBackend
    The backend that changes nothing: VTK's own rendering, for the kinds of
    actor lightmodel does not light.

The protocol, used by :mod:`lightmodel.lighting`::

    backend = Backend(actor, renderer, material, lights, shading, color_space=...)
    backend.update(material, lights, shading)   # apply again, in place
    backend.detach()                            # restore the actor exactly

Constructing a backend attaches it, and is one step: it either completes, or
undoes everything it did (mapper, property, renderer actors, observers) and
raises. ``detach`` restores the actor exactly and may be called twice.
"""

from __future__ import annotations

from typing import Any, ClassVar, Protocol


class BackendUnavailable(RuntimeError):
    """This backend cannot light this actor (the message says why)."""


class Backend(Protocol):
    """What :class:`lightmodel.Lighting` needs of a backend."""

    #: ``"shader"``, ``"numpy"`` or ``"vtk"``.
    name: ClassVar[str]
    #: The shading modes it draws (empty: it draws VTK's own picture, whatever is asked).
    shadings: ClassVar[tuple[str, ...]]
    #: Whether it draws lightmodel's lighting (False: VTK's own lighting, unchanged).
    lights_actor: ClassVar[bool]
    #: Whether it draws through a mapper and property of its own (the user's are kept aside).
    own_mapper: ClassVar[bool]
    #: Whether ``update`` takes ``shadow_index`` (it samples VTK's shadow maps).
    samples_shadows: ClassVar[bool]
    #: Whether, with ``backend="auto"``, what it refuses to draw (:class:`BackendUnavailable`) is left
    #: to the NumPy backend.
    numpy_fallback: ClassVar[bool]
    attached: bool

    def update(self, material: Any, lights: Any, shading: str | None = None, **kw: Any) -> None:
        """Use new values (and shading) in place; raise and stay as it was if it cannot."""

    def detach(self) -> None:
        """Remove everything the backend added; the actor draws as VTK's own again."""


class VtkBackend:
    """VTK's own rendering, unchanged: what lightmodel shows for kinds it does not light.

    Parameters
    ----------
    actor : vtkProp3D
        The actor (kept only to report on it).
    reason : str
        Why lightmodel leaves it to VTK (the kind), for ``repr``.

    Examples
    --------
    >>> VtkBackend(None, "a PBR actor").name
    'vtk'
    """

    name: ClassVar[str] = "vtk"
    shadings: ClassVar[tuple[str, ...]] = ()
    lights_actor: ClassVar[bool] = False
    own_mapper: ClassVar[bool] = False
    samples_shadows: ClassVar[bool] = False
    numpy_fallback: ClassVar[bool] = False

    def __init__(self, actor: Any, reason: str) -> None:
        self.reason = reason
        self.attached = True

    def update(self, material: Any, lights: Any, shading: str | None = None, **kw: Any) -> None:
        """Nothing to update: VTK draws the actor."""

    def detach(self) -> None:
        """Nothing to restore."""
        self.attached = False

    def __repr__(self) -> str:
        return f"<VtkBackend: {self.reason}>"


__all__ = ["Backend", "BackendUnavailable", "VtkBackend"]
