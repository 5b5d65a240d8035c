"""lightmodel: the classic lighting model on VTK/PyVista meshes.

Exactly the ambient + diffuse + specular model of the textbook, evaluated per
vertex (Gouraud), per fragment (Phong) or per face (flat), on the GPU through
VTK shader replacements or in NumPy, side by side with VTK's own lighting.

>>> import lightmodel as lm
>>> m = lm.Material(ambient=0.1, diffuse=0.6, specular=0.3, shininess=50)
>>> lights = [lm.AmbientLight(), lm.PointLight((5, 5, 5))]
"""

from .backends import BackendUnavailable
from .lighting import Lighting, apply, lighting_of, remove
from .model import shade, shade_terms
from .scene import AmbientLight, DirectionalLight, Light, Material, PointLight, SpotLight
from .convert import lights_from_renderer, lights_from_vtk, material_from_add_mesh_kwargs, material_from_property
from .frames import lights_in_world
from .color import temperature_to_rgb
from .transforms import normal_matrix
from .variants import glsl
from .reference import Sphere, Superquadric, Torus, render_analytic, render_reference
from .autoshade import choose_shading

__all__ = [
    "Material",
    "Light",
    "PointLight",
    "SpotLight",
    "DirectionalLight",
    "AmbientLight",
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
]

__version__ = "0.1.0"
