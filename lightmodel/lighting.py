"""Put lightmodel's lighting on an actor, and take it off again.

Defines
-------
apply
    Light an actor in a pyvista Plotter (or any vtkRenderer) with a material
    and lights, per fragment, per vertex or per face, on the GPU or in NumPy.
remove
    Restore VTK's own rendering of the actor exactly.
Lighting
    What :func:`apply` returns: which backend and shading are in use, with
    the material and lights of the last render.
lighting_of
    The :class:`Lighting` on an actor, or None.

How it works
------------
A :class:`Lighting` holds one backend (:mod:`lightmodel.backends`): the
shader backend, the NumPy backend, or VTK's own rendering (``"vtk"``, for the
kinds lightmodel leaves alone: PBR actors, volumes, point-gaussian and other
mappers; one warning names the kind). Attaching a backend either completes or
undoes everything it did, so a failed :func:`apply` leaves the actor, its
mapper and property, the renderer and its observers exactly as they were, and a
failed second :func:`apply` keeps the lighting that was there.

A renderer ``StartEvent`` observer follows VTK's state on every render where
:func:`apply` was told to (``material=None``, ``lights=None``,
``shading="vtk"``): the property and the backface property (created or changed
at any time), the renderer's lights (switched, added, removed), shadows, the
property's interpolation, and a change of kind (an actor switched to PBR is
left to VTK, and taken back when it leaves PBR).

Leaving the renderer
--------------------
The moment a lit prop leaves the renderer it was lit in (``pl.remove_actor``,
``pl.clear``, ``pl.close``, also for a plotter that never rendered, or
``renderer.RemoveActor``), everything lightmodel made for it is released, as
by :func:`remove`: a ``ModifiedEvent`` observer on the renderer's prop
collection (which pyvista's ``close`` does not remove first, as it does the
renderer's own observers) notices it; the observer holds only the prop's
address, so it keeps nothing alive. :func:`lighting_of` then answers None, and
an actor added back (``pl.add_actor``) is drawn by VTK's own lighting until
:func:`apply` is called again.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import vtk

from . import twins
from .backends import Backend as BackendProtocol
from .backends import BackendUnavailable, VtkBackend
from .bindings import bind, bound, key, lighting_of, unbind
from .options import BACKENDS, COLOR_SPACES, SHADINGS, Backend, ColorSpace, Shading, check_choice
from .plumbing import holds, mapper_input, pipeline_stamps, plotter_of, renderer_of
from .scene import Light, Material, as_lights, as_material
from .userwarn import warn

__all__ = ["apply", "remove", "Lighting", "lighting_of", "SHADINGS", "BACKENDS", "COLOR_SPACES"]

_VTK_FLAT, _VTK_PBR = 0, 3

_WARNED: set[str] = set()


def _check_actor(actor: Any) -> None:
    # every VTK prop is accepted: those that are not surfaces (text, scalar bars, axes, volumes,
    # assemblies) are left to VTK with one warning naming the kind
    if not isinstance(actor, vtk.vtkProp):
        raise TypeError(f"actor must be a pyvista or VTK actor (vtkActor), got {actor!r} ({type(actor).__name__})")


def _shadows_on(renderer: Any) -> bool:
    """Whether pyvista's shadow pass runs on ``renderer`` (``pl.enable_shadows()``)."""
    passes = getattr(renderer, "_render_passes", None)
    return getattr(passes, "_shadow_map_pass", None) is not None


def _warn(message: str, *, once: bool = False) -> None:
    if once:
        if message in _WARNED:
            return
        _WARNED.add(message)
    warn(message, RuntimeWarning)


def _watch_props(renderer: vtk.vtkRenderer, address: str) -> tuple[Any, int]:
    """Observe ``renderer``'s prop collection: the prop at ``address`` leaving it is released at once.

    The callback holds the address only (no prop, renderer or Lighting), so the
    observer keeps nothing alive.
    """
    props = renderer.GetViewProps()

    def on_change(_obj: Any, _event: str) -> None:
        if twins.PLACING:  # twins going in and out for a serialisation: no lit actor leaves
            return
        lit = bound(address)
        if lit is not None and not holds(lit.renderer, lit.actor):
            lit._left_renderer()

    return props, props.AddObserver(vtk.vtkCommand.ModifiedEvent, on_change)


class Lighting:
    """lightmodel's lighting on one actor (what :func:`apply` returns).

    Attributes
    ----------
    actor, renderer
        Where it is.
    shading : str
        The shading mode in use (``"auto"`` resolved to one of the others;
        ``"vtk"`` is drawn per fragment with VTK's normal on the shader
        backend).
    requested_shading : str
        What :func:`apply` was asked for.
    backend : str
        The backend in use: ``"shader"``, ``"numpy"``, or ``"vtk"`` where
        lightmodel leaves the actor to VTK's own rendering.
    material, lights
        The values used at the last render (read from the actor's property and
        the renderer's lights on every render when :func:`apply` was given
        None).
    given_material, given_lights
        What :func:`apply` was given (None: follow the property / the renderer).
    requested_backend : str
        What :func:`apply` was asked for (``"auto"``, ``"shader"`` or ``"numpy"``).
    user_property, user_mapper
        The actor's own property and mapper, as they were before :func:`apply`
        (the NumPy backend draws through internal ones while attached).
    color_space : str
        ``"srgb"`` or ``"linear"``: where lighting happens (see :func:`apply`).
    """

    def __init__(self, actor: Any, renderer: vtk.vtkRenderer, material: Material | None,
                 lights: tuple[Light, ...] | None, shading: str, backend: str, tolerance: float = 1.0,
                 color_space: str = "srgb") -> None:
        self.actor, self.renderer = actor, renderer
        self._user_prop = actor.GetProperty() if isinstance(actor, vtk.vtkActor) else None
        self.user_mapper = actor.GetMapper() if hasattr(actor, "GetMapper") else None
        self._impl: Any = None
        self._observer: int | None = None
        self._watch: tuple[Any, int] | None = None
        self._kind: str | None = None
        self._state: tuple = ()
        self._seen: tuple = ()  # what _on_render last read the settings from (see _read_at)
        self._input: tuple | None = None  # (mapper, its time, pipeline_stamps, the dataset it drew then)
        self._settings: tuple | None = None
        self.material: Material | None = None
        self.lights: tuple[Light, ...] = ()
        self.shading = shading
        self.configure(material, lights, shading, backend, tolerance, color_space=color_space)

    # ----------------------------------------------------------------- resolving
    @property
    def user_property(self) -> Any:
        return self._user_prop

    @property
    def given_material(self) -> Material | None:
        return self._material

    @property
    def given_lights(self) -> tuple[Light, ...] | None:
        return self._lights

    def _resolve(self) -> tuple[Material, tuple[Light, ...]]:
        from . import convert

        sync = getattr(self._impl, "sync_property", None)
        if sync is not None:
            sync()  # edits made through actor.prop reach the user's property first
        material = self._material
        if material is None:
            material = convert.material_from_property(self._user_prop, scalars=convert.scalars_shown(self.actor))
        lights = self._lights
        if lights is None:
            lights = convert.lights_from_renderer(self.renderer)
        return material, lights

    def _shadow_index(self) -> list[int | None] | None:
        if self._lights is not None:
            return None  # lights given to apply have no shadow map
        from . import convert

        if self.shading == "gouraud" and _shadows_on(self.renderer):
            _warn("lightmodel: shading='gouraud' lights per vertex, where VTK's shadow maps are not sampled: "
                  "this actor is lit without shadows (use the default shading='vtk' or 'phong' to keep them)",
                  once=True)
        return convert.renderer_light_indices(self.renderer)

    def _drawn_shading(self, backend: type[BackendProtocol]) -> str:
        """The shading a backend draws for the requested one: the requested one where it draws it (or
        where it draws VTK's own picture), else the nearest it draws (``"vtk"`` resolved per vertex or
        per face, ``"phong"`` per vertex, as the NumPy backend does)."""
        shading = self.shading
        if backend.shadings and shading not in backend.shadings:
            if shading == "vtk":  # per face where VTK draws faces flat; points and lines per point, as VTK
                flat = self._user_prop is not None and self._user_prop.GetInterpolation() == _VTK_FLAT
                return "flat" if flat and self._polygons_only() else "gouraud"
            if shading == "phong":
                return "gouraud"
        return shading

    def _polygons_only(self) -> bool:
        from .plumbing import polygons_only, user_mapper

        mapper = user_mapper(self.actor)
        return mapper is None or polygons_only(mapper)

    def _impl_name(self) -> str | None:
        return None if self._impl is None else self._impl.name

    def _draws_through_own_mapper(self) -> bool:
        return self._impl is not None and self._impl.own_mapper

    def _vtk_state(self) -> tuple:
        """What VTK draws with besides the front property and the lights: the backface
        property's material (None without one) and whether shadows are on."""
        from . import convert

        back = self.actor.GetBackfaceProperty() if isinstance(self.actor, vtk.vtkActor) else None
        b = None if back is None else convert.material_from_property(back, scalars=convert.scalars_shown(self.actor))
        return b, self._lights is None and _shadows_on(self.renderer)

    def _kind_now(self) -> str | None:
        """The kind lightmodel leaves to VTK the actor is now, or None (the NumPy backend draws through
        an internal property: the user's tells whether it became PBR)."""
        from .backends.shader import unsupported_kind

        if self._draws_through_own_mapper():
            pbr = self._user_prop is not None and self._user_prop.GetInterpolation() == _VTK_PBR
            return "a PBR actor" if pbr else None
        return unsupported_kind(self.actor)

    def _on_render(self, _obj: Any, _event: str) -> None:
        # The renderer's StartEvent: follows VTK's state, then hands the frame's start to the
        # shader backend (driven); another backend's own observer runs after (lower priority).
        if not holds(self.renderer, self.actor):
            self._left_renderer()
            return
        if not self.actor.GetVisibility():
            return  # not drawn: caught up at the first render that shows it (SetVisibility is a change)
        self.sync()
        impl = self._impl
        if getattr(impl, "driven", False):
            impl.render_started(self.renderer)  # (one Python call from VTK a frame, not two)

    def sync(self) -> None:
        """Bring the lighting up to date with the actor, its property and the renderer's lights now.

        Every render does this for a visible actor (and skips it for a hidden
        one); call it to read the settings of a hidden actor without rendering
        (the browser views serialise hidden actors too). Cheap when nothing
        changed: VTK's modification times say so (:meth:`_read_at`).
        """
        seen = self._read_at()
        if seen and self._seen and seen[1] == self._seen[1] and all(
                x is y for x, y in zip(seen[0], self._seen[0], strict=True)):
            return  # nothing read below has changed since the last time
        self._follow()
        self._seen = self._read_at() if seen else ()

    def _follow(self) -> None:
        if (self._kind_now() is None) != (self._kind is None) and self._settings is not None:
            # switched to or from a kind left to VTK (a PBR interpolation): start again with the settings
            if self._impl is not None:
                self._impl.detach()
                self._impl = None
            self._configure(*self._settings)
            return
        if self._impl is None or not self._impl.lights_actor:
            return
        following = self._material is None or self._lights is None or self.shading == "vtk"
        if not following:
            return
        material, lights = self._resolve()
        shading = self._drawn_shading(type(self._impl))
        state = self._vtk_state()
        if (material, lights, shading, state) != (self.material, self.lights, self._impl_shading, self._state):
            self.material, self.lights = material, lights
            self._update_impl(shading)

    def _read_at(self) -> tuple:
        """Where the settings of the last render came from: () where that is not known cheaply.

        lightmodel's own state (objects, compared by identity), then VTK's modification
        times of everything :meth:`sync` reads (the kind of actor, :meth:`_resolve`,
        :meth:`_drawn_shading`, :meth:`_vtk_state`): the actor (its mapper; its
        property, backface property and texture are in its time), the user's
        property and mapper, the dataset drawn, the renderer's lights
        (:func:`lightmodel.convert.renderer_key`) and whether shadows are on.
        VTK stamps every change from one global counter, so equal times mean
        nothing was changed. () for the NumPy backend (its property is
        synchronised on every render), for props other than actors and for
        composite datasets (a block's change need not reach the set's time).
        """
        from . import convert

        if getattr(self._impl, "sync_property", None) is not None or self._user_prop is None \
                or not isinstance(self.actor, vtk.vtkActor):
            return ()
        # Every VTK call made here costs ~10 us the first time in a frame (the caches are cold after
        # rasterising), and updating the pipeline (pyvista's smooth shading is a Python algorithm)
        # ~100 us: the mapper's input is updated and looked up again only where the mapper or
        # something upstream changed (plumbing.pipeline_stamps).
        mapper = self.actor.GetMapper()  # the user's: the shader backend draws through it
        if mapper is None:
            return ()
        m_time = mapper.GetMTime()
        held = self._input
        if held is not None and held[0] is mapper and held[1] == m_time and all(
                obj.GetMTime() == t for obj, t in held[2]):
            data = held[3]  # (a dataset, not a composite one: checked when it was held)
        else:
            data = mapper_input(mapper)
            if data is None or data.IsA("vtkCompositeDataSet"):
                self._input = None
                return ()
            stamps = pipeline_stamps(mapper)
            self._input = None if stamps is None else (mapper, m_time, stamps, data)
        return ((self._impl, self._material, self._lights, self.shading, self.material, self.lights,
                 self._impl_shading, self._state, mapper, data),
                (self.actor.GetMTime(), self._user_prop.GetMTime(), m_time, data.GetMTime(),
                 convert.renderer_key(self.renderer), _shadows_on(self.renderer)))

    def _left_renderer(self) -> None:
        """The actor was removed (``pl.remove_actor``, ``pl.clear``): nothing of lightmodel's stays.

        pyvista removed the scalar bar of the mapper the actor drew through; while
        the NumPy backend drew it that was an internal one, so the user's mapper's
        scalar bar is removed here, once the user's mapper is back on the actor.
        """
        drew_through = self._draws_through_own_mapper()
        self.remove()
        if drew_through:
            plotter = plotter_of(self.renderer)
            bars = getattr(plotter, "scalar_bars", None)
            if bars is not None:
                bars._remove_mapper_from_plotter(self.actor)

    def _update_impl(self, shading: str) -> None:
        kw: dict[str, Any] = {}
        if self._impl.samples_shadows:
            kw["shadow_index"] = self._shadow_index()
        try:
            self._impl.update(self.material, self.lights, shading, **kw)
            self._state = self._vtk_state()
        except BackendUnavailable as exc:
            if not self._impl.numpy_fallback or self.requested_backend != "auto":
                raise
            # e.g. more lights than the context's uniforms hold: the shader stays as it was, NumPy draws
            _warn(f"lightmodel: the shader backend cannot draw this ({exc}); using the NumPy backend")
            self._impl.detach()
            self._impl = None
            self._start_numpy()
            return
        self._impl_shading = shading

    # ----------------------------------------------------------------- backends
    def _start(self) -> None:
        """Attach the backend the settings ask for (``self._impl`` set only when attached)."""
        from .backends.shader import ShaderBackend, unsupported_kind

        kind = self._kind = unsupported_kind(self.actor)
        self._state = self._vtk_state()
        if kind is not None:
            _warn(f"lightmodel: {kind} is drawn by VTK's own lighting, unchanged", once=True)
            self._attach(VtkBackend, kind)
            return
        if self.requested_backend in ("auto", "shader"):
            try:
                self._attach(ShaderBackend, on_failure=self._on_shader_failure,
                             vtk_material=self._material is None, shadow_index=self._shadow_index(),
                             own_lights=self._lights is not None, driven=True)
                return
            except BackendUnavailable as exc:
                if self.requested_backend == "shader":
                    raise
                _warn(f"lightmodel: the shader backend is unavailable ({exc}); using the NumPy backend")
        self._start_numpy()

    def _attach(self, cls: Any, *args: Any, **kw: Any) -> None:
        shading = self._drawn_shading(cls)
        if not cls.lights_actor:
            self._impl = cls(self.actor, *args)
        else:
            self._impl = cls(self.actor, self.renderer, self.material, self.lights, shading,
                             color_space=self.color_space, **kw)
        self._impl_shading = shading

    def _start_numpy(self) -> None:
        from .backends.numpy import NumpyBackend

        if self.shading == "phong":
            if self.requested_backend == "numpy":
                raise ValueError(
                    "shading='phong' lights per fragment, which the NumPy backend does not do: use "
                    "backend='shader' (or 'auto'), shading='gouraud' or 'flat', or lm.render_reference for a "
                    "per-pixel NumPy image"
                )
            _warn("lightmodel: the NumPy backend lights per vertex; showing shading='gouraud' instead of 'phong'")
        self._attach(NumpyBackend)

    def _on_shader_failure(self, log: str) -> None:
        """The shader did not link at its first render: NumPy, else VTK's own rendering."""
        self._impl = None
        try:
            self._start_numpy()
        except (BackendUnavailable, ValueError) as exc:
            _warn(f"lightmodel: the NumPy backend cannot draw this actor either ({exc}); "
                  "it is drawn by VTK's own lighting")
            self._attach(VtkBackend, "an actor whose shader did not compile")

    # ----------------------------------------------------------------- public
    @property
    def backend(self) -> str | None:
        return self._impl_name()

    @property
    def implementation(self) -> Any:
        """The backend object (ShaderBackend, NumpyBackend or VtkBackend), for inspection."""
        return self._impl

    def configure(self, material: Material | None, lights: tuple[Light, ...] | None, shading: str, backend: str,
                  tolerance: float = 1.0, color_space: str = "srgb") -> None:
        """Apply new settings in place (what a second :func:`apply` call does).

        Either the new settings take effect, or the lighting stays as it was
        and the error is raised.
        """
        check_choice(color_space, "color_space", COLOR_SPACES)
        old = self._settings
        new = (None if material is None else as_material(material), None if lights is None else as_lights(lights),
               shading, backend, tolerance, color_space)
        try:
            self._configure(*new)
        except BaseException:
            if old is None:
                self.suspend()  # the first apply: leave nothing behind
            else:
                try:
                    self._restore(old)
                except BaseException:
                    self.suspend()  # the old settings fail now too: leave nothing behind
                    raise
            raise
        self._settings = new

    def _restore(self, old: tuple) -> None:
        """Put back the settings of the last successful :meth:`configure` (after a failed one)."""
        if self._impl is not None:
            self._impl.detach()
            self._impl = None
        self._configure(*old)

    def _configure(self, material: Material | None, lights: tuple[Light, ...] | None, shading: str, backend: str,
                   tolerance: float, color_space: str) -> None:
        restart = self._impl is None or backend != getattr(self, "requested_backend", None) \
            or color_space != getattr(self, "color_space", None) or (material is None) != (
                getattr(self, "_material", None) is None)
        self._material, self._lights = material, lights
        self.color_space = color_space
        self.requested_backend = backend
        self.requested_shading = shading
        self.tolerance = tolerance
        from .backends.shader import unsupported_kind

        if self._observer is None:
            self._observer = self.renderer.AddObserver(vtk.vtkCommand.StartEvent, self._on_render, 10.0)
        if unsupported_kind(self.actor) is not None:
            self.shading = shading
            if self._impl is not None:
                self._impl.detach()
                self._impl = None
            self._start()
            return
        self.material, self.lights = self._resolve()
        if shading == "auto":
            from .autoshade import choose_shading

            shading = choose_shading(self.actor, self.material, self.lights, tolerance,
                                     backend="numpy" if backend == "numpy" else "shader")
            if shading == "flat" and backend == "numpy" and not self._polygons_only():
                shading = "gouraud"  # points and lines have no faces: per point is what works
        self.shading = shading
        if not restart and self._impl is not None and self._impl.lights_actor:
            self._update_impl(self._drawn_shading(type(self._impl)))
            return
        if self._impl is not None:
            self._impl.detach()
            self._impl = None
        self._start()

    def suspend(self) -> None:
        """Take the lighting off the actor for a while (VTK's own rendering), keeping this object.

        :meth:`resume` puts it back with the same settings; exports use this to
        show baked colours. :func:`lighting_of` gives None meanwhile.
        """
        if self._observer is not None:
            self.renderer.RemoveObserver(self._observer)
            self._observer = None
        if self._impl is not None:
            self._impl.detach()
            self._impl = None

    def resume(self) -> None:
        """Put the lighting back after :meth:`suspend`, with the settings it had."""
        if self._impl is None and self._settings is not None:
            self.configure(*self._settings)
            self._bind()

    def remove(self) -> None:
        """Restore VTK's own rendering of the actor (same as :func:`remove`)."""
        unbind(self.actor, self)  # first: what detaching does to the renderer's props finds nothing to do
        self._unwatch()
        self.suspend()
        self._input, self._seen = None, ()  # no VTK object of the user's held
        twins.forget(self)  # its baked twin for vtk.js pages, if a serialisation made one

    def _bind(self) -> None:
        bind(self.actor, self)
        if self._watch is None:
            self._watch = _watch_props(self.renderer, key(self.actor))

    def _unwatch(self) -> None:
        if self._watch is not None:
            props, tag = self._watch
            props.RemoveObserver(tag)
            self._watch = None

    def __repr__(self) -> str:
        return (f"<lightmodel.Lighting on {type(self.actor).__name__} {key(self.actor)}: shading={self.shading!r}, "
                f"backend={self.backend!r}>")


def apply(actor: Any, material: Material | None = None, lights: Light | Sequence[Light] | None = None,
          shading: Shading = "vtk", backend: Backend = "auto", *, renderer: vtk.vtkRenderer | None = None,
          tolerance: float = 1.0, color_space: ColorSpace = "srgb") -> Lighting:
    """Light ``actor`` with lightmodel instead of VTK's built-in lighting.

    With its defaults, ``apply(actor)`` keeps VTK's picture: the material is
    the actor's property, the lights are the renderer's, and the shading is
    what VTK draws for the property's interpolation, all read again on every
    render. Each keyword is a deliberate change from it.

    Parameters
    ----------
    actor : pyvista.Actor or vtkActor
        An actor already added to a pyvista Plotter (or pass ``renderer``).
        Kinds lightmodel does not light (PBR actors, volumes, point-gaussian
        and other mappers) are left to VTK's own rendering with one warning
        naming the kind.
    material : Material, optional
        ka, kd, ks, ns. None (default): VTK's own colours per fragment (the
        property with its scalars, textures, edges and backface property), read
        on every render, so later pyvista changes (a slider on specular) show
        up. A Material sets them instead (and allows shininess past 128).
    lights : Light or sequence of Light, optional
        None (default): the renderer's VTK lights, converted on every render
        (lights switched, added or removed later are followed; shadows of
        ``pl.enable_shadows()`` are kept). Lights given here replace them on
        this actor and cast no shadows.
    shading : {"vtk", "phong", "gouraud", "flat", "auto"}
        ``"vtk"`` (default): what VTK draws for the property's interpolation:
        flat → per face, Gouraud and Phong → per fragment (VTK's OpenGL2
        mapper lights both per fragment), with VTK's own normal (point, cell,
        face, or the impostor normal of points drawn as spheres and lines
        drawn as tubes). ``"phong"``: per fragment with interpolated point
        normals; ``"gouraud"``: true per-vertex lighting (interpolated
        colours); ``"flat"``: per face. ``"auto"`` chooses the cheapest of
        flat, Gouraud and Phong whose predicted error is within ``tolerance``
        (:func:`lightmodel.autoshade.choose_shading`), once, when applied.
    backend : {"auto", "shader", "numpy"}
        ``"auto"`` uses the GLSL shader backend where it works and the NumPy
        backend otherwise (with a warning saying why). If a shader fails to
        compile at its first render, the shader backend warns once with the
        compiler log and detaches itself, ``"auto"`` attaches the NumPy backend
        (or leaves VTK's rendering where that cannot draw the actor), and the
        window is rendered again, so no frame is left black or unlit.
    renderer : vtkRenderer, optional
        Where the actor is (it must hold it, else ``ValueError``); found among
        open pyvista plotters by default.
    tolerance : float, optional
        Accepted error in CIEDE2000 for ``shading="auto"`` (default 1, about a
        just-noticeable difference).
    color_space : {"srgb", "linear"}, optional
        ``"srgb"`` (default): light the colour values as given (display
        values), as VTK does. ``"linear"``: decode every colour input
        (material coefficients, light colours, scalar colours) from sRGB,
        light and clamp in linear light, and encode the result to sRGB (per
        fragment on the shader backend, per vertex or face on the NumPy
        backend), as :func:`lightmodel.shade` with ``color_space="linear"``.

    Returns
    -------
    Lighting
        Calling :func:`apply` again on the same actor updates it in place.
        :func:`lighting_of` returns it for as long as the actor stays in its
        renderer (the return value need not be kept). When the actor leaves
        (``pl.remove_actor``, ``pl.clear``, ``pl.close``) everything lightmodel
        made for it is released at once, as by :func:`remove`; an actor added
        back with ``pl.add_actor`` is drawn by VTK until :func:`apply` is
        called again.

    Notes
    -----
    The first successful call installs lightmodel's export hooks
    (:func:`lightmodel.export.install_export_hooks`): ``pl.export_gltf``,
    ``export_html`` and trame's vtk.js views then show lightmodel actors with
    their lighting baked into colours. Importing lightmodel installs nothing.

    Raises
    ------
    TypeError, ValueError
        For an actor that is not a VTK actor, an unknown shading or backend, a
        material or lights of the wrong type, a ``renderer`` that does not
        hold the actor; before any rendering. A failed call leaves everything
        as it was.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True, window_size=(100, 100))
    >>> actor = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    >>> lm.apply(actor).shading
    'vtk'
    >>> lit = lm.apply(actor, lm.Material(diffuse="tab:blue", specular=0.4, shininess=30),
    ...                [lm.AmbientLight(0.1), lm.PointLight((2, 2, 2))], shading="gouraud", backend="numpy")
    >>> lit.backend
    'numpy'
    >>> img = pl.screenshot(return_img=True)
    >>> lm.remove(actor)
    >>> pl.close()
    """
    _check_actor(actor)
    check_choice(shading, "shading", SHADINGS)
    check_choice(backend, "backend", BACKENDS)
    check_choice(color_space, "color_space", COLOR_SPACES)
    if shading == "auto":
        from .color import check_finite_scalar

        check_finite_scalar(tolerance, "tolerance", minimum=0.0)
    given_material = None if material is None else as_material(material)
    given_lights = None if lights is None else as_lights(lights)
    if renderer is None:
        renderer = renderer_of(actor)
    elif not isinstance(renderer, vtk.vtkRenderer):
        raise TypeError(f"renderer must be a vtkRenderer, got {renderer!r}")
    elif not holds(renderer, actor):
        raise ValueError(f"renderer={renderer.GetAddressAsString('vtkObject')} does not hold the actor "
                         f"{type(actor).__name__} {key(actor)}: add it there first, or leave renderer= out to "
                         "find the plotter that holds it")
    existing = lighting_of(actor)
    if existing is not None and existing.renderer is not renderer:
        existing.remove()  # lit in another renderer before: start afresh in this one
        existing = None
    if existing is not None:
        existing.configure(given_material, given_lights, shading, backend, tolerance, color_space=color_space)
        return existing
    lit = Lighting(actor, renderer, given_material, given_lights, shading, backend, tolerance,
                   color_space=color_space)
    lit._bind()
    from .export import install_export_hooks

    install_export_hooks()  # the first successful apply: exports from here on bake lightmodel actors
    return lit


def remove(actor: Any) -> None:
    """Take lightmodel off ``actor``: the next render is VTK's own, pixel for pixel.

    Removing an actor lightmodel is not on does nothing.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True, window_size=(64, 64))
    >>> actor = pl.add_mesh(pv.Sphere())
    >>> before = pl.screenshot(return_img=True)
    >>> _ = lm.apply(actor, lm.Material(diffuse=0.5), lm.AmbientLight(), shading="flat", backend="numpy")
    >>> pl.render()
    >>> bool((pl.screenshot(return_img=True) == before).all())
    False
    >>> lm.remove(actor)
    >>> pl.render()
    >>> bool((pl.screenshot(return_img=True) == before).all())
    True
    >>> pl.close()
    """
    _check_actor(actor)
    lit = lighting_of(actor)
    if lit is not None:
        lit.remove()
