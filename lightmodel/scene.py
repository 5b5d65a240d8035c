"""Materials and lights: the immutable, validated inputs of the lighting model.

Defines
-------
Material
    Ambient, diffuse and specular reflection coefficients (RGB) and a shininess.
Light, PointLight, DirectionalLight, AmbientLight
    Light sources with separate ambient, diffuse and specular colours (RGB) and
    an intensity that scales all three.

Public keywords use plain words (``ambient``, ``diffuse``, ``specular``,
``shininess``); the notation of the field is available as aliases (``ka``,
``kd``, ``ks``, ``ns`` on materials; ``La``, ``Ld``, ``Ls`` on lights).
Every value is checked once, here, so the model and the backends can trust it.
"""

from __future__ import annotations

import numpy as np

from .color import as_rgb, check_finite_scalar

__all__ = ["Material", "Light", "PointLight", "DirectionalLight", "AmbientLight", "as_lights"]


def _vector(value, name: str, *, nonzero: bool = False) -> tuple[float, float, float]:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be 3 real numbers, got {value!r}") from exc
    if arr.shape != (3,):
        raise ValueError(f"{name} must be 3 numbers (x, y, z), got {value!r} with shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if nonzero and not np.any(arr):
        raise ValueError(f"{name} must not be the zero vector, got {value!r}")
    return tuple(float(c) for c in arr)


class _Frozen:
    """Immutable value object: attributes are set once in ``__init__``."""

    __slots__ = ()

    def __setattr__(self, key, value):
        raise AttributeError(f"{type(self).__name__} is immutable; build a new one (e.g. with .replace())")

    def _set(self, key, value):
        object.__setattr__(self, key, value)

    def _fields(self) -> dict:
        return {k: getattr(self, k) for k in self._field_names}

    def replace(self, **changes):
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

    def __eq__(self, other):
        return type(self) is type(other) and self._fields() == other._fields()

    def __hash__(self):
        return hash((type(self).__name__, tuple(self._fields().items())))

    def __repr__(self):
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

    Examples
    --------
    >>> import lightmodel as lm
    >>> m = lm.Material(ambient=0.1, diffuse="tab:blue", specular=0.5, shininess=40)
    >>> m.ambient
    (0.1, 0.1, 0.1)
    >>> m.ns
    40.0
    """

    __slots__ = ("ambient", "diffuse", "specular", "shininess")
    _field_names = __slots__

    def __init__(self, ambient=0.0, diffuse=1.0, specular=0.0, shininess=1.0):
        self._set("ambient", as_rgb(ambient, "ambient"))
        self._set("diffuse", as_rgb(diffuse, "diffuse"))
        self._set("specular", as_rgb(specular, "specular"))
        self._set("shininess", check_finite_scalar(shininess, "shininess", minimum=0.0))

    ka = property(lambda self: self.ambient, doc="Ambient coefficient ka (RGB).")
    kd = property(lambda self: self.diffuse, doc="Diffuse coefficient kd (RGB).")
    ks = property(lambda self: self.specular, doc="Specular coefficient ks (RGB).")
    ns = property(lambda self: self.shininess, doc="Shininess (specular exponent) ns.")


class Light(_Frozen):
    """Base class of the light sources.

    Every light has ambient, diffuse and specular colours La, Ld, Ls (RGB in
    [0, 1]) and an ``intensity`` (finite, >= 0) that scales all three.
    """

    __slots__ = ()
    kind = "light"

    La = property(lambda self: self.ambient, doc="Ambient colour La (RGB).")
    Ld = property(lambda self: self.diffuse, doc="Diffuse colour Ld (RGB).")
    Ls = property(lambda self: self.specular, doc="Specular colour Ls (RGB).")

    def _set_colours(self, ambient, diffuse, specular, intensity):
        self._set("ambient", as_rgb(ambient, "ambient"))
        self._set("diffuse", as_rgb(diffuse, "diffuse"))
        self._set("specular", as_rgb(specular, "specular"))
        self._set("intensity", check_finite_scalar(intensity, "intensity", minimum=0.0))


class PointLight(Light):
    """A light at a position, shining in every direction.

    Parameters
    ----------
    position : sequence of 3 floats
        Position in world coordinates.
    ambient, diffuse, specular : float, sequence of 3 floats or str, optional
        La, Ld, Ls. Defaults 0, 1 and 1.
    intensity : float, optional
        Scales La, Ld and Ls. Default 1.

    Examples
    --------
    >>> import lightmodel as lm
    >>> lm.PointLight((0, 0, 10), diffuse="orange").Ld
    (1.0, 0.6470588235294118, 0.0)
    """

    __slots__ = ("position", "ambient", "diffuse", "specular", "intensity")
    _field_names = __slots__
    kind = "point"

    def __init__(self, position, ambient=0.0, diffuse=1.0, specular=1.0, intensity=1.0):
        self._set("position", _vector(position, "position"))
        self._set_colours(ambient, diffuse, specular, intensity)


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

    Examples
    --------
    >>> import lightmodel as lm
    >>> lm.DirectionalLight((0, 0, -1)).direction
    (0.0, 0.0, -1.0)
    """

    __slots__ = ("direction", "ambient", "diffuse", "specular", "intensity")
    _field_names = __slots__
    kind = "directional"

    def __init__(self, direction, ambient=0.0, diffuse=1.0, specular=1.0, intensity=1.0):
        self._set("direction", _vector(direction, "direction", nonzero=True))
        self._set_colours(ambient, diffuse, specular, intensity)


class AmbientLight(Light):
    """Uniform light from everywhere: contributes ka·La only.

    Parameters
    ----------
    ambient : float, sequence of 3 floats or str, optional
        La. Default 1 (white).
    intensity : float, optional
        Scales La. Default 1.

    Examples
    --------
    >>> import lightmodel as lm
    >>> lm.AmbientLight(0.2).La
    (0.2, 0.2, 0.2)
    """

    __slots__ = ("ambient", "intensity")
    _field_names = __slots__
    kind = "ambient"
    diffuse = (0.0, 0.0, 0.0)
    specular = (0.0, 0.0, 0.0)

    def __init__(self, ambient=1.0, intensity=1.0):
        self._set("ambient", as_rgb(ambient, "ambient"))
        self._set("intensity", check_finite_scalar(intensity, "intensity", minimum=0.0))


def as_lights(lights, name: str = "lights") -> tuple[Light, ...]:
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
                f"{name}[{i}] must be a lightmodel light (PointLight, DirectionalLight, AmbientLight), got {light!r}"
            )
    return out


def as_material(material, name: str = "material") -> Material:
    """Check that ``material`` is a :class:`Material`."""
    if not isinstance(material, Material):
        raise TypeError(f"{name} must be a lightmodel.Material, got {material!r}")
    return material
