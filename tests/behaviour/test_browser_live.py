"""Exported vtk.js pages relight in the browser: lightmodel's shaders run in headless Chromium.

``pl.export_html`` of a lightmodel actor carries lightmodel's GLSL (lightmodel.webgl); the page is
opened offline (every request not to 127.0.0.1 aborted), its camera turned by mouse drags and by
vtk.js's camera API, and each image compared by CIEDE2000 with the desktop lightmodel render at the
camera the page reports. A camera light's highlight must stay where the light puts it while the
camera turns; the same page baked (``with pl.lightmodel.baked():``) is the control that fails.
"""

from __future__ import annotations

import warnings

import numpy as np
import pyvista as pv
from PIL import Image

import lightmodel as lm
from tests.support.browser import chromium, delta_e_covered, serve_directory, wait_until_drawn
from tests.support.render import require_gl

SIZE = (400, 400)
MATERIAL = lm.Material(ambient=0.1, diffuse="tab:orange", specular=0.6, shininess=30)
LIGHTS = (lm.AmbientLight(0.2), lm.PointLight((2, 3, 4), diffuse="white", specular="gold"),
          lm.DirectionalLight((1, 1, -1), diffuse=(0.3, 0.4, 0.9), intensity=0.5),
          lm.DirectionalLight((0, 0, -1), intensity=0.3, frame="camera"))

#: vtk.js's camera, as the page reports it (the renderer that holds the actors)
CAMERA_JS = """() => {
  const r = window.global.renderWindow.getRenderers().find(x => x.getActors().length > 0);
  const c = r.getActiveCamera();
  return {position: c.getPosition(), focal_point: c.getFocalPoint(), up: c.getViewUp(),
          view_angle: c.getViewAngle(), parallel: c.getParallelProjection()};
}"""
TURN_JS = """([az, el]) => {
  const rw = window.global.renderWindow;
  const c = rw.getRenderers().find(x => x.getActors().length > 0).getActiveCamera();
  c.azimuth(az); c.elevation(el); c.orthogonalizeViewUp(); rw.render();
}"""


def _plotter():
    pl = pv.Plotter(off_screen=True, window_size=SIZE)
    pl.background_color = "black"
    return pl


#: The shading groups of the scene, each named by the modes its actors' vtk.js code says it draws
GROUPS = {"phong": ("phong", "vtk"), "gouraud": ("gouraud",), "flat": ("flat",)}
#: Shows the actors whose lightmodel code names one of the given modes (the code's own comment,
#: ``lightmodel: <mode> lighting``), hides the others, and draws
SHOW_JS = """(modes) => {
  const rw = window.global.renderWindow;
  const r = rw.getRenderers().find(x => x.getActors().length > 0);
  for (const a of r.getActors()) {
    const vsp = a.getMapper().getViewSpecificProperties() || {};
    const code = ((vsp.OpenGL || {}).ShaderReplacements || []).map(x => x.replacementValue).join("\\n");
    a.setVisibility(modes.some(m => code.includes(`lightmodel: ${m} lighting`)));
  }
  rw.render();
  return r.getActors().filter(a => a.getVisibility()).length;
}"""


def _group(pl, shading):
    """Four actors, one per case the vtk.js target carries, for one shading mode."""

    def sphere(scalars=True):
        mesh = pv.Sphere(radius=0.9, theta_resolution=40, phi_resolution=40)
        if scalars:
            mesh["height"] = mesh.points[:, 2]
        return mesh

    lights = (LIGHTS[0], lm.PointLight((2, -3, 4), diffuse="white", specular="gold"), *LIGHTS[2:])
    # world point and directional lights, a camera light, separate light colours
    a = pl.add_mesh(sphere(scalars=False), smooth_shading=True)
    a.position = (-1.1, 0, 1.1)
    lm.apply(a, MATERIAL, lights, shading=shading)
    # the actor's own property with pyvista's light kit (camera lights), scalars through a colour
    # map: for "phong" the drop-in default (plain lm.apply)
    b = pl.add_mesh(sphere(), scalars="height", cmap="viridis", smooth_shading=True, specular=0.5,
                    show_scalar_bar=False)
    b.position = (1.1, 0, 1.1)
    lm.apply(b) if shading == "phong" else lm.apply(b, shading=shading)
    # a given material times the scalar colour
    c = pl.add_mesh(sphere(), scalars="height", cmap="coolwarm", smooth_shading=True, show_scalar_bar=False)
    c.position = (-1.1, 0, -1.1)
    lm.apply(c, MATERIAL, lights, shading=shading)
    # a mirrored, turned actor whose mesh vtk.js shifts and scales (its size is far from 1)
    d = pl.add_mesh(pv.ParametricTorus(ringradius=30, crosssectionradius=12), smooth_shading=True)
    d.scale = (-0.02, 0.02, 0.02)
    d.orientation = (60, 0, 20)
    d.position = (1.1, 0, -1.1)
    lm.apply(d, MATERIAL, lights, shading=shading)
    return (a, b, c, d)


def _scene():
    """One group of four actors per shading mode, all groups at the same places (one page for
    all; one group is shown at a time)."""
    pl = _plotter()
    groups = {name: _group(pl, name) for name in GROUPS}
    for name in list(pl.scalar_bars.keys()):  # 2D actors, drawn differently by vtk.js
        pl.remove_scalar_bar(title=name, render=False)
    pl.camera_position = [(0, -9, 3), (0, 0, 0), (0, 0, 1)]
    pl.render()
    return pl, groups


def _show(groups, name):
    for other, actors in groups.items():
        for a in actors:
            a.SetVisibility(other == name)


def _desktop_at(pl, cam):
    c = pl.camera
    c.position, c.focal_point, c.up = cam["position"], cam["focal_point"], cam["up"]
    c.view_angle = cam["view_angle"]
    c.parallel_projection = bool(cam["parallel"])
    pl.renderer.ResetCameraClippingRange()
    pl.render()
    return pl.screenshot(return_img=True).copy()


def _drag(page, dx, dy):
    """A left-button drag from the middle of the view (vtk.js's trackball rotates the camera).

    Drags right after the page's first frame were seen to be dropped: it is given 1.5 s first.
    """
    page.wait_for_timeout(1500)
    page.mouse.move(200, 200)
    page.wait_for_timeout(50)
    page.mouse.down()
    steps = 4  # each move is a frame of the page: seconds in SwiftShader on a busy machine
    for i in range(1, steps + 1):
        page.mouse.move(200 + dx * i / steps, 200 + dy * i / steps)
        page.wait_for_timeout(30)
    page.mouse.up()


def _drag_turns(page, url, dx, dy, tries=4):
    """Open ``url`` and drag until the page's camera has turned.

    Headless vtk.js pages were seen to drop a drag (most often on a page that had already taken
    one): each try opens the page afresh, so every try starts from the exported camera.
    """
    for _ in range(tries):
        page.goto(url)
        wait_until_drawn(page)
        start = page.evaluate(CAMERA_JS)["position"]
        _drag(page, dx, dy)
        wait_until_drawn(page)
        if np.linalg.norm(np.subtract(page.evaluate(CAMERA_JS)["position"], start)) > 1e-3:
            return
    raise AssertionError(f"the page's camera did not turn after {tries} drags of ({dx}, {dy}) px")


def _export(pl, path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pl.export_html(path)
    return [str(w.message) for w in caught if "lightmodel" in str(w.message)]


def test_page_relights_at_every_pose_like_the_desktop(tmp_path):
    """Phong with the drop-in default, Gouraud (per vertex in vtk.js's vertex stage) and flat
    (per face), each with world and camera lights, separate light colours, scalars through a
    colour map and a mirrored actor, at six poses of the page's camera."""
    require_gl()
    import lightmodel_pyvista  # noqa: F401  (the export hooks)

    pl, groups = _scene()
    try:
        assert {lm.lighting_of(a).implementation.key.shading for g in groups.values() for a in g} == {
            "phong", "vtk", "gouraud", "flat"}
        assert all(lm.lighting_of(a).backend == "shader" for g in groups.values() for a in g)
        assert not _export(pl, tmp_path / "live.html")  # carried live: nothing baked, no warning
        _show(groups, "phong")  # the control: the phong group's page, baked
        with pl.lightmodel.baked():
            _export(pl, tmp_path / "baked.html")
        results, images = [], {}
        with chromium() as browser, serve_directory(tmp_path) as base:
            page = browser.page(*SIZE)
            page.goto(f"{base}/live.html")
            wait_until_drawn(page)
            poses = [None, ("api", (35, 0)), ("api", (-20, -15)), ("api", (-40, 10)), ("drag", (160, 0)),
                     ("drag", (-150, 40))]
            for k, pose in enumerate(poses):
                if pose is not None:
                    how, (a, b) = pose
                    if how == "api":
                        page.evaluate(TURN_JS, [a, b])
                    else:
                        _drag_turns(page, f"{base}/live.html", a, b)
                for name, modes in GROUPS.items():
                    assert page.evaluate(SHOW_JS, list(modes)) == 4, name
                    img = wait_until_drawn(page)
                    cam = page.evaluate(CAMERA_JS)
                    _show(groups, name)
                    desktop = _desktop_at(pl, cam)
                    stats = delta_e_covered(desktop, img)
                    Image.fromarray(img).save(tmp_path / f"browser_{name}_{k}.png")
                    Image.fromarray(desktop).save(tmp_path / f"desktop_{name}_{k}.png")
                    results.append((name, pose, cam["position"], stats))
                    images[k, name] = (img, desktop)
            # the control: the baked page at the second pose is far from the desktop
            page.goto(f"{base}/baked.html")
            wait_until_drawn(page)
            page.evaluate(TURN_JS, [35, 0])
            _show(groups, "phong")
            baked = delta_e_covered(_desktop_at(pl, page.evaluate(CAMERA_JS)), wait_until_drawn(page))
            blocked = list(browser.blocked)
    finally:
        pl.close()
    for name, pose, position, stats in results:
        print(f"{name} {pose} camera {np.round(position, 3).tolist()}: {stats}")
    sizes = {n: (tmp_path / f"{n}.html").stat().st_size for n in ("live", "baked")}
    print(f"baked page, turned 35 degrees: {baked}; page sizes {sizes} ({tmp_path})")
    positions = np.array([p for name, _, p, _ in results if name == "phong"])
    gaps = np.linalg.norm(positions[:, None] - positions[None], axis=-1) + np.eye(len(positions))
    assert gaps.min() > 0.01 * np.linalg.norm(positions[0])  # six different cameras
    for name, pose, _, stats in results:
        assert stats["pixels"] > 30000, (name, pose, stats)
        assert stats["mean"] < 1.0 and stats["p95"] < 3.0, (name, pose, stats)
    assert baked["mean"] > 2.0  # the comparison sees lighting that does not follow the camera
    assert all(not url.startswith("http://127.0.0.1") for url in blocked)  # only the web was refused
    # each group's page is its own mode: far closer to its desktop render than to the other modes'
    # at the same camera (flat and Phong differ by a mean of 0.9 only on these spheres)
    own_means = {(k, name): stats["mean"] for k, (name, _, _, stats) in
                 ((i // len(GROUPS), r) for i, r in enumerate(results))}
    for (k, name), (img, _) in images.items():
        own = own_means[k, name]
        others = {o: delta_e_covered(images[k, o][1], img)["mean"] for o in GROUPS if o != name}
        print(f"{name} page at pose {k}: mean ΔE {own:.3f} to its desktop render, to the others' {others}")
        assert own < 0.5 * min(others.values()), (name, poses[k], own, others)


def _highlight(img):
    """Centroid (x, y) of the brightest pixels: the specular highlight."""
    lum = img.astype(float).mean(axis=-1)
    ys, xs = np.nonzero(lum >= lum.max() - 8)
    return np.array([xs.mean(), ys.mean()])


def test_camera_light_highlight_stays_put_while_the_camera_turns(tmp_path):
    """A headlight's highlight on a sphere stays at the sphere's middle in the live page; in the
    baked page (the control) it turns with the surface."""
    require_gl()
    import lightmodel_pyvista  # noqa: F401

    pl = _plotter()
    try:
        actor = pl.add_mesh(pv.Sphere(theta_resolution=80, phi_resolution=80), smooth_shading=True)
        lm.apply(actor, lm.Material(ambient=0.05, diffuse=0.5, specular=1.0, shininess=60),
                 [lm.DirectionalLight((0, 0, -1), frame="camera")], shading="phong")
        pl.camera_position = [(0, -4, 0), (0, 0, 0), (0, 0, 1)]
        pl.render()
        assert not _export(pl, tmp_path / "live.html")
        with pl.lightmodel.baked():  # keeps forcing the bake
            _export(pl, tmp_path / "baked.html")
    finally:
        pl.close()
    moved = {}
    with chromium() as browser, serve_directory(tmp_path) as base:
        for name in ("live", "baked"):
            page = browser.page(*SIZE)
            page.goto(f"{base}/{name}.html")
            before = _highlight(wait_until_drawn(page))
            _drag_turns(page, f"{base}/{name}.html", 160, 0)
            after = _highlight(wait_until_drawn(page))
            moved[name] = float(np.linalg.norm(after - before))
    sizes = {n: (tmp_path / f"{n}.html").stat().st_size for n in ("live", "baked")}
    print(f"highlight moved by a 160 px drag: {moved}; page sizes {sizes} ({tmp_path})")
    assert moved["live"] < 3.0
    assert moved["baked"] > 20.0  # the test sees a highlight that turns with the surface
