"""A scene file read and checked, table by table and key by key, before anything is rendered.

Defines
-------
load_scene
    Read and check a scene file: the mesh (an example or a mesh file), the
    material, the lights, the camera and the keywords of
    :func:`lightmodel.apply`, or a :class:`~lightmodel.scenefile.errors.SceneError`
    naming the file, the line, the ``[table] key`` and the problem.
bundled_scenes, example_scene, examples_help
    The scene files shipped with lightmodel, and ``--example NAME``.
find_line
    The line of a ``[table] key`` in a scene file's text (best effort).

How: the file is read without blocking (a FIFO or a device is refused),
within the size limit, as UTF-8, and parsed by :mod:`tomllib`; then each
table's keys are checked against what it takes, each value by the checks
of :mod:`~lightmodel.scenefile.values` (a private ``_Ctx`` attaches the
file, the line and the key to their problem), and the material and lights
are built by calling their classes with the checked values, so an error they
raise names the key too. The format itself is described in
:mod:`lightmodel.scenefile`. Loading stops at a checked scene: drawing it is
:mod:`~lightmodel.scenefile.render`'s job.
"""

from __future__ import annotations

import importlib
import inspect
import os
import re
from collections.abc import Callable, Collection
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from ..camera import camera_problem
from ..inputs import show
from ..options import BACKENDS, COLOR_SPACES, SHADINGS, SPECULAR_MODELS
from .errors import AnyPath, BadValue, SceneError
from .meshes import EXAMPLES, example_options, mesh_problem, scalars_problem
from .meshfiles import MeshFileError, not_a_file, read_mesh_file
from .values import (
    LIMITS,
    check_boolean,
    check_choice,
    check_colormap,
    check_colour,
    check_number,
    check_vector,
    check_window_size,
    is_number,
    type_name,
)
from .vtklog import VtkMessages

if TYPE_CHECKING:
    import pyvista as pv

    from ..scene import Light, Material

__all__ = ["load_scene", "bundled_scenes", "example_scene", "examples_help", "find_line"]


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


# --------------------------------------------------------------------------- locating keys
_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]*?)\s*\]\]?")


def _bare(key: str) -> str:
    key = key.strip()
    if len(key) >= 2 and key[0] == key[-1] and key[0] in "\"'":
        return key[1:-1]
    return key


def find_line(text: str, table: str | None, key: str | None, index: int | None = None) -> int | None:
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


class _Ctx:
    """The file being read: raises SceneErrors with the file, line, table and key."""

    def __init__(self, path: Path, text: str) -> None:
        self.path, self.text = path, text

    def error(self, problem: str, *, table: str | None = None, key: str | None = None, index: int | None = None,
              label: str | None = None, line: int | None = None) -> SceneError:
        if line is None:
            line = find_line(self.text, table, key, index)
        return SceneError(self.path, problem, table=label or table, key=key, line=line)

    def check(self, fn: Callable[..., _T], value: object, *args: Any, table: str | None = None, key: str | None = None,
              index: int | None = None, label: str | None = None, **kwargs: Any) -> _T:
        try:
            return fn(value, *args, **kwargs)
        except BadValue as exc:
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
            raise self.error(f"must be a table ([{key}]), got {show(value)} ({type_name(value)})", key=key)
        return value


# --------------------------------------------------------------------------- reading the file
def _read_text(path: Path) -> str:
    try:  # without blocking: a FIFO named as the scene file is refused, not waited on
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
        try:
            kind = not_a_file(os.fstat(fd).st_mode)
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
def load_scene(path: AnyPath) -> dict[str, Any]:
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
    line 2: [material] difuse: unknown key (valid: ambient, diffuse, shininess, specular, specular_model)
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
        out[key] = ctx.check(check_choice, doc[key], options, key=key) if key in doc else None
    out["tolerance"] = (ctx.check(check_number, doc["tolerance"], lo=0.0, hi=_TOLERANCE_MAX, key="tolerance")
                        if "tolerance" in doc else None)
    out["apply"] = {k: out[k] for k in ("shading", "backend", "color_space", "tolerance") if out[k] is not None}
    out["window_size"] = ctx.check(check_window_size, doc.get("window_size", [640, 480]), key="window_size")
    out["background"] = ctx.check(check_colour, doc.get("background", "white"), as_triple=True, key="background")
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
    ['airplane_lightkit', 'hemisphere_blinn', 'sphere_point', 'torus_spot']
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
    if not (is_number(v) or isinstance(v, (str, bool))):
        raise BadValue(f"must be a number or a string, got {show(v)} ({type_name(v)})")
    if is_number(v):
        check_number(v)
    return v


_KINDS: dict[str, Callable[[Any], object]] = {
    "ambient": check_colour, "diffuse": check_colour, "specular": check_colour,
    "shininess": lambda v: check_number(v, lo=0.0, hi=1e6),
    "specular_model": lambda v: check_choice(v, SPECULAR_MODELS),
    "intensity": lambda v: check_number(v, lo=0.0, hi=1e6),
    "temperature": lambda v: check_number(v, what="a temperature in kelvin"),
    "position": check_vector, "direction": lambda v: check_vector(v, nonzero=True),
    "attenuation": lambda v: check_vector(v, limit=1e12),
    "cone_angle": lambda v: check_number(v, lo=0.0, what="an angle in degrees"),
    "exponent": lambda v: check_number(v, lo=0.0, hi=1e6),
    "frame": lambda v: check_choice(v, ("world", "camera")),
    "sky": check_colour, "ground": check_colour, "up": lambda v: check_vector(v, nonzero=True),
}


def _light_classes() -> dict[str, type[Light]]:
    import lightmodel as lm

    return {"ambient": lm.AmbientLight, "point": lm.PointLight, "directional": lm.DirectionalLight,
            "spot": lm.SpotLight, "hemisphere": lm.HemisphereLight}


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
            camera[key] = ctx.check(check_vector, cam[key], table="camera", key=key)
    if "view_up" in cam:
        camera["view_up"] = ctx.check(check_vector, cam["view_up"], nonzero=True, table="camera", key="view_up")
    if "view_angle" in cam:
        lo, hi = _VIEW_ANGLE
        camera["view_angle"] = ctx.check(check_number, cam["view_angle"], lo=lo, hi=hi, what="an angle in degrees",
                                         table="camera", key="view_angle")
    if "zoom" in cam:
        lo, hi = _ZOOM
        camera["zoom"] = ctx.check(check_number, cam["zoom"], lo=lo, hi=hi, table="camera", key="zoom")
    if "parallel_projection" in cam:
        camera["parallel_projection"] = ctx.check(check_boolean, cam["parallel_projection"], table="camera",
                                                  key="parallel_projection")
    if "position" in camera and "focal_point" in camera:
        problem = camera_problem(camera["position"], camera["focal_point"], camera.get("view_up"))
        if problem:
            key = "view_up" if "view_up" in problem else "position"
            raise ctx.error(problem, table="camera", key=key)
    return camera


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
            kwargs[key] = ctx.check(check_colour, v, as_triple=True, table="mesh", key=key)
        elif key in ("smooth_shading", "show_edges"):
            kwargs[key] = ctx.check(check_boolean, v, table="mesh", key=key)
        elif key == "opacity":
            # below 1/255 an 8-bit image shows nothing of the mesh
            kwargs[key] = ctx.check(check_number, v, lo=1 / 255, hi=1.0, what="an opacity (visible in 8 bits)",
                                    table="mesh", key=key)
        elif key == "cmap":
            kwargs[key] = ctx.check(check_colormap, v, table="mesh", key=key)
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
        problem = scalars_problem(mesh, kwargs["scalars"])
        if problem:
            raise ctx.error(problem, table="mesh", key="scalars")
    return mesh, kwargs


def _mesh_path(ctx: _Ctx, value: object) -> Path:
    """``[mesh] path`` as a path, relative to the scene file's folder (:mod:`lightmodel.scenefile`: Mesh files)."""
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
