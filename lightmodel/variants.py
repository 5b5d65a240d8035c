"""Shader variants: what a scene needs compiled, and its GLSL.

Defines
-------
VariantKey
    The structure of a scene as the shader sees it: shading mode, the kinds
    of the lights in order (point, spot, directional), which lights fade with
    distance, which terms (ambient, diffuse, specular) exist, the colour space
    lighting happens in, and whether lights are unrolled or looped. Two scenes with the same key
    share one program; changing values (a light moving, kd, shininess,
    intensity) only changes uniforms.
variant_key
    The key of a material, lights and shading mode.
assemble, glsl
    The shader replacements of a key, assembled from the templates in
    ``lightmodel/glsl``; :func:`glsl` returns them as readable sources
    (exported as ``lightmodel.glsl``).
uniform_values
    The values of a variant's uniforms that depend on the material and lights
    only (the view-dependent ones are computed per render by the backend).

Design (after three.js's shader chunks): a program is built
per *lighting shape*. Light counts and kinds are literal constants, code for a
term exists only if the term can be non-zero (no specular code, no ``exp`` or
``log``, when every ks·Ls·intensity is zero), and every value is a uniform.

The GLSL mirrors :func:`lightmodel.shade` term by term with the same names:
``N``, ``L``, ``V``, ``R``, ``D`` (Σ Ld·i·f·max(N·L, 0)), ``S`` (Σ Ls·i·f·spec),
``lm_kd``, ``lm_ks``, ``lm_ns``, ``lm_kaLa`` (ka ⊙ Σ La·i), colour ``lm_c``::

    I = clamp(c⊙(ka⊙ΣLa·i + kd⊙D) + ks⊙S, 0, 1)

with ``f = att·spot`` for point and spot lights as :mod:`lightmodel.model`
defines it (VTK's positional lights): ``att = 1/(a0 + a1·d + a2·d²)`` (0 where
that denominator is not positive) and, for spot lights,
``spot = (−L·axis)^exponent`` inside the cone, 0 outside (a hard edge). Code for
f exists only for lights that need it (``VariantKey.attenuated`` and kind
``"spot"``); a constant attenuation (a1 = a2 = 0) is folded into the light's
colour on the CPU and costs nothing.

``color_space="linear"``: the colour inputs (ka, kd, ks, La, Ld, Ls) are decoded
from sRGB on the CPU before they become uniforms, the per-fragment scalar
colour ``lm_c`` is decoded in GLSL, and the clamped result is encoded to sRGB
per fragment (``glsl/color_space.glsl``, IEC 61966-2-1 as colour-science's
``eotf_sRGB``); ``"srgb"`` (default) has no such code.

Uniform reads are not free on llvmpipe (each is a load per fragment and light),
so constants are folded on the CPU where that saves a read: ka⊙ΣLa·i is one
uniform, and a light whose Ld equals its Ls (always, for lights converted from
VTK) has one colour uniform.
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache
from pathlib import Path
from string import Template

import numpy as np

from .options import COLOR_SPACES, DRAWN_SHADINGS, check_choice
from .scene import AmbientLight, as_lights, as_material

__all__ = ["VariantKey", "variant_key", "plan", "contributing_lights", "assemble", "glsl", "uniform_values", "SHADINGS",
           "Replacement", "COLOR_SPACES", "LIGHT_KINDS", "LAYOUT", "light_groups", "light_uniform"]

#: The shading modes the shader backend implements (``"vtk"``: per fragment with VTK's own normal).
SHADINGS = DRAWN_SHADINGS

#: Light kinds a variant can hold (ambient lights only add to a uniform).
LIGHT_KINDS = ("point", "spot", "directional")

_GLSL_DIR = Path(__file__).with_name("glsl")

#: Loop styles: "unrolled" writes each light out; "loop" uses one fixed-count
#: loop per light kind over arrays built from the per-light uniforms.
LOOPS = ("unrolled", "loop")

#: Default loop style. Measured on llvmpipe (8 directional lights, 800x600,
#: CPU time with LP_NUM_THREADS=0, 9 interleaved runs): the fixed-count loop's
#: shading cost was 1.5-2 % below the unrolled code's for Phong (1.016-1.022
#: vs 1.029-1.041 of VTK's) and equal for Gouraud; the loop is also shorter.
DEFAULT_LOOP = "loop"


@lru_cache(maxsize=None)
def _template(name: str) -> Template:
    return Template((_GLSL_DIR / f"{name}.glsl").read_text())


def _chunk(name: str, **subs) -> str:
    return _template(name).substitute(**subs)


@dataclasses.dataclass(frozen=True)
class VariantKey:
    """The compile-time structure of a lightmodel shader.

    Attributes
    ----------
    shading : str
        ``"vtk"`` (per fragment, with the normal VTK computed: interpolated,
        cell, face or impostor normal), ``"phong"`` (per fragment, interpolated
        point normals), ``"gouraud"`` or ``"flat"``.
    lights : tuple of str
        Kinds (``"point"``, ``"spot"``, ``"directional"``) of the lights that
        contribute diffuse or specular light, in order; their uniforms are
        numbered by position in this tuple.
    ambient, diffuse, specular : bool
        Whether each term can be non-zero: ka·ΣLa·i, kd·Ld·i, ks·Ls·i.
    loop : str
        ``"unrolled"`` or ``"loop"``.
    shared_colour : bool
        Every light has Ld == Ls (VTK's lights always do): one colour uniform
        per light instead of two. Measured on llvmpipe, each uniform read per
        light per fragment costs as much as a few arithmetic operations (an
        extra vec3 per light made 8-light Phong 10% slower).
    attenuated : tuple of int
        Indices (into ``lights``) of the point and spot lights whose
        attenuation varies with distance (a1 or a2 non-zero). Empty: no
        attenuation code at all.
    color_space : str
        ``"srgb"`` (light display values, as VTK) or ``"linear"`` (decode the
        per-fragment colour, encode the result).
    vtk_material : bool
        Take ka, kd, ks and ns from the colours VTK computes per fragment
        (``ambientColor``, ``diffuseColor``, ``specularColor``,
        ``specularPower``): the property's, with scalars, textures used as
        colours, edges and the backface property exactly as VTK combines them.
        Used when the material follows the actor's property (``material=None``)
        in the sRGB colour space, per fragment. Otherwise the material is
        uniforms, times the scalar colour recovered from VTK's colour code.
    shadows : tuple of int
        For each light in ``lights``, its index among the renderer's lights
        (VTK's shadow pass names its factors ``factor<index>``), or -1 for a
        light with no shadow map. Empty: no light casts shadows.
    """

    shading: str
    lights: tuple
    ambient: bool
    diffuse: bool
    specular: bool
    loop: str = DEFAULT_LOOP
    shared_colour: bool = True
    attenuated: tuple = ()
    color_space: str = "srgb"
    vtk_material: bool = False
    shadows: tuple = ()

    def __post_init__(self):
        if self.shading not in SHADINGS:
            raise ValueError(f"shading must be one of {', '.join(map(repr, SHADINGS))}, got {self.shading!r}")
        if self.loop not in LOOPS:
            raise ValueError(f"loop must be one of {', '.join(map(repr, LOOPS))}, got {self.loop!r}")
        if self.color_space not in COLOR_SPACES:
            raise ValueError(f"color_space must be one of {', '.join(map(repr, COLOR_SPACES))}, "
                             f"got {self.color_space!r}")
        for k in self.lights:
            if k not in LIGHT_KINDS:
                raise ValueError(f"light kinds must be one of {', '.join(map(repr, LIGHT_KINDS))}, got {k!r}")
        for i in self.attenuated:
            if not (0 <= i < len(self.lights)) or self.lights[i] == "directional":
                raise ValueError(f"attenuated={self.attenuated!r}: index {i} is not a point or spot light")
        if self.shadows and len(self.shadows) != len(self.lights):
            raise ValueError(f"shadows={self.shadows!r} must give one index per light ({len(self.lights)})")
        if self.vtk_material and (self.shading == "gouraud" or self.color_space != "srgb"):
            raise ValueError("vtk_material needs per-fragment shading in the srgb colour space")

    def falloff(self, i: int) -> bool:
        """Whether light ``i`` has per-point fall-off code (attenuation or a cone)."""
        return self.lights[i] == "spot" or i in self.attenuated

    @property
    def lit(self) -> bool:
        """Whether any light contributes diffuse or specular light."""
        return bool(self.lights) and (self.diffuse or self.specular)


@lru_cache(maxsize=1024)
def _decoded(rgb: tuple) -> tuple:
    """sRGB display values -> linear light, clipped to [0, 1] (as ``lightmodel.model``'s linear path)."""
    from .color import srgb_to_linear

    return tuple(float(c) for c in np.clip(srgb_to_linear(np.asarray(rgb, dtype=float)), 0.0, 1.0))


def _check_color_space(color_space):
    check_choice(color_space, "color_space", COLOR_SPACES)


def _in_space(material, color_space):
    """The material's coefficients (ka, kd, ks) in the colour space lighting happens in."""
    if color_space == "linear":
        return _decoded(material.ka), _decoded(material.kd), _decoded(material.ks)
    return material.ka, material.kd, material.ks


def _varying_attenuation(light) -> bool:
    att = getattr(light, "attenuation", None)
    return att is not None and (att[1] != 0.0 or att[2] != 0.0)


def _scene_lights(material, lights, color_space="srgb"):
    """The lights that contribute diffuse or specular light, with their folded colours.

    Returns a list of ``(light, Ld·i, Ls·i, position in lights)`` (RGB tuples; decoded from sRGB
    first in the linear colour space; divided by a0 for a constant
    attenuation), the ambient sum ``Σ La·i`` and the coefficients
    ``(ka, kd, ks)`` in the lighting colour space. Plain Python on 3-tuples:
    this runs on every ``update`` (a light moved every frame), where NumPy's
    per-call overhead on 3 elements dominated.
    """
    linear = color_space == "linear"
    coeffs = _in_space(material, color_space)
    _, kd, ks = coeffs
    out = []
    la = [0.0, 0.0, 0.0]
    for n, light in enumerate(lights):
        i = light.intensity
        a = _decoded(light.La) if linear else light.La
        la[0] += i * a[0]
        la[1] += i * a[1]
        la[2] += i * a[2]
        if isinstance(light, AmbientLight):
            continue
        att = getattr(light, "attenuation", None)
        if att is not None and not _varying_attenuation(light):
            i = i / att[0]  # constant attenuation: 1/a0 (a0 > 0 here: not all zero)
        d = tuple(i * c for c in (_decoded(light.Ld) if linear else light.Ld))
        sp = tuple(i * c for c in (_decoded(light.Ls) if linear else light.Ls))
        if any(k * c for k, c in zip(kd, d)) or any(k * c for k, c in zip(ks, sp)):
            out.append((light, d, sp, n))
    return out, tuple(la), coeffs


def contributing_lights(material, lights) -> list:
    """The point, spot and directional lights that add diffuse or specular light, in order.

    Their uniforms are numbered by position in this list (``lm_light{i}_...``).
    """
    return [light for light, *_ in _scene_lights(as_material(material), as_lights(lights))[0]]


def variant_key(material, lights, shading: str = "phong", *, loop: str = DEFAULT_LOOP,
                color_space: str = "srgb", vtk_material: bool = False, shadow_index=None) -> VariantKey:
    """The variant a material, lights and shading mode need.

    Parameters
    ----------
    material, lights, shading, loop, color_space
        As for :func:`plan`.
    vtk_material, shadow_index
        As for :func:`plan`.

    Examples
    --------
    >>> import lightmodel as lm
    >>> k = variant_key(lm.Material(diffuse=0.8), [lm.AmbientLight(0.1), lm.PointLight((0, 0, 5))])
    >>> k.lights, k.ambient, k.diffuse, k.specular
    (('point',), False, True, False)

    Spot lights and attenuation that varies with distance get their own code:

    >>> k = variant_key(lm.Material(), [lm.SpotLight((0, 0, 5), (0, 0, -1)),
    ...                                 lm.PointLight((0, 0, 5), attenuation=(1, 0.2, 0))])
    >>> k.lights, k.attenuated
    (('spot', 'point'), (1,))
    """
    return plan(material, lights, shading, loop=loop, color_space=color_space, vtk_material=vtk_material,
                shadow_index=shadow_index)[0]


def _key_of(plan, shading, loop, color_space="srgb", vtk_material=False, shadow_index=None) -> VariantKey:
    used, la, (ka, kd, ks) = plan
    shadows = ()
    if shadow_index is not None and shading != "gouraud":
        shadows = tuple(int(shadow_index[n]) if shadow_index[n] is not None else -1 for *_, n in used)
        if not any(j >= 0 for j in shadows):
            shadows = ()
    return VariantKey(
        shading=shading,
        lights=tuple(light.kind for light, *_ in used),
        # VTK's ambientColor also carries what VTK mixes into it (surface edges), whatever ka is
        ambient=any(la) if vtk_material else any(k * a for k, a in zip(ka, la)),
        diffuse=any(kd) and any(any(d) for _, d, _, _ in used),
        specular=any(ks) and any(any(s) for _, _, s, _ in used),
        loop=loop,
        shared_colour=all(d == s for _, d, s, _ in used),
        attenuated=tuple(i for i, (light, *_) in enumerate(used) if _varying_attenuation(light)),
        color_space=color_space,
        vtk_material=vtk_material,
        shadows=shadows,
    )


def plan(material, lights, shading: str = "phong", *, loop: str = DEFAULT_LOOP, color_space: str = "srgb",
         vtk_material: bool = False, shadow_index=None):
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
        See :class:`VariantKey`.
    shadow_index : sequence of int or None, optional
        For each of ``lights``, its index among the renderer's lights (None or
        -1: it casts no shadow). None: no shadows.

    Returns
    -------
    tuple
        ``(VariantKey, dict of uniform values, list of lights)``.
    """
    material = as_material(material)
    lights = as_lights(lights)
    if shading not in SHADINGS:
        raise ValueError(f"shading must be one of {', '.join(map(repr, SHADINGS))}, got {shading!r}")
    _check_color_space(color_space)
    if shadow_index is not None and len(shadow_index) != len(lights):
        raise ValueError(f"shadow_index must give one index per light ({len(lights)}), got {len(shadow_index)}")
    p = _scene_lights(material, lights, color_space)
    key = _key_of(p, shading, loop, color_space, vtk_material, shadow_index)
    return key, _values_of(material, p, key), [light for light, *_ in p[0]]


def uniform_values(material, lights, key: VariantKey) -> dict:
    """Uniform values that follow from the material and lights alone.

    Light vectors (``lm_light{i}_vec``: the position, or the unit vector
    towards the light, in view coordinates), spot axes (``lm_light{i}_axis``),
    the normal matrix and the projection flag change with the camera and are
    set per render by the backend; everything else is here (in the key's
    colour space). The caller uploads only the names the
    variant declares (see :func:`assemble`).

    Returns
    -------
    dict
        name -> float or 3-tuple.
    """
    return _values_of(material, _scene_lights(as_material(material), as_lights(lights), key.color_space), key)


#: How lights reach the shader: one uniform array of mat4 per group of lights, so that the
#: source and the number of uniforms do not grow with the light count (a fixed-count loop per
#: group). Columns (GLSL ``m[0]`` .. ``m[3]``), in view coordinates:
#:
#: ``lm_dir[k]``   directional: m[0].xyz unit vector towards the light (per render);
#:                 m[1].rgb Ld·i; m[2].rgb Ls·i.
#: ``lm_pt[k]``    point, constant attenuation (folded into the colours): m[0].xyz position
#:                 (per render); m[1], m[2] as above.
#: ``lm_fo[2k]``   point and spot lights with per-point fall-off: m[0].xyz position (per
#:                 render), m[0].w cos(cone angle) (-2: no cone); m[1].rgb Ld·i, m[1].w the spot
#:                 exponent (0: no cone); m[2].rgb Ls·i; m[3].xyz attenuation (a0, a1, a2).
#: ``lm_fo[2k+1]`` m[0].xyz the spot axis (per render).
LAYOUT = {"dir": ("directional", 1), "pt": ("point", 1), "fo": ("fall-off", 2)}


def light_groups(key: VariantKey) -> dict:
    """The lights of a variant by uniform array: ``{"dir": [i, ...], "pt": [...], "fo": [...]}``
    (indices into ``key.lights``, in order; see :data:`LAYOUT`)."""
    groups: dict = {"dir": [], "pt": [], "fo": []}
    for i, kind in enumerate(key.lights):
        groups["dir" if kind == "directional" else "fo" if key.falloff(i) else "pt"].append(i)
    return groups


def _values_of(material, plan, key) -> dict:
    used, la, (ka, kd, ks) = plan
    vals = {
        "lm_ka": tuple(ka),
        "lm_kd": tuple(kd),
        "lm_ks": tuple(ks),
        "lm_La": la,
        "lm_kaLa": tuple(k * a for k, a in zip(ka, la)),
        # a positive ns must stay positive in float32 (0 would mean 0^0 = 1)
        "lm_ns": float(material.ns) if material.ns == 0 else max(float(material.ns), float(np.finfo(np.float32).tiny)),
    }
    for group, idx in light_groups(key).items():
        if not idx:
            continue
        per = LAYOUT[group][1]
        m = np.zeros((len(idx) * per, 4, 4))  # [matrix, column, row]
        for k, i in enumerate(idx):
            light, d, sp, _ = used[i]
            col = m[k * per]
            col[1, :3], col[2, :3] = d, sp
            if group == "fo":
                col[0, 3], col[1, 3] = -2.0, 0.0  # no cone: the spot factor is 1
                col[3, :3] = light.attenuation if i in key.attenuated else (1.0, 0.0, 0.0)
                if key.lights[i] == "spot":
                    # (cos(cone angle), exponent): the cut-off compared with cos directly
                    col[0, 3], col[1, 3] = float(np.cos(np.radians(light.cone_angle))), float(light.exponent)
        vals[f"lm_{group}"] = m
    return vals


def light_uniform(values: dict, key: VariantKey, i: int) -> dict:
    """Light ``i``'s static values as the shader sees them: ``Ld``, ``Ls`` and, with fall-off,
    ``att`` and ``cone`` (cos(cone angle), exponent; (-2, 0) without a cone)."""
    for group, idx in light_groups(key).items():
        if i in idx:
            m = values[f"lm_{group}"][idx.index(i) * LAYOUT[group][1]]
            out = {"Ld": tuple(m[1, :3]), "Ls": tuple(m[2, :3])}
            if group == "fo":
                out.update(att=tuple(m[3, :3]), cone=(m[0, 3], m[1, 3]))
            return out
    raise IndexError(f"light {i} is not in the variant ({len(key.lights)} lights)")


# --------------------------------------------------------------------------- assembly
@dataclasses.dataclass(frozen=True)
class Replacement:
    """One shader replacement: ``(stage, tag, code, replace_first)``."""

    stage: str  # "vertex" | "fragment" | "geometry"
    tag: str
    code: str
    replace_first: bool = True


def _light_code(key: VariantKey, group: str, idx: list, *, gouraud: bool) -> str:
    """The loop (or, unrolled, the blocks) over one group's uniform array."""
    arr = f"lm_{group}"
    shadowed = any(_shadowed(key, i) for i in idx)
    if group == "dir":
        fetch = [f"    mat4 lm_m = {arr}[k];", "    L = lm_m[0].xyz;"]
    elif group == "pt":
        fetch = [f"    mat4 lm_m = {arr}[k];", "    L = lm_normalize(lm_m[0].xyz - P);"]
    else:
        fetch = [f"    mat4 lm_m = {arr}[2 * k];", "    vec3 lm_toL = lm_m[0].xyz - P;", "    L = lm_normalize(lm_toL);",
                 "    float lm_f = lm_attenuation(lm_toL, L, lm_m[3].xyz)"
                 f" * lm_spot(L, {arr}[2 * k + 1][0].xyz, vec2(lm_m[0].w, lm_m[1].w));"]
    f = "lm_f" if group == "fo" else ""
    if shadowed:
        if group == "fo":
            fetch.append(f"    lm_f *= {arr}_sh[k];")
        else:
            fetch.append(f"    float lm_f = {arr}_sh[k];")
            f = "lm_f"
    Ld = "lm_m[1].rgb"
    Ls = Ld if key.shared_colour else "lm_m[2].rgb"
    nl = f"(NdotL * {f})" if f else "NdotL"
    sp = "lm_specular(V, 2.0 * NdotL * N - L, lm_ns, lm_zero_pow)"
    if f:
        sp = f"({sp} * {f})"
    front, back = [], []
    if key.diffuse:
        front.append(f"D{'f' if gouraud else ''} += {nl} * {Ld};")
        back.append(f"Db -= {nl} * {Ld};")
    if key.specular:
        front.append(f"S{'f' if gouraud else ''} += {sp} * {Ls};")
        back.append(f"Sb += {sp} * {Ls};")
    subs = dict(fetch="\n".join(fetch), front="\n".join("      " + x for x in front),
                back="\n".join("      " + x for x in back))
    kind = LAYOUT[group][0]
    parts = []
    if shadowed:
        elems = ", ".join(f"lm_sh{i}" if _shadowed(key, i) else "1.0" for i in idx)
        parts.append(f"  float {arr}_sh[{len(idx)}] = float[{len(idx)}]({elems});\n")
    if key.loop == "unrolled":  # one block per light, its index a constant
        parts += [_chunk("light_block", what=f"light {k} of {arr}: {kind}", head="", index=f"    const int k = {k};\n",
                         **subs) for k in range(len(idx))]
    else:  # one fixed-count loop over the group's array
        parts.append(_chunk("light_block", what=f"{len(idx)} {kind} light(s): one mat4 each in {arr} (see LAYOUT)",
                            head=f"for (int k = 0; k < {len(idx)}; ++k)\n  ", index="", **subs))
    return "".join(parts)


def _shadowed(key: VariantKey, i: int) -> bool:
    """Whether light ``i`` is scaled by a shadow factor (where VTK's shadow pass runs)."""
    return bool(key.shadows) and key.shadows[i] >= 0


def _shadow_code(key: VariantKey) -> str:
    """``lm_sh<i>``: VTK's shadow factor of light i where the shadow pass computed one, else 1."""
    idx = [i for i in range(len(key.lights)) if _shadowed(key, i)]
    if not idx:
        return ""
    on = "\n".join(f"  float lm_sh{i} = factor{key.shadows[i]}.r;" for i in idx)
    off = "\n".join(f"  float lm_sh{i} = 1.0;" for i in idx)
    return f"#ifdef LM_SHADOWS\n{on}\n#else\n{off}\n#endif\n"


def _lights_code(key: VariantKey, *, gouraud: bool) -> str:
    if not key.lit:
        return "  // no diffuse or specular light in this scene"
    return "".join(_light_code(key, g, idx, gouraud=gouraud)
                   for g, idx in light_groups(key).items() if idx).rstrip("\n")


def _spec_setup(key: VariantKey) -> str:
    if not (key.lit and key.specular):
        return ""
    ns = "  float lm_ns = specularPower;  // VTK's, per fragment (the backface property's on back faces)\n" \
        if key.vtk_material else ""
    return ns + "  float lm_zero_pow = (lm_ns == 0.0) ? 1.0 : 0.0;  // the factor where V.R <= 0: 0^0 = 1\n"


def _spec_mask(key: VariantKey, names) -> str:
    """The eye exactly at the point (V = 0): specular terms drop for ns > 0 (once per fragment/vertex)."""
    if not (key.lit and key.specular):
        return ""
    lines = ["  // V = 0 (eye at the point): no specular for ns > 0; ns = 0 keeps 0^0 = 1",
             "  float lm_Vmask = (dot(V, V) > 0.0 || lm_ns == 0.0) ? 1.0 : 0.0;"]
    lines += [f"  {n} *= lm_Vmask;" for n in names]
    return "\n".join(lines) + "\n"


def _combine(key: VariantKey) -> str:
    """``c⊙(ka⊙ΣLa·i + kd⊙D) + ks⊙S`` with only the terms the variant has.

    With ``key.vtk_material`` the coefficients times the colour are VTK's own
    per-fragment ``ambientColor``, ``diffuseColor`` and ``specularColor``.
    """
    if key.vtk_material:
        ka, kd, ks, c = "ambientColor * lm_La", "diffuseColor * D", "specularColor * S", None
    else:
        ka, kd, ks, c = "lm_kaLa", "lm_kd * D", "lm_ks * S", "lm_c"
    terms = []
    inner = []
    if key.ambient:
        inner.append(ka)
    if key.lit and key.diffuse:
        inner.append(kd)
    if inner:
        terms.append(f"{c} * (" + " + ".join(inner) + ")" if c else " + ".join(inner))
    if key.lit and key.specular:
        terms.append(ks)
    return " + ".join(terms) if terms else "vec3(0.0)"


def _uniforms(key: VariantKey) -> tuple[dict, dict]:
    """Declared custom uniforms per stage: name -> GLSL type (``"mat4[n]"`` for a light array)."""
    vs, fs = {}, {}
    per_light = {f"lm_{g}": f"mat4[{len(idx) * LAYOUT[g][1]}]" for g, idx in light_groups(key).items() if idx}
    material = {}
    if key.vtk_material:
        if key.ambient:
            material["lm_La"] = "vec3"  # Σ La·i; ka⊙c is VTK's ambientColor
    else:
        if key.ambient:
            material["lm_kaLa"] = "vec3"  # ka ⊙ Σ La·i, folded on the CPU
        if key.lit and key.diffuse:
            material["lm_kd"] = "vec3"
        if key.lit and key.specular:
            material["lm_ks"] = "vec3"
    fs["lm_mirror"] = "int"  # the actor's matrix mirrors (det < 0): see glsl/mirror_fs.glsl
    vs.update(lm_nm0="vec3", lm_nm1="vec3", lm_nm2="vec3")
    if key.shading == "gouraud":
        if key.lit:
            vs.update(per_light)
            vs["lm_parallel"] = "int"
            if key.specular:
                vs["lm_ns"] = "float"
        fs.update(material)
    else:
        fs.update(material)
        fs["lm_parallel"] = "int"  # V, and the orientation of flat's face normal
        if key.lit:
            fs.update(per_light)
            if key.specular and not key.vtk_material:
                fs["lm_ns"] = "float"
    return vs, fs


def _gouraud_varyings(key: VariantKey) -> list[str]:
    names = []
    if key.lit and key.diffuse:
        names += ["lm_Df", "lm_Db"]
    if key.lit and key.specular:
        names += ["lm_Sf", "lm_Sb"]
    return names


def assemble(key: VariantKey) -> dict:
    """The replacements and uniforms of a variant.

    Returns
    -------
    dict
        ``replacements``: list of :class:`Replacement`; ``uniforms``: dict
        ``{"vertex": {name: type}, "fragment": {name: type}}``.

    Notes
    -----
    How the code meets VTK's shaders (vtkOpenGLPolyDataMapper, VTK 9.4-9.7).
    VTK builds a program in this order: replacements with ``replace_first``,
    each render pass's pre step, VTK's own code, each pass's post step, then
    the replacements without ``replace_first``. lightmodel keeps every tag it
    touches, so the passes (shadows, SSAO, depth peeling) find theirs:

    * FS ``//VTK::Light::Impl``, *after* VTK: the lighting, writing
      ``fragOutput0``. VTK's own lighting stays before it (dead code); its
      normal ``normalVCVSOutput`` (interpolated, cell, face-derived, or the
      sphere and tube impostor normal, flipped for back faces), its position
      ``vertexVC`` and, with ``vtk_material``, its colours are what lightmodel
      lights. The whole block is skipped (``LM_UNLIT``) where VTK draws the
      primitive unlit: lighting off, no light on, points or lines without
      normals. The texture code (``TCoord::Impl``) and the SSAO G-buffer come
      after it, as with VTK's lighting.
    * FS ``//VTK::Normal::Dec``: ``gl_FrontFacing`` is corrected for mirroring
      actor matrices (``glsl/mirror_fs.glsl``).
    * FS ``//VTK::Color::Impl`` (material given as uniforms): VTK's colour code
      is wrapped so that it yields the scalar colour c (``lm_c``), or 1.
    * VS ``//VTK::Light::Impl`` (after Normal::Impl and PositionVC::Impl):
      where VTK uploads point normals, they are re-transformed with
      lightmodel's normal matrix (finite for singular model-view matrices),
      and Gouraud lighting runs there.
    * Post-replacements detect what VTK emitted, as ``#define``: the unlit
      colour (``LM_UNLIT``), the view position (``LM_VERTEX_VC``), point
      normals in the VS (``LM_VS_NORMALS``), a
      geometry shader (``LM_GS``), surface edges (``LM_EDGES``) and the shadow
      pass (``LM_SHADOWS``: its ``calcShadow``).
    """
    vs_u, fs_u = _uniforms(key)
    reps: list[Replacement] = []
    common = _chunk("common")
    spec = _chunk("specular") if key.specular and key.lit else ""
    if key.lit and any(key.falloff(i) for i in range(len(key.lights))):
        spec += _chunk("falloff")  # beside the light code (VS for Gouraud, FS otherwise)
    linear = key.color_space == "linear"
    gouraud = key.shading == "gouraud"
    var = _gouraud_varyings(key) if gouraud else []

    # ---- vertex shader
    vs_dec = ["//VTK::Light::Dec", "// lightmodel", common]
    if gouraud:
        vs_dec.append("#define LM_BOTH_SIDES 1  // per vertex: N.L > 0 lights the front, N.L < 0 the back")
        vs_dec.append(spec)
        vs_dec += [f"out vec3 {v}VSOutput;" for v in var]
    vs_impl = ["#ifdef LM_VS_NORMALS",
               "  // lightmodel: normals through lm.normal_matrix of the model-view matrix",
               "  mat3 lm_NormalMatrix = mat3(lm_nm0, lm_nm1, lm_nm2);"]
    if gouraud and key.lit:
        outputs = "\n".join(f"  {v}VSOutput = {v[3:]};" for v in var)
        vs_impl.append(_chunk("gouraud_vs", lights=_lights_code(key, gouraud=True), outputs=outputs,
                              spec_mask=_spec_mask(key, ("Sf", "Sb")), spec_setup=_spec_setup(key)))
    else:
        vs_impl.append("  normalVCVSOutput = lm_NormalMatrix * normalMC;")
    vs_impl += ["#endif", "//VTK::Light::Impl"]
    reps.append(Replacement("vertex", "//VTK::Light::Dec", "\n".join(vs_dec)))
    reps.append(Replacement("vertex", "//VTK::Light::Impl", "\n".join(vs_impl)))
    reps.append(Replacement("vertex", "in vec3 normalMC;", "in vec3 normalMC;\n#define LM_VS_NORMALS 1",
                            replace_first=False))

    # ---- geometry shader (only when VTK uses one, e.g. for surface edges)
    if var:
        reps.append(Replacement("geometry", "//VTK::Light::Dec", "//VTK::Light::Dec\n" + "\n".join(
            f"in vec3 {v}VSOutput[];\nout vec3 {v}GSOutput;" for v in var)))
        reps.append(Replacement("geometry", "//VTK::Light::Impl", "//VTK::Light::Impl\n" + "\n".join(
            f"    {v}GSOutput = {v}VSOutput[i];" for v in var)))

    # ---- fragment shader
    fs_dec = ["//VTK::Light::Dec", "// lightmodel", common]
    if key.vtk_material:
        fs_dec.append("#define LM_VTK_MATERIAL 1  // ka, kd, ks, ns: VTK's per-fragment colours")
    if not gouraud:
        fs_dec.append(spec)
    if linear:
        fs_dec.append(_chunk("color_space"))
    for v in var:
        fs_dec.append(f"#ifdef LM_GS\nin vec3 {v}GSOutput;\n#define {v} {v}GSOutput\n#else\n"
                      f"in vec3 {v}VSOutput;\n#define {v} {v}VSOutput\n#endif")
    reps.append(Replacement("fragment", "//VTK::Light::Dec", "\n".join(fs_dec)))
    reps.append(Replacement("fragment", "//VTK::Normal::Dec", _chunk("mirror_fs").rstrip("\n")))
    if not key.vtk_material:
        reps.append(Replacement("fragment", "//VTK::Color::Impl",
                                _chunk("color_fs", c="lm_srgb_to_linear(diffuseColor)" if linear else "diffuseColor")))
    if key.shading == "flat":
        # VTK's scaled derivatives (as its own face normal): no underflow at tiny scene scales
        reps.append(Replacement("fragment", "//VTK::UniformFlow::Impl",
                                "#ifdef LM_VERTEX_VC\n"
                                "  float lm_dscale = 1.0 / max(length(fwidth(vertexVC.xyz)), 1e-30);\n"
                                "  vec3 lm_dPdx = dFdx(vertexVC.xyz) * lm_dscale;\n"
                                "  vec3 lm_dPdy = dFdy(vertexVC.xyz) * lm_dscale;\n"
                                "#endif\n"
                                "//VTK::UniformFlow::Impl"))
        reps.append(Replacement("fragment", "vec4 vertexVC = vertexVC", "\n#define LM_VERTEX_VC 1\n"
                                "  vec4 vertexVC = vertexVC", replace_first=False))
    encode = "  lm_rgb = lm_linear_to_srgb(clamp(lm_rgb, 0.0, 1.0));  // linear light -> sRGB, per fragment\n"
    finish = _chunk("finish_fs", encode=encode if linear else "").rstrip("\n")
    if gouraud:
        S = ("gl_FrontFacing ? lm_Sf : lm_Sb") if (key.lit and key.specular) else "vec3(0.0)"
        D = ("gl_FrontFacing ? lm_Df : lm_Db") if (key.lit and key.diffuse) else "vec3(0.0)"
        code = _chunk("gouraud_fs", D=D, S=S, combine=_combine(key), finish=finish)
    else:
        if key.shading == "flat":
            normal = ("  // flat: the face normal from screen-space derivatives, towards the viewer;\n"
                      "  // VTK's normal where there is no face (lines, points)\n"
                      "  vec3 N = lm_normalize(cross(lm_dPdx, lm_dPdy));\n"
                      "  if ((lm_parallel != 0) ? (N.z < 0.0) : (dot(N, P) > 0.0)) { N = -N; }\n"
                      "  if (dot(N, N) == 0.0) { N = lm_normalize(normalVCVSOutput); }")
        else:
            normal = "  vec3 N = lm_normalize(normalVCVSOutput);  // VTK's normal, two-sided"
        code = _chunk("phong_fs", mode=key.shading, normal=normal, lights=_lights_code(key, gouraud=False),
                      shadows=_shadow_code(key), spec_mask=_spec_mask(key, ("S",)), spec_setup=_spec_setup(key),
                      combine=_combine(key), finish=finish)
    reps.append(Replacement("fragment", "//VTK::Light::Impl", code.rstrip("\n"), replace_first=False))
    # post-replacements: react to what VTK emitted
    reps.append(Replacement("fragment", "vec4(ambientColor + diffuseColor, opacity)",
                            "vec4(ambientColor + diffuseColor, opacity)\n#define LM_UNLIT 1\n", replace_first=False))
    reps.append(Replacement("fragment", "in vec4 vertexVCGSOutput;", "in vec4 vertexVCGSOutput;\n#define LM_GS 1",
                            replace_first=False))
    reps.append(Replacement("fragment", "uniform float edgeOpacity;", "uniform float edgeOpacity;\n#define LM_EDGES 1",
                            replace_first=False))
    if key.shadows:
        reps.append(Replacement("fragment", "vec2 calcShadow(", "#define LM_SHADOWS 1\nvec2 calcShadow(",
                                replace_first=False))
    return {"replacements": reps, "uniforms": {"vertex": vs_u, "fragment": fs_u}}


def glsl(material, lights, shading: str = "phong", *, loop: str = DEFAULT_LOOP, color_space: str = "srgb") -> dict:
    """The GLSL lightmodel adds to VTK's shaders for a scene, readable.

    Parameters
    ----------
    material : Material
    lights : Light or sequence of Light
    shading : {"phong", "gouraud", "flat"}
    loop : {"unrolled", "loop"}
    color_space : {"srgb", "linear"}

    Returns
    -------
    dict
        ``{"vertex": str, "fragment": str, "geometry": str, "key": VariantKey}``:
        per stage, each replacement as a commented block
        (``// ---- <tag> (before|after VTK)`` then the code), with the
        declared custom uniforms first.

    Examples
    --------
    A diffuse-only scene compiles no specular code:

    >>> import lightmodel as lm
    >>> src = glsl(lm.Material(diffuse=0.8), [lm.DirectionalLight((0, 0, -1))])
    >>> "exp(" in src["fragment"] or "pow(" in src["fragment"]
    False
    """
    key = variant_key(material, lights, shading, loop=loop, color_space=color_space)
    a = assemble(key)
    out = {"key": key}
    for stage in ("vertex", "fragment", "geometry"):
        blocks = []
        decl = a["uniforms"].get(stage, {})
        if decl:
            blocks.append("// ---- custom uniforms (declared by VTK at //VTK::CustomUniforms::Dec)\n" + "\n".join(
                f"uniform {t.split('[')[0]} {n}{'[' + t.split('[')[1] if '[' in t else ''};" for n, t in decl.items()))
        for r in a["replacements"]:
            if r.stage == stage:
                when = "before" if r.replace_first else "after"
                blocks.append(f"// ---- {r.tag} ({when} VTK)\n{r.code}")
        out[stage] = "\n\n".join(blocks)
    return out
