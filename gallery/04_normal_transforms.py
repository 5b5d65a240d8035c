"""Normal transforms: a scaled and rotated actor, the wrong transform, and an actor of zero thickness

Normals are not moved like points. A normal n is defined by n·t = 0 for every tangent t; after
t' = M t that only holds for n' = (M⁻¹)ᵀ n. lightmodel uses lm.normal_matrix, the cofactor matrix
sign(det M)·cof(M) = |det M|·(M⁻¹)ᵀ, which needs no division. The first section lights a sphere
scaled non-uniformly and rotated; beside it, the same sphere with its normals moved by M itself
(computed with lm.shade on M-transformed normals): the shading slides along the long axis and the
highlight lands in the wrong place. The second section flattens a sphere to zero thickness
(scale 0 along z): (M⁻¹)ᵀ does not exist, VTK's inverse-transpose produces inf/NaN normals, while the
cofactor maps every normal to ±z and lights the disc correctly. The third section mirrors a sphere
(det M < 0): the winding of its triangles reverses, so the side facing the viewer is rasterised as
a back face. VTK then flips the normal inwards and lights the sphere from inside; lightmodel corrects
the two-sided test for the mirror and lights it as the sphere it still is.
"""

import numpy as np

import lightmodel as lm
from lightmodel.tools.gallery import (
    Camera,
    Surface,
    View,
    render_lightmodel,
    render_reference,
    render_vtk,
    rotation,
    run_script,
    scaling,
    sphere,
    standard_panels,
)

MATERIAL = lm.Material(ambient=0.1, diffuse=(0.85, 0.55, 0.25), specular=0.7, shininess=60)
M_SCALED = rotation((1, 0, 0), 25) @ rotation((0, 0, 1), 35) @ scaling(2.0, 0.55, 1.0)
M_FLAT = rotation((1, 0, 0), -55) @ scaling(1.5, 1.5, 0.0)
M_MIRROR = scaling(-1.3, 1.3, 1.3) @ rotation((1, 0, 0), 20)


def _matrix_text(name, m):
    return f"{name} =\n" + np.array2string(np.asarray(m)[:3, :3], precision=3, suppress_small=True)


def build(scene):
    ball = sphere(96)
    lights = [lm.AmbientLight(1.0), lm.PointLight((-2.0, 3.0, 6.0))]
    view = View([Surface(ball, MATERIAL, matrix=M_SCALED, name="sphere, scaled (2, 0.55, 1) and rotated")], lights,
                Camera((0, 0, 7.5), (0, 0, 0), view_angle=30), window_size=(320, 320))
    scene.section(
        "Scaled non-uniformly and rotated",
        _matrix_text("M (upper 3×3)", M_SCALED) + "\n" + _matrix_text("lm.normal_matrix(M) = sign(det)·cof(M)",
                                                                       lm.normal_matrix(M_SCALED)),
        views=[view])
    standard_panels(scene, view, "phong")
    scene.panel("wrong", "Normals moved with M (wrong)", lambda: render_reference(view, "phong", normal_transform="model"),
                differs="lm.shade on normals moved by M instead of (M⁻¹)ᵀ: they lean towards the stretched axis, "
                        "so the shading and the highlight are displaced")

    flat = View([Surface(ball, MATERIAL, matrix=M_FLAT, name="sphere flattened to zero thickness (scale 1.5, 1.5, 0)")],
                [lm.AmbientLight(1.0), lm.PointLight((0.5, 3.7, -1.0))],
                Camera((0, 0, 6.0), (0, 0, 0), view_angle=30), window_size=(320, 320))
    scene.section("Flattened to zero thickness", _matrix_text("M (upper 3×3)", M_FLAT) + "\n"
                  + _matrix_text("lm.normal_matrix(M)", lm.normal_matrix(M_FLAT)) + "\ndet M = 0: (M⁻¹)ᵀ does not exist.",
                  views=[flat])
    scene.panel("flat-ref", "NumPy reference · Phong", lambda: render_reference(flat, "phong"), reference=True)
    scene.panel("flat-vtk", "VTK built-in · Phong", lambda: render_vtk(flat, "phong"),
                differs="VTK inverts the singular normal matrix: inf/NaN normals, rendered as noise or black")
    scene.panel("flat-lm", "lightmodel shader · Phong", lambda: render_lightmodel(flat, "phong"), equivalent=True)
    scene.panel("flat-ref-gouraud", "NumPy reference · Gouraud", lambda: render_reference(flat, "gouraud"),
                differs="per-vertex lighting (for the NumPy backend's comparison)")
    scene.panel("flat-np", "lightmodel NumPy backend · Gouraud", lambda: render_lightmodel(flat, "gouraud", "numpy"),
                compare_to="flat-ref-gouraud", equivalent=True, note="compared with the per-vertex reference")

    mirrored = View([Surface(ball, MATERIAL, matrix=M_MIRROR, name="sphere mirrored (scale -1.3, 1.3, 1.3)")],
                    lights, Camera((0, 0, 7.5), (0, 0, 0), view_angle=30), window_size=(320, 320))
    scene.section("Mirrored (det M < 0)", _matrix_text("M (upper 3×3)", M_MIRROR)
                  + f"\ndet M = {np.linalg.det(np.asarray(M_MIRROR)[:3, :3]):.3f}: the triangles' winding is reversed.",
                  views=[mirrored])
    scene.panel("mirror-ref", "NumPy reference · Phong", lambda: render_reference(mirrored, "phong"), reference=True)
    scene.panel("mirror-vtk", "VTK built-in · Phong", lambda: render_vtk(mirrored, "phong"),
                differs="VTK takes the outer side for a back face and lights the sphere from inside")
    scene.panel("mirror-lm", "lightmodel shader · Phong", lambda: render_lightmodel(mirrored, "phong"), equivalent=True)
    scene.panel("mirror-ref-gouraud", "NumPy reference · Gouraud", lambda: render_reference(mirrored, "gouraud"),
                differs="per-vertex lighting (for the NumPy backend's comparison)")
    scene.panel("mirror-np", "lightmodel NumPy backend · Gouraud",
                lambda: render_lightmodel(mirrored, "gouraud", "numpy"), compare_to="mirror-ref-gouraud",
                equivalent=True, note="compared with the per-vertex reference")


if __name__ == "__main__":
    run_script(__file__)
