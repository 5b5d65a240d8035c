"""The ``lightmodel explore`` web page: trame (vuetify 3) around :class:`ExploreSession`.

Defines
-------
build
    The trame server, page and controls for a scene (not started).
serve
    Build and run it on 127.0.0.1 (unless told otherwise), printing its URL
    with the run's secret.
page_url
    The URL it prints and opens.
redirect_page
    The private file it opens the browser on (the URL's secret is not in
    the browser's command line, which every user of the machine can read).
TITLE
    The page's title.

Only the page the explorer served can drive it: the URL carries a per-run
secret that every WebSocket must present before any state is exchanged,
requests whose ``Host`` or (for a WebSocket) ``Origin`` is not the served
page's get 403 (:mod:`lightmodel.tools.explore.guard`), and the options trame
would read from ``sys.argv``, ``TRAME_ARGS`` or ``TRAME_LOG_NETWORK`` are the
explorer's own. The
page never says where to save (:mod:`lightmodel.tools.explore.saving`) and
every value it sets is checked (:mod:`lightmodel.tools.explore.controls`).

The views are trame-pyvista's server-rendering views (``mode="server"``): the
images are rendered by VTK on the server, so lightmodel's shaders draw the
left view and follow every camera move. Controls change the session
immediately and push both images; the ΔE readout against the per-pixel
reference waits until the controls and the camera have rested for
:data:`SETTLE_S` (it costs a reference render), so it never slows a drag.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import importlib
import math
import os
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import lightmodel as lm
from lightmodel.options import BACKENDS, COLOR_SPACES, SHADINGS, SPECULAR_MODELS

from .controls import LIGHT_TYPES, Accepted
from .guard import LOOPBACK, new_secret
from .saving import DEFAULT_NAME, SaveTarget
from .scene import ExploreScene
from .session import ExploreSession

# trame is the `explore` extra: importing this module without it raises ModuleNotFoundError naming the
# missing package (trame ships no type information: its modules are read as Any)
_trame_app: Any = importlib.import_module("trame.app")
_vuetify3_ui: Any = importlib.import_module("trame.ui.vuetify3")
_html: Any = importlib.import_module("trame.widgets.html")
_v3: Any = importlib.import_module("trame.widgets.vuetify3")
_pyvista_ui: Any = importlib.import_module("trame_pyvista.ui")

__all__ = ["build", "serve", "page_url", "redirect_page", "SETTLE_S", "TITLE"]

#: The page's title (the browser's tab).
TITLE = "lightmodel explore"

#: Seconds the controls and the camera must rest before the ΔE readout is recomputed.
SETTLE_S = 0.6


def _hex(rgb: Iterable[float]) -> str:
    return "#" + "".join(f"{round(min(max(c, 0.0), 1.0) * 255):02x}" for c in rgb)


def _rgb(hex_colour: str) -> tuple[float, float, float]:
    h = hex_colour.lstrip("#")
    r, g, b = (int(h[i:i + 2], 16) / 255 for i in (0, 2, 4))
    return (r, g, b)


def _split(rgb: Sequence[float]) -> tuple[float, str]:
    """A coefficient and a colour whose product is ``rgb`` (the largest channel is the coefficient)."""
    k = max(rgb)
    return (float(k), _hex([c / k for c in rgb]) if k > 0 else "#ffffff")


def _light_state(light: lm.Light) -> dict[str, Any]:
    d = {"type": {lm.AmbientLight: "ambient", lm.PointLight: "point", lm.DirectionalLight: "directional",
                  lm.SpotLight: "spot", lm.HemisphereLight: "hemisphere"}[type(light)],
         "intensity": float(light.intensity), "temperature": float(light.temperature or 0.0),
         "La": _hex(light.La), "Ld": _hex(light.Ld), "Ls": _hex(light.Ls), "frame": light.frame}
    pos = getattr(light, "position", (0.0, 0.0, 1.0))
    direction = getattr(light, "direction", (0.0, 0.0, -1.0))
    up = getattr(light, "up", (0.0, 0.0, 1.0))
    d.update(px=pos[0], py=pos[1], pz=pos[2], dx=direction[0], dy=direction[1], dz=direction[2],
             cone_angle=float(getattr(light, "cone_angle", 30.0)), ux=up[0], uy=up[1], uz=up[2],
             sky=_hex(getattr(light, "sky", (0.6, 0.75, 1.0))), ground=_hex(getattr(light, "ground", (0.3, 0.25, 0.2))))
    return d


def _light_from_state(d: dict[str, Any]) -> lm.Light:
    temperature = float(d["temperature"]) or None
    colours: dict[str, tuple[float, float, float]] = (
        {} if temperature else {"diffuse": _rgb(d["Ld"]), "specular": _rgb(d["Ls"])})
    common: dict[str, Any] = dict(intensity=float(d["intensity"]), temperature=temperature, **colours)
    kind = d["type"]
    pos = (float(d["px"]), float(d["py"]), float(d["pz"]))
    direction = (float(d["dx"]), float(d["dy"]), float(d["dz"]))
    if kind == "ambient":
        return lm.AmbientLight(None if temperature else _rgb(d["La"]), float(d["intensity"]),
                               temperature=temperature)
    if kind == "hemisphere":  # its own colours; no temperature
        return lm.HemisphereLight(_rgb(d["sky"]), _rgb(d["ground"]), (float(d["ux"]), float(d["uy"]), float(d["uz"])),
                                  float(d["intensity"]), frame=d["frame"])
    if kind == "point":
        return lm.PointLight(pos, _rgb(d["La"]), frame=d["frame"], **common)
    if kind == "spot":
        return lm.SpotLight(pos, direction, _rgb(d["La"]), cone_angle=float(d["cone_angle"]), frame=d["frame"],
                            **common)
    return lm.DirectionalLight(direction, _rgb(d["La"]), frame=d["frame"], **common)


def build(scene: ExploreScene, *, server: Any = None,
          save: SaveTarget | None = None) -> tuple[Any, ExploreSession]:
    """The trame server with the explorer's page for ``scene``, and its session.

    Parameters
    ----------
    scene : ExploreScene
        What to show.
    server : trame_server.Server, optional
        The server to build on (default: a new one).
    save : SaveTarget, optional
        Where "Save scene" writes (default: ``./lightmodel-scene.toml`` in the
        current folder, asking before it replaces a file). The page shows the
        path; it cannot change it.

    Every value the page sets is checked on the server
    (:mod:`lightmodel.tools.explore.controls`); a bad one is put back and
    named in the page's error line.

    Returns
    -------
    (trame_server.Server, ExploreSession)
    """
    get_server, html, v3 = _trame_app.get_server, _html, _v3
    SinglePageWithDrawerLayout, get_viewer = _vuetify3_ui.SinglePageWithDrawerLayout, _pyvista_ui.get_viewer

    target = save if save is not None else SaveTarget(Path.cwd() / DEFAULT_NAME)
    session = ExploreSession(scene)
    if server is None:
        # log_network: trame would otherwise take TRAME_LOG_NETWORK=PATH from the environment, delete PATH
        # and append every state change to it (through a link too)
        server = get_server("lightmodel-explore", client_type="vue3", log_network=False)
    state, ctrl = server.state, server.controller
    m = session.material
    lights: list[dict[str, Any]] = [_light_state(light) for light in session.lights]  # the server's own copy
    settable: dict[str, Any] = dict(
        ka=_split(m.ka)[0], ka_color=_split(m.ka)[1], kd=_split(m.kd)[0], kd_color=_split(m.kd)[1],
        ks=_split(m.ks)[0], ks_color=_split(m.ks)[1],
        shininess_zero=m.ns == 0, shininess_log=math.log10(m.ns) if m.ns > 0 else 1.0,
        specular_model=m.specular_model,
        shading=session.scene.shading, backend=session.scene.backend, color_space=session.scene.color_space,
        tolerance=float(session.scene.tolerance), **_light_fields(lights[0]),
    )
    accepted = Accepted(settable)
    state.update(dict(
        settable, trame__title=TITLE, lights=[dict(d) for d in lights], light_index=0,
        save_target=str(target.path), save_confirm=False,
        readout_lm="", readout_vtk="", readout_de="computing...", readout_info="", readout_error="",
        save_status="", readout_count=0,
    ))

    viewers = [get_viewer(pl, server=server) for pl in (session.lm_plotter, session.vtk_plotter)]
    pending: dict[str, Any] = {"handle": None, "confirm": False}

    def push_images() -> None:
        for viewer in viewers:
            viewer.update()

    def fast_readouts() -> None:
        r = session.readouts(reference=False)
        state.readout_lm = f"lightmodel: {r['frame_ms_lightmodel']:.1f} ms/frame ({r['backend']}, {r['shading']})"
        state.readout_vtk = f"VTK: {r['frame_ms_vtk']:.1f} ms/frame"
        info = [f"shader variant: {r['variant_chars']} characters of GLSL"]
        if r["auto_choice"]:
            info.append(f"auto picks: {r['auto_choice']}")
        info += r["vtk_notes"]
        state.readout_info = " · ".join(info)
        state.readout_error = r["error"] or ""

    def slow_readouts() -> None:
        pending["handle"] = None
        de = session.reference_delta_e()
        lit = lm.lighting_of(session.lm_actor)
        with state:
            state.readout_de = (f"ΔE2000 vs per-pixel reference ({lit.shading}, ns {lit.material.ns:.4g}): "
                                f"mean {de['mean']:.3f}, p95 {de['p95']:.3f}, max {de['max']:.3f} "
                                f"({de['pixels']} px)")
            state.readout_count += 1

    def schedule_slow() -> None:
        if pending["handle"] is not None:
            pending["handle"].cancel()
        state.readout_de = "ΔE2000: computing when the controls rest..."
        pending["handle"] = asyncio.get_event_loop().call_later(SETTLE_S, slow_readouts)

    def changed() -> None:
        push_images()
        fast_readouts()
        schedule_slow()

    def take(*keys: str) -> dict[str, Any] | None:
        """The checked values of ``keys`` when one of them changed; a bad one is put back and named."""
        values, errors, new = accepted.take({k: state[k] for k in keys})
        if errors:
            state.update({k: v for k, v in values.items() if not _same_value(state[k], v)})
            state.readout_error = "ignored: " + "; ".join(errors)
            return None
        return values if new else None

    def show_light(i: int) -> None:
        fields = _light_fields(lights[i])
        accepted.set(fields)
        state.update(fields)

    # each control changes its own part of the material, so the others keep their exact values
    def on_coefficient(key: str, name: str) -> None:
        @state.change(key, f"{key}_color")
        def _(**__: Any) -> None:
            values = take(key, f"{key}_color")
            if values is None:
                return
            rgb = [values[key] * c for c in _rgb(values[f"{key}_color"])]
            session.update(material=session.material.replace(**{name: rgb}))
            changed()

    for key, name in (("ka", "ambient"), ("kd", "diffuse"), ("ks", "specular")):
        on_coefficient(key, name)

    @state.change("shininess_zero", "shininess_log")
    def on_shininess(**_: Any) -> None:
        values = take("shininess_zero", "shininess_log")
        if values is None:
            return
        session.update(shininess=0.0 if values["shininess_zero"] else 10.0 ** values["shininess_log"])
        changed()

    @state.change("specular_model")
    def on_specular_model(**_: Any) -> None:
        values = take("specular_model")
        if values is None:
            return
        session.update(material=session.material.replace(specular_model=values["specular_model"]))
        changed()

    @state.change("shading", "backend", "color_space", "tolerance")
    def on_apply_keywords(**_: Any) -> None:
        values = take("shading", "backend", "color_space", "tolerance")
        if values is None:
            return
        session.update(**values)
        changed()

    light_keys = tuple(_light_fields(lights[0]))

    @state.change(*light_keys)
    def on_light(**_: Any) -> None:
        values = take(*light_keys)
        if values is None:
            return
        i = pending.get("light", 0)
        proposed = list(lights)
        proposed[i] = {k[2:]: values[k] for k in light_keys}
        try:
            new = [_light_from_state(d) for d in proposed]
        except (TypeError, ValueError) as exc:
            show_light(i)  # back to the light as it is
            state.readout_error = f"ignored: light {i + 1}: {exc}"
            return
        lights[:] = proposed
        state.lights = [dict(d) for d in lights]
        session.update(lights=new)
        changed()

    @state.change("light_index")
    def on_select(light_index: Any, **_: Any) -> None:
        i = pending.get("light", 0)
        if isinstance(light_index, bool) or not isinstance(light_index, int) \
                or not 0 <= light_index < len(lights):
            state.light_index = i
            state.readout_error = f"ignored: light_index must be a light's number 0..{len(lights) - 1}, " \
                                  f"got {repr(light_index)[:60]}"
            return
        if light_index != i:
            pending["light"] = light_index
            show_light(light_index)

    def select(i: int) -> None:
        pending["light"] = i
        state.light_index = i
        show_light(i)

    def add_light() -> None:
        lights.append(_light_state(lm.PointLight((3.0, 3.0, 3.0))))
        state.lights = [dict(d) for d in lights]
        select(len(lights) - 1)
        session.update(lights=[_light_from_state(d) for d in lights])
        changed()

    def remove_light() -> None:
        if len(lights) <= 1:
            state.readout_error = "keep one light at least (an AmbientLight of 0 for none)"
            return
        i = pending.get("light", 0)
        del lights[i]
        state.lights = [dict(d) for d in lights]
        select(max(0, i - 1))
        session.update(lights=[_light_from_state(d) for d in lights])
        changed()

    def write(replace: bool) -> None:
        pending["confirm"] = False
        state.save_confirm = False
        try:
            result = target.write(session.scene_text(), replace=replace)
        except OSError as exc:
            state.save_status = f"not saved: {exc}"
            return
        if result == "exists":
            pending["confirm"] = True
            state.save_confirm = True
            state.save_status = f"{target.path} exists: replace it?"
            return
        state.save_status = f"saved {target.path}"

    def save_scene() -> None:
        write(replace=False)

    def replace_scene() -> None:
        if not pending["confirm"]:  # only as the answer to the question Save scene asked
            state.save_status = "press Save scene first"
            return
        write(replace=True)

    def keep_scene() -> None:
        pending["confirm"] = False
        state.save_confirm = False
        state.save_status = f"not saved: {target.path} kept as it was"

    ctrl.add_light, ctrl.remove_light = add_light, remove_light
    ctrl.save_scene, ctrl.replace_scene, ctrl.keep_scene = save_scene, replace_scene, keep_scene

    # a camera moved in either view re-renders the other, and the ΔE follows once it rests
    camera = session.lm_plotter.camera

    def on_camera(*_: Any) -> None:
        loop = asyncio.get_event_loop()
        loop.call_soon(lambda: (viewers[1].update(), viewers[0].update()))
        if pending["handle"] is not None:
            pending["handle"].cancel()
        pending["handle"] = loop.call_later(SETTLE_S, slow_readouts)

    camera.AddObserver("ModifiedEvent", on_camera)

    def slider(key: str, label: str, low: float, high: float, step: float, digits: int, **kwargs: Any) -> None:
        """A slider with its value beside it, shown always (not only while it is dragged)."""
        shown = {"v_if": kwargs.pop("v_if")} if "v_if" in kwargs else {}
        with html.Div(classes="d-flex align-center", style="flex: 1", **shown):
            v3.VSlider(v_model=(key,), label=label, min=low, max=high, step=step, hide_details=True,
                       density="compact", thumb_label=True, id=f"slider-{key}", **kwargs)
            html.Span(f"{{{{ Number({key}).toFixed({digits}) }}}}", id=f"value-{key}", classes="ml-2",
                      style="min-width: 3em; text-align: right")

    with SinglePageWithDrawerLayout(server, full_height=True) as layout:
        layout.title.set_text(TITLE)
        with layout.toolbar:
            v3.VSpacer()
            html.Div("{{ readout_de }}", classes="text-body-2 mr-4", id="readout-de")
        with layout.drawer as drawer:
            drawer.width = 340
            with v3.VContainer(classes="pa-2 text-body-2"):
                html.Div("Material", classes="text-subtitle-2")
                for key, label in (("ka", "ka (ambient)"), ("kd", "kd (diffuse)"), ("ks", "ks (specular)")):
                    with html.Div(classes="d-flex align-center"):
                        slider(key, label, 0, 1, 0.01, 2)
                        html.Input(type="color", v_model=(f"{key}_color",), id=f"colour-{key}",
                                   style="width: 32px; height: 24px; margin-left: 6px")
                v3.VCheckbox(v_model=("shininess_zero",), label="shininess 0", density="compact",
                             hide_details=True)
                slider("shininess_log", "log10 ns", -1, 6, 0.05, 2, disabled=("shininess_zero",))
                html.Div("ns = {{ shininess_zero ? 0 : Math.pow(10, shininess_log).toPrecision(4) }}")
                v3.VSelect(v_model=("specular_model",), items=("specular_models", list(SPECULAR_MODELS)),
                           label="specular model (phong: R·V, blinn: N·H)", density="compact", hide_details=True,
                           id="select-specular-model")
                v3.VDivider(classes="my-2")
                html.Div("Shading", classes="text-subtitle-2")
                v3.VSelect(v_model=("shading",), items=("shadings", list(SHADINGS)), label="shading",
                           density="compact", hide_details=True, id="select-shading")
                slider("tolerance", "ΔE tolerance", 0.1, 10, 0.1, 1, v_if=("shading === 'auto'",))
                v3.VSelect(v_model=("backend",), items=("backends", list(BACKENDS)), label="backend",
                           density="compact", hide_details=True)
                v3.VSelect(v_model=("color_space",), items=("color_spaces", list(COLOR_SPACES)),
                           label="colour space", density="compact", hide_details=True)
                v3.VDivider(classes="my-2")
                html.Div("Lights", classes="text-subtitle-2")
                with html.Div(classes="d-flex align-center"):
                    v3.VSelect(v_model=("light_index",),
                               items=("lights.map((l, i) => ({title: `${i + 1}: ${l.type}`, value: i}))",),
                               density="compact", hide_details=True, label="light")
                    v3.VBtn("+", click=ctrl.add_light, size="small", classes="ml-1", id="light-add")
                    v3.VBtn("−", click=ctrl.remove_light, size="small", classes="ml-1", id="light-remove")
                v3.VSelect(v_model=("l_type",), items=("light_types", list(LIGHT_TYPES)), label="type",
                           density="compact", hide_details=True)
                v3.VSelect(v_model=("l_frame",), items=("frames", ["world", "camera"]), label="frame",
                           density="compact", hide_details=True, v_if=("l_type !== 'ambient'",))
                with html.Div(classes="d-flex", v_if=("l_type === 'point' || l_type === 'spot'",)):
                    for k in ("px", "py", "pz"):
                        v3.VTextField(v_model_number=(f"l_{k}",), label=k, type="number", density="compact",
                                      hide_details=True)
                with html.Div(classes="d-flex", v_if=("l_type === 'directional' || l_type === 'spot'",)):
                    for k in ("dx", "dy", "dz"):
                        v3.VTextField(v_model_number=(f"l_{k}",), label=k, type="number", density="compact",
                                      hide_details=True)
                slider("l_cone_angle", "cone", 1, 89, 1, 0, v_if=("l_type === 'spot'",))
                with html.Div(classes="d-flex", v_if=("l_type === 'hemisphere'",)):
                    for k in ("ux", "uy", "uz"):
                        v3.VTextField(v_model_number=(f"l_{k}",), label=f"up {k[1]}", type="number",
                                      density="compact", hide_details=True, id=f"light-{k}")
                with html.Div(classes="d-flex align-center", v_if=("l_type === 'hemisphere'",)):
                    for k in ("sky", "ground"):
                        html.Span(k, classes="ml-2 mr-1")
                        html.Input(type="color", v_model=(f"l_{k}",), style="width: 32px; height: 24px",
                                   id=f"colour-{k}")
                with html.Div(classes="d-flex align-center", v_if=("l_type !== 'hemisphere'",)):
                    for k in ("La", "Ld", "Ls"):
                        html.Span(k, classes="ml-2 mr-1")
                        html.Input(type="color", v_model=(f"l_{k}",), style="width: 32px; height: 24px")
                slider("l_intensity", "intensity", 0, 3, 0.01, 2)
                v3.VTextField(v_model_number=("l_temperature",), label="temperature K (0: colours)", type="number",
                              density="compact", hide_details=True, v_if=("l_type !== 'hemisphere'",))
                v3.VDivider(classes="my-2")
                html.Div("scene file: {{ save_target }}", classes="text-caption", id="save-target",
                         style="overflow-wrap: anywhere")
                v3.VBtn("Save scene", click=ctrl.save_scene, block=True, classes="mt-1", id="save-scene")
                with html.Div(classes="d-flex mt-1", v_if=("save_confirm",)):
                    v3.VBtn("Replace it", click=ctrl.replace_scene, size="small", color="error",
                            id="save-replace")
                    v3.VBtn("Keep it", click=ctrl.keep_scene, size="small", classes="ml-1", id="save-keep")
                html.Div("{{ save_status }}", id="save-status", style="overflow-wrap: anywhere")
        with layout.content:
            with v3.VContainer(fluid=True, classes="pa-0 fill-height d-flex flex-column"):
                with html.Div(classes="d-flex", style="gap: 4px"):
                    for name, viewer, readout in (("lightmodel", viewers[0], "readout_lm"),
                                                  ("vtk", viewers[1], "readout_vtk")):
                        w, h = session.scene.window_size
                        with html.Div(style=f"width: {w}px"):
                            html.Div(f"{{{{ {readout} }}}}", classes="text-caption", id=f"readout-{name}")
                            with html.Div(style=f"width: {w}px; height: {h}px; position: relative",
                                          id=f"view-{name}"):
                                viewer.ui(mode="server", add_menu=False, interactive_ratio=1, still_ratio=1)
                html.Div("{{ readout_info }}", classes="text-caption pa-1", id="readout-info")
                html.Div("{{ readout_error }}", classes="text-caption text-error pa-1", id="readout-error")

    fast_readouts()
    ctrl.on_server_ready.add(lambda **_: schedule_slow())
    return server, session


def _light_fields(d: dict[str, Any]) -> dict[str, Any]:
    return {f"l_{k}": v for k, v in d.items()}


def _same_value(a: Any, b: Any) -> bool:
    return type(a) is type(b) and bool(a == b)


def _own_options(server: Any, **defaults: Any) -> None:
    """trame reads its options from ``sys.argv`` or ``TRAME_ARGS``; the explorer's come from its own
    command line only (``TRAME_ARGS="--host 0.0.0.0"`` or ``--authKey`` there change nothing)."""
    parser = server.cli
    parser.set_defaults(**defaults)

    def parse_known_args(args: Sequence[str] | None = None, namespace: Any = None) -> Any:
        return argparse.ArgumentParser.parse_known_args(parser, [] if args is None else list(args), namespace)

    parser.parse_known_args = parse_known_args


def page_url(name: str, port: int, secret: str) -> str:
    """The page's URL: its secret, and its WebSocket's address (so the page asks no launcher for it first).

    Examples
    --------
    >>> page_url("127.0.0.1", 8080, "s3cret")
    'http://127.0.0.1:8080/?secret=s3cret&sessionURL=ws%3A%2F%2F127.0.0.1%3A8080%2Fws'
    """
    from urllib.parse import urlencode

    return f"http://{name}:{port}/?" + urlencode({"secret": secret, "sessionURL": f"ws://{name}:{port}/ws"})


def redirect_page(url: str) -> Path:
    """A page only this user can read that sends the browser on to ``url`` (the secret stays out of argv).

    Examples
    --------
    >>> page = redirect_page("http://127.0.0.1:8080/?secret=s3cret&a=b")
    >>> oct(page.stat().st_mode & 0o777), oct(page.parent.stat().st_mode & 0o777)
    ('0o600', '0o700')
    >>> 'url=http://127.0.0.1:8080/?secret=s3cret&amp;a=b' in page.read_text()
    True
    >>> page.unlink(); page.parent.rmdir()
    """
    import html
    import tempfile

    folder = Path(tempfile.mkdtemp(prefix="lightmodel-explore-"))  # 0700, a fresh name
    page = folder / "open.html"
    target = html.escape(url, quote=True)
    text = (f'<!DOCTYPE html><meta charset="utf-8"><meta name="referrer" content="no-referrer">'
            f'<meta http-equiv="refresh" content="0;url={target}"><title>{TITLE}</title>'
            f'<a href="{target}">{TITLE}</a>\n')
    fd = os.open(page, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(text)
    return page


def serve(scene: ExploreScene, *, port: int = 0, host: str | None = None, save: SaveTarget | None = None,
          open_browser: bool = False) -> None:
    """Serve the explorer and print its URL (with the run's secret); returns when stopped.

    Parameters
    ----------
    scene : ExploreScene
        What to show.
    port : int
        The port (0: a free one).
    host : str, optional
        The interface to listen on: 127.0.0.1 unless given (then the real
        address is printed, with a warning that anyone who can reach it
        controls the explorer). Nothing in the environment changes it.
    save : SaveTarget, optional
        Where "Save scene" writes (default: ``./lightmodel-scene.toml``).
    open_browser : bool
        Open the page (with its secret) in the system's browser.
    """
    import time
    import webbrowser

    from .guard import origin_middleware

    start = time.perf_counter()
    secret = new_secret()
    bind = "127.0.0.1" if host is None else host
    server, session = build(scene, save=save)
    _own_options(server, host=bind, port=port, authKey=secret)
    bound: dict[str, Any] = {}
    opener: list[Path] = []

    def refused(reason: str) -> None:
        print(f"lightmodel explore: refused {reason}", file=sys.stderr, flush=True)

    def on_bind(wslink_server: Any) -> None:
        if wslink_server.host != bind:  # trame applied an option the explorer did not give
            raise RuntimeError(f"lightmodel explore: would listen on {wslink_server.host!r}, not {bind!r}")
        wslink_server.app.middlewares.insert(0, origin_middleware(() if host is None else (host,), refused))
        bound["server"] = wslink_server

    def announce(**_: Any) -> None:
        addresses = [a for a in bound["server"].runner.addresses]
        real_port = int(addresses[0][1])
        name = "127.0.0.1"
        if host is not None and host not in LOOPBACK:
            listening = ", ".join(f"{a[0]}:{a[1]}" for a in addresses)
            print(f"lightmodel explore: warning: listening on {listening} (--host {host}): anyone who can reach "
                  f"it and has the URL controls the explorer", file=sys.stderr, flush=True)
            if host not in ("0.0.0.0", "::"):
                name = host if ":" not in host else f"[{host}]"
        url = page_url(name, real_port, secret)
        print(f"lightmodel explore: {url} (ready in {time.perf_counter() - start:.1f} s; Ctrl+C stops)",
              flush=True)
        if open_browser:  # through a private file: a URL in the browser's arguments is in every user's `ps`
            opener.append(redirect_page(url))
            webbrowser.open(opener[-1].as_uri())

    server.controller.on_server_bind.add(on_bind)
    server.controller.on_server_ready.add(announce)
    try:
        server.start(host=bind, port=port, open_browser=False, show_connection_info=False, disable_logging=True,
                     backend="aiohttp")
    finally:
        session.close()
        for page in opener:
            with contextlib.suppress(FileNotFoundError):
                page.unlink()
                page.parent.rmdir()
