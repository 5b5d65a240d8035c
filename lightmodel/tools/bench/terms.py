"""What each part of lightmodel's per-fragment block costs, beside VTK's own lighting.

Run ``python -m lightmodel.tools.bench.terms`` (about 3-5 minutes on 2 cores).
Not a test: nothing here asserts a time.

Method: the frame-rate bench's (:mod:`lightmodel.tools.bench.framerate`): one
window, every contender its own actor of the same sphere, interleaved runs,
CPU time with llvmpipe in the calling thread, shading cost = frame − empty
frame, ratio to VTK's cost per run, median and bootstrap 95 % interval. The
contenders are Phong variants that differ from the default (``phong``: the
key's own choices, GLSL's ``pow`` at ns = 30) by one part each, made by
editing the assembled source (so the pictures differ; only the cost is
compared):

``precise``      the precise specular form (``LM_SPECULAR_PRECISE``: series, ``log2``, ``exp2``)
``unrolled``     lights written out instead of the fixed-count loop
``no-normalize`` VTK's normal and ``V`` used as they come (no ``lm_normalize`` of N and of −P:
                 VTK's interpolated normal is renormalised by VTK already)
``no-colour``    without the colour wrapper (``color_fs``: the scalar colour c taken as 1)
``diffuse``      ks = 0 (no specular code)
``dropin``       plain ``lm.apply(actor)`` (VTK's colours and the renderer's lights)
``dropin-q``     the drop-in as it was before 2026-12-20: the ``|V − R|²`` specular form and the
                 product ka·La per fragment (no ``dot_specular``, no ``unit_ambient``)
``gouraud``      per-vertex lighting (``gouraud-precise``: with the precise specular form)
``gouraud-front`` one side lit per vertex: the key's one-sided variant (``LM_ONE_SIDE``) on an
                 actor that does not cull back faces (measurement only: back faces would show the
                 front side's light)
``gouraud-skip`` the lights of vertices facing away from the eye (N·V < 0) skipped (measurement
                 only: wrong at silhouettes)

Counting instructions (what the tables below are): ``--callgrind`` under valgrind, one light count
per run, then ``--counts`` on the dumps::

    LP_NUM_THREADS=0 valgrind --tool=callgrind --instr-atstart=no --smc-check=all-non-file \
        --callgrind-out-file=/tmp/cg python -m lightmodel.tools.bench.terms --callgrind \
        --vertices 10000 --window 300x300 --lights 8 --frames 2 --contenders phong,dropin,dropin-q
    python -m lightmodel.tools.bench.terms --counts /tmp/cg --frames 2

(about 1-2 minutes at 10k vertices, 6-8 minutes at 1e6; needs ``cc`` and valgrind's headers).

Measured (2026-12-19, 2-core VM under load 8-14 from other jobs, Mesa llvmpipe, VTK 9.7): time
intervals were ±10 % wide, too wide for parts of a few per cent, so the parts were counted with
callgrind instead (``LP_NUM_THREADS=0 valgrind --tool=callgrind --instr-atstart=no
--smc-check=all-non-file``, instrumentation started after compiling and the counters zeroed and
dumped around each contender's frames with callgrind's client requests; :func:`scene` builds the
same actors; 10k vertices, 300x300, 2 frames). Shading cost (instructions per frame minus the
empty frame's) over VTK's, before (f159166: precise form always) and after:

=================  ===========  ===========  ===========  ===========
contender          8 lights     8 lights     1 light      1 light
                   before       after        before       after
=================  ===========  ===========  ===========  ===========
phong              1.026        1.018        1.009        1.007
precise            (= phong)    1.026        (= phong)    1.009
unrolled           1.026        1.018        1.009        1.007
no-normalize       1.022        1.012        1.003        1.001
no-colour          1.026        1.018        1.009        1.007
diffuse            0.821        0.821        0.906        0.906
dropin             1.058        1.047        1.053        1.047
gouraud            0.708        0.675        0.938        0.937
=================  ===========  ===========  ===========  ===========

So at 8 lights, of VTK's cost: the precise specular form 0.8 %, the loop 0 (llvmpipe unrolls
the fixed-count loop itself: the same count), normalising N and V 0.6 %, the colour wrapper 0
(folded), the whole specular term 20 %; Gouraud's one evaluation per light per vertex 3 %. The
drop-in's extra 3-4 % over ``phong`` goes with lighting VTK's per-fragment colour locals
(``ambientColor``, ``diffuseColor``, ``specularColor``): constants in their place give 0.971 at 1
light (4000 vertices, 200x200), VTK's colour uniforms read directly 1.028; not resolved further.

Drop-in, re-measured 2026-12-20 (callgrind, same VM; ``--callgrind`` as above, 2 frames; before =
b1d103d, after = the drop-in's key with ``dot_specular`` and ``unit_ambient``; ``phong`` is the
same program before and after, within 0.0001):

=====================  ========  ========  ========  ========
point                  1 light   1 light   8 lights  8 lights
                       before    after     before    after
=====================  ========  ========  ========  ========
10k vertices, 300x300  1.047     1.024     1.047     1.020
1e3 vertices, 800x600  1.091     1.046     1.070     1.029
phong, 1e3, 800x600    1.013     1.013     1.027     1.027
=====================  ========  ========  ========  ========

Where the drop-in's extra went (4000 vertices, 200x200, each part removed alone): the product
ambientColor·La per fragment 2.2 % of VTK's cost at 1 light (1.6 % at 8; La is exactly 1 with
VTK's lights, so ``unit_ambient`` drops it with no change of any pixel); the ``|V − R|²`` form
over ``pow(V·R)`` 0.4 % (1.3 % at 8; for ns <= 128 the dot form errs by under 0.01 of a display
level, and it is VTK's own arithmetic: of the 36 scenes of tests/behaviour/test_dropin.py, 34 draw
the same pixels; "smooth specular" and "light kit" differ in 1 and 3 pixels by 1 level, 3 of the 4
now equal to VTK's, 1 newly off it by 1). What
stays at 1e3 vertices, 800x600, 1 light (large triangles: the per-fragment code is most of the
cost), each removed alone from the new drop-in (1.046): V's choice between parallel and
perspective projection (``lm_parallel``, per fragment) 1.4 %, the mirror test of
``gl_FrontFacing`` (``lm_mirror``) 1.2 %, renormalising VTK's normal 0.7 % (VTK's tube, edge and
glyph normals are not unit), the clamp 0.5 %, lm_normalize's zero guard on V 0.4 %, the V = 0 mask
0.1 %; all of them together 0.996. The first two were per-render values read per fragment; they
are now the key's ``parallel`` and ``mirror`` (``#define lm_parallel``, ``lm_mirror``: a program
per projection and per mirroring, compiled again at the first render after a change). Measured
after that (same command, 2 frames):

=====================  ========  ========
point                  1 light   8 lights
=====================  ========  ========
dropin, 10k, 300x300   1.011     1.011
dropin, 1e3, 800x600   1.022     1.016
phong, 10k, 300x300    0.992     1.006
phong, 1e3, 800x600    0.984     1.009
=====================  ========  ========

The
masked ``if (N·L > 0)`` of the light block as selects saves 0.6 % at 8 lights but is not exact
(0·Ld gives NaN where a light's colour overflows float32), so it is not used.

Gouraud at 10 vertices per covered pixel (1e6 vertices, 800x600, 1 frame; before this round's
changes, which leave Gouraud's two-sided program as it was):

=======================  ========  ========
contender                1 light   8 lights
=======================  ========  ========
gouraud                  1.035     1.097
gouraud-front            0.997     1.038
gouraud-skip             1.038     1.186
gouraud-front + skip     0.998     1.116
phong                    1.000     1.003
=======================  ========  ========

VTK's shading cost there is 2394 and 2570 M instructions per frame, most of it per triangle (2e6
triangles, mostly smaller than a pixel). At 8 lights, per frame (M instructions in llvmpipe's
compiled code: vertex shader, triangle set-up, fragment shader, vertex fetch): VTK 183, 164, 337,
41; gouraud 591, 206, 131, 45; gouraud-front 516, 164, 120, 22: the back sums cost 75 in the vertex
shader (the routing to two sums), 42 in set-up (three more varyings per term), 22 in fetch and 11
per fragment, 5.9 % of VTK's cost (3.8 % at 1 light). Skipping the vertices facing away saves
nothing on llvmpipe: a divergent ``if`` runs both ways under a mask, and the mask costs. One side
is sound only where no back face is drawn: the property's BackfaceCulling (then every face drawn
is a front face as GL winds it; the inner side where the matrix mirrors); FrontfaceCulling is not
enough (points and lines are not culled and face the front). That is ``backface_culling`` in the
key (``LM_ONE_SIDE``). With back faces culled on every actor (VTK's too: its shading cost falls to
1440 and 1616 M, half the triangles culled before their fragments), the same point:

===================================  ========  ========
contender                            1 light   8 lights
===================================  ========  ========
gouraud, both sides                  1.041     1.139
gouraud, one side (``LM_ONE_SIDE``)  1.001     1.063
===================================  ========  ========

and the same pixels (tests/backends/test_shader_culling.py). The shader backend gives the
one-sided variant to actors whose property culls back faces (and not front faces), and follows a
change of the culling at the next render.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np

from .framerate import light_directions, sphere_mesh, summarize_point

__all__ = ["main", "EDITS"]

#: Source edits per contender: (stage, tag, old, new) applied to the assembled replacements.
EDITS: dict[str, list[tuple[str, str, str, str]]] = {
    "no-normalize": [("fragment", "//VTK::Light::Impl", "vec3 N = lm_normalize(normalVCVSOutput);",
                      "vec3 N = normalVCVSOutput;"),
                     ("fragment", "//VTK::Light::Impl", "lm_normalize(-P)", "normalize(-P)")],
    "no-colour": [("fragment", "//VTK::Color::Impl", "", "//VTK::Color::Impl\n  vec3 lm_c = vec3(1.0);")],
    # measurement only (the pictures differ where back faces or silhouettes show): skipping the
    # lights of vertices facing away from the eye (gouraud-front is a key, in _edited)
    "gouraud-skip": [("vertex", "//VTK::Light::Impl", "  for (int k = 0; k < ",
                      "  if (dot(N, V) >= 0.0) for (int k = 0; k < ")],
}


@contextlib.contextmanager
def _edited(name: str, precise: bool) -> Iterator[None]:
    """The shader backend assembling ``name``'s edited source (and the precise form if asked;
    ``dropin-q``: the drop-in's key without the dot specular form and the unit ambient)."""
    import dataclasses

    from lightmodel.backends import shader

    original = shader.assemble

    def assemble(key: Any) -> Any:
        if precise:
            key = dataclasses.replace(key, precise_specular=True, dot_specular=False)
        if name == "dropin-q":
            key = dataclasses.replace(key, dot_specular=False, unit_ambient=False)
        if name == "gouraud-front":  # the one-sided program (LM_ONE_SIDE) on an actor that culls nothing
            key = dataclasses.replace(key, backface_culling=True)
        a = original(key)
        reps = []
        for r in a["replacements"]:
            code = r.code
            for stage, tag, old, new in EDITS.get(name, []):
                if r.stage == stage and r.tag == tag:
                    if old and old not in code:
                        raise RuntimeError(f"{name}: {old!r} is not in the {tag} replacement")
                    code = code.replace(old, new) if old else new
            reps.append(dataclasses.replace(r, code=code))
        return {"replacements": reps, "uniforms": a["uniforms"]}

    shader.assemble = assemble
    try:
        yield
    finally:
        shader.assemble = original


_clock: Callable[[], float] = time.process_time  # CPU time: llvmpipe draws in this thread


def scene(n_vertices: int, window: tuple[int, int], n_lights: int,
          contenders: Sequence[str]) -> tuple[Any, dict[str, Any], list[object]]:
    """The plotter, one actor per contender (``vtk`` and the edited variants; ``empty`` has none), every
    program compiled, and the lightings (kept alive with the plotter)."""
    import pyvista as pv

    import lightmodel as lm
    from lightmodel.backends.shader import ShaderBackend

    mesh = sphere_mesh(n_vertices)
    pl = pv.Plotter(off_screen=True, window_size=window)
    pl.render_window.SetMultiSamples(0)
    pl.set_background("black")
    pl.remove_all_lights()
    lights: list[lm.Light] = [lm.AmbientLight(1.0)]
    col = (1.0, 0.9, 0.8)
    for d in light_directions(n_lights):
        pl.add_light(pv.Light(position=tuple(-d), focal_point=(0, 0, 0), color=col, intensity=0.6 / np.sqrt(n_lights),
                              light_type="scene light"))
        lights.append(lm.DirectionalLight(d, diffuse=col, specular=col, intensity=0.6 / np.sqrt(n_lights)))
    kw = dict(color=(0.8, 0.6, 0.4), ambient=0.1, diffuse=0.7, specular=0.4, specular_power=30, smooth_shading=True)
    mat = lm.Material(ambient=0.1 * np.array((0.8, 0.6, 0.4)), diffuse=0.7 * np.array((0.8, 0.6, 0.4)),
                      specular=0.4, shininess=30)
    actors: dict[str, Any] = {}
    keep: list[object] = []  # the lightings, alive until the plotter closes
    for name in contenders:
        if name == "empty":
            continue
        a = actors[name] = pl.add_mesh(mesh, **kw)
        if name == "vtk":
            continue
        if name.startswith("dropin"):
            with _edited(name, precise=False):
                keep.append(lm.apply(a))
            continue
        with _edited(name, precise=name.endswith("precise")):
            keep.append(ShaderBackend(a, pl.renderer, mat.replace(specular=0) if name == "diffuse" else mat, lights,
                                      "gouraud" if name.startswith("gouraud") else "phong",
                                      loop="unrolled" if name == "unrolled" else "loop"))
    pl.camera_position = [(0, 0, 3.2), (0, 0, 0), (0, 1, 0)]
    win = pl.render_window
    for name in actors:  # compile everything once
        for a in actors.values():
            a.SetVisibility(a is actors[name])
        win.Render()
    return pl, actors, keep


def run(n_vertices: int, window: tuple[int, int], n_lights: int, contenders: Sequence[str], runs: int = 9,
        frames: int = 2) -> dict[str, list[float]]:
    """Per-run frame times (s) of each contender (``empty`` and ``vtk`` included)."""
    pl, actors, _keep = scene(n_vertices, window, n_lights, contenders)
    win = pl.render_window
    times: dict[str, list[float]] = {name: [] for name in contenders}
    for _run in range(runs):
        for name in contenders:
            for key, a in actors.items():
                a.SetVisibility(key == name)
            win.Render()
            win.WaitForCompletion()
            t0 = _clock()
            for _ in range(frames):
                win.Render()
                win.WaitForCompletion()
            times[name].append((_clock() - t0) / frames)
    pl.close()
    return times


_SHIM = r"""
#include <valgrind/callgrind.h>
int lm_cg_running(void) { return RUNNING_ON_VALGRIND; }
void lm_cg_start(void) { CALLGRIND_START_INSTRUMENTATION; }
void lm_cg_zero(void) { CALLGRIND_ZERO_STATS; }
void lm_cg_dump(const char *s) { CALLGRIND_DUMP_STATS_AT(s); }
"""


def count(n_vertices: int, window: tuple[int, int], n_lights: int, contenders: Sequence[str],
          frames: int = 2) -> None:
    """Instruction counts per contender, under callgrind: the counters zeroed before and dumped after
    each contender's frames (callgrind's client requests, through a shim compiled with ``cc`` in a
    temporary folder), one dump named ``<contender>@<lights>`` each; :func:`read_counts` reads them."""
    import ctypes
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        src, lib = os.path.join(folder, "shim.c"), os.path.join(folder, "shim.so")
        with open(src, "w") as f:
            f.write(_SHIM)
        subprocess.run(["cc", "-O1", "-shared", "-fPIC", "-o", lib, src], check=True, capture_output=True)
        cg = ctypes.CDLL(lib)
    if not cg.lm_cg_running():
        raise SystemExit("--callgrind: run under valgrind --tool=callgrind --instr-atstart=no (see the module notes)")
    pl, actors, _keep = scene(n_vertices, window, n_lights, contenders)
    win = pl.render_window
    cg.lm_cg_start()
    for name in contenders:
        for key, a in actors.items():
            a.SetVisibility(key == name)
        win.Render()
        win.WaitForCompletion()
        cg.lm_cg_zero()
        for _ in range(frames):
            win.Render()
            win.WaitForCompletion()
        cg.lm_cg_dump(f"{name}@{n_lights}".encode())
    pl.close()


def read_counts(prefix: str, frames: int = 2) -> dict[str, dict[str, float]]:
    """Per light count, per contender: instructions per frame (millions) and the shading cost's ratio
    to VTK's (frame minus the empty frame), from the dumps ``<prefix>.<n>`` that :func:`count` made."""
    import glob
    import re

    rows: dict[str, dict[str, int]] = {}
    for path in glob.glob(glob.escape(prefix) + ".*"):
        if not os.path.isfile(path) or os.path.islink(path):
            continue
        with open(path, errors="replace") as f:
            text = f.read()
        name = re.search(r"^desc: Trigger: Client Request: (\S+)@(\d+)$", text, re.M)
        total = re.search(r"^(?:summary|totals): (\d+)", text, re.M)
        if name and total:
            rows.setdefault(name.group(2), {})[name.group(1)] = int(total.group(1))
    out: dict[str, dict[str, float]] = {}
    for k, r in rows.items():
        if "empty" not in r or "vtk" not in r:
            raise ValueError(f"{prefix}: the dumps of {k} light(s) lack the empty or the vtk contender")
        base = r["vtk"] - r["empty"]
        out[k] = {n: (v - r["empty"]) / base for n, v in r.items() if n != "empty"}
        out[k]["vtk_Minstr"] = base / frames / 1e6
    return out


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    """Command line: ``python -m lightmodel.tools.bench.terms [--vertices N] [--lights K] [--window WxH]``."""
    p = argparse.ArgumentParser(prog="python -m lightmodel.tools.bench.terms", description=(__doc__ or "").split("\n")[0])
    p.add_argument("--vertices", type=int, default=10_000)
    p.add_argument("--lights", type=str, default="1,8", help="comma-separated light counts")
    p.add_argument("--window", type=str, default="800x600")
    p.add_argument("--runs", type=int, default=9)
    p.add_argument("--frames", type=int, default=2)
    p.add_argument("--contenders", type=str, default="",
                   help="comma-separated, after empty and vtk (default: the table's Phong variants and dropin)")
    p.add_argument("--callgrind", action="store_true",
                   help="count instructions instead of timing (under valgrind; one light count per run)")
    p.add_argument("--counts", type=str, default="", metavar="PREFIX",
                   help="print the ratios of the dumps PREFIX.* that --callgrind made, and stop")
    args = p.parse_args(argv)
    if args.counts:
        counts = read_counts(args.counts, args.frames)
        for lights, r in counts.items():
            ratios = {n: v for n, v in r.items() if n != "vtk_Minstr"}
            print(f"{lights} light(s): VTK's shading {r['vtk_Minstr']:.2f} M instructions per frame; cost / VTK's: "
                  + ", ".join(f"{n} {v:.4f}" for n, v in sorted(ratios.items(), key=lambda nv: nv[1])))
        return {"counts": counts}
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    os.environ.setdefault("LP_NUM_THREADS", "0")
    window = (int(args.window.split("x")[0]), int(args.window.split("x")[1]))
    names = (args.contenders.split(",") if args.contenders else
             ["phong", "precise", "unrolled", "no-normalize", "no-colour", "diffuse", "dropin"])
    if args.callgrind:
        count(args.vertices, window, int(args.lights.split(",")[0]), ["empty", "vtk", *names], args.frames)
        return {}
    out: dict[str, Any] = {}
    print(f"{'L':>2} {'vtk ms':>7}  " + "  ".join(f"{n + '/vtk':>20}" for n in names))
    for k in (int(x) for x in args.lights.split(",")):
        s = summarize_point(run(args.vertices, window, k, ["empty", "vtk", *names], max(7, args.runs), args.frames))
        out[str(k)] = s
        print(f"{k:>2} {s['vtk']['cost_ms']:7.2f}  " + "  ".join(
            f"{s[n]['ratio']:.3f} [{s[n]['ci_lo']:.3f}, {s[n]['ci_hi']:.3f}]".rjust(20) for n in names), flush=True)
    print(f"{args.vertices} vertices, {window[0]}x{window[1]}; ratios: shading cost / VTK's, median of "
          f"{max(7, args.runs)} interleaved runs [bootstrap 95 % CI], CPU time")
    return out


if __name__ == "__main__":  # pragma: no cover
    main(sys.argv[1:])
