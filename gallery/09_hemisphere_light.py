"""A hemisphere light beside a constant ambient light: the ant under a sky and over the ground

lm.HemisphereLight(sky, ground, up) is an ambient light that depends on direction: at a normal N
it contributes ka·La(N) with La(N) = intensity·mix(ground, sky, (1 + N·û)/2), the sky's colour
where the surface faces up, the ground's where it faces down, their mean on a vertical face. Here
the ant (pyvista's examples.load_ant, no download; its up is +y) under a pale blue sky over a
brown ground, beside the same ant under a constant ambient light of the mean colour, each with the
same dim white key light. The ΔE heatmap shows where the two part: most on the back and the
belly, least on the flanks. VTK has no hemisphere light: the closest it can do is the mean as a
constant ambient colour, which is the left image. (three.js's HemisphereLight is the same
irradiance weighted by the diffuse colour, kd/π, with up at +y: its images agree with these only
where ka = kd/π.)
"""

import lightmodel as lm
from lightmodel.tools.gallery import (
    Surface,
    View,
    fit_camera,
    render_lightmodel,
    render_reference,
    render_vtk,
    run_script,
    standard_panels,
)

SKY, GROUND = (0.55, 0.75, 1.0), (0.45, 0.3, 0.12)
MEAN = tuple((s + g) / 2 for s, g in zip(SKY, GROUND, strict=True))
MATERIAL = lm.Material(ambient=0.8, diffuse=(0.85, 0.8, 0.7), specular=0.25, shininess=30)
KEY = lm.DirectionalLight((-0.4, -0.6, -0.7), diffuse=0.35, specular=0.35)
HEMISPHERE = [lm.HemisphereLight(SKY, GROUND, up=(0, 1, 0)), KEY]
CONSTANT = [lm.AmbientLight(MEAN), KEY]


def build(scene):
    from pyvista import examples

    ant = examples.load_ant().compute_normals(cell_normals=False, split_vertices=True, feature_angle=35.0)
    surface = Surface(ant, MATERIAL, name=f"ant ({ant.n_cells} triangles)")
    camera = fit_camera([surface], direction=(0.9, 0.3, 1.0), view_up=(0, 1, 0), aspect=4 / 3)
    constant, hemisphere = (View([surface], lights, camera, window_size=(320, 240)) for lights in (CONSTANT, HEMISPHERE))

    scene.section("The hemisphere light against a constant ambient light of its mean colour",
                  "Reference: lightmodel.shade per pixel (Phong) under the constant ambient light.",
                  views=[constant, hemisphere])
    scene.panel("ref-constant", "NumPy reference · AmbientLight(mean)", lambda: render_reference(constant, "phong"),
                reference=True)
    scene.panel("ref-hemisphere", "NumPy reference · HemisphereLight", lambda: render_reference(hemisphere, "phong"),
                differs="the sky lights what faces up (+y) and the ground what faces down; on vertical faces "
                        "the two lights agree")
    scene.panel("lm-hemisphere", "lightmodel shader · HemisphereLight", lambda: render_lightmodel(hemisphere, "phong"),
                compare_to="ref-hemisphere", equivalent=True, note="compared with the NumPy reference of the "
                                                                   "hemisphere light")
    scene.panel("vtk-hemisphere", "VTK built-in · its closest: the mean", lambda: render_vtk(hemisphere, "phong"),
                equivalent=True, note="VTK has no hemisphere light: its closest configuration adds the mean "
                                      "colour as a constant ambient, the reference's light")

    scene.section("The hemisphere light per vertex", "Reference: lightmodel.shade per vertex, interpolated "
                  "(Gouraud), under the hemisphere light.", views=[hemisphere])
    standard_panels(scene, hemisphere, "gouraud", prefix="g-", vtk=False)


if __name__ == "__main__":
    run_script(__file__)
