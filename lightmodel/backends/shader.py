"""The shader backend: the lighting model inside VTK's OpenGL2 polydata mapper.

Defines
-------
ShaderBackend
    Attaches lightmodel's GLSL (see :mod:`lightmodel.shaders`) to an actor as
    shader replacements and custom uniforms, refreshes the view-dependent
    uniforms before every render, and restores the actor on :meth:`detach`.
add_replacement, clear_replacements
    The one place that talks to pyvista's replacement registry
    (``actor.add_shader_replacement(..., _feature_name="lightmodel")``,
    pyvista >= 0.48), with a fallback to the raw ``vtkShaderProperty``.

How it works
------------
* Structure is compiled, values are uniforms. The variant key (shading
  mode, light kinds, which terms exist) selects the GLSL; light vectors in
  view coordinates, colours, ka/kd/ks, ns, the normal matrix and the
  projection flag are custom uniforms, so moving a light or changing a value
  never recompiles (VTK rebuilds a program only when the shader property's
  replacements or its *list* of uniforms change).
* View coordinates come from VTK's own ``MCVCMatrix`` (which folds in the
  actor's matrix and the shift/scale VTK applies to far-from-origin vertex
  buffers), so positions stay accurate 1e7 units from the origin. Normals use
  ``lm.normal_matrix`` of the actor's model-view matrix, uploaded as three
  column vectors: unlike VTK's inverse-transpose it stays finite for singular
  matrices (an actor scaled to 0 along an axis).
* Per render, a renderer ``StartEvent`` observer converts the lights to view
  coordinates with the active camera (eye at the origin; under parallel
  projection V = (0, 0, 1), where VTK would use ``normalize(-vertexVC)``).
  Lights in ``frame="camera"`` (headlights, pyvista's light kit) are first
  placed in the world for the current camera with
  :func:`lightmodel.frames.lights_in_world`; that runs only when the scene has
  camera lights, and like the rest only when the camera (its view matrix or
  its distance to the focal point, which scales camera-light positions), the
  actor's matrix or the lights changed.
* Point lights with attenuation and spot lights get per-light fall-off code
  (``glsl/falloff.glsl``); the parameters are uniforms, the spot axis in view
  coordinates is set per render like the light vectors.
* ``color_space="linear"``: colours are decoded on the CPU before they become
  uniforms, the scalar colour is decoded and the result encoded per fragment
  (see :mod:`lightmodel.shaders`).
* What the shader needs from VTK: VTK's lit shader path (a VTK light switched
  on in the renderer, the property's lighting on) for ``vertexVC``, and, for
  Phong and Gouraud, point normals in the vertex buffer. VTK uploads point
  normals only when the property's interpolation is not flat, so a flat
  property (pyvista's ``add_mesh`` default) is switched to Gouraud while
  attached, and the property's lighting is switched on; both are restored by
  :meth:`detach`. Flat shading needs neither: it takes the face normal from
  ``cross(dFdx(vertexVC), dFdy(vertexVC))``.
* Gouraud: the light sums (diffuse and specular, each per side) are
  interpolated and combined with the colour c per fragment, then clamped per
  fragment: c may come from a colour-map texture sampled per fragment
  (pyvista's default ``interpolate_before_map=True``), so the product can only
  be formed there. A NumPy per-vertex backend clamps per vertex before
  interpolation; where a channel exceeds 1 at a vertex the shader is brighter
  between the vertices (ΔE 0.25 mean on the test scene).
* Failure: VTK reports a program that does not compile through
  ``vtkOutputWindow``; the backend watches those messages during its renders,
  and on a failure of its own mapper warns once with the compiler log, calls
  ``on_failure(log)`` (``lm.apply`` switches to the NumPy backend there) or
  else detaches (back to VTK's lighting), and renders the window again, so no
  frame is left with a black or missing actor.

Limitations
-----------
* While attached, a flat property reads Gouraud and an unlit one lit (both
  put back by :meth:`detach`; a change the user makes to these two while
  attached is overwritten by detach).
* Flat shading takes the face normal from derivatives of the view position;
  cell normals of the mesh are not used.
* Only VTK's default scalar material mode (colour multiplies ambient and
  diffuse) is mirrored.
* A renderer with no VTK light switched on is refused (VTK then compiles an
  unlit shader without view coordinates): keep one VTK light on.
* Vectors shorter than ~1e-19 count as zero in the shader (float32), see
  ``glsl/common.glsl``.
* Attenuation distances are measured in view coordinates, as VTK does: equal
  to world distances for the usual rigid camera (a camera with a scaling
  model transform would scale them).
* Gouraud with ``color_space="linear"`` interpolates linear light sums and
  encodes per fragment, where the NumPy backend encodes per vertex and VTK
  interpolates display values: they differ most where neighbouring vertices
  differ most (a spot cone's hard edge on a coarse mesh: mean ΔE 0.5 on a
  40×40 sphere, 0.2 elsewhere; ``tests/test_color_space.py``).
"""

from __future__ import annotations

import re
import weakref
from collections.abc import Callable, Iterable, Sequence
from typing import Any, cast

import numpy as np

from ..frames import has_camera_lights, lights_in_world
from ..options import COLOR_SPACES, check_choice
from ..plumbing import mapper_input
from ..safemath import unit
from ..scene import DirectionalLight, HemisphereLight, Light, Material, PointLight, SpotLight, as_lights, as_material
from ..shaders import (
    DEFAULT_LOOP,
    LAYOUT,
    SHADINGS,
    UNIFORMS,
    Replacement,
    Values,
    VariantKey,
    assemble,
    light_groups,
    plan,
    uniform_values,
)
from ..transforms import normal_matrix, vtk_to_numpy_matrix
from ..userwarn import warn
from . import BackendUnavailable
from .errorwatch import WATCH as _WATCH

__all__ = ["ShaderBackend", "BackendUnavailable", "add_replacement", "clear_replacements", "FEATURE",
           "unsupported_kind", "uniform_limit", "check_light_limit", "GL_MIN_UNIFORM_COMPONENTS", "UNIFORM_RESERVE"]

#: The pyvista replacement-registry key of lightmodel's replacements.
FEATURE = "lightmodel"

_VTK_FLAT, _VTK_GOURAUD, _VTK_PBR = 0, 1, 3
#: The light arrays (see lightmodel.shaders.LAYOUT): completed with their per-render columns before a render.
_LIGHT_ARRAYS = tuple(u.name for u in UNIFORMS if u.type == "mat4[]")


# --------------------------------------------------------------------------- replacements
def add_replacement(actor: Any, stage: str, tag: str, code: str, replace_first: bool = True) -> None:
    """Register one shader replacement owned by lightmodel.

    Uses pyvista's registry when the actor has one (conflicts with other
    features raise ``ValueError`` there), else the raw vtkShaderProperty.
    """
    if hasattr(actor, "add_shader_replacement"):
        actor.add_shader_replacement(stage, tag, code, replace_first=replace_first, replace_all=False,
                                     _feature_name=FEATURE)
        return
    sp = actor.GetShaderProperty()
    add = {"vertex": sp.AddVertexShaderReplacement, "fragment": sp.AddFragmentShaderReplacement,
           "geometry": sp.AddGeometryShaderReplacement}[stage]
    add(tag, replace_first, code, False)


def clear_replacements(actor: Any, replacements: Iterable[Replacement]) -> None:
    """Remove lightmodel's replacements only (others' are kept)."""
    if hasattr(actor, "clear_shader_replacements"):
        actor.clear_shader_replacements(_feature_name=FEATURE)
        return
    sp = actor.GetShaderProperty()
    for r in replacements:
        clear = {"vertex": sp.ClearVertexShaderReplacement, "fragment": sp.ClearFragmentShaderReplacement,
                 "geometry": sp.ClearGeometryShaderReplacement}[r.stage]
        clear(r.tag, r.replace_first)


def _address(obj: Any) -> str:
    m = re.search(r"0x[0-9a-fA-F]+", obj.GetAddressAsString("vtkObject"))
    return m.group(0).lower() if m else ""


# --------------------------------------------------------------------------- support checks
def _poly_mapper_class_ok() -> bool:
    import vtk

    return vtk.vtkPolyDataMapper().GetClassName() == "vtkOpenGLPolyDataMapper"


#: Mappers whose shaders take lightmodel's replacements (a vtkDataSetMapper draws through a
#: vtkOpenGLPolyDataMapper; a composite mapper through batched OpenGL polydata mappers).
_MAPPERS = ("vtkOpenGLPolyDataMapper", "vtkDataSetMapper", "vtkCompositePolyDataMapper",
            "vtkCompositePolyDataMapper2")


def unsupported_kind(actor: Any) -> str | None:
    """What makes an actor a kind lightmodel leaves to VTK (PBR, other mappers), or None.

    These are drawn exactly as VTK draws them: :func:`lightmodel.apply` warns once,
    naming the kind, and attaches nothing.
    """
    import vtk

    if not isinstance(actor, vtk.vtkActor) or actor.IsA("vtkCubeAxesActor"):
        return f"{type(actor).__name__} (not a surface actor)"
    prop = actor.GetProperty()
    if prop is not None and prop.GetInterpolation() == _VTK_PBR:
        return "a PBR actor (physically based rendering is not the classic model)"
    mapper = actor.GetMapper()
    if mapper is None:
        return "an actor without a mapper"
    cls = mapper.GetClassName()
    if cls not in _MAPPERS:
        return f"an actor drawn by {cls}"
    return None


def _has_point_normals(mapper: Any) -> bool:
    data = mapper_input(mapper)
    if data is None:
        return False
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            block = it.GetCurrentDataObject()
            if block is not None and block.GetNumberOfPoints() and block.GetPointData().GetNormals() is None:
                return False
            it.GoToNextItem()
        return True
    return data.GetPointData() is not None and data.GetPointData().GetNormals() is not None


def _vtk_light_on(renderer: Any) -> bool:
    lights = renderer.GetLights()
    n = lights.GetNumberOfItems()
    return any(lights.GetItemAsObject(i).GetSwitch() for i in range(n)) or (
        n == 0 and bool(renderer.GetAutomaticLightCreation()))


#: GL_MAX_FRAGMENT_UNIFORM_COMPONENTS and GL_MAX_VERTEX_UNIFORM_COMPONENTS, and the minimum both
#: have in every OpenGL 3.2 context (the limit used before a window's first render)
_GL_MAX_UNIFORM_COMPONENTS = {"fragment": 0x8B49, "vertex": 0x8B4A}
GL_MIN_UNIFORM_COMPONENTS = 1024
#: uniform components left to VTK's own uniforms (matrices, its lights, colours) and lightmodel's others
UNIFORM_RESERVE = 512
_LIMITS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def uniform_limit(renderer: Any, stage: str = "fragment") -> tuple[int, str]:
    """How many uniform components a ``stage`` shader may declare in ``renderer``'s window.

    Returns ``(components, where)``: the context's own limit once the window has
    rendered, else the OpenGL 3.2 minimum (1024), which every context allows.
    """
    win = None if renderer is None else renderer.GetRenderWindow()
    if win is None or win.GetNeverRendered():
        return GL_MIN_UNIFORM_COMPONENTS, "the OpenGL minimum, before the window's first render"
    cached = _LIMITS.get(win)
    if cached is None or stage not in cached:
        win.MakeCurrent()
        out = [0, 0, 0, 0]
        win.GetState().vtkglGetIntegerv(_GL_MAX_UNIFORM_COMPONENTS[stage], out)
        cached = dict(cached or {}, **{stage: int(out[0]) or GL_MIN_UNIFORM_COMPONENTS})
        _LIMITS[win] = cached
    name = "GL_MAX_FRAGMENT_UNIFORM_COMPONENTS" if stage == "fragment" else "GL_MAX_VERTEX_UNIFORM_COMPONENTS"
    return cached[stage], f"this context's {name}"


def check_light_limit(key: VariantKey, renderer: Any) -> None:
    """Refuse a variant whose light arrays do not fit the context's uniform components.

    Each light is one mat4 (16 components), a light with fall-off two; the
    arrays live in the fragment shader (the vertex shader for Gouraud).
    """
    stage = "vertex" if key.shading == "gouraud" else "fragment"
    need = sum(len(idx) * LAYOUT[g][1] * 16 for g, idx in light_groups(key).items())
    limit, where = uniform_limit(renderer, stage)
    if need > limit - UNIFORM_RESERVE:
        raise BackendUnavailable(
            f"{len(key.lights)} lights need {need} {stage}-shader uniform components; {where} is {limit}, of "
            f"which {UNIFORM_RESERVE} are left to VTK: at most {(limit - UNIFORM_RESERVE) // 16} point or "
            "directional lights (half as many with fall-off) per actor on the shader backend")


def _check_actor(actor: Any, renderer: Any, shading: str, own_lights: bool = False) -> Any:
    """Raise BackendUnavailable with the reason when the shader path cannot work."""
    import vtk

    if shading not in SHADINGS:
        raise ValueError(f"shading must be one of {', '.join(map(repr, SHADINGS))}, got {shading!r}")
    if not isinstance(actor, vtk.vtkActor):
        raise BackendUnavailable(f"the shader backend needs a vtkActor, got {type(actor).__name__}")
    sp = actor.GetShaderProperty()
    if sp is None or not sp.IsA("vtkOpenGLShaderProperty"):
        raise BackendUnavailable("this VTK build has no OpenGL2 shader property (vtkOpenGLShaderProperty)")
    kind = unsupported_kind(actor)
    if kind is not None:
        raise BackendUnavailable(f"the shader backend does not light {kind}")
    mapper = actor.GetMapper()
    if mapper.GetClassName() == "vtkDataSetMapper" and not _poly_mapper_class_ok():
        raise BackendUnavailable("this VTK build's polydata mapper does not take shader replacements "
                                 f"({vtk.vtkPolyDataMapper().GetClassName()})")
    if own_lights and renderer is not None and not _vtk_light_on(renderer):
        raise BackendUnavailable(
            "the renderer has no VTK light switched on, so VTK compiles an unlit shader without the view "
            "coordinates lightmodel's own lights need (keep one VTK light on; lightmodel's lights replace its "
            "effect on this actor)")
    if shading in ("phong", "gouraud") and not _has_point_normals(mapper) and mapper.GetClassName() not in (
            "vtkOpenGLPolyDataMapper", "vtkDataSetMapper"):
        raise BackendUnavailable(
            f"shading={shading!r} needs point normals and the composite dataset has none: compute them "
            "(mesh.compute_normals() / pyvista's smooth_shading=True), or use the default shading='vtk'")
    return mapper


def _normals_mapper(user: Any) -> Any:
    """A polydata mapper drawing the user's data with point normals computed as pyvista's
    ``smooth_shading`` computes them, through a pipeline (it follows the user's mesh); every
    mapper setting (scalars, lookup table, range) copied from the user's mapper."""
    import vtk

    src = vtk.vtkDataSetSurfaceFilter()
    if user.GetNumberOfInputConnections(0):
        src.SetInputConnection(user.GetInputConnection(0, 0))
    else:
        src.SetInputData(mapper_input(user))
    normals = vtk.vtkPolyDataNormals()
    normals.SetInputConnection(src.GetOutputPort())
    normals.ComputePointNormalsOn()
    normals.ComputeCellNormalsOff()
    normals.SplittingOff()
    internal = vtk.vtkPolyDataMapper()
    internal.ShallowCopy(user)
    internal.SetInputConnection(normals.GetOutputPort())
    return internal


def _poly_mapper(mapper: Any) -> Any:
    """The mapper whose shader programs draw (a vtkDataSetMapper's is made at its first render)."""
    if mapper.GetClassName() == "vtkDataSetMapper":
        return mapper.GetPolyDataMapper()
    return mapper


def _mirrors(view: np.ndarray, model: np.ndarray) -> bool:
    """Whether the view and model matrices together mirror (what faces the viewer is wound as a back face)."""
    return bool(np.linalg.slogdet(view[:3, :3])[0] * np.linalg.slogdet(model[:3, :3])[0] < 0)


def _top(a: tuple, b: tuple) -> tuple:
    return tuple(max(x, y) for x, y in zip(a, b, strict=True))


# --------------------------------------------------------------------------- backend
class ShaderBackend:
    """Lightmodel's lighting on an actor, as GLSL inside VTK's mapper.

    Parameters
    ----------
    actor : vtkActor (or pyvista.Actor)
        A surface actor drawn by vtkOpenGLPolyDataMapper (directly or through
        vtkDataSetMapper, as pyvista does).
    renderer : vtkRenderer
        The renderer whose camera defines view coordinates.
    material : Material
        With ``vtk_material`` only which terms exist matters: the values are
        VTK's own per-fragment colours.
    lights : Light or sequence of Light
    shading : {"vtk", "phong", "gouraud", "flat"}
        ``"vtk"``: per fragment with VTK's own normal, the property untouched.
    on_failure : callable, optional
        Called as ``on_failure(log)`` once, after a render in which the
        program failed to compile; ``lm.apply`` switches to the NumPy backend
        there. Without it the backend detaches (VTK's own lighting). Either way
        a warning with the compiler log is issued and the window is rendered
        again.
    loop : {"unrolled", "loop"}
        Light loop style of the generated GLSL.
    color_space : {"srgb", "linear"}
        Light display values as given, as VTK does (default), or decode the
        colours from sRGB, light in linear light and encode the result per
        fragment (as :func:`lightmodel.shade`'s ``color_space``).
    vtk_material : bool
        Light VTK's own per-fragment colours (``material=None`` in
        :func:`lightmodel.apply`): scalars, textures, edges and the backface
        property exactly as VTK combines them.
    shadow_index : sequence of int or None
        Each light's index among the renderer's lights, for the shadow pass's
        factors (None: lights of the caller's own, no shadows).
    own_lights : bool
        The lights are the caller's, not the renderer's: a renderer with no
        VTK light on is then refused (VTK's unlit shader has no view
        coordinates to light them with); with the renderer's lights the actor
        is drawn unlit there, as VTK draws it.

    Raises
    ------
    BackendUnavailable
        When the actor, mapper or renderer cannot take the shader (the reason
        is in the message).

    Attributes
    ----------
    key : VariantKey
        The variant in use.
    compilations : int
        Distinct shader programs seen drawing this actor since attaching (a
        proxy for compilations: VTK caches programs by source).
    """

    name = "shader"
    shadings = SHADINGS
    lights_actor = True
    own_mapper = False
    samples_shadows = True
    numpy_fallback = True

    def __init__(self, actor: Any, renderer: Any, material: Material, lights: Light | Sequence[Light],
                 shading: str = "vtk", *, on_failure: Callable[[str], object] | None = None,
                 loop: str = DEFAULT_LOOP, color_space: str = "srgb", vtk_material: bool = False,
                 shadow_index: Sequence[int | None] | None = None, own_lights: bool = True,
                 driven: bool = False) -> None:
        material = as_material(material)
        lights = as_lights(lights)
        check_choice(color_space, "color_space", COLOR_SPACES)
        self.color_space = color_space
        self.mapper = _check_actor(actor, renderer, shading, own_lights)
        self.user_mapper = self.mapper
        self.own_lights = own_lights
        self.driven = bool(driven)  # the owner calls render_started (lightmodel.Lighting: one observer)
        self.actor = actor
        self.renderer = renderer
        self.on_failure = on_failure
        self.loop = loop
        self.vtk_material = bool(vtk_material)
        self.shadow_index = shadow_index
        self.attached = False
        self.failed = False
        self._reps: list[Replacement] = []
        self._uniform_names: dict[str, set[str]] = {"vertex": set(), "fragment": set()}
        self._values: dict[str, object] = {}  # name -> last value set (unchanged values are not set again)
        self._view_state: tuple[object, ...] | None = None
        self._view_stamp: tuple[int, int, int] | None = None  # VTK's modification times behind _view_state
        self._view: np.ndarray = np.eye(4)  # the view matrix _view_state holds
        self._lights_state: list[Light] | None = None
        self._observers: list[tuple[Any, int]] = []
        self._end: Callable[[Any, str], None] | None = None
        self._end_tag: tuple[Any, int] | None = None  # the window's EndEvent observer while armed
        self._poly: Any = None
        self._poly_tag: int | None = None
        self.key: VariantKey
        self.material: Material
        self.lights: tuple[Light, ...]
        self._decl: dict[str, dict[str, str]] = {}
        self._used: list[Light] = []
        self._camera_lights = False
        self._light_arrays: Values = {}
        self._programs: dict = {}
        self._watch_mark = 0
        prop = actor.GetProperty()
        self._saved = {"interpolation": prop.GetInterpolation()}
        self._forced: int | None = None  # the interpolation this backend set (put back by detach only if still so)
        self._back_present = actor.GetBackfaceProperty() is not None
        _WATCH.acquire()
        # Released at detach, or when this backend is collected (its plotter closed without detaching).
        self._watch_release = weakref.finalize(self, _WATCH.release)
        self._watching = True
        try:
            self._ensure_normals(shading)
            self._install(material, lights, shading)
            self._observe()
        except BaseException:
            self._teardown()
            raise
        self.attached = True

    def _ensure_normals(self, shading: str) -> None:
        """Phong and Gouraud interpolate point normals: where the mesh has none they are computed
        once, on an internal copy drawn through an internal mapper (the user's mesh and mapper are
        untouched; ``lm.lighting_of(actor).user_mapper`` is the user's)."""
        from ..plumbing import draw_through, stop_drawing_through

        need = shading in ("phong", "gouraud") and not _has_point_normals(self.user_mapper)
        if need and self.mapper is self.user_mapper:
            warn(f"lightmodel: shading={shading!r} interpolates point normals and the mesh has none: "
                 "computed them on an internal copy, as pyvista's smooth_shading does", RuntimeWarning)
            self.mapper = _normals_mapper(self.user_mapper)
            draw_through(self.actor, self.user_mapper)
            self.actor.SetMapper(self.mapper)
        elif not need and self.mapper is not self.user_mapper:
            self.actor.SetMapper(self.user_mapper)
            stop_drawing_through(self.actor)
            self.mapper = self.user_mapper
        else:
            return
        if self._poly is not None and self._poly_tag is not None:  # watch the mapper now drawing
            self._poly.RemoveObserver(self._poly_tag)
            self._poly, self._poly_tag = None, None

    # ------------------------------------------------------------------ public API
    @property
    def compilations(self) -> int:
        return len(self._programs)

    def update(self, material: Material, lights: Light | Sequence[Light], shading: str | None = None, *,
               color_space: str | None = None, vtk_material: bool | None = None,
               shadow_index: Sequence[int | None] | None = None) -> None:
        """Apply new values in place: uniforms only, unless the structure changed.

        Parameters
        ----------
        material, lights, shading, color_space, vtk_material
            As for the constructor; ``None`` keeps the current one.
        shadow_index
            As for the constructor (None: no shadows).
        """
        material = as_material(material)
        lights = as_lights(lights)
        shading = self.key.shading if shading is None else shading
        if color_space is not None:
            check_choice(color_space, "color_space", COLOR_SPACES)
        if shading != self.key.shading:
            _check_actor(self.actor, self.renderer, shading, self.own_lights)
            self._ensure_normals(shading)
        if color_space is not None:
            self.color_space = color_space
        if vtk_material is not None:
            self.vtk_material = bool(vtk_material)
        self.shadow_index = shadow_index
        key, values, used = self._plan(material, lights, shading)
        if key == self.key and self._back_present == (self.actor.GetBackfaceProperty() is not None):
            self.material, self.lights = material, lights
            self._set_used(used)
            for name, v in values.items():
                if name not in _LIGHT_ARRAYS:
                    self._set(name, v)
            # the light arrays: completed with the view-dependent columns before the next render
            self._light_arrays = {name: v for name, v in values.items() if name in _LIGHT_ARRAYS}
            self._lights_state = None
            return
        was = (self.material, self.lights, self.key.shading)
        self._uninstall()
        try:
            self._install(material, lights, shading)
        except BaseException:
            self._uninstall()
            self._install(*was)  # the variant that was there
            raise

    def detach(self) -> None:
        """Remove everything lightmodel added and restore the actor's property."""
        if not self.attached:
            return
        self._teardown()
        self.attached = False

    # ------------------------------------------------------------------ install
    def _set_used(self, used: list[Light]) -> None:
        self._used = used  # numbered as in the key
        self._camera_lights = has_camera_lights(used)

    def _plan(self, material: Material, lights: tuple[Light, ...], shading: str) -> tuple[VariantKey, Values, list[Light]]:
        vtk_material = self.vtk_material and shading != "gouraud" and self.color_space == "srgb"
        back = self.actor.GetBackfaceProperty()
        if vtk_material and back is not None:
            # VTK's colours light each side with its own property: the variant needs every
            # term that either side has
            from ..convert import material_from_property, scalars_shown

            b = material_from_property(back, scalars=scalars_shown(self.actor))
            material = material.replace(ambient=_top(material.ka, b.ka), diffuse=_top(material.kd, b.kd),
                                        specular=_top(material.ks, b.ks))
        parallel, mirror = self._view_flags(self.renderer)
        return plan(material, lights, shading, loop=self.loop, color_space=self.color_space,
                    vtk_material=vtk_material, shadow_index=self.shadow_index, backface_culling=self._culled(),
                    parallel=parallel, mirror=mirror)

    def _view_flags(self, renderer: Any) -> tuple[bool, bool]:
        """(the camera's parallel projection, the view or the actor's matrix mirrors): compiled into
        the variant (the key's ``parallel`` and ``mirror``)."""
        if renderer is None:
            return False, False
        cam = renderer.GetActiveCamera()
        view = vtk_to_numpy_matrix(cam.GetViewTransformMatrix())
        return bool(cam.GetParallelProjection()), _mirrors(view, vtk_to_numpy_matrix(self.actor.GetMatrix()))

    def _culled(self) -> bool:
        """Back faces are culled and front faces are not: every face drawn is a front face, so Gouraud
        lights one side per vertex (the key's ``backface_culling``; a change shows at the next render)."""
        prop = self.actor.GetProperty()
        return bool(prop.GetBackfaceCulling()) and not prop.GetFrontfaceCulling()

    def _install(self, material: Material, lights: tuple[Light, ...], shading: str) -> None:
        key, _, used = self._plan(material, lights, shading)
        check_light_limit(key, self.renderer)
        self.material, self.lights = material, lights
        self.key = key
        self._set_used(used)
        asm = assemble(self.key)
        self._decl = asm["uniforms"]
        prop = self.actor.GetProperty()
        # "vtk" and "flat" draw with the property as it is; per-fragment and per-vertex lighting
        # need VTK to upload point normals, which it does for a non-flat interpolation only.
        if shading in ("phong", "gouraud") and prop.GetInterpolation() == _VTK_FLAT:
            prop.SetInterpolation(_VTK_GOURAUD)
            self._forced = _VTK_GOURAUD
        elif shading in ("vtk", "flat"):
            self._unforce(prop)
        # VTK declares the backface colours in its shader only when it builds it with a backface
        # property: a property created later needs a new program (a new set of replacements makes one)
        self._back_present = self.actor.GetBackfaceProperty() is not None
        # uniforms first (declarations), then replacements
        self._set_static_uniforms(initial=True)
        self._set_view_uniforms(self.renderer)
        try:
            for r in asm["replacements"]:
                add_replacement(self.actor, r.stage, r.tag, r.code, r.replace_first)
                self._reps.append(r)
        except ValueError as exc:
            raise BackendUnavailable(f"another shader feature on this actor conflicts with lightmodel: {exc}") from exc

    def _unforce(self, prop: Any) -> None:
        """Put the interpolation back where this backend changed it and the user has not since
        (a user's later change, to PBR say, stays)."""
        if self._forced is not None and prop.GetInterpolation() == self._forced:
            prop.SetInterpolation(self._saved["interpolation"])
        self._forced = None

    def _uninstall(self) -> None:
        if self._reps:
            clear_replacements(self.actor, self._reps)
            self._reps = []
        sp = self.actor.GetShaderProperty()
        for stage, uni in (("vertex", sp.GetVertexCustomUniforms()), ("fragment", sp.GetFragmentCustomUniforms())):
            for name in self._uniform_names[stage]:
                uni.RemoveUniform(name)
            self._uniform_names[stage] = set()
        self._values = {}
        self._view_state = None
        self._view_stamp = None
        self._lights_state = None

    def _teardown(self) -> None:
        self._uninstall()
        for obj, tag in self._observers:
            obj.RemoveObserver(tag)
        self._observers = []
        self._disarm()
        _WATCH.listeners.discard(self)
        if self._poly is not None and self._poly_tag is not None:
            self._poly.RemoveObserver(self._poly_tag)
        self._poly, self._poly_tag = None, None
        self._unforce(self.actor.GetProperty())
        if self.actor.GetMapper() is not self.user_mapper:
            from ..plumbing import stop_drawing_through

            self.actor.SetMapper(self.user_mapper)
            stop_drawing_through(self.actor)
            self.mapper = self.user_mapper
        if self._watching:
            self._watch_release()  # at most once
            self._watching = False

    # ------------------------------------------------------------------ uniforms
    def _uniforms(self, stage: str) -> Any:
        sp = self.actor.GetShaderProperty()
        return sp.GetVertexCustomUniforms() if stage == "vertex" else sp.GetFragmentCustomUniforms()

    def _set(self, name: str, value: Any) -> None:
        if isinstance(value, np.ndarray):
            # a light array: (n, 4, 4) as [matrix, column, row], uploaded column-major as GLSL reads it
            value = tuple(value.ravel().tolist()) if value.ndim == 3 else tuple(value.tolist())
        if self._values.get(name) == value:
            return
        self._values[name] = value
        for stage in ("vertex", "fragment"):
            typ = self._decl[stage].get(name)
            if typ is None:
                continue
            u = self._uniforms(stage)
            if typ.startswith("mat4["):
                u.SetUniformMatrix4x4v(name, len(value) // 16, list(value))
            elif typ == "vec3":
                u.SetUniform3f(name, value)
            elif typ == "vec2":
                u.SetUniform2f(name, value)
            elif typ == "float":
                u.SetUniformf(name, float(value))
            elif typ == "int":
                u.SetUniformi(name, int(value))
            self._uniform_names[stage].add(name)

    def _set_static_uniforms(self, initial: bool = False) -> None:
        vals = uniform_values(self.material, self.lights, self.key)
        for name, v in vals.items():
            self._set(name, v)
        self._light_arrays = {name: v for name, v in vals.items() if name in _LIGHT_ARRAYS}
        self._lights_state = None  # the arrays' per-render columns are filled before the next render
        if initial:  # declare the per-render ones with placeholder values
            for stage in ("vertex", "fragment"):
                for name, typ in self._decl[stage].items():
                    if name not in self._uniform_names[stage]:
                        self._set(name, {"vec3": (0.0, 0.0, 0.0), "vec2": (0.0, 0.0)}.get(typ, 0))

    def _set_view_uniforms(self, renderer: Any) -> None:
        """Light vectors (and spot axes) in view coordinates, the normal matrix and the projection flag.

        Recomputed only for what changed since the last render: the camera and
        the actor's matrix (normal matrix, lights), or the lights (``update``).
        Camera-frame lights are placed in the world for the current camera
        (:func:`lightmodel.frames.lights_in_world`) only when there are any.
        """
        if renderer is None:
            return
        cam = renderer.GetActiveCamera()
        view_m, model_m = cam.GetViewTransformMatrix(), self.actor.GetMatrix()
        # VTK's modification times are stamps of one global counter: equal stamps, the same camera and
        # matrices (a camera put in its place has stamps of its own), so nothing below is read again
        stamp = (cam.GetMTime(), view_m.GetMTime(), model_m.GetMTime())
        if stamp != self._view_stamp:
            view = vtk_to_numpy_matrix(view_m)
            model = vtk_to_numpy_matrix(model_m)
            parallel = bool(cam.GetParallelProjection())
            # camera lights' positions scale with the distance to the focal point, which the
            # view matrix does not hold
            state = (view.tobytes(), model.tobytes(), parallel, cam.GetDistance() if self._camera_lights else None)
            if state != self._view_state:
                if (parallel, _mirrors(view, model)) != (self.key.parallel, self.key.mirror):
                    # the projection switched or the mirroring changed: the variant compiled for it (its
                    # install sets these uniforms)
                    self.update(self.material, self.lights, shadow_index=self.shadow_index)
                    return
                self._view_state, self._view = state, view
                self._lights_state = None
                # the product of the two normal matrices: the same up to a positive scale, and no huge
                # actor scale overflows a product of the matrices first
                nm = normal_matrix(view, name="the camera's view matrix") @ normal_matrix(
                    model, name="the actor's matrix (actor.scale, orientation, user_matrix)")
                s = np.abs(nm).max()
                if s > 0:
                    nm = nm / s  # a positive scale keeps directions and float32 range
                for j in range(3):
                    self._set(f"lm_nm{j}", nm[:, j])  # columns: mat3(c0, c1, c2)
            self._view_stamp = stamp
        if self._lights_state is self._used:
            return  # neither the camera nor the lights changed
        self._lights_state = self._used
        used = lights_in_world(tuple(self._used), cam) if self._camera_lights else self._used
        view = self._view
        r = view[:3, :3]
        for group, idx in light_groups(self.key).items():
            if not idx:
                continue
            m = self._light_arrays[f"lm_{group}"].copy()
            per = LAYOUT[group][1]
            for k, i in enumerate(idx):
                light, kind = used[i], self.key.lights[i]  # the kind as the plan named it (shaders.light_groups)
                if kind == "directional":
                    m[k * per, 0, :3] = unit(r @ -np.asarray(cast(DirectionalLight, light).direction, np.float64))
                else:
                    m[k * per, 0, :3] = r @ np.asarray(cast(PointLight, light).position, float) + view[:3, 3]
                if kind == "spot":
                    m[k * per + 1, 0, :3] = unit(r @ np.asarray(cast(SpotLight, light).direction, float))
            self._set(f"lm_{group}", m)
        if self.key.hemispheres:  # after the lit lights in the plan's list: their sky's direction
            m = self._light_arrays["lm_hemi"].copy()
            first = len(self.key.lights)
            for k in range(self.key.hemispheres):
                m[k, 0, :3] = unit(r @ np.asarray(cast(HemisphereLight, used[first + k]).up, float))
            self._set("lm_hemi", m)

    # ------------------------------------------------------------------ observers
    def _observe(self) -> None:
        me = weakref.ref(self)

        def start(obj: Any, _event: str) -> None:
            b = me()
            if b is not None and b.attached:
                b._on_start(obj)

        def end(obj: Any, _event: str) -> None:
            b = me()
            if b is not None and b.attached:
                b._on_end(obj)

        self._end = end
        if self.renderer is not None and not self.driven:
            self._observers.append((self.renderer, self.renderer.AddObserver("StartEvent", start)))
        _WATCH.listeners.add(self)  # armed by a VTK error, or by a render start before the hook
        self._hook_poly_mapper()

    def _arm(self) -> None:
        """Observe the end of the render under way (or the next): a VTK error came, or the mapper's
        OpenGL mapper is not hooked yet. Not observed otherwise: nothing runs at a frame's end."""
        if self._end_tag is not None or self.renderer is None:
            return
        win = self.renderer.GetRenderWindow()
        if win is not None:
            self._end_tag = (win, win.AddObserver("EndEvent", self._end))

    def _disarm(self) -> None:
        if self._end_tag is not None:
            win, tag = self._end_tag
            win.RemoveObserver(tag)
            self._end_tag = None

    def _hook_poly_mapper(self) -> None:
        if self._poly is not None:
            return
        poly = _poly_mapper(self.mapper)
        if poly is None:
            return
        import vtk

        me = weakref.ref(self)

        seen: list[tuple[int, int]] = [(0, 0)]

        @vtk.calldata_type(vtk.VTK_OBJECT)
        def on_shader(_obj: Any, _event: str, program: Any) -> None:
            b = me()
            if b is None or program is None:
                return
            stamp = (program.GetHandle(), program.GetMTime())  # a new program has a new time
            if stamp != seen[0]:  # (the same program is bound at every render)
                seen[0] = stamp
                b._programs.setdefault(_address(program), stamp[0])

        self._poly = poly
        self._poly_address = _address(poly)
        self._poly_tag = poly.AddObserver(vtk.vtkCommand.UpdateShaderEvent, on_shader)

    def render_started(self, renderer: Any) -> None:
        """What the renderer's StartEvent does (for a backend made with ``driven=True``, whose owner
        observes that event once for both): the view's uniforms brought up to date."""
        if self.attached:
            self._on_start(renderer)

    def _on_start(self, renderer: Any) -> None:
        self._watch_mark = _WATCH.count
        if self._poly is None:
            self._arm()  # the mapper's OpenGL mapper is made in this render: hooked at its end
        if not self.actor.GetVisibility():
            return  # not drawn: brought up to date at the first render that shows it (the stamps differ)
        if self.key.shading == "gouraud" and self._culled() != self.key.backface_culling:
            # culling turned on or off since the last render: the variant that lights one side or both
            self.update(self.material, self.lights, shadow_index=self.shadow_index)
        self._set_view_uniforms(renderer)

    def _on_end(self, window: Any) -> None:
        self._hook_poly_mapper()
        if self._poly is None:
            return  # not drawn yet: stay armed
        msgs = _WATCH.since(self._watch_mark)
        self._disarm()
        if not msgs or self.failed or not self.actor.GetVisibility():
            return
        failed_at = None
        for i, m in enumerate(msgs):
            if "Could not set shader program" in m and self._poly_address in m.lower():
                failed_at = i
                break
        if failed_at is None:
            return
        log = "\n".join(m for m in msgs[:failed_at] if "vtkShaderProgram" in m) or msgs[failed_at]
        self.failed = True
        warn(f"lightmodel: the shader for {self.key} did not compile; "
             f"{'falling back' if self.on_failure else 'restoring VTK lighting'}. Compiler log:\n{log}",
             RuntimeWarning)
        callback = self.on_failure
        self.detach()
        if callback is not None:
            callback(log)
        window.Render()
