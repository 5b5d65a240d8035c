"""Flat, Gouraud and Phong side by side on one mesh

A coarse torus (28×14 quads, split into triangles) under one light. Flat shading lights each face
with its own geometric normal, so the facets show; Gouraud lights the vertices and interpolates, so
the surface looks smooth but the highlight is blotchy and follows the triangles; Phong
interpolates the normal and lights every pixel. lightmodel's flat shader lights every fragment with
the face normal (so the specular term still varies across a face, as in VTK's flat), while its
NumPy backend computes one colour per face at the face centre; each is compared with the matching
NumPy reference.
"""

import lightmodel as lm
from lightmodel.tools.gallery import Camera, Surface, View, render_lightmodel, rotation, run_script, standard_panels

MATERIAL = lm.Material(ambient=0.1, diffuse=(0.35, 0.7, 0.45), specular=0.7, shininess=50)
LIGHTS = [lm.AmbientLight(1.0), lm.PointLight((-2.5, 3.0, 5.0))]


def torus():
    import pyvista as pv

    t = pv.ParametricTorus(ringradius=1.0, crosssectionradius=0.42, u_res=28, v_res=14).clean()
    return t.compute_normals(cell_normals=False, split_vertices=False)


def build(scene):
    view = View([Surface(torus(), MATERIAL, matrix=rotation((1, 0, 0), -50), name="torus (28×14)")], LIGHTS,
                Camera((0, 0, 5.4), (0, 0, 0), view_angle=30), window_size=(320, 300))
    scene.section("lightmodel's three shadings, against per-pixel Phong", "Reference: lightmodel.shade per pixel with "
                  "interpolated normals (Phong).", views=[view])
    standard_panels(scene, view, "phong", numpy=False)
    scene.panel("lm-gouraud", "lightmodel shader · Gouraud", lambda: render_lightmodel(view, "gouraud"),
                differs="per-vertex lighting: the highlight is interpolated across triangles")
    scene.panel("lm-flat", "lightmodel shader · flat", lambda: render_lightmodel(view, "flat"),
                differs="one normal per face: the facets show")
    for shading in ("gouraud", "flat"):
        scene.section(f"{shading.capitalize()} against its own reference",
                      f"Reference: the NumPy model with {shading} shading.", views=[view])
        standard_panels(scene, view, shading, prefix=f"{shading}-", vtk=shading == "flat")


if __name__ == "__main__":
    run_script(__file__)
