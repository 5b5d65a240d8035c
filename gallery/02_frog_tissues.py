"""Scientific data: the frog tissue volume, contoured and coloured by tissue label

The frog tissue segmentation bundled with pyvista (pyvista/examples/frog_tissues.vti, 500×470×136
labels, no download) is subsampled 3×3×2 and turned into one surface per tissue with
ImageData.contour_labels (surface nets, smoothed). Each triangle carries its tissue's colour from a
categorical colour map (matplotlib's tab20), which multiplies ka and kd, as VTK applies mapped
scalar colours. lightmodel and VTK are configured to be equivalent here: grey ka and kd, and one
colour per light.
"""

import numpy as np

import lightmodel as lm
from lightmodel.tools.gallery import (
    Surface,
    View,
    fit_camera,
    label_colors,
    render_lightmodel,
    run_script,
    standard_panels,
)

MATERIAL = lm.Material(ambient=0.22, diffuse=0.85, specular=0.35, shininess=40)


def frog_surface() -> Surface:
    from pyvista import examples

    volume = examples.load_frog_tissues()
    sub = volume.extract_subset((0, 499, 0, 469, 0, 135), rate=(3, 3, 2))
    mesh = sub.contour_labels(boundary_style="external", output_mesh_type="triangles")
    mesh = mesh.compute_normals(cell_normals=False, split_vertices=False, consistent_normals=False,
                                auto_orient_normals=False)
    labels = np.asarray(mesh.cell_data["boundary_labels"]).reshape(len(mesh.cell_data["boundary_labels"]), -1)[:, 0]
    return Surface(mesh, MATERIAL, colors=label_colors(labels, "tab20"),
                   name=f"frog tissues ({mesh.n_cells} triangles, {len(np.unique(labels))} labels)")


def build(scene):
    surf = frog_surface()
    cam = fit_camera([surf], direction=(0.0, -0.55, 1.0), view_up=(0, 1, 0), aspect=440 / 340)
    c = np.asarray(cam.position)
    lights = [lm.AmbientLight(1.0),
              lm.PointLight(tuple(c + (150.0, 250.0, 50.0)), diffuse=0.9, specular=0.9),
              lm.DirectionalLight((1.0, 0.6, -0.5), diffuse=0.35, specular=0.35)]
    view = View([surf], lights, cam, window_size=(440, 340))
    scene.section("Tissue surfaces, coloured by label", "Reference: lightmodel.shade per pixel (Phong).", views=[view])
    standard_panels(scene, view, "phong")
    scene.section("Gouraud on the same data", "Reference: the per-vertex model; 168k triangles make Gouraud "
                  "and Phong nearly indistinguishable here.", views=[view])
    standard_panels(scene, view, "gouraud", prefix="g-", vtk=False, numpy=False)
    scene.panel("g-np-gouraud", "lightmodel NumPy backend · Gouraud", lambda: render_lightmodel(view, "gouraud", "numpy"),
                differs="the NumPy backend lights per vertex with per-point colours, so each triangle's label colour "
                        "is averaged to its vertices and blends across tissue boundaries; the shader keeps the "
                        "per-cell colour per fragment")


if __name__ == "__main__":
    run_script(__file__)
