"""A variant's GLSL: the shader replacements assembled from the templates in ``lightmodel/glsl``.

Defines
-------
Replacement, Assembly, assemble
    The shader replacements and declared uniforms of a key.
glsl
    The replacements as readable sources (exported as ``lightmodel.glsl``).
render_template
    One template for a variant, for other targets of the same templates (vtk.js pages).

Design (after three.js's shader chunks): a program is built
per *lighting shape*. The key becomes ``#define``s (:func:`~lightmodel.shaders.defines`); the
templates hold all the GLSL, every branch under ``#if`` on those names, and
Python fills only names and counts (``${name}``), expands ``#include <chunk>``
and repeats the light block per light array (per light, unrolled). The
conditionals on the key's names are evaluated at assembly, so code for a term
exists only if the term can be non-zero (no specular code, no ``exp`` or
``log``, when every ks·Ls·intensity is zero); those on what VTK emitted
(``LM_UNLIT``, ``LM_GS``, ...) are left to the GLSL compiler. Every value is a
uniform, and :data:`~lightmodel.shaders.UNIFORMS` declares them with conditions on the same
defines.

The GLSL evaluates :func:`lightmodel.shade`'s formula with the same names (Blinn's lobe behind
``lm_lobe`` in ``glsl/specular.glsl`` where the key says so, hemisphere lights in
``glsl/hemi.glsl``):
``N``, ``L``, ``V``, ``R``, ``D`` (Σ Ld·i·f·max(N·L, 0)), ``S`` (Σ Ls·i·f·spec),
``lm_kd``, ``lm_ks``, ``lm_ns``, ``lm_kaLa`` (ka ⊙ Σ La·i), colour ``lm_c``::

    I = clamp(c⊙(ka⊙ΣLa·i + kd⊙D) + ks⊙S, 0, 1)

with ``f = att·spot`` for point and spot lights as :mod:`lightmodel.model`
defines it (VTK's positional lights): ``att = 1/(a0 + a1·d + a2·d²)`` (0 where
that denominator is not positive) and, for spot lights,
``spot = (−L·axis)^exponent`` inside the cone, 0 outside (a hard edge). Code for
f exists only for lights that need it (``VariantKey.attenuated`` and kind
``"spot"``); a constant attenuation (a1 = a2 = 0) is folded into the light's
colour by the plan (:mod:`lightmodel.plan`, as for every engine) and costs nothing.

``color_space="linear"``: the colour inputs (ka, kd, ks, La, Ld, Ls) are decoded
from sRGB on the CPU before they become uniforms, the per-fragment scalar
colour ``lm_c`` is decoded in GLSL, and the clamped result is encoded to sRGB
per fragment (``glsl/color_space.glsl``, IEC 61966-2-1 as colour-science's
``eotf_sRGB``); ``"srgb"`` (default) has no such code.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping, Sequence
from typing import Any, TypedDict

from ..scene import Light, Material
from .key import DEFAULT_LOOP, DEFINE_NAMES, LAYOUT, VariantKey, defines, variant_key
from .preprocess import define_lines, evaluate, expand, resolve
from .uniforms import declarations

__all__ = ["Replacement", "Assembly", "assemble", "glsl", "render_template"]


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
        return expand(self.template, subs).rstrip("\n")


#: VTK's Normal::Impl where the mapper has point normals: the normal it hands on is unit length
#: (NaN for a zero normal) and only flipped after
_VTK_UNIT_N = ("vec3 normalVCVSOutput = normalize(normalVCVSOutput);\n"
               "  if (gl_FrontFacing == false) { normalVCVSOutput = -normalVCVSOutput; }")

#: VTK's Color::Impl where the colour is the property's (its last branch), and the backface
#: property's line in that branch
_VTK_UNIFORM_C = "vec3 diffuseColor = diffuseIntensity * diffuseColorUniform;"
_VTK_BACK_C = "diffuseColor = diffuseIntensityBF * diffuseColorUniformBF;"

_GOURAUD_LIT = "defined(LM_SHADING_GOURAUD) && (defined(LM_LIT) || defined(LM_HEMI))"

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
    _Part("fragment", _VTK_UNIT_N, replace_first=False, define="LM_UNIT_N",
          when="!defined(LM_SHADING_GOURAUD) && !defined(LM_HEMI)"),
    _Part("fragment", "uniform float edgeOpacity;", replace_first=False, define="LM_EDGES"),
    # VTK's colour is the property's (not scalars, a colour texture or cell colours), and no backface
    # property recolours the back: c = 1 on every fragment, so Gouraud reads its summed intensity
    _Part("fragment", _VTK_UNIFORM_C, replace_first=False, define="LM_UNIFORM_C", when=_GOURAUD_LIT),
    _Part("fragment", _VTK_BACK_C, replace_first=False, define="LM_BACK_C", when="!defined(LM_VTK_MATERIAL)"),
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
            blocks.append(expand("light_block", dict(group=group, kind=kind, n=n, k=k, D=front[0],
                                                      S=front[1])))
    return "".join(blocks).rstrip("\n")


def _hemi_names(key: VariantKey) -> dict[str, object]:
    """The names ``glsl/hemi.glsl`` fills: the sum it adds to (Gouraud's front side, or A) and the count."""
    return {"A": "Af" if key.shading == "gouraud" else "A", "n_hemi": key.hemispheres}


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
    conditionals that test them alone are evaluated here (:func:`~lightmodel.shaders.preprocess.resolve`),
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
      geometry shader (``LM_GS``), surface edges (``LM_EDGES``), the shadow
      pass (``LM_SHADOWS``: its ``calcShadow``), VTK's normalised normal
      (``LM_UNIT_N``) and, for Gouraud, a colour that is the property's alone
      (``LM_UNIFORM_C``, unless a backface property recolours the back:
      ``LM_BACK_C``).
    * Gouraud: the vertex stage writes both the light sums per side and the
      intensity per side with c = 1; the fragment stage reads the intensity
      where ``LM_UNIFORM_C`` holds, else the sums, and the linker drops what it
      does not read (3 floats a side instead of 6: measured, 1e6 vertices at
      800x600, 1 light, Gouraud's shading cost went from 1.11x VTK's to
      0.97-1.03x).
    """
    reps, uniforms = _assembled(key)
    return {"replacements": list(reps), "uniforms": {stage: dict(names) for stage, names in uniforms.items()}}


@functools.lru_cache(maxsize=256)
def _assembled(key: VariantKey) -> tuple[tuple[Replacement, ...], dict[str, dict[str, str]]]:
    """:func:`assemble`'s work, once per key (a key is the whole structure: the same key, the same code).

    Evaluating the templates' conditionals costs about 30 ms a variant, which every ``lm.apply`` of
    an actor paid again; :func:`assemble` hands out copies, so the cached values are never changed.
    """
    defs = defines(key)
    subs: dict[str, object] = {"defines": define_lines(defs), "lights": _lights_code(key, defs), "mode": key.shading,
                               **_hemi_names(key)}
    reps = [Replacement(p.stage, p.tag, resolve(p.code(subs), defs, DEFINE_NAMES), p.replace_first)
            for p in _PARTS if not p.when or evaluate(p.when, defs)]
    return tuple(reps), declarations(key, defs)


def glsl(material: Material, lights: Light | Sequence[Light], shading: str = "phong", *, loop: str = DEFAULT_LOOP,
         color_space: str = "srgb", backface_culling: bool = False) -> dict[str, Any]:
    """The GLSL lightmodel adds to VTK's shaders for a scene, readable.

    Parameters
    ----------
    material : Material
    lights : Light or sequence of Light
    shading : {"phong", "gouraud", "flat"}
    loop : {"unrolled", "loop"}
    color_space : {"srgb", "linear"}
    backface_culling : bool
        Back faces are culled: Gouraud lights the one side drawn (``#define LM_ONE_SIDE 1``).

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

    Gouraud sums both sides per vertex, or only the side drawn where back faces are culled:

    >>> [("lm_DbVSOutput" in glsl(lm.Material(), [lm.PointLight((0, 0, 5))], "gouraud",
    ...                           backface_culling=culled)["vertex"]) for culled in (False, True)]
    [True, False]
    """
    key = variant_key(material, lights, shading, loop=loop, color_space=color_space,
                      backface_culling=backface_culling)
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
    return resolve(expand(name, {"lights": _lights_code(key, defs), "mode": key.shading, **_hemi_names(key), **subs}),
                   defs, DEFINE_NAMES)
