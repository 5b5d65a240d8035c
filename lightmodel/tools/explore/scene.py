"""The explorer's scene: what ``lightmodel explore`` shows and what "Save scene" writes.

Defines
-------
ExploreScene
    Mesh source, add_mesh keywords, material, lights, the :func:`lightmodel.apply`
    keywords, window size, background and camera: everything a scene file
    (the ``lightmodel render`` format) says, held explicitly.
scene_from_argument
    An :class:`ExploreScene` from a scene file, a mesh file or an example name,
    with the errors ``lightmodel render`` reports.
light_to_table, scene_to_toml
    Scene-file text: every value written exactly (``repr`` of each float), so
    ``lightmodel render`` draws what the explorer drew.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
from pathlib import Path
from tomllib import loads as _toml_loads
from typing import Any

import lightmodel as lm
from lightmodel.options import Backend, ColorSpace, Shading
from lightmodel.scenefile import EXAMPLES, MeshFileError, SceneError, bundled_scenes, load_scene, read_mesh_file

__all__ = ["ExploreScene", "scene_from_argument", "light_to_table", "scene_to_toml", "APPLY_DEFAULTS"]

#: lm.apply's defaults (shading, backend, tolerance, color_space): the explorer starts from them.
APPLY_DEFAULTS: dict[str, Any] = {name: p.default for name, p in inspect.signature(lm.apply).parameters.items()
                                  if p.default is not inspect.Parameter.empty}

_LIGHT_TYPES = {"ambient": lm.AmbientLight, "point": lm.PointLight, "directional": lm.DirectionalLight,
                "spot": lm.SpotLight, "hemisphere": lm.HemisphereLight}


@dataclasses.dataclass
class ExploreScene:
    """Everything the explorer shows, explicitly (no value left to pyvista's defaults).

    ``material`` and ``lights`` None mean "from the actor's property / pyvista's
    light kit"; the explorer resolves them once it has built the actor.
    """

    mesh_source: dict[str, Any]
    mesh_kwargs: dict[str, Any] = dataclasses.field(default_factory=dict)
    material: lm.Material | None = None
    lights: tuple[lm.Light, ...] | None = None
    shading: Shading = APPLY_DEFAULTS["shading"]
    backend: Backend = APPLY_DEFAULTS["backend"]
    tolerance: float = APPLY_DEFAULTS["tolerance"]
    color_space: ColorSpace = APPLY_DEFAULTS["color_space"]
    window_size: tuple[int, int] = (480, 400)
    background: str = "white"
    camera: dict[str, Any] = dataclasses.field(default_factory=dict)
    mesh: Any = None  # the pyvista dataset, loaded

    def load_mesh(self) -> Any:
        """The dataset of :attr:`mesh_source` (loaded once)."""
        if self.mesh is None:
            import importlib

            import pyvista as pv

            if "path" in self.mesh_source:
                self.mesh = pv.read(self.mesh_source["path"], **self.mesh_source.get("options", {}))
            else:
                module, func = EXAMPLES[self.mesh_source["example"]]
                self.mesh = getattr(importlib.import_module(module), func)(**self.mesh_source.get("options", {}))
            if isinstance(self.mesh, pv.MultiBlock):
                self.mesh = self.mesh.combine().extract_surface(algorithm="dataset_surface")
        return self.mesh


def _given(loaded: dict[str, Any], key: str) -> Any:
    value = loaded.get(key)
    return APPLY_DEFAULTS[key] if value is None else value


def scene_from_argument(scene: str | None = None, *, example: str | None = None) -> ExploreScene:
    """The scene ``lightmodel explore`` opens.

    Parameters
    ----------
    scene : str, optional
        A scene file (``.toml``, the ``lightmodel render`` format) or a mesh
        file ``pyvista.read`` opens.
    example : str, optional
        Instead: a bundled scene file (:func:`lightmodel.scenefile.bundled_scenes`) or a built-in mesh
        (:data:`lightmodel.scenefile.EXAMPLES`).

    Raises
    ------
    lightmodel.scenefile.SceneError
        As ``lightmodel render`` reports it: file, line, key, problem.

    Examples
    --------
    >>> s = scene_from_argument(example="sphere")
    >>> s.mesh_source, s.mesh_kwargs
    ({'example': 'sphere'}, {'smooth_shading': True})
    >>> scene_from_argument(example="teapot")
    Traceback (most recent call last):
    ...
    lightmodel.scenefile.errors.SceneError: --example: unknown example 'teapot' (valid: ...)
    """
    if (scene is None) == (example is None):
        raise ValueError("give a scene file, a mesh file or --example NAME (one of them)")
    if example is not None:
        scenes = bundled_scenes()
        if example in scenes:
            return scene_from_argument(str(scenes[example]))
        if example not in EXAMPLES:
            raise SceneError("--example", f"unknown example {example!r} (valid: {', '.join([*scenes, *sorted(EXAMPLES)])})")
        return ExploreScene({"example": example}, {"smooth_shading": True})
    assert scene is not None  # exactly one of scene and example, checked above
    path = Path(scene)
    if path.suffix.lower() == ".toml":
        loaded = load_scene(path)  # every check and message of `lightmodel render`
        table = dict(_toml_loads(path.read_text(encoding="utf-8")).get("mesh", {"example": "sphere"}))
        source = {k: table[k] for k in ("example", "path", "options") if k in table}
        if "path" in source and not Path(source["path"]).is_absolute():
            source["path"] = str((path.parent / source["path"]).resolve())
        return ExploreScene(source, dict(loaded["mesh_kwargs"]), loaded["material"], loaded["lights"],
                            # keys the file does not give are None: lm.apply's defaults
                            shading=_given(loaded, "shading"), backend=_given(loaded, "backend"),
                            tolerance=_given(loaded, "tolerance"), color_space=_given(loaded, "color_space"),
                            window_size=tuple(loaded["window_size"]), background=loaded["background"],
                            camera=dict(loaded["camera"]), mesh=loaded["mesh"])
    try:
        mesh = read_mesh_file(path)  # the guarded reader of `lightmodel render`: its checks and its messages
    except MeshFileError as exc:
        raise SceneError(path, str(exc)) from None
    return ExploreScene({"path": str(path.resolve())}, {"smooth_shading": True}, mesh=mesh)


# --------------------------------------------------------------------------- writing
def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)  # the shortest text that reads back as the same double
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"cannot write {value!r} to a scene file")


def light_to_table(light: lm.Light) -> dict[str, Any]:
    """A light as its scene-file table: ``type`` and every parameter (temperature instead of the colours it sets).

    Examples
    --------
    >>> light_to_table(lm.PointLight((1, 2, 3), temperature=3200, intensity=0.5))
    {'type': 'point', 'position': (1.0, 2.0, 3.0), 'ambient': (0.0, 0.0, 0.0), 'intensity': 0.5, 'attenuation': (1.0, 0.0, 0.0), 'temperature': 3200.0, 'frame': 'world'}
    """
    kind = next(k for k, cls in _LIGHT_TYPES.items() if type(light) is cls)
    table: dict[str, Any] = {"type": kind}
    for name, value in light._fields().items():
        if light.temperature is not None and name in light._derived:
            continue
        if value is None:
            continue
        table[name] = value
    return table


def scene_to_toml(scene: ExploreScene) -> str:
    """The scene file that ``lightmodel render`` draws as the explorer drew ``scene``.

    Material, lights and camera are written explicitly, so nothing depends on
    pyvista's defaults. ``color_space`` and ``tolerance`` are written when they
    differ from :func:`lightmodel.apply`'s defaults.

    Examples
    --------
    >>> s = scene_from_argument(example="sphere")
    >>> s.material, s.lights = lm.Material(diffuse=0.5), (lm.AmbientLight(0.2),)
    >>> text = scene_to_toml(s)
    >>> import tomllib
    >>> tomllib.loads(text)["material"]["diffuse"]
    [0.5, 0.5, 0.5]
    """
    if scene.material is None or scene.lights is None:
        raise ValueError("resolve the material and the lights before saving (the explorer does)")
    lines = ["# Saved by `lightmodel explore`; `lightmodel render` draws it as the explorer's lightmodel view."]
    lines.append(f"shading = {_toml_value(scene.shading)}")
    lines.append(f"backend = {_toml_value(scene.backend)}")
    if scene.color_space != APPLY_DEFAULTS["color_space"]:
        lines.append(f"color_space = {_toml_value(scene.color_space)}")
    if scene.shading == "auto" or scene.tolerance != APPLY_DEFAULTS["tolerance"]:
        lines.append(f"tolerance = {_toml_value(float(scene.tolerance))}")
    lines.append(f"window_size = {_toml_value([int(v) for v in scene.window_size])}")
    lines.append(f"background = {_toml_value(scene.background)}")
    lines += ["", "[mesh]"]
    for key, value in {**scene.mesh_source, **scene.mesh_kwargs}.items():
        lines.append(f"{key} = {_toml_value(value)}")
    m = scene.material
    lines += ["", "[material]"]
    for key, value in (("ambient", m.ka), ("diffuse", m.kd), ("specular", m.ks), ("shininess", m.ns),
                       ("specular_model", m.specular_model)):
        lines.append(f"{key} = {_toml_value(value)}")
    for light in scene.lights:
        lines += ["", "[[lights]]"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in light_to_table(light).items()]
    if scene.camera:
        lines += ["", "[camera]"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in scene.camera.items()]
    return "\n".join(lines) + "\n"
