"""The property sweeps shared by the tests of the model and of its compiled kernel.

``scenes()`` draws small scenes over the whole range the model accepts (centres up
to 1e8, scales 1e-6 to 1e3, shininess 0 to 1e6, point, directional and ambient
lights); ``tolerance`` is the per-point error bound of a float evaluation at unit
roundoff ``eps``, derived below; ``near_terminator`` marks points whose N·L is
zero within rounding (there the lit/unlit decision may go either way).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

import lightmodel as lm

EPS32 = float(np.finfo(np.float32).eps) / 2  # unit roundoff
EPS64 = float(np.finfo(np.float64).eps) / 2

coord = st.floats(min_value=-1e8, max_value=1e8, allow_nan=False).filter(lambda x: x == 0 or abs(x) >= 1e-8)
vec = st.tuples(coord, coord, coord)
unit_interval = st.floats(0, 1)
rgb = st.tuples(unit_interval, unit_interval, unit_interval)
shininess = st.one_of(st.just(0.0), st.floats(0, 1e6), st.sampled_from([1.0, 128.0, 1e4, 1e6]))


@st.composite
def scenes(draw):
    centre = np.array(draw(vec))
    scale = draw(st.sampled_from([1e-6, 1e-2, 1.0, 1e3]))
    n = draw(st.integers(1, 6))
    offsets = draw(st.lists(st.tuples(*[st.floats(-1, 1)] * 3), min_size=n, max_size=n))
    pts = centre + scale * np.array(offsets)
    normals = np.array(draw(st.lists(st.tuples(*[st.floats(-1, 1)] * 3), min_size=n, max_size=n)))
    # grazing normals: nearly perpendicular to the light direction
    lights = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["point", "directional", "ambient"]))
        i = draw(st.floats(0, 2))
        if kind == "point":
            lights.append(lm.PointLight(tuple(centre + scale * 4 * np.array(draw(st.tuples(*[st.floats(-1, 1)] * 3))))
                                        , ambient=draw(rgb), diffuse=draw(rgb), specular=draw(rgb), intensity=i))
        elif kind == "directional":
            d = draw(st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: max(map(abs, v)) > 1e-3))
            lights.append(lm.DirectionalLight(d, ambient=draw(rgb), diffuse=draw(rgb), specular=draw(rgb), intensity=i))
        else:
            lights.append(lm.AmbientLight(draw(rgb), intensity=i))
    eye = centre + scale * 5 * np.array(draw(st.tuples(*[st.floats(-1, 1)] * 3)))
    m = lm.Material(ambient=draw(rgb), diffuse=draw(rgb), specular=draw(rgb), shininess=draw(shininess))
    return pts, normals, m, lights, eye


def tolerance(pts, m, lights, eye, eps):
    """A per-point error bound for the NumPy model at unit roundoff ``eps``.

    Rounding gives each unit vector (N, L, V) a direction error of about
    ``c·eps·κ`` where κ is the conditioning of the difference it comes from
    (|P − o| + |Q − o|) / |Q − P|, o the origin positions are taken relative to.
    Diffuse terms move by kd·Ld·i times that. The specular factor
    (1 − h)^ns with h = |V − R|²/2 changes by at most
    ns·w·(1 − w²/2)^(ns − 1)·δw ≤ sqrt(ns)·δw (its maximum over w is at
    w ≈ 1/sqrt(ns)), plus a relative error of the exponential itself. The
    constant 64 covers the few roundings per step.
    """
    pts = np.asarray(pts, float)
    o = np.asarray(eye, float)

    def kappa(q):
        # Exactly coincident points give exactly zero vectors on both sides: κ = 0.
        d = np.linalg.norm(q - pts, axis=1)
        num = np.linalg.norm(pts - o, axis=1) + np.linalg.norm(q - o)
        return np.divide(num, d, out=np.zeros_like(d), where=d > 0)

    kv = kappa(o)
    tol = np.zeros(len(pts))
    for light in lights:
        if light.kind == "ambient":
            continue
        kl = kappa(np.asarray(light.position)) if light.kind == "point" else 1.0
        delta = 64 * eps * (1 + kl + kv)
        d = max(a * b for a, b in zip(m.kd, light.Ld, strict=True)) * light.intensity
        s = max(a * b for a, b in zip(m.ks, light.Ls, strict=True)) * light.intensity
        tol += d * delta + s * (math.sqrt(m.ns) * delta * 4 + 64 * eps)
    return np.minimum(tol, 1.0) + 4 * eps


def near_terminator(pts, normals, lights, eps):
    out = np.zeros(len(pts), bool)
    nn = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    for light in lights:
        if light.kind == "directional":
            L = -np.asarray(light.direction) / np.linalg.norm(light.direction)
            out |= np.abs(nn @ L) < 1e3 * eps
        elif light.kind == "point":
            L = np.asarray(light.position) - pts
            d = np.linalg.norm(L, axis=1, keepdims=True)
            out |= np.abs(np.sum(nn * L / np.maximum(d, 1e-300), axis=1)) < 1e3 * eps * (1 + np.linalg.norm(pts, axis=1) / np.maximum(d[:, 0], 1e-300))
    return out
