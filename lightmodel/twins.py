"""Baked twins: what a vtk.js page without WebGL2 draws in place of a live lightmodel actor.

lightmodel's code for vtk.js (:mod:`lightmodel.webgl`) is GLSL ES 3.00. vtk.js
chooses WebGL2 or WebGL1 when the page opens, long after the export, and a
browser without WebGL2 compiles none of lightmodel's code; the actor would show
vtk.js's own lighting. trame-vtk's views (the ``"client"`` Jupyter backend,
the client side of a trame app) fall back to WebGL1 that way. So every scene
such a view receives carries, beside each live actor, its bake as a second
actor (its *twin*), and the two are told apart by the context itself:

* the live actor's vertex stage puts every vertex outside the clip volume
  when ``__VERSION__ < 300`` (WebGL1), so it draws nothing there (only where
  its twin is in the scene: :func:`lightmodel.webgl.replacements`'s
  ``twinned``);
* the twin is the actor as :func:`lightmodel.export.baked` shows it (the same
  mesh and matrix, the baked per-vertex colours, unlit), and its vertex stage
  does the same when ``__VERSION__ >= 300``.

WebGL2 draws the live actor only, WebGL1 the bake only: never both, and no
depth fighting. Standalone exports (``export_html``, ``export_vtksz``, the
``"html"`` backend) carry no twin: trame-vtk's viewer for them opens WebGL2
only and draws nothing without it (:mod:`lightmodel.export` leaves twins out
inside ``get_standalone_state``). The twin shares the actor's points, cells and normals, which
trame-vtk stores once per content hash, so a page grows by the colour array
(3 bytes a point before compression). It is added to the actor's renderer for
the serialisation only and taken out after it (the renderer's props are as
they were), and kept between serialisations with the actor's
:class:`lightmodel.Lighting` (a weak key), so a client-mode view that is
updated sees the same twin with new colours; :func:`lightmodel.remove` drops
it.

Where the twin differs from the live actor: it is the bake, so what baking
does not carry (see :mod:`lightmodel.export`: per-vertex colours, cell scalars
averaged to the points, flat shading shown smooth, a lookup table's alpha and
``InterpolateScalarsBeforeMapping`` not kept) it does not either; and it is not
pickable (a pick in a WebGL1 view finds no lightmodel actor).

Defines
-------
twins
    Context manager: the live lightmodel actors of a scene have their twins
    in their renderers for the duration of the block.
"""

from __future__ import annotations

import contextlib
import weakref
from collections.abc import Iterator, Mapping
from typing import Any

from .bake import actor_colors, baked_copy, show_colors

__all__ = ["twins"]

_TWINS: weakref.WeakKeyDictionary[Any, Any] = weakref.WeakKeyDictionary()

#: Above 0 while a twin goes into or out of a renderer: :mod:`lightmodel.lighting`'s watchers of the
#: renderer's props ignore those changes (no lit actor leaves; without it each of N twins placed
#: woke N watchers, each scanning the renderer's N actors).
PLACING = 0


def forget(lit: Any) -> None:
    """Drop the twin kept for ``lit`` (a :class:`lightmodel.Lighting` being removed)."""
    _TWINS.pop(lit, None)


def _place(renderer: Any, twin: Any, add: bool) -> None:
    global PLACING
    PLACING += 1
    try:
        if add:
            renderer.AddViewProp(twin)
        else:
            renderer.RemoveViewProp(twin)
    finally:
        PLACING -= 1


def _twin(actor: Any, lit: Any) -> Any:
    """The twin of ``actor`` (lit by ``lit``), made or refilled with the actor's current bake."""
    import vtk

    from .plumbing import mapper_input
    from .transforms import vtk_to_numpy_matrix

    mapper = actor.GetMapper()
    twin = _TWINS.get(lit)
    if twin is None or twin.GetMapper().GetClassName() != mapper.GetClassName():
        twin = vtk.vtkActor()
        twin.SetMapper(mapper.NewInstance())
        twin.SetProperty(vtk.vtkProperty())
        twin.PickableOff()
        _TWINS[lit] = twin
    rgb = actor_colors(actor, lit.renderer, lit.given_material, lit.given_lights, color_space=lit.color_space)
    twin_mapper, prop = twin.GetMapper(), twin.GetProperty()
    twin_mapper.ShallowCopy(mapper)  # lookup table, scalar range, clipping planes...: then the bake's settings
    prop.DeepCopy(actor.GetProperty())
    show_colors(twin_mapper, prop, baked_copy(twin, mapper_input(mapper), rgb))
    twin.SetTexture(actor.GetTexture())
    m = vtk.vtkMatrix4x4()
    m.DeepCopy(vtk_to_numpy_matrix(actor.GetMatrix()).ravel())  # position, orientation, scale, user matrix
    twin.SetUserMatrix(m)
    twin.SetVisibility(actor.GetVisibility())
    for flag in ("UseBounds", "Dragable", "ForceOpaque", "ForceTranslucent"):  # what trame serialises of a prop
        getattr(twin, f"Set{flag}")(getattr(actor, f"Get{flag}")())
    return twin


@contextlib.contextmanager
def twins(found: Mapping[Any, Any]) -> Iterator[tuple[Any, ...]]:
    """The live ones of the lightmodel actors ``found`` have their baked twins beside them in the block.

    Parameters
    ----------
    found : dict
        ``{actor: Lighting}`` (:func:`lightmodel.export.lightmodel_actors`);
        the actors :func:`lightmodel.webgl.why_baked` accepts get twins.

    Yields
    ------
    tuple of vtkActor
        The twins added (:mod:`lightmodel.webgl` gives their mappers the code
        that hides them where WebGL2 draws the live actor).

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.add_mesh(pv.Sphere())
    >>> _ = lm.apply(actor)
    >>> from lightmodel.export import lightmodel_actors
    >>> with twins(lightmodel_actors(pl)) as added:
    ...     len(added), pl.renderer.GetViewProps().GetNumberOfItems()
    (1, 2)
    >>> pl.renderer.GetViewProps().GetNumberOfItems()
    1
    >>> pl.close()
    """
    from . import webgl

    added: list[tuple[Any, Any, Any]] = []
    try:
        for actor, lit in found.items():
            # not serialised (hidden), nothing to draw (an empty mesh), or carried baked already
            if not actor.GetVisibility() or _points(actor) == 0 or webgl.why_baked(actor, lit) is not None:
                continue
            present = _TWINS.get(lit)
            if present is not None and lit.renderer.HasViewProp(present):
                continue  # an enclosing block put it there and takes it out
            twin = _twin(actor, lit)
            _place(lit.renderer, twin, add=True)
            added.append((actor, lit.renderer, twin))
            webgl.mark_twin(twin, actor)
        yield tuple(t for *_, t in added)
    finally:
        for actor, renderer, twin in reversed(added):
            webgl.mark_twin(twin, actor, present=False)
            _place(renderer, twin, add=False)


def _points(actor: Any) -> int:
    from .plumbing import mapper_input

    data = mapper_input(actor.GetMapper())
    return 0 if data is None or not hasattr(data, "GetNumberOfPoints") else int(data.GetNumberOfPoints())
