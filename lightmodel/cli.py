"""The ``lightmodel`` command line.

Usage::

    lightmodel render scene.toml -o out.png [--window-size W H] [--backend B] [--shading S]
    lightmodel gallery [...]        # lightmodel.tools.gallery.main
    lightmodel bench [...]          # lightmodel.tools.bench.main
    lightmodel --help

A scene file (TOML)
-------------------
Top-level keys come first, then tables::

    shading = "phong"            # phong | gouraud | flat
    backend = "auto"             # auto | shader | numpy
    window_size = [640, 480]
    background = "white"         # any pyvista colour

    [mesh]
    example = "sphere"           # a built-in that needs no download (see EXAMPLES)
    # path = "bunny.ply"         # or a mesh file, relative to the scene file
    # options = { theta_resolution = 60 }   # keywords for the example's function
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
    position = [3, 3, 3]
    focal_point = [0, 0, 0]
    view_up = [0, 0, 1]
    view_angle = 30
    parallel_projection = false
    zoom = 1.0

Errors (a TOML syntax error, an unknown key, an invalid value, a missing mesh
file) print one line ``lightmodel: FILE: line N: [table] key: problem`` and
exit with status 2; no traceback.
"""

from __future__ import annotations

import argparse
import inspect
import os
import sys
from pathlib import Path

__all__ = ["main", "SceneError", "load_scene", "render_scene", "EXAMPLES"]

#: Built-in meshes: pyvista geometric sources and the examples shipped inside pyvista.
EXAMPLES = {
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

_TOP_KEYS = {"shading", "backend", "window_size", "background", "mesh", "material", "lights", "camera"}
_MESH_KEYS = {"example", "path", "options", "color", "smooth_shading", "scalars", "cmap", "show_edges", "opacity"}
_CAMERA_KEYS = {"position", "focal_point", "view_up", "view_angle", "parallel_projection", "zoom"}
_SHADINGS = ("phong", "gouraud", "flat")
_BACKENDS = ("auto", "shader", "numpy")


class SceneError(Exception):
    """A problem in a scene file: printed as one line, exit status 2."""

    def __init__(self, path, problem, *, table=None, key=None, line=None):
        self.path, self.problem, self.table, self.key, self.line = path, problem, table, key, line
        super().__init__(str(self))

    def __str__(self):
        parts = [str(self.path)]
        if self.line is not None:
            parts.append(f"line {self.line}")
        where = ""
        if self.table:
            where = f"[{self.table}]"
        if self.key:
            where = f"{where} {self.key}" if where else self.key
        if where:
            parts.append(where)
        parts.append(" ".join(str(self.problem).split()))  # always one line
        return ": ".join(parts)


# --------------------------------------------------------------------------- locating keys
def _find_line(text: str, table: str | None, key: str | None, index: int | None = None) -> int | None:
    """Line number (1-based) of ``key`` in ``[table]`` (the index-th ``[[table]]``), best effort."""
    current, count = None, -1
    header_line = None
    for no, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if line.startswith("[["):
            current = line.strip("[] ").strip()
            if current == table:
                count += 1
                if index is None or count == index:
                    header_line = no
            continue
        if line.startswith("["):
            current = line.strip("[] ").strip()
            if current == table and index is None:
                header_line = no
            continue
        in_table = current == table and (index is None or count == index)
        if key and in_table and line.split("=", 1)[0].strip().strip('"') == key and "=" in line:
            return no
    return header_line if table else None


# --------------------------------------------------------------------------- loading
def _check_keys(path, text, table, values: dict, allowed, index=None):
    for key in values:
        if key not in allowed:
            raise SceneError(
                path,
                f"unknown key (valid: {', '.join(sorted(allowed))})",
                table=table,
                key=key,
                line=_find_line(text, table, key, index),
            )


def _build(path, text, table, cls, values: dict, index=None, label=None):
    """``cls(**values)``, turning its errors into a SceneError naming the key."""
    params = inspect.signature(cls.__init__).parameters
    allowed = {p for p in params if p != "self" and params[p].kind in (params[p].POSITIONAL_OR_KEYWORD, params[p].KEYWORD_ONLY)}
    _check_keys(path, text, table, values, allowed, index)
    missing = [
        p
        for p, spec in params.items()
        if p != "self" and spec.default is inspect.Parameter.empty and p not in values and spec.kind != spec.VAR_KEYWORD
    ]
    if missing:
        raise SceneError(path, f"missing key {missing[0]!r}", table=label or table, line=_find_line(text, table, None, index))
    try:
        return cls(**values)
    except (TypeError, ValueError) as exc:
        msg = str(exc)
        key = next((k for k in values if msg.startswith(k) or f"{k}=" in msg or f" {k} " in f" {msg} "), None)
        raise SceneError(path, msg, table=label or table, key=key, line=_find_line(text, table, key, index)) from None


def _light_classes():
    import lightmodel as lm
    from . import scene

    classes = {
        "ambient": lm.AmbientLight,
        "point": lm.PointLight,
        "directional": lm.DirectionalLight,
    }
    if hasattr(scene, "SpotLight"):
        classes["spot"] = scene.SpotLight
    return classes


def _parse_light(path, text, i, values):
    values = dict(values)
    label = f"lights #{i + 1}"
    kind = values.pop("type", None)
    classes = _light_classes()
    kinds = sorted([*classes, "headlight"])
    if kind is None:
        raise SceneError(path, f"missing key 'type' (one of {', '.join(kinds)})", table=label, line=_find_line(text, "lights", None, i))
    if kind == "headlight":
        import lightmodel as lm

        _check_keys(path, text, "lights", values, {"ambient", "diffuse", "specular", "intensity", "temperature"}, i)
        values.setdefault("frame", "camera")
        return _build(path, text, "lights", lm.DirectionalLight, {"direction": (0, 0, -1), **values}, i, label)
    if kind not in classes:
        raise SceneError(
            path, f"unknown light type {kind!r} (valid: {', '.join(kinds)})", table=label, key="type",
            line=_find_line(text, "lights", "type", i),
        )
    return _build(path, text, "lights", classes[kind], values, i, label)


def _vec(path, text, table, key, value, n=3, kind=float):
    ok = isinstance(value, list) and len(value) == n and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    if not ok:
        raise SceneError(path, f"must be a list of {n} numbers, got {value!r}", table=table, key=key, line=_find_line(text, table, key))
    return tuple(kind(v) for v in value)


def load_scene(path) -> dict:
    """Read and check a scene file.

    Returns
    -------
    dict
        ``mesh`` (a pyvista dataset), ``mesh_kwargs`` (add_mesh keywords),
        ``material`` (Material or None), ``lights`` (tuple or None),
        ``camera`` (dict), ``shading``, ``backend``, ``window_size``,
        ``background``.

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
    import tomllib

    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SceneError(path, f"cannot read the scene file: {exc.strerror or exc}") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = str(exc)
        line = None
        if "(at line " in msg:
            try:
                line = int(msg.split("(at line ", 1)[1].split(",", 1)[0])
            except ValueError:
                line = None
            msg = msg.split(" (at line ", 1)[0]
        elif "(at end of document)" in msg:
            line = max(1, len(text.splitlines()))
            msg = msg.replace(" (at end of document)", " at the end of the file")
        raise SceneError(path, f"TOML syntax error: {msg}", line=line) from None

    _check_keys(path, text, None, doc, _TOP_KEYS)
    out: dict = {}
    for key, valid in (("shading", _SHADINGS), ("backend", _BACKENDS)):
        value = doc.get(key, valid[0])
        if value not in valid:
            raise SceneError(path, f"must be one of {', '.join(valid)}, got {value!r}", key=key, line=_top_line(text, key))
        out[key] = value
    ws = doc.get("window_size", [640, 480])
    if not (isinstance(ws, list) and len(ws) == 2 and all(isinstance(v, int) and not isinstance(v, bool) and 0 < v <= 16384 for v in ws)):
        raise SceneError(path, f"must be two positive integers [width, height], got {ws!r}", key="window_size", line=_top_line(text, "window_size"))
    out["window_size"] = tuple(ws)
    bg = doc.get("background", "white")
    try:
        import pyvista as pv

        pv.Color(bg)
    except (ValueError, TypeError):
        raise SceneError(path, f"not a colour pyvista knows: {bg!r}", key="background",
                         line=_top_line(text, "background")) from None
    out["background"] = bg

    for table in ("mesh", "material", "camera"):
        if table in doc and not isinstance(doc[table], dict):
            raise SceneError(path, "must be a table", key=table, line=_top_line(text, table))
    out["mesh"], out["mesh_kwargs"] = _load_mesh(path, text, doc.get("mesh", {"example": "sphere"}))

    import lightmodel as lm

    out["material"] = _build(path, text, "material", lm.Material, doc["material"]) if "material" in doc else None

    lights = doc.get("lights")
    if lights is None:
        out["lights"] = None
    else:
        if not isinstance(lights, list) or not all(isinstance(x, dict) for x in lights):
            raise SceneError(path, "must be an array of tables ([[lights]])", key="lights", line=_top_line(text, "lights"))
        out["lights"] = tuple(_parse_light(path, text, i, v) for i, v in enumerate(lights))

    cam = doc.get("camera", {})
    _check_keys(path, text, "camera", cam, _CAMERA_KEYS)
    camera = {}
    for key in ("position", "focal_point", "view_up"):
        if key in cam:
            camera[key] = _vec(path, text, "camera", key, cam[key])
    for key in ("view_angle", "zoom"):
        if key in cam:
            v = cam[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 < v < (180 if key == "view_angle" else 1e6)):
                raise SceneError(path, f"must be a positive number{' below 180' if key == 'view_angle' else ''}, got {v!r}", table="camera", key=key, line=_find_line(text, "camera", key))
            camera[key] = float(v)
    if "parallel_projection" in cam:
        if not isinstance(cam["parallel_projection"], bool):
            raise SceneError(path, f"must be true or false, got {cam['parallel_projection']!r}", table="camera", key="parallel_projection", line=_find_line(text, "camera", "parallel_projection"))
        camera["parallel_projection"] = cam["parallel_projection"]
    out["camera"] = camera
    return out


def _top_line(text: str, key: str) -> int | None:
    for no, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if line.startswith("["):
            if line.strip("[] ").strip() == key:
                return no
            continue
        if "=" in line and line.split("=", 1)[0].strip() == key:
            return no
    return None


def _load_mesh(path, text, table):
    import importlib

    import pyvista as pv

    _check_keys(path, text, "mesh", table, _MESH_KEYS)
    kwargs = {k: table[k] for k in ("color", "smooth_shading", "scalars", "cmap", "show_edges", "opacity") if k in table}
    options = table.get("options", {})
    if not isinstance(options, dict):
        raise SceneError(path, "must be a table of keywords", table="mesh", key="options", line=_find_line(text, "mesh", "options"))
    if ("example" in table) == ("path" in table):
        raise SceneError(path, "give exactly one of 'example' and 'path'", table="mesh", line=_find_line(text, "mesh", None))
    if "path" in table:
        mesh_path = Path(table["path"])
        if not mesh_path.is_absolute():
            mesh_path = path.parent / mesh_path
        if not mesh_path.is_file():
            raise SceneError(path, f"no such mesh file: {mesh_path}", table="mesh", key="path", line=_find_line(text, "mesh", "path"))
        try:
            mesh = pv.read(mesh_path, **options)
        except Exception as exc:  # noqa: BLE001 - any reader failure is reported as one line
            raise SceneError(path, f"cannot read {mesh_path}: {exc}", table="mesh", key="path", line=_find_line(text, "mesh", "path")) from None
    else:
        name = table["example"]
        if name not in EXAMPLES:
            raise SceneError(path, f"unknown example {name!r} (valid: {', '.join(sorted(EXAMPLES))})", table="mesh", key="example", line=_find_line(text, "mesh", "example"))
        module, func = EXAMPLES[name]
        try:
            mesh = getattr(importlib.import_module(module), func)(**options)
        except (TypeError, ValueError) as exc:
            raise SceneError(path, f"bad options for {name}: {exc}", table="mesh", key="options", line=_find_line(text, "mesh", "options")) from None
    if isinstance(mesh, pv.MultiBlock):
        mesh = mesh.combine().extract_surface(algorithm="dataset_surface")
    return mesh, kwargs


# --------------------------------------------------------------------------- rendering
def render_scene(scene: dict, output, *, off_screen: bool = True):
    """Render a loaded scene (see :func:`load_scene`) to a PNG file.

    Returns
    -------
    numpy.ndarray
        The image, (height, width, 3) uint8.
    """
    import pyvista as pv

    import lightmodel as lm

    pl = pv.Plotter(off_screen=off_screen, window_size=list(scene["window_size"]))
    try:
        pl.set_background(scene["background"])
        actor = pl.add_mesh(scene["mesh"], **scene["mesh_kwargs"])
        lm.apply(actor, material=scene["material"], lights=scene["lights"], shading=scene["shading"], backend=scene["backend"])
        cam = scene["camera"]
        camera = pl.camera
        if "parallel_projection" in cam:
            camera.parallel_projection = cam["parallel_projection"]
        if "position" in cam or "focal_point" in cam:
            if "position" in cam:
                camera.position = cam["position"]
            if "focal_point" in cam:
                camera.focal_point = cam["focal_point"]
            if "view_up" in cam:
                camera.up = cam["view_up"]
            pl.reset_camera_clipping_range()
        else:
            if "view_up" in cam:
                camera.up = cam["view_up"]
            pl.reset_camera()
        if "view_angle" in cam:
            camera.view_angle = cam["view_angle"]
        if "zoom" in cam:
            camera.zoom(cam["zoom"])
        return pl.screenshot(str(output), return_img=True)
    finally:
        pl.close()


# --------------------------------------------------------------------------- entry point
def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="lightmodel",
        description="The classic ambient/diffuse/specular lighting model on VTK/PyVista meshes.",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    r = sub.add_parser("render", help="render a scene file (TOML) to a PNG image", description=__doc__.split("A scene file")[0].strip(),
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("scene", help="the scene file (.toml)")
    r.add_argument("-o", "--output", required=True, help="the PNG file to write")
    r.add_argument("--window-size", nargs=2, type=int, metavar=("W", "H"), help="override window_size")
    r.add_argument("--backend", choices=_BACKENDS, help="override backend")
    r.add_argument("--shading", choices=_SHADINGS, help="override shading")
    sub.add_parser("gallery", help="build the gallery (lightmodel.tools.gallery)", add_help=False)
    sub.add_parser("bench", help="run the benchmarks (lightmodel.tools.bench)", add_help=False)
    return p


def _render(args) -> int:
    scene = load_scene(args.scene)
    if args.window_size:
        if min(args.window_size) <= 0:
            raise SceneError(args.scene, "--window-size must be positive")
        scene["window_size"] = tuple(args.window_size)
    if args.backend:
        scene["backend"] = args.backend
    if args.shading:
        scene["shading"] = args.shading
    out = Path(args.output)
    if out.parent and not out.parent.exists():
        raise SceneError(args.scene, f"the output folder {out.parent} does not exist")
    render_scene(scene, out)
    return 0


def main(argv=None) -> int:
    """Run the command line; returns the exit status (also for ``sys.exit``).

    Examples
    --------
    >>> main(["--help"])  # doctest: +ELLIPSIS
    usage: lightmodel ...
    0
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        # No X server: render offscreen through EGL instead of failing on X.
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    if argv and argv[0] in ("gallery", "bench"):
        import importlib

        module = importlib.import_module(f"lightmodel.tools.{argv[0]}")
        return int(module.main(argv[1:]) or 0)
    import warnings

    def one_line_warning(message, category, filename, lineno, file=None, line=None):
        print(f"lightmodel: warning: {' '.join(str(message).split())}", file=sys.stderr)

    previous, warnings.showwarning = warnings.showwarning, one_line_warning
    try:
        return _main(argv)
    finally:
        warnings.showwarning = previous


def _main(argv) -> int:
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return _render(args)
    except SceneError as exc:
        print(f"lightmodel: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # pragma: no cover
        return 130
    except Exception as exc:  # noqa: BLE001 - one line, no traceback, as promised
        print(f"lightmodel: {args.scene}: rendering failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
