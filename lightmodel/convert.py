"""Materials and lights from what a pyvista/VTK user already set up.

Defines
-------
material_from_property
    A :class:`~lightmodel.Material` from a :class:`pyvista.Property` or a
    ``vtkProperty`` (also ``lm.material_from_property``).
material_from_add_mesh_kwargs
    The material that ``Plotter.add_mesh(**kwargs)`` would give, without a
    plotter (also ``lm.material_from_add_mesh_kwargs``).
material_from_actor
    The material of an actor, taking into account whether the mapper shows
    scalars (then the colour comes from the mapper, see below).
lights_from_vtk
    One lightmodel light from a :class:`pyvista.Light` / ``vtkLight``.
lights_from_renderer
    All of a renderer's lights as lightmodel lights, plus the one white
    :class:`~lightmodel.AmbientLight` that reproduces VTK's ambient term.

What VTK computes, and how it maps onto the model
--------------------------------------------------
Read off VTK 9.7 (``vtkGLSLModLight.cxx``, ``vtkOpenGLRenderer::UpdateLights``
and ``UpdateLightingUniforms``, ``vtkRenderer::UpdateLightsGeometryToFollowCamera``,
``vtkCamera::ComputeCameraLightTransform``). Per fragment, VTK's Phong path is::

    colour = Ambient·AmbientColor
           + Σ_lights  att_i·spot_i·max(N·L_i, 0)        · Diffuse·DiffuseColor · C_i
           + Σ_lights  att_i·spot_i·max(R_i·V, 1e-5)^P · Specular·SpecularColor · C_i
             (the specular term only where the diffuse factor is > 0)

with ``C_i = light.DiffuseColor × light.Intensity``. The property's ambient is
added once, whatever the lights; a light's own ambient and specular colours
are never used. lightmodel's model sums ``intensity·ka·La`` over the lights, so
the conversion is:

* material: ``ka = Ambient·AmbientColor``, ``kd = Diffuse·DiffuseColor``,
  ``ks = Specular·SpecularColor``, ``ns = SpecularPower``;
* lights: every converted light has ``La = 0``, ``Ld = Ls = DiffuseColor`` and
  ``intensity = Intensity``, and :func:`lights_from_renderer` adds exactly one
  ``AmbientLight(1.0)`` (white, intensity 1) for the property's ambient term.

Scalars
-------
When the mapper shows scalars, VTK replaces the property's ambient and
diffuse *colours* by the mapped colour ``c`` and keeps the coefficients:
``ambient = Ambient·c``, ``diffuse = Diffuse·c``; the specular colour stays the
property's. In lightmodel the colour then comes from the mapper (passed as
``colors`` to :func:`lightmodel.shade`, which multiplies ka and kd by it), and
the material's ambient and diffuse are the coefficients times white:
``ka = (Ambient,)*3``, ``kd = (Diffuse,)*3``. Use ``scalars=True`` in
:func:`material_from_property`, or :func:`material_from_actor`, which detects it.

Where the conversion is not exact
---------------------------------
1. **A single headlight** (VTK's "lighting complexity 1": exactly one light
   switched on and it is a headlight): VTK uses the view axis for specular,
   ``pow(N_z, P)``, not the reflection vector. lightmodel lights it as a
   directional camera light along the view axis, whose specular is
   ``max(R·V, 0)^P`` (for a viewer on the axis ``R·V = cos 2θ`` where VTK has
   ``cos θ``): diffuse is identical, highlights are narrower. With two or more
   lights (pyvista's default light kit has five) VTK's headlight uses the
   reflection vector too, and the conversion is exact.
2. **No light switched on**: VTK (with pyvista's ``AutomaticLightCreationOff``)
   draws surfaces *unlit*, ``Ambient·AmbientColor + Diffuse·DiffuseColor``,
   independent of normals, and so does ``lm.apply`` (the shader skips its
   lighting wherever VTK compiled the unlit path: no light on, the property's
   ``lighting`` off, points or lines without normals). The conversion itself
   returns only the white ``AmbientLight``.
3. **VTK's clamps** ``max(1e-5, R·V)`` and (headlight) ``max(1e-6, N_z)``: with
   ``SpecularPower = 0`` VTK's factor is 1 also where ``R·V ≤ 0``, as is
   lightmodel's (``0^0 = 1``); for positive powers the difference is below
   ``1e-5^P``.
4. **Colours outside [0, 1]**: vtkProperty/vtkLight accept any colour, lightmodel
   needs each channel in [0, 1]. A light colour above 1 is exact: it is
   divided by its largest channel, which is moved into ``intensity``. Material
   products above 1 and negative channels anywhere are clipped to [0, 1].
   Negative intensities are clipped to 0.
5. **Specular power** above 128 cannot come from VTK (``SetSpecularPower``
   clamps); lightmodel takes the property's value as it is.
6. **Attenuation all zero** (``(0, 0, 0)``): VTK divides by zero; such a light is
   skipped (a ``UserWarning`` names it).
7. **Zero-length directions** (focal point equal to position): VTK normalises
   the zero vector to zero and the light adds nothing; such a light is skipped.
8. **Renderer's** ``UserLightTransform`` (a vtkRenderer extra for camera lights
   in VR) and a camera ``ModelTransformMatrix`` are not applied; distances for
   attenuation are taken in world coordinates, equal to VTK's view
   coordinates for the usual rigid view transform.
9. **PBR** properties (``interpolation='pbr'``) are not the Phong model: the
   conversion keeps the Phong coefficients of the property and warns once.
10. **Back faces**: VTK lights the flipped normal of back faces with the front
   property, unless a ``BackfaceProperty`` is set; that second property is not
   converted.

Camera lights and headlights
----------------------------
VTK moves camera lights and headlights with the camera when the renderer's
``LightFollowCamera`` is on (pyvista's default). They are converted to
lightmodel lights with ``frame="camera"`` in VTK's camera-light space (the
camera at (0, 0, 1) looking at the origin, up +y, lengths in units of the
camera's distance to its focal point), so that
:func:`lightmodel.frames.lights_in_world` places them exactly where VTK does on
every render. A headlight is the camera light at (0, 0, 1) pointing at the
origin. With ``LightFollowCamera`` off, every light is converted in the world
frame at the place VTK last left it (``GetTransformedPosition``).
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .plumbing import mapper_input, user_mapper
from .scene import ATTENUATION_MIN, AmbientLight, DirectionalLight, Light, Material, PointLight, SpotLight

__all__ = [
    "renderer_light_indices",
    "material_from_property",
    "material_from_add_mesh_kwargs",
    "material_from_actor",
    "scalars_shown",
    "mapper_input",
    "lights_from_vtk",
    "lights_from_renderer",
    "ADD_MESH_MATERIAL_KEYWORDS",
]

#: The ``add_mesh`` keywords that determine the material.
ADD_MESH_MATERIAL_KEYWORDS = ("color", "ambient", "diffuse", "specular", "specular_power", "specular_color")


def _warn_once(message: str) -> None:
    # The default warnings filter shows a given message once per call site.
    from .userwarn import warn

    warn(message, UserWarning)


# --------------------------------------------------------------------------- materials
def _clip_rgb(values: ArrayLike) -> tuple[float, float, float]:
    a = np.asarray(values, dtype=float)
    a = np.clip(np.where(np.isfinite(a), a, 0.0), 0.0, 1.0)
    return float(a[0]), float(a[1]), float(a[2])


def _check_property(prop: Any) -> Any:
    import vtk

    if not isinstance(prop, vtk.vtkProperty):
        raise TypeError(
            f"prop must be a pyvista.Property or a vtkProperty (e.g. actor.prop or actor.GetProperty()), got {prop!r}"
        )
    return prop


def material_from_property(prop: Any, *, scalars: bool = False) -> Material:
    """The lightmodel material equivalent to a VTK property.

    Parameters
    ----------
    prop : pyvista.Property or vtkProperty
        For example ``actor.prop`` or ``actor.GetProperty()``.
    scalars : bool, optional
        Whether the actor's mapper shows scalars. Then VTK takes the ambient
        and diffuse colours from the mapped scalars and keeps only the
        coefficients, so the material's ambient and diffuse are
        ``Ambient`` and ``Diffuse`` times white, and the colours must be
        passed to :func:`lightmodel.shade` as ``colors``. Default False.

    Returns
    -------
    Material
        ``ka = Ambient·AmbientColor``, ``kd = Diffuse·DiffuseColor``,
        ``ks = Specular·SpecularColor``, ``ns = SpecularPower`` (channels
        clipped to [0, 1]).

    Raises
    ------
    TypeError
        If ``prop`` is not a vtkProperty.

    Notes
    -----
    Cheap on every render: the result is cached per property and rebuilt only
    when the property's modification time changes.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> from lightmodel.convert import material_from_property
    >>> prop = pv.Property(color="red", ambient=0.2, specular=0.5, specular_power=30)
    >>> m = material_from_property(prop)
    >>> m.ambient, m.diffuse, m.specular, m.shininess
    ((0.2, 0.0, 0.0), (1.0, 0.0, 0.0), (0.5, 0.0, 0.0), 30.0)
    >>> material_from_property(prop, scalars=True).diffuse
    (1.0, 1.0, 1.0)
    """
    prop = _check_property(prop)
    key = (prop.GetMTime(), bool(scalars))
    cached = _MATERIALS.get(prop)
    if cached is not None and cached[0] == key:
        return cached[1]
    material = _material_from_property(prop, scalars)
    _MATERIALS[prop] = (key, material)
    return material


_MATERIALS: weakref.WeakKeyDictionary[Any, tuple[tuple[int, bool], Material]] = weakref.WeakKeyDictionary()


def _material_from_property(prop: Any, scalars: bool) -> Material:
    if prop.GetInterpolation() == 3:  # VTK_PBR
        _warn_once("lightmodel: a PBR property is converted with its Phong coefficients (ambient, diffuse, specular)")
    a, d, s = prop.GetAmbient(), prop.GetDiffuse(), prop.GetSpecular()
    ka: ArrayLike
    kd: ArrayLike
    if scalars:
        ka, kd = (a, a, a), (d, d, d)
    else:
        ka = np.multiply(a, prop.GetAmbientColor())
        kd = np.multiply(d, prop.GetDiffuseColor())
    ks = np.multiply(s, prop.GetSpecularColor())
    power = prop.GetSpecularPower()
    return Material(
        ambient=_clip_rgb(ka),
        diffuse=_clip_rgb(kd),
        specular=_clip_rgb(ks),
        shininess=float(power) if np.isfinite(power) and power >= 0 else 0.0,
    )


def material_from_add_mesh_kwargs(**kwargs: Any) -> Material:
    """The material ``Plotter.add_mesh(mesh, **kwargs)`` would give.

    Only :data:`ADD_MESH_MATERIAL_KEYWORDS` are read (other add_mesh keywords
    are accepted and ignored, so an add_mesh call's keywords can be passed as
    they are). Defaults come from ``pyvista.global_theme`` exactly as add_mesh
    takes them (pyvista 0.49: ``color`` the theme colour, ``ambient`` 0,
    ``diffuse`` 1, ``specular`` 0, ``specular_power`` 100); ``color`` sets the
    ambient, diffuse and specular colours at once. ``specular_color`` is not an
    add_mesh keyword in pyvista 0.49 but is accepted here (and by
    ``pl.lightmodel.add_mesh``) to set the specular colour alone.

    When scalars would be shown (``scalars`` given, or ``rgb=True``), the
    colour comes from the mapper: ambient and diffuse are the coefficients
    times white, as in :func:`material_from_property` with ``scalars=True``.
    ``pbr=True`` is not the Phong model and raises ``ValueError``.

    Examples
    --------
    >>> import lightmodel as lm
    >>> m = lm.material_from_add_mesh_kwargs(color="white", specular=0.5, specular_power=20)
    >>> m.diffuse, m.specular, m.shininess
    ((1.0, 1.0, 1.0), (0.5, 0.5, 0.5), 20.0)
    >>> lm.material_from_add_mesh_kwargs(scalars="elevation", ambient=0.1).ambient
    (0.1, 0.1, 0.1)
    """
    import pyvista as pv

    if kwargs.get("pbr"):
        raise ValueError("pbr=True is physically based rendering, not the Phong model lightmodel evaluates")
    theme = pv.global_theme
    lp = theme.lighting_params
    def pick(name: str, default: Any) -> Any:
        value = kwargs.get(name)
        return default if value is None else value

    prop = pv.Property(
        theme=theme,
        color=kwargs.get("color"),
        ambient=pick("ambient", lp.ambient),
        diffuse=pick("diffuse", lp.diffuse),
        specular=pick("specular", lp.specular),
        specular_power=pick("specular_power", lp.specular_power),
    )
    if kwargs.get("specular_color") is not None:
        prop.specular_color = kwargs["specular_color"]
    scalars = kwargs.get("scalars") is not None or bool(kwargs.get("rgb"))
    return material_from_property(prop, scalars=scalars)


def scalars_shown(actor: Any, mapper: Any = None) -> bool:
    """Whether the actor's mapper colours the surface by scalars.

    True when scalar visibility is on and the mapper finds the array it is set
    to colour by (VTK's own rule, ``vtkAbstractMapper::GetScalars``).

    Parameters
    ----------
    actor : vtkActor
        The actor. While lightmodel's NumPy backend draws it through an
        internal mapper, the user's own mapper is examined.
    mapper : vtkMapper, optional
        Examine this mapper instead.

    Examples
    --------
    >>> import pyvista as pv
    >>> from lightmodel.convert import scalars_shown
    >>> mesh = pv.Sphere()
    >>> scalars_shown(pv.Actor(mapper=pv.DataSetMapper(mesh)))
    False
    """
    mapper = user_mapper(actor) if mapper is None else mapper
    if mapper is None or not mapper.GetScalarVisibility():
        return False
    data = mapper_input(mapper)
    if data is None:
        return False
    if data.IsA("vtkCompositeDataSet"):  # a composite mapper: scalars shown on any block
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            block = it.GetCurrentDataObject()
            if block is not None and block.IsA("vtkDataSet") and _shows_scalars(mapper, block):
                return True
            it.GoToNextItem()
        return False
    return _shows_scalars(mapper, data)


def _shows_scalars(mapper: Any, data: Any) -> bool:
    import vtk

    flag = vtk.reference(0)
    arr = vtk.vtkAbstractMapper.GetScalars(
        data,
        mapper.GetScalarMode(),
        mapper.GetArrayAccessMode(),
        mapper.GetArrayId(),
        mapper.GetArrayName(),
        flag,
    )
    return arr is not None


def material_from_actor(actor: Any) -> Material:
    """The material of an actor, as :func:`material_from_property` with
    ``scalars=scalars_shown(actor)``.

    Examples
    --------
    >>> import pyvista as pv
    >>> from lightmodel.convert import material_from_actor
    >>> mesh = pv.Sphere()
    >>> mesh["z"] = mesh.points[:, 2]
    >>> actor = pv.Actor(mapper=pv.DataSetMapper(mesh))
    >>> actor.prop.diffuse_color = "red"
    >>> material_from_actor(actor).diffuse
    (1.0, 1.0, 1.0)
    """
    return material_from_property(actor.GetProperty(), scalars=scalars_shown(actor))


# --------------------------------------------------------------------------- lights
def _light_colour(light: Any) -> tuple[tuple[float, float, float], float]:
    """(colour in [0, 1], intensity), moving any channel above 1 into intensity."""
    c = np.asarray(light.GetDiffuseColor(), dtype=float)
    c = np.where(np.isfinite(c), np.maximum(c, 0.0), 0.0)
    intensity = float(light.GetIntensity())
    intensity = intensity if np.isfinite(intensity) and intensity > 0 else 0.0
    top = float(c.max())
    if top > 1.0:
        c = c / top
        intensity *= top
    c = np.clip(c, 0.0, 1.0)
    return (float(c[0]), float(c[1]), float(c[2])), intensity


def _describe(light: Any) -> str:
    names = {1: "headlight", 2: "camera light", 3: "scene light"}
    return f"{names.get(light.GetLightType(), 'light')} at {tuple(light.GetPosition())}"


def lights_from_vtk(light: Any, *, follow_camera: bool = True) -> Light | None:
    """One lightmodel light equivalent to a VTK light, or None.

    Parameters
    ----------
    light : pyvista.Light or vtkLight
        The light to convert.
    follow_camera : bool, optional
        The renderer's ``LightFollowCamera`` (pyvista's default: on). When on,
        headlights and camera lights become ``frame="camera"`` lights in VTK's
        camera-light space (see :mod:`lightmodel.frames`); when off they are
        taken in the world frame where VTK last placed them.

    Returns
    -------
    DirectionalLight, PointLight, SpotLight or None
        None when the light is switched off or cannot contribute (zero-length
        direction, all-zero attenuation). The light has ``La = 0``,
        ``Ld = Ls = DiffuseColor`` and ``intensity = Intensity``.

        * not positional: ``DirectionalLight(focal_point - position)``;
        * positional with cone angle >= 90: ``PointLight(position,
          attenuation=...)``;
        * positional with cone angle < 90 (pyvista's default cone angle is 30,
          so ``pv.Light(positional=True)`` is a spot light): ``SpotLight``
          with ``direction = focal_point - position``, the cone angle (the
          half-angle, in degrees), exponent and attenuation.

    Examples
    --------
    >>> import pyvista as pv
    >>> from lightmodel.convert import lights_from_vtk
    >>> lights_from_vtk(pv.Light(position=(0, 0, 5), intensity=0.5, light_type="scene light")).direction
    (0.0, 0.0, -5.0)
    >>> light = lights_from_vtk(pv.Light(position=(0, 0, 5), positional=True, cone_angle=90,
    ...                                   light_type="scene light", attenuation_values=(1, 0.1, 0)))
    >>> type(light).__name__, light.position
    ('PointLight', (0.0, 0.0, 5.0))
    """
    import vtk

    if not isinstance(light, vtk.vtkLight):
        raise TypeError(f"light must be a pyvista.Light or a vtkLight, got {light!r}")
    if not light.GetSwitch():
        return None
    colour, intensity = _light_colour(light)
    common: dict[str, Any] = dict(ambient=0.0, diffuse=colour, specular=colour, intensity=intensity)
    in_camera = follow_camera and not light.LightTypeIsSceneLight()
    if in_camera:
        if light.LightTypeIsHeadlight():
            pos, focal = np.array([0.0, 0.0, 1.0]), np.zeros(3)
        else:
            pos, focal = np.array(light.GetPosition()), np.array(light.GetFocalPoint())
        common["frame"] = "camera"
    else:
        pos, focal = np.array(light.GetTransformedPosition()), np.array(light.GetTransformedFocalPoint())
    direction = focal - pos
    if not light.GetPositional():
        if not np.any(direction) or not np.all(np.isfinite(direction)):
            return None
        return DirectionalLight(direction, **common)
    given = tuple(light.GetAttenuationValues())
    att = np.asarray(given, dtype=float)
    att = np.where(att < ATTENUATION_MIN, np.minimum(att, 0.0), att)  # a term under 1e-300 adds nothing VTK can add
    if not np.all(np.isfinite(att)) or np.any(att < 0) or not np.any(att):
        _warn_once(f"lightmodel: skipping the {_describe(light)}: attenuation {given} is not usable")
        return None
    cone = abs(float(light.GetConeAngle()))
    if cone >= 90.0:
        return PointLight(pos, attenuation=tuple(att), **common)
    if not np.any(direction) or not np.all(np.isfinite(direction)):
        return None
    exponent = max(float(light.GetExponent()), 0.0)
    return SpotLight(pos, direction, cone_angle=cone, exponent=exponent, attenuation=tuple(att), **common)


_RendererKey = tuple[int, bool, tuple[int, ...]]
_Converted = tuple[tuple[Light, ...], tuple[int | None, ...]]
_CACHE: weakref.WeakKeyDictionary[Any, tuple[_RendererKey, _Converted]] = weakref.WeakKeyDictionary()


def renderer_key(renderer: Any) -> _RendererKey:
    """What the renderer's lights were converted from: VTK's modification times of the light
    collection and of each light, and ``LightFollowCamera``.

    VTK stamps every change from one global counter, so these times name the
    state: a light added, removed or put in another's place changes the
    collection's time.
    """
    # GetItemAsObject, not InitTraversal/GetNextItem: this runs inside VTK's
    # render, and the collection's shared iterator is not ours to move. (Nothing is held between
    # calls: a cache of the lights per renderer would keep pyvista's lights, which hold their
    # renderer, and so the renderer, alive.)
    lights = renderer.GetLights()
    stamps = tuple(lights.GetItemAsObject(i).GetMTime() for i in range(lights.GetNumberOfItems()))
    return (lights.GetMTime(), bool(renderer.GetLightFollowCamera()), stamps)


def lights_from_renderer(renderer: Any) -> tuple[Light, ...]:
    """A renderer's lights as lightmodel lights.

    Parameters
    ----------
    renderer : pyvista.Renderer or vtkRenderer
        For example ``plotter.renderer``.

    Returns
    -------
    tuple of Light
        ``AmbientLight(1.0)`` first (VTK's ambient term, added once), then one
        light per VTK light switched on (see :func:`lights_from_vtk`). Camera
        lights and headlights come in ``frame="camera"`` when the renderer's
        ``LightFollowCamera`` is on: pass the tuple through
        :func:`lightmodel.frames.lights_in_world` with the renderer's camera
        before shading. With no VTK light on, only the ambient light: see
        "Where the conversion is not exact".

    Notes
    -----
    Cheap to call on every render: the result is cached per renderer and
    rebuilt only when a light or the light collection changed (their VTK
    modification times), so an unchanged scene returns the *same* tuple.

    Examples
    --------
    pyvista's default light kit: a headlight and four camera lights.

    >>> import pyvista as pv
    >>> from lightmodel.convert import lights_from_renderer
    >>> pl = pv.Plotter(off_screen=True)
    >>> lights = lights_from_renderer(pl.renderer)
    >>> [type(l).__name__ for l in lights]
    ['AmbientLight', 'DirectionalLight', 'DirectionalLight', 'DirectionalLight', 'DirectionalLight', 'DirectionalLight']
    >>> lights[1].frame, lights[1].direction, lights[1].intensity
    ('camera', (0.0, 0.0, -1.0), 0.25)
    >>> pl.close()
    """
    return _converted(renderer)[0]


def renderer_light_indices(renderer: Any) -> list[int | None]:
    """For each light of :func:`lights_from_renderer`, its index in ``renderer.GetLights()``.

    None for the ambient light (first). VTK's shadow pass names each light's
    shadow factor by this index (switched-off lights are counted).

    Examples
    --------
    >>> import pyvista as pv
    >>> from lightmodel.convert import renderer_light_indices
    >>> pl = pv.Plotter(off_screen=True, lighting="none")
    >>> pl.add_light(pv.Light(position=(0, 0, 1), light_type="scene light"))
    >>> off = pv.Light(light_type="scene light"); off.switch_off(); pl.add_light(off)
    >>> pl.add_light(pv.Light(position=(1, 0, 0), light_type="scene light"))
    >>> renderer_light_indices(pl.renderer)
    [None, 0, 2]
    >>> pl.close()
    """
    return list(_converted(renderer)[1])


def _converted(renderer: Any) -> _Converted:
    import vtk

    if not isinstance(renderer, vtk.vtkRenderer):
        raise TypeError(f"renderer must be a pyvista.Renderer or a vtkRenderer, got {renderer!r}")
    key = renderer_key(renderer)
    cached = _CACHE.get(renderer)
    if cached is not None and cached[0] == key:
        return cached[1]
    follow = key[1]
    out: list[Light] = [AmbientLight(1.0)]
    index: list[int | None] = [None]
    lc = renderer.GetLights()
    for i in range(lc.GetNumberOfItems()):
        converted = lights_from_vtk(lc.GetItemAsObject(i), follow_camera=follow)
        if converted is not None:
            out.append(converted)
            index.append(i)
    result = (tuple(out), tuple(index))
    _CACHE[renderer] = (key, result)
    return result
