"""Gouraud against Phong: a coarse and a fine sphere with a tight highlight

True Gouraud shading lights each vertex and interpolates the result, so a highlight smaller
than a triangle is smeared or lost on a coarse mesh; Phong shading interpolates the normal and
lights every pixel. On the fine sphere the two agree. VTK's OpenGL2 backend offers a "Gouraud"
interpolation that is really Phong: it lights per fragment either way, so its "Gouraud" image is
identical to its Phong one. lightmodel's Gouraud is per vertex, as the textbook defines it.
"""

import lightmodel as lm
from lightmodel.tools.gallery import (
    Camera,
    Surface,
    View,
    render_lightmodel,
    render_reference,
    render_vtk,
    run_script,
    sphere,
    standard_panels,
)

MATERIAL = lm.Material(ambient=0.08, diffuse=(0.18, 0.42, 0.82), specular=0.8, shininess=120)
LIGHTS = [lm.AmbientLight(1.0), lm.PointLight((2.0, 3.0, 7.0))]

VIEW = View(
    [Surface(sphere(10, center=(-1.15, 0, 0)), MATERIAL, name="coarse sphere (10×10)"),
     Surface(sphere(96, center=(1.15, 0, 0)), MATERIAL, name="fine sphere (96×96)")],
    LIGHTS,
    Camera(position=(0, 0, 4.9), focal_point=(0, 0, 0), view_angle=30),
    window_size=(520, 260),
)


def build(scene):
    scene.section(
        "What each one shows, against the per-pixel model",
        "Reference: lightmodel.shade evaluated per pixel on the interpolated normal (Phong).",
        views=[VIEW],
    )
    scene.panel("ref-phong", "NumPy reference · Phong", lambda: render_reference(VIEW, "phong"), reference=True)
    scene.panel("vtk-phong", "VTK built-in · Phong", lambda: render_vtk(VIEW, "phong"), equivalent=True)
    scene.panel("vtk-gouraud", "VTK built-in · 'Gouraud'", lambda: render_vtk(VIEW, "gouraud"),
                compare_to="vtk-phong", equivalent=True,
                note="compared with VTK's own Phong: VTK's 'Gouraud' is per-fragment lighting, the same image")
    scene.panel("lm-phong", "lightmodel shader · Phong", lambda: render_lightmodel(VIEW, "phong"), equivalent=True)
    scene.panel("lm-gouraud", "lightmodel shader · Gouraud", lambda: render_lightmodel(VIEW, "gouraud"),
                differs="true per-vertex lighting: on the coarse sphere the highlight falls between vertices and "
                        "is spread over whole triangles; on the fine sphere it nearly matches")
    scene.panel("ref-gouraud", "NumPy reference · Gouraud", lambda: render_reference(VIEW, "gouraud"),
                differs="the model evaluated per vertex and interpolated (what lightmodel's Gouraud computes)")

    scene.section(
        "lightmodel's Gouraud against the per-vertex model",
        "Reference: lightmodel.shade per vertex, interpolated (the definition of Gouraud shading).",
        views=[VIEW],
    )
    standard_panels(scene, VIEW, "gouraud", prefix="g-", vtk=False)


if __name__ == "__main__":
    run_script(__file__)
