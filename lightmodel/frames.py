"""Frames of lights: world lights stay put, camera lights move with the camera.

Defines
-------
camera_light_matrix
    The 4×4 that takes VTK's camera-light space to world coordinates for a
    camera (``vtkCamera::GetCameraLightTransformMatrix``, computed from the
    camera's current state).
lights_in_world
    The lights with every ``frame="camera"`` light placed in the world for a
    given camera; what backends call on every render.
lights_moved
    World lights translated by an offset (the model is the same once points,
    lights and eye all move by it).

The camera frame
----------------
``frame="camera"`` positions and directions are in VTK's camera-light space,
the one pyvista documents for its "camera lights": the camera at (0, 0, 1)
looking at the origin (its focal point), up +y, lengths in units of the
camera's distance to its focal point. A headlight is therefore
``DirectionalLight((0, 0, -1), frame="camera")`` (or a ``PointLight((0, 0, 1),
frame="camera")`` for a positional one), and pyvista's light kit converts
exactly. The map is ``inverse(view) · scale(d) · translate(0, 0, -1)``
(``vtkCamera::ComputeCameraLightTransform``); directions use its rotation.

A scene with only world lights pays nothing: :func:`lights_in_world` returns
the input tuple itself, with no matrix work.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .safemath import unit

if TYPE_CHECKING:
    from .scene import Light

__all__ = ["camera_light_matrix", "lights_in_world", "lights_moved", "has_camera_lights"]


def _vtk_matrix(m: Any) -> np.ndarray:
    return np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])


def camera_light_matrix(camera: Any) -> np.ndarray:
    """The camera-light-to-world matrix of a camera.

    Parameters
    ----------
    camera : pyvista.Camera or vtkCamera

    Returns
    -------
    ndarray, shape (4, 4)
        Takes (0, 0, 1) to the camera position and (0, 0, 0) to its focal point.

    Examples
    --------
    >>> import pyvista as pv
    >>> cam = pv.Camera()
    >>> cam.position, cam.focal_point = (0, 0, 10), (0, 0, 2)
    >>> m = camera_light_matrix(cam)
    >>> (m @ [0, 0, 1, 1]).round(12).tolist(), (m @ [0, 0, 0, 1]).round(12).tolist()
    ([0.0, 0.0, 10.0, 1.0], [0.0, 0.0, 2.0, 1.0])
    """
    view = _vtk_matrix(camera.GetViewTransformMatrix())
    d = float(camera.GetDistance())
    post = np.diag([d, d, d, 1.0])
    post[:3, 3] = (0.0, 0.0, -d)  # scale(d) · translate(0, 0, -1)
    return np.linalg.inv(view) @ post


def has_camera_lights(lights: Any) -> bool:
    """Whether any light is in the camera frame.

    Examples
    --------
    >>> import lightmodel as lm
    >>> has_camera_lights([lm.AmbientLight(), lm.PointLight((1, 2, 3))])
    False
    """
    return any(getattr(light, "frame", "world") == "camera" for light in lights)


def lights_in_world(lights: Any, camera: Any) -> tuple[Light, ...]:
    """The lights in world coordinates for the given camera.

    Parameters
    ----------
    lights : Light or sequence of Light
        World-frame lights are returned unchanged; ``frame="camera"`` lights
        are placed by the camera.
    camera : pyvista.Camera, vtkCamera, array_like of shape (4, 4) or None
        The camera, or directly its camera-light-to-world matrix (see
        :func:`camera_light_matrix`). May be None when no light is in the
        camera frame.

    Returns
    -------
    tuple of Light
        All in ``frame="world"``, in the same order. When no light is in the
        camera frame, ``tuple(lights)`` with no other work (the same tuple
        object when a tuple was given).

    Raises
    ------
    ValueError
        For camera lights with ``camera=None`` or a matrix that is not 4×4
        and finite.

    Examples
    --------
    A headlight follows the camera:

    >>> import pyvista as pv
    >>> import lightmodel as lm
    >>> cam = pv.Camera()
    >>> cam.position, cam.focal_point = (10, 0, 0), (0, 0, 0)
    >>> head = lm.DirectionalLight((0, 0, -1), frame="camera")
    >>> lights_in_world([head], cam)[0].direction
    (-1.0, 0.0, 0.0)
    """
    from .scene import as_lights

    lights = as_lights(lights)
    if not has_camera_lights(lights):
        return lights
    if camera is None:
        raise ValueError("lights in frame='camera' need a camera to be placed in the world, got camera=None")
    if hasattr(camera, "GetViewTransformMatrix"):
        m = camera_light_matrix(camera)
    else:
        m = np.asarray(camera, dtype=float)
        if m.shape != (4, 4) or not np.all(np.isfinite(m)):
            raise ValueError(f"camera must be a vtkCamera or a finite 4×4 camera-light matrix, got {camera!r}")
    rot = m[:3, :3]
    out = []
    for light in lights:
        if getattr(light, "frame", "world") != "camera":
            out.append(light)
            continue
        changes: dict[str, object] = {"frame": "world"}
        if hasattr(light, "position"):
            changes["position"] = tuple(float(c) for c in m[:3, :3] @ light.position + m[:3, 3])
        for name in ("direction", "up"):  # directions: a light's, a hemisphere's sky
            if hasattr(light, name):
                changes[name] = tuple(float(c) for c in unit(rot @ np.asarray(getattr(light, name), float)))
        out.append(light.replace(**changes))
    return tuple(out)


def lights_moved(lights: Any, offset: Any) -> tuple[Light, ...]:
    """World lights with every position moved by ``offset`` (directions and colours unchanged).

    Lighting depends on differences of positions only, so moving the points,
    the lights and the eye by one offset changes nothing: backends use it to
    keep positions near the origin (in float32) with the offset kept in float64.

    Examples
    --------
    >>> import lightmodel as lm
    >>> lights_moved([lm.PointLight((1, 2, 3)), lm.DirectionalLight((0, 0, -1))], (-1, 0, 0))[0].position
    (0.0, 2.0, 3.0)
    """
    from .scene import as_lights

    o = np.asarray(offset, dtype=np.float64)
    out = []
    for light in as_lights(lights):
        pos = getattr(light, "position", None)
        if pos is not None and getattr(light, "frame", "world") == "world":
            light = light.replace(position=tuple(float(v) for v in np.asarray(pos, dtype=np.float64) + o))
        out.append(light)
    return tuple(out)
