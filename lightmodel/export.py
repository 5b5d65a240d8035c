"""Sharing lightmodel scenes: bake the lighting into per-vertex colours.

pyvista's browser views and exports (trame's vtk.js views: the ``"client"``
and ``"html"`` Jupyter backends, the client side of ``"trame"``,
``pl.trame.export_html``, ``export_vtksz``; ``export_gltf``) carry geometry,
colours and VTK's own material settings, never shader replacements or Python
observers. A lightmodel actor would arrive there lit by the viewer's lighting,
not by lightmodel. This module evaluates the actor's *current* lighting with
the NumPy model (:func:`lightmodel.shade`) and shows it as per-vertex RGB
colours for the duration of the serialisation, so what a user shares looks
like what they saw. Server-side rendering (``jupyter_backend="trame"`` or
``"server"``, ``lightmodel explore``: the VTK pipeline itself) keeps the
shaders, follows every camera move and needs none of this.

Defines
-------
actor_colors, baked
    From :mod:`lightmodel.bake` (how a bake is made and shown).
baked_plotter
    Context manager: every lightmodel actor of a plotter or render window
    (``lm.apply``) is taken off lightmodel, shows its baked colours, and is
    put back on exit.
lightmodel_actors
    The actors of a plotter that lightmodel lights.
export_gltf
    ``Plotter.export_gltf`` with lightmodel actors baked, their glTF
    materials marked ``KHR_materials_unlit`` (white base colour) so viewers
    show the baked colours as they are.
install_export_hooks, uninstall_export_hooks
    Make every serialisation for a browser viewer bake lightmodel actors by
    itself (a scene without lightmodel actors is serialised exactly as
    before). Installed by the first successful :func:`lightmodel.apply` and
    when the pyvista plugin (``lightmodel_pyvista``) is imported; never by
    ``import lightmodel``. Uninstalling takes off lightmodel's layer only.

Where to hook, and why there
----------------------------
Users call ``pl.export_gltf(...)``, ``pl.trame.export_html(...)`` or
``pl.show(jupyter_backend="client")``; a separate lightmodel call alone would
leave the ordinary ones silently showing unlit meshes, the surprise this
module exists to prevent. So the serialisers themselves are wrapped, at class
level, once: ``BasePlotter.export_gltf``, and the one method of trame-vtk
through which every vtk.js scene passes (``vtkWebLocalRendering.get_view_state``:
exports, the first push of a view and each update after it; there, each
live actor also carries its baked twin for browsers without WebGL2,
:mod:`lightmodel.twins`). Each wrapper
looks for lightmodel actors (:func:`lightmodel.lighting_of`) and, only when
it finds some, bakes them for the duration of the call and warns once per
kind. trame is patched when it is imported, never imported for it.

trame-pyvista's live VTK.wasm view (``PyVistaWasmView``) runs VTK itself in
the browser and redraws without Python: it cannot be baked, and lightmodel
actors there show VTK's own lighting (a warning says so when such a view is
made); its exports (``export_wazex``, ``export_wasm_html``) are baked.
``with pl.lightmodel.baked():`` bakes by hand for any other consumer.

Where baking is not exact
-------------------------
* Colours are per vertex and interpolated linearly by the viewer, as
  Gouraud shading; Phong (per-fragment) highlights between vertices are
  smoothed out and flat shading is shown smooth. Refine the mesh for
  sharper highlights.
* One colour per vertex cannot be two-sided: baked colours light the front
  side (the normals as they are), so a viewer turning the model sees the far
  side of a closed surface in shadow, as it should be; the back side of an
  open sheet, which VTK lights with the flipped normal, is shaded as its
  front. ``actor_colors(..., two_sided=True)`` instead flips, per vertex, the
  normals facing away from the export-time eye.
* The lighting is frozen for the camera at export time: the viewer's camera
  moves, the highlights don't. In the ``"client"`` Jupyter mode the browser
  moves the camera without Python: highlights stay where they were for the
  camera of the last update from Python (any ``pl.render()`` re-bakes).
* Cell scalars are averaged to the points before lighting.
"""

from __future__ import annotations

import contextlib
import contextvars
import functools
import json
import os
import sys
from collections.abc import Callable, Iterator
from types import ModuleType
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .bake import BAKED_ARRAY, SENTINEL, actor_colors, baked
from .userwarn import warn

if TYPE_CHECKING:
    from importlib.abc import Loader
    from importlib.machinery import ModuleSpec

    from .lighting import Lighting

__all__ = [
    "actor_colors",
    "baked",
    "baked_plotter",
    "lightmodel_actors",
    "current_colors",
    "export_gltf",
    "install_export_hooks",
    "uninstall_export_hooks",
    "BAKED_ARRAY",
    "warn_baking",
]

_WARNED: set[str] = set()


def warn_baking(what: str, why: str = "") -> None:
    """Warn, once per kind of export, that lightmodel lighting is baked (``why``: the reason, if not the kind)."""
    if what in _WARNED:
        return
    _WARNED.add(what)
    detail = ("re-baked at every update from Python; the highlights stay put while the browser turns the camera"
              if what == VTKJS else "frozen for this camera")
    carries = f"draws lightmodel's shaders live, but not for {why}" if why else "carries colours, not shaders"
    warn(f"lightmodel: {what} {carries}: lightmodel actors are shown with their current "
         f"lighting baked into per-vertex colours ({detail}); the server modes (jupyter_backend='trame' or "
         "'server') keep lightmodel's shaders", UserWarning)


def _mark_unlit(path: str | os.PathLike[str]) -> int:
    """Mark the baked materials of a .gltf file unlit (white base colour); count them."""
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):  # pragma: no cover - binary or unreadable
        return 0
    count = 0
    for mat in doc.get("materials", []):
        pbr = mat.get("pbrMetallicRoughness", {})
        base = pbr.get("baseColorFactor")
        if base and np.allclose(base[:3], SENTINEL, rtol=0, atol=2.0**-22):
            pbr["baseColorFactor"] = [1.0, 1.0, 1.0, base[3] if len(base) > 3 else 1.0]
            pbr["metallicFactor"] = 0.0
            pbr["roughnessFactor"] = 1.0
            mat.setdefault("extensions", {})["KHR_materials_unlit"] = {}
            count += 1
    if count:
        used = doc.setdefault("extensionsUsed", [])
        if "KHR_materials_unlit" not in used:
            used.append("KHR_materials_unlit")
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(doc, fh)
    return count


def _renderers_of(scene: Any) -> list[Any]:
    """The renderers of a pyvista plotter or of a vtkRenderWindow."""
    if hasattr(scene, "renderers"):
        return list(scene.renderers)
    if hasattr(scene, "GetRenderers"):
        collection = scene.GetRenderers()
        return [collection.GetItemAsObject(i) for i in range(collection.GetNumberOfItems())]
    raise TypeError(f"expected a pyvista Plotter or a vtkRenderWindow, got {scene!r}")


def lightmodel_actors(plotter: Any) -> dict[Any, Lighting]:
    """``{actor: Lighting}`` for the actors of ``plotter`` that lightmodel lights.

    Parameters
    ----------
    plotter : pyvista.Plotter or vtkRenderWindow
        Every renderer of it is searched.

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True)
    >>> _ = pl.add_mesh(pv.Sphere())
    >>> lightmodel_actors(pl)
    {}
    >>> lightmodel_actors(pl.render_window)
    {}
    >>> pl.close()
    """
    from .bindings import lighting_of

    out: dict[Any, Lighting] = {}
    for renderer in _renderers_of(plotter):
        actors = renderer.GetActors()
        for i in range(actors.GetNumberOfItems()):
            actor = actors.GetItemAsObject(i)
            lit = lighting_of(actor)
            if lit is not None:
                out[actor] = lit
    return out


@contextlib.contextmanager
def baked_plotter(plotter: Any, select: Callable[[Any], bool] | None = None) -> Iterator[tuple[Any, ...]]:
    """Every lightmodel actor of ``plotter`` shows its current lighting as colours.

    ``plotter`` is a pyvista Plotter or a vtkRenderWindow. Each actor is taken off lightmodel (:func:`lightmodel.remove`, which
    restores the user's mapper and property), shows baked per-vertex colours
    (:func:`baked`), and on exit gets lightmodel back with the settings it had
    (material, lights, shading, backend). A plotter without lightmodel actors
    is left alone. ``select(actor)``, when given, picks the actors to bake.

    Examples
    --------
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.add_mesh(pv.Sphere())
    >>> _ = lm.apply(actor, backend="numpy", shading="gouraud")
    >>> with baked_plotter(pl):
    ...     lm.lighting_of(actor) is None
    True
    >>> lm.lighting_of(actor).backend
    'numpy'
    >>> pl.close()
    """
    found = {a: lit for a, lit in lightmodel_actors(plotter).items() if select is None or select(a)}
    for lit in found.values():
        lit.suspend()  # the same Lighting comes back: handles the user holds stay valid
    try:
        with baked({a: (lit.given_material, lit.given_lights, lit.renderer, lit.color_space)
                    for a, lit in found.items()}):
            yield tuple(found)
    finally:
        for lit in found.values():
            lit.resume()


def current_colors(actor: Any) -> np.ndarray:
    """The per-point colours lightmodel gives ``actor`` now (NumPy model, float RGB).

    The actor must be lit by lightmodel (:func:`lightmodel.apply`); it is taken
    off briefly to read the user's mapper and property, and put back.
    """
    from .bindings import lighting_of

    lit = lighting_of(actor)
    if lit is None:
        raise ValueError("the actor is not lit by lightmodel (call lightmodel.apply first)")
    lit.suspend()
    try:
        return actor_colors(actor, lit.renderer, lit.given_material, lit.given_lights, color_space=lit.color_space)
    finally:
        lit.resume()


class _Hook:
    """One method lightmodel wrapped: where, what it replaced, and whether the wrapper bakes."""

    def __init__(self, owner: type, name: str, original: Any) -> None:
        self.owner, self.name, self.original = owner, name, original
        self.active = True
        self.wrapper: Any = None


# The methods the hooks wrapped, by "module.Class.method" (uninstall_export_hooks puts them back, or
# turns a wrapper another plugin wrapped in its turn into a pass-through).
_HOOKS: dict[str, _Hook] = {}
_GLTF = "pyvista.plotting.plotter.BasePlotter.export_gltf"
_INSTALLED = False


def export_gltf(plotter: Any, filename: str | os.PathLike[str], *, unlit: bool = True, **kwargs: Any) -> Any:
    """Export a plotter to glTF with its lightmodel actors baked.

    Parameters
    ----------
    plotter : pyvista.Plotter
    filename : str or path
        The ``.gltf`` file (VTK's exporter writes glTF JSON).
    unlit : bool, optional
        Mark the baked actors' materials ``KHR_materials_unlit`` with a white
        base colour, so viewers show the baked colours without lighting them
        again. Default True.
    **kwargs
        ``Plotter.export_gltf``'s (``inline_data``, ``rotate_scene``,
        ``save_normals``).

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> pl = pv.Plotter(off_screen=True)
    >>> actor = pl.add_mesh(pv.Sphere(), color="tan")
    >>> _ = lm.apply(actor, backend="numpy", shading="gouraud")
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "scene.gltf"
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     export_gltf(pl, path)
    >>> doc = json.loads(path.read_text())
    >>> "COLOR_0" in doc["meshes"][0]["primitives"][0]["attributes"]
    True
    >>> pl.close()
    """
    import pyvista as pv

    hook = _HOOKS.get(_GLTF)
    export = hook.original if hook is not None else pv.BasePlotter.export_gltf
    if not lightmodel_actors(plotter):
        return export(plotter, filename, **kwargs)
    warn_baking("glTF export")
    with baked_plotter(plotter):
        result = export(plotter, filename, **kwargs)
    if unlit:
        _mark_unlit(filename)
    return result


def _baking_call(original: Callable[..., Any], scene_of: Callable[..., Any], what: str,
                 why_baked: Callable[[Any, Any], str | None] | None = None) -> Callable[..., Any]:
    """``original`` with the lightmodel actors of ``scene_of(*args)`` baked for the call
    (with ``why_baked(actor, lighting)``: only those it gives a reason for)."""

    def bake(*args: Any, **kwargs: Any) -> Any:
        scene = scene_of(*args)
        found = {} if scene is None else lightmodel_actors(scene)
        reasons = {a: "" if why_baked is None else why_baked(a, lit) for a, lit in found.items()}
        to_bake = {a for a, why in reasons.items() if why is not None}
        if not to_bake:
            return original(*args, **kwargs)
        warn_baking(what, "; ".join(sorted({why for why in reasons.values() if why})))
        with baked_plotter(scene, select=to_bake.__contains__):
            return original(*args, **kwargs)

    return bake


def _hook(owner: type, name: str, make: Callable[[Callable[..., Any]], Callable[..., Any]]) -> None:
    """Wrap ``owner.name`` with ``make(original)``, once; a wrapper left as a pass-through bakes again."""
    key = f"{owner.__module__}.{owner.__qualname__}.{name}"
    hook = _HOOKS.get(key)
    if hook is not None:
        hook.active = True
        return
    original = owner.__dict__[name]
    hook = _HOOKS[key] = _Hook(owner, name, original)
    baking = make(original)

    @functools.wraps(original)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        if not hook.active:  # uninstalled while another plugin's wrapper still calls this one
            return original(*args, **kwargs)
        return baking(*args, **kwargs)

    wrapper.__dict__["_lightmodel_original"] = original
    hook.wrapper = wrapper
    setattr(owner, name, wrapper)


def _install_gltf_hook() -> None:
    import pyvista as pv

    def make(original: Callable[..., Any]) -> Callable[..., Any]:
        def gltf(self: Any, filename: str | os.PathLike[str], *args: Any, unlit: bool = True, **kwargs: Any) -> Any:
            if args:  # pyvista's positional inline_data, rotate_scene, save_normals
                kwargs.update(zip(("inline_data", "rotate_scene", "save_normals"), args))
            return export_gltf(self, filename, unlit=unlit, **kwargs)

        return gltf

    owner = next(c for c in pv.BasePlotter.__mro__ if "export_gltf" in c.__dict__)
    _hook(owner, "export_gltf", make)


class _AfterImport:
    """A ``sys.meta_path`` finder that runs a callback right after a module is first imported.

    The hooks patch trame's classes; importing trame just to patch it would
    cost a second (trame-pyvista) in every script that never uses it.
    """

    def __init__(self) -> None:
        self.callbacks: dict[str, list[Callable[[ModuleType], None]]] = {}

    def find_spec(self, name: str, path: Any = None, target: Any = None) -> ModuleSpec | None:
        if name not in self.callbacks:
            return None
        import importlib.util

        sys.meta_path.remove(self)  # find the real spec without finding ourselves
        try:
            spec = importlib.util.find_spec(name)
        finally:
            sys.meta_path.insert(0, self)
        if spec is None or spec.loader is None:
            return spec
        loader, callbacks = spec.loader, self.callbacks.pop(name)
        exec_module = loader.exec_module

        def run_then_hook(module: ModuleType) -> None:
            exec_module(module)
            for callback in callbacks:
                callback(module)

        spec.loader = cast("Loader", _LoaderProxy(loader, run_then_hook))
        return spec


class _LoaderProxy:
    def __init__(self, loader: Loader, exec_module: Callable[[ModuleType], None]) -> None:
        self._loader, self.exec_module = loader, exec_module

    def create_module(self, spec: ModuleSpec) -> ModuleType | None:
        return self._loader.create_module(spec)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._loader, name)


_AFTER_IMPORT = _AfterImport()


def _when_imported(name: str, callback: Callable[[ModuleType], None]) -> None:
    """``callback(module)`` now if ``name`` is imported, else right after it is."""
    if name in sys.modules:
        callback(sys.modules[name])
        return
    _AFTER_IMPORT.callbacks.setdefault(name, []).append(callback)
    if _AFTER_IMPORT not in sys.meta_path:
        sys.meta_path.insert(0, _AFTER_IMPORT)


def _hook_vtkjs(module: ModuleType) -> None:
    """Bake wherever trame serialises a render window for vtk.js (one method does all of it)."""
    from . import webgl
    from .twins import twins

    cls = module.vtkWebLocalRendering

    def window_of(protocol: Any, view_id: Any, *_: Any) -> Any:
        return protocol.get_view(view_id)

    def make(original: Callable[..., Any]) -> Callable[..., Any]:
        def with_twins(*args: Any, **kwargs: Any) -> Any:  # the bake of each live actor, for WebGL1 browsers
            scene = None if _STANDALONE.get() else window_of(*args)
            with twins({} if scene is None else lightmodel_actors(scene)):
                return original(*args, **kwargs)

        baking = _baking_call(with_twins, window_of, VTKJS, webgl.why_baked)  # what vtk.js cannot draw live

        def get_view_state(*args: Any, **kwargs: Any) -> Any:
            with webgl.serializing():  # the others carry lightmodel's shaders (lightmodel.webgl)
                return baking(*args, **kwargs)

        return get_view_state

    _hook(cls, "get_view_state", make)

    def make_standalone(original: Callable[..., Any]) -> Callable[..., Any]:
        def get_standalone_state(protocol: Any, *args: Any, **kwargs: Any) -> Any:
            # An export shares the synchronisation context of the client views on the same trame
            # server, and records the props it sent (no twins) as what those views have: the next
            # update of a view would then never remove a twin it holds. What views have is put back.
            context = getattr(protocol, "context", None)
            sent = getattr(context, "last_dependencies_mapping", None)
            saved = None if sent is None else {k: list(v) for k, v in sent.items()}
            token = _STANDALONE.set(True)
            try:
                return original(protocol, *args, **kwargs)
            finally:
                _STANDALONE.reset(token)
                if saved is not None and context is not None:
                    context.last_dependencies_mapping = saved

        return get_standalone_state

    if "get_standalone_state" in cls.__dict__:
        _hook(cls, "get_standalone_state", make_standalone)


#: Set inside trame-vtk's standalone export (``export_html``, ``export_vtksz``, the ``"html"`` Jupyter backend):
#: its viewer (trame-vtk's static_viewer.html) opens WebGL2 only, so a live actor's baked twin
#: (lightmodel.twins, drawn only without WebGL2) would be dead weight there and is left out.
_STANDALONE: contextvars.ContextVar[bool] = contextvars.ContextVar("lightmodel_standalone", default=False)


def _hook_wasm_exports(module: ModuleType) -> None:
    cls = module.TrameComponent
    for name in ("export_wazex", "export_wasm_html"):
        if name in cls.__dict__:
            _hook(cls, name, lambda original: _baking_call(original, lambda component, *_: component._plotter,
                                                           "a VTK.wasm export"))


def _hook_wasm_view(module: ModuleType) -> None:
    cls = module.PyVistaWasmView

    def make(original_init: Callable[..., Any]) -> Callable[..., Any]:
        def __init__(self: Any, plotter: Any, *args: Any, **kwargs: Any) -> None:
            if lightmodel_actors(plotter):
                warn(WASM_VIEW_WARNING, UserWarning)
            original_init(self, plotter, *args, **kwargs)

        return __init__

    _hook(cls, "__init__", make)


#: What the vtk.js baking warns about (once per process).
VTKJS = "a vtk.js view or export (trame client/html modes, export_html, export_vtksz)"

WASM_VIEW_WARNING = (
    "lightmodel: trame-pyvista's live VTK.wasm view (PyVistaWasmView) runs VTK in the browser without "
    "lightmodel's Python side: lightmodel actors there show VTK's own lighting. Use a server view "
    "(jupyter_backend='trame' or 'server') or a vtk.js view ('client'), where lightmodel's lighting is "
    "rendered or baked"
)


def install_export_hooks() -> None:
    """Bake lightmodel actors wherever pyvista or trame serialise a scene for a viewer (idempotent).

    * ``Plotter.export_gltf``: baked, materials marked unlit (:func:`export_gltf`).
    * Every vtk.js serialisation of a render window by trame
      (``trame_vtk``'s local-rendering protocol): ``pl.trame.export_html``,
      ``pl.trame.export_vtksz``, pyvista's deprecated ``pl.export_html`` and
      ``pl.export_vtksz`` (which call them), the ``"client"`` and ``"html"``
      Jupyter backends and the client side of ``"trame"``; re-baked at every
      update of a view, so changes in Python show on the next update.
    * trame-pyvista's VTK.wasm exports (``export_wazex``, ``export_wasm_html``).
      Its live WASM view cannot be baked (no Python runs when it redraws): it
      warns that lightmodel actors there show VTK's own lighting.

    Each kind warns once per process that it carries baked colours. Scenes
    without lightmodel actors are serialised exactly as before. Importing
    lightmodel installs nothing: the first successful :func:`lightmodel.apply`
    calls this, and so does importing the lightmodel pyvista plugin
    (``lightmodel_pyvista``, which pyvista does on the first ``pl.lightmodel``
    or ``mesh.lightmodel``). trame's classes are patched when trame is
    imported (an import hook on ``sys.meta_path`` until then), never imported
    for it.

    Examples
    --------
    >>> install_export_hooks()
    >>> import pyvista as pv
    >>> hasattr(pv.BasePlotter.export_gltf, "_lightmodel_original")
    True
    """
    global _INSTALLED
    if _INSTALLED:
        return
    _install_gltf_hook()
    _when_imported("trame_vtk.modules.vtk.protocols.local_rendering", _hook_vtkjs)
    _when_imported("trame_pyvista.components", _hook_wasm_exports)
    _when_imported("trame_pyvista.wasm_view", _hook_wasm_view)
    _INSTALLED = True


def uninstall_export_hooks() -> None:
    """Take lightmodel's layer off every method :func:`install_export_hooks` wrapped.

    Where lightmodel's wrapper is still the method, the method it replaced is
    put back. Where another plugin wrapped lightmodel's wrapper in its turn,
    that plugin's wrapper stays and lightmodel's becomes a pass-through (it
    calls what it replaced, baking nothing); installing again turns it back on.
    The pending import hook for trame is removed from ``sys.meta_path``.
    """
    global _INSTALLED
    for key, hook in list(_HOOKS.items()):
        if hook.owner.__dict__.get(hook.name) is hook.wrapper:
            setattr(hook.owner, hook.name, hook.original)
            del _HOOKS[key]
        else:
            hook.active = False
    _AFTER_IMPORT.callbacks.clear()
    if _AFTER_IMPORT in sys.meta_path:
        sys.meta_path.remove(_AFTER_IMPORT)
    _INSTALLED = False
