from pathlib import Path

import pyvista as pv
import lightmodel as lm

pl = pv.Plotter(shape=(1, 2), off_screen=True, window_size=(800, 400))
for col, shading in enumerate(["gouraud", "phong"]):
    pl.subplot(0, col)
    ball = pl.add_mesh(pv.Sphere(theta_resolution=16, phi_resolution=16), smooth_shading=True)
    lm.apply(ball, lm.Material(ambient=0.15, diffuse="tab:blue", specular=0.8, shininess=80),
             [lm.AmbientLight(), lm.PointLight((2, 3, 4), specular="gold")], shading=shading)
    pl.add_text(shading, font_size=12)
pl.screenshot(Path(__file__).resolve().parent / "images" / "example.png")  # the README's image
