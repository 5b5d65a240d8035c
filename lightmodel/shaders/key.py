"""Shader variants: what a scene needs compiled.

Defines
-------
VariantKey
    The structure of a scene as the shader sees it: shading mode, the kinds
    of the lights in order (point, spot, directional), which lights fade with
    distance, which terms (ambient, diffuse, specular) exist, the colour space
    lighting happens in, whether lights are unrolled or looped, and which specular form (GLSL's
    ``pow``, the precise one where the shininess needs it, or VTK's own arithmetic for VTK's
    material). Two scenes with the same key
    share one program; changing values (a light moving, kd, shininess,
    intensity) only changes uniforms.
variant_key, key_of
    The key of a material, lights and shading mode (of their :class:`~lightmodel.plan.LightPlan`).
defines
    The key as the templates see it: ``#define LM_...`` names and counts.
LAYOUT, light_groups
    How the lights reach the shader: one uniform array of mat4 per group.

The key derives from the same :class:`~lightmodel.plan.LightPlan` as the NumPy model: the
lights that contribute, which of them fall off per point, which terms exist.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from ..options import COLOR_SPACES, DRAWN_SHADINGS, SPECULAR_MODELS, check_choice
from ..plan import FalloffTerm, LightPlan, light_plan
from ..scene import Light, Material, as_lights, as_material
from ..tolerance import needs_precise_specular

__all__ = ["VariantKey", "variant_key", "key_of", "contributing_lights", "defines", "DEFINE_NAMES", "SHADINGS",
           "LIGHT_KINDS", "LAYOUT", "LOOPS", "DEFAULT_LOOP", "light_groups", "check_scene"]

#: The shading modes the shader backend implements (``"vtk"``: per fragment with VTK's own normal).
SHADINGS = DRAWN_SHADINGS

#: Light kinds a variant can hold (ambient lights only add to a uniform).
LIGHT_KINDS = ("point", "spot", "directional")

#: Loop styles: "unrolled" writes each light out; "loop" uses one fixed-count
#: loop per light kind over arrays built from the per-light uniforms.
LOOPS = ("unrolled", "loop")

#: Default loop style. Measured on llvmpipe (8 directional lights, 800x600,
#: CPU time with LP_NUM_THREADS=0, 9 interleaved runs): the fixed-count loop's
#: shading cost was 1.5-2 % below the unrolled code's for Phong (1.016-1.022
#: vs 1.029-1.041 of VTK's) and equal for Gouraud; the loop is also shorter.
DEFAULT_LOOP = "loop"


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
    hemispheres : int
        The number of hemisphere lights (an ambient term that depends on the normal: one
        fixed-count loop over ``lm_hemi``); they make the ambient term exist.
    specular_model : str
        The specular lobe, ``"phong"`` (V·R) or ``"blinn"`` (N·H): the material's where there
        is a specular term, else ``"phong"`` (no lobe is compiled).
    dot_specular : bool
        The specular factor as ``pow`` of the dot product itself (``LM_SPECULAR_DOT``: VTK's own
        arithmetic), instead of the form from ``|V − R|²`` that keeps float32 precise at the peak of
        tight highlights: chosen with ``vtk_material``, whose ns (VTK's ``specularPower``) vtkProperty
        clamps to 128, where rounding V·R moves the factor by under 0.01 of a display level.
        Measured on llvmpipe (callgrind, instructions per frame, 4000-vertex sphere at 200x200):
        the drop-in's shading cost 1.033 → 1.020 of VTK's at 8 lights (0.4 % of it at 1 light).
    unit_ambient : bool
        With ``vtk_material``: Σ La·i is exactly (1, 1, 1) in float32 (VTK's lights always: VTK adds
        the property's ambient colour once), so ka·La is VTK's ``ambientColor`` itself, with no
        product per fragment (``LM_UNIT_AMBIENT``; otherwise the uniform ``lm_La``). Measured as
        above: 2.2 % of VTK's cost at 1 light, 1.6 % at 8.
    backface_culling : bool
        Gouraud only: back faces are culled (the property's BackfaceCulling on, FrontfaceCulling
        off), so every face drawn is a front face as GL winds it, and each vertex is lit on one side
        (``LM_ONE_SIDE``): the outer, or the inner where the actor's matrix mirrors (``lm_mirror``,
        then in the vertex stage too). Both sides are summed otherwise, for a back face may show.
        Measured on llvmpipe (callgrind, 1e6-vertex sphere at 800x600, 10 vertices per covered
        pixel, culled): Gouraud's shading cost 1.041 → 1.001 of VTK's at 1 light, 1.139 → 1.063 at 8
        (the back sums' arithmetic, their three varyings per term, their set-up per triangle).
    parallel, mirror : bool
        The view as the program is compiled for: the camera's parallel projection (V is the
        view axis, not towards the eye) and a mirroring actor or view matrix (what faces the
        viewer is rasterised as a back face). They are ``#define lm_parallel`` and ``lm_mirror``
        (0 or 1), so the choices fold away; the backend compiles the variant again at the first
        render after either changes (rare: a projection switched, an actor mirrored). As uniforms
        they cost, per fragment of the drop-in (callgrind, 1e3-vertex sphere at 800x600, 1 light):
        V's choice 1.4 % and the mirror test 1.2 % of VTK's shading cost.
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
    specular_model: str = "phong"
    hemispheres: int = 0
    dot_specular: bool = False
    unit_ambient: bool = False
    backface_culling: bool = False
    parallel: bool = False
    mirror: bool = False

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
        check_choice(self.specular_model, "specular_model", SPECULAR_MODELS)
        if self.specular_model != "phong" and not self.specular:
            raise ValueError(f"specular_model={self.specular_model!r} needs a specular term (specular=True)")
        if self.vtk_material and (self.shading == "gouraud" or self.color_space != "srgb"):
            raise ValueError("vtk_material needs per-fragment shading in the srgb colour space")
        if self.dot_specular and self.precise_specular:
            raise ValueError("dot_specular and precise_specular are two specular forms: one at most")
        if self.backface_culling and self.shading != "gouraud":
            raise ValueError("backface_culling is a form of Gouraud's sides: it needs shading='gouraud'")
        if self.unit_ambient and not self.vtk_material:
            raise ValueError("unit_ambient is a form of VTK's ambient colour: it needs vtk_material")

    def falloff(self, i: int) -> bool:
        """Whether light ``i`` has per-point fall-off code (attenuation or a cone)."""
        return self.lights[i] == "spot" or i in self.attenuated

    @property
    def lit(self) -> bool:
        """Whether any light contributes diffuse or specular light."""
        return bool(self.lights) and (self.diffuse or self.specular)


def check_scene(material: Material, lights: Light | Sequence[Light], shading: str, color_space: str,
                shadow_index: Sequence[int | None] | None = None) -> tuple[Material, tuple[Light, ...]]:
    """The checks of a variant's inputs; the material and the lights as a tuple."""
    material = as_material(material)
    lights = as_lights(lights)
    if shading not in SHADINGS:
        raise ValueError(f"shading must be one of {', '.join(map(repr, SHADINGS))}, got {shading!r}")
    check_choice(color_space, "color_space", COLOR_SPACES)
    if shadow_index is not None and len(shadow_index) != len(lights):
        raise ValueError(f"shadow_index must give one index per light ({len(lights)}), got {len(shadow_index)}")
    return material, lights


def contributing_lights(material: Material, lights: Light | Sequence[Light]) -> list[Light]:
    """The point, spot and directional lights that add diffuse or specular light, in order.

    Their positions in this list are their indices in the key's ``lights`` (see :func:`light_groups`).
    """
    return [t.light for t in light_plan(as_material(material), as_lights(lights)).lit]


def variant_key(material: Material, lights: Light | Sequence[Light], shading: str = "phong", *,
                loop: str = DEFAULT_LOOP, color_space: str = "srgb", vtk_material: bool = False,
                shadow_index: Sequence[int | None] | None = None, backface_culling: bool = False,
                parallel: bool = False, mirror: bool = False) -> VariantKey:
    """The variant a material, lights and shading mode need.

    Parameters
    ----------
    material, lights, shading, loop, color_space
        As for :func:`lightmodel.shaders.plan`.
    vtk_material, shadow_index, backface_culling, parallel, mirror
        As for :func:`lightmodel.shaders.plan`.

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
    material, lights = check_scene(material, lights, shading, color_space, shadow_index)
    return key_of(light_plan(material, lights, color_space), shading, loop, vtk_material, shadow_index,
                  backface_culling, parallel, mirror)


def _precise_specular(ns: float, vtk_material: bool) -> bool:
    """The specular form a shininess needs. With ``vtk_material`` ns is VTK's ``specularPower``,
    which vtkProperty clamps to [0, 128]: ``pow`` is always precise enough there."""
    return not vtk_material and needs_precise_specular(ns)  # (vtk_material: the dot form, dot_specular)


def _unit(rgb: Sequence[float]) -> bool:
    """Whether a colour is exactly (1, 1, 1) as a float32 uniform (``x * 1.0`` is ``x``)."""
    return all(float(np.float32(c)) == 1.0 for c in rgb)


def key_of(plan: LightPlan, shading: str, loop: str = DEFAULT_LOOP, vtk_material: bool = False,
           shadow_index: Sequence[int | None] | None = None, backface_culling: bool = False,
           parallel: bool = False, mirror: bool = False) -> VariantKey:
    """The key of a light plan (its colour space is the key's; ``backface_culling`` counts for
    Gouraud only: the other modes light per fragment, one side already)."""
    specular = plan.any_specular
    # VTK's ambientColor also carries what VTK mixes into it (surface edges), whatever ka is
    ambient = bool(plan.hemisphere) or (any(plan.La) if vtk_material else any(plan.kaLa))
    shadows: tuple[int, ...] = ()
    if shadow_index is not None and shading != "gouraud":
        shadows = tuple(-1 if (j := shadow_index[t.index]) is None else int(j) for t in plan.lit)
        if not any(j >= 0 for j in shadows):
            shadows = ()
    return VariantKey(
        shading=shading,
        lights=tuple(t.kind for t in plan.lit),
        ambient=ambient,
        diffuse=plan.any_diffuse,
        specular=specular,
        loop=loop,
        shared_colour=plan.shared_colour,
        attenuated=tuple(i for i, t in enumerate(plan.lit) if isinstance(t, FalloffTerm) and t.attenuation is not None),
        color_space=plan.color_space,
        vtk_material=vtk_material,
        shadows=shadows,
        precise_specular=specular and _precise_specular(plan.ns, vtk_material),
        # the lobe is structure only where there is a specular term
        specular_model=plan.specular_model if specular else "phong",
        hemispheres=len(plan.hemisphere),
        dot_specular=specular and vtk_material,
        unit_ambient=vtk_material and ambient and _unit(plan.La),
        backface_culling=bool(backface_culling) and shading == "gouraud",
        parallel=bool(parallel),
        mirror=bool(mirror),
    )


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


# --------------------------------------------------------------------------- defines
#: Every name :func:`defines` can give a key, flags first (defined or absent), then the counts
#: (always defined) and the shadow-factor lists. Conditions on these names alone are evaluated
#: when a variant is assembled; every other ``#if`` (VTK's markers) is left to the GLSL compiler.
DEFINE_NAMES = ("LM_SHADING_VTK", "LM_SHADING_PHONG", "LM_SHADING_GOURAUD", "LM_SHADING_FLAT", "LM_LIT",
                "LM_AMBIENT", "LM_DIFFUSE", "LM_SPECULAR", "LM_SPECULAR_PRECISE", "LM_SPECULAR_DOT", "LM_BLINN", "LM_LOOP",
                "LM_SHARED_COLOUR", "LM_LINEAR", "LM_VTK_MATERIAL", "LM_UNIT_AMBIENT", "LM_ONE_SIDE", "LM_HEMI", "LM_N_DIR", "LM_N_PT", "LM_N_FO", "LM_N_HEMI", "LM_SH_DIR", "LM_SH_PT", "LM_SH_FO")


def defines(key: VariantKey) -> dict[str, int | str]:
    """The ``#define``s of a variant: its key as the templates in ``lightmodel/glsl`` see it.

    ========================  ==================================================================
    ``LM_SHADING_<MODE>``     the shading mode (``VTK``, ``PHONG``, ``GOURAUD``, ``FLAT``)
    ``LM_LIT``                some light adds diffuse or specular light
    ``LM_AMBIENT``            the ambient term exists (``key.ambient``)
    ``LM_DIFFUSE``            the diffuse term exists (lit)
    ``LM_SPECULAR``           the specular term exists (lit)
    ``LM_SPECULAR_PRECISE``   the precise specular form (``key.precise_specular``); absent: ``pow``
    ``LM_SPECULAR_DOT``       ``pow`` of V·R itself (``key.dot_specular``, VTK's material)
    ``LM_BLINN``              Blinn's lobe, N·H (``key.specular_model``); absent: Phong's, V·R
    ``LM_LOOP``               fixed-count loops over the light arrays (absent: unrolled); lit only
    ``LM_SHARED_COLOUR``      every light has Ld == Ls; only where there is specular light
    ``LM_LINEAR``             ``color_space="linear"``
    ``LM_VTK_MATERIAL``       ka, kd, ks, ns are VTK's per-fragment colours
    ``LM_UNIT_AMBIENT``       with it, Σ La·i is exactly 1: ka·La is VTK's ``ambientColor`` itself
    ``LM_ONE_SIDE``           Gouraud with back faces culled: one side lit per vertex
    ``LM_N_DIR|PT|FO``        lights per uniform array (:data:`LAYOUT`): directional, point with
                              constant attenuation, point or spot with fall-off (0 when unlit)
    ``LM_HEMI``, ``LM_N_HEMI``  hemisphere lights, and how many (``lm_hemi``); absent without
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
        "LM_SPECULAR_DOT": lit and key.specular and key.dot_specular,
        "LM_BLINN": lit and key.specular and key.specular_model == "blinn",
        "LM_LOOP": lit and key.loop == "loop",
        "LM_SHARED_COLOUR": lit and key.specular and key.shared_colour,
        "LM_LINEAR": key.color_space == "linear",
        "LM_VTK_MATERIAL": key.vtk_material,
        "LM_UNIT_AMBIENT": key.vtk_material and key.ambient and key.unit_ambient,
        "LM_ONE_SIDE": key.shading == "gouraud" and key.backface_culling,
        "LM_HEMI": key.hemispheres > 0,
    }
    out: dict[str, int | str] = {name: 1 for name, on in flags.items() if on}
    out["lm_parallel"] = 1 if key.parallel else 0  # used as values, not in #if: the compiler folds them
    out["lm_mirror"] = 1 if key.mirror else 0
    groups = light_groups(key)
    for group, idx in groups.items():
        out[f"LM_N_{group.upper()}"] = len(idx) if lit else 0
    if key.hemispheres:
        out["LM_N_HEMI"] = key.hemispheres
    for group, idx in groups.items():
        if any(_shadowed(key, i) for i in idx):
            out[f"LM_SH_{group.upper()}"] = ", ".join(
                f"LM_SHADOW_FACTOR(factor{key.shadows[i]})" if _shadowed(key, i) else "1.0" for i in idx)
    return out


def _shadowed(key: VariantKey, i: int) -> bool:
    """Whether light ``i`` is scaled by a shadow factor (where VTK's shadow pass runs)."""
    return bool(key.shadows) and key.shadows[i] >= 0
