"""The ``lightmodel explore`` web page: trame (vuetify 3) around :class:`ExploreSession`.

Defines
-------
build
    The trame server, page and controls for a scene (not started).
serve
    Build and run it on 127.0.0.1, printing the URL.

The views are trame-pyvista's server-rendering views (``mode="server"``): the
images are rendered by VTK on the server, so lightmodel's shaders draw the
left view and follow every camera move. Controls change the session
immediately and push both images; the ΔE readout against the per-pixel
reference waits until the controls and the camera have rested for
:data:`SETTLE_S` (it costs a reference render), so it never slows a drag.
"""

from __future__ import annotations

import asyncio
import importlib
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import lightmodel as lm
from lightmodel.options import BACKENDS, COLOR_SPACES, SHADINGS

from .scene import ExploreScene
from .session import ExploreSession

__all__ = ["build", "serve", "SETTLE_S"]

#: Seconds the controls and the camera must rest before the ΔE readout is recomputed.
SETTLE_S = 0.6

LIGHT_TYPES = ("point", "directional", "spot", "ambient")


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
                  lm.SpotLight: "spot"}[type(light)],
         "intensity": float(light.intensity), "temperature": float(light.temperature or 0.0),
         "La": _hex(light.La), "Ld": _hex(light.Ld), "Ls": _hex(light.Ls), "frame": light.frame}
    pos = getattr(light, "position", (0.0, 0.0, 1.0))
    direction = getattr(light, "direction", (0.0, 0.0, -1.0))
    d.update(px=pos[0], py=pos[1], pz=pos[2], dx=direction[0], dy=direction[1], dz=direction[2],
             cone_angle=float(getattr(light, "cone_angle", 30.0)))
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
    if kind == "point":
        return lm.PointLight(pos, _rgb(d["La"]), frame=d["frame"], **common)
    if kind == "spot":
        return lm.SpotLight(pos, direction, _rgb(d["La"]), cone_angle=float(d["cone_angle"]), frame=d["frame"],
                            **common)
    return lm.DirectionalLight(direction, _rgb(d["La"]), frame=d["frame"], **common)


def build(scene: ExploreScene, *, server: Any = None) -> tuple[Any, ExploreSession]:
    """The trame server with the explorer's page for ``scene``, and its session.

    Returns
    -------
    (trame_server.Server, ExploreSession)
    """
    # trame ships no type information: its modules are read as Any
    get_server = importlib.import_module("trame.app").get_server
    SinglePageWithDrawerLayout = importlib.import_module("trame.ui.vuetify3").SinglePageWithDrawerLayout
    html = importlib.import_module("trame.widgets.html")
    v3 = importlib.import_module("trame.widgets.vuetify3")
    from trame_pyvista.ui import get_viewer

    session = ExploreSession(scene)
    if server is None:
        server = get_server("lightmodel-explore", client_type="vue3")
    state, ctrl = server.state, server.controller
    m = session.material
    state.update(dict(
        ka=_split(m.ka)[0], ka_color=_split(m.ka)[1], kd=_split(m.kd)[0], kd_color=_split(m.kd)[1],
        ks=_split(m.ks)[0], ks_color=_split(m.ks)[1],
        shininess_zero=m.ns == 0, shininess_log=math.log10(m.ns) if m.ns > 0 else 1.0,
        lights=[_light_state(light) for light in session.lights], light_index=0,
        shading=session.scene.shading, backend=session.scene.backend, color_space=session.scene.color_space,
        tolerance=float(session.scene.tolerance), save_path=str(Path.cwd() / "lightmodel-scene.toml"),
        readout_lm="", readout_vtk="", readout_de="computing...", readout_info="", readout_error="",
        save_status="", readout_count=0,
    ))
    state.update(_light_fields(state.lights[0]))

    viewers = [get_viewer(pl, server=server) for pl in (session.lm_plotter, session.vtk_plotter)]
    pending: dict[str, asyncio.TimerHandle | None] = {"handle": None}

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

    # each control changes its own part of the material, so the others keep their exact values
    def coefficient(key: str) -> list[float]:
        return [float(state[key]) * c for c in _rgb(state[f"{key}_color"])]

    def on_coefficient(key: str, name: str) -> None:
        @state.change(key, f"{key}_color")
        def _(**__: Any) -> None:
            if _split(getattr(session.material, name)) == (state[key], state[f"{key}_color"]):
                return  # the control shows the value already (first flush): keep it exact
            session.update(material=session.material.replace(**{name: coefficient(key)}))
            changed()

    for key, name in (("ka", "ambient"), ("kd", "diffuse"), ("ks", "specular")):
        on_coefficient(key, name)

    @state.change("shininess_zero", "shininess_log")
    def on_shininess(**_: Any) -> None:
        ns = session.material.ns
        if (ns == 0) == bool(state.shininess_zero) and (ns == 0 or math.log10(ns) == state.shininess_log):
            return  # the control shows the value already (first flush): keep it exact
        session.update(shininess=0.0 if state.shininess_zero else 10.0 ** float(state.shininess_log))
        changed()

    @state.change("shading", "backend", "color_space", "tolerance")
    def on_apply_keywords(**_: Any) -> None:
        session.update(shading=state.shading, backend=state.backend, color_space=state.color_space,
                       tolerance=float(state.tolerance))
        changed()

    light_keys = ("l_type", "l_px", "l_py", "l_pz", "l_dx", "l_dy", "l_dz", "l_La", "l_Ld", "l_Ls",
                  "l_intensity", "l_temperature", "l_frame", "l_cone_angle")

    @state.change(*light_keys)
    def on_light(**_: Any) -> None:
        i = int(state.light_index)
        lights = list(state.lights)
        lights[i] = {k[2:]: state[k] for k in light_keys}
        try:
            new = [_light_from_state(d) for d in lights]
        except (TypeError, ValueError) as exc:
            state.readout_error = f"light {i + 1}: {exc}"
            return
        state.lights = lights
        session.update(lights=new)
        changed()

    @state.change("light_index")
    def on_select(light_index: Any, **_: Any) -> None:
        i = min(max(int(light_index), 0), len(state.lights) - 1)
        state.update(_light_fields(state.lights[i]))

    def add_light() -> None:
        state.lights = [*state.lights, _light_state(lm.PointLight((3.0, 3.0, 3.0)))]
        state.light_index = len(state.lights) - 1
        state.update(_light_fields(state.lights[-1]))
        session.update(lights=[_light_from_state(d) for d in state.lights])
        changed()

    def remove_light() -> None:
        if len(state.lights) <= 1:
            state.readout_error = "keep one light at least (an AmbientLight of 0 for none)"
            return
        i = int(state.light_index)
        state.lights = [d for j, d in enumerate(state.lights) if j != i]
        state.light_index = max(0, i - 1)
        state.update(_light_fields(state.lights[state.light_index]))
        session.update(lights=[_light_from_state(d) for d in state.lights])
        changed()

    def save_scene() -> None:
        try:
            path = session.save(state.save_path)
        except OSError as exc:
            state.save_status = f"not saved: {exc}"
            return
        state.save_status = f"saved {path}"

    ctrl.add_light, ctrl.remove_light, ctrl.save_scene = add_light, remove_light, save_scene

    # a camera moved in either view re-renders the other, and the ΔE follows once it rests
    camera = session.lm_plotter.camera

    def on_camera(*_: Any) -> None:
        loop = asyncio.get_event_loop()
        loop.call_soon(lambda: (viewers[1].update(), viewers[0].update()))
        if pending["handle"] is not None:
            pending["handle"].cancel()
        pending["handle"] = loop.call_later(SETTLE_S, slow_readouts)

    camera.AddObserver("ModifiedEvent", on_camera)

    with SinglePageWithDrawerLayout(server, full_height=True) as layout:
        layout.title.set_text("lightmodel explore")
        with layout.toolbar:
            v3.VSpacer()
            html.Div("{{ readout_de }}", classes="text-body-2 mr-4", id="readout-de")
        with layout.drawer as drawer:
            drawer.width = 340
            with v3.VContainer(classes="pa-2 text-body-2"):
                html.Div("Material", classes="text-subtitle-2")
                for key, label in (("ka", "ka (ambient)"), ("kd", "kd (diffuse)"), ("ks", "ks (specular)")):
                    with html.Div(classes="d-flex align-center"):
                        v3.VSlider(v_model=(key,), label=label, min=0, max=1, step=0.01, hide_details=True,
                                   density="compact", thumb_label=True, id=f"slider-{key}")
                        html.Input(type="color", v_model=(f"{key}_color",), id=f"colour-{key}",
                                   style="width: 32px; height: 24px; margin-left: 6px")
                v3.VCheckbox(v_model=("shininess_zero",), label="shininess 0", density="compact",
                             hide_details=True)
                v3.VSlider(v_model=("shininess_log",), label="log10 ns", min=-1, max=6, step=0.05,
                           disabled=("shininess_zero",), thumb_label=True, hide_details=True, density="compact",
                           id="slider-shininess")
                html.Div("ns = {{ shininess_zero ? 0 : Math.pow(10, shininess_log).toPrecision(4) }}")
                v3.VDivider(classes="my-2")
                html.Div("Shading", classes="text-subtitle-2")
                v3.VSelect(v_model=("shading",), items=("shadings", list(SHADINGS)), label="shading",
                           density="compact", hide_details=True, id="select-shading")
                v3.VSlider(v_model=("tolerance",), label="ΔE tolerance", min=0.1, max=10, step=0.1,
                           v_if=("shading === 'auto'",), thumb_label=True, hide_details=True, density="compact")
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
                v3.VSlider(v_model=("l_cone_angle",), label="cone", min=1, max=89, step=1, thumb_label=True,
                           v_if=("l_type === 'spot'",), hide_details=True, density="compact")
                with html.Div(classes="d-flex align-center"):
                    for k in ("La", "Ld", "Ls"):
                        html.Span(k, classes="ml-2 mr-1")
                        html.Input(type="color", v_model=(f"l_{k}",), style="width: 32px; height: 24px")
                v3.VSlider(v_model=("l_intensity",), label="intensity", min=0, max=3, step=0.01, thumb_label=True,
                           hide_details=True, density="compact")
                v3.VTextField(v_model_number=("l_temperature",), label="temperature K (0: colours)", type="number",
                              density="compact", hide_details=True)
                v3.VDivider(classes="my-2")
                v3.VTextField(v_model=("save_path",), label="scene file", density="compact", hide_details=True,
                              id="save-path")
                v3.VBtn("Save scene", click=ctrl.save_scene, block=True, classes="mt-1", id="save-scene")
                html.Div("{{ save_status }}", id="save-status")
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


def serve(scene: ExploreScene, *, port: int = 0, open_browser: bool = False) -> None:
    """Serve the explorer on 127.0.0.1:``port`` (0: a free one) and print its URL; returns when stopped."""
    import time

    start = time.perf_counter()
    server, session = build(scene)

    def announce(**_: Any) -> None:
        print(f"lightmodel explore: {server.port and f'http://127.0.0.1:{server.port}/'} "
              f"(ready in {time.perf_counter() - start:.1f} s; Ctrl+C stops)", flush=True)

    server.controller.on_server_ready.add(announce)
    try:
        server.start(host="127.0.0.1", port=port, open_browser=open_browser, show_connection_info=False,
                     disable_logging=True)
    finally:
        session.close()
