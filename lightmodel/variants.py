"""Shader variants: what a scene needs compiled, and its GLSL.

Defines
-------
VariantKey
    The structure of a scene as the shader sees it: shading mode, the kinds
    of the lights in order (point, spot, directional), which lights fade with
    distance, which terms (ambient, diffuse, specular) exist, the colour space
    lighting happens in, whether lights are unrolled or looped, and which specular form (GLSL's
    ``pow``, or the precise one where the shininess needs it). Two scenes with the same key
    share one program; changing values (a light moving, kd, shininess,
    intensity) only changes uniforms.
variant_key
    The key of a material, lights and shading mode.
defines
    The key as the templates see it: ``#define LM_...`` names and counts.
assemble, glsl
    The shader replacements of a key, assembled from the templates in
    ``lightmodel/glsl``; :func:`glsl` returns them as readable sources
    (exported as ``lightmodel.glsl``).
UNIFORMS, uniform_values
    The custom uniforms (name, type, stage, when a variant has them), and the
    values of those that depend on the material and lights only (the
    view-dependent ones are computed per render by the backend).

Design (after three.js's shader chunks): a program is built
per *lighting shape*. The key becomes ``#define``s (:func:`defines`); the
templates hold all the GLSL, every branch under ``#if`` on those names, and
Python fills only names and counts (``${name}``), expands ``#include <chunk>``
and repeats the light block per light array (per light, unrolled). The
conditionals on the key's names are evaluated at assembly, so code for a term
exists only if the term can be non-zero (no specular code, no ``exp`` or
``log``, when every ks·Ls·intensity is zero); those on what VTK emitted
(``LM_UNLIT``, ``LM_GS``, ...) are left to the GLSL compiler. Every value is a
uniform, and :data:`UNIFORMS` declares them with conditions on the same
defines.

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
import re
from collections.abc import Mapping, Sequence
from functools import lru_cache
from pathlib import Path
from string import Template
from typing import Any, TypedDict, cast

import numpy as np

from .options import COLOR_SPACES, DRAWN_SHADINGS, check_choice
from .scene import AmbientLight, Light, Material, PointLight, SpotLight, as_lights, as_material
from .tolerance import needs_precise_specular

__all__ = ["VariantKey", "variant_key", "plan", "contributing_lights", "defines", "DEFINE_NAMES", "assemble",
           "Assembly", "glsl", "uniform_values", "UNIFORMS", "Uniform", "SHADINGS", "Replacement", "COLOR_SPACES",
           "LIGHT_KINDS", "LAYOUT", "light_groups", "light_uniform"]

#: The shading modes the shader backend implements (``"vtk"``: per fragment with VTK's own normal).
SHADINGS = DRAWN_SHADINGS

#: Light kinds a variant can hold (ambient lights only add to a uniform).
LIGHT_KINDS = ("point", "spot", "directional")

_GLSL_DIR = Path(__file__).with_name("glsl")

#: An RGB triple (plain floats: this runs per update, where NumPy's overhead on 3 elements dominates).
RGB = tuple[float, ...]
#: A contributing light: (light, Ld·i, Ls·i, its position in the scene's lights).
_Used = tuple[Light, RGB, RGB, int]
#: What _scene_lights finds: the contributing lights, Σ La·i and (ka, kd, ks) in the lighting colour space.
_Plan = tuple[list[_Used], RGB, tuple[RGB, RGB, RGB]]
#: Uniform values by name: floats, RGB tuples, light arrays (n, 4, 4) as [matrix, column, row].
Values = dict[str, Any]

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
    precise_specular : bool
        The specular factor from ``log2`` via a series near the peak and
        ``exp2`` (``LM_SPECULAR_PRECISE``), instead of GLSL's ``pow``: chosen
        where ``pow`` may err by more than half a display level at the
        highlight's peak (:func:`lightmodel.tolerance.needs_precise_specular`,
        from ns ≈ 5000 on). Measured on llvmpipe (callgrind, instructions per
        frame, 10k-vertex sphere at 300x300, 8 lights): Phong's shading cost
        1.026 of VTK's with the precise form, 1.018 with ``pow``.
    """

    shading: str
    lights: tuple[str, ...]
    ambient: bool
    diffuse: bool
    specular: bool
    loop: str = DEFAULT_LOOP
    shared_colour: bool = True
    attenuated: tuple[int, ...] = ()
    color_space: str = "srgb"
    vtk_material: bool = False
    shadows: tuple[int, ...] = ()
    precise_specular: bool = False

    def __post_init__(self) -> None:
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
def _decoded(rgb: tuple[float, ...]) -> RGB:
    """sRGB display values -> linear light, clipped to [0, 1] (as ``lightmodel.model``'s linear path)."""
    from .color import srgb_to_linear

    return tuple(float(c) for c in np.clip(srgb_to_linear(np.asarray(rgb, dtype=float)), 0.0, 1.0))


def _check_color_space(color_space: str) -> None:
    check_choice(color_space, "color_space", COLOR_SPACES)


def _in_space(material: Material, color_space: str) -> tuple[RGB, RGB, RGB]:
    """The material's coefficients (ka, kd, ks) in the colour space lighting happens in."""
    if color_space == "linear":
        return _decoded(material.ka), _decoded(material.kd), _decoded(material.ks)
    return material.ka, material.kd, material.ks


def _varying_attenuation(light: Light) -> bool:
    att = getattr(light, "attenuation", None)
    return att is not None and (att[1] != 0.0 or att[2] != 0.0)


def _scene_lights(material: Material, lights: Sequence[Light], color_space: str = "srgb") -> _Plan:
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
    out: list[_Used] = []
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


def contributing_lights(material: Material, lights: Light | Sequence[Light]) -> list[Light]:
    """The point, spot and directional lights that add diffuse or specular light, in order.

    Their positions in this list are their indices in the key's ``lights`` (see :func:`light_groups`).
    """
    return [light for light, *_ in _scene_lights(as_material(material), as_lights(lights))[0]]


def variant_key(material: Material, lights: Light | Sequence[Light], shading: str = "phong", *,
                loop: str = DEFAULT_LOOP, color_space: str = "srgb", vtk_material: bool = False,
                shadow_index: Sequence[int | None] | None = None) -> VariantKey:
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


def _precise_specular(ns: float, vtk_material: bool) -> bool:
    """The specular form a shininess needs. With ``vtk_material`` ns is VTK's ``specularPower``,
    which vtkProperty clamps to [0, 128]: ``pow`` is always precise enough there."""
    return not vtk_material and needs_precise_specular(ns)


def _key_of(plan: _Plan, shading: str, loop: str, color_space: str = "srgb", vtk_material: bool = False,
            shadow_index: Sequence[int | None] | None = None, ns: float = 0.0) -> VariantKey:
    used, la, (ka, kd, ks) = plan
    specular = any(ks) and any(any(s) for _, _, s, _ in used)
    shadows: tuple[int, ...] = ()
    if shadow_index is not None and shading != "gouraud":
        shadows = tuple(-1 if (j := shadow_index[n]) is None else int(j) for *_, n in used)
        if not any(j >= 0 for j in shadows):
            shadows = ()
    return VariantKey(
        shading=shading,
        lights=tuple(light.kind for light, *_ in used),
        # VTK's ambientColor also carries what VTK mixes into it (surface edges), whatever ka is
        ambient=any(la) if vtk_material else any(k * a for k, a in zip(ka, la)),
        diffuse=any(kd) and any(any(d) for _, d, _, _ in used),
        specular=specular,
        loop=loop,
        shared_colour=all(d == s for _, d, s, _ in used),
        attenuated=tuple(i for i, (light, *_) in enumerate(used) if _varying_attenuation(light)),
        color_space=color_space,
        vtk_material=vtk_material,
        shadows=shadows,
        precise_specular=specular and _precise_specular(ns, vtk_material),
    )


def plan(material: Material, lights: Light | Sequence[Light], shading: str = "phong", *, loop: str = DEFAULT_LOOP,
         color_space: str = "srgb", vtk_material: bool = False,
         shadow_index: Sequence[int | None] | None = None) -> tuple[VariantKey, Values, list[Light]]:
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
    key = _key_of(p, shading, loop, color_space, vtk_material, shadow_index, material.ns)
    return key, _values_of(material, p, key), [light for light, *_ in p[0]]


def uniform_values(material: Material, lights: Light | Sequence[Light], key: VariantKey) -> Values:
    """Uniform values that follow from the material and lights alone.

    Light vectors (column 0 of the light arrays: the position, or the unit
    vector towards the light, in view coordinates), spot axes, the normal
    matrix, the mirror and projection flags change with the camera and are set
    per render by the backend (``per_render`` in :data:`UNIFORMS`); everything
    else is here (in the key's colour space). The caller uploads only the names
    the variant declares (see :func:`assemble`).

    Returns
    -------
    dict
        name -> float, 3-tuple or light array (see :data:`LAYOUT`).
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


def light_groups(key: VariantKey) -> dict[str, list[int]]:
    """The lights of a variant by uniform array: ``{"dir": [i, ...], "pt": [...], "fo": [...]}``
    (indices into ``key.lights``, in order; see :data:`LAYOUT`)."""
    groups: dict[str, list[int]] = {"dir": [], "pt": [], "fo": []}
    for i, kind in enumerate(key.lights):
        groups["dir" if kind == "directional" else "fo" if key.falloff(i) else "pt"].append(i)
    return groups


def _values_of(material: Material, plan: _Plan, key: VariantKey) -> Values:
    """The static values of :data:`UNIFORMS` (those not ``per_render``); the light arrays with
    their per-render columns (light vectors, spot axes) left zero."""
    used, la, (ka, kd, ks) = plan
    vals: Values = {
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
                point = cast(PointLight, light)  # the fall-off group holds point and spot lights only
                col[3, :3] = point.attenuation if i in key.attenuated else (1.0, 0.0, 0.0)
                if key.lights[i] == "spot":
                    spot = cast(SpotLight, light)
                    # (cos(cone angle), exponent): the cut-off compared with cos directly
                    col[0, 3], col[1, 3] = float(np.cos(np.radians(spot.cone_angle))), float(spot.exponent)
        vals[f"lm_{group}"] = m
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


# --------------------------------------------------------------------------- defines
#: Every name :func:`defines` can give a key, flags first (defined or absent), then the counts
#: (always defined) and the shadow-factor lists. Conditions on these names alone are evaluated
#: when a variant is assembled; every other ``#if`` (VTK's markers) is left to the GLSL compiler.
DEFINE_NAMES = ("LM_SHADING_VTK", "LM_SHADING_PHONG", "LM_SHADING_GOURAUD", "LM_SHADING_FLAT", "LM_LIT",
                "LM_AMBIENT", "LM_DIFFUSE", "LM_SPECULAR", "LM_SPECULAR_PRECISE", "LM_LOOP", "LM_SHARED_COLOUR", "LM_LINEAR",
                "LM_VTK_MATERIAL", "LM_N_DIR", "LM_N_PT", "LM_N_FO", "LM_SH_DIR", "LM_SH_PT", "LM_SH_FO")


def defines(key: VariantKey) -> dict[str, int | str]:
    """The ``#define``s of a variant: its key as the templates in ``lightmodel/glsl`` see it.

    ========================  ==================================================================
    ``LM_SHADING_<MODE>``     the shading mode (``VTK``, ``PHONG``, ``GOURAUD``, ``FLAT``)
    ``LM_LIT``                some light adds diffuse or specular light
    ``LM_AMBIENT``            the ambient term exists (``key.ambient``)
    ``LM_DIFFUSE``            the diffuse term exists (lit)
    ``LM_SPECULAR``           the specular term exists (lit)
    ``LM_SPECULAR_PRECISE``   the precise specular form (``key.precise_specular``); absent: ``pow``
    ``LM_LOOP``               fixed-count loops over the light arrays (absent: unrolled); lit only
    ``LM_SHARED_COLOUR``      every light has Ld == Ls; only where there is specular light
    ``LM_LINEAR``             ``color_space="linear"``
    ``LM_VTK_MATERIAL``       ka, kd, ks, ns are VTK's per-fragment colours
    ``LM_N_DIR|PT|FO``        lights per uniform array (:data:`LAYOUT`): directional, point with
                              constant attenuation, point or spot with fall-off (0 when unlit)
    ``LM_SH_DIR|PT|FO``       per light of that array, VTK's shadow factor
                              (``LM_SHADOW_FACTOR(factor<j>)``) or ``1.0``; absent without shadows
    ========================  ==================================================================

    Flags are ``1`` or absent (tested with ``defined``), counts always present. A name appears
    only where it changes the code, so two keys with the same defines share one program. Spot
    lights and attenuated point lights share the fall-off array: which is which is a value (the
    cone), not structure. Stage-local names (``LM_BOTH_SIDES``, Gouraud's vertex shader) and the
    markers of what VTK emitted (``LM_UNLIT``, ``LM_GS``, ...) are defined in the templates and
    by post-replacements (:func:`assemble`).

    Examples
    --------
    >>> import lightmodel as lm
    >>> d = defines(variant_key(lm.Material(diffuse=0.8), [lm.DirectionalLight((0, 0, -1))]))
    >>> {n: v for n, v in d.items() if n.startswith("LM_N_")}, "LM_SPECULAR" in d
    ({'LM_N_DIR': 1, 'LM_N_PT': 0, 'LM_N_FO': 0}, False)
    """
    lit = key.lit
    flags = {
        f"LM_SHADING_{key.shading.upper()}": True,
        "LM_LIT": lit,
        "LM_AMBIENT": key.ambient,
        "LM_DIFFUSE": lit and key.diffuse,
        "LM_SPECULAR": lit and key.specular,
        "LM_SPECULAR_PRECISE": lit and key.specular and key.precise_specular,
        "LM_LOOP": lit and key.loop == "loop",
        "LM_SHARED_COLOUR": lit and key.specular and key.shared_colour,
        "LM_LINEAR": key.color_space == "linear",
        "LM_VTK_MATERIAL": key.vtk_material,
    }
    out: dict[str, int | str] = {name: 1 for name, on in flags.items() if on}
    groups = light_groups(key)
    for group, idx in groups.items():
        out[f"LM_N_{group.upper()}"] = len(idx) if lit else 0
    for group, idx in groups.items():
        if any(_shadowed(key, i) for i in idx):
            out[f"LM_SH_{group.upper()}"] = ", ".join(
                f"LM_SHADOW_FACTOR(factor{key.shadows[i]})" if _shadowed(key, i) else "1.0" for i in idx)
    return out


def _shadowed(key: VariantKey, i: int) -> bool:
    """Whether light ``i`` is scaled by a shadow factor (where VTK's shadow pass runs)."""
    return bool(key.shadows) and key.shadows[i] >= 0


_DIRECTIVE = re.compile(r"^[ \t]*#[ \t]*(if|ifdef|ifndef|elif|else|endif)\b(.*)$")
_INCLUDE = re.compile(r"^[ \t]*#include <(\w+)>[ \t]*$", re.MULTILINE)
_TOKEN = re.compile(r"\s*(?:(\d+)|([A-Za-z_]\w*)|(&&|\|\||==|!=|<=|>=|[<>!()]))")


def _tokens(expr: str) -> list[str]:
    out, pos, expr = [], 0, expr.strip()
    while pos < len(expr):
        m = _TOKEN.match(expr, pos)
        if m is None or m.end() == pos:
            raise ValueError(f"cannot read the #if condition {expr!r} at {expr[pos:]!r}")
        out.append(m.group(0).strip())
        pos = m.end()
    return out


def _names(expr: str) -> set[str]:
    return {t for t in _tokens(expr) if t[0].isalpha() or t[0] == "_"} - {"defined"}


def _evaluate(expr: str, defs: Mapping[str, int | str]) -> bool:
    """A preprocessor condition (``defined``, ``!``, ``&&``, ``||``, comparisons, integers) on ``defs``.

    As the GLSL preprocessor: a name outside ``defined`` must be defined, as an integer.
    """
    toks = _tokens(expr)
    pos = 0

    def peek() -> str | None:
        return toks[pos] if pos < len(toks) else None

    def take(want: str | None = None) -> str:
        nonlocal pos
        t = peek()
        if t is None or (want is not None and t != want):
            raise ValueError(f"#if {expr}: expected {want or 'more'} at token {pos}")
        pos += 1
        return t

    def primary() -> int:
        t = take()
        if t == "(":
            v = either()
            take(")")
            return v
        if t == "!":
            return int(not primary())
        if t == "defined":
            paren = peek() == "("
            if paren:
                take("(")
            name = take()
            if paren:
                take(")")
            return int(name in defs)
        if t.isdigit():
            return int(t)
        if t not in defs:
            raise ValueError(f"#if {expr}: {t} is not defined (test it with defined({t}))")
        return int(defs[t])

    def compare() -> int:
        v = primary()
        ops = {"==": int.__eq__, "!=": int.__ne__, "<": int.__lt__, ">": int.__gt__, "<=": int.__le__,
               ">=": int.__ge__}
        while peek() in ops:
            op = ops[take()]
            v = int(op(v, primary()))
        return v

    def both() -> int:
        v = compare()
        while peek() == "&&":
            take()
            v = int(compare() and v)
        return v

    def either() -> int:
        v = both()
        while peek() == "||":
            take()
            v = int(both() or v)
        return v

    v = either()
    if peek() is not None:
        raise ValueError(f"#if {expr}: unexpected {peek()!r}")
    return bool(v)


@dataclasses.dataclass
class _Conditional:
    """One ``#if`` ... ``#endif``: its branches as (directive line, condition, body)."""

    branches: list[tuple[str, str, list[str | _Conditional]]]
    end: str = ""


def _condition(directive: str, rest: str) -> str:
    rest = rest.split("//")[0].strip()
    return {"ifdef": f"defined({rest})", "ifndef": f"!defined({rest})", "else": "1"}.get(directive, rest)


def _resolve(text: str, defs: Mapping[str, int | str]) -> str:
    """Evaluate the conditionals of ``text`` that test only the key's names (:data:`DEFINE_NAMES`).

    Those keep their taken branch and lose the rest, so the source holds only this variant's
    code; a conditional that tests any other name (VTK's markers) stays for the GLSL compiler,
    with its branches resolved inside. The result means what ``text`` means under ``defs``.
    """
    root: list[str | _Conditional] = []
    bodies = [root]
    open_: list[_Conditional] = []
    for line in text.split("\n"):
        m = _DIRECTIVE.match(line)
        if m is None:
            bodies[-1].append(line)
            continue
        directive, cond = m.group(1), _condition(m.group(1), m.group(2))
        if directive in ("if", "ifdef", "ifndef"):
            block = _Conditional([(line, cond, [])])
            bodies[-1].append(block)
            open_.append(block)
        elif not open_:
            raise ValueError(f"#{directive} without #if: {line!r}")
        elif directive == "endif":
            open_.pop().end = line
            bodies.pop()
            continue
        else:
            open_[-1].branches.append((line, cond, []))
            bodies.pop()
        bodies.append(open_[-1].branches[-1][2])
    if open_:
        raise ValueError(f"unterminated {open_[-1].branches[0][0]!r}")
    out: list[str] = []

    def emit(nodes: list[str | _Conditional]) -> None:
        for node in nodes:
            if isinstance(node, str):
                out.append(node)
            elif all(_names(c) <= set(DEFINE_NAMES) for _, c, _ in node.branches):
                for _, c, body in node.branches:
                    if _evaluate(c, defs):
                        emit(body)
                        break
            else:
                for line, _, body in node.branches:
                    out.append(line)
                    emit(body)
                out.append(node.end)

    emit(root)
    return "\n".join(out)


def _define_lines(defs: Mapping[str, int | str]) -> str:
    return "// the variant (lightmodel.variants.defines)\n" + "\n".join(f"#define {n} {v}" for n, v in defs.items())


def _expand(name: str, subs: Mapping[str, object]) -> str:
    """Template ``name`` with its ``${...}`` names filled and its ``#include <chunk>`` lines expanded."""
    text = _template(name).substitute(subs)
    return _INCLUDE.sub(lambda m: _expand(m.group(1), subs).rstrip("\n"), text)


# --------------------------------------------------------------------------- uniforms
@dataclasses.dataclass(frozen=True)
class Uniform:
    """One custom uniform: its GLSL type, its stage and when a variant has it.

    ``stage`` ``"light"`` is where the lights are summed: the vertex shader for Gouraud, the
    fragment shader otherwise. ``when`` is a condition on :func:`defines`, as in the templates
    (empty: always). ``per_render``: set by the backend before each render (view-dependent);
    the others come from :func:`uniform_values`. The light arrays' type ``mat4[]`` gets its
    length from the array's light count and :data:`LAYOUT`.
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
    Uniform("lm_mirror", "int", "fragment", per_render=True),  # the actor's matrix mirrors: glsl/mirror_fs.glsl
    Uniform("lm_La", "vec3", "fragment", "defined(LM_VTK_MATERIAL) && defined(LM_AMBIENT)"),  # Σ La·i
    Uniform("lm_kaLa", "vec3", "fragment", "!defined(LM_VTK_MATERIAL) && defined(LM_AMBIENT)"),  # ka ⊙ Σ La·i
    Uniform("lm_kd", "vec3", "fragment", "!defined(LM_VTK_MATERIAL) && defined(LM_DIFFUSE)"),
    Uniform("lm_ks", "vec3", "fragment", "!defined(LM_VTK_MATERIAL) && defined(LM_SPECULAR)"),
    # V, and the orientation of flat's face normal
    Uniform("lm_parallel", "int", "light", "defined(LM_LIT) || !defined(LM_SHADING_GOURAUD)", per_render=True),
    Uniform("lm_dir", "mat4[]", "light", "LM_N_DIR > 0"),  # the light arrays: LAYOUT
    Uniform("lm_pt", "mat4[]", "light", "LM_N_PT > 0"),
    Uniform("lm_fo", "mat4[]", "light", "LM_N_FO > 0"),
    Uniform("lm_ns", "float", "light", "defined(LM_SPECULAR) && !defined(LM_VTK_MATERIAL)"),
)


def _uniforms(key: VariantKey, defs: Mapping[str, int | str]) -> dict[str, dict[str, str]]:
    """Declared custom uniforms per stage: name -> GLSL type (``"mat4[n]"`` for a light array)."""
    out: dict[str, dict[str, str]] = {"vertex": {}, "fragment": {}}
    light_stage = "vertex" if key.shading == "gouraud" else "fragment"
    for u in UNIFORMS:
        if u.when and not _evaluate(u.when, defs):
            continue
        typ = u.type
        if typ == "mat4[]":
            group = u.name[3:]
            typ = f"mat4[{int(defs[f'LM_N_{group.upper()}']) * LAYOUT[group][1]}]"
        out[light_stage if u.stage == "light" else u.stage][u.name] = typ
    return out


# --------------------------------------------------------------------------- assembly
@dataclasses.dataclass(frozen=True)
class Replacement:
    """One shader replacement: ``(stage, tag, code, replace_first)``."""

    stage: str  # "vertex" | "fragment" | "geometry"
    tag: str
    code: str
    replace_first: bool = True


@dataclasses.dataclass(frozen=True)
class _Part:
    """A replacement of :func:`assemble`: a template at a tag, or a marker.

    A marker (``define`` set) is a post-replacement that defines a name where VTK emitted
    ``tag``: after it, or before it (``before``). ``when``: a condition on :func:`defines`.
    """

    stage: str
    tag: str
    template: str = ""
    replace_first: bool = True
    when: str = ""
    define: str = ""
    before: bool = False

    def code(self, subs: Mapping[str, object]) -> str:
        if self.define:
            line = f"#define {self.define} 1"
            return f"\n{line}\n{self.tag}" if self.before else f"{self.tag}\n{line}\n"
        return _expand(self.template, subs).rstrip("\n")


_GOURAUD_LIT = "defined(LM_SHADING_GOURAUD) && defined(LM_LIT)"

#: What :func:`assemble` adds to VTK's shaders, in order (see its notes).
_PARTS = (
    _Part("vertex", "//VTK::Light::Dec", "light_dec_vs"),
    _Part("vertex", "//VTK::Light::Impl", "light_impl_vs"),
    _Part("vertex", "in vec3 normalMC;", replace_first=False, define="LM_VS_NORMALS"),
    _Part("geometry", "//VTK::Light::Dec", "gouraud_gs_dec", when=_GOURAUD_LIT),
    _Part("geometry", "//VTK::Light::Impl", "gouraud_gs_impl", when=_GOURAUD_LIT),
    _Part("fragment", "//VTK::Light::Dec", "light_dec_fs"),
    _Part("fragment", "//VTK::Normal::Dec", "mirror_fs"),
    _Part("fragment", "//VTK::Color::Impl", "color_fs", when="!defined(LM_VTK_MATERIAL)"),
    _Part("fragment", "//VTK::UniformFlow::Impl", "flat_fs", when="defined(LM_SHADING_FLAT)"),
    _Part("fragment", "vec4 vertexVC = vertexVC", replace_first=False, when="defined(LM_SHADING_FLAT)",
          define="LM_VERTEX_VC", before=True),
    _Part("fragment", "//VTK::Light::Impl", "light_impl_fs", replace_first=False),
    _Part("fragment", "vec4(ambientColor + diffuseColor, opacity)", replace_first=False, define="LM_UNLIT"),
    _Part("fragment", "in vec4 vertexVCGSOutput;", replace_first=False, define="LM_GS"),
    _Part("fragment", "uniform float edgeOpacity;", replace_first=False, define="LM_EDGES"),
    _Part("fragment", "vec2 calcShadow(", replace_first=False, define="LM_SHADOWS", before=True,
          when="defined(LM_SH_DIR) || defined(LM_SH_PT) || defined(LM_SH_FO)"),
)


def _lights_code(key: VariantKey, defs: Mapping[str, int | str]) -> str:
    """The light blocks (``glsl/light_block.glsl``): one per array, or, unrolled, one per light."""
    front = ("Df", "Sf") if key.shading == "gouraud" else ("D", "S")
    blocks = []
    for group, (kind, _) in LAYOUT.items():
        n = int(defs[f"LM_N_{group.upper()}"])
        for k in range(n if key.loop == "unrolled" else min(n, 1)):
            blocks.append(_expand("light_block", dict(group=group, kind=kind, n=n, k=k, D=front[0],
                                                      S=front[1])))
    return "".join(blocks).rstrip("\n")


class Assembly(TypedDict):
    """What :func:`assemble` returns."""

    replacements: list[Replacement]
    uniforms: dict[str, dict[str, str]]


def assemble(key: VariantKey) -> Assembly:
    """The replacements and uniforms of a variant.

    Returns
    -------
    dict
        ``replacements``: list of :class:`Replacement`; ``uniforms``: dict
        ``{"vertex": {name: type}, "fragment": {name: type}}``.

    Notes
    -----
    How the code is made. The templates in ``lightmodel/glsl`` hold all of it,
    every branch under ``#if`` on the key's :func:`defines`; Python fills only
    names and counts (``${name}``), expands ``#include <chunk>`` lines and
    repeats the light block per array (per light, unrolled). The defines are
    written at the top of each stage's ``//VTK::Light::Dec`` (in VTK's
    templates before every other tag lightmodel uses), and the
    conditionals that test them alone are evaluated here (:func:`_resolve`),
    so the source holds only this variant's code (no specular code, no
    ``exp`` or ``log``, when there is no specular term); the conditionals on
    what VTK emitted are left to the GLSL compiler. :data:`UNIFORMS` declares
    the custom uniforms with conditions on the same defines.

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
    defs = defines(key)
    subs: dict[str, object] = {"defines": _define_lines(defs), "lights": _lights_code(key, defs), "mode": key.shading}
    reps = [Replacement(p.stage, p.tag, _resolve(p.code(subs), defs), p.replace_first)
            for p in _PARTS if not p.when or _evaluate(p.when, defs)]
    return {"replacements": reps, "uniforms": _uniforms(key, defs)}


def glsl(material: Material, lights: Light | Sequence[Light], shading: str = "phong", *, loop: str = DEFAULT_LOOP,
         color_space: str = "srgb") -> dict[str, Any]:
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

    The specular form shows as a define: GLSL's ``pow`` up to ns ≈ 5000, the precise form above
    (:func:`lightmodel.tolerance.needs_precise_specular`):

    >>> [("#define LM_SPECULAR_PRECISE 1" in glsl(lm.Material(specular=0.5, shininess=ns),
    ...                                          [lm.PointLight((0, 0, 5))])["fragment"]) for ns in (30, 1e6)]
    [False, True]
    """
    key = variant_key(material, lights, shading, loop=loop, color_space=color_space)
    a = assemble(key)
    out: dict[str, Any] = {"key": key}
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


def render_template(name: str, key: VariantKey, subs: Mapping[str, object]) -> str:
    """Template ``name`` of ``lightmodel/glsl`` for a variant, as :func:`assemble` makes each replacement.

    ``${lights}`` is the variant's light blocks and ``${mode}`` its shading; ``subs`` fills the other
    names. Chunks are included and the conditionals on the key's :func:`defines` evaluated. For other
    targets of the same templates (vtk.js pages: :mod:`lightmodel.webgl`).
    """
    defs = defines(key)
    return _resolve(_expand(name, {"lights": _lights_code(key, defs), "mode": key.shading, **subs}), defs)


def declared(uniform: Uniform, key: VariantKey) -> bool:
    """Whether a variant declares ``uniform`` (its ``when`` holds for the key's :func:`defines`)."""
    return not uniform.when or _evaluate(uniform.when, defines(key))
