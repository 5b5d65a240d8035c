""":func:`lightmodel.shade` on dask arrays: lazy, block by block, beyond one machine's memory.

Defines
-------
is_dask
    Whether any of the point arrays is a dask array.
shade_dask
    The lazy evaluation behind ``shade``/``shade_terms`` for dask inputs.

The model is per point, so a dask evaluation is one ``map_blocks`` over the
row chunks of ``points``: ``normals`` and ``colors`` are rechunked to the same
rows (and all three to one chunk of 3 columns), and each block is lit by the
in-memory code. The material, lights, eye and options are checked when the
graph is built; each block checks its own rows when it is computed, so a NaN
raises then, naming the parameter and the row in the whole array. The same
graph runs on the threaded scheduler or a ``dask.distributed`` cluster (the
scene travels as plain values, rebuilt in each task). Needs the ``dask``
extra (``pip install 'lightmodel[dask]'``).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

__all__ = ["is_dask", "shade_dask"]


def is_dask(*arrays: Any) -> bool:
    """True when one of ``arrays`` is a dask array (dask is never imported here to find out).

    Examples
    --------
    >>> is_dask([[0.0, 0.0, 0.0]], None)
    False
    """
    da = sys.modules.get("dask.array")
    return da is not None and any(isinstance(a, da.Array) for a in arrays)


def _recipe(obj: Any) -> tuple[type, dict[str, Any]]:
    """A scene object as (class, constructor keywords): plain values that pickle, for remote workers."""
    fields = {k: getattr(obj, k) for k in obj._field_names}
    if fields.get("temperature") is not None:
        fields["temperature"] = None  # the colours it gave are in the fields already
    return type(obj), fields


def _build(recipe: tuple[type, dict[str, Any]]) -> Any:
    cls, fields = recipe
    return cls(**fields)


class Ops(NamedTuple):
    """What the lazy path needs of :mod:`lightmodel.model`, handed in by it (this module imports
    nothing of lightmodel's: the model calls it, never the other way round)."""

    validate: Callable
    shade_arrays: Callable
    as_points_array: Callable
    result_dtype: Callable


def _column_array(a: Any, name: str, da: Any, ops: Ops) -> Any:
    if not isinstance(a, da.Array):
        a = da.from_array(ops.as_points_array(a, name), chunks=(-1, 3))
    if a.ndim != 2 or (not np.isnan(a.shape[1]) and a.shape[1] != 3):
        raise ValueError(f"{name} must have shape (n, 3), got shape {a.shape}")
    if not (np.issubdtype(a.dtype, np.integer) or np.issubdtype(a.dtype, np.floating)):
        raise TypeError(f"{name} must be a real numeric (n, 3) array, got dtype {a.dtype}")
    return a


def _block(P: np.ndarray, N: np.ndarray, C: np.ndarray | None = None, *, shade_arrays: Callable, material: Any,
           lights: Any, eye: Any, view_direction: Any, color_space: str, terms: str,
           block_info: Any = None) -> np.ndarray:
    offset = block_info[0]["array-location"][0][0] if block_info else 0
    return shade_arrays(P, N, _build(material), [_build(light) for light in lights], eye, view_direction, C, color_space,
                         terms, offset=offset)


def shade_dask(points: Any, normals: Any, material: Any, lights: Any, eye: Any, view_direction: Any, colors: Any,
               color_space: str, terms: str, ops: Ops) -> Any:
    """The lazy ``shade``/``shade_terms`` for dask inputs: a dask array of shape (n, 3), one block per row chunk."""
    try:
        import dask.array as da
    except ImportError as exc:  # pragma: no cover - a dask array was given, so dask is there
        raise ImportError("lightmodel.shade on dask arrays needs dask: pip install 'lightmodel[dask]'") from exc
    # The scene and the options, checked now (on no points).
    empty = np.zeros((0, 3))
    _, _, material, lights, eye, view_direction, _ = ops.validate(empty, empty, material, lights, eye, view_direction,
                                                               None)
    if terms == "view_independent" and eye is None and view_direction is None:
        view_direction = np.array([0.0, 0.0, -1.0])
    points = _column_array(points, "points", da, ops)
    normals = _column_array(normals, "normals", da, ops)
    arrays = [points, normals]
    if colors is not None:
        arrays.append(_column_array(colors, "colors", da, ops))
    for name, a in zip(("normals", "colors"), arrays[1:], strict=False):
        if not (np.isnan(a.shape[0]) or np.isnan(points.shape[0])) and a.shape[0] != points.shape[0]:
            what = "points and normals must have the same length" if name == "normals" else \
                "colors must have one row per point"
            raise ValueError(f"{what}, got {points.shape[0]} and {a.shape[0]} rows")
    rows = points.chunks[0]
    arrays = [arrays[0].rechunk({1: 3})] + [a.rechunk({0: rows, 1: 3}) for a in arrays[1:]]
    dtype = ops.result_dtype(np.empty(0, points.dtype), np.empty(0, normals.dtype))
    return da.map_blocks(
        _block, *arrays, dtype=dtype, chunks=(rows, (3,)), meta=np.empty((0, 3), dtype),
        shade_arrays=ops.shade_arrays, material=_recipe(material), lights=[_recipe(light) for light in lights],
        eye=None if eye is None else tuple(map(float, eye)),
        view_direction=None if view_direction is None else tuple(map(float, view_direction)),
        color_space=color_space, terms=terms, name="lightmodel-shade",
    )
