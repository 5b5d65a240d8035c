"""Scene files (TOML): reading, checking every value, and rendering.

Defines
-------
SceneError
    A problem in a scene file, printed as one line naming the file, the line,
    the ``[table] key`` and what is wrong with the value.
load_scene
    Read and check a scene file, table by table, before anything is rendered.
render_scene
    Render a loaded scene to a PNG file (no OpenGL: :class:`lightmodel.NoOpenGL`
    before any window).
read_mesh_file, mesh_file_problem, MeshFileError
    The one guarded reader of mesh files (a child process; one line for
    every failure), and what it refuses without reading.
file_problem
    What keeps a path from being opened as a file (missing, a folder, a
    FIFO, a device, unreadable), in the words every reader here uses.
bundled_scenes, example_scene, examples_help
    The scene files shipped with lightmodel, and ``--example NAME``.
single_colour_note
    A one-line note on an image that shows nothing of its lighting (from
    :mod:`lightmodel.onecolour`).
EXAMPLES
    The built-in meshes a scene's ``[mesh] example`` may name.
LIMITS
    The bounds on what costs time and memory (file size, mesh resolution,
    window size, lights per scene, time to read a mesh file).

Each name is defined in one of the modules below and re-exported here, so
``from lightmodel.scenefile import NAME`` is the way to import it.

A scene file ends in one of two ways: an image, or a :class:`SceneError`
(one line of at most :data:`MAX_MESSAGE` characters; long values are echoed
truncated). Mesh files are read in a child process, so a reader that crashes
on a malformed file (a signal cannot be caught in-process) or prints VTK's
multi-line error report becomes one line too.

The format
----------
Top-level keys come first, then tables::

    shading = "phong"            # one of lightmodel.options.SHADINGS
    backend = "auto"             # one of lightmodel.options.BACKENDS
    color_space = "srgb"         # one of lightmodel.options.COLOR_SPACES
    tolerance = 1.0              # ΔE2000, for shading = "auto"
    window_size = [640, 480]
    background = "white"         # any pyvista colour

    [mesh]
    example = "sphere"           # a built-in that needs no download (see EXAMPLES)
    # path = "bunny.ply"         # or a mesh file, relative to the scene file (default: a sphere)
    # options = { theta_resolution = 60 }   # keywords of the example's function
    color = "tan"                # optional add_mesh keywords: color, smooth_shading,
                                 # scalars, cmap, show_edges, opacity

    [material]                   # keys: the parameters of lightmodel.Material
    ambient = 0.1                # (absent: from add_mesh's property, as pyvista)
    diffuse = "tab:blue"
    specular = 0.5
    shininess = 40
    specular_model = "phong"     # or "blinn": max(N·H, 0)^ns, H = unit(L + V)

    [[lights]]                   # absent: pyvista's default light kit
    type = "point"               # ambient | point | directional | spot | headlight | hemisphere
    position = [5, 5, 5]         # other keys: the light class's parameters
    temperature = 3200

    [[lights]]                   # lightmodel.HemisphereLight: ka·La(N), La(N) from ground to sky
    type = "hemisphere"
    sky = "lightskyblue"         # any colour a light takes
    ground = [0.3, 0.25, 0.2]
    up = [0, 0, 1]               # default [0, 0, 1]; also intensity, frame

    [camera]                     # all optional
    position = [3, 3, 3]         # default: pyvista's view of the whole mesh
    focal_point = [0, 0, 0]      # default: the centre of the mesh
    view_up = [0, 0, 1]
    view_angle = 30
    parallel_projection = false
    zoom = 1.0

Keys left out take :func:`lightmodel.apply`'s defaults.

Mesh files
----------
``[mesh] path`` is read relative to the folder of the scene file (not the
current folder). Absolute paths, ``~`` and ``..`` are allowed, as they are
on a command line: a scene file can name any mesh file you can read. What is
opened is only ever a regular file of a format pyvista reads (by its
extension), read in a child process within the limits on time and memory;
nothing is written there. A folder, a FIFO or a device is refused by name.
A scene file from someone else can therefore put a mesh file of yours into
its image: read its ``path`` before rendering it.

Bundled scenes
--------------
:func:`bundled_scenes` lists the scene files shipped with lightmodel
(``lightmodel render --example NAME``); :func:`example_scene` loads one, or
frames a built-in mesh of :data:`EXAMPLES` with the defaults.

Modules, by job
---------------
Bottom first; each imports only from those above it in this list (a layers
contract in ``pyproject.toml`` checks it). What one module takes from another
is public there (in its ``__all__``); a name with a leading underscore is its
own module's.

:mod:`~lightmodel.scenefile.errors`
    :class:`SceneError` and the one-line text it is made of.
:mod:`~lightmodel.scenefile.values`
    One value checked (numbers, vectors, colours, window sizes); :data:`LIMITS`.
:mod:`~lightmodel.scenefile.meshes`
    The built-in meshes and their options; what makes a mesh unrenderable.
:mod:`~lightmodel.scenefile.vtklog`
    VTK's messages collected as one-line text.
:mod:`~lightmodel.scenefile.meshfiles`
    The guarded reader of mesh files (a child process).
:mod:`~lightmodel.scenefile.load`
    A scene file read and checked key by key.
:mod:`~lightmodel.scenefile.render`
    A loaded scene rendered to a PNG file.

Examples
--------
>>> import pathlib, tempfile
>>> p = pathlib.Path(tempfile.mkdtemp()) / "s.toml"
>>> _ = p.write_text('[mesh]\\nexample = "sphere"\\n[camera]\\nposition = [0, nan, 3]\\n')
>>> try:
...     load_scene(p)
... except SceneError as e:
...     print(str(e).split(": ", 1)[1])
line 4: [camera] position: must be finite, got [0, nan, 3]
"""

from __future__ import annotations

from ..camera import camera_problem
from ..inputs import show
from ..onecolour import single_colour_note
from .errors import MAX_MESSAGE, SceneError, one_line
from .load import bundled_scenes, example_scene, examples_help, load_scene
from .meshes import EXAMPLES, cells_problem, example_keywords, example_options, mesh_problem
from .meshfiles import (
    MeshFileError,
    declared_vertices,
    file_problem,
    mesh_file_problem,
    read_and_reduce,
    read_mesh_file,
)
from .render import drawn_mask, render_scene, view_problem
from .values import LIMITS, check_window_size
from .vtklog import CapturedStderr, LogRecords, VtkMessages, vtk_report

__all__ = ["SceneError", "load_scene", "render_scene", "bundled_scenes", "example_scene", "examples_help",
           "single_colour_note", "declared_vertices", "file_problem", "mesh_file_problem", "check_window_size",
           "camera_problem", "mesh_problem", "read_mesh_file", "read_and_reduce", "MeshFileError", "cells_problem",
           "view_problem", "drawn_mask", "vtk_report", "VtkMessages", "LogRecords", "CapturedStderr", "show",
           "one_line", "example_keywords", "example_options", "EXAMPLES", "LIMITS", "MAX_MESSAGE"]
