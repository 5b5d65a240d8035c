"""lightmodel's pyvista integration, loaded by pyvista's entry points.

After ``pip install lightmodel`` a pyvista script needs no ``import lightmodel``:

* ``pl.lightmodel`` on every :class:`pyvista.Plotter`
  (:class:`lightmodel_pyvista.component.LightModelComponent`), declared in the
  ``pyvista.plotter_components`` entry-point group;
* ``mesh.lightmodel`` on every :class:`pyvista.DataSet`
  (:class:`lightmodel_pyvista.accessor.LightModelAccessor`), declared in the
  ``pyvista.accessors`` group.

pyvista imports the submodule on first access of ``.lightmodel``; without the
installed metadata, ``import lightmodel_pyvista.component`` and
``import lightmodel_pyvista.accessor`` register them explicitly.

Examples
--------
>>> import pyvista as pv
>>> colours = pv.Sphere().lightmodel.shade(eye=(0, 0, 5))
>>> colours.shape[1]
3
"""

__all__ = ["component", "accessor"]


def __getattr__(name):  # lazy: importing the package must not import VTK twice over
    if name in __all__:
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(name)
