"""Extremes: shininess from 0 to 10⁴, grazing light, a mesh far from the origin

Six spheres with shininess 0, 1, 10 (top row) and 128, 1000, 10⁴ (bottom row): at 0 the specular
term is ks·Ls wherever N·L > 0 (0⁰ = 1), at 10⁴ the highlight is a few pixels. VTK clamps its
specular power at 128 (vtkProperty::SetSpecularPower), so its bottom-middle and bottom-right
spheres show the ns = 128 highlight: that is the only place VTK and lightmodel part. lightmodel
evaluates (V·R)^ns as exp(ns·log1p(−|V−R|²/2)), accurate near the highlight's centre even for huge
ns. Then a plane and a ball lit by a strong light just above the plane, where N·L is tiny and the
terminator is long; and a sphere 10⁷ units from the origin, where float32 positions alone would be
off by a unit: VTK shifts and scales coordinates and lightmodel works in VTK's view coordinates.
"""

import numpy as np

import lightmodel as lm
from lightmodel.tools.gallery import Camera, Surface, View, run_script, sphere, standard_panels, translation

SHININESS = (0.0, 1.0, 10.0, 128.0, 1000.0, 1e4)
FAR = np.array([1e7, -1e7, 1e7])


def shininess_view():
    surfaces = []
    for i, ns in enumerate(SHININESS):
        x, y = (i % 3 - 1) * 2.3, (0.5 - i // 3) * 2.3
        m = lm.Material(ambient=0.1, diffuse=(0.25, 0.35, 0.6), specular=0.75, shininess=ns)
        surfaces.append(Surface(sphere(80, center=(x, y, 0)), m, name=f"sphere ns={ns:g}"))
    lights = [lm.AmbientLight(1.0), lm.DirectionalLight((-0.35, -0.4, -1.0))]
    return View(surfaces, lights, Camera((0, 0, 13.0), (0, 0, 0), view_angle=30), window_size=(480, 330))


def grazing_view():
    import pyvista as pv

    ground = pv.Plane(center=(0, 0, 0), direction=(0, 0, 1), i_size=6, j_size=6, i_resolution=60, j_resolution=60)
    mat = lm.Material(ambient=0.15, diffuse=(0.8, 0.75, 0.65), specular=0.4, shininess=20)
    light = lm.PointLight((-3.4, 2.2, 0.1), diffuse=1.0, specular=1.0, intensity=3.0)
    surfaces = [Surface(ground, mat, name="ground plane"),
                Surface(sphere(96, radius=0.9, center=(0.3, 0.6, 0.9)), mat, name="ball")]
    return View(surfaces, [lm.AmbientLight(1.0), light], Camera((0.0, -7.0, 4.5), (0, 0.3, 0.4), (0, 0, 1), 30),
                window_size=(400, 300))


def far_view():
    mat = lm.Material(ambient=0.1, diffuse=(0.3, 0.75, 0.45), specular=0.7, shininess=90)
    surf = Surface(sphere(96), mat, matrix=translation(*FAR), name="sphere centred at (1e7, −1e7, 1e7)")
    lights = [lm.AmbientLight(1.0), lm.PointLight(tuple(FAR + (3.0, 4.0, 6.0)))]
    return View([surf], lights, Camera(tuple(FAR + (0.0, 0.0, 4.6)), tuple(FAR), (0, 1, 0), 30), window_size=(300, 300))


def build(scene):
    view = shininess_view()
    scene.section("Shininess 0, 1, 10 (top) and 128, 1000, 10⁴ (bottom)",
                  "Reference: lightmodel.shade per pixel. VTK clamps the specular power at 128: its two "
                  "bottom-right spheres are lit with ns = 128, which the heatmap shows as rings around the "
                  "highlights; everywhere else it agrees.", views=[view])
    standard_panels(scene, view, "phong", prefix="ns-")

    view = grazing_view()
    scene.section("Grazing light", "A point light (intensity 3) 0.1 above the plane, just beyond its far-left "
                  "corner: N·L on the plane falls from about 0.1 near the light to 0.02 far from it, and the "
                  "ball's terminator runs across its face.", views=[view])
    standard_panels(scene, view, "phong", prefix="grazing-")

    view = far_view()
    scene.section("A mesh 1.7·10⁷ from the origin", "The model matrix translates a unit sphere by (1e7, −1e7, 1e7); "
                  "camera and light are placed relative to it. The reference works in float64.", views=[view])
    standard_panels(scene, view, "phong", prefix="far-")


if __name__ == "__main__":
    run_script(__file__)
