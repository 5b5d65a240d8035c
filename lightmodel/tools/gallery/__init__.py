"""The gallery: lightmodel beside VTK's built-in lighting, as a static web page.

Run ``lightmodel gallery [SCENE ...] --out DIR`` (``make gallery``): it renders
the bundled scene scripts, or your own scene scripts, scene files (TOML) and
mesh files, and writes ``DIR/index.html`` with its PNG images.

This package's face is what a scene script imports.

How a scene script looks
------------------------
One file per scene, named ``NN_name.py``; its module docstring is the title
(first line) and what it shows (the rest); it defines ``build(scene)`` and
ends with ``if __name__ == "__main__": run_script(__file__)`` so it runs on
its own (writing that one scene into the gallery folder). The bundled ones
are edited in the project's ``gallery/`` folder and ship inside this package
(``lightmodel.tools.gallery.scenes``).

Modules, by job
---------------
views
    The scene model: Surface, Camera, View, Rendered and geometry helpers.
equivalent
    VTK's built-in lighting configured as close to the model as it allows.
render
    Panel renderers: VTK, lightmodel's backends, the NumPy reference.
images
    PNG files and ΔE heatmaps.
scene
    A scene's sections, panels and ΔE statistics; the standard panels.
sources, userscene
    Where scenes come from: scripts, scene files, mesh files.
pages, findings, templates/
    The web pages, from templates; the Trade-offs page's measured findings.
runner, cli
    Rendering scenes in worker processes; the command line.
outdir
    The output folder: which one may be used, and writing only below it, through no link.

Examples
--------
>>> from lightmodel.tools.gallery import View, Surface, Camera, sphere
>>> import lightmodel as lm
>>> v = View([Surface(sphere(8), lm.Material())], [lm.AmbientLight()], Camera(), window_size=(64, 64))
>>> len(v.surfaces), v.window_size
(1, (64, 64))
"""

from .cli import main, run_script
from .equivalent import describe_views, vtk_equivalent, vtk_relation
from .images import DE_SCALE, heatmap_image, save_png
from .pages import EXTRA_PAGES, extra_page, write_index
from .render import (
    TIMED_FRAMES,
    interleaved_frame_times,
    render_lightmodel,
    render_reference,
    render_vtk,
    setup_lightmodel,
    setup_vtk,
)
from .runner import build, render_scene
from .scene import Scene, standard_panels
from .views import (
    BACKGROUND,
    WINDOW,
    Camera,
    Rendered,
    Surface,
    View,
    fit_camera,
    label_colors,
    rotation,
    scaling,
    sphere,
    translation,
)

__all__ = [
    "Surface", "Camera", "View", "Rendered", "vtk_equivalent", "describe_views", "vtk_relation", "render_vtk",
    "render_lightmodel", "render_reference", "setup_vtk", "setup_lightmodel", "interleaved_frame_times", "Scene",
    "standard_panels", "extra_page", "EXTRA_PAGES", "write_index", "build", "render_scene", "run_script", "main",
    "sphere", "rotation", "scaling", "translation", "label_colors", "fit_camera", "save_png", "heatmap_image",
    "DE_SCALE", "WINDOW", "BACKGROUND", "TIMED_FRAMES",
]
