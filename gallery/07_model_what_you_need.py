"""Model only what a scene requires: diffuse-only, one-light and full variants

lightmodel builds one shader program per lighting shape: the light kinds and counts become
constants, loops are unrolled, and a term whose coefficient is zero everywhere is not compiled at
all (no specular code, no exp/log, when ks·Ls is zero). The same mesh is lit three ways: diffuse
only (one point light, ks = 0), one light with the full material, and the full rig (ambient, two
point lights, a directional light, specular). The table gives the size of the GLSL lightmodel adds
(lm.glsl) and frame times measured interleaved in a larger window on a finer mesh, beside an empty
scene's frame (on Mesa llvmpipe most of a frame is a fixed cost), and the time of the NumPy model
(lm.shade) on the same mesh's vertices.
"""

import time

import numpy as np

import lightmodel as lm
from lightmodel.tools.gallery import (
    Camera,
    Surface,
    View,
    interleaved_frame_times,
    run_script,
    setup_lightmodel,
    setup_vtk,
    sphere,
    standard_panels,
)

KD = (0.75, 0.42, 0.2)
VARIANTS = {
    "diffuse only": (lm.Material(ambient=0.1, diffuse=KD),
                     [lm.AmbientLight(1.0), lm.PointLight((3.0, 4.0, 6.0))]),
    "one light": (lm.Material(ambient=0.1, diffuse=KD, specular=0.6, shininess=40),
                  [lm.AmbientLight(1.0), lm.PointLight((3.0, 4.0, 6.0))]),
    "full": (lm.Material(ambient=0.1, diffuse=KD, specular=0.6, shininess=40),
             [lm.AmbientLight(1.0), lm.PointLight((3.0, 4.0, 6.0), intensity=0.8),
              lm.PointLight((-5.0, 1.0, 3.0), diffuse=(0.3, 0.5, 1.0), specular=(0.3, 0.5, 1.0), intensity=0.7),
              lm.DirectionalLight((0.2, 1.0, -0.4), diffuse=0.3, specular=0.3)]),
}


def _glsl_size(material, lights):
    src = lm.glsl(material, lights, "phong")
    code = "\n".join(src[k] for k in ("vertex", "fragment", "geometry") if src.get(k))
    lines = [ln for ln in code.splitlines() if ln.strip() and not ln.strip().startswith("//")]
    return len(lines), len(code.encode()), src["key"]


def build(scene):
    mesh = sphere(64)
    views = {name: View([Surface(mesh, m, name="sphere (64×64)")], lights, Camera((0, 0, 4.6), (0, 0, 0)),
                        window_size=(260, 260)) for name, (m, lights) in VARIANTS.items()}
    for i, (name, view) in enumerate(views.items()):
        scene.section(f"Variant: {name}", "Reference: lightmodel.shade per pixel (Phong).", views=[view])
        standard_panels(scene, view, "phong", prefix=f"v{i}-", numpy=False)

    # Sizes and timings: a finer mesh filling a larger window, every plotter rendered in turn.
    big = sphere(200)
    timing_views = {n: View([Surface(big, v.surfaces[0].material)], v.lights, Camera((0, 0, 3.9), (0, 0, 0)),
                            window_size=(640, 640)) for n, v in views.items()}
    setups = {"empty scene": lambda: setup_vtk(View([], [], Camera((0, 0, 3.9), (0, 0, 0)), window_size=(640, 640)))}
    for n, v in timing_views.items():
        setups[f"{n}: lightmodel shader"] = lambda v=v: setup_lightmodel(v, "phong", "shader")
        setups[f"{n}: VTK built-in"] = lambda v=v: setup_vtk(v, "phong")
    times = interleaved_frame_times(setups, rounds=7)
    empty = times["empty scene"]["median"]
    pts = np.asarray(big.points, dtype=np.float32)
    nrm = np.asarray(big.point_data["Normals"], dtype=np.float32)
    rows = []
    for n, (m, lights) in VARIANTS.items():
        lines, size, key = _glsl_size(m, lights)
        runs = []
        for _ in range(5):
            t0 = time.perf_counter()
            lm.shade(pts, nrm, m, lights, eye=(0, 0, 3.9))
            runs.append(1000 * (time.perf_counter() - t0))
        shader, vtk = times[f"{n}: lightmodel shader"]["median"], times[f"{n}: VTK built-in"]["median"]
        rows.append([n, f"{key.lights}, ambient={key.ambient}, diffuse={key.diffuse}, specular={key.specular}",
                     lines, size, f"{shader:.1f} ({shader - empty:+.1f})", f"{vtk:.1f} ({vtk - empty:+.1f})",
                     f"{np.median(runs):.1f}"])
    scene.section("Shader sizes and frame times", "")
    scene.table(
        "What each variant compiles and costs",
        ["variant", "variant key", "GLSL lines (code, no comments)", "GLSL bytes", "shader ms/frame (− empty)",
         "VTK ms/frame (− empty)", f"lm.shade ms ({len(pts)} vertices, float32)"],
        rows,
        note=f"Frames: median of 7, 640×640 window, sphere of {big.n_points} vertices filling most of it, "
             f"all plotters rendered in turn; an empty scene's frame took {empty:.1f} ms. Differences of a few ms "
             "are within the drift of this machine (timings on a shared machine vary between runs). lm.shade: median of 5.",
    )


if __name__ == "__main__":
    run_script(__file__)
