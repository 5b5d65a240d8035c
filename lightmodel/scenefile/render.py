"""A loaded scene rendered to a PNG file, after its camera is checked to show the mesh.

Defines
-------
render_scene
    Render a scene :func:`~lightmodel.scenefile.load.load_scene` returned:
    a pyvista plotter, :func:`lightmodel.apply` with the scene's keywords,
    the one camera placement (:func:`lightmodel.camera.place_camera`), then
    the image, or a :class:`~lightmodel.scenefile.errors.SceneError`.
view_problem
    What keeps the mesh out of the picture, on its bounding box in clip
    space, before rendering.
drawn_mask
    Where the last render drew a fragment (from depth, not colour).

It draws a scene whose every value :mod:`~lightmodel.scenefile.load` has
checked; what it checks itself is what only the placed camera can tell
(:func:`view_problem` before the render, :func:`drawn_mask` after it).
What ``lightmodel render`` does around it (the output path, VTK's messages
as warnings) is :mod:`lightmodel.cli`'s.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..camera import place_camera
from ..onecolour import single_colour_note
from .errors import AnyPath, SceneError
from .load import find_line

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

__all__ = ["render_scene", "view_problem", "drawn_mask"]


# --------------------------------------------------------------------------- rendering
def render_scene(scene: dict[str, Any], output: AnyPath, *, off_screen: bool = True,
                 notes: list[str] | None = None) -> NDArray[np.uint8]:
    """Render a loaded scene (see :func:`load_scene`) to a PNG file.

    Parameters
    ----------
    scene : dict
        As :func:`load_scene` returns it.
    output : str or pathlib.Path
        The PNG file to write.
    off_screen : bool, optional
        Render without a window (default).
    notes : list of str, optional
        Where given, one-line notes on the image are appended to it (today:
        :func:`single_colour_note`); nothing is printed or warned either way.

    Returns
    -------
    numpy.ndarray
        The image, (height, width, 3) uint8.

    Raises
    ------
    SceneError
        Where the effective camera (defaults included) looks along view_up.
    lightmodel.glcheck.NoOpenGL
        Where no working OpenGL context can be made (found out before the
        first window, instead of VTK's crash).
    """
    from ..glcheck import require_opengl

    require_opengl()
    import pyvista as pv

    import lightmodel as lm

    pl = pv.Plotter(off_screen=off_screen, window_size=list(scene["window_size"]))
    try:
        pl.set_background(scene["background"])
        actor = pl.add_mesh(scene["mesh"], **scene["mesh_kwargs"])
        apply_kwargs = scene.get("apply") or {k: scene[k] for k in ("shading", "backend", "color_space", "tolerance")
                                              if scene.get(k) is not None}
        path = scene.get("path", "scene")
        from ..backends import BackendUnavailable

        try:
            lm.apply(actor, material=scene["material"], lights=scene["lights"], **apply_kwargs)
        except (TypeError, ValueError, BackendUnavailable) as exc:  # lm.apply refuses, before rendering
            msg = str(exc)
            if isinstance(exc, BackendUnavailable):
                msg = f"the {apply_kwargs.get('backend', 'shader')} backend cannot draw this scene: {msg}"
            key = "backend" if isinstance(exc, BackendUnavailable) and "backend" in apply_kwargs else \
                next((k for k in apply_kwargs if k in msg), None)
            raise SceneError(path, msg, key=key, line=find_line(scene.get("text", ""), None, key)
                             if key else None) from None
        _set_camera(pl, scene["camera"], path)
        problem = view_problem(pl, scene["mesh"])
        if problem:
            raise SceneError(path, problem, table="camera")
        img = pl.screenshot(return_img=True)
        drawn = drawn_mask(pl)
        if not drawn.any():
            raise SceneError(path, "nothing of the mesh is in the camera's view (it is around the camera, or "
                                   "nearer than the near clipping plane): look at the mesh from outside it",
                             table="camera")
        from PIL import Image

        Image.fromarray(img).save(str(output))
        if notes is not None:
            note = single_colour_note(img, drawn, scene.get("lights"))
            if note:
                notes.append(note)
        return img
    finally:
        pl.close()


def drawn_mask(plotter: Any) -> NDArray[np.bool_]:
    """Where the last render drew a fragment: (height, width) booleans, top row first, as a screenshot.

    A mesh lit to the background's colour still counts: this reads depth, not colour.
    """
    import numpy as np
    import vtk
    from vtkmodules.util.numpy_support import vtk_to_numpy

    win = plotter.render_window
    w, h = win.GetSize()
    z = vtk.vtkFloatArray()
    win.GetZbufferData(0, 0, w - 1, h - 1, z)  # raw depth: exactly 1 where nothing was drawn
    return np.asarray(vtk_to_numpy(z) < 1.0).reshape(h, w)[::-1]


def _set_camera(pl: Any, cam: dict[str, Any], path: AnyPath) -> None:
    try:
        place_camera(pl, cam)  # the one placement, shared with explore and the gallery
    except ValueError as exc:
        raise SceneError(path, str(exc), table="camera") from None


def view_problem(plotter: Any, mesh: Any) -> str | None:
    """What keeps the mesh out of the picture (None when nothing): outside the view, or below a pixel.

    Checked on the mesh's bounding box in the camera's clip space, after the
    camera is set and before rendering.
    """
    import numpy as np

    from ..transforms import vtk_to_numpy_matrix

    w, h = plotter.window_size
    cam = plotter.renderer.GetActiveCamera()
    plotter.renderer.ResetCameraClippingRange()
    m = vtk_to_numpy_matrix(cam.GetCompositeProjectionTransformMatrix(w / h, -1.0, 1.0))
    b = np.asarray(mesh.bounds, dtype=float).reshape(3, 2)
    corners = np.array([[x, y, z, 1.0] for x in b[0] for y in b[1] for z in b[2]])
    clip = corners @ m.T
    if not np.all(np.isfinite(clip)):
        return "the camera's projection of the mesh is not finite (positions too far apart for the mesh's size)"
    wc = clip[:, 3]
    if np.all(wc <= 0):
        return "the mesh is behind the camera (look from position towards the mesh with focal_point)"
    for axis, name in ((0, "left"), (0, "right"), (1, "bottom"), (1, "top")):
        sign = 1.0 if name in ("right", "top") else -1.0
        if np.all(sign * clip[:, axis] > wc):
            return f"the mesh is outside the camera's view (beyond its {name} edge): nothing would be drawn"
    front = wc > 0
    if np.all(front):
        ndc = clip[:, :2] / wc[:, None]
        extent = (ndc.max(axis=0) - ndc.min(axis=0)) * np.array([w, h]) / 2
        if extent.max() < 1.0:
            return (f"the mesh is smaller than a pixel from this camera ({extent.max():.2g} pixels): move the "
                    "camera closer, or zoom")
    return None
