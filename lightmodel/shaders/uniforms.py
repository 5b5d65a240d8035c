"""The custom uniforms of a variant: their table, and the values that follow from the material and
lights (from the same :class:`~lightmodel.plan.LightPlan` as the key).

Defines
-------
Uniform, UNIFORMS
    The custom uniforms (name, type, stage, when a variant has them).
plan
    Key, static uniform values and contributing lights in one pass (what ``update`` needs).
uniform_values, values_of
    The values of the uniforms that depend on the material and lights only (the
    view-dependent ones are computed per render by the backend).
light_uniform, declared, declarations
    One light's values as the shader sees them; whether a variant declares a uniform; the
    declarations per stage.

Uniform reads are not free on llvmpipe (each is a load per fragment and light),
so constants are folded on the CPU where that saves a read: ka⊙ΣLa·i is one
uniform, and a light whose Ld equals its Ls (always, for lights converted from
VTK) has one colour uniform.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..plan import FalloffTerm, LightPlan, light_plan
from ..scene import Light, Material
from .key import DEFAULT_LOOP, LAYOUT, VariantKey, check_scene, defines, key_of, light_groups
from .preprocess import evaluate

__all__ = ["Uniform", "UNIFORMS", "Values", "plan", "uniform_values", "values_of", "light_uniform", "declared",
           "declarations"]

#: Uniform values by name: floats, RGB tuples, light arrays (n, 4, 4) as [matrix, column, row].
Values = dict[str, Any]


@dataclasses.dataclass(frozen=True)
class Uniform:
    """One custom uniform: its GLSL type, its stage and when a variant has it.

    ``stage`` ``"light"`` is where the lights are summed: the vertex shader for Gouraud, the
    fragment shader otherwise. ``"material"``: the fragment shader, and for Gouraud the vertex
    shader too (it sums the intensity per side, ``glsl/gouraud_sum_vs.glsl``). ``when`` is a
    condition on :func:`defines`, as in the templates (empty: always). ``per_render``: set by the
    backend before each render (view-dependent); the others come from :func:`uniform_values`. The
    light arrays' type ``mat4[]`` gets its length from the array's light count and
    :data:`~lightmodel.shaders.LAYOUT`.
    """

    name: str
    type: str
    stage: str
    when: str = ""
    per_render: bool = False


#: The custom uniforms lightmodel declares: what :func:`assemble` declares and the backend sets.
UNIFORMS = (
    Uniform("lm_nm0", "vec3", "vertex", per_render=True),  # the normal matrix, by columns
    Uniform("lm_nm1", "vec3", "vertex", per_render=True),
    Uniform("lm_nm2", "vec3", "vertex", per_render=True),
    Uniform("lm_La", "vec3", "fragment",  # Σ La·i
            "defined(LM_VTK_MATERIAL) && defined(LM_AMBIENT) && !defined(LM_UNIT_AMBIENT)"),
    Uniform("lm_kaLa", "vec3", "material", "!defined(LM_VTK_MATERIAL) && defined(LM_AMBIENT)"),  # ka ⊙ Σ La·i
    Uniform("lm_kd", "vec3", "material", "!defined(LM_VTK_MATERIAL) && defined(LM_DIFFUSE)"),
    Uniform("lm_ks", "vec3", "material", "!defined(LM_VTK_MATERIAL) && defined(LM_SPECULAR)"),
    Uniform("lm_dir", "mat4[]", "light", "LM_N_DIR > 0"),  # the light arrays: LAYOUT
    Uniform("lm_pt", "mat4[]", "light", "LM_N_PT > 0"),
    Uniform("lm_fo", "mat4[]", "light", "LM_N_FO > 0"),
    # hemisphere lights: m[0].xyz unit(up) in view coordinates (per render), m[1].rgb sky·i, m[2].rgb ground·i
    Uniform("lm_hemi", "mat4[]", "light", "defined(LM_HEMI)"),
    Uniform("lm_ka", "vec3", "material", "!defined(LM_VTK_MATERIAL) && defined(LM_HEMI)"),
    Uniform("lm_ns", "float", "light", "defined(LM_SPECULAR) && !defined(LM_VTK_MATERIAL)"),
)


def declarations(key: VariantKey, defs: Mapping[str, int | str]) -> dict[str, dict[str, str]]:
    """Declared custom uniforms per stage: name -> GLSL type (``"mat4[n]"`` for a light array)."""
    out: dict[str, dict[str, str]] = {"vertex": {}, "fragment": {}}
    light_stage = "vertex" if key.shading == "gouraud" else "fragment"
    for u in UNIFORMS:
        if u.when and not evaluate(u.when, defs):
            continue
        typ = u.type
        if typ == "mat4[]":
            group = u.name[3:]
            per = 1 if group == "hemi" else LAYOUT[group][1]
            typ = f"mat4[{int(defs[f'LM_N_{group.upper()}']) * per}]"
        if u.stage == "light":
            out[light_stage][u.name] = typ
        elif u.stage == "material":
            out["fragment"][u.name] = typ
            if key.shading == "gouraud":
                out["vertex"][u.name] = typ
        else:
            out[u.stage][u.name] = typ
    return out


def plan(material: Material, lights: Light | Sequence[Light], shading: str = "phong", *, loop: str = DEFAULT_LOOP,
         color_space: str = "srgb", vtk_material: bool = False,
         shadow_index: Sequence[int | None] | None = None,
         backface_culling: bool = False, parallel: bool = False,
         mirror: bool = False) -> tuple[VariantKey, Values, list[Light]]:
    """Key, static uniform values and contributing lights in one pass (what ``update`` needs).

    Parameters
    ----------
    material : Material
        With ``vtk_material=True`` only which of its terms are non-zero
        matters (the values come from VTK per fragment).
    lights : Light or sequence of Light
    shading : {"vtk", "phong", "gouraud", "flat"}
    loop : {"unrolled", "loop"}
    color_space : {"srgb", "linear"}
    vtk_material : bool
        See :class:`~lightmodel.shaders.VariantKey`.
    shadow_index : sequence of int or None, optional
        For each of ``lights``, its index among the renderer's lights (None or
        -1: it casts no shadow). None: no shadows.
    backface_culling : bool
        Back faces are culled (the property's BackfaceCulling on, FrontfaceCulling off): Gouraud
        lights the one side drawn (see :class:`~lightmodel.shaders.VariantKey`); the other modes
        are the same either way.
    parallel, mirror : bool
        The camera's parallel projection; a mirroring actor or view matrix (compiled in, see
        :class:`~lightmodel.shaders.VariantKey`).

    Returns
    -------
    tuple
        ``(VariantKey, dict of uniform values, list of lights)``: the lights that contribute
        diffuse or specular light (``key.lights`` in order), then the hemisphere lights.
    """
    material, lights = check_scene(material, lights, shading, color_space, shadow_index)
    lp = light_plan(material, lights, color_space)
    key = key_of(lp, shading, loop, vtk_material, shadow_index, backface_culling, parallel, mirror)
    return key, values_of(lp, key), [t.light for t in lp.lit] + [t.light for t in lp.hemisphere]


def uniform_values(material: Material, lights: Light | Sequence[Light], key: VariantKey) -> Values:
    """Uniform values that follow from the material and lights alone.

    Light vectors (column 0 of the light arrays: the position, or the unit
    vector towards the light, in view coordinates), spot axes, the normal
    matrix, the mirror and projection flags change with the camera and are set
    per render by the backend (``per_render`` in :data:`UNIFORMS`); everything
    else is here (in the key's colour space). The caller uploads only the names
    the variant declares (see :func:`lightmodel.shaders.assemble`).

    Returns
    -------
    dict
        name -> float, 3-tuple or light array (see :data:`~lightmodel.shaders.LAYOUT`).
    """
    material, lights = check_scene(material, lights, key.shading, key.color_space)
    return values_of(light_plan(material, lights, key.color_space), key)


def values_of(plan: LightPlan, key: VariantKey) -> Values:
    """The static values of :data:`UNIFORMS` (those not ``per_render``); the light arrays with
    their per-render columns (light vectors, spot axes) left zero."""
    ns = plan.ns
    vals: Values = {
        "lm_kd": plan.kd,
        "lm_ks": plan.ks,
        "lm_La": plan.La,
        "lm_kaLa": plan.kaLa,
        "lm_ka": plan.ka,
        # a positive ns must stay positive in float32 (0 would mean 0^0 = 1)
        "lm_ns": float(ns) if ns == 0 else max(float(ns), float(np.finfo(np.float32).tiny)),
    }
    for group, idx in light_groups(key).items():
        if not idx:
            continue
        per = LAYOUT[group][1]
        m = np.zeros((len(idx) * per, 4, 4))  # [matrix, column, row]
        for k, i in enumerate(idx):
            t = plan.lit[i]
            col = m[k * per]
            col[1, :3], col[2, :3] = t.Ld, t.Ls
            if isinstance(t, FalloffTerm):
                col[0, 3], col[1, 3] = -2.0, 0.0  # no cone: the spot factor is 1
                col[3, :3] = t.attenuation if t.attenuation is not None else (1.0, 0.0, 0.0)
                if t.spot is not None:
                    # (cos(cone angle), exponent): the cut-off compared with cos directly
                    col[0, 3], col[1, 3] = t.spot.cos_cut, float(t.spot.exponent)
        vals[f"lm_{group}"] = m
    if plan.hemisphere:
        m = np.zeros((len(plan.hemisphere), 4, 4))
        for k, h in enumerate(plan.hemisphere):
            m[k, 1, :3], m[k, 2, :3] = h.sky, h.ground
        vals["lm_hemi"] = m
    return vals


def light_uniform(values: Values, key: VariantKey, i: int) -> dict[str, tuple[float, ...]]:
    """Light ``i``'s static values as the shader sees them: ``Ld``, ``Ls`` and, with fall-off,
    ``att`` and ``cone`` (cos(cone angle), exponent; (-2, 0) without a cone)."""
    for group, idx in light_groups(key).items():
        if i in idx:
            m = values[f"lm_{group}"][idx.index(i) * LAYOUT[group][1]]
            out: dict[str, tuple[float, ...]] = {"Ld": tuple(m[1, :3]), "Ls": tuple(m[2, :3])}
            if group == "fo":
                out.update(att=tuple(m[3, :3]), cone=(m[0, 3], m[1, 3]))
            return out
    raise IndexError(f"light {i} is not in the variant ({len(key.lights)} lights)")


def declared(uniform: Uniform, key: VariantKey) -> bool:
    """Whether a variant declares ``uniform`` (its ``when`` holds for the key's :func:`~lightmodel.shaders.defines`)."""
    return not uniform.when or evaluate(uniform.when, defines(key))
