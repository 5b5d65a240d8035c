"""``pl.lightmodel``: lightmodel as a pyvista plotter component.

Defines
-------
LightModelComponent
    Registered as the ``lightmodel`` component of every
    :class:`pyvista.Plotter` through the ``pyvista.plotter_components`` entry
    point: ``pl.lightmodel.add_mesh(...)``, ``apply``, ``remove``, ``lights``,
    ``baked()`` and baked exports.

Exports
-------
Once a plotter has a lightmodel actor (added through this component), its
``export_gltf``, ``export_html`` and ``export_vtksz`` bake those actors' current
lighting into per-vertex colours for the export and warn once (see
:mod:`lightmodel.export`): what is shared looks like what was seen. Only that
plotter's methods are wrapped (on the instance, not the class), and they are
restored when the plotter closes or its last lightmodel actor is removed.
For pyvista's client-side notebook rendering use ``with pl.lightmodel.baked():
pl.show(jupyter_backend="client")``.
"""

from __future__ import annotations

import contextlib
import weakref

import pyvista as pv

__all__ = ["LightModelComponent"]

_EXPORTS = ("export_gltf", "export_html", "export_vtksz")


def _specular_colour_kw(kwargs):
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

    def __init__(self, plotter):
        self._plotter_ref = weakref.ref(plotter)
        self._actors: dict = {}  # actor -> (material, lights, renderer)
        self._wrapped = False

    # ------------------------------------------------------------------ helpers
    @property
    def _plotter(self):
        pl = self._plotter_ref()
        if pl is None:  # pragma: no cover - plotter collected
            raise RuntimeError("the plotter of this lightmodel component is gone")
        return pl

    def _renderer_of(self, actor):
        pl = self._plotter
        for renderer in pl.renderers:
            if renderer.HasViewProp(actor):
                return renderer
        return pl.renderer

    # ------------------------------------------------------------------ API
    def add_mesh(self, mesh, material=None, lights=None, shading="phong", backend="auto", **kwargs):
        """``Plotter.add_mesh`` with lightmodel lighting.

        Parameters
        ----------
        mesh : pyvista.DataSet or array_like
            Anything ``Plotter.add_mesh`` takes.
        material : lightmodel.Material, optional
            Default None: taken from the actor's property, on every render, so
            the add_mesh keywords (``color``, ``ambient``, ``diffuse``,
            ``specular``, ``specular_power``, ``specular_color``) and later
            changes to ``actor.prop`` apply. With scalars shown the colour
            comes from the mapper (see :mod:`lightmodel.convert`).
        lights : sequence of Light, optional
            Default None: the plotter's lights, on every render.
        shading : {"phong", "gouraud", "flat"}, optional
        backend : {"auto", "shader", "numpy"}, optional
        **kwargs
            ``Plotter.add_mesh`` keywords, plus ``specular_color``.

        Returns
        -------
        pyvista.Actor
        """
        specular_color = _specular_colour_kw(kwargs)
        actor = self._plotter.add_mesh(mesh, **kwargs)
        if specular_color is not None:
            actor.prop.specular_color = specular_color
        return self.apply(actor, material=material, lights=lights, shading=shading, backend=backend)

    def apply(self, actor, material=None, lights=None, shading="phong", backend="auto", **options):
        """Light an actor of this plotter with lightmodel (``lightmodel.apply``).

        Calling it again on the same actor updates it in place.

        Returns
        -------
        pyvista.Actor
            ``actor``.
        """
        import lightmodel as lm

        lm.apply(actor, material=material, lights=lights, shading=shading, backend=backend, **options)
        self._actors[actor] = (material, lights, self._renderer_of(actor))
        self._wrap_exports()
        return actor

    def remove(self, actor):
        """Restore an actor to VTK's lighting (``lightmodel.remove``)."""
        import lightmodel as lm

        lm.remove(actor)
        self._actors.pop(actor, None)
        if not self._actors:
            self._unwrap_exports()

    @property
    def actors(self) -> tuple:
        """The actors lit by lightmodel through this component."""
        return tuple(self._actors)

    @property
    def lights(self) -> tuple:
        """The plotter's (active renderer's) lights as lightmodel lights.

        As :func:`lightmodel.convert.lights_from_renderer`: a white
        ``AmbientLight`` first, camera lights and headlights in
        ``frame="camera"``.
        """
        from lightmodel.convert import lights_from_renderer

        return lights_from_renderer(self._plotter.renderer)

    def shade_actor(self, actor):
        """The current per-point colours of a lightmodel actor (NumPy model)."""
        from lightmodel.export import actor_colors

        material, lights, renderer = self._actors.get(actor, (None, None, self._renderer_of(actor)))
        return actor_colors(actor, renderer, material, lights)

    @contextlib.contextmanager
    def baked(self):
        """Context manager: lightmodel actors show baked per-vertex colours.

        For client-side rendering and exports that carry colours, not shaders.

        Examples
        --------
        >>> import pyvista as pv
        >>> pl = pv.Plotter(off_screen=True)
        >>> with pl.lightmodel.baked():
        ...     pass
        >>> pl.close()
        """
        from lightmodel.export import baked

        with baked(dict(self._actors)):
            yield

    # ------------------------------------------------------------------ exports
    def export_gltf(self, filename, *args, unlit: bool = True, **kwargs):
        """``Plotter.export_gltf`` with lightmodel actors baked (see :mod:`lightmodel.export`)."""
        from lightmodel.export import export_gltf

        pl = self._plotter
        original = lambda *a, **k: type(pl).export_gltf(pl, *a, **k)  # noqa: E731
        export_gltf(pl, filename, dict(self._actors), unlit=unlit, original=lambda f, **k: original(f, *args, **k), **kwargs)

    def _baked_call(self, name, *args, **kwargs):
        from lightmodel.export import warn_baking

        pl = self._plotter
        if self._actors:
            warn_baking(name.replace("export_", "") + " export")
        with self.baked():
            return getattr(type(pl), name)(pl, *args, **kwargs)

    def export_html(self, *args, **kwargs):
        """``Plotter.export_html`` with lightmodel actors baked."""
        return self._baked_call("export_html", *args, **kwargs)

    def export_vtksz(self, *args, **kwargs):
        """``Plotter.export_vtksz`` with lightmodel actors baked."""
        return self._baked_call("export_vtksz", *args, **kwargs)

    def _wrap_exports(self):
        if self._wrapped:
            return
        pl = self._plotter
        for name in _EXPORTS:
            pl.__dict__[name] = getattr(self, name)
        self._wrapped = True

    def _unwrap_exports(self):
        if not self._wrapped:
            return
        pl = self._plotter_ref()
        if pl is not None:
            for name in _EXPORTS:
                pl.__dict__.pop(name, None)
        self._wrapped = False

    # ------------------------------------------------------------------ lifecycle
    def __plotter_close__(self):
        """Release lightmodel's observers and state before the plotter closes."""
        import lightmodel as lm

        for actor in list(self._actors):
            with contextlib.suppress(Exception):
                lm.remove(actor)
        self._actors.clear()
        self._unwrap_exports()

    __plotter_deep_clean__ = __plotter_close__
