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

    [[lights]]                   # absent: pyvista's default light kit
    type = "point"               # ambient | point | directional | spot | headlight
    position = [5, 5, 5]         # other keys: the light class's parameters
    temperature = 3200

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

import faulthandler
import importlib
import inspect
import json
import logging
import math
import os
import re
import stat
import sys
import tempfile
import warnings
from collections.abc import Callable, Collection
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, Literal, Self, TypedDict, TypeVar

from ..camera import camera_problem, place_camera, plain
from ..inputs import show
from ..onecolour import single_colour_note
from ..options import BACKENDS, COLOR_SPACES, SHADINGS

if TYPE_CHECKING:
    import numpy as np
    import pyvista as pv
    from numpy.typing import NDArray

    from ..scene import Light, Material

__all__ = ["SceneError", "load_scene", "render_scene", "bundled_scenes", "example_scene", "examples_help",
           "single_colour_note", "declared_vertices", "file_problem", "mesh_file_problem", "check_window_size", "camera_problem", "mesh_problem",
           "read_mesh_file", "MeshFileError", "cells_problem", "view_problem", "vtk_report", "show", "one_line",
           "example_keywords", "example_options", "EXAMPLES", "LIMITS", "MAX_MESSAGE"]

#: Built-in meshes: pyvista geometric sources and the examples shipped inside pyvista.
EXAMPLES: dict[str, tuple[str, str]] = {
    "sphere": ("pyvista", "Sphere"),
    "cube": ("pyvista", "Cube"),
    "cylinder": ("pyvista", "Cylinder"),
    "cone": ("pyvista", "Cone"),
    "plane": ("pyvista", "Plane"),
    "arrow": ("pyvista", "Arrow"),
    "disc": ("pyvista", "Disc"),
    "icosphere": ("pyvista", "Icosphere"),
    "torus": ("pyvista", "ParametricTorus"),
    "superquadric": ("pyvista", "Superquadric"),
    "airplane": ("pyvista.examples", "load_airplane"),
    "ant": ("pyvista.examples", "load_ant"),
    "nut": ("pyvista.examples", "load_nut"),
    "globe": ("pyvista.examples", "load_globe"),
    "hexbeam": ("pyvista.examples", "load_hexbeam"),
    "random_hills": ("pyvista.examples", "load_random_hills"),
    "sphere_file": ("pyvista.examples", "load_sphere"),
}

#: The most characters one error line has (``lightmodel: `` included).
MAX_MESSAGE = 300

_Limits = TypedDict("_Limits", {
    "scene file bytes": int, "mesh vertices": int, "resolution per axis": int, "window side": int,
    "window pixels": int, "lights": int, "mesh file seconds": int, "mesh file memory": int, "coordinate": float,
})

#: Bounds on what costs time and memory. Every bundled scene, the benchmark's
#: meshes (1e7 vertices) and windows (3840×2160) are within them.
LIMITS: _Limits = {
    "scene file bytes": 4 << 20,
    "mesh vertices": 10_000_000,
    "resolution per axis": 4096,
    "window side": 8192,
    "window pixels": 4096 * 4096,
    "lights": 512,
    "mesh file seconds": 120,
    "mesh file memory": 4 << 30,
    "coordinate": 1e18,
}

_TOP_KEYS = ("shading", "backend", "color_space", "tolerance", "window_size", "background", "mesh", "material",
             "lights", "camera")
_MESH_ADD_KEYS = ("color", "smooth_shading", "scalars", "cmap", "show_edges", "opacity")
_MESH_KEYS = ("example", "path", "options", *_MESH_ADD_KEYS)
_CAMERA_KEYS = ("position", "focal_point", "view_up", "view_angle", "parallel_projection", "zoom")
_HEADLIGHT_KEYS = ("ambient", "diffuse", "specular", "intensity", "temperature")
_VIEW_ANGLE = (0.01, 179.0)
_ZOOM = (1e-3, 1e3)
_TOLERANCE_MAX = 100.0

_T = TypeVar("_T")
#: A scene file's path as the functions here take it.
_PathLike = str | os.PathLike[str]


# --------------------------------------------------------------------------- messages
def one_line(text: object, limit: int = MAX_MESSAGE) -> str:
    """``text`` on one line (whitespace collapsed, unprintable characters escaped), truncated to ``limit``.

    Examples
    --------
    >>> one_line("vtkPLYReader:\\n  cannot\\tread", 20)
    'vtkPLYReader: canno…'
    """
    return _clip(_one_line(text), limit)


def _one_line(text: object) -> str:
    """Whitespace collapsed to single spaces and unprintable characters escaped."""
    text = " ".join(str(text).split())
    if not text.isprintable():
        text = "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)
    return text


def _clip(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"


class SceneError(Exception):
    """A problem in a scene file: printed as one line, exit status 2.

    ``str(error)`` is ``FILE: line N: [table] key: problem``, at most
    :data:`MAX_MESSAGE` characters with the ``lightmodel: `` prefix: the
    file's name, the key and the problem are shortened as needed.

    Examples
    --------
    >>> str(SceneError("s.toml", "must be finite", table="camera", key="zoom", line=3))
    's.toml: line 3: [camera] zoom: must be finite'
    """

    def __init__(self, path: _PathLike, problem: str, *, table: str | None = None, key: str | None = None,
                 line: int | None = None) -> None:
        self.path, self.problem, self.table, self.key, self.line = path, problem, table, key, line
        super().__init__(str(self))

    def __str__(self) -> str:
        room = MAX_MESSAGE - len("lightmodel: ")
        name = _one_line(str(self.path))
        if len(name) > 160:  # the end of a long path: the file's name, its folders' names nearest it
            name = "…" + name[-159:]
        parts = [name]
        if self.line is not None:
            parts.append(f"line {self.line}")
        where = f"[{_clip(_one_line(self.table), 40)}]" if self.table else ""
        if self.key is not None:
            key = str(self.key)
            if not re.fullmatch(r"[A-Za-z0-9_ #-]+", key) or key != key.strip():
                key = json.dumps(key, ensure_ascii=False)  # as TOML quotes it
            key = _clip(_one_line(key), 40)
            where = f"{where} {key}" if where else key
        if where:
            parts.append(where)
        head = ": ".join(parts)
        return f"{head}: {_clip(_one_line(self.problem), max(20, room - len(head) - 2))}"


class _Bad(ValueError):
    """A problem with one value, before the file/line/key are attached."""


# --------------------------------------------------------------------------- locating keys
_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]*?)\s*\]\]?")


def _bare(key: str) -> str:
    key = key.strip()
    if len(key) >= 2 and key[0] == key[-1] and key[0] in "\"'":
        return key[1:-1]
    return key


def _find_line(text: str, table: str | None, key: str | None, index: int | None = None) -> int | None:
    """Line number (1-based) of ``key`` in ``[table]`` (the index-th ``[[table]]``), best effort.

    Without a key (or where the key is not found) the table's header line;
    for a top-level key (``table=None``) the line of the key or of its
    ``[key]`` table.
    """
    current, count, header_line = None, -1, None
    for no, raw in enumerate(text.splitlines(), 1):
        m = _HEADER.match(raw)
        if m:
            current = _bare(m.group(2))
            if table is None and key is not None and current == key:
                return no
            if current == table:
                if m.group(1) == "[[":
                    count += 1
                    if index is None or count == index:
                        header_line = no
                elif index is None:
                    header_line = no
            continue
        if key is None or "=" not in raw:
            continue
        in_table = current == table and (index is None or count == index)
        if in_table and _bare(raw.split("=", 1)[0]) == key:
            return no
    return header_line if table else None


# --------------------------------------------------------------------------- value checks
def _is_number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _number(v: Any, *, lo: float | None = None, hi: float | None = None, lo_open: bool = False,
            what: str = "a number") -> float:
    if not _is_number(v):
        raise _Bad(f"must be {what}, got {show(v)} ({_type_name(v)})")
    x = float(v) if not isinstance(v, int) or abs(v) < 2 ** 63 else math.copysign(math.inf, v)
    if not math.isfinite(x):
        raise _Bad(f"must be finite, got {show(v)}")
    low = lo is not None and (x < lo or (lo_open and x == lo))
    high = hi is not None and x > hi
    if (low or high) and lo is not None and hi is not None:
        raise _Bad(f"must be {what} in {'(' if lo_open else '['}{lo:g}, {hi:g}], got {show(v)}")
    if low:
        raise _Bad(f"must be {'>' if lo_open else '>='} {lo:g}, got {show(v)}")
    if high:
        raise _Bad(f"must be at most {hi:g}, got {show(v)}")
    return x


def _integer(v: Any, *, lo: int, hi: int, what: str = "an integer") -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        if isinstance(v, float) and math.isfinite(v) and v.is_integer():
            raise _Bad(f"must be {what} (no decimal point), got {show(v)}")
        raise _Bad(f"must be {what}, got {show(v)} ({_type_name(v)})")
    if not lo <= v <= hi:
        raise _Bad(f"must be {what} from {lo} to {hi}, got {show(v)}")
    return v


def _boolean(v: object) -> bool:
    if not isinstance(v, bool):
        raise _Bad(f"must be true or false, got {show(v)} ({_type_name(v)})")
    return v


def _vector(v: Any, n: int = 3, *, limit: float | None = None, nonzero: bool = False) -> tuple[float, ...]:
    limit = LIMITS["coordinate"] if limit is None else limit
    if not isinstance(v, list) or len(v) != n or not all(_is_number(c) for c in v):
        raise _Bad(f"must be a list of {n} numbers, got {show(v)}")
    out: list[float] = []
    for c in v:
        x = float(c) if not isinstance(c, int) or abs(c) < 2 ** 63 else math.inf
        if not math.isfinite(x):
            raise _Bad(f"must be finite, got {show(v)}")
        if abs(x) > limit:
            raise _Bad(f"coordinates must be within ±{limit:g} (the limit on coordinates), got {show(v)}")
        out.append(x)
    if nonzero and not any(out):
        raise _Bad(f"must not be the zero vector, got {show(v)}")
    return tuple(out)


def _choice(v: object, options: Collection[str]) -> str:
    if not isinstance(v, str) or v not in options:
        return_options = ", ".join(options)
        raise _Bad(f"must be one of {return_options}, got {show(v)}")
    return v


def _colour(v: Any, *, unit_interval: bool = True, as_triple: bool = False) -> str | float | list[float]:
    """A colour as the lightmodel API takes it: a number, 3 numbers or a colour name.

    ``as_triple``: a grey number becomes ``[v, v, v]`` (for pyvista, which takes no single numbers).
    """
    if isinstance(v, str):
        if len(v) > 64:
            raise _Bad(f"not a colour pyvista knows: {show(v)}")
        import pyvista as pv

        try:
            pv.Color(v)
        except (ValueError, TypeError):
            raise _Bad(f"not a colour pyvista knows: {show(v)} (a name such as 'white', a hex string "
                       "such as '#ff8800', a number in [0, 1] or 3 numbers in [0, 1])") from None
        return v
    if _is_number(v) and unit_interval:
        _number(v, lo=0.0, hi=1.0, what="a colour value")
        return v if not as_triple else [v, v, v]
    if isinstance(v, list) and len(v) == 3 and all(_is_number(c) for c in v):
        for c in v:
            _number(c, lo=0.0, hi=1.0, what="each colour channel")
        return v
    raise _Bad(f"must be a colour (a name, a hex string, a number in [0, 1] or 3 numbers in [0, 1]), "
               f"got {show(v)} ({_type_name(v)})")


def _type_name(v: object) -> str:
    return {bool: "boolean", int: "integer", float: "number", str: "string", list: "array",
            dict: "table"}.get(type(v), type(v).__name__)


class _Ctx:
    """The file being read: raises SceneErrors with the file, line, table and key."""

    def __init__(self, path: Path, text: str) -> None:
        self.path, self.text = path, text

    def error(self, problem: str, *, table: str | None = None, key: str | None = None, index: int | None = None,
              label: str | None = None, line: int | None = None) -> SceneError:
        if line is None:
            line = _find_line(self.text, table, key, index)
        return SceneError(self.path, problem, table=label or table, key=key, line=line)

    def check(self, fn: Callable[..., _T], value: object, *args: Any, table: str | None = None, key: str | None = None,
              index: int | None = None, label: str | None = None, **kwargs: Any) -> _T:
        try:
            return fn(value, *args, **kwargs)
        except _Bad as exc:
            raise self.error(str(exc), table=table, key=key, index=index, label=label) from None

    def keys(self, values: dict[str, Any], allowed: Collection[str], *, table: str | None = None,
             index: int | None = None, label: str | None = None) -> None:
        for key in values:
            if key not in allowed:
                raise self.error(f"unknown key (valid: {', '.join(sorted(allowed))})", table=table, key=key,
                                 index=index, label=label)

    def table(self, doc: dict[str, Any], key: str) -> dict[str, Any]:
        value = doc.get(key, {})
        if not isinstance(value, dict):
            raise self.error(f"must be a table ([{key}]), got {show(value)} ({_type_name(value)})", key=key)
        return value


# --------------------------------------------------------------------------- reading the file
def _read_text(path: Path) -> str:
    try:  # without blocking: a FIFO named as the scene file is refused, not waited on
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
        try:
            kind = _not_a_file(os.fstat(fd).st_mode)
        except OSError:
            os.close(fd)
            raise
        if kind:
            os.close(fd)
            raise SceneError(path, f"{kind}, not a scene file")
        with open(fd, "rb") as f:
            data = f.read(LIMITS["scene file bytes"] + 1)
    except OSError as exc:
        raise SceneError(path, f"cannot read the scene file: {exc.strerror or exc}") from None
    except ValueError as exc:  # an embedded NUL in the name
        raise SceneError(path, f"cannot read the scene file: {exc}") from None
    if len(data) > LIMITS["scene file bytes"]:
        raise SceneError(path, f"the scene file is larger than the limit of {LIMITS['scene file bytes']} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        column = exc.start - data.rfind(b"\n", 0, exc.start)
        raise SceneError(path, f"not UTF-8 text: byte 0x{data[exc.start]:02x} at column {column} is invalid",
                         line=line) from None


def _parse_toml(path: Path, text: str) -> dict[str, Any]:
    import tomllib

    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg, line = str(exc), None
        m = re.search(r" \(at line (\d+), column \d+\)", msg)
        if m:
            line, msg = int(m.group(1)), msg[: m.start()] + msg[m.end():]
        elif "(at end of document)" in msg:
            line = max(1, len(text.splitlines()))
            msg = msg.replace(" (at end of document)", " at the end of the file")
        raise SceneError(path, f"TOML syntax error: {msg}", line=line) from None
    except RecursionError:
        raise SceneError(path, "TOML nested too deeply (arrays or inline tables inside each other)") from None


# --------------------------------------------------------------------------- loading
def load_scene(path: _PathLike) -> dict[str, Any]:
    """Read and check a scene file.

    Every table and key is checked here, before anything is rendered.

    Parameters
    ----------
    path : str or pathlib.Path
        The scene file (TOML, UTF-8).

    Returns
    -------
    dict
        ``mesh`` (a pyvista dataset), ``mesh_kwargs`` (add_mesh keywords),
        ``material`` (Material or None), ``lights`` (tuple or None),
        ``camera`` (dict), ``window_size``, ``background``, and ``apply``:
        the keywords for :func:`lightmodel.apply` the file gives (``shading``,
        ``backend``, ``color_space``, ``tolerance``), also under their own
        names (None where absent).

    Raises
    ------
    SceneError
        For any problem, with the file, line, table and key.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "s.toml"
    >>> _ = p.write_text('[mesh]\\nexample = "sphere"\\n[material]\\ndiffuse = 0.5\\n')
    >>> load_scene(p)["material"].diffuse
    (0.5, 0.5, 0.5)
    >>> _ = p.write_text('[material]\\ndifuse = 0.5\\n')
    >>> try:
    ...     load_scene(p)
    ... except SceneError as e:
    ...     print(str(e).split(": ", 1)[1])
    line 2: [material] difuse: unknown key (valid: ambient, diffuse, shininess, specular)
    """
    path = Path(path)
    return _load_text(path, _read_text(path))


def _load_text(path: Path, text: str) -> dict[str, Any]:
    """:func:`load_scene` on the text of a scene file (``path``: its name, and the folder mesh paths start from)."""
    doc = _parse_toml(path, text)
    ctx = _Ctx(path, text)
    ctx.keys(doc, _TOP_KEYS)
    out: dict[str, Any] = {"path": path, "text": text}
    for key, options in (("shading", SHADINGS), ("backend", BACKENDS), ("color_space", COLOR_SPACES)):
        out[key] = ctx.check(_choice, doc[key], options, key=key) if key in doc else None
    out["tolerance"] = (ctx.check(_number, doc["tolerance"], lo=0.0, hi=_TOLERANCE_MAX, key="tolerance")
                        if "tolerance" in doc else None)
    out["apply"] = {k: out[k] for k in ("shading", "backend", "color_space", "tolerance") if out[k] is not None}
    out["window_size"] = ctx.check(check_window_size, doc.get("window_size", [640, 480]), key="window_size")
    out["background"] = ctx.check(_colour, doc.get("background", "white"), as_triple=True, key="background")
    for table in ("mesh", "material", "camera"):
        ctx.table(doc, table)
    lights = doc.get("lights")
    if lights is not None and (not isinstance(lights, list) or not all(isinstance(x, dict) for x in lights)):
        raise ctx.error(f"must be an array of tables ([[lights]]), got {show(lights)}", key="lights")
    camera = _load_camera(ctx, doc.get("camera", {}))
    material = _load_material(ctx, doc["material"]) if "material" in doc else None
    out["lights"] = None if lights is None else _load_lights(ctx, lights)
    out["material"], out["camera"] = material, camera
    out["mesh"], out["mesh_kwargs"] = _load_mesh(ctx, doc.get("mesh", {"example": "sphere"}))
    return out


def bundled_scenes() -> dict[str, Path]:
    """The scene files shipped with lightmodel (package ``lightmodel.examples``), by name (the file's stem).

    Examples
    --------
    >>> sorted(bundled_scenes())
    ['airplane_lightkit', 'sphere_point', 'torus_spot']
    """
    from importlib.resources import files

    folder = files("lightmodel.examples")
    return {Path(str(f)).stem: Path(str(f)) for f in sorted(folder.iterdir(), key=lambda f: f.name)
            if f.name.endswith(".toml") and f.is_file()}


def example_scene(name: str) -> dict[str, Any]:
    """A bundled scene (see :func:`bundled_scenes`), or a built-in mesh of :data:`EXAMPLES` with the defaults.

    Loaded as :func:`load_scene` loads a file. An unknown name raises
    :class:`SceneError` (``--example: unknown example ...``) listing both kinds.

    Examples
    --------
    >>> example_scene("sphere_point")["shading"], example_scene("ant")["mesh"].n_points
    ('phong', 486)
    """
    scenes = bundled_scenes()
    if name in scenes:
        return load_scene(scenes[name])
    if name in EXAMPLES:
        return _load_text(Path(f"--example {name}"), f'[mesh]\nexample = "{name}"\n')
    raise SceneError("--example", f"unknown example {show(name)} ({examples_help()})")


def examples_help(scenes: bool = True) -> str:
    """The names ``--example`` takes, as one line for a command's help (``scenes``: the bundled scenes too).

    Examples
    --------
    >>> examples_help(scenes=False)  # doctest: +ELLIPSIS
    'built-in meshes: airplane, ant, arrow, cone, ...'
    """
    meshes = f"built-in meshes: {', '.join(sorted(EXAMPLES))}"
    return f"bundled scenes: {', '.join(bundled_scenes())}; {meshes}" if scenes else meshes


def check_window_size(ws: object) -> tuple[int, int]:
    """``[width, height]`` within the limits on window size (raises ``ValueError`` otherwise).

    Examples
    --------
    >>> check_window_size([3840, 2160])
    (3840, 2160)
    """
    side, pixels = LIMITS["window side"], LIMITS["window pixels"]
    if not (isinstance(ws, (list, tuple)) and len(ws) == 2):
        raise _Bad(f"must be two integers [width, height], got {show(ws)}")
    w, h = (_integer(v, lo=8, hi=side, what="an integer (pixels)") for v in ws)
    if w * h > pixels:
        raise _Bad(f"{w}×{h} is more than the limit of {pixels} pixels")
    return w, h


def _load_material(ctx: _Ctx, values: dict[str, Any]) -> Material:
    import lightmodel as lm

    return _build(ctx, lm.Material, values, table="material")


def _build(ctx: _Ctx, cls: type[_T], values: dict[str, Any], *, table: str, index: int | None = None,
           label: str | None = None, defaults: dict[str, Any] | None = None,
           allowed: Collection[str] | None = None) -> _T:
    """``cls(**values)``, each value checked for its kind first and errors naming the key."""
    params = inspect.signature(cls.__init__).parameters
    if allowed is None:
        allowed = [p for p, s in params.items()
                   if p != "self" and s.kind in (s.POSITIONAL_OR_KEYWORD, s.KEYWORD_ONLY)]
    where: dict[str, Any] = dict(table=table, index=index, label=label)
    ctx.keys(values, allowed, **where)
    missing = [p for p in allowed if params[p].default is inspect.Parameter.empty and p not in values
               and p not in (defaults or {})]
    if missing:
        raise ctx.error(f"missing key {missing[0]!r}", **where)
    key: str | None
    for key, value in values.items():
        ctx.check(_KINDS.get(key, _any_scalar), value, key=key, **where)
    try:
        return cls(**{**(defaults or {}), **values})
    except (TypeError, ValueError) as exc:
        msg = str(exc)
        key = next((k for k in values if re.match(rf"\W*{re.escape(k)}\b", msg)), None)
        if key is None:
            key = next((k for k in values if re.search(rf"\b{re.escape(k)}\b", msg)), None)
        raise ctx.error(msg, key=key, **where) from None


def _any_scalar(v: object) -> object:
    if not (_is_number(v) or isinstance(v, (str, bool))):
        raise _Bad(f"must be a number or a string, got {show(v)} ({_type_name(v)})")
    if _is_number(v):
        _number(v)
    return v


_KINDS: dict[str, Callable[[Any], object]] = {
    "ambient": _colour, "diffuse": _colour, "specular": _colour,
    "shininess": lambda v: _number(v, lo=0.0, hi=1e6),
    "intensity": lambda v: _number(v, lo=0.0, hi=1e6),
    "temperature": lambda v: _number(v, what="a temperature in kelvin"),
    "position": _vector, "direction": lambda v: _vector(v, nonzero=True),
    "attenuation": lambda v: _vector(v, limit=1e12),
    "cone_angle": lambda v: _number(v, lo=0.0, what="an angle in degrees"),
    "exponent": lambda v: _number(v, lo=0.0, hi=1e6),
    "frame": lambda v: _choice(v, ("world", "camera")),
}


def _light_classes() -> dict[str, type[Light]]:
    import lightmodel as lm

    return {"ambient": lm.AmbientLight, "point": lm.PointLight, "directional": lm.DirectionalLight,
            "spot": lm.SpotLight}


def _load_lights(ctx: _Ctx, lights: list[dict[str, Any]]) -> tuple[Light, ...]:
    if len(lights) > LIMITS["lights"]:
        raise ctx.error(f"{len(lights)} lights is more than the limit of {LIMITS['lights']} lights per scene",
                        key="lights")
    return tuple(_load_light(ctx, i, values) for i, values in enumerate(lights))


def _load_light(ctx: _Ctx, i: int, values: dict[str, Any]) -> Light:
    import lightmodel as lm

    values = dict(values)
    where: dict[str, Any] = dict(table="lights", index=i, label=f"lights #{i + 1}")
    classes = _light_classes()
    kinds = sorted([*classes, "headlight"])
    if "type" not in values:
        raise ctx.error(f"missing key 'type' (one of {', '.join(kinds)})", **where)
    kind = values.pop("type")
    if kind not in kinds:
        raise ctx.error(f"unknown light type {show(kind)} (valid: {', '.join(kinds)})", key="type", **where)
    if kind == "headlight":
        return _build(ctx, lm.DirectionalLight, values, defaults={"direction": (0, 0, -1), "frame": "camera"},
                      allowed=_HEADLIGHT_KEYS, **where)
    return _build(ctx, classes[kind], values, **where)


def _load_camera(ctx: _Ctx, cam: dict[str, Any]) -> dict[str, Any]:
    ctx.keys(cam, _CAMERA_KEYS, table="camera")
    camera: dict[str, Any] = {}
    for key in ("position", "focal_point"):
        if key in cam:
            camera[key] = ctx.check(_vector, cam[key], table="camera", key=key)
    if "view_up" in cam:
        camera["view_up"] = ctx.check(_vector, cam["view_up"], nonzero=True, table="camera", key="view_up")
    if "view_angle" in cam:
        lo, hi = _VIEW_ANGLE
        camera["view_angle"] = ctx.check(_number, cam["view_angle"], lo=lo, hi=hi, what="an angle in degrees",
                                         table="camera", key="view_angle")
    if "zoom" in cam:
        lo, hi = _ZOOM
        camera["zoom"] = ctx.check(_number, cam["zoom"], lo=lo, hi=hi, table="camera", key="zoom")
    if "parallel_projection" in cam:
        camera["parallel_projection"] = ctx.check(_boolean, cam["parallel_projection"], table="camera",
                                                  key="parallel_projection")
    if "position" in camera and "focal_point" in camera:
        problem = camera_problem(camera["position"], camera["focal_point"], camera.get("view_up"))
        if problem:
            key = "view_up" if "view_up" in problem else "position"
            raise ctx.error(problem, table="camera", key=key)
    return camera


# --------------------------------------------------------------------------- meshes
def _r(o: dict[str, Any], key: str) -> int:
    """A resolution as VTK uses it: below its minimum (3 to 8, by source) VTK clamps it up."""
    return max(int(o[key]), 8)


#: Upper bounds on the vertices each example makes from its options.
_VERTEX_BOUNDS: dict[str, Callable[[dict[str, Any]], int]] = {
    "sphere": lambda o: (_r(o, "theta_resolution") * max(o["phi_resolution"] - 2, 0) + 2
                         if (o["start_theta"], o["end_theta"], o["start_phi"], o["end_phi"]) == (0, 360, 0, 180)
                         and o["theta_resolution"] >= 3 and o["phi_resolution"] >= 3
                         else (_r(o, "theta_resolution") + 1) * _r(o, "phi_resolution") + 2),
    "cube": lambda o: 24,
    "cylinder": lambda o: 4 * _r(o, "resolution") + 2,
    "cone": lambda o: _r(o, "resolution") + 1,
    "plane": lambda o: (_r(o, "i_resolution") + 1) * (_r(o, "j_resolution") + 1),
    "arrow": lambda o: 4 * (_r(o, "tip_resolution") + _r(o, "shaft_resolution")) + 10,
    "disc": lambda o: (_r(o, "r_res") + 1) * _r(o, "c_res"),
    "icosphere": lambda o: 10 * 4 ** min(o["nsub"], 16) + 2,
    "torus": lambda o: _r(o, "u_res") * _r(o, "v_res"),
    "superquadric": lambda o: 2 * (_r(o, "theta_resolution") + 8) * (_r(o, "phi_resolution") + 8),
}
#: Positive lengths: zero or negative sizes make an empty or inside-out mesh.
_POSITIVE = {"radius", "height", "x_length", "y_length", "z_length", "i_size", "j_size", "outer", "tip_length",
             "tip_radius", "shaft_radius", "size", "ringradius", "crosssectionradius", "thickness"}


def example_keywords(name: str) -> dict[str, tuple[str | tuple[str, ...], Any]]:
    """The keywords of an example's function: name -> (kind, default), from its signature.

    kind is ``"int"``, ``"float"``, ``"bool"``, ``"vector3"``, ``"vector6"``,
    a tuple of strings (choices) or ``("float", choices...)``.

    Examples
    --------
    >>> example_keywords("icosphere")["nsub"]
    ('int', 3)
    """
    module, func = EXAMPLES[name]
    fn = getattr(importlib.import_module(module), func)
    params = dict(inspect.signature(fn).parameters)
    if any(p.kind == p.VAR_KEYWORD for p in params.values()):
        import pyvista as pv  # ParametricTorus passes **kwargs to surface_from_para

        params.update({k: v for k, v in inspect.signature(pv.surface_from_para).parameters.items()
                       if k != "parametric_function"})
    out: dict[str, tuple[str | tuple[str, ...], Any]] = {}
    for key, p in params.items():
        if p.kind not in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY):
            continue
        ann = str(p.annotation)
        kind: str | tuple[str, ...]
        choices = tuple(re.findall(r"'([^']*)'", ann.split("Literal[", 1)[1])) if "Literal[" in ann else ()
        if "VectorLike" in ann:
            kind = "vector6" if key == "bounds" else "vector3"
        elif ann.startswith("bool"):
            kind = "bool"
        elif ann.startswith("int"):
            kind = "int"
        elif ann.startswith("float"):
            kind = ("float", *choices) if choices else "float"
        elif choices:
            kind = choices
        elif ann.startswith("str"):  # Cube's point dtype
            kind = ("float32", "float64")
        else:
            continue  # not settable from a scene file
        out[key] = (kind, p.default)
    return out


def _check_option(kind: str | tuple[str, ...], key: str, v: Any) -> object:
    if kind == "int":
        return _integer(v, lo=0, hi=LIMITS["resolution per axis"],
                        what="an integer (the limit on mesh resolution per axis applies)")
    if kind == "bool":
        return _boolean(v)
    if kind in ("vector3", "vector6"):
        return list(_vector(v, 3 if kind == "vector3" else 6, nonzero=key in ("direction", "normal", "scale")))
    if kind == "float" or (isinstance(kind, tuple) and kind[0] == "float"):
        if isinstance(v, str) and isinstance(kind, tuple) and v in kind[1:]:
            return v
        return _number(v, lo=0.0 if key in _POSITIVE else -LIMITS["coordinate"], lo_open=key in _POSITIVE,
                       hi=LIMITS["coordinate"])
    return _choice(v, kind)


def example_options(name: str, options: dict[str, Any]) -> dict[str, Any]:
    """Check an example's options against its signature and the limits; the keywords to call it with.

    Raises ``ValueError`` naming the option and the limit that applies.

    Examples
    --------
    >>> example_options("sphere", {"theta_resolution": 3162, "phi_resolution": 3164})  # the benchmark's 1e7
    {'theta_resolution': 3162, 'phi_resolution': 3164}
    >>> try:
    ...     example_options("sphere", {"phi_resolution": 65536})
    ... except ValueError as e:
    ...     print(e)
    phi_resolution: must be an integer (the limit on mesh resolution per axis applies) from 0 to 4096, got 65536
    """
    keywords = example_keywords(name)
    if options and not keywords:
        raise _Bad(f"unknown option {show(next(iter(options)))}: example {name!r} takes no options")
    kwargs: dict[str, Any] = {}
    for key, value in options.items():
        if key not in keywords:
            raise _Bad(f"unknown option {show(key)} for {name!r} (valid: {', '.join(keywords)})")
        try:
            kwargs[key] = _check_option(keywords[key][0], key, value)
        except _Bad as exc:
            raise _Bad(f"{_clip(key, 30)}: {exc}") from None
    if name in _VERTEX_BOUNDS:
        full = {k: d for k, (_, d) in keywords.items()}
        full.update(kwargs)
        n = _VERTEX_BOUNDS[name](full)
        if n > LIMITS["mesh vertices"]:
            raise _Bad(f"{n} vertices is more than the limit of {LIMITS['mesh vertices']} mesh vertices")
    if name == "disc" and kwargs.get("inner", 0.25) >= kwargs.get("outer", 0.5):
        raise _Bad("inner must be smaller than outer")
    return kwargs


def _example_mesh(ctx: _Ctx, name: object, options: dict[str, Any]) -> Any:
    if not isinstance(name, str) or name not in EXAMPLES:
        raise ctx.error(f"unknown example {show(name)} (valid: {', '.join(sorted(EXAMPLES))})", table="mesh",
                        key="example")
    kwargs = ctx.check(example_options, name, options, table="mesh", key="options")
    module, func = EXAMPLES[name]
    with VtkMessages() as messages:
        try:
            mesh = getattr(importlib.import_module(module), func)(**kwargs)
        except (TypeError, ValueError, RuntimeError) as exc:
            raise ctx.error(f"bad options for {name}: {exc}", table="mesh", key="options") from None
    if messages.error:
        raise ctx.error(f"bad options for {name}: {messages.error}", table="mesh", key="options")
    return mesh


def _load_mesh(ctx: _Ctx, table: dict[str, Any]) -> tuple[pv.PolyData, dict[str, Any]]:
    ctx.keys(table, _MESH_KEYS, table="mesh")
    options = table.get("options", {})
    if not isinstance(options, dict):
        raise ctx.error(f"must be a table of keywords, got {show(options)}", table="mesh", key="options")
    if "example" in table and "path" in table:
        raise ctx.error("give one of 'example' and 'path', not both", table="mesh")
    kwargs: dict[str, Any] = {}
    for key in _MESH_ADD_KEYS:
        if key not in table:
            continue
        v = table[key]
        if key == "color":
            kwargs[key] = ctx.check(_colour, v, as_triple=True, table="mesh", key=key)
        elif key in ("smooth_shading", "show_edges"):
            kwargs[key] = ctx.check(_boolean, v, table="mesh", key=key)
        elif key == "opacity":
            # below 1/255 an 8-bit image shows nothing of the mesh
            kwargs[key] = ctx.check(_number, v, lo=1 / 255, hi=1.0, what="an opacity (visible in 8 bits)",
                                    table="mesh", key=key)
        elif key == "cmap":
            kwargs[key] = ctx.check(_colormap, v, table="mesh", key=key)
        else:  # scalars: the name of an array of the mesh, checked once it is read
            if not isinstance(v, str) or not v or len(v) > 200:
                raise ctx.error(f"must be the name of an array of the mesh, got {show(v)}", table="mesh", key=key)
            kwargs[key] = v
    if "path" in table:
        if options:
            raise ctx.error("options are for examples; a mesh file takes none", table="mesh", key="options")
        mesh = _file_mesh(ctx, table["path"])
    else:
        mesh = _example_mesh(ctx, table.get("example", "sphere"), options)
    what = "path" if "path" in table else ("options" if options else "example")
    import pyvista as pv

    if isinstance(mesh, pv.MultiBlock):
        mesh = mesh.combine()
    if not isinstance(mesh, pv.PolyData):
        mesh = mesh.extract_surface(algorithm="dataset_surface")
    problem = mesh_problem(mesh)
    if problem:
        raise ctx.error(problem, table="mesh", key=what)
    if "scalars" in kwargs:
        names = list(mesh.point_data) + list(mesh.cell_data)
        if kwargs["scalars"] not in names:
            raise ctx.error(f"the mesh has no array {show(kwargs['scalars'])} (it has: "
                            f"{show(', '.join(names) or 'none', 80)})", table="mesh", key="scalars")
        problem = _scalars_problem(mesh, kwargs["scalars"])
        if problem:
            raise ctx.error(problem, table="mesh", key="scalars")
    return mesh, kwargs


def _colormap(v: object) -> str:
    if not isinstance(v, str) or len(v) > 64:
        raise _Bad(f"must be the name of a colormap, got {show(v)}")
    try:
        import matplotlib

        matplotlib.colormaps[v]
    except ImportError:  # pragma: no cover - matplotlib ships with pyvista's plotting
        return v
    except KeyError:
        raise _Bad(f"not a colormap matplotlib knows: {show(v)}") from None
    return v


def _scalars_problem(mesh: Any, name: str) -> str | None:
    import numpy as np

    arr = mesh.point_data[name] if name in mesh.point_data else mesh.cell_data[name]
    arr = np.asarray(arr)
    if not (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool) or np.iscomplexobj(arr):
        return f"the array {show(name)} is not real numbers"
    if np.issubdtype(arr.dtype, np.floating) and not np.all(np.isfinite(arr)):
        return f"the array {show(name)} has non-finite values"
    return None


def mesh_problem(mesh: Any) -> str | None:
    """What makes a mesh unrenderable (None when nothing).

    Examples
    --------
    >>> import pyvista as pv
    >>> mesh_problem(pv.Sphere()) is None
    True
    >>> mesh_problem(pv.Sphere(radius=1e-30).scale(0.0))
    'the mesh is a single point (all its points are at (0, 0, 0))'
    """
    import numpy as np

    limit = LIMITS["mesh vertices"]
    if mesh.n_points > limit:
        return f"{mesh.n_points} vertices is more than the limit of {limit} mesh vertices"
    if mesh.n_points == 0 or mesh.n_cells == 0:
        return f"the mesh is empty ({mesh.n_points} points, {mesh.n_cells} cells)"
    pts = np.asarray(mesh.points)
    finite = np.isfinite(pts).all(axis=1)
    if not finite.all():
        return f"{int((~finite).sum())} of the mesh's {len(pts)} points are not finite (NaN or inf)"
    if np.abs(pts).max() > LIMITS["coordinate"]:
        return f"the mesh's points are beyond ±{LIMITS['coordinate']:g} (the limit on coordinates)"
    for where, data in (("point", mesh.point_data), ("cell", mesh.cell_data)):
        normals = data.get("Normals") if hasattr(data, "get") else None
        if normals is not None and not np.all(np.isfinite(np.asarray(normals))):
            return f"the mesh's {where} normals are not finite (NaN or inf)"
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    if not np.any(hi > lo):
        return f"the mesh is a single point (all its points are at {show(plain(lo.tolist()))})"
    if mesh.GetNumberOfPolys() + mesh.GetNumberOfStrips() == 0:
        return "the mesh has no faces to light (only points or lines)"
    if mesh.n_cells <= 2_000_000:  # a few tenths of a second at most
        areas = np.asarray(mesh.compute_cell_sizes(length=False, area=True, volume=False)["Area"])
        if not np.any(areas > 0):
            return f"every face of the mesh has zero area ({mesh.n_cells} cells): nothing to draw"
    return None


def cells_problem(mesh: Any) -> str | None:
    """What is broken in a PolyData's cells (None when nothing): sizes and point ids out of range.

    VTK trusts the cell arrays it reads; a file with a face of zero points or
    an id past the last point can crash a filter or the renderer, so meshes
    read from files are checked (in the reader's child process) first.

    Examples
    --------
    >>> import pyvista as pv
    >>> cells_problem(pv.Sphere()) is None
    True
    >>> cells_problem(pv.PolyData([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[3, 0, 1, 7]))
    "the mesh's faces refer to points that do not exist (ids up to 7, with 3 points)"
    """
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy

    n = mesh.n_points
    for kind, cells, smallest in (("vertices", mesh.GetVerts(), 1), ("lines", mesh.GetLines(), 2),
                                  ("faces", mesh.GetPolys(), 3), ("strips", mesh.GetStrips(), 3)):
        if cells is None or cells.GetNumberOfCells() == 0:
            continue
        offsets = vtk_to_numpy(cells.GetOffsetsArray())
        ids = vtk_to_numpy(cells.GetConnectivityArray())
        sizes = np.diff(offsets)
        if offsets[0] != 0 or offsets[-1] != len(ids) or np.any(sizes < 0):
            return f"the mesh's {kind} are corrupt (their offsets do not match their point ids)"
        if np.any(sizes < smallest):
            return f"the mesh has {int((sizes < smallest).sum())} {kind} with fewer than {smallest} points"
        if ids.size and (ids.min() < 0 or ids.max() >= n):
            return (f"the mesh's {kind} refer to points that do not exist (ids up to {int(ids.max())}, with "
                    f"{n} points)")
    return None


def view_problem(plotter: Any, mesh: Any) -> str | None:
    """What keeps the mesh out of the picture (None when nothing): outside the view, or below a pixel.

    Checked on the mesh's bounding box in the camera's clip space, after the
    camera is set and before rendering.
    """
    import numpy as np

    from ..transforms import vtk_to_numpy_matrix

    w, h = plotter.window_size
    cam = plotter.renderer.GetActiveCamera()
    plotter.renderer.ResetCameraClippingRange()
    m = vtk_to_numpy_matrix(cam.GetCompositeProjectionTransformMatrix(w / h, -1.0, 1.0))
    b = np.asarray(mesh.bounds, dtype=float).reshape(3, 2)
    corners = np.array([[x, y, z, 1.0] for x in b[0] for y in b[1] for z in b[2]])
    clip = corners @ m.T
    if not np.all(np.isfinite(clip)):
        return "the camera's projection of the mesh is not finite (positions too far apart for the mesh's size)"
    wc = clip[:, 3]
    if np.all(wc <= 0):
        return "the mesh is behind the camera (look from position towards the mesh with focal_point)"
    for axis, name in ((0, "left"), (0, "right"), (1, "bottom"), (1, "top")):
        sign = 1.0 if name in ("right", "top") else -1.0
        if np.all(sign * clip[:, axis] > wc):
            return f"the mesh is outside the camera's view (beyond its {name} edge): nothing would be drawn"
    front = wc > 0
    if np.all(front):
        ndc = clip[:, :2] / wc[:, None]
        extent = (ndc.max(axis=0) - ndc.min(axis=0)) * np.array([w, h]) / 2
        if extent.max() < 1.0:
            return (f"the mesh is smaller than a pixel from this camera ({extent.max():.2g} pixels): move the "
                    "camera closer, or zoom")
    return None


# --------------------------------------------------------------------------- mesh files (child process)
class _CapturedStderr:
    """Collect what C/C++ code (VTK, Mesa) writes to file descriptor 2 meanwhile."""

    text: str
    _saved: int | None
    _file: IO[bytes]

    def __enter__(self) -> Self:
        self.text = ""
        try:
            sys.stderr.flush()
            self._saved = os.dup(2)
        except (OSError, ValueError):
            self._saved = None
            return self
        self._file = tempfile.TemporaryFile()
        os.dup2(self._file.fileno(), 2)
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        if self._saved is None:
            return False
        try:
            sys.stderr.flush()
        except ValueError:
            pass
        os.dup2(self._saved, 2)
        os.close(self._saved)
        self._file.seek(0)
        self.text = self._file.read(1 << 20).decode("utf-8", "replace")
        self._file.close()
        return False


class VtkMessages:
    """Collect VTK's errors and warnings meanwhile, instead of printing or logging them.

    VTK's messages arrive three ways: the output window (pyvista's error
    catchers), Python's logging (where pyvista sends them) and VTK's logger
    printing on file descriptor 2; all three are collected. ``error`` is the
    most specific error as one line ``vtkClass: message`` (empty when there
    was none), ``warnings`` the warnings so.

    Examples
    --------
    >>> import vtk
    >>> with VtkMessages() as messages:
    ...     r = vtk.vtkPLYReader()
    ...     r.SetFileName("/nonexistent.ply")
    ...     _ = r.Update()
    >>> messages.error
    'vtkPLYReader: Could not open PLY file'
    """

    error: str
    warnings: list[str]

    def __enter__(self) -> Self:
        import pyvista as pv

        self.error, self.warnings = "", []
        self._printed = _CapturedStderr().__enter__()  # VTK's logger prints beside the output window
        self._logged = LogRecords()
        logging.getLogger().addHandler(self._logged)
        self._catcher = pv.VtkErrorCatcher(raise_errors=False, send_to_logging=False)
        self._catcher.__enter__()
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        self._catcher.__exit__(*exc)
        logging.getLogger().removeHandler(self._logged)
        self._printed.__exit__(*exc)
        errors = [_event_line(e) for e in self._catcher.error_events] + self._logged.errors
        self.warnings = [_event_line(e) for e in self._catcher.warning_events] + self._logged.warnings
        # The pipeline's "Algorithm vtkX returned failure" says less than vtkX's own message.
        specific = [m for m in errors if "returned failure for request" not in m]
        generic = [re.sub(r" for request.*", "", m) for m in errors if m not in specific]
        if errors:
            self.error = (specific or self.warnings or generic)[0]
        else:
            self.error = vtk_report(self._printed.text)
        return False


class LogRecords(logging.Handler):
    """A logging handler keeping the one-line text of errors and warnings (pyvista logs VTK's messages)."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.errors: list[str] = []
        self.warnings: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        text = one_line(re.sub(r" ?\(0x[0-9a-fA-F]+\)", "", record.getMessage()), 240)
        (self.errors if record.levelno >= logging.ERROR else self.warnings).append(text)


def _event_line(event: Any) -> str:
    text = f"{event.name}: {event.alert}" if event.name else vtk_report(event.alert) or event.alert
    return one_line(re.sub(r" ?\(0x[0-9a-fA-F]+\)", "", text), 240)


def vtk_report(text: str) -> str:
    """The one line that matters in VTK's error report(s) (empty when there is no error).

    VTK prints ``ERROR: In FILE, line N`` then ``vtkClass (0x...): message``;
    this keeps the class and the message.

    Examples
    --------
    >>> vtk_report("2024 ERROR: In vtkPLYReader.cxx, line 99\\nvtkPLYReader (0x55d0): Could not open PLY file\\n\\n")
    'vtkPLYReader: Could not open PLY file'
    >>> vtk_report("")
    ''
    """
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    for i, ln in enumerate(lines):
        if "ERROR" in ln:
            rest = lines[i + 1:i + 3] if re.search(r"ERROR: In .*, line \d+", ln) else [ln]
            for cand in rest:
                m = re.match(r"(vtk\w+) \(0x[0-9a-fA-F]+\): (.*)", cand)
                if m:
                    return f"{m.group(1)}: {m.group(2)}"
            return re.sub(r"^.*?ERROR:(?:[\w.]+:)?\s*", "", rest[0] if rest else ln)
    return ""


def _mesh_path(ctx: _Ctx, value: object) -> Path:
    """``[mesh] path`` as a path: relative to the scene file's folder (see "Mesh files" above)."""
    if not isinstance(value, str) or not value.strip():
        raise ctx.error(f"must be the name of a mesh file, got {show(value)}", table="mesh", key="path")
    if "\x00" in value or len(value) > 4096:
        raise ctx.error(f"not a file name: {show(value)}", table="mesh", key="path")
    mesh_path = Path(value).expanduser()
    return mesh_path if mesh_path.is_absolute() else ctx.path.parent / mesh_path


def _file_mesh(ctx: _Ctx, value: object) -> pv.PolyData:
    try:
        return read_mesh_file(_mesh_path(ctx, value))
    except MeshFileError as exc:
        raise ctx.error(str(exc), table="mesh", key="path") from None


_DECLARED = re.compile(rb"^(?:element vertex|POINTS)\s+(\d+)", re.MULTILINE)
#: What ``stat`` says a path is, for the file kinds that are not mesh files.
_NOT_FILES = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISCHR, "a device"),
              (stat.S_ISBLK, "a device"), (stat.S_ISSOCK, "a socket"))


def _not_a_file(mode: int) -> str | None:
    """What a file of this ``st_mode`` is when it is not a regular file ("a folder", "a device"...), else None."""
    for test, kind in _NOT_FILES:
        if test(mode):
            return kind
    return None if stat.S_ISREG(mode) else "a special file"


def declared_vertices(path: _PathLike) -> int:
    """The vertex count a PLY or legacy VTK header declares (0 when none is found in its first 4 kB).

    Only a regular file is read (a FIFO or a device swapped in meanwhile gives 0, never a wait).
    """
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return 0
        head = os.read(fd, 4096)
    finally:
        os.close(fd)
    return max((int(m.group(1)) for m in _DECLARED.finditer(head)), default=0)


def _path_shown(path: Path, limit: int = 140) -> str:
    """A path quoted on one line; a long one keeps its end (the file's name, the folders nearest it)."""
    text = _one_line(str(path))
    return f"'{text if len(text) <= limit else '…' + text[-(limit - 1):]}'"


def file_problem(path: _PathLike, what: str = "mesh file") -> str | None:
    """What keeps ``path`` from being opened as a ``what`` (None when nothing), checked without opening it.

    A missing file, a folder, a FIFO, a device or a socket (named as what it
    is), or a file that cannot be opened. Symlinks are followed: this is about
    what would be read. The one place these words are decided, for mesh files
    (:func:`mesh_file_problem`) and for the gallery's scene sources.

    Examples
    --------
    >>> file_problem("/dev/null", "scene script")
    "'/dev/null' is a device, not a scene script"
    >>> file_problem("/no/such.py", "scene script")
    "no such scene script: '/no/such.py'"
    """
    shown = _path_shown(Path(path))
    try:
        mode = os.stat(path).st_mode  # through symlinks: what would be read
    except FileNotFoundError:
        return f"no such {what}: {shown}"
    except (OSError, ValueError) as exc:
        return f"cannot read {shown}: {getattr(exc, 'strerror', None) or exc}"
    kind = _not_a_file(mode)
    if kind:
        return f"{shown} is {kind}, not a {what}"
    if not os.access(path, os.R_OK):
        return f"cannot read {shown}: permission denied"
    return None


def mesh_file_problem(path: _PathLike) -> str | None:
    """What keeps ``path`` from being read as a mesh file (None when nothing), checked without reading it.

    A missing file, a folder, a FIFO, a device or a socket, a file that cannot
    be opened, a name pyvista has no reader for, and a PLY or legacy VTK
    header declaring more vertices than the limit.

    Examples
    --------
    >>> mesh_file_problem("/dev/zero")
    "'/dev/zero' is a device, not a mesh file"
    >>> import tempfile
    >>> mesh_file_problem(tempfile.gettempdir())  # doctest: +ELLIPSIS
    "'...' is a folder, not a mesh file"
    """
    path = Path(path)
    shown = _path_shown(path)
    problem = file_problem(path, "mesh file")
    if problem:
        return problem
    import pyvista as pv

    ext = "".join(path.suffixes[-2:]).lower() if path.suffixes else ""
    known = set(pv.core.utilities.reader.CLASS_READERS)
    if not any(ext.endswith(k) for k in known):
        return (f"pyvista has no reader for {show(path.suffix or path.name, 20)} files "
                f"(known: {show(', '.join(sorted(known)), 100)})")
    if path.suffix.lower() in (".ply", ".vtk"):
        try:
            n = declared_vertices(path)
        except OSError as exc:
            return f"cannot read {shown}: {exc.strerror or exc}"
        if n > LIMITS["mesh vertices"]:
            return (f"{show(path.name, 60)} declares {n} vertices, more than the limit of "
                    f"{LIMITS['mesh vertices']} mesh vertices")
    return None


class MeshFileError(Exception):
    """A mesh file that could not be read (the reason in one line)."""


def read_mesh_file(path: _PathLike, *, timeout: float | None = None) -> pv.PolyData:
    """Read a mesh file with pyvista in a child process; the mesh, or MeshFileError.

    This is the one guarded reader of mesh files (``lightmodel render``'s
    ``[mesh] path``, the gallery's and the explorer's mesh files). First,
    without reading, :func:`mesh_file_problem`: a missing file, a folder, a
    FIFO, a device, a name no reader takes, a header declaring more vertices
    than the limit are refused by name. Then a child reads the file, turns a
    multi-block dataset into its surface, checks it (:func:`cells_problem`,
    :func:`mesh_problem`), and hands the result back through a VTK XML file.
    A reader that crashes (a signal: a truncated PLY, say), loops past
    ``timeout`` seconds, runs out of its memory limit, raises or prints VTK's
    error report becomes one :class:`MeshFileError` line ``cannot read
    'NAME': problem``; nothing the reader prints reaches this process's
    stderr, and the child dies with this process.

    Where ``os.fork`` is missing (Windows) the file is read in-process.

    Parameters
    ----------
    path : str or os.PathLike
        The mesh file.
    timeout : float, optional
        Seconds the reader may take (default: ``LIMITS["mesh file seconds"]``).

    Returns
    -------
    pyvista.PolyData

    Raises
    ------
    MeshFileError
        One line, naming the file and the problem.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "bad.stl"
    >>> _ = p.write_bytes(b"garbage")
    >>> try:
    ...     read_mesh_file(p)
    ... except MeshFileError as e:
    ...     print(e)
    cannot read 'bad.stl': STLReader error reading file. Premature EOF while reading header.
    """
    path = Path(path)
    problem = mesh_file_problem(path)
    if problem:
        raise MeshFileError(problem)
    try:
        return _read_in_child(path, LIMITS["mesh file seconds"] if timeout is None else timeout)
    except MeshFileError as exc:
        raise MeshFileError(f"cannot read {show(path.name, 60)}: {exc}") from None


def _read_in_child(path: Path, timeout: float) -> pv.PolyData:
    import pyvista as pv

    if not hasattr(os, "fork"):  # pragma: no cover - Windows
        return read_and_reduce(path)
    with tempfile.TemporaryDirectory(prefix="lightmodel-mesh-") as tmp:
        result = Path(tmp) / "mesh.vtp"
        err = Path(tmp) / "error.txt"
        done_r, done_w = os.pipe()  # closed by the child's exit, however it ends: wakes the parent at once
        with warnings.catch_warnings():  # numpy's threads make Python warn about fork; the child only reads
            warnings.filterwarnings("ignore", r".*multi-threaded.*fork", DeprecationWarning)
            pid = os.fork()
        if pid == 0:  # pragma: no cover - the child, measured by the parent's tests
            code = 1
            try:
                os.close(done_r)
                faulthandler.disable()  # a crash here is diagnosed by the parent, not dumped on its terminal
                _limit_memory()
                fd = os.open(os.path.join(tmp, "stderr.txt"), os.O_WRONLY | os.O_CREAT, 0o600)
                os.dup2(fd, 2)
                os.dup2(fd, 1)
                try:
                    with VtkMessages() as messages:
                        mesh = read_and_reduce(path)
                    if messages.error:
                        raise MeshFileError(messages.error)
                    problem = cells_problem(mesh) or mesh_problem(mesh)  # here: a bad mesh may crash VTK
                    if problem:
                        raise MeshFileError(problem)
                    _write_raw(mesh, result)
                    code = 0
                except BaseException as exc:  # noqa: BLE001 - the child reports every failure as one line
                    err.write_text(str(exc) if isinstance(exc, MeshFileError) else f"{type(exc).__name__}: {exc}")
            finally:
                os._exit(code)
        os.close(done_w)
        try:
            status = _wait(pid, timeout, done_r)
        finally:
            os.close(done_r)
        printed = (Path(tmp) / "stderr.txt").read_text("utf-8", "replace") if (Path(tmp) / "stderr.txt").exists() \
            else ""
        report = vtk_report(printed)
        if status == "timeout":
            raise MeshFileError(f"the reader ran past the limit of {timeout:g} s for reading a mesh file")
        if os.WIFSIGNALED(status):
            import signal

            sig = os.WTERMSIG(status)
            name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
            raise MeshFileError(f"the reader crashed ({name}){': ' + report if report else ''}")
        if os.WEXITSTATUS(status) != 0 or not result.exists():
            msg = err.read_text("utf-8", "replace") if err.exists() else "the reader failed"
            raise MeshFileError(report or _one_line(msg))
        if report:
            raise MeshFileError(report)
        return pv.read(str(result))


def _limit_memory() -> None:  # pragma: no cover - in the reader's child
    """Cap the child's address space, so a header declaring billions of elements fails fast,
    and have it killed if its parent dies (no orphan left reading)."""
    try:
        import ctypes

        ctypes.CDLL(None).prctl(1, 9)  # PR_SET_PDEATHSIG, SIGKILL (Linux)
    except (OSError, AttributeError):
        pass
    try:
        import resource

        with open("/proc/self/statm") as f:
            size = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
        limit = size + LIMITS["mesh file memory"]
        resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))
    except (ImportError, OSError, ValueError):
        pass


def _write_raw(mesh: Any, path: Path) -> None:  # pragma: no cover - in the reader's child
    """Write a PolyData as VTK XML with raw appended data: no compression, no base64 (the fastest to hand back)."""
    import vtk

    w = vtk.vtkXMLPolyDataWriter()
    w.SetFileName(str(path))
    w.SetInputData(mesh)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.SetCompressorTypeToNone()
    if not w.Write():
        raise MeshFileError("could not hand the mesh back from the reader's process")


def _wait(pid: int, timeout: float, done: int) -> int | Literal["timeout"]:
    """The child's exit status, or "timeout" (the child killed) after ``timeout`` seconds."""
    import select
    import signal

    ready, _, _ = select.select([done], [], [], timeout)
    if not ready:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        return "timeout"
    return os.waitpid(pid, 0)[1]


def read_and_reduce(path: Path) -> pv.PolyData:
    import pyvista as pv

    try:
        mesh = pv.read(str(path))
    except Exception as exc:  # noqa: BLE001 - readers raise anything; it becomes the one line
        raise MeshFileError(_one_line(f"{type(exc).__name__}: {exc}")) from None
    if isinstance(mesh, pv.MultiBlock):
        if mesh.n_blocks == 0:
            raise MeshFileError("the file holds no datasets")
        mesh = mesh.combine()
    if not isinstance(mesh, pv.DataSet):
        raise MeshFileError(f"the file holds a {type(mesh).__name__}, not a mesh")
    if not isinstance(mesh, pv.PolyData):
        mesh = mesh.extract_surface(algorithm="dataset_surface")
    return mesh


# --------------------------------------------------------------------------- rendering
def render_scene(scene: dict[str, Any], output: _PathLike, *, off_screen: bool = True,
                 notes: list[str] | None = None) -> NDArray[np.uint8]:
    """Render a loaded scene (see :func:`load_scene`) to a PNG file.

    Parameters
    ----------
    scene : dict
        As :func:`load_scene` returns it.
    output : str or pathlib.Path
        The PNG file to write.
    off_screen : bool, optional
        Render without a window (default).
    notes : list of str, optional
        Where given, one-line notes on the image are appended to it (today:
        :func:`single_colour_note`); nothing is printed or warned either way.

    Returns
    -------
    numpy.ndarray
        The image, (height, width, 3) uint8.

    Raises
    ------
    SceneError
        Where the effective camera (defaults included) looks along view_up.
    lightmodel.glcheck.NoOpenGL
        Where no working OpenGL context can be made (found out before the
        first window, instead of VTK's crash).
    """
    from ..glcheck import require_opengl

    require_opengl()
    import pyvista as pv

    import lightmodel as lm

    pl = pv.Plotter(off_screen=off_screen, window_size=list(scene["window_size"]))
    try:
        pl.set_background(scene["background"])
        actor = pl.add_mesh(scene["mesh"], **scene["mesh_kwargs"])
        apply_kwargs = scene.get("apply") or {k: scene[k] for k in ("shading", "backend", "color_space", "tolerance")
                                              if scene.get(k) is not None}
        path = scene.get("path", "scene")
        from ..backends import BackendUnavailable

        try:
            lm.apply(actor, material=scene["material"], lights=scene["lights"], **apply_kwargs)
        except (TypeError, ValueError, BackendUnavailable) as exc:  # lm.apply refuses, before rendering
            msg = str(exc)
            if isinstance(exc, BackendUnavailable):
                msg = f"the {apply_kwargs.get('backend', 'shader')} backend cannot draw this scene: {msg}"
            key = "backend" if isinstance(exc, BackendUnavailable) and "backend" in apply_kwargs else \
                next((k for k in apply_kwargs if k in msg), None)
            raise SceneError(path, msg, key=key, line=_find_line(scene.get("text", ""), None, key)
                             if key else None) from None
        _set_camera(pl, scene["camera"], path)
        problem = view_problem(pl, scene["mesh"])
        if problem:
            raise SceneError(path, problem, table="camera")
        img = pl.screenshot(return_img=True)
        drawn = drawn_mask(pl)
        if not drawn.any():
            raise SceneError(path, "nothing of the mesh is in the camera's view (it is around the camera, or "
                                   "nearer than the near clipping plane): look at the mesh from outside it",
                             table="camera")
        from PIL import Image

        Image.fromarray(img).save(str(output))
        if notes is not None:
            note = single_colour_note(img, drawn, scene.get("lights"))
            if note:
                notes.append(note)
        return img
    finally:
        pl.close()


def drawn_mask(plotter: Any) -> NDArray[np.bool_]:
    """Where the last render drew a fragment: (height, width) booleans, top row first, as a screenshot.

    A mesh lit to the background's colour still counts: this reads depth, not colour.
    """
    import numpy as np
    import vtk
    from vtkmodules.util.numpy_support import vtk_to_numpy

    win = plotter.render_window
    w, h = win.GetSize()
    z = vtk.vtkFloatArray()
    win.GetZbufferData(0, 0, w - 1, h - 1, z)  # raw depth: exactly 1 where nothing was drawn
    return np.asarray(vtk_to_numpy(z) < 1.0).reshape(h, w)[::-1]


def _set_camera(pl: Any, cam: dict[str, Any], path: _PathLike) -> None:
    try:
        place_camera(pl, cam)  # the one placement, shared with explore and the gallery
    except ValueError as exc:
        raise SceneError(path, str(exc), table="camera") from None
