"""A lightmodel scene shown through pyvista's trame Jupyter backends, for the browser tests.

Run as ``python browser_scene.py MODE OUTDIR`` (MODE: client, server, trame):
prints ``URL <page>`` once the trame server is up (127.0.0.1, a free port),
then answers one command per line on stdin:

``shot NAME``      render the plotter and write OUTDIR/NAME.png (the server's
                   own image), print ``SHOT {json}`` (camera, lighting backend)
``azimuth DEG``    turn the camera in Python and render (a view update)
``diffuse COLOR``  change the material's diffuse colour in Python and render
``quit``           stop
"""

from __future__ import annotations

import asyncio
import json
import os
import sys

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import pyvista as pv  # noqa: E402

import lightmodel as lm  # noqa: E402
import lightmodel_pyvista  # noqa: E402,F401  (installs the vtk.js baking hooks)

SIZE = (400, 400)
MATERIAL = lm.Material(ambient=0.1, diffuse="tab:orange", specular=0.6, shininess=30)
LIGHTS = (lm.AmbientLight(0.2), lm.PointLight((2, 3, 4)), lm.DirectionalLight((0, 0, -1), intensity=0.3,
                                                                              frame="camera"))
CAMERA = [(0, -4, 2), (0, 0, 0), (0, 0, 1)]


def scene(resolution: int = 160) -> tuple[pv.Plotter, pv.Actor]:
    """The scene: a fine sphere lit by lightmodel (default shading), black background."""
    pl = pv.Plotter(off_screen=True, window_size=SIZE)
    pl.background_color = "black"
    actor = pl.add_mesh(pv.Sphere(theta_resolution=resolution, phi_resolution=resolution), smooth_shading=True)
    lm.apply(actor, MATERIAL, LIGHTS)
    pl.camera_position = CAMERA
    pl.render()
    return pl, actor


def main(mode: str, out: str) -> None:
    from trame_pyvista.jupyter import show_trame

    pl, actor = scene()
    src = show_trame(pl, mode=mode, add_menu=False, handler=lambda viewer, src, **kw: src, host="127.0.0.1")
    loop = asyncio.get_event_loop()
    done = loop.create_future()

    pending = b""

    def on_input():  # raw reads: a buffered readline would keep lines the loop never hears of
        nonlocal pending
        chunk = os.read(sys.stdin.fileno(), 4096)
        if not chunk:
            pending += b"\nquit\n"
        pending += chunk
        while b"\n" in pending and not done.done():
            line, pending = pending.split(b"\n", 1)
            run(line.decode().split())

    def run(line):
        if not line:
            return
        if line[0] == "quit":
            loop.remove_reader(sys.stdin.fileno())
            done.set_result(None)
            return
        if line[0] == "azimuth":
            pl.camera.azimuth += float(line[1])
            pl.render()
            print("OK", flush=True)
        elif line[0] == "diffuse":
            lm.apply(actor, lm.Material(MATERIAL.ka, line[1], MATERIAL.ks, MATERIAL.ns), LIGHTS)
            pl.render()
            print("OK", flush=True)
        elif line[0] == "shot":
            suppressed = pl.suppress_rendering  # the client mode suppresses server renders
            pl.suppress_rendering = False
            try:
                pl.render_window.Render()  # pl.render() does nothing before a show()
                pl.screenshot(os.path.join(out, f"{line[1]}.png"))
            finally:
                pl.suppress_rendering = suppressed
            lit = lm.lighting_of(actor)
            print("SHOT " + json.dumps({"position": list(pl.camera.position),
                                        "backend": None if lit is None else lit.backend}), flush=True)

    loop.add_reader(sys.stdin.fileno(), on_input)
    print("URL " + src, flush=True)
    loop.run_until_complete(done)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
