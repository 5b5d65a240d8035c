"""Backends that put the lighting model on an actor.

Defines
-------
BackendUnavailable
    Raised by a backend that cannot work for an actor (the reason in words);
    ``lm.apply(..., backend="auto")`` then falls back to the NumPy backend.

Every backend has the same small interface, used by :mod:`lightmodel.lighting`::

    backend = Backend(actor, renderer, material, lights, shading)
    backend.update(material, lights, shading)   # apply again, in place
    backend.detach()                            # restore the actor exactly
"""


class BackendUnavailable(RuntimeError):
    """This backend cannot light this actor (the message says why)."""


__all__ = ["BackendUnavailable"]
