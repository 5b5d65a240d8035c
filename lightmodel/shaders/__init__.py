"""Shader variants and their GLSL: the key, its uniforms, the templates' preprocessing and assembly.

Modules
-------
key
    :class:`VariantKey` (what a scene needs compiled), :func:`variant_key`, :func:`defines`,
    :data:`LAYOUT` and :func:`light_groups`.
uniforms
    :data:`UNIFORMS`, :func:`plan` (key, values and contributing lights in one pass),
    :func:`uniform_values`, :func:`light_uniform`.
preprocess
    ``${name}``, ``#include <chunk>`` and the conditionals on the key's defines.
assemble
    :func:`assemble` (the replacements of a key) and :func:`glsl` (exported as ``lightmodel.glsl``).

The templates themselves are in ``lightmodel/glsl``, beside this package. The key and the
uniform values derive from the one :class:`~lightmodel.plan.LightPlan` every engine reads.
"""

from __future__ import annotations

from ..options import COLOR_SPACES
from .assemble import Assembly, Replacement, assemble, glsl, render_template
from .key import (
    DEFAULT_LOOP,
    DEFINE_NAMES,
    LAYOUT,
    LIGHT_KINDS,
    LOOPS,
    SHADINGS,
    VariantKey,
    contributing_lights,
    defines,
    key_of,
    light_groups,
    variant_key,
)
from .uniforms import UNIFORMS, Uniform, Values, declared, light_uniform, plan, uniform_values, values_of

__all__ = ["VariantKey", "variant_key", "key_of", "plan", "contributing_lights", "defines", "DEFINE_NAMES",
           "assemble", "Assembly", "glsl", "uniform_values", "values_of", "UNIFORMS", "Uniform", "SHADINGS",
           "Replacement", "COLOR_SPACES", "LIGHT_KINDS", "LAYOUT", "LOOPS", "DEFAULT_LOOP", "light_groups",
           "light_uniform", "render_template", "declared", "Values"]
