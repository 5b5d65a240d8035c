"""``pl.lightmodel``: lightmodel as a pyvista plotter component.

Defines
-------
LightModelComponent
    Registered as the ``lightmodel`` component of every
    :class:`pyvista.Plotter` through the ``pyvista.plotter_components`` entry
    point: ``pl.lightmodel.add_mesh(...)``, ``apply``, ``remove``, ``lights``,
    ``baked()`` and baked exports.

Exports and browser views
-------------------------
Loading this plugin installs :func:`lightmodel.export.install_export_hooks`
(see :mod:`lightmodel_pyvista`): ``pl.export_gltf``, ``pl.trame.export_html``,
``pl.trame.export_vtksz`` (and pyvista's deprecated ``pl.export_html``,
``pl.export_vtksz``), and pyvista's vtk.js Jupyter backends (``"client"``,
``"html"``, the client side of ``"trame"``) show lightmodel actors with their
current lighting baked into per-vertex colours, re-baked at every update of
the view, with one warning; plotters without lightmodel actors are serialised
as before. In ``"client"`` mode the browser moves the camera without Python,
so the highlights stay where they were for the camera of the last update.
The server modes (``"trame"``, ``"server"``) render with lightmodel's shaders
on the server and follow every camera move. trame-pyvista's live VTK.wasm
view shows VTK's own lighting (it warns). ``with pl.lightmodel.baked():``
bakes by hand, for other exporters.
"""

from __future__ import annotations

import contextlib
import inspect
import os
import weakref
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

import numpy as np
import pyvista as pv

import lightmodel as lm

__all__ = ["LightModelComponent", "APPLY_KEYWORDS"]

#: The keywords ``pl.lightmodel.add_mesh`` and ``pl.lightmodel.apply`` forward to
#: :func:`lightmodel.apply`: all of its parameters but the actor and its renderer
#: (the plotter knows it), read from its signature so that none is ever missing.
APPLY_KEYWORDS: tuple[str, ...] = tuple(
    name for name in inspect.signature(lm.apply).parameters if name not in ("actor", "renderer")
)


def _apply_parameters() -> list[inspect.Parameter]:
    return [p.replace(kind=inspect.Parameter.KEYWORD_ONLY)
            for name, p in inspect.signature(lm.apply).parameters.items() if name in APPLY_KEYWORDS]


_F = TypeVar("_F", bound=Callable[..., Any])


def _with_apply_signature(fn: _F, leading: tuple[str, ...], var_keyword: bool) -> _F:
    """Give ``fn`` the signature ``(self, *leading, <lm.apply's keywords>, [**kwargs])`` for help()."""
    params = [inspect.Parameter(n, inspect.Parameter.POSITIONAL_OR_KEYWORD) for n in ("self", *leading)]
    params += _apply_parameters()
    if var_keyword:
        params.append(inspect.Parameter("kwargs", inspect.Parameter.VAR_KEYWORD))
    fn.__dict__["__signature__"] = inspect.Signature(params)
    return fn



def _specular_colour_kw(kwargs: dict[str, Any]) -> Any:
    # pyvista 0.49's add_mesh has no specular_color; lightmodel accepts it.
    return kwargs.pop("specular_color", None)


@pv.register_plotter_component("lightmodel")
class LightModelComponent:
    """lightmodel on a plotter.

    Parameters
    ----------
    plotter : pyvista.Plotter
        Given by pyvista: ``pl.lightmodel``.

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.lightmodel.add_mesh(pv.Sphere(), color="tan", specular=0.5, backend="numpy",
    ...                                shading="gouraud")
    >>> actor in pl.lightmodel.actors
    True
    >>> pl.close()
    """

    def __init__(self, plotter: Any) -> None:
        self._plotter_ref = weakref.ref(plotter)

    # ------------------------------------------------------------------ helpers
    @property
    def _plotter(self) -> Any:
        pl = self._plotter_ref()
        if pl is None:  # pragma: no cover - plotter collected
            raise RuntimeError("the plotter of this lightmodel component is gone")
        return pl

    def _renderer_of(self, actor: Any) -> Any:
        pl = self._plotter
        for renderer in pl.renderers:
            if renderer.GetActors().IsItemPresent(actor):
                return renderer
        return pl.renderer

    # ------------------------------------------------------------------ API
    def add_mesh(self, mesh: Any, *args: Any, **kwargs: Any) -> Any:
        """``Plotter.add_mesh`` with lightmodel lighting.

        Parameters
        ----------
        mesh : pyvista.DataSet or array_like
            Anything ``Plotter.add_mesh`` takes.
        *args
            ``Plotter.add_mesh``'s positional arguments, then (keyword-only
            here) every keyword of :func:`lightmodel.apply` but ``renderer``
            (:data:`APPLY_KEYWORDS`), with its defaults: ``material`` and
            ``lights`` None (the actor's property and the plotter's lights, read
            at every render, so the add_mesh keywords ``color``, ``ambient``,
            ``diffuse``, ``specular``, ``specular_power`` and ``specular_color``
            and later changes to ``actor.prop`` apply), ``shading``,
            ``backend``, ``tolerance``, ``color_space``.
        **kwargs
            ``Plotter.add_mesh`` keywords, plus ``specular_color``.

        Returns
        -------
        pyvista.Actor

        Raises
        ------
        TypeError, ValueError
            As :func:`lightmodel.apply`; the plotter is then left without the
            actor, as it was before the call.

        Examples
        --------
        >>> import pyvista as pv
        >>> pl = pv.Plotter(off_screen=True)
        >>> actor = pl.lightmodel.add_mesh(pv.Sphere(), color="tan", color_space="linear", backend="numpy",
        ...                                shading="gouraud")
        >>> import lightmodel as lm
        >>> lm.lighting_of(actor).color_space
        'linear'
        >>> before = dict(pl.renderer.actors)
        >>> pl.lightmodel.add_mesh(pv.Cube(), shading="smooth")  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: shading='smooth' is not one of ...
        >>> dict(pl.renderer.actors) == before
        True
        >>> pl.close()
        """
        apply_kwargs = {name: kwargs.pop(name) for name in APPLY_KEYWORDS if name in kwargs}
        specular_color = _specular_colour_kw(kwargs)
        pl = self._plotter
        bars = set(pl.scalar_bars.keys())
        actor = pl.add_mesh(mesh, *args, **kwargs)
        try:
            if specular_color is not None:
                actor.prop.specular_color = specular_color
            return self.apply(actor, **apply_kwargs)
        except BaseException:  # leave the plotter as it was, then re-raise
            pl.remove_actor(actor, render=False)
            for title in set(pl.scalar_bars.keys()) - bars:
                pl.remove_scalar_bar(title, render=False)
            raise

    def apply(self, actor: Any, **kwargs: Any) -> Any:
        """Light an actor of this plotter with lightmodel (:func:`lightmodel.apply`).

        Takes every keyword of :func:`lightmodel.apply` but ``renderer`` (the
        actor's renderer in this plotter), with the same defaults. Calling it
        again on the same actor updates it in place.

        Returns
        -------
        pyvista.Actor
            ``actor``.
        """
        unknown = sorted(set(kwargs) - set(APPLY_KEYWORDS))
        if unknown:
            raise TypeError(f"pl.lightmodel.apply() got unexpected keyword(s) {', '.join(unknown)}; "
                            f"it takes {', '.join(APPLY_KEYWORDS)}")
        lm.apply(actor, renderer=self._renderer_of(actor), **kwargs)
        return actor

    def remove(self, actor: Any) -> None:
        """Restore an actor to VTK's lighting (:func:`lightmodel.remove`)."""
        lm.remove(actor)

    @property
    def actors(self) -> tuple[Any, ...]:
        """The actors of this plotter that lightmodel lights."""
        from lightmodel.export import lightmodel_actors

        return tuple(lightmodel_actors(self._plotter))

    @property
    def lights(self) -> tuple[lm.Light, ...]:
        """The plotter's (active renderer's) lights as lightmodel lights.

        As :func:`lightmodel.convert.lights_from_renderer`: a white
        ``AmbientLight`` first, camera lights and headlights in
        ``frame="camera"`` (place them with :meth:`world_lights`).
        """
        from lightmodel.convert import lights_from_renderer

        return lights_from_renderer(self._plotter.renderer)

    @property
    def world_lights(self) -> tuple[lm.Light, ...]:
        """:attr:`lights` placed in the world for the active camera."""
        from lightmodel.frames import lights_in_world

        return lights_in_world(self.lights, self._plotter.renderer.GetActiveCamera())

    def shade_actor(self, actor: Any) -> np.ndarray:
        """The current per-point colours of a lightmodel actor (NumPy model), float RGB in [0, 1]."""
        from lightmodel.export import current_colors

        return current_colors(actor)

    @contextlib.contextmanager
    def baked(self) -> Iterator[tuple[Any, ...]]:
        """Context manager: lightmodel actors show baked per-vertex colours.

        For client-side rendering and exports that carry colours, not shaders
        (see :func:`lightmodel.export.baked_plotter`).

        Examples
        --------
        >>> import pyvista as pv
        >>> pl = pv.Plotter(off_screen=True)
        >>> with pl.lightmodel.baked():
        ...     pass
        >>> pl.close()
        """
        from lightmodel.export import baked_plotter

        with baked_plotter(self._plotter) as actors:
            yield actors

    def export_gltf(self, filename: str | os.PathLike[str], *, unlit: bool = True, **kwargs: Any) -> Any:
        """``Plotter.export_gltf`` with lightmodel actors baked (see :func:`lightmodel.export.export_gltf`)."""
        from lightmodel.export import export_gltf

        return export_gltf(self._plotter, filename, unlit=unlit, **kwargs)

    add_mesh = _with_apply_signature(add_mesh, ("mesh",), var_keyword=True)
    apply = _with_apply_signature(apply, ("actor",), var_keyword=False)

    # ------------------------------------------------------------------ lifecycle
    def __plotter_close__(self) -> None:
        """Take lightmodel off this plotter's actors, releasing its render observers."""
        pl = self._plotter_ref()
        if pl is None:
            return
        for actor in self.actors:
            with contextlib.suppress(Exception):
                lm.remove(actor)

    __plotter_deep_clean__ = __plotter_close__
