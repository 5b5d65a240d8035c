"""Frame time of lightmodel's live vtk.js pages beside vtk.js's own lighting, in headless Chromium.

Run ``python -m lightmodel.tools.bench.browser`` (about 2 minutes on 2 cores:
Chromium draws with SwiftShader, its CPU WebGL). Not a test: nothing here
asserts a time. Needs Playwright (the ``test`` extra) and a Chromium binary
(``--chromium``, default ``$LIGHTMODEL_CHROMIUM`` or ``/usr/bin/chromium``;
Playwright never downloads one here).

Method
------
* One scene, 400x400: four spheres (``--resolution``), each with the same
  material (ambient, diffuse, specular), and three lights: a world point
  light, a world directional light and a camera headlight (``--lights
  directional``: the point light becomes a directional light from the same
  place). The renderer has the same three as VTK lights, so vtk.js's own
  lighting draws the same scene.
* One page per contender, exported with ``pl.export_html``: ``vtkjs`` (no
  lightmodel: vtk.js's own lighting of those VTK lights), ``phong``,
  ``gouraud``, ``flat`` (lightmodel's lights, live) and ``phong-loop`` (the
  light loop over local arrays instead of unrolled blocks,
  :data:`lightmodel.webgl.LOOP`), ``phong-twin`` (``phong`` with each actor's
  baked twin beside it, hidden in WebGL2, as a client-mode view receives it:
  :mod:`lightmodel.twins`) and ``empty`` (the actors hidden: the fixed cost of
  a frame).
* Every page is open in its own tab before timing starts (programs compiled).
  Interleaved: each run visits every contender in turn, in an order rotated
  from run to run; a visit renders one warm-up frame and then ``--frames``
  timed frames, each turning the camera by half a degree, calling
  ``renderWindow.render()`` and reading one pixel back (``readPixels`` waits
  for the frame), timed with ``performance.now()`` in the page.
* Per run and contender the median frame; the ratio to ``vtkjs`` is formed
  per run, reported as the median over ``--runs`` runs (at least 7) with a
  bootstrap 95 % interval of that median (resampling runs). The shading cost
  ratio (frame minus the ``empty`` frame of the same run) is reported beside it.

Output: a table on stdout and, with ``--json PATH``, every number. The pages
are written to a temporary folder, deleted at the end.

Measured (2026-12-19, 2-core VM shared with other jobs, Chromium's SwiftShader;
defaults: 9 runs of 5 frames; frame time / vtk.js's, median [95 % CI])
---------------------------------------------------------------------------
* ``--lights mixed``: phong 0.56 [0.53, 0.63], gouraud 0.40 [0.30, 0.43],
  flat 0.59 [0.50, 0.72], phong-loop 1.33 [1.03, 1.60]; vtk.js 216 ms a frame.
* ``--lights directional``: phong 0.94 [0.60, 1.02], gouraud 0.65 [0.45, 0.96],
  flat 0.95 [0.63, 1.00], phong-loop 2.02 [1.77, 3.24]; vtk.js 139 ms a frame.
* Before vtk.js's own lighting code was compiled out of lightmodel's programs
  (it ran as dead code per fragment): phong 1.22 [0.98, 1.32], gouraud 1.25
  [1.14, 1.32] (mixed, 7 runs of 3 frames).
* ``empty`` is about 0.5 ms: the frame is the shading, so the cost ratio equals
  the frame ratio here.
"""

from __future__ import annotations

import contextlib
import functools
import http.server
import json
import os
import sys
import tempfile
import threading
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np

from ...argparsing import OneLineParser
from .framerate import bootstrap_median_ci

__all__ = ["main", "CONTENDERS", "serve_folder"]

#: The pages measured, in the order of a run (before its rotation).
CONTENDERS = ("vtkjs", "phong", "phong-loop", "phong-twin", "gouraud", "flat", "empty")

SIZE = (400, 400)
#: The scene's lights (``--lights``): vtk.js compiles its positional-light code for "mixed", its
#: cheaper directional-only code for "directional".
LIGHTS = {"mixed": "a world point light, a world directional light, a headlight",
          "directional": "two world directional lights, a headlight"}
#: The lightmodel shading of each contender's page (the others: no lightmodel)
_SHADING: dict[str, Literal["phong", "gouraud", "flat"]] = {"phong": "phong", "gouraud": "gouraud", "flat": "flat"}

#: A visit: warm-up, then ``n`` timed frames (ms), each waited for by a one-pixel read-back.
_FRAMES_JS = """(n) => {
  const rw = window.global.renderWindow;
  const r = rw.getRenderers().find(x => x.getActors().length > 0) || rw.getRenderers()[0];
  const gl = rw.getViews()[0].getContext();
  const px = new Uint8Array(4);
  const frame = () => {
    r.getActiveCamera().azimuth(0.5);
    rw.render();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
  };
  frame();
  const out = [];
  for (let i = 0; i < n; i++) {
    const t0 = performance.now();
    frame();
    out.push(performance.now() - t0);
  }
  return out;
}"""
_READY_JS = "() => !!(window.global && window.global.renderWindow && window.global.renderWindow.getViews().length)"


def _scene(contender: str, resolution: int, lights_kind: str = "mixed") -> Any:
    """The plotter of one contender's page (``lights_kind``: see :data:`LIGHTS`)."""
    import pyvista as pv

    import lightmodel as lm

    pl = pv.Plotter(off_screen=True, window_size=SIZE)
    pl.background_color = "black"
    pl.remove_all_lights()
    positional = lights_kind == "mixed"
    # the first light: a point light at (2, -3, 4), or a directional light from there
    pl.add_light(pv.Light(position=(2, -3, 4), focal_point=(0, 0, 0), positional=positional, cone_angle=180,
                          light_type="scene light"))
    pl.add_light(pv.Light(position=(-1, -1, 1), focal_point=(0, 0, 0), intensity=0.5, color=(0.3, 0.4, 0.9),
                          light_type="scene light"))
    pl.add_light(pv.Light(intensity=0.3, light_type="headlight"))
    material = lm.Material(ambient=0.1, diffuse="tab:orange", specular=0.6, shininess=30)
    first = lm.PointLight((2, -3, 4)) if positional else lm.DirectionalLight((-2, 3, -4))
    lights = (lm.AmbientLight(0.2), first,
              lm.DirectionalLight((1, 1, -1), diffuse=(0.3, 0.4, 0.9), intensity=0.5),
              lm.DirectionalLight((0, 0, -1), intensity=0.3, frame="camera"))
    shading = _SHADING.get(contender.split("-")[0])
    for x, z in ((-1.1, 1.1), (1.1, 1.1), (-1.1, -1.1), (1.1, -1.1)):
        a = pl.add_mesh(pv.Sphere(radius=0.9, theta_resolution=resolution, phi_resolution=resolution),
                        color="tab:orange", ambient=0.1, specular=0.6, specular_power=30, smooth_shading=True)
        a.position = (x, 0, z)
        if shading is not None:
            lm.apply(a, material, lights, shading=shading)
        a.SetVisibility(contender != "empty")
    pl.camera_position = [(0, -9, 3), (0, 0, 0), (0, 0, 1)]
    pl.render()
    return pl


def _export(contender: str, resolution: int, path: Path, lights_kind: str) -> None:
    import warnings

    from lightmodel import webgl
    from lightmodel.export import install_export_hooks, lightmodel_actors
    from lightmodel.twins import twins

    install_export_hooks()  # vtk.js serialisations carry lightmodel's shaders

    pl = _scene(contender, resolution, lights_kind)
    loop = webgl.LOOP
    try:
        webgl.LOOP = "loop" if contender.endswith("-loop") else loop
        # exports carry no twin (their viewer opens WebGL2 only); here one is put in, as a client view has it
        with warnings.catch_warnings(), twins(lightmodel_actors(pl) if contender.endswith("-twin") else {}):
            warnings.simplefilter("ignore")  # pyvista's deprecation of export_html
            pl.export_html(str(path))
    finally:
        webgl.LOOP = loop
        pl.close()


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args: Any) -> None:
        pass


@contextlib.contextmanager
def serve_folder(folder: Path | str) -> Iterator[str]:
    """Serve ``folder`` over ``http://127.0.0.1:PORT`` (a free port, loopback only) for the duration of the
    block, quietly; yields the base URL."""
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(folder)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


def _local(url: str) -> bool:
    return url.split("://", 1)[-1].startswith("127.0.0.1:") or url.startswith(("data:", "blob:", "about:"))


def measure(chromium: str, runs: int = 9, frames: int = 5, resolution: int = 60,
            contenders: Sequence[str] = CONTENDERS, lights_kind: str = "mixed") -> dict[str, Any]:
    """Frame times of each contender's page: ``{"times": {name: [per-run median ms]}, ...}``."""
    from playwright.sync_api import sync_playwright

    times: dict[str, list[float]] = {c: [] for c in contenders}
    with tempfile.TemporaryDirectory(prefix="lightmodel-bench-browser-") as tmp:
        folder = Path(tmp)
        for c in contenders:
            _export(c, resolution, folder / f"{c}.html", lights_kind)
        with serve_folder(folder) as base, sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=[
                "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--disable-background-timer-throttling",
                "--disable-renderer-backgrounding", "--disable-backgrounding-occluded-windows"])
            try:
                context = browser.new_context(viewport={"width": SIZE[0], "height": SIZE[1]}, device_scale_factor=1)
                context.set_default_timeout(300_000)
                context.route("**/*", lambda r: r.continue_() if _local(r.request.url) else r.abort())
                pages = {}
                for c in contenders:
                    page = context.new_page()
                    page.goto(f"{base}/{c}.html")
                    page.wait_for_function(_READY_JS)
                    page.evaluate(_FRAMES_JS, 2)  # compiled and drawn once
                    pages[c] = page
                order = list(contenders)
                for run in range(runs):
                    k = run % len(order)
                    for c in order[k:] + order[:k]:
                        pages[c].bring_to_front()
                        times[c].append(float(np.median(pages[c].evaluate(_FRAMES_JS, frames))))
                    print(f"run {run + 1}/{runs}: " + ", ".join(f"{c} {times[c][-1]:.1f}" for c in contenders),
                          file=sys.stderr)
            finally:
                browser.close()
    return {"times": times, "runs": runs, "frames": frames, "resolution": resolution, "size": SIZE,
            "lights": lights_kind}


def summarize(times: dict[str, list[float]], baseline: str = "vtkjs") -> dict[str, dict[str, float]]:
    """Per contender: median frame (ms), frame ratio to ``baseline`` and shading-cost ratio, with intervals.

    Examples
    --------
    >>> s = summarize({"vtkjs": [10.0, 10.0], "phong": [12.0, 12.0], "empty": [5.0, 5.0]})
    >>> s["phong"]["ratio"], s["phong"]["cost_ratio"]
    (1.2, 1.4)
    """
    base = np.asarray(times[baseline], dtype=float)
    empty = np.asarray(times["empty"], dtype=float) if "empty" in times else None
    out = {}
    for c, t in times.items():
        a = np.asarray(t, dtype=float)
        entry = {"ms": float(np.median(a))}
        entry["ratio"], entry["ratio_lo"], entry["ratio_hi"] = bootstrap_median_ci(a / base)
        if empty is not None and c != "empty" and np.all(base > empty):  # a cost only where the baseline has one
            entry["cost_ratio"], entry["cost_lo"], entry["cost_hi"] = bootstrap_median_ci((a - empty) / (base - empty))
        out[c] = entry
    return out


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    """Command line: ``python -m lightmodel.tools.bench.browser [--runs N] [--frames N] [--json PATH]``."""
    p = OneLineParser(prog="python -m lightmodel.tools.bench.browser",
                                description=(__doc__ or "").split("\n")[0])
    p.add_argument("--runs", type=int, default=9, help="interleaved runs (>= 7)")
    p.add_argument("--frames", type=int, default=5, help="timed frames per run and contender")
    p.add_argument("--resolution", type=int, default=60, help="theta and phi resolution of each sphere")
    p.add_argument("--lights", choices=sorted(LIGHTS), default="mixed",
                   help="; ".join(f"{k}: {v}" for k, v in LIGHTS.items()))
    p.add_argument("--contenders", type=str, default=",".join(CONTENDERS),
                   help=f"comma-separated, from {', '.join(CONTENDERS)} (vtkjs is always measured)")
    p.add_argument("--chromium", type=str, default=os.environ.get("LIGHTMODEL_CHROMIUM", "/usr/bin/chromium"))
    p.add_argument("--json", type=str, default=None, help="write all numbers here")
    args = p.parse_args(argv)
    chosen = [c.strip() for c in args.contenders.split(",") if c.strip()]
    bad = [c for c in chosen if c not in CONTENDERS]
    if bad:
        p.error(f"--contenders: unknown {', '.join(map(repr, bad))} (choose from {', '.join(CONTENDERS)})")
    if args.runs < 7:
        p.error(f"--runs must be at least 7 (a bootstrap interval of the median needs them), got {args.runs}")
    if args.frames < 1 or args.resolution < 3:
        p.error(f"--frames must be >= 1 and --resolution >= 3 (got {args.frames}, {args.resolution})")
    if args.json and (os.path.islink(args.json) or not Path(args.json).absolute().parent.is_dir()):
        p.error(f"--json: {args.json!r} is a symbolic link or not in an existing folder")
    if not (os.path.isfile(args.chromium) and os.access(args.chromium, os.X_OK)):
        p.error(f"--chromium: no executable at {args.chromium!r}")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        p.error("needs Playwright: pip install -e '.[test]' (it drives the system Chromium)")
    contenders = ["vtkjs", *[c for c in CONTENDERS if c in chosen and c != "vtkjs"]]
    result = measure(args.chromium, args.runs, args.frames, args.resolution, contenders, args.lights)
    result["summary"] = summary = summarize(result["times"])
    print(f"{SIZE[0]}x{SIZE[1]}, 4 spheres ({args.resolution}x{args.resolution}), 3 lights ({LIGHTS[args.lights]}); "
          f"{result['runs']} interleaved runs of {args.frames} frames; ratio to vtk.js's own lighting, "
          "median [bootstrap 95 % CI]")
    for c, s in summary.items():
        cost = (f"   cost {s['cost_ratio']:.2f} [{s['cost_lo']:.2f}, {s['cost_hi']:.2f}]"
                if "cost_ratio" in s else "")
        print(f"  {c:<11} {s['ms']:8.2f} ms   frame {s['ratio']:.2f} [{s['ratio_lo']:.2f}, {s['ratio_hi']:.2f}]{cost}")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))
    return result


if __name__ == "__main__":
    main()
