"""Benchmarks of the NumPy model: ``python -m lightmodel.bench shade``.

Prints points/s of :func:`lightmodel.shade` for 1e6 points with 1 and 4 lights
in float32 and float64, beside a plain transcription of the formula measured
in the same run, interleaved (A B A B ...), with medians and a bootstrap 95%
interval for each ratio; and the peak extra memory of ``shade`` at 1e6 and
1e7 points (tracemalloc, which sees NumPy's allocations).

The transcription is the formula written term by term over whole (n, 3)
arrays: ``np.linalg.norm`` for every normalisation, row-wise sums for dot
products, ``np.power`` for the exponent, no chunking. It is kept readable on
purpose: it is the baseline, not a competitor.
"""

from __future__ import annotations

import argparse
import sys
import time
import tracemalloc

import numpy as np

from . import AmbientLight, DirectionalLight, Material, PointLight, shade


def transcription(points, normals, material, lights, eye):
    """The model written term by term over whole arrays (the baseline)."""
    ka, kd, ks = (np.asarray(c, dtype=points.dtype) for c in (material.ka, material.kd, material.ks))
    N = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    V = eye - points
    V = V / np.linalg.norm(V, axis=1, keepdims=True)
    total = np.zeros_like(points)
    for light in lights:
        La, Ld, Ls = (np.asarray(c, dtype=points.dtype) * light.intensity for c in (light.La, light.Ld, light.Ls))
        total += ka * La
        if isinstance(light, AmbientLight):
            continue
        if isinstance(light, DirectionalLight):
            L = -np.asarray(light.direction, dtype=points.dtype)
            L = np.broadcast_to(L / np.linalg.norm(L), points.shape)
        else:
            L = light.position - points
            L = L / np.linalg.norm(L, axis=1, keepdims=True)
        NdotL = np.sum(N * L, axis=1, keepdims=True)
        total += kd * Ld * np.maximum(NdotL, 0)
        R = 2 * NdotL * N - L
        RdotV = np.maximum(np.sum(R * V, axis=1, keepdims=True), 0)
        total += ks * Ls * np.power(RdotV, material.ns) * (NdotL > 0)
    return np.clip(total, 0, 1)


def _scene(n, n_lights, dtype, seed=0):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-1, 1, (n, 3)).astype(dtype)
    normals = rng.normal(size=(n, 3)).astype(dtype)
    material = Material(ambient=0.1, diffuse=(0.8, 0.6, 0.4), specular=0.5, shininess=30)
    lights = [AmbientLight(0.2)]
    for i in range(n_lights):
        a = 2 * np.pi * i / n_lights
        lights.append(PointLight((4 * np.cos(a), 4 * np.sin(a), 3), diffuse=(1, 0.9, 0.8), intensity=0.5))
    return points, normals, material, lights, np.array([0.0, 0.0, 6.0])


def _bootstrap_ratio(a, b, rng, n=2000):
    a, b = np.asarray(a), np.asarray(b)
    ia = rng.integers(0, len(a), (n, len(a)))
    ib = rng.integers(0, len(b), (n, len(b)))
    r = np.median(a[ia], axis=1) / np.median(b[ib], axis=1)
    return np.percentile(r, [2.5, 97.5])


def bench_shade(n=1_000_000, repeats=7, memory_sizes=(1_000_000, 10_000_000)):
    rng = np.random.default_rng(1)
    print(f"lightmodel.shade vs plain transcription, n = {n:.0e} points, {repeats} interleaved runs each")
    print(f"{'dtype':8s} {'lights':>6s} {'shade Mpt/s':>12s} {'transcr. Mpt/s':>15s} {'ratio':>7s} {'95% CI':>15s}")
    for dtype in (np.float32, np.float64):
        for n_lights in (1, 4):
            args = _scene(n, n_lights, dtype)
            t_shade, t_plain = [], []
            shade(*args[:4], eye=args[4])  # warm-up
            for _ in range(repeats):
                t0 = time.perf_counter(); shade(*args[:4], eye=args[4]); t_shade.append(time.perf_counter() - t0)
                t0 = time.perf_counter(); transcription(*args); t_plain.append(time.perf_counter() - t0)
            ms, mp = np.median(t_shade), np.median(t_plain)
            lo, hi = _bootstrap_ratio(t_plain, t_shade, rng)
            print(f"{np.dtype(dtype).name:8s} {n_lights:6d} {n / ms / 1e6:12.2f} {n / mp / 1e6:15.2f} "
                  f"{mp / ms:7.2f} [{lo:5.2f}, {hi:5.2f}]")
    print("\npeak memory beyond inputs and output (tracemalloc), float32, 4 lights")
    for m in memory_sizes:
        args = _scene(m, 4, np.float32)
        out_bytes = m * 3 * 4
        tracemalloc.start()
        shade(*args[:4], eye=args[4])
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        print(f"  n = {m:.0e}: peak {peak / 1e6:8.1f} MB, of which output {out_bytes / 1e6:7.1f} MB -> "
              f"extra {(peak - out_bytes) / 1e6:6.1f} MB")


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m lightmodel.bench", description=__doc__.splitlines()[0])
    p.add_argument("what", choices=["shade"], help="which benchmark")
    p.add_argument("-n", type=float, default=1e6, help="points (default 1e6)")
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--quick", action="store_true", help="fewer points and no 1e7 memory run")
    a = p.parse_args(argv)
    if a.quick:
        bench_shade(int(2e5), repeats=3, memory_sizes=(int(1e6),))
    else:
        bench_shade(int(a.n), repeats=a.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
