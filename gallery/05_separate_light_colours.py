"""Separate La, Ld and Ls per light: what lightmodel expresses and VTK's built-in lighting ignores

In the classic model each light has its own ambient, diffuse and specular colours. Here a warm key
light has an orange diffuse colour but a cyan specular colour and a little blue ambient, and a
second light is a purple diffuse light with a white specular colour. VTK lights both diffuse and
specular terms with one colour per light (its diffuse colour), and adds ambient once from the
property, so its highlights come out orange and purple. The per-light ambient colours are summed
(ka·ΣLa·intensity) into the property's ambient colour, which VTK can express: only Ls ≠ Ld is lost.
The last section shows the three terms of the same scene one at a time.
"""

import lightmodel as lm
from lightmodel.tools.gallery import (
    Camera,
    Surface,
    View,
    render_reference,
    render_vtk,
    run_script,
    sphere,
    standard_panels,
    vtk_relation,
)

MATERIAL = lm.Material(ambient=0.35, diffuse=0.75, specular=0.85, shininess=45)
LIGHTS = [
    lm.PointLight((-3.0, 3.0, 5.0), ambient=(0.05, 0.1, 0.3), diffuse=(1.0, 0.55, 0.15), specular=(0.2, 0.95, 1.0)),
    lm.PointLight((4.0, -1.0, 4.0), ambient=(0.05, 0.0, 0.05), diffuse=(0.55, 0.25, 0.8), specular=(1.0, 1.0, 1.0),
                  intensity=0.8),
]


def build(scene):
    import pyvista as pv

    torus = pv.ParametricTorus(ringradius=1.0, crosssectionradius=0.38, u_res=120, v_res=60)
    surfaces = [Surface(sphere(96, radius=0.75, center=(-1.2, 0.0, 0.0)), MATERIAL, name="sphere"),
                Surface(torus.rotate_x(60).translate((1.1, 0.0, 0.0)), MATERIAL, name="torus")]
    view = View(surfaces, LIGHTS, Camera((0, 0, 7.4), (0, 0, 0), view_angle=30), window_size=(480, 300))
    scene.section("Per-light ambient, diffuse and specular colours", "Reference: lightmodel.shade per pixel (Phong).",
                  views=[view])
    standard_panels(scene, view, "phong", vtk=False)
    scene.panel("vtk-phong", "VTK built-in · Phong", lambda: render_vtk(view, "phong"), **vtk_relation(view))

    scene.section("The three terms one at a time", "The same lights on materials with only ka, only kd, only ks "
                  "(NumPy reference): ambient is ka·ΣLa, flat; diffuse is kd·Ld·max(N·L, 0); "
                  "specular is ks·Ls·max(V·R, 0)^ns.")
    for key, label, mat in (
        ("ambient", "ambient only: ka·ΣLa", lm.Material(ambient=MATERIAL.ka, diffuse=0)),
        ("diffuse", "diffuse only: kd·Ld·max(N·L, 0)", lm.Material(diffuse=MATERIAL.kd)),
        ("specular", "specular only: ks·Ls·max(V·R, 0)^ns", lm.Material(diffuse=0, specular=MATERIAL.ks,
                                                                         shininess=MATERIAL.ns)),
    ):
        v = view.replace(surfaces=[Surface(s.mesh, mat, name=s.name) for s in surfaces])
        scene.panel(f"term-{key}", label, lambda v=v: render_reference(v, "phong"))


if __name__ == "__main__":
    run_script(__file__)
