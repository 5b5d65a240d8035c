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
Loading this plugin installs :func:`lightmodel.export.install_export_hooks`:
``pl.export_gltf``, ``pl.export_html`` and ``pl.export_vtksz`` of a plotter
with lightmodel actors bake those actors' current lighting into per-vertex
colours for the export and warn once (see :mod:`lightmodel.export`), so what
is shared looks like what was seen; plotters without lightmodel actors export
as before. ``pl.lightmodel.export_gltf(...)`` is the same call.
For pyvista's client-side notebook rendering use ``with pl.lightmodel.baked():
pl.show(jupyter_backend="client")``.
"""

from __future__ import annotations

import contextlib
import weakref

import pyvista as pv

__all__ = ["LightModelComponent"]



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
        from lightmodel.export import install_export_hooks

        install_export_hooks()
        self._plotter_ref = weakref.ref(plotter)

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
            if renderer.GetActors().IsItemPresent(actor):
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

    def apply(self, actor, material=None, lights=None, shading="phong", backend="auto"):
        """Light an actor of this plotter with lightmodel (:func:`lightmodel.apply`).

        Calling it again on the same actor updates it in place.

        Returns
        -------
        pyvista.Actor
            ``actor``.
        """
        import lightmodel as lm

        lm.apply(actor, material=material, lights=lights, shading=shading, backend=backend,
                 renderer=self._renderer_of(actor))
        return actor

    def remove(self, actor):
        """Restore an actor to VTK's lighting (:func:`lightmodel.remove`)."""
        import lightmodel as lm

        lm.remove(actor)

    @property
    def actors(self) -> tuple:
        """The actors of this plotter that lightmodel lights."""
        from lightmodel.export import lightmodel_actors

        return tuple(lightmodel_actors(self._plotter))

    @property
    def lights(self) -> tuple:
        """The plotter's (active renderer's) lights as lightmodel lights.

        As :func:`lightmodel.convert.lights_from_renderer`: a white
        ``AmbientLight`` first, camera lights and headlights in
        ``frame="camera"`` (place them with :meth:`world_lights`).
        """
        from lightmodel.convert import lights_from_renderer

        return lights_from_renderer(self._plotter.renderer)

    @property
    def world_lights(self) -> tuple:
        """:attr:`lights` placed in the world for the active camera."""
        from lightmodel.frames import lights_in_world

        return lights_in_world(self.lights, self._plotter.renderer.GetActiveCamera())

    def shade_actor(self, actor):
        """The current per-point colours of a lightmodel actor (NumPy model), float RGB in [0, 1]."""
        from lightmodel.export import current_colors

        return current_colors(actor)

    @contextlib.contextmanager
    def baked(self):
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

    def export_gltf(self, filename, *, unlit: bool = True, **kwargs):
        """``Plotter.export_gltf`` with lightmodel actors baked (see :func:`lightmodel.export.export_gltf`)."""
        from lightmodel.export import export_gltf

        return export_gltf(self._plotter, filename, unlit=unlit, **kwargs)

    # ------------------------------------------------------------------ lifecycle
    def __plotter_close__(self):
        """Take lightmodel off this plotter's actors, releasing its render observers."""
        import lightmodel as lm

        pl = self._plotter_ref()
        if pl is None:
            return
        for actor in self.actors:
            with contextlib.suppress(Exception):
                lm.remove(actor)

    __plotter_deep_clean__ = __plotter_close__
