"""What a gallery panel shows: surfaces, lights, a camera and a window.

Defines
-------
Surface
    A triangulated mesh with point normals, its material, model matrix and
    colours.
Camera, View
    A perspective camera; surfaces under lights seen by a camera in a window
    of fixed size.
Rendered
    A rendered panel: the image, the median frame time and notes.
sphere, rotation, scaling, translation, label_colors, fit_camera
    Helpers for scene scripts: a UV sphere with analytic normals, model
    matrices, categorical colours and a camera framing surfaces.

Examples
--------
>>> import lightmodel as lm
>>> s = Surface(sphere(8), lm.Material(diffuse=0.5))
>>> s.mesh.is_all_triangles, s.matrix.shape
(True, (4, 4))
>>> cam = fit_camera([s], direction=(0, 0, 1))
>>> [round(float(v), 3) for v in cam.focal_point]
[0.0, 0.0, 0.0]
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ...scene import Material, as_lights
from .images import colormap

if TYPE_CHECKING:
    pass

__all__ = ["Surface", "Camera", "View", "Rendered", "sphere", "rotation", "scaling", "translation", "label_colors",
           "fit_camera", "WINDOW", "BACKGROUND"]

#: Default panel size in pixels (width, height): fixed, so re-runs give the same images.
WINDOW = (320, 320)
#: Background of every panel (RGB in [0, 1]).
BACKGROUND = (0.13, 0.13, 0.15)


def _as_matrix(m: ArrayLike | None) -> np.ndarray:
    if m is None:
        return np.eye(4)
    a = np.asarray(m, dtype=np.float64)
    if a.shape == (3, 3):
        b = np.eye(4)
        b[:3, :3] = a
        a = b
    if a.shape != (4, 4) or not np.all(np.isfinite(a)):
        raise ValueError(f"matrix must be a finite 3×3 or 4×4 array, got shape {a.shape}")
    return a


@dataclasses.dataclass(frozen=True, eq=False)
class Surface:
    """A triangulated mesh with point normals, its material, model matrix and colours.

    Parameters
    ----------
    mesh : pyvista.PolyData
        Any surface; it is triangulated and given point normals (if it has
        none) once, here.
    material : Material
    matrix : array_like (4, 4) or (3, 3), optional
        The model matrix (the actor's ``user_matrix``).
    colors : array_like (n_points, 3) or (n_cells, 3), optional
        Per-point or per-cell colours (uint8, or floats in [0, 1], rounded to
        uint8 as VTK does), multiplying ka and kd.
    name : str, optional
        Shown in the list of values.
    """

    mesh: Any
    material: Material
    matrix: Any = None  # array_like (4, 4) or (3, 3) given; a (4, 4) float64 array after __post_init__
    colors: np.ndarray | None = None
    name: str = "mesh"

    def __post_init__(self) -> None:
        import pyvista as pv

        mesh = self.mesh
        if not isinstance(mesh, pv.PolyData):
            mesh = mesh.extract_surface()
        if not mesh.is_all_triangles:
            mesh = mesh.triangulate()
        if mesh.point_data.active_normals is None:
            mesh = mesh.compute_normals(cell_normals=False, split_vertices=False, auto_orient_normals=False)
        object.__setattr__(self, "mesh", mesh)
        object.__setattr__(self, "matrix", _as_matrix(self.matrix))
        if not isinstance(self.material, Material):
            raise TypeError(f"material must be a lightmodel.Material, got {self.material!r}")
        if self.colors is not None:
            c = np.asarray(self.colors)
            if c.ndim != 2 or c.shape[1] != 3 or len(c) not in (mesh.n_points, mesh.n_cells):
                raise ValueError(
                    f"colors must have shape (n_points={mesh.n_points}, 3) or (n_cells={mesh.n_cells}, 3), got {c.shape}"
                )
            if not np.issubdtype(c.dtype, np.integer):
                c = np.round(np.clip(c, 0, 1) * 255)
            object.__setattr__(self, "colors", c.astype(np.uint8))

    @property
    def color_association(self) -> str | None:
        if self.colors is None:
            return None
        return "point" if len(self.colors) == self.mesh.n_points else "cell"

    @property
    def triangles(self) -> np.ndarray:
        return self.mesh.regular_faces

    def world_points(self) -> np.ndarray:
        m = self.matrix
        return np.asarray(self.mesh.points, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]


@dataclasses.dataclass(frozen=True)
class Camera:
    """A perspective camera: position, focal point, view-up and vertical view angle (degrees)."""

    position: tuple = (0.0, 0.0, 5.0)
    focal_point: tuple = (0.0, 0.0, 0.0)
    view_up: tuple = (0.0, 1.0, 0.0)
    view_angle: float = 30.0

    def apply(self, plotter: Any) -> None:
        cam = plotter.camera
        cam.position = tuple(map(float, self.position))
        cam.focal_point = tuple(map(float, self.focal_point))
        cam.up = tuple(map(float, self.view_up))
        cam.view_angle = float(self.view_angle)
        plotter.renderer.ResetCameraClippingRange()


@dataclasses.dataclass(frozen=True)
class View:
    """Surfaces under lights seen by a camera in a window of fixed size."""

    surfaces: Sequence[Surface]
    lights: Sequence
    camera: Camera = Camera()
    window_size: tuple = WINDOW
    background: tuple = BACKGROUND

    def __post_init__(self) -> None:
        if isinstance(self.surfaces, Surface):
            object.__setattr__(self, "surfaces", (self.surfaces,))
        object.__setattr__(self, "surfaces", tuple(self.surfaces))
        object.__setattr__(self, "lights", as_lights(self.lights))

    def replace(self, **changes: Any) -> View:
        return dataclasses.replace(self, **changes)


@dataclasses.dataclass
class Rendered:
    """A rendered panel: the image, the median frame time and notes."""

    image: np.ndarray
    ms: float | None = None
    ms_label: str = "frame"
    notes: list = dataclasses.field(default_factory=list)
    mask: np.ndarray | None = None


def sphere(resolution: int = 32, radius: float = 1.0, center: Sequence[float] = (0.0, 0.0, 0.0)) -> Any:
    """A UV sphere with exact analytic point normals."""
    import pyvista as pv

    m = pv.Sphere(radius=radius, center=center, theta_resolution=resolution, phi_resolution=resolution)
    m = m.triangulate()
    n = np.asarray(m.points) - np.asarray(center, float)
    m.point_data["Normals"] = n / np.linalg.norm(n, axis=1, keepdims=True)
    m.point_data.active_normals_name = "Normals"
    return m


def rotation(axis: ArrayLike, degrees: float) -> np.ndarray:
    """A 4×4 rotation about ``axis`` (Rodrigues)."""
    k = np.asarray(axis, float)
    k = k / np.linalg.norm(k)
    t = np.radians(degrees)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K
    return m


def scaling(sx: float, sy: float, sz: float) -> np.ndarray:
    return np.diag([float(sx), float(sy), float(sz), 1.0])


def translation(tx: float, ty: float, tz: float) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (tx, ty, tz)
    return m


def label_colors(labels: ArrayLike, cmap: str = "tab20") -> np.ndarray:
    """Colours (uint8 RGB) of integer labels through a categorical colour map: the i-th distinct label
    (in increasing order) gets the colour map's i-th colour."""
    labels = np.asarray(labels)
    uniq = np.unique(labels)
    cm = colormap(cmap)
    n = getattr(cm, "N", 256)
    table = np.array([cm(i % n)[:3] for i in range(len(uniq))])
    return np.round(table[np.searchsorted(uniq, labels)] * 255).astype(np.uint8)


def fit_camera(surfaces: Sequence[Surface], direction: Sequence[float] = (0.3, 0.25, 1.0),
               view_up: Sequence[float] = (0, 1, 0), view_angle: float = 30.0,
               margin: float = 1.15, aspect: float = 1.0) -> Camera:
    """A camera looking from ``direction`` at the centre of the surfaces' bounds, just far enough
    for every point to be in view (``aspect`` = window width / height)."""
    pts = np.concatenate([s.world_points() for s in surfaces])
    c = (pts.min(axis=0) + pts.max(axis=0)) / 2
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    right = np.cross(-d, np.asarray(view_up, float))
    right /= np.linalg.norm(right)
    up = np.cross(right, -d)
    q = pts - c
    x, y, z = q @ right, q @ up, q @ d
    tv = np.tan(np.radians(view_angle) / 2)
    dist = float(np.max(np.maximum(z + np.abs(y) * margin / tv, z + np.abs(x) * margin / (tv * aspect))))
    return Camera(tuple(c + dist * d), tuple(c), tuple(up), view_angle)

