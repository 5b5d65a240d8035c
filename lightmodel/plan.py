"""The light plan: what a material and its lights contribute, per light kind, folded once.

Defines
-------
LightPlan
    The material's coefficients and the lights as typed groups, with every per-light constant
    folded (colours times intensity, in the lighting colour space; a constant attenuation
    divided out), the ambient constant and flags such as ``any_specular``.
light_plan
    Builds a :class:`LightPlan` by one exhaustive dispatch on the light kinds; an unknown
    :class:`~lightmodel.Light` subclass raises ``TypeError`` naming it.
DirectionalTerm, PointTerm, FalloffTerm, Spot
    One light of a group: a directional light; a point light with a constant attenuation; a
    point or spot light whose diffuse and specular terms fall off per point (attenuation that
    varies with distance, or a cone).
HemisphereTerm
    A hemisphere light: an ambient term that depends on the normal,
    ``ka·(sky·(1 + N·û)/2 + ground·(1 − N·û)/2)``.

Every engine reads the same plan: the NumPy model (:mod:`lightmodel.model`) evaluates it, the
compiled kernel (:mod:`lightmodel.kernel`) packs it, the shader key and uniform values
(:mod:`lightmodel.shaders`) derive from it, and :mod:`lightmodel.tolerance` and
:mod:`lightmodel.autoshade` walk its groups. A light kind is therefore one class in
:mod:`lightmodel.scene`, one group here and one evaluator per engine; a place that does not
know a kind raises instead of mis-lighting. No module but this one tests a light's class
(:func:`light_kind` names the kind; the test oracles, independent by design, test it their own way).

What the plan folds, per light with intensity i (colours decoded from sRGB first in the
``"linear"`` colour space):

* ``La`` = Σ La·i over every light (the ambient constant; ``kaLa`` = ka ⊙ La);
* for a light with a diffuse or specular term: ``Ld`` = Ld·i and ``Ls`` = Ls·i (what the
  shaders multiply by their kd and ks uniforms), ``d`` = kd ⊙ Ld·i and ``s`` = ks ⊙ Ls·i
  (what the NumPy model and the kernel add per unit of N·L and of the specular factor). A
  light with neither (kd ⊙ Ld·i and ks ⊙ Ls·i zero) is left out of the groups.

A constant attenuation ``(a0, 0, 0)`` is the same factor 1/a0 at every point: it is folded
into i (i/a0, exact for the default a0 = 1), so such a point light costs what a plain one
does, on every engine alike; the ambient term ka·La is never attenuated. Attenuation that
varies with distance (a1 or a2 non-zero) and spot cones stay per point: :class:`FalloffTerm`.

Plain Python on 3-tuples: the shader backend builds a plan on every ``update`` (a light
moved every frame), where NumPy's per-call overhead on 3 elements would dominate.

Examples
--------
>>> import lightmodel as lm
>>> p = light_plan(lm.Material(ambient=0.5, diffuse=0.8), [lm.AmbientLight(0.2), lm.PointLight((0, 0, 5))])
>>> [type(t).__name__ for t in p.lit], p.kaLa, p.any_specular
(['PointTerm'], (0.1, 0.1, 0.1), False)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from functools import lru_cache
from typing import ClassVar, cast

import numpy as np
from numpy.typing import ArrayLike

from .color import RGB, srgb_to_linear
from .options import COLOR_SPACES, check_choice
from .scene import AmbientLight, DirectionalLight, HemisphereLight, Light, Material, PointLight, SpotLight

__all__ = ["LightPlan", "light_plan", "light_kind", "LIGHT_KINDS", "Term", "DirectionalTerm", "PointTerm",
           "FalloffTerm", "Spot", "HemisphereTerm", "decoded"]


@lru_cache(maxsize=1024)
def decoded(rgb: tuple[float, ...]) -> RGB:
    """sRGB display values -> linear light, clipped to [0, 1]: how the ``"linear"`` colour space
    reads every colour input (the NumPy model decodes per-point colours the same way)."""
    c = np.clip(srgb_to_linear(np.asarray(rgb, dtype=float)), 0.0, 1.0)
    return float(c[0]), float(c[1]), float(c[2])


@dataclasses.dataclass(frozen=True, slots=True)
class Term:
    """One light with a diffuse or specular term, its colours folded.

    Attributes
    ----------
    index : int
        Its position in the scene's lights.
    light : Light
        The light itself (its position or direction, in its own frame).
    Ld, Ls : tuple of 3 floats
        Ld·i and Ls·i (divided by a0 for a constant attenuation) in the lighting colour space.
    d, s : tuple of 3 floats
        kd ⊙ Ld·i and ks ⊙ Ls·i: the light's diffuse and specular colours on this material.
    """

    #: The group the term belongs to (``"directional"``, ``"point"``, ``"falloff"``).
    group: ClassVar[str] = ""
    index: int
    light: Light
    Ld: RGB
    Ls: RGB
    d: RGB
    s: RGB

    @property
    def has_diffuse(self) -> bool:
        """Whether kd ⊙ Ld·i is non-zero."""
        return any(self.d)

    @property
    def has_specular(self) -> bool:
        """Whether ks ⊙ Ls·i is non-zero."""
        return any(self.s)

    @property
    def kind(self) -> str:
        """The kind the shader key names: ``"directional"``, ``"point"`` or ``"spot"``."""
        return self.group


@dataclasses.dataclass(frozen=True, slots=True)
class DirectionalTerm(Term):
    """A directional light: L = -unit(direction) everywhere."""

    group: ClassVar[str] = "directional"
    direction: tuple[float, float, float] = (0.0, 0.0, -1.0)


@dataclasses.dataclass(frozen=True, slots=True)
class PointTerm(Term):
    """A point light without per-point fall-off (its constant attenuation folded)."""

    group: ClassVar[str] = "point"
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclasses.dataclass(frozen=True, slots=True)
class Spot:
    """A spot cone: the factor ``(−L·unit(axis))^exponent`` where it is >= ``cos_cut``, else 0."""

    axis: tuple[float, float, float]
    cone_angle: float
    cos_cut: float
    exponent: float


@dataclasses.dataclass(frozen=True, slots=True)
class FalloffTerm(Term):
    """A point or spot light whose diffuse and specular terms are multiplied by ``f = att·spot``.

    ``attenuation`` is ``(a0, a1, a2)`` where it varies with distance (None: constant, folded
    into the colours); ``spot`` the cone (None for a point light).
    """

    group: ClassVar[str] = "falloff"
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    attenuation: tuple[float, float, float] | None = None
    spot: Spot | None = None

    @property
    def kind(self) -> str:
        return "point" if self.spot is None else "spot"


@dataclasses.dataclass(frozen=True, slots=True)
class HemisphereTerm:
    """A hemisphere light: ``La(N) = sky·(1 + N·û)/2 + ground·(1 − N·û)/2``, times ka.

    Attributes
    ----------
    index : int
        Its position in the scene's lights.
    light : HemisphereLight
    up : tuple of 3 floats
        The light's ``up`` (in its own frame, not normalised: each engine takes unit(up)).
    sky, ground : tuple of 3 floats
        sky·i and ground·i in the lighting colour space (what the shaders multiply by ka).
    ka_sky, ka_ground : tuple of 3 floats
        ka ⊙ sky·i and ka ⊙ ground·i (what the NumPy model and the kernel add).
    """

    index: int
    light: HemisphereLight
    up: tuple[float, float, float]
    sky: RGB
    ground: RGB
    ka_sky: RGB
    ka_ground: RGB


@dataclasses.dataclass(frozen=True)
class LightPlan:
    """A material and lights as the engines evaluate them (see the module's notes).

    Attributes
    ----------
    ka, kd, ks : tuple of 3 floats
        The material's coefficients in the lighting colour space.
    ns : float
        The shininess.
    specular_model : str
        ``"phong"`` (the factor ``max(V·R, 0)^ns``) or ``"blinn"`` (``max(N·H, 0)^ns``,
        H = unit(L + V)): the material's.
    color_space : str
        ``"srgb"`` or ``"linear"``.
    La, kaLa : tuple of 3 floats
        Σ La·i over all lights, and ka ⊙ Σ La·i (the ambient term, a constant).
    lit : tuple of Term
        The lights with a diffuse or specular term, in scene order.
    hemisphere : tuple of HemisphereTerm
        The hemisphere lights with a non-zero term (ka ⊙ sky·i or ka ⊙ ground·i), in scene order.
    """

    ka: RGB
    kd: RGB
    ks: RGB
    ns: float
    specular_model: str
    color_space: str
    La: RGB
    kaLa: RGB
    lit: tuple[Term, ...]
    hemisphere: tuple[HemisphereTerm, ...] = ()

    @property
    def directional(self) -> tuple[DirectionalTerm, ...]:
        """The directional lights."""
        return tuple(t for t in self.lit if isinstance(t, DirectionalTerm))

    @property
    def point(self) -> tuple[PointTerm, ...]:
        """The point lights without per-point fall-off."""
        return tuple(t for t in self.lit if isinstance(t, PointTerm))

    @property
    def falloff(self) -> tuple[FalloffTerm, ...]:
        """The point and spot lights with per-point fall-off."""
        return tuple(t for t in self.lit if isinstance(t, FalloffTerm))

    @property
    def positioned(self) -> tuple[PointTerm | FalloffTerm, ...]:
        """The lights at a position (point and fall-off groups), in scene order."""
        return tuple(t for t in self.lit if isinstance(t, (PointTerm, FalloffTerm)))

    @property
    def any_diffuse(self) -> bool:
        """Whether some light has a diffuse term."""
        return any(t.has_diffuse for t in self.lit)

    @property
    def any_specular(self) -> bool:
        """Whether some light has a specular term (the colours depend on the eye)."""
        return any(t.has_specular for t in self.lit)

    def origin(self, eye: ArrayLike | None) -> np.ndarray | None:
        """Where float32 evaluations take positions relative to (float64, subtracted before rounding,
        so data far from the origin keeps its precision): the eye, else the first light at a
        position, else None."""
        if eye is not None:
            return np.asarray(eye, dtype=np.float64)
        positioned = self.positioned
        return np.asarray(positioned[0].position, dtype=np.float64) if positioned else None

    @property
    def shared_colour(self) -> bool:
        """Whether every light has Ld·i == Ls·i (VTK's lights always do)."""
        return all(t.Ld == t.Ls for t in self.lit)


def _times(i: float, c: RGB) -> RGB:
    return i * c[0], i * c[1], i * c[2]


def _product(k: RGB, c: RGB, i: float) -> RGB:
    """k ⊙ c·i, multiplied in that order (as the NumPy model always has)."""
    return k[0] * c[0] * i, k[1] * c[1] * i, k[2] * c[2] * i


#: The light kinds :func:`light_kind` names.
LIGHT_KINDS = ("ambient", "hemisphere", "directional", "point", "spot")


def light_kind(light: Light, where: str = "light") -> str:
    """The kind of a light, one of :data:`LIGHT_KINDS`: the one dispatch on light classes.

    Every place that treats kinds differently (the plan's groups here; the tools' VTK equivalents)
    asks this, so a kind it does not handle is a name it can refuse, never a class it misses.

    Raises
    ------
    TypeError
        For a light of a kind lightmodel has no plan for (a :class:`~lightmodel.Light` subclass of
        its own), naming its class and ``where`` it was.

    Examples
    --------
    >>> import lightmodel as lm
    >>> light_kind(lm.SpotLight((0, 0, 5), (0, 0, -1))), light_kind(lm.AmbientLight(0.2))
    ('spot', 'ambient')
    """
    # every kind is named here, SpotLight before the PointLight it extends; anything else is refused
    if isinstance(light, AmbientLight):
        return "ambient"
    if isinstance(light, SpotLight):
        return "spot"
    if isinstance(light, PointLight):
        return "point"
    if isinstance(light, DirectionalLight):
        return "directional"
    if isinstance(light, HemisphereLight):
        return "hemisphere"
    raise TypeError(f"{where} is a light of kind {type(light).__name__}, which lightmodel has no plan for "
                    "(it knows AmbientLight, PointLight, SpotLight, DirectionalLight, HemisphereLight)")


def light_plan(material: Material, lights: Sequence[Light], color_space: str = "srgb") -> LightPlan:
    """The plan of a material and lights (already checked: :func:`lightmodel.scene.as_lights`).

    Raises
    ------
    TypeError
        For a light of a kind lightmodel has no plan for (a :class:`~lightmodel.Light`
        subclass of its own), naming its class.
    ValueError
        For an unknown ``color_space``.

    Examples
    --------
    >>> import lightmodel as lm
    >>> p = light_plan(lm.Material(diffuse=0.5, specular=0.5),
    ...                [lm.PointLight((0, 0, 5), attenuation=(2, 0, 0)), lm.SpotLight((0, 0, 5), (0, 0, -1))])
    >>> [(type(t).__name__, t.kind, t.Ld) for t in p.lit]
    [('PointTerm', 'point', (0.5, 0.5, 0.5)), ('FalloffTerm', 'spot', (1.0, 1.0, 1.0))]
    """
    check_choice(color_space, "color_space", COLOR_SPACES)
    linear = color_space == "linear"

    def colour(c: RGB) -> RGB:
        return decoded(c) if linear else c

    ka, kd, ks = colour(material.ka), colour(material.kd), colour(material.ks)
    la = [0.0, 0.0, 0.0]
    lit: list[Term] = []
    hemi: list[HemisphereTerm] = []
    for n, light in enumerate(lights):
        kind = light_kind(light, f"lights[{n}]")
        if kind == "hemisphere":
            hl = cast(HemisphereLight, light)
            i = hl.intensity
            sky, ground = _times(i, colour(hl.sky)), _times(i, colour(hl.ground))
            ka_sky, ka_ground = _product(ka, colour(hl.sky), i), _product(ka, colour(hl.ground), i)
            if any(ka_sky) or any(ka_ground):
                hemi.append(HemisphereTerm(n, hl, hl.up, sky, ground, ka_sky, ka_ground))
            continue
        i = light.intensity
        a = colour(light.La)
        la[0] += i * a[0]
        la[1] += i * a[1]
        la[2] += i * a[2]
        if kind == "ambient":
            continue
        attenuation: tuple[float, float, float] | None = None
        if kind != "directional":
            att = cast(PointLight, light).attenuation
            if att[1] != 0.0 or att[2] != 0.0:
                attenuation = att
            else:
                i = i / att[0]  # constant attenuation: 1/a0 (a0 > 0 here: not all zero)
        ld, ls = colour(light.Ld), colour(light.Ls)
        d, s = _product(kd, ld, i), _product(ks, ls, i)
        if not (any(d) or any(s)):
            continue
        common = (n, light, _times(i, ld), _times(i, ls), d, s)
        if kind == "directional":
            lit.append(DirectionalTerm(*common, direction=cast(DirectionalLight, light).direction))
        elif kind == "spot" or attenuation is not None:
            spot = None
            if kind == "spot":
                cone = cast(SpotLight, light)
                spot = Spot(cone.direction, cone.cone_angle, float(np.cos(np.radians(cone.cone_angle))),
                            cone.exponent)
            lit.append(FalloffTerm(*common, position=cast(PointLight, light).position, attenuation=attenuation,
                                   spot=spot))
        else:
            lit.append(PointTerm(*common, position=cast(PointLight, light).position))
    La = (la[0], la[1], la[2])
    return LightPlan(ka=ka, kd=kd, ks=ks, ns=material.ns, specular_model=material.specular_model,
                     color_space=color_space, La=La,
                     kaLa=(ka[0] * La[0], ka[1] * La[1], ka[2] * La[2]), lit=tuple(lit), hemisphere=tuple(hemi))

