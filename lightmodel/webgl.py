"""lightmodel's shaders in vtk.js pages: the browser relights on every camera turn.

pyvista's exported pages (``pl.export_html``, ``pl.trame.export_html``,
``export_vtksz``) and the ``"client"`` / ``"html"`` Jupyter backends draw the
scene with vtk.js, which trame-vtk fills from a serialised copy of the VTK
objects. vtk.js's polydata mapper applies the shader replacements it finds in
the mapper's ``viewSpecificProperties.OpenGL.ShaderReplacements``
(``{shaderType, originalValue, replacementValue, replaceFirst, replaceAll}``,
before and after its own code, as VTK does), and the synchroniser sets that
property from the serialised state. This module writes lightmodel's model
there, as GLSL ES 3.00 from the same templates (``lightmodel/glsl``), so the
browser evaluates it per fragment (per vertex for Gouraud) at every frame.

Defines
-------
why_baked
    Why an actor cannot be carried live to vtk.js (its lighting is baked
    instead), or None.
replacements
    The vtk.js shader replacements of a lightmodel actor.
twin_replacements, mark_twin
    The replacements of an actor's baked twin (:mod:`lightmodel.twins`,
    drawn where the browser has no WebGL2), and the mark that gives them.
shift_scale
    The coordinate shift and scale vtk.js applies to a mesh's points.
serializing
    Context manager: trame-vtk's mapper serialiser adds the replacements of
    lightmodel actors for the duration of a serialisation.

How values travel
-----------------
vtk.js has no custom uniforms (its ``ShadersCallbacks`` are JavaScript
functions, which do not serialise), so the material and light values are
constants in the replacement code, and a change in Python is a new
replacement, re-sent at the view's next update (vtk.js recompiles when the
mapper changes). What changes with the browser's camera comes from what
vtk.js sets anyway: the position and normal in view coordinates, and
``MCVCMatrix``, which takes a world light, given as a constant in the
mesh's own (shifted and scaled, :func:`shift_scale`) model coordinates, to view
coordinates at every frame. Camera-frame directional lights are constants in
view coordinates.

Where the model is evaluated
----------------------------
``"phong"`` and ``"vtk"``: per fragment at vtk.js's ``//VTK::Light::Impl``, on
its normal, in place of vtk.js's lighting code, which is compiled out there
(``glsl/vtkjs_light_fs.glsl``: kept as dead code it cost a whole vtk.js lighting
pass per fragment) and kept where vtk.js draws unlit or without WebGL2. ``"flat"``: the same, on the face normal from the derivatives of
vtk.js's view position (``glsl/flat_fs.glsl``, as on the desktop).
``"gouraud"``: per vertex at the vertex stage's ``//VTK::Light::Impl`` (after
vtk.js's normal and position; WebGL2 has no geometry shader, and none is
needed), where vtk.js uploads point normals (its line ``normalVCVSOutput =
normalMatrix * normalMC;`` marks it); the four per-side sums travel to the
fragment stage as ``out``/``in`` variables and are combined with the colour
there, as on the desktop.

What the vtk.js target carries, and what stays baked
----------------------------------------------------
Carried: every shading mode of the shader backend (``"phong"``, ``"gouraud"``,
``"flat"`` and the drop-in ``"vtk"``), point and directional world lights, spot
lights, camera-frame directional lights, separate light colours, the material
as given or the actor's property (with scalars), mirrored actors, in the sRGB
colour space.
Baked, with the reason in the one warning (:func:`why_baked`):
``color_space="linear"``, camera-frame point and spot lights (their position scales with the camera's distance, which vtk.js does
not pass to shaders), shadows, edges, backface properties, textures under a
given material, impostor spheres and tubes, composite mappers, singular actor
matrices, the NumPy backend and kinds lightmodel leaves to VTK.

Without WebGL2
--------------
vtk.js picks WebGL2 or WebGL1 when the page opens. lightmodel's code is
compiled only under ``#if __VERSION__ >= 300``; without WebGL2 the live actor
hides (its vertex stage puts it outside the clip volume) and its baked twin,
carried in the same page and hidden in WebGL2, draws it: the bake, as before
(:mod:`lightmodel.twins`).
"""

from __future__ import annotations

import contextlib
import math
import weakref
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np

from .options import DRAWN_SHADINGS

__all__ = ["why_baked", "replacements", "twin_replacements", "mark_twin", "shift_scale", "serializing",
           "VTKJS_SHADINGS", "TWIN_MARK"]

#: The shading modes the vtk.js target draws live: every mode lightmodel draws.
VTKJS_SHADINGS = DRAWN_SHADINGS

#: The light loop style in vtk.js pages. Measured in headless Chromium (SwiftShader, 400x400, four
#: Phong spheres with 3 lights each, 9 interleaved runs of 5 frames, same run as vtk.js's own lighting
#: of the same lights, ``python -m lightmodel.tools.bench.browser``): unrolled 0.56x vtk.js's frame
#: time (bootstrap 95 % interval 0.53-0.63), the fixed-count loop over local light arrays 1.33x
#: (1.03-1.60). (Before vtk.js's own lighting code was compiled out: 1.43x and 2.67x.)
LOOP = "unrolled"

#: Where lightmodel's lighting goes in the fragment stage (glsl/vtkjs_light_fs.glsl).
_LM_LIGHT = "//LM::Light::Impl"
#: vtk.js's vertex-stage normal (a lit program of a mesh with point normals): Gouraud lights there.
_VS_NORMALS = "normalVCVSOutput = normalMatrix * normalMC;"
#: vtk.js's vertex position, set in every vertex program: the code after it decides where the vertex goes
_POSITION_VC = "//VTK::PositionVC::Impl"
#: What the twin's code says of itself (lightmodel.twins); tests and pages find twins by it.
TWIN_MARK = "lightmodel: baked twin"
#: A live actor's vertex stage without WebGL2 (GLSL ES 1.00), and its twin's with it: hidden.
_HIDE = {"live": ("< 300", "without WebGL2 this actor's baked twin draws it"),
         "twin": (">= 300", f"{TWIN_MARK}, drawn only without WebGL2 (with it, the live actor draws itself)")}
#: vtk.js's view position in the fragment stage, there in a lit program only (no light on or lighting
#: off: vtk.js's unlit colour line instead): lightmodel's lighting and flat's derivatives need it.
_VERTEX_VC = "vec4 vertexVC = vertexVCVSOutput;"


def _glsl_float(x: float) -> str:
    if not math.isfinite(x):
        raise ValueError(f"a value for vtk.js's shader is not finite: {x!r}")
    return f"{float(x):.9e}"


def _vec(values: Sequence[float]) -> str:
    return f"vec{len(values)}({', '.join(_glsl_float(v) for v in values)})"


def shift_scale(points: Any) -> np.ndarray:
    """The 4×4 that takes a mesh's model coordinates to those vtk.js uploads.

    vtk.js shifts and scales the points of a mesh whose size is far from 1 or
    whose centre is far from the origin (``vtkOpenGLCellArrayBufferObject``):
    with ``d²`` the sum of the squared per-axis ranges and ``c`` the centre,
    when ``|c|²/d² > 1e6`` or ``|log10(d²)| > 3`` each coordinate becomes
    ``(x − c) / range`` (a zero range keeps its scale 1). Its ``MCVCMatrix``
    holds the inverse. The same rule, in float64 as in JavaScript.

    Parameters
    ----------
    points : array_like, shape (n, 3)

    Returns
    -------
    ndarray, shape (4, 4)

    Examples
    --------
    >>> shift_scale([[0, 0, 0], [1, 1, 1]]).tolist() == np.eye(4).tolist()
    True
    >>> shift_scale([[0, 0, 0], [100, 10, 0]]).round(3).tolist()[0]
    [0.01, 0.0, 0.0, -0.5]
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if p.shape[0] == 0:
        return np.eye(4)
    lo, hi = p.min(axis=0), p.max(axis=0)
    size2 = 0.0
    centre2 = 0.0
    for a in range(3):
        r = float(hi[a]) - float(lo[a])
        size2 += r * r
        c = 0.5 * (float(hi[a]) + float(lo[a]))
        centre2 += c * c
    use = size2 > 0 and (abs(centre2) / size2 > 1e6 or abs(math.log10(size2)) > 3)
    m = np.eye(4)
    if use:
        for a in range(3):
            r = float(hi[a]) - float(lo[a])
            s = 1.0 / r if r > 0 else 1.0
            m[a, a] = s
            m[a, 3] = -0.5 * (float(hi[a]) + float(lo[a])) * s
    return m


def _surface_points(mapper: Any) -> np.ndarray:
    """The points trame-vtk serialises for ``mapper`` (its input through vtkDataSetSurfaceFilter)."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    data = mapper.GetInputDataObject(0, 0)
    if data is None:
        return np.zeros((0, 3))
    if data.IsA("vtkDataSet") and not data.IsA("vtkPolyData"):
        f = vtk.vtkDataSetSurfaceFilter()
        f.SetInputData(data)
        f.Update()
        data = f.GetOutput()
    pts = data.GetPoints() if hasattr(data, "GetPoints") else None
    if pts is None or pts.GetNumberOfPoints() == 0:
        return np.zeros((0, 3))
    return np.asarray(vtk_to_numpy(pts.GetData()), dtype=np.float64).reshape(-1, 3)


def why_baked(actor: Any, lit: Any) -> str | None:
    """Why ``actor``'s lightmodel lighting cannot be drawn live by vtk.js, or None when it can.

    Parameters
    ----------
    actor : vtkActor
    lit : lightmodel.Lighting
        ``lm.lighting_of(actor)``.

    Returns
    -------
    str or None
        A short reason (it goes into the baking warning).
    """
    from .frames import has_camera_lights

    if lit.backend != "shader":
        return "the NumPy backend" if lit.backend == "numpy" else "a kind lightmodel leaves to VTK"
    impl = lit.implementation
    key = impl.key
    if impl.color_space != "srgb":
        return "color_space='linear'"
    passes = getattr(lit.renderer, "_render_passes", None)
    if getattr(passes, "_shadow_map_pass", None) is not None:  # pl.enable_shadows(): vtk.js has no shadow pass
        return "shadows"
    if key.hemispheres:
        return "a hemisphere light"
    used = _used_lights(impl)
    if has_camera_lights(used) and any(kind != "directional" for light, kind in zip(used, key.lights, strict=True)
                                       if getattr(light, "frame", "world") == "camera"):
        return "a camera-frame point or spot light"
    prop = actor.GetProperty()
    if prop.GetEdgeVisibility():
        return "surface edges"
    if prop.GetRenderPointsAsSpheres() or prop.GetRenderLinesAsTubes():
        return "points drawn as spheres or lines as tubes"
    if actor.GetBackfaceProperty() is not None:
        return "a backface property"
    if not key.vtk_material and (actor.GetTexture() is not None or _has_textures(prop)):
        return "a texture under a given material"
    mapper = actor.GetMapper()
    if mapper is None or "Composite" in mapper.GetClassName():
        return "a composite (MultiBlock) mapper"
    if mapper.GetNumberOfInputConnections(0):  # what the page will get (a filter lightmodel put before the mapper)
        mapper.GetInputAlgorithm().Update()
    data = mapper.GetInput()
    if data is not None and getattr(data, "GetNumberOfLines", lambda: 0)() > 0:
        # vtk.js lights lines without the normals lightmodel gives them (Gouraud's vertex stage finds none)
        return "lines (vtk.js draws them without lightmodel's normals)"
    from .transforms import vtk_to_numpy_matrix

    m = vtk_to_numpy_matrix(actor.GetMatrix())
    if not np.all(np.isfinite(m)) or abs(np.linalg.det(m[:3, :3])) < 1e-300:
        return "a singular actor matrix"
    return None


def _has_textures(prop: Any) -> bool:
    return bool(getattr(prop, "GetNumberOfTextures", lambda: 0)())


def _used_lights(impl: Any) -> list[Any]:
    from .shaders import plan

    return plan(impl.material, impl.lights, impl.key.shading, loop=LOOP, color_space=impl.color_space,
                vtk_material=impl.key.vtk_material)[2]


def _constants(key: Any, values: Mapping[str, Any]) -> str:
    """The values of the variant's static uniforms, as GLSL constants."""
    from .shaders import UNIFORMS, declared

    lines: list[str] = []  # (mirror and parallel projection are the key's: #define lm_mirror, lm_parallel)
    for u in UNIFORMS:
        if u.per_render or u.type == "mat4[]" or not declared(u, key):
            continue
        v = values[u.name]
        if u.type == "vec3":
            lines.append(f"const vec3 {u.name} = {_vec(v)};")
        elif u.type == "float":
            lines.append(f"const float {u.name} = {_glsl_float(v)};")
        else:  # pragma: no cover - every static uniform is a vec3 or a float today
            raise TypeError(f"no vtk.js constant for uniform {u.name} of type {u.type}")
    return "\n".join(lines)


def _arrays(key: Any, values: Mapping[str, Any], used: Sequence[Any], to_vbo: np.ndarray) -> str:
    """The light arrays as locals: static columns as constants, light vectors from ``MCVCMatrix``.

    World positions are given in the coordinates vtk.js uploads (``to_vbo``:
    shift and scale times the inverse actor matrix, in float64), so that
    ``MCVCMatrix`` takes them to view coordinates at every frame.
    """
    from .safemath import unit
    from .shaders import LAYOUT, light_groups

    out = []
    lin = to_vbo[:3, :3]
    for group, idx in light_groups(key).items():
        if not idx:
            continue
        per = LAYOUT[group][1]
        m = np.array(values[f"lm_{group}"], dtype=np.float64, copy=True)
        sets = []
        for k, i in enumerate(idx):
            light, kind = used[i], key.lights[i]  # the kind as the plan named it (shaders.light_groups)
            row = k * per
            camera = getattr(light, "frame", "world") == "camera"
            if kind != "directional":
                q = to_vbo @ np.append(np.asarray(light.position, dtype=np.float64), 1.0)
                sets.append(f"  lm_{group}[{row}][0].xyz = (MCVCMatrix * {_vec(q)}).xyz;")
            elif camera:  # a camera-frame directional light: fixed in view coordinates
                m[row, 0, :3] = unit(-np.asarray(light.direction, dtype=np.float64))
            else:
                d = lin @ -np.asarray(light.direction, dtype=np.float64)
                sets.append(f"  lm_{group}[{row}][0].xyz = lm_normalize(mat3(MCVCMatrix) * {_vec(d)});")
            if kind == "spot":
                a = lin @ np.asarray(light.direction, dtype=np.float64)
                sets.append(f"  lm_{group}[{row + 1}][0].xyz = lm_normalize(mat3(MCVCMatrix) * {_vec(a)});")
        mats = ", ".join("mat4(" + ", ".join(_glsl_float(x) for x in mat.ravel()) + ")" for mat in m)
        out.append(f"  mat4 lm_{group}[{len(m)}] = mat4[{len(m)}]({mats});")
        out.extend(sets)
    return "\n".join(out)


def replacements(actor: Any, lit: Any, twinned: bool = False) -> list[dict[str, Any]]:
    """The vtk.js shader replacements that draw ``actor`` with its lightmodel lighting.

    Parameters
    ----------
    actor : vtkActor
        Lit by lightmodel's shader backend, in a mode :func:`why_baked` accepts.
    lit : lightmodel.Lighting
    twinned : bool, optional
        The scene carries the actor's baked twin (:mod:`lightmodel.twins`):
        without WebGL2 the actor hides and the twin draws it. Default False
        (without WebGL2, vtk.js's own lighting).

    Returns
    -------
    list of dict
        vtk.js's ``ShaderReplacements`` entries, in the order they apply.

    Raises
    ------
    ValueError
        When :func:`why_baked` gives a reason.
    """
    from .shaders import defines, plan, render_template
    from .transforms import vtk_to_numpy_matrix

    reason = why_baked(actor, lit)
    if reason is not None:
        raise ValueError(f"this actor cannot be drawn live by vtk.js: {reason}")
    impl = lit.implementation
    model = vtk_to_numpy_matrix(actor.GetMatrix())
    mirror = bool(np.linalg.det(model[:3, :3]) < 0)  # (vtk.js's view matrix never mirrors)
    camera = lit.renderer.GetActiveCamera()
    key, values, used = plan(impl.material, impl.lights, impl.key.shading, loop=LOOP,
                             color_space=impl.color_space, vtk_material=impl.key.vtk_material,
                             parallel=bool(camera.GetParallelProjection()), mirror=mirror)
    defs = defines(key)
    to_vbo = shift_scale(_surface_points(actor.GetMapper())) @ np.linalg.inv(model)
    from .convert import scalars_shown

    scalar_colour = ("  vec3 lm_c = diffuseColor;  // vtk.js's diffuseColor is the scalar colour itself"
                     if scalars_shown(actor) else "  const vec3 lm_c = vec3(1.0);")
    subs: dict[str, object] = {
        "defines": "\n".join(f"#define {n} {v}" for n, v in defs.items()),
        "constants": _constants(key, values),
        "arrays": _arrays(key, values, used, to_vbo),
        "scalar_colour": scalar_colour,
    }
    parts: list[tuple[str, str, str, bool]] = [
        ("Fragment", "//VTK::PositionVC::Dec", render_template("vtkjs_dec_fs", key, subs), True)]
    if mirror:
        parts.append(("Fragment", "//VTK::Normal::Dec", render_template("vtkjs_mirror_fs", key, subs), True))
    # vtk.js's lighting code compiled out where lightmodel's replaces it (a lit program: its view position)
    parts.append(("Fragment", "//VTK::Light::Impl", render_template("vtkjs_light_fs", key, subs), True))
    if key.shading == "flat":  # the face normal from derivatives of vtk.js's view position
        parts.append(("Fragment", "//VTK::UniformFlow::Impl", render_template("flat_fs", key, subs), True))
    parts.append(("Fragment", _VERTEX_VC, f"#if __VERSION__ >= 300\n#define LM_VERTEX_VC 1\n#endif\n{_VERTEX_VC}",
                  False))
    if key.shading == "gouraud":  # per vertex in vtk.js's vertex stage (WebGL2 has no geometry shader)
        parts += [
            ("Vertex", "//VTK::Light::Dec", render_template("vtkjs_dec_vs", key, subs), True),
            ("Vertex", "//VTK::Light::Impl", render_template("vtkjs_gouraud_vs", key, subs), True),
            ("Vertex", _VS_NORMALS, f"{_VS_NORMALS}\n#define LM_VS_NORMALS 1", False),
            ("Fragment", _LM_LIGHT, render_template("vtkjs_gouraud_fs", key, subs), False)]
    else:
        parts.append(("Fragment", _LM_LIGHT, render_template("vtkjs_phong_fs", key, subs), False))
    if twinned:  # without WebGL2 the twin draws it (lightmodel.twins)
        parts.append(("Vertex", _POSITION_VC, _hide("live"), True))
    return _entries(parts)


def _hide(who: str) -> str:
    from .shaders.preprocess import template

    when, why = _HIDE[who]
    return template("vtkjs_hide_vs").substitute(when=when, why=why)


def twin_replacements() -> list[dict[str, Any]]:
    """The vtk.js shader replacements of a baked twin (:mod:`lightmodel.twins`): hidden in WebGL2.

    Examples
    --------
    >>> (r,) = twin_replacements()
    >>> r["shaderType"], TWIN_MARK in r["replacementValue"]
    ('Vertex', True)
    """
    return _entries([("Vertex", _POSITION_VC, _hide("twin"), True)])


def _entries(parts: Sequence[tuple[str, str, str, bool]]) -> list[dict[str, Any]]:
    out = []
    for stage, tag, code, first in parts:
        code = code.rstrip("\n")
        if "$" in code or "varying" in code:  # vtk.js's String.replace and its WebGL2 rewrite
            raise ValueError("lightmodel's vtk.js shader code must not contain '$' or 'varying'")
        out.append({"shaderType": stage, "originalValue": tag, "replacementValue": code,
                    "replaceFirst": first, "replaceAll": False})
    return out


def view_specific_properties(actor: Any) -> dict[str, Any] | None:
    """vtk.js's ``viewSpecificProperties`` of a mapper drawing ``actor``, or None (nothing to add)."""
    from .bindings import lighting_of

    if actor in _TWIN_ACTORS:
        return {"OpenGL": {"ShaderReplacements": twin_replacements()}}
    lit = lighting_of(actor)
    if lit is not None and not actor.GetVisibility():
        lit.sync()  # renders skip a hidden actor; the view may show it
    if lit is None or why_baked(actor, lit) is not None:
        return None
    return {"OpenGL": {"ShaderReplacements": replacements(actor, lit, twinned=actor in _TWINNED)}}


# The baked twins lightmodel.twins made (weakly: a twin lives as long as its actor's Lighting), and the
# live actors whose twin is in the scene being serialised
_TWIN_ACTORS: weakref.WeakSet[Any] = weakref.WeakSet()
_TWINNED: weakref.WeakSet[Any] = weakref.WeakSet()


def mark_twin(twin: Any, actor: Any, present: bool = True) -> None:
    """``twin`` is serialised as the baked twin of ``actor`` (:func:`twin_replacements`), and
    ``actor`` hides without WebGL2 while ``present`` (False: the twin left the scene)."""
    _TWIN_ACTORS.add(twin)
    if present:
        _TWINNED.add(actor)
    else:
        _TWINNED.discard(actor)


# What was last sent per mapper id: trame-vtk sends properties as deltas after the first push.
_SENT: dict[str, Any] = {}


def _wrap(original: Any) -> Any:
    def serializer(parent: Any, mapper: Any, mapper_id: str, context: Any, depth: int) -> Any:
        out = original(parent, mapper, mapper_id, context, depth)
        if out is None or parent is None:
            return out
        vsp = view_specific_properties(parent)
        prev = _SENT.get(mapper_id)
        if vsp is None and prev is None:
            return out
        value = vsp or {}
        if getattr(context, "ignore_last_dependencies", False) or value != prev:
            out = {**out, "properties": {**out.get("properties", {}), "viewSpecificProperties": value}}
        if vsp is None:
            _SENT.pop(mapper_id, None)
        else:
            _SENT[mapper_id] = value
        return out

    serializer.__dict__["_lightmodel_original"] = original
    return serializer


@contextlib.contextmanager
def serializing() -> Iterator[None]:
    """trame-vtk's mapper serialiser carries lightmodel's shaders for the duration of the block.

    Wraps the serialiser trame-vtk registered for vtk.js's ``vtkMapper`` (every
    VTK polydata and dataset mapper maps to it) and puts it back on exit, so
    trame's table is unchanged outside a serialisation.
    """
    from trame_vtk.modules.vtk.serializers import registry  # type: ignore[import-untyped]

    table = registry.SERIALIZERS
    original = table.get("vtkMapper")
    if original is None or "_lightmodel_original" in getattr(original, "__dict__", {}):
        yield
        return
    table["vtkMapper"] = _wrap(original)
    try:
        yield
    finally:
        if table.get("vtkMapper") is not None and "_lightmodel_original" in table["vtkMapper"].__dict__:
            table["vtkMapper"] = original
