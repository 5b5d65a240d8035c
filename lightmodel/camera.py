"""Where a scene's camera goes: the one placement ``lightmodel render``, ``lightmodel explore`` and the gallery share.

Defines
-------
place_camera
    Set a plotter's camera from the ``[camera]`` keys of a scene file (any of them left out:
    pyvista's view of the whole scene fills in).
camera_problem
    What is wrong with a camera (its position at its focal point, view-up along the view), or None.

Examples
--------
>>> import pyvista as pv
>>> pl = pv.Plotter(off_screen=True, window_size=(200, 100))
>>> _ = pl.add_mesh(pv.Sphere())
>>> place_camera(pl, {"position": (0, 0, 5), "zoom": 2.0})
>>> pl.camera.position, pl.camera.focal_point, pl.camera.view_angle
((0.0, 0.0, 5.0), (0.0, 0.0, 0.0), 15.0)
>>> place_camera(pl, {"position": (0, 0, 5), "view_up": (0, 0, 1)})
Traceback (most recent call last):
...
ValueError: view_up (0, 0, 1) is parallel to the view direction (focal_point - position)
>>> pl.close()
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from .inputs import show

__all__ = ["place_camera", "camera_problem"]

#: Smallest relative distance between the camera's position and focal point,
#: and smallest sine of the angle between view_up and the view direction.
_MIN_SEPARATION = 1e-9
_MIN_SINE = 1e-6
_AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def camera_problem(position: Sequence[float], focal_point: Sequence[float],
                   view_up: Sequence[float] | None = None) -> str | None:
    """What is wrong with a camera (None when nothing): position at the focal point, view_up along the view.

    Examples
    --------
    >>> camera_problem((0, 0, 5), (0, 0, 0), (0, 1, 0)) is None
    True
    >>> camera_problem((0, 0, 5), (0, 0, 0), (0, 0, 2))
    'view_up (0, 0, 2) is parallel to the view direction (focal_point - position)'
    """
    d = [f - p for p, f in zip(position, focal_point, strict=False)]
    size = max(max(abs(c) for c in position), max(abs(c) for c in focal_point))
    dist = math.sqrt(sum(c * c for c in d))
    if not dist > _MIN_SEPARATION * size or dist == 0:
        return f"position {show(tuple(position))} is at the focal_point {show(tuple(focal_point))}"
    if view_up is not None:
        u = [float(c) for c in view_up]
        nu = math.sqrt(sum(c * c for c in u))
        if nu == 0:
            return "view_up must not be the zero vector"
        cross = (d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0])
        sine = math.sqrt(sum(c * c for c in cross)) / (dist * nu)
        if not sine > _MIN_SINE:
            return (f"view_up {show(plain(view_up))} is parallel to the view direction "
                    "(focal_point - position)")
    return None


def plain(v: Iterable[float]) -> tuple[float, ...]:
    """Whole numbers shown as integers, as a user types them."""
    return tuple(int(c) if float(c).is_integer() and abs(c) < 1e15 else c for c in v)


def place_camera(plotter: Any, camera: Mapping[str, Any]) -> None:
    """Set ``plotter``'s camera from a scene file's ``[camera]`` keys, after its meshes are added.

    With neither ``position`` nor ``focal_point``, pyvista's view of the whole scene
    (``reset_camera``), turned to ``view_up`` when given. With either, the other comes from
    that view: the focal point is the centre of the scene's bounds, the position keeps
    pyvista's viewing direction and distance; where pyvista's up lies along the view, the
    axis most across it. Then ``view_angle``, then ``zoom`` (perspective: the view angle
    divided by it; parallel: the parallel scale). ``parallel_projection`` is set first.

    Parameters
    ----------
    plotter : pyvista.Plotter
        Holding the scene's meshes; its window size gives the aspect the view fits.
    camera : mapping
        Any of ``position``, ``focal_point``, ``view_up``, ``view_angle``, ``zoom``,
        ``parallel_projection`` (as :func:`lightmodel.scenefile.load_scene` checks them).

    Raises
    ------
    ValueError
        Where the position is at the focal point or view_up lies along the view
        (the :func:`camera_problem`); the camera may then be partly set.

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True)
    >>> _ = pl.add_mesh(pv.Cube(center=(1, 2, 3)))
    >>> place_camera(pl, {"position": (1, 2, 10)})
    >>> pl.camera.focal_point
    (1.0, 2.0, 3.0)
    >>> pl.close()
    """
    cam = plotter.camera
    if "parallel_projection" in camera:
        cam.parallel_projection = bool(camera["parallel_projection"])
    if "position" in camera or "focal_point" in camera:
        plotter.reset_camera()  # pyvista's view of the whole scene gives what the file leaves out
        focal = tuple(camera.get("focal_point", plotter.center))
        position = tuple(camera.get("position", cam.position))
        if "position" not in camera:  # keep pyvista's viewing direction and distance
            old_focal = cam.focal_point
            position = tuple(p - f + g for p, f, g in zip(position, old_focal, focal, strict=False))
        up = tuple(camera.get("view_up", cam.up))
        if "view_up" not in camera and camera_problem(position, focal, up):  # pyvista's up along the view
            up = min(_AXES, key=lambda a: abs(sum(x * (f - p) for x, f, p in zip(a, focal, position, strict=False))))
        problem = camera_problem(position, focal, up)
        if problem:
            raise ValueError(problem)
        cam.position, cam.focal_point = position, focal
        cam.up = up
        plotter.reset_camera_clipping_range()
    else:
        if "view_up" in camera:
            problem = camera_problem(cam.position, cam.focal_point, camera["view_up"])
            if problem:
                raise ValueError(problem)
            cam.up = tuple(camera["view_up"])
        plotter.reset_camera()
    if "view_angle" in camera:
        cam.view_angle = float(camera["view_angle"])
    if "zoom" in camera:
        cam.zoom(float(camera["zoom"]))
