"""Baking: an actor's current lightmodel lighting as per-vertex colours, shown unlit.

Every consumer that cannot run lightmodel's shaders (exports for viewers,
vtk.js pages without WebGL2, the glTF file) gets the actor's current lighting
evaluated with the NumPy model (:func:`lightmodel.shade`) at the points of
its mesh, for the renderer's camera, as RGB colours. :mod:`lightmodel.export`
says when and where; this module holds how.

Defines
-------
actor_colors
    The colours an actor's points have right now (world-space points and
    normals, the renderer's camera, its material and lights).
baked
    Context manager: the given actors show baked colours, unlit, and are
    restored exactly on exit.
baked_copy, show_colors
    The pieces of :func:`baked`: the shown copy of a mesh (one per actor,
    refilled at every bake) and the mapper and property settings that show
    a colour array as it is, unlit.
BAKED_ARRAY
    The name of the point array of baked colours.

Where baking is not exact: see :mod:`lightmodel.export`.
"""

from __future__ import annotations

import contextlib
import weakref
from collections.abc import Callable, Iterable, Iterator, Mapping
from typing import TYPE_CHECKING, Any, cast

import numpy as np

if TYPE_CHECKING:
    from .scene import Light, Material

__all__ = ["actor_colors", "baked", "baked_copy", "show_colors", "BAKED_ARRAY", "SENTINEL"]

#: Name of the point array holding baked colours during an export.
BAKED_ARRAY = "lightmodel_baked"

# A base colour no user picks by chance: marks baked actors' glTF materials.
SENTINEL = (1.0, 1.0, 1.0 - 2.0**-19)


def _mapped_point_colors(actor: Any, data: Any) -> np.ndarray | None:
    """Per-point RGB in [0, 1] that the mapper's scalars give, or None."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    from .convert import scalars_shown

    if not scalars_shown(actor):
        return None
    mapper = actor.GetMapper()
    flag = vtk.reference(0)
    arr = vtk.vtkAbstractMapper.GetScalars(
        data, mapper.GetScalarMode(), mapper.GetArrayAccessMode(), mapper.GetArrayId(), mapper.GetArrayName(), flag
    )
    if mapper.GetColorMode() == 0 and arr.GetDataType() == vtk.VTK_UNSIGNED_CHAR:  # default mode, RGB(A) bytes
        rgba = vtk_to_numpy(arr).reshape(arr.GetNumberOfTuples(), -1)
        rgb = rgba[:, :3] / 255.0 if rgba.shape[1] >= 3 else np.repeat(rgba[:, :1] / 255.0, 3, axis=1)
    else:
        lut = mapper.GetLookupTable()
        if lut is None:
            return None
        colours = lut.MapScalars(arr, mapper.GetColorMode(), -1)
        rgb = vtk_to_numpy(colours)[:, :3] / 255.0
    if int(flag):  # cell scalars: average to the points
        import pyvista as pv

        tmp = pv.wrap(data).copy(deep=False)
        tmp.clear_data()
        tmp.cell_data["_c"] = rgb
        rgb = np.asarray(tmp.cell_data_to_point_data().point_data["_c"])
    return np.clip(rgb, 0.0, 1.0)


def actor_colors(actor: Any, renderer: Any, material: Material | None = None,
                 lights: Light | Iterable[Light] | None = None, *, two_sided: bool = False,
                 color_space: str = "srgb") -> np.ndarray:
    """The colours of an actor's points under lightmodel, for the current camera.

    Parameters
    ----------
    actor : pyvista.Actor or vtkActor
        An actor with a dataset mapper.
    renderer : pyvista.Renderer or vtkRenderer
        Gives the camera and, when ``lights`` is None, the lights.
    material : Material, optional
        Default: the actor's property (:func:`lightmodel.convert.material_from_actor`).
    lights : sequence of Light, optional
        Default: the renderer's lights (:func:`lightmodel.convert.lights_from_renderer`).
        Camera-frame lights are placed by the renderer's camera.
    two_sided : bool, optional
        Flip the normals of vertices facing away from the eye (VTK lights
        back faces that way); right for what the camera sees now, wrong once
        a viewer turns the model. Default False.
    color_space : {"srgb", "linear"}, optional
        As :func:`lightmodel.shade`; the actor's own setting when baking.

    Returns
    -------
    ndarray, shape (n_points, 3)
        RGB in [0, 1], for the points of the mapper's input.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.add_mesh(pv.Sphere(), color="white")
    >>> c = actor_colors(actor, pl.renderer, lights=[lm.DirectionalLight((0, 0, -1), frame="camera")])
    >>> c.shape
    (842, 3)
    >>> pl.close()
    """
    import pyvista as pv

    from .convert import lights_from_renderer, mapper_input, material_from_actor
    from .frames import lights_in_world
    from .model import shade
    from .plumbing import point_normals
    from .transforms import normal_matrix, vtk_to_numpy_matrix

    data = pv.wrap(mapper_input(actor.GetMapper()))
    if material is None:
        material = material_from_actor(actor)
    if lights is None:
        lights = lights_from_renderer(renderer)
    camera = renderer.GetActiveCamera()
    lights = lights_in_world(lights, camera)
    m = vtk_to_numpy_matrix(actor.GetMatrix())
    pts = np.asarray(data.points, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]
    normals = point_normals(data)
    nrm = np.asarray(normals, dtype=np.float64) @ normal_matrix(m, name="the actor's matrix").T
    if camera.GetParallelProjection():
        view_direction = np.subtract(camera.GetFocalPoint(), camera.GetPosition())
        eye = None
        towards_eye = -view_direction[None, :]
    else:
        eye = np.asarray(camera.GetPosition(), dtype=float)
        view_direction = None
        towards_eye = eye - pts
    if two_sided:
        back = np.einsum("ij,ij->i", nrm, towards_eye) < 0
        nrm[back] *= -1
    colours = _mapped_point_colors(actor, data)
    return shade(pts, nrm, material, lights, eye, view_direction=view_direction, colors=colours,
                 color_space=color_space)



@contextlib.contextmanager
def baked(actors: Mapping[Any, tuple[Any, ...]] | Iterable[Any],
          renderer_of: Callable[[Any], Any] | None = None) -> Iterator[None]:
    """Show lightmodel actors with their current lighting baked into colours.

    Parameters
    ----------
    actors : dict or sequence
        ``{actor: (material, lights, renderer)}`` (material/lights None: from
        the actor's property and the renderer's lights), or a sequence of
        actors with ``renderer_of(actor)`` giving each one's renderer.
    renderer_of : callable, optional
        Needed when ``actors`` is a sequence.

    While inside, each actor's mapper shows a copy of its input with a
    ``lightmodel_baked`` RGB point array as direct colours, and its property is
    unlit with a white base colour; everything (input, mapper settings,
    property) is restored on exit, even after an exception.

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.add_mesh(pv.Sphere())
    >>> with baked([actor], lambda a: pl.renderer):
    ...     actor.mapper.GetArrayName()
    'lightmodel_baked'
    >>> actor.mapper.GetArrayName() == 'lightmodel_baked'
    False
    >>> pl.close()
    """

    if not isinstance(actors, dict):
        actors = {a: (None, None, cast(Callable[[Any], Any], renderer_of)(a)) for a in actors}
    saved: list[tuple[Any, dict[str, Any]]] = []
    try:
        for actor, (material, lights, renderer, *rest) in actors.items():
            color_space = rest[0] if rest else "srgb"
            from .convert import mapper_input

            mapper = actor.GetMapper()
            prop = actor.GetProperty()
            data = mapper_input(mapper)
            rgb = actor_colors(actor, renderer, material, lights, color_space=color_space)
            copy = baked_copy(actor, data, rgb)
            state = dict(
                input=data,
                # keep the producer itself alive, not just its output port
                producer=(mapper.GetInputAlgorithm(), mapper.GetInputConnection(0, 0).GetIndex())
                if mapper.GetNumberOfInputConnections(0) and mapper.GetInputAlgorithm() is not None
                else None,
                mapper={name: getattr(mapper, "Get" + name)() for name in _MAPPER_SETTINGS},
                prop={name: getattr(prop, "Get" + name)() for name in _PROPERTY_SETTINGS},
            )
            saved.append((actor, state))
            show_colors(mapper, prop, copy)
        yield
    finally:
        for actor, s in reversed(saved):
            mapper, prop = actor.GetMapper(), actor.GetProperty()
            if s["producer"] is not None:
                algorithm, port = s["producer"]
                mapper.SetInputConnection(algorithm.GetOutputPort(port))
            else:
                mapper.SetInputData(s["input"])
            for obj, settings in ((mapper, s["mapper"]), (prop, s["prop"])):
                for name, value in settings.items():
                    getattr(obj, "Set" + name)(value)


#: What showing baked colours changes on the mapper and the property, put back on exit (Get/Set names)
_MAPPER_SETTINGS = ("ScalarVisibility", "ScalarMode", "ColorMode", "ArrayName", "ArrayAccessMode",
                    "InterpolateScalarsBeforeMapping")
_PROPERTY_SETTINGS = ("Lighting", "DiffuseColor", "Ambient", "Diffuse", "Specular")


# One shown copy per actor, refilled at every bake: a vtk.js view that is updated
# sees the same dataset (same id) with a new colour array, not a new object per update.
_COPIES: weakref.WeakKeyDictionary[Any, Any] = weakref.WeakKeyDictionary()


def baked_copy(owner: Any, data: Any, rgb: np.ndarray) -> Any:
    """A shallow copy of ``data`` with ``rgb`` (in [0, 1]) as its :data:`BAKED_ARRAY` (bytes).

    One copy per ``owner`` (an actor), refilled at every bake.
    """
    import pyvista as pv

    copy = _COPIES.get(owner)
    if copy is None or copy.GetClassName() != data.GetClassName():
        copy = pv.wrap(data.NewInstance())
        _COPIES[owner] = copy
    copy.ShallowCopy(data)
    copy.point_data[BAKED_ARRAY] = np.round(rgb * 255).astype(np.uint8)
    return copy


def show_colors(mapper: Any, prop: Any, data: Any) -> None:
    """``mapper`` shows ``data``'s :data:`BAKED_ARRAY` as it is, and ``prop`` is unlit with the
    :data:`SENTINEL` base colour (the settings :func:`baked` restores on exit)."""
    mapper.SetInputData(data)
    mapper.ScalarVisibilityOn()
    mapper.SetScalarModeToUsePointFieldData()
    mapper.SelectColorArray(BAKED_ARRAY)
    mapper.SetColorModeToDirectScalars()
    mapper.InterpolateScalarsBeforeMappingOff()
    prop.SetLighting(False)
    prop.SetDiffuseColor(SENTINEL)
    prop.SetAmbient(0.0)
    prop.SetDiffuse(1.0)
    prop.SetSpecular(0.0)
