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

Importing this package (which either entry point does) installs
:func:`lightmodel.export.install_export_hooks`: wherever pyvista or trame
serialise a scene for a browser viewer (vtk.js: ``pl.trame.export_html``,
``export_vtksz``, ``pl.export_html``, the ``"client"`` and ``"html"`` Jupyter
backends; glTF), lightmodel actors are baked into per-vertex colours, re-baked
at every update, with one warning. ``import lightmodel_pyvista`` installs them
in a script that uses only ``lm.apply``.

Examples
--------
>>> import pyvista as pv
>>> colours = pv.Sphere().lightmodel.shade(eye=(0, 0, 5))
>>> colours.shape[1]
3
"""

from types import ModuleType

from lightmodel.export import install_export_hooks as _install_export_hooks

__all__ = ["component", "accessor"]

_install_export_hooks()


def __getattr__(name: str) -> ModuleType:  # lazy: importing the package must not import VTK twice over
    if name in __all__:
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(name)
