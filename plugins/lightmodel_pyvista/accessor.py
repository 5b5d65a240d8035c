"""``mesh.lightmodel``: the lighting model on a pyvista dataset, no plotter needed.

Defines
-------
LightModelAccessor
    Registered as the ``lightmodel`` accessor of :class:`pyvista.DataSet` (so
    of PolyData, UnstructuredGrid, ImageData, ...), through the
    ``pyvista.accessors`` entry point.
point_normals
    The mesh's point normals, computed on a copy when it has none.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np
import pyvista as pv
from numpy.typing import ArrayLike

from lightmodel.plumbing import point_normals

if TYPE_CHECKING:
    import lightmodel as lm

__all__ = ["LightModelAccessor", "point_normals"]


@pv.register_dataset_accessor("lightmodel", pv.DataSet)
class LightModelAccessor:
    """The lighting model on this dataset's points.

    Parameters
    ----------
    mesh : pyvista.DataSet
        Given by pyvista: ``mesh.lightmodel``.
    """

    def __init__(self, mesh: Any) -> None:
        self._mesh = mesh

    def shade(self, material: lm.Material | None = None, lights: lm.Light | Iterable[lm.Light] | None = None,
              eye: ArrayLike | None = None, *, view_direction: ArrayLike | None = None,
              colors: ArrayLike | None = None, camera: Any = None) -> np.ndarray:
        """Per-point colours of this mesh under a material and lights.

        Parameters
        ----------
        material : lightmodel.Material, optional
            Default ``Material()`` (white diffuse, as vtkProperty's defaults).
        lights : Light or sequence of Light, optional
            Default: a white light at the eye (``PointLight(eye)``), or along
            ``view_direction``: a headlight. ``frame="camera"`` lights need
            ``camera``.
        eye : sequence of 3 floats, optional
            Camera position.
        view_direction : sequence of 3 floats, optional
            For a viewer at infinity: the direction the camera looks.
        colors : array_like, shape (n_points, 3), optional
            Per-point colours in [0, 1] multiplying ka and kd.
        camera : pyvista.Camera or vtkCamera, optional
            Instead of ``eye``/``view_direction``: the eye is the camera's
            position (its direction of projection under parallel projection)
            and camera-frame lights follow it.

        Returns
        -------
        ndarray, shape (n_points, 3)
            RGB in [0, 1]. The mesh is not modified (normals are computed on a
            copy when missing).

        Examples
        --------
        >>> import pyvista as pv
        >>> import lightmodel as lm
        >>> plane = pv.Plane()
        >>> c = plane.lightmodel.shade(lm.Material(diffuse=0.5), lm.DirectionalLight((0, 0, -1)),
        ...                            eye=(0, 0, 5))
        >>> c[0].tolist()
        [0.5, 0.5, 0.5]
        """
        import lightmodel as lm
        from lightmodel.frames import lights_in_world

        if camera is not None:
            if eye is not None or view_direction is not None:
                raise ValueError("give camera, or eye/view_direction, not both")
            if camera.GetParallelProjection():
                view_direction = np.subtract(camera.GetFocalPoint(), camera.GetPosition())
            else:
                eye = camera.GetPosition()
        if material is None:
            material = lm.Material()
        if lights is None:
            if eye is not None:
                lights = (lm.PointLight(eye),)
            elif view_direction is not None:
                lights = (lm.DirectionalLight(view_direction),)
            else:
                raise ValueError("give eye, view_direction or camera")
        lights = lights_in_world(lights, camera)
        mesh = self._mesh
        return lm.shade(
            np.asarray(mesh.points),
            point_normals(mesh),
            material,
            lights,
            eye,
            view_direction=view_direction,
            colors=colors,
        )
