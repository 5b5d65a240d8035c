"""The same scene lit in display values (VTK's way, the default) and in linear light.

``python docs/linear.py`` writes docs/images/linear_vs_srgb.png (beside this script, from any folder).
In linear light the fall-off across the ball and under the spot is smoother (half the light
shows as sRGB 0.74, not 0.5), the shadow side keeps less ambient, and colours mix as light does.
"""
from pathlib import Path

import pyvista as pv
import lightmodel as lm

ball_material = lm.Material(ambient=0.25, diffuse="tab:orange", specular=0.4, shininess=40)
floor_material = lm.Material(ambient=0.25, diffuse=0.7)
lights = [lm.AmbientLight(0.3),
          lm.PointLight((3, -2, 4), temperature=3500, intensity=0.8),
          lm.DirectionalLight((1, 2, -0.5), diffuse=(0.45, 0.6, 1.0), intensity=0.35),
          lm.SpotLight((-2, -1, 3), (1.6, 1.0, -3.5), cone_angle=22, exponent=4, attenuation=(0.2, 0.15, 0.1))]

pl = pv.Plotter(shape=(1, 2), off_screen=True, window_size=(1000, 460), border=False)
pl.set_background("#202428")
for col, space in enumerate(["srgb", "linear"]):
    pl.subplot(0, col)
    ball = pl.add_mesh(pv.Sphere(radius=1.0, theta_resolution=96, phi_resolution=96), smooth_shading=True)
    floor = pl.add_mesh(pv.Plane(center=(0, 0, -1), i_size=7, j_size=7, i_resolution=70, j_resolution=70)
                        .triangulate().compute_normals(), smooth_shading=True)
    for actor, material in ((ball, ball_material), (floor, floor_material)):
        lm.apply(actor, material, lights, shading="phong", color_space=space)
    pl.camera_position = [(4.2, -4.6, 2.6), (-0.2, 0.2, -0.5), (0, 0, 1)]
    label = 'color_space="srgb" (default, as VTK)' if space == "srgb" else 'color_space="linear"'
    pl.add_text(label, position=(0.02, 0.93), viewport=True, font_size=12, color="white")
pl.screenshot(Path(__file__).resolve().parent / "images" / "linear_vs_srgb.png")
pl.close()
