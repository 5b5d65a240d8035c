"""lightmodel: the classic lighting model on VTK/PyVista meshes.

Exactly the ambient + diffuse + specular model of the textbook, evaluated per
vertex (Gouraud), per fragment (Phong) or per face (flat), on the GPU through
VTK shader replacements or in NumPy, side by side with VTK's own lighting.

>>> import lightmodel as lm
>>> m = lm.Material(ambient=0.1, diffuse=0.6, specular=0.3, shininess=50)
>>> lights = [lm.AmbientLight(), lm.PointLight((5, 5, 5))]

Importing the package is cheap: VTK, pyvista and the modules built on them
load on the first use of a name below (PEP 562), so ``lightmodel --help``
and ``import lightmodel.cli`` stay quick. :func:`require_opengl` is the one
name that loads nothing heavy.
"""

from __future__ import annotations

import importlib
import importlib.util
from typing import TYPE_CHECKING, Any

from .glcheck import NoOpenGL, require_opengl

if TYPE_CHECKING:  # what the names below are, for type checkers; at run time they load on first use
    from .autoshade import choose_shading
    from .backends import BackendUnavailable
    from .color import temperature_to_rgb
    from .export import install_export_hooks
    from .convert import lights_from_renderer, lights_from_vtk, material_from_add_mesh_kwargs, material_from_property
    from .frames import lights_in_world
    from .lighting import Lighting, apply, lighting_of, remove
    from .model import shade, shade_terms
    from .analytic import Sphere, Superquadric, Torus, render_analytic
    from .reference import render_reference
    from .scene import AmbientLight, DirectionalLight, HemisphereLight, Light, Material, PointLight, SpotLight
    from .transforms import normal_matrix
    from .shaders import glsl

__all__ = [
    "Material",
    "Light",
    "PointLight",
    "SpotLight",
    "DirectionalLight",
    "AmbientLight",
    "HemisphereLight",
    "shade",
    "shade_terms",
    "normal_matrix",
    "material_from_property",
    "material_from_add_mesh_kwargs",
    "lights_from_vtk",
    "lights_from_renderer",
    "lights_in_world",
    "temperature_to_rgb",
    "apply",
    "remove",
    "Lighting",
    "lighting_of",
    "BackendUnavailable",
    "glsl",
    "render_reference",
    "render_analytic",
    "Sphere",
    "Torus",
    "Superquadric",
    "choose_shading",
    "install_export_hooks",
    "require_opengl",
    "NoOpenGL",
]

__version__ = "0.1.0"

#: Where each public name of the heavy part comes from (a submodule of this package).
_FROM = {
    "Material": "scene", "Light": "scene", "PointLight": "scene", "SpotLight": "scene",
    "DirectionalLight": "scene", "AmbientLight": "scene", "HemisphereLight": "scene", "shade": "model", "shade_terms": "model",
    "normal_matrix": "transforms", "material_from_property": "convert", "material_from_add_mesh_kwargs": "convert",
    "lights_from_vtk": "convert", "lights_from_renderer": "convert", "lights_in_world": "frames",
    "temperature_to_rgb": "color", "apply": "lighting", "remove": "lighting", "Lighting": "lighting",
    "lighting_of": "lighting", "BackendUnavailable": "backends", "glsl": "shaders",
    "render_reference": "reference", "render_analytic": "analytic", "Sphere": "analytic", "Torus": "analytic",
    "Superquadric": "analytic", "choose_shading": "autoshade", "install_export_hooks": "export",
}


def _load() -> None:
    """Import the package's heavy part (VTK, pyvista) and bind its public names here."""
    from . import (analytic, autoshade, backends, color, convert, export, frames, lighting, model, reference, scene,
                   shaders, transforms)

    modules = {m.__name__.rpartition(".")[2]: m for m in (analytic, autoshade, backends, color, convert, export, frames,
                                                            lighting, model, reference, scene, shaders, transforms)}
    globals().update({name: getattr(modules[where], name) for name, where in _FROM.items()})
    # Importing patches nothing outside lightmodel: the export hooks are installed by the first
    # successful lm.apply (or lm.install_export_hooks()), see lightmodel.export.


def __getattr__(name: str) -> Any:
    """A public name (the heavy part loads with the first), or a submodule, loaded on first use (PEP 562)."""
    if name in _FROM:
        _load()
        return globals()[name]
    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        return importlib.import_module(f"{__name__}.{name}")  # `lm.model`, `from . import scenefile`: just that one
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
