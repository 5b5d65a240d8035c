"""Phong's and Blinn's highlights side by side, at three shininess values

Material(specular_model="blinn") replaces Phong's lobe max(R·V, 0)^ns by Blinn's max(N·H, 0)^ns,
with the half vector H = unit(L + V) (still only where N·L > 0): the lobe of OpenGL's
fixed-function pipeline. Three spheres with ns = 8, 40 and 200, under one point light above and
to the left of the camera. At the same ns Blinn's highlight is wider, since the angle between N
and H is about half the angle between R and V; with ns four times Phong's the two lobes nearly
agree near their peak, and part where L and V are far apart (near the rims). Each lightmodel
panel is compared with the NumPy reference of its own model; VTK's built-in lighting has only
Phong's lobe, so it has no Blinn panel.
"""

import lightmodel as lm
from lightmodel.tools.gallery import Camera, Surface, View, render_lightmodel, render_reference, run_script, sphere

SHININESS = (8.0, 40.0, 200.0)
LIGHTS = [lm.AmbientLight(1.0), lm.PointLight((-3.0, 3.0, 6.0))]
CAMERA = Camera((0, 0, 7.6), (0, 0, 0), view_angle=30)


def material(ns, model):
    return lm.Material(ambient=0.08, diffuse=(0.55, 0.32, 0.18), specular=0.75, shininess=ns, specular_model=model)


def view(model, scale=1.0):
    """The three spheres (ns × ``scale``) with one specular model."""
    surfaces = [Surface(sphere(64, radius=0.9, center=(2.1 * (i - 1), 0.0, 0.0)), material(ns * scale, model),
                        name=f"sphere, ns = {ns * scale:g}") for i, ns in enumerate(SHININESS)]
    return View(surfaces, LIGHTS, CAMERA, window_size=(480, 180))


def build(scene):
    phong, blinn, blinn4 = view("phong"), view("blinn"), view("blinn", 4.0)
    scene.section("The same ns, both lobes", "Reference: lightmodel.shade per pixel (Phong shading) with Phong's lobe; "
                  "the Blinn panels' ΔE2000 heatmap shows where the lobes part.", views=[phong, blinn])
    scene.panel("ref-phong", "NumPy reference · Phong's lobe (R·V)", lambda: render_reference(phong, "phong"),
                reference=True)
    scene.panel("ref-blinn", "NumPy reference · Blinn's lobe (N·H)", lambda: render_reference(blinn, "phong"),
                differs="Blinn's lobe at the same ns is wider: the angle between N and H is about half "
                        "the angle between R and V")
    scene.panel("lm-blinn", "lightmodel shader · Blinn's lobe", lambda: render_lightmodel(blinn, "phong"),
                compare_to="ref-blinn", equivalent=True, note="compared with the NumPy reference of Blinn's lobe")

    scene.section("Blinn with four times the shininess", "Reference: Phong's lobe at ns = 8, 40, 200 (the panel "
                  "above); Blinn's at ns = 32, 160, 800.", views=[phong, blinn4])
    scene.panel("ref-phong-x4", "NumPy reference · Phong's lobe (R·V)", lambda: render_reference(phong, "phong"),
                reference=True)
    scene.panel("ref-blinn-x4", "NumPy reference · Blinn's lobe, 4 × ns", lambda: render_reference(blinn4, "phong"),
                differs="4 × ns makes the lobes agree near their peak (N·H ≈ cos(θ/2) where R·V = cos θ); they "
                        "part where the light and the eye are far apart")
    scene.panel("lm-blinn-x4", "lightmodel shader · Blinn's lobe, 4 × ns", lambda: render_lightmodel(blinn4, "phong"),
                compare_to="ref-blinn-x4", equivalent=True, note="compared with the NumPy reference of Blinn's lobe")

    scene.section("Gouraud with Blinn's lobe", "Reference: lightmodel.shade per vertex, interpolated (Gouraud), "
                  "Blinn's lobe.", views=[blinn])
    scene.panel("g-ref-blinn", "NumPy reference · Gouraud, Blinn", lambda: render_reference(blinn, "gouraud"),
                reference=True)
    scene.panel("g-lm-blinn", "lightmodel shader · Gouraud, Blinn", lambda: render_lightmodel(blinn, "gouraud"),
                equivalent=True)
    scene.panel("g-np-blinn", "lightmodel NumPy backend · Gouraud, Blinn",
                lambda: render_lightmodel(blinn, "gouraud", "numpy"), equivalent=True,
                note="the NumPy backend interpolates colours clamped per vertex (8-bit vertex colours)")


if __name__ == "__main__":
    run_script(__file__)
