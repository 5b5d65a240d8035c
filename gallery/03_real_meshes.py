"""Real meshes under a rig of coloured lights: the nut, the ant and the airplane

Three meshes bundled with pyvista (examples.load_nut, load_ant, load_airplane; no download), with
point normals split at 35° creases, lit by a red, a green and a blue point light and a dim white
directional fill, placed around each mesh in its own scale. Coloured lights mix on the surface:
where the red and green lobes overlap the surface turns yellow, highlights take the colour of the
light that makes them. Every light has Ld = Ls and La = 0, so VTK's one-colour lights express the
same rig and the two are configured to be equivalent.
"""

import numpy as np

import lightmodel as lm
from lightmodel.tools.gallery import Surface, View, fit_camera, run_script, standard_panels

MATERIAL = lm.Material(ambient=0.1, diffuse=0.65, specular=0.45, shininess=50)
RIG = [  # (colour, position in the camera's frame: right, up, towards the camera; in bounding radii)
    ((1.0, 0.25, 0.2), (-1.6, 1.4, 1.6)),
    ((0.25, 1.0, 0.3), (1.8, 0.6, 1.4)),
    ((0.3, 0.45, 1.0), (0.2, -1.8, 1.0)),
]


def rig(surface, camera):
    """The three coloured point lights (and the fill), scaled to the mesh and placed around the camera's view."""
    pts = surface.world_points()
    c = (pts.min(axis=0) + pts.max(axis=0)) / 2
    r = np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)) / 2
    fwd = np.asarray(camera.focal_point) - np.asarray(camera.position)
    fwd /= np.linalg.norm(fwd)
    up = np.asarray(camera.view_up, float)
    right = np.cross(fwd, up)
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    lights = [lm.AmbientLight(1.0)]
    for colour, (x, y, z) in RIG:
        pos = c + r * (x * right + y * up - z * fwd)
        lights.append(lm.PointLight(tuple(pos), diffuse=colour, specular=colour, intensity=0.8))
    lights.append(lm.DirectionalLight(tuple(fwd + 0.5 * up), diffuse=0.25, specular=0.25))
    return lights


def meshes():
    from pyvista import examples

    for name, loader, direction, up in (
        ("nut", examples.load_nut, (1.0, 0.4, 0.6), (0, 0, 1)),
        ("ant", examples.load_ant, (0.8, 0.9, 1.0), (0, 1, 0)),
        ("airplane", examples.load_airplane, (0.2, -0.6, 0.8), (0, 0, 1)),
    ):
        m = loader().compute_normals(cell_normals=False, split_vertices=True, feature_angle=35.0)
        yield name, m, direction, up


def build(scene):
    for name, mesh, direction, up in meshes():
        surf = Surface(mesh, MATERIAL, name=f"{name} ({mesh.n_cells} triangles)")
        cam = fit_camera([surf], direction=direction, view_up=up, aspect=1.0)
        view = View([surf], rig(surf, cam), cam, window_size=(320, 320))
        scene.section(f"The {name}", "Reference: lightmodel.shade per pixel (Phong).", views=[view])
        standard_panels(scene, view, "phong", prefix=f"{name}-")


if __name__ == "__main__":
    run_script(__file__)
