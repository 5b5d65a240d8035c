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
"""

from __future__ import annotations

import warnings
import weakref

import vtk

from .backends import BackendUnavailable
from .scene import as_lights, as_material

__all__ = ["apply", "remove", "Lighting", "lighting_of", "SHADINGS", "BACKENDS"]

#: Shading modes: per fragment, per vertex, per face; "auto" picks one of them per actor
#: from a ΔE tolerance (:func:`lightmodel.autoshade.choose_shading`).
SHADINGS = ("phong", "gouraud", "flat", "auto")
#: Backends: the shader where it works, else NumPy; or one of them explicitly.
BACKENDS = ("auto", "shader", "numpy")
#: Colour spaces lighting happens in: display values as VTK ("srgb"), or linear light.
COLOR_SPACES = ("srgb", "linear")

# actor address -> weakref to its Lighting. The Lighting is kept alive by its own
# renderer observer, so closing the plotter (pyvista removes every observer of its
# renderers) frees it, the backend and their references to VTK objects.
_BINDINGS: dict = {}


def _key(actor) -> str:
    return actor.GetAddressAsString("vtkObject")


def _check_actor(actor):
    if not isinstance(actor, vtk.vtkActor):
        raise TypeError(f"actor must be a pyvista or VTK actor (vtkActor), got {actor!r} ({type(actor).__name__})")


def _find_renderer(actor):
    """The renderer holding ``actor``, looked up among live pyvista plotters."""
    try:
        from pyvista.plotting.plotter import _ALL_PLOTTERS
    except ImportError:  # pragma: no cover - pyvista moved it
        _ALL_PLOTTERS = {}
    for plotter in list(_ALL_PLOTTERS.values()):
        for ren in getattr(plotter, "renderers", []):
            if ren.GetActors().IsItemPresent(actor) or ren.GetViewProps().IsItemPresent(actor):
                return ren
    raise ValueError(
        f"actor {actor.GetAddressAsString('vtkObject')} is not in any open pyvista Plotter; "
        "add it first (pl.add_mesh) or pass renderer="
    )


def _check_choice(value, name, options):
    if value not in options:
        raise ValueError(f"{name}={value!r} is not one of {', '.join(map(repr, options))}")


def _warn(message):
    warnings.warn(message, RuntimeWarning, stacklevel=3)


class Lighting:
    """lightmodel's lighting on one actor (what :func:`apply` returns).

    Attributes
    ----------
    actor, renderer
        Where it is.
    shading : str
        The shading mode in use (``"auto"`` resolved to one of the others).
    requested_shading : str
        What :func:`apply` was asked for.
    backend : str
        The backend in use: ``"shader"`` or ``"numpy"``.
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

    def __init__(self, actor, renderer, material, lights, shading, backend, tolerance=1.0, color_space="srgb"):
        self.actor, self.renderer = actor, renderer
        self._user_prop = actor.GetProperty()
        self.user_mapper = actor.GetMapper()
        self._impl = None
        self._observer = None
        self.color_space = color_space
        self.tolerance = tolerance
        try:
            self.configure(material, lights, shading, backend, tolerance, color_space=color_space)
        except BaseException:
            self.remove()  # leave no observer behind when no backend could attach
            raise

    # ----------------------------------------------------------------- resolving
    @property
    def user_property(self):
        return self._user_prop

    @property
    def given_material(self):
        return self._material

    @property
    def given_lights(self):
        return self._lights

    def _resolve(self):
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

    def _on_render(self, _obj, _event):
        # Runs before the backend's own StartEvent observer (higher priority).
        if self._material is not None and self._lights is not None:
            return
        material, lights = self._resolve()
        if (material, lights) != (self.material, self.lights) and self._impl is not None:
            self.material, self.lights = material, lights
            self._impl.update(material, lights, self._impl_shading())

    # ----------------------------------------------------------------- backends
    def _impl_shading(self):
        if self._impl is not None and self._impl.name == "numpy" and self.shading == "phong":
            return "gouraud"
        return self.shading

    def _start(self):
        material, lights = self.material, self.lights
        if self.requested_backend in ("auto", "shader"):
            from .backends.shader import ShaderBackend

            try:
                self._impl = ShaderBackend(self.actor, self.renderer, material, lights, self.shading,
                                           on_failure=self._on_shader_failure if self.requested_backend == "auto"
                                           else None, color_space=self.color_space)
                return
            except BackendUnavailable as exc:
                if self.requested_backend == "shader":
                    raise
                _warn(f"lightmodel: the shader backend is unavailable ({exc}); using the NumPy backend")
        self._start_numpy()

    def _start_numpy(self):
        from .backends.numpy import NumpyBackend

        shading = self.shading
        if shading == "phong":
            if self.requested_backend == "numpy":
                raise ValueError(
                    "shading='phong' lights per fragment, which the NumPy backend does not do: use "
                    "backend='shader' (or 'auto'), shading='gouraud' or 'flat', or lm.render_reference for a "
                    "per-pixel NumPy image"
                )
            _warn("lightmodel: the NumPy backend lights per vertex; showing shading='gouraud' instead of 'phong'")
            shading = "gouraud"
        self._impl = NumpyBackend(self.actor, self.renderer, self.material, self.lights, shading,
                                  color_space=self.color_space)

    def _on_shader_failure(self, log):
        self._impl = None
        self._start_numpy()

    # ----------------------------------------------------------------- public
    @property
    def backend(self) -> str:
        return None if self._impl is None else self._impl.name

    @property
    def implementation(self):
        """The backend object (ShaderBackend or NumpyBackend), for inspection."""
        return self._impl

    def configure(self, material, lights, shading, backend, tolerance=1.0, color_space="srgb"):
        """Apply new settings in place (what a second :func:`apply` call does)."""
        _check_choice(color_space, "color_space", COLOR_SPACES)
        self._material = None if material is None else as_material(material)
        self._lights = None if lights is None else as_lights(lights)
        restart = self._impl is None or backend != getattr(self, "requested_backend", None)
        self.color_space = color_space
        self.requested_backend = backend
        self.requested_shading = shading
        self.tolerance = tolerance
        self.material, self.lights = self._resolve()
        if shading == "auto":
            from .autoshade import choose_shading

            shading = choose_shading(self.actor, self.material, self.lights, tolerance,
                                     backend="numpy" if backend == "numpy" else "shader")
        self.shading = shading
        if self._observer is None:
            self._observer = self.renderer.AddObserver(vtk.vtkCommand.StartEvent, self._on_render, 10.0)
        if not restart and self._impl is not None:
            try:
                self._impl.update(self.material, self.lights, self._impl_shading(), color_space=color_space)
                return
            except (BackendUnavailable, ValueError):
                pass
        if self._impl is not None:
            self._impl.detach()
            self._impl = None
        self._start()

    def suspend(self):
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

    def resume(self):
        """Put the lighting back after :meth:`suspend`, with the settings it had."""
        if self._impl is None:
            self.configure(self._material, self._lights, self.requested_shading, self.requested_backend,
                           self.tolerance, color_space=self.color_space)
            _BINDINGS[_key(self.actor)] = weakref.ref(self)

    def remove(self):
        """Restore VTK's own rendering of the actor (same as :func:`remove`)."""
        self.suspend()
        ref = _BINDINGS.get(_key(self.actor))
        if ref is not None and ref() in (self, None):
            del _BINDINGS[_key(self.actor)]

    def __repr__(self):
        return (f"<lightmodel.Lighting on {type(self.actor).__name__} {_key(self.actor)}: shading={self.shading!r}, "
                f"backend={self.backend!r}>")


def apply(actor, material=None, lights=None, shading="phong", backend="auto", *, renderer=None, tolerance=1.0,
          color_space="srgb"):
    """Light ``actor`` with lightmodel instead of VTK's built-in lighting.

    Parameters
    ----------
    actor : pyvista.Actor or vtkActor
        An actor already added to a pyvista Plotter (or pass ``renderer``).
    material : Material, optional
        ka, kd, ks, ns. None (default): read from the actor's property on every
        render, so later pyvista changes (a slider on specular) show up.
    lights : Light or sequence of Light, optional
        None (default): the renderer's VTK lights, converted on every render.
    shading : {"phong", "gouraud", "flat", "auto"}
        Per fragment (interpolated normals), per vertex (interpolated
        colours) or per face. ``"auto"`` chooses the cheapest of flat, Gouraud
        and Phong whose predicted error is within ``tolerance``
        (:func:`lightmodel.autoshade.choose_shading`), once, when applied.
    backend : {"auto", "shader", "numpy"}
        ``"auto"`` uses the GLSL shader backend where it works and the NumPy
        backend otherwise (with a warning saying why). If a shader fails to
        compile at its first render, the shader backend warns once with the
        compiler log and detaches itself, ``"auto"`` attaches the NumPy backend,
        and the window is rendered again, so no frame is left black or unlit.
    renderer : vtkRenderer, optional
        Where the actor is; found among open pyvista plotters by default.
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

    Raises
    ------
    TypeError, ValueError
        For an actor that is not a vtkActor, an unknown shading or backend, a
        material or lights of the wrong type; before any rendering.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True, window_size=(100, 100))
    >>> actor = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    >>> lit = lm.apply(actor, lm.Material(diffuse="tab:blue", specular=0.4, shininess=30),
    ...                [lm.AmbientLight(0.1), lm.PointLight((2, 2, 2))], shading="gouraud", backend="numpy")
    >>> lit.backend
    'numpy'
    >>> img = pl.screenshot(return_img=True)
    >>> lm.remove(actor)
    >>> pl.close()
    """
    _check_actor(actor)
    _check_choice(shading, "shading", SHADINGS)
    _check_choice(backend, "backend", BACKENDS)
    _check_choice(color_space, "color_space", COLOR_SPACES)
    if shading == "auto":
        from .color import check_finite_scalar

        check_finite_scalar(tolerance, "tolerance", minimum=0.0)
    if material is not None:
        material = as_material(material)
    if lights is not None:
        lights = as_lights(lights)
    if renderer is None:
        renderer = _find_renderer(actor)
    elif not isinstance(renderer, vtk.vtkRenderer):
        raise TypeError(f"renderer must be a vtkRenderer, got {renderer!r}")
    existing = lighting_of(actor)
    if existing is not None:
        existing.configure(material, lights, shading, backend, tolerance, color_space=color_space)
        return existing
    lit = Lighting(actor, renderer, material, lights, shading, backend, tolerance, color_space=color_space)
    _BINDINGS[_key(actor)] = weakref.ref(lit)
    # From the first lightmodel actor on, pyvista's export_gltf/export_html/export_vtksz
    # bake lightmodel actors into colours (plotters without any export as before).
    from .export import install_export_hooks

    install_export_hooks()
    return lit


def lighting_of(actor):
    """The :class:`Lighting` lightmodel put on ``actor``, or None."""
    key = _key(actor)
    ref = _BINDINGS.get(key)
    lit = None if ref is None else ref()
    if ref is not None and lit is None:
        del _BINDINGS[key]  # its plotter was closed
    if lit is None or lit.actor is not actor or lit._impl is None:
        return None
    return lit


def remove(actor) -> None:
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
