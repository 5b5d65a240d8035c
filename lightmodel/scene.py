"""Materials and lights: the immutable, validated inputs of the lighting model.

Defines
-------
Material
    Ambient, diffuse and specular reflection coefficients (RGB), a shininess and
    the specular lobe (Phong's or Blinn's).
Light, PointLight, SpotLight, DirectionalLight, AmbientLight, HemisphereLight
    Light sources with separate ambient, diffuse and specular colours (RGB) and
    an intensity that scales all three. Colours may instead be given by a
    correlated colour temperature (``temperature=3200``). Point and spot lights
    have VTK's attenuation ``1/(a0 + a1·d + a2·d²)``; spot lights a cone
    (half-angle in degrees) and an exponent. Positioned lights live in the
    ``"world"`` frame or, following the camera, in the ``"camera"`` frame
    (see :mod:`lightmodel.frames`).

Public keywords use plain words (``ambient``, ``diffuse``, ``specular``,
``shininess``); the notation of the field is available as aliases (``ka``,
``kd``, ``ks``, ``ns`` on materials; ``La``, ``Ld``, ``Ls`` on lights).
Every value is checked once, here, so the model and the backends can trust it.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any, ClassVar, Self

import numpy as np
from numpy.typing import ArrayLike

from .color import RGB, ColorLike, as_rgb, check_finite_scalar
from .inputs import real_array, show
from .options import SPECULAR_MODELS, check_choice

__all__ = ["Material", "Light", "PointLight", "SpotLight", "DirectionalLight", "AmbientLight", "HemisphereLight",
           "as_lights", "FRAMES", "vector3"]

#: The frames a light's position and direction can be given in.
FRAMES = ("world", "camera")

#: Attenuation of a light that does not fade with distance.
NO_ATTENUATION: tuple[float, float, float] = (1.0, 0.0, 0.0)


def vector3(value: ArrayLike, name: str, *, nonzero: bool = False) -> tuple[float, float, float]:
    """Three finite real numbers as floats (``nonzero``: not all zero), or an error naming ``name``."""
    try:
        arr = real_array(value, name, shape=(3,), what="3 real numbers (x, y, z)")
    except ValueError as exc:
        if "shape" in str(exc):
            raise ValueError(f"{name} must be 3 numbers (x, y, z), got {show(value)} with shape "
                             f"{np.shape(value) if not isinstance(value, str) else ()}") from None
        raise
    if nonzero and not np.any(arr):
        raise ValueError(f"{name} must not be the zero vector, got {show(value)}")
    return float(arr[0]), float(arr[1]), float(arr[2])


class _Frozen:
    """Immutable value object: attributes are set once in ``__init__``."""

    __slots__ = ()
    _field_names: ClassVar[tuple[str, ...]]

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable; build a new one (e.g. with .replace())")

    def _set(self, key: str, value: object) -> None:
        object.__setattr__(self, key, value)

    def _fields(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in self._field_names}

    def replace(self, **changes: Any) -> Self:
        """Return a copy with some parameters changed.

        Examples
        --------
        >>> import lightmodel as lm
        >>> lm.Material(diffuse=0.8).replace(shininess=20).shininess
        20.0
        """
        fields = self._fields()
        fields.update(changes)
        return type(self)(**fields)

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and isinstance(other, _Frozen) and self._fields() == other._fields()

    def __hash__(self) -> int:
        return hash((type(self).__name__, tuple(self._fields().items())))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._fields().items())
        return f"{type(self).__name__}({args})"


class Material(_Frozen):
    """Reflection coefficients of a surface.

    Parameters
    ----------
    ambient, diffuse, specular : float, sequence of 3 floats or str, optional
        The coefficients ka, kd, ks: a grey level, an RGB triple or a colour
        name / hex string (parsed with :class:`pyvista.Color`), each channel in
        [0, 1]. The defaults are vtkProperty's: 0, 1 and 0.
    shininess : float, optional
        The specular exponent ns, finite and >= 0. Default 1 (vtkProperty's).
    specular_model : {"phong", "blinn"}, optional
        The specular lobe. ``"phong"`` (default, VTK's): ``max(V·R, 0)^ns`` with
        R = 2(N·L)N − L. ``"blinn"``: ``max(N·H, 0)^ns`` with the half vector
        H = unit(L + V), the lobe of OpenGL's fixed-function pipeline (three.js's
        MeshPhongMaterial uses the same half vector, with a normalisation, a
        Fresnel term and an extra N·L on top). Both only where N·L > 0. At equal
        ns Blinn's highlight is wider: near the peak N·H turns half as fast as V·R,
        so ``"blinn"`` with 4·ns is close to ``"phong"`` with ns.

    Examples
    --------
    >>> import lightmodel as lm
    >>> m = lm.Material(ambient=0.1, diffuse="tab:blue", specular=0.5, shininess=40)
    >>> m.ambient
    (0.1, 0.1, 0.1)
    >>> m.ns
    40.0
    >>> lm.Material(specular=0.5, specular_model="blinn")
    Material(ambient=(0.0, 0.0, 0.0), diffuse=(1.0, 1.0, 1.0), specular=(0.5, 0.5, 0.5), shininess=1.0, specular_model='blinn')
    """

    __slots__ = ("ambient", "diffuse", "specular", "shininess", "specular_model")
    _field_names = __slots__
    ambient: RGB
    diffuse: RGB
    specular: RGB
    shininess: float
    specular_model: str

    def __init__(self, ambient: ColorLike = 0.0, diffuse: ColorLike = 1.0, specular: ColorLike = 0.0,
                 shininess: float = 1.0, specular_model: str = "phong") -> None:
        check_choice(specular_model, "specular_model", SPECULAR_MODELS)
        self._set("ambient", as_rgb(ambient, "ambient"))
        self._set("diffuse", as_rgb(diffuse, "diffuse"))
        self._set("specular", as_rgb(specular, "specular"))
        self._set("shininess", check_finite_scalar(shininess, "shininess", minimum=0.0))
        self._set("specular_model", specular_model)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._fields().items()
                         if not (k == "specular_model" and v == "phong"))  # the default is left out
        return f"Material({args})"

    @property
    def ka(self) -> RGB:
        """Ambient coefficient ka (RGB)."""
        return self.ambient

    @property
    def kd(self) -> RGB:
        """Diffuse coefficient kd (RGB)."""
        return self.diffuse

    @property
    def ks(self) -> RGB:
        """Specular coefficient ks (RGB)."""
        return self.specular

    @property
    def ns(self) -> float:
        """Shininess (specular exponent) ns."""
        return self.shininess


class Light(_Frozen):
    """Base class of the light sources.

    Every light has ambient, diffuse and specular colours La, Ld, Ls (RGB in
    [0, 1]) and an ``intensity`` (finite, >= 0) that scales all three.
    ``temperature`` (kelvin, see :func:`lightmodel.color.temperature_to_rgb`),
    when given, sets Ld and Ls (La for an :class:`AmbientLight`) instead;
    giving both a temperature and those colours is an error.
    """

    __slots__ = ()
    kind: ClassVar[str] = "light"
    frame: str = "world"
    temperature: float | None = None
    ambient: RGB
    diffuse: RGB
    specular: RGB
    intensity: float
    _derived: ClassVar[tuple[str, ...]] = ("diffuse", "specular")  # set by temperature when given
    _quiet_defaults: ClassVar[dict[str, object]] = {"frame": "world", "temperature": None,
                                                    "attenuation": NO_ATTENUATION}

    @property
    def La(self) -> RGB:
        """Ambient colour La (RGB)."""
        return self.ambient

    @property
    def Ld(self) -> RGB:
        """Diffuse colour Ld (RGB)."""
        return self.diffuse

    @property
    def Ls(self) -> RGB:
        """Specular colour Ls (RGB)."""
        return self.specular

    def _set_colours(self, ambient: ColorLike, diffuse: ColorLike | None, specular: ColorLike | None,
                     intensity: float, temperature: float | None = None) -> None:
        self._set("ambient", as_rgb(ambient, "ambient"))
        if temperature is not None:
            given = [n for n, v in (("diffuse", diffuse), ("specular", specular)) if v is not None]
            if given:
                raise ValueError(
                    f"give either temperature or {' and '.join(given)} colour(s), not both "
                    f"(temperature={temperature!r}, {given[0]}={diffuse if given[0] == 'diffuse' else specular!r})"
                )
            from .color import temperature_to_rgb

            diffuse = specular = temperature_to_rgb(temperature)
            self._set("temperature", check_finite_scalar(temperature, "temperature"))
        else:
            self._set("temperature", None)
        self._set("diffuse", as_rgb(1.0 if diffuse is None else diffuse, "diffuse"))
        self._set("specular", as_rgb(1.0 if specular is None else specular, "specular"))
        self._set("intensity", check_finite_scalar(intensity, "intensity", minimum=0.0))

    def _set_frame(self, frame: str) -> None:
        if frame not in FRAMES:
            raise ValueError(f"frame must be one of {', '.join(map(repr, FRAMES))}, got {frame!r}")
        self._set("frame", frame)

    def _fields(self) -> dict[str, Any]:
        fields = super()._fields()
        if fields.get("temperature") is not None:
            for name in self._derived:
                fields.pop(name, None)
        return fields

    def replace(self, **changes: Any) -> Self:
        """Return a copy with some parameters changed.

        A new ``temperature`` replaces the colours it sets; a new colour
        replaces the temperature.

        Examples
        --------
        >>> import lightmodel as lm
        >>> warm = lm.PointLight((0, 0, 5), temperature=3000)
        >>> warm.replace(diffuse="white").temperature is None
        True
        >>> warm.replace(position=(1, 2, 3)).temperature
        3000.0
        """
        fields = self._fields()
        if changes.get("temperature") is not None:
            for name in self._derived:
                fields.pop(name, None)
        elif any(name in changes for name in self._derived) and fields.get("temperature") is not None:
            fields["temperature"] = None
            for name in self._derived:
                fields[name] = getattr(self, name)
        fields.update(changes)
        return type(self)(**fields)

    def __repr__(self) -> str:
        quiet = self._quiet_defaults
        args = ", ".join(f"{k}={v!r}" for k, v in self._fields().items() if not (k in quiet and v == quiet[k]))
        return f"{type(self).__name__}({args})"


def _attenuation(value: ArrayLike) -> tuple[float, float, float]:
    what = "3 real numbers (constant, linear, quadratic)"
    try:
        arr = real_array(value, "attenuation", shape=(3,), what=what, finite=False)
    except ValueError as exc:
        if "shape" in str(exc):
            raise ValueError(f"attenuation must be 3 numbers (constant, linear, quadratic), got {show(value)}") from None
        raise
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ValueError(f"attenuation must be finite and >= 0, got {show(value)}")
    if not np.any(arr):
        raise ValueError(f"attenuation must not be all zero (1/0 everywhere), got {show(value)}")
    if np.any((arr > 0) & (arr < ATTENUATION_MIN)):
        # 1 / 1e-320 is inf in float64, and inf * 0 (a point facing away) a NaN in the colours
        raise ValueError(f"attenuation terms must be 0 or at least {ATTENUATION_MIN:g} (smaller ones overflow "
                         f"1/attenuation), got {show(value)}")
    return float(arr[0]), float(arr[1]), float(arr[2])


#: The smallest non-zero attenuation term a light takes.
ATTENUATION_MIN = 1e-300


class PointLight(Light):
    """A light at a position, shining in every direction.

    Parameters
    ----------
    position : sequence of 3 floats
        Position, in the light's ``frame``.
    ambient, diffuse, specular : float, sequence of 3 floats or str, optional
        La, Ld, Ls. Defaults 0, 1 and 1.
    intensity : float, optional
        Scales La, Ld and Ls. Default 1.
    attenuation : sequence of 3 floats, optional
        ``(a0, a1, a2)``: the diffuse and specular terms are divided by
        ``a0 + a1·d + a2·d²`` at distance d (VTK's ``AttenuationValues``; the
        ambient term ka·La is not attenuated, as in the textbook model).
        Default ``(1, 0, 0)``: no fall-off, and no cost.
    temperature : float, optional
        Correlated colour temperature in kelvin, instead of diffuse/specular.
    frame : {"world", "camera"}, optional
        ``"camera"``: the position is in the camera frame and the light moves
        with the camera (see :mod:`lightmodel.frames`). Default ``"world"``.

    Examples
    --------
    >>> import lightmodel as lm
    >>> lm.PointLight((0, 0, 10), diffuse="orange").Ld
    (1.0, 0.6470588235294118, 0.0)
    >>> [round(c, 3) for c in lm.PointLight((0, 0, 10), temperature=3200).Ld]
    [1.0, 0.746, 0.478]
    """

    __slots__ = ("position", "ambient", "diffuse", "specular", "intensity", "attenuation", "temperature", "frame")
    _field_names: ClassVar[tuple[str, ...]] = __slots__
    kind = "point"
    position: tuple[float, float, float]
    attenuation: tuple[float, float, float]

    def __init__(
        self, position: ArrayLike, ambient: ColorLike = 0.0, diffuse: ColorLike | None = None,
        specular: ColorLike | None = None, intensity: float = 1.0, *,
        attenuation: ArrayLike = NO_ATTENUATION, temperature: float | None = None, frame: str = "world",
    ) -> None:
        self._set("position", vector3(position, "position"))
        self._set_colours(ambient, diffuse, specular, intensity, temperature)
        self._set("attenuation", _attenuation(attenuation))
        self._set_frame(frame)


class SpotLight(PointLight):
    """A point light restricted to a cone, as VTK's positional lights with a
    cone angle below 90 degrees.

    At a surface point P, with u = unit(P − position) and the axis a =
    unit(direction), the diffuse and specular terms are multiplied by
    ``(u·a)^exponent`` where ``u·a >= cos(cone_angle)`` and by 0 outside (a
    hard edge, as VTK), and divided by the attenuation.

    Parameters
    ----------
    position : sequence of 3 floats
        The apex of the cone, in the light's ``frame``.
    direction : sequence of 3 floats
        The axis of the cone, the way the light shines (VTK: focal point −
        position); not zero.
    ambient, diffuse, specular, intensity, attenuation, temperature, frame
        As :class:`PointLight`.
    cone_angle : float, optional
        Half-angle of the cone in degrees, in [0, 90). Default 30 (VTK's).
    exponent : float, optional
        Fall-off towards the edge, >= 0. Default 1 (VTK's).

    Examples
    --------
    >>> import lightmodel as lm
    >>> spot = lm.SpotLight((0, 0, 5), (0, 0, -1), cone_angle=20, exponent=2)
    >>> spot.cone_angle, spot.kind
    (20.0, 'spot')
    """

    __slots__ = ("direction", "cone_angle", "exponent")
    _field_names = (
        "position", "direction", "ambient", "diffuse", "specular", "intensity",
        "cone_angle", "exponent", "attenuation", "temperature", "frame",
    )
    kind = "spot"
    direction: tuple[float, float, float]
    cone_angle: float
    exponent: float

    def __init__(
        self, position: ArrayLike, direction: ArrayLike, ambient: ColorLike = 0.0, diffuse: ColorLike | None = None,
        specular: ColorLike | None = None, intensity: float = 1.0, *, cone_angle: float = 30.0,
        exponent: float = 1.0, attenuation: ArrayLike = NO_ATTENUATION, temperature: float | None = None,
        frame: str = "world",
    ) -> None:
        super().__init__(
            position, ambient, diffuse, specular, intensity,
            attenuation=attenuation, temperature=temperature, frame=frame,
        )
        self._set("direction", vector3(direction, "direction", nonzero=True))
        cone = check_finite_scalar(cone_angle, "cone_angle", minimum=0.0)
        if cone >= 90.0:
            raise ValueError(
                f"cone_angle must be below 90 degrees (a half-angle), got {cone_angle!r}; "
                "for a light shining everywhere use PointLight"
            )
        self._set("cone_angle", cone)
        self._set("exponent", check_finite_scalar(exponent, "exponent", minimum=0.0))


class DirectionalLight(Light):
    """A light at infinity travelling along ``direction`` (so L = -unit(direction)).

    Parameters
    ----------
    direction : sequence of 3 floats
        The direction the light travels, in world coordinates; not zero.
    ambient, diffuse, specular : float, sequence of 3 floats or str, optional
        La, Ld, Ls. Defaults 0, 1 and 1.
    intensity : float, optional
        Scales La, Ld and Ls. Default 1.
    temperature : float, optional
        Correlated colour temperature in kelvin, instead of diffuse/specular.
    frame : {"world", "camera"}, optional
        ``"camera"``: the direction is in the camera frame, so the light turns
        with the camera; ``DirectionalLight((0, 0, -1), frame="camera")`` is a
        headlight. Default ``"world"``.

    Examples
    --------
    >>> import lightmodel as lm
    >>> lm.DirectionalLight((0, 0, -1)).direction
    (0.0, 0.0, -1.0)
    """

    __slots__ = ("direction", "ambient", "diffuse", "specular", "intensity", "temperature", "frame")
    _field_names = __slots__
    kind = "directional"
    direction: tuple[float, float, float]

    def __init__(
        self, direction: ArrayLike, ambient: ColorLike = 0.0, diffuse: ColorLike | None = None,
        specular: ColorLike | None = None, intensity: float = 1.0, *, temperature: float | None = None,
        frame: str = "world",
    ) -> None:
        self._set("direction", vector3(direction, "direction", nonzero=True))
        self._set_colours(ambient, diffuse, specular, intensity, temperature)
        self._set_frame(frame)


class AmbientLight(Light):
    """Uniform light from everywhere: contributes ka·La only.

    Parameters
    ----------
    ambient : float, sequence of 3 floats or str, optional
        La. Default 1 (white).
    intensity : float, optional
        Scales La. Default 1.
    temperature : float, optional
        Correlated colour temperature in kelvin, instead of ``ambient``.

    Examples
    --------
    >>> import lightmodel as lm
    >>> lm.AmbientLight(0.2).La
    (0.2, 0.2, 0.2)
    """

    __slots__ = ("ambient", "intensity", "temperature")
    _field_names = __slots__
    kind = "ambient"
    diffuse = (0.0, 0.0, 0.0)
    specular = (0.0, 0.0, 0.0)
    _derived = ("ambient",)

    def __init__(self, ambient: ColorLike | None = None, intensity: float = 1.0, *,
                 temperature: float | None = None) -> None:
        if temperature is not None:
            if ambient is not None:
                raise ValueError(f"give either temperature or ambient, not both (temperature={temperature!r}, ambient={ambient!r})")
            from .color import temperature_to_rgb

            ambient = temperature_to_rgb(temperature)
            self._set("temperature", check_finite_scalar(temperature, "temperature"))
        else:
            self._set("temperature", None)
        self._set("ambient", as_rgb(1.0 if ambient is None else ambient, "ambient"))
        self._set("intensity", check_finite_scalar(intensity, "intensity", minimum=0.0))


class HemisphereLight(Light):
    """Ambient light that depends on direction: a sky above and a ground below.

    At a point with (shading) normal N it contributes ``ka·La(N)`` per channel, as an
    :class:`AmbientLight` contributes ``ka·La``, with

    ``La(N) = intensity·(sky·(1 + N·û)/2 + ground·(1 − N·û)/2)``, û = unit(up):

    the sky's colour where the normal points up, the ground's where it points down, their mean
    on a vertical face (and for a zero normal). No diffuse or specular term. Two-sided as every
    light: the back of a surface is lit with −N. This is three.js's hemisphere irradiance,
    which three.js weights by the diffuse colour (kd/π) and points ``up`` at +y: its images
    agree with these only where ka = kd/π.

    Parameters
    ----------
    sky, ground : float, sequence of 3 floats or str, optional
        The colours towards ``up`` and away from it. Defaults 1 (white) and 0 (black).
    up : sequence of 3 floats, optional
        The direction of the sky, not zero. Default (0, 0, 1).
    intensity : float, optional
        Scales both colours. Default 1.
    frame : {"world", "camera"}, optional
        ``"camera"``: ``up`` is in the camera frame and turns with the camera. Default ``"world"``.

    Examples
    --------
    >>> import lightmodel as lm
    >>> h = lm.HemisphereLight(sky="skyblue", ground=0.2, up=(0, 1, 0))
    >>> h.ground, h.kind
    ((0.2, 0.2, 0.2), 'hemisphere')
    """

    __slots__ = ("sky", "ground", "up", "intensity", "frame")
    _field_names = __slots__
    kind = "hemisphere"
    ambient = (0.0, 0.0, 0.0)  # no constant ambient, diffuse or specular colour: the sky and ground instead
    diffuse = (0.0, 0.0, 0.0)
    specular = (0.0, 0.0, 0.0)
    sky: RGB
    ground: RGB
    up: tuple[float, float, float]

    def __init__(self, sky: ColorLike = 1.0, ground: ColorLike = 0.0, up: ArrayLike = (0.0, 0.0, 1.0),
                 intensity: float = 1.0, *, frame: str = "world") -> None:
        self._set("sky", as_rgb(sky, "sky"))
        self._set("ground", as_rgb(ground, "ground"))
        self._set("up", vector3(up, "up", nonzero=True))
        self._set("intensity", check_finite_scalar(intensity, "intensity", minimum=0.0))
        self._set_frame(frame)


def as_lights(lights: Light | Iterable[Light], name: str = "lights") -> tuple[Light, ...]:
    """Normalise a light or a sequence of lights to a tuple, checking types.

    Examples
    --------
    >>> import lightmodel as lm
    >>> len(as_lights(lm.AmbientLight()))
    1
    """
    if isinstance(lights, Light):
        return (lights,)
    if isinstance(lights, (str, bytes)) or not hasattr(lights, "__iter__"):
        raise TypeError(f"{name} must be a lightmodel light or a sequence of them, got {lights!r}")
    out = tuple(lights)
    for i, light in enumerate(out):
        if not isinstance(light, Light):
            raise TypeError(
                f"{name}[{i}] must be a lightmodel light (PointLight, SpotLight, DirectionalLight, AmbientLight, "
                f"HemisphereLight), got {light!r}"
            )
    return out


def as_material(material: object, name: str = "material") -> Material:
    """Check that ``material`` is a :class:`Material`."""
    if not isinstance(material, Material):
        raise TypeError(f"{name} must be a lightmodel.Material, got {material!r}")
    return material
