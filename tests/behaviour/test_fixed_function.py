"""lightmodel's Gouraud Blinn–Phong against OpenGL's fixed-function pipeline (Mesa): an implementation nobody
here wrote.

The oracle is :mod:`tests.support.fixedfunction`: the legacy ``glLight``/``glMaterial``
pipeline in a compatibility-profile context of its own. It is first checked against
values worked by hand on a quad (the Blinn half vector at a local viewer, a light at
the eye, two-sided lighting by winding, the clamp of vertex colours before they are
interpolated, the refusal of shininess past 128), then lightmodel is compared with it
on a sphere and on an open bowl whose inside shows its back faces, at ΔE2000 over the
pixels both drew (mean < 1, and a bound on the largest, which the mean alone does not
give: lightmodel's Phong is within mean 1 of OpenGL's Blinn at ns = 64 and 128), the
coverage masks compared too, on both backends.

lightmodel runs with ``color_space="srgb"`` (its default): colours are used as the
numbers they are, with no decoding or encoding, which is what OpenGL does, so both
evaluate I = Σ ka·La + kd·Ld·max(N·L, 0) + ks·Ls·max(N·H, 0)^ns on the same values.
"""

from __future__ import annotations

import math

import colour
import numpy as np
import pytest
import pyvista as pv

import lightmodel as lm
from tests.support.fixedfunction import (
    MAX_LIGHTS,
    MAX_SHININESS,
    GLLight,
    GLMaterial,
    NoFixedFunction,
    camera_matrices,
    eye_coordinates,
    render_fixed_function,
    require_fixed_function,
)
from tests.support.render import offscreen_plotter

# ------------------------------------------------------------------------------------- a quad, worked by hand
# The square z = 0, corners (±1, ±1), normal +z, counter-clockwise seen from +z, split along (0, 2).
QUAD = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=float)
UP = np.tile([0.0, 0.0, 1.0], (4, 1))
FRONT = np.array([[0, 1, 2], [0, 2, 3]])
BACK = FRONT[:, ::-1].copy()  # the same triangles wound clockwise: their back faces the eye
# The eye at (0, 0, 2) looking down -z, a 90° frustum from z = -1 to -3: the quad fills the middle half.
VIEW = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -2], [0, 0, 0, 1]], dtype=float)
NEAR, FAR = 1.0, 3.0
PROJECTION = np.array([[1, 0, 0, 0], [0, 1, 0, 0],
                       [0, 0, (FAR + NEAR) / (NEAR - FAR), 2 * FAR * NEAR / (NEAR - FAR)], [0, 0, -1, 0]])
SIZE = (32, 32)
INSIDE = (slice(10, 22), slice(10, 22))  # pixels well inside the quad (it covers 8..23)

KA, KD, KS = (0.25, 0.25, 0.5), (0.3, 0.5, 0.2), (0.5, 0.3, 0.6)
LA, LD, LS = (0.2, 0.4, 0.1), (1.0, 0.5, 0.8), (0.9, 1.0, 0.6)

# At every corner, the unit vector to the eye is V = (∓1, ∓1, 2)/√6, so N·V = 2/√6 = 0.8165.
# A directional light along +z (L = N): H = unit(L + V), |L + V|² = 2 + 4/√6, so
#   N·H = (1 + 2/√6) / √(2 + 4/√6) = 1.8165 / 1.9060 = 0.95303            (Blinn, local viewer)
# against N·H = 1 with the viewer at infinity, and V·R = N·V = 0.8165 for Phong (R = L).
NV = 2 / math.sqrt(6)
NH_LOCAL = (1 + NV) / math.sqrt(2 + 2 * NV)


def quad_value(n_dot_l: float, spec: float) -> np.ndarray:
    """ka·La + kd·Ld·(N·L) + ks·Ls·spec per channel, in display levels (0..255)."""
    return 255 * np.array([a * la + d * ld * n_dot_l + s * ls * spec
                           for a, d, s, la, ld, ls in zip(KA, KD, KS, LA, LD, LS, strict=True)])


def quad_image(light_position, triangles=FRONT, normals=UP, ns=8.0):
    require_fixed_function()
    light = GLLight(light_position, ambient=LA, diffuse=LD, specular=LS)
    return render_fixed_function(QUAD, normals, triangles, [light], GLMaterial(KA, KD, KS, ns), VIEW, PROJECTION,
                                 SIZE).astype(float)


class TestOracle:
    """The harness against values worked by hand: what it draws is OpenGL's model, as the specification says."""

    def test_blinn_half_vector_at_a_local_viewer(self):
        img = quad_image((0, 0, 1, 0), ns=8)  # directional, towards +z: L = N at every corner
        expected = quad_value(1.0, NH_LOCAL ** 8)  # R 0.6564, G 0.5542, B 0.4553 → 167.4, 141.3, 116.1
        assert np.abs(img[INSIDE] - expected).max() <= 1.0
        # what the other models give is far from it: the comparison tells them apart
        for other in (quad_value(1.0, 1.0), quad_value(1.0, NV ** 8)):  # viewer at infinity; Phong
            assert np.abs(other - expected).max() > 20

    def test_point_light_at_the_eye(self):
        img = quad_image((0, 0, 0, 1), ns=4)  # L = V: N·L = N·H = 2/√6
        expected = quad_value(NV, NV ** 4)  # R 0.4949, G 0.4574, B 0.3427
        assert np.abs(img[INSIDE] - expected).max() <= 1.0

    def test_two_sided_lighting_follows_the_winding(self):
        lit = quad_value(1.0, NH_LOCAL ** 8)
        # Back faces towards the eye, normals away from it: lit with −N, as the front above.
        back = quad_image((0, 0, 1, 0), triangles=BACK, normals=-UP)
        assert np.abs(back[INSIDE] - lit).max() <= 1.0
        # Front faces with normals away from the eye: N·L = −1, the ambient term alone.
        away = quad_image((0, 0, 1, 0), triangles=FRONT, normals=-UP)
        assert np.abs(away[INSIDE] - quad_value(0.0, 0.0)).max() <= 1.0

    def test_vertex_colours_are_clamped_before_they_are_interpolated(self):
        require_fixed_function()
        # Orthographic, the quad filling the window: pixel column i is at u = (i + ½)/64 from the left edge.
        # Left corners face a light of diffuse 2 (vertex colour 2, clamped to 1), right ones are edge-on (0);
        # both triangles interpolate 1 − u, where unclamped colours would give min(2(1 − u), 1).
        normals = np.array([[0, 0, 1], [1, 0, 0], [1, 0, 0], [0, 0, 1]], dtype=float)
        img = render_fixed_function(QUAD, normals, FRONT, [GLLight((0, 0, 1, 0), diffuse=2.0, specular=0.0)],
                                    GLMaterial(diffuse=1.0), np.eye(4), np.eye(4), (64, 4)).astype(float)
        u = (np.arange(64) + 0.5) / 64
        assert np.abs(img - 255 * (1 - u)[None, :, None]).max() <= 1.0
        assert img[:, 16].max() < 200  # u = 0.26: 189 clamped; unclamped, white (the whole left half is)

    def test_shininess_past_128_is_refused(self):
        assert GLMaterial(shininess=MAX_SHININESS).shininess == 128.0
        for ns in (128.5, 1000.0, -1.0, float("nan")):
            with pytest.raises(ValueError, match=rf"shininess must be in \[0, 128\].*got {ns}"):
                GLMaterial(shininess=ns)

    @pytest.mark.parametrize(("change", "message"), [
        ({"points": np.zeros((4, 2))}, "points must be a finite"),
        ({"normals": np.zeros((4, 3))}, "normals must be finite, non-zero"),
        ({"triangles": [[0, 1, 4]]}, r"indices in \[0, 4\)"),
        ({"lights": [GLLight((0, 0, 1, 0))] * (MAX_LIGHTS + 1)}, "at most 8"),
        ({"view_matrix": np.eye(3)}, "view_matrix must be a finite 4×4"),
        ({"size": (0, 10)}, r"size must be \(width, height\)"),
        ({"background": 2.0}, r"background must be in \[0, 1\]"),
        ({"cull": "sides"}, "cull must be"),
    ])
    def test_bad_input_is_named_before_drawing(self, change, message):
        args = {"points": QUAD, "normals": UP, "triangles": FRONT, "lights": [GLLight((0, 0, 1, 0))],
                "material": GLMaterial(), "view_matrix": VIEW, "projection_matrix": PROJECTION, "size": SIZE}
        extra = {k: change.pop(k) for k in ("background", "cull") if k in change}
        args.update(change)
        with pytest.raises(ValueError, match=message):
            render_fixed_function(**args, **extra)

    def test_light_positions(self):
        with pytest.raises(ValueError, match="w 1 or 0"):
            GLLight((0, 0, 1, 0.5))
        with pytest.raises(ValueError, match="non-zero direction"):
            GLLight((0, 0, 0, 0))
        with pytest.raises(ValueError, match="diffuse must be a grey level or 3 finite numbers >= 0, got 'red'"):
            GLLight((0, 0, 1, 0), diffuse="red")
        assert eye_coordinates(VIEW, (0, 0, 2, 1)) == (0.0, 0.0, 0.0, 1.0)  # the eye is the origin
        assert eye_coordinates(VIEW, (1, 0, 0, 0)) == (1.0, 0.0, 0.0, 0.0)  # directions are not moved

    def test_camera_matrices_are_vtks(self):
        camera = pv.Camera()
        camera.position, camera.focal_point, camera.up = (0, 0, 2), (0, 0, 0), (0, 1, 0)
        camera.view_angle, camera.clipping_range = 90.0, (NEAR, FAR)
        view, proj = camera_matrices(camera, SIZE)
        np.testing.assert_allclose(view, VIEW, atol=1e-12)
        np.testing.assert_allclose(proj, PROJECTION, atol=1e-12)

    def test_a_vtk_context_on_the_thread_is_left_as_it_was(self):
        pl = offscreen_plotter((64, 64))
        try:
            pl.add_mesh(pv.Sphere(), color="tan")
            before = pl.screenshot(return_img=True).copy()
            quad_image((0, 0, 1, 0))
            with pytest.raises(ValueError):
                render_fixed_function(QUAD, UP, FRONT, [], GLMaterial(), VIEW, PROJECTION, (0, 0))
            pl.render()
            assert np.array_equal(pl.screenshot(return_img=True), before)
        finally:
            pl.close()

    def test_ci_fails_without_a_context(self, monkeypatch):
        import tests.support.fixedfunction as ff

        def no_context():
            raise NoFixedFunction("eglInitialize failed (EGL error 0x3001)")

        monkeypatch.setattr(ff, "context_info", no_context)
        monkeypatch.setattr(ff, "_INFO", {})
        monkeypatch.setenv("CI", "true")
        with pytest.raises(pytest.fail.Exception, match="fixed-function oracle: eglInitialize failed"):
            ff.require_fixed_function()
        monkeypatch.setenv("CI", "")  # on a developer's machine: skipped, with the reason
        with pytest.raises(pytest.skip.Exception, match="fixed-function oracle: eglInitialize failed"):
            ff.require_fixed_function()


# ------------------------------------------------------------------------------------- lightmodel against it
WINDOW = (240, 200)
# Sums stay below 1 in every channel whatever the normal, so no vertex colour is clamped (OpenGL clamps per
# vertex, lightmodel per fragment: the two agree only without saturation): asserted in the tests.
MATERIAL = {"ambient": 0.3, "diffuse": (0.4, 0.35, 0.3), "specular": 0.25}
LIGHTS = [
    lm.PointLight((2.0, -1.5, 3.0), ambient=0.1, diffuse=(0.8, 0.6, 0.4), specular=(0.7, 0.6, 0.5)),
    lm.DirectionalLight((1.0, 0.3, -0.4), ambient=(0.05, 0.1, 0.05), diffuse=(0.2, 0.4, 0.7),
                        specular=(0.3, 0.4, 0.6)),
    lm.PointLight((-3.0, -1.0, 0.5), diffuse=(0.3, 0.5, 0.3), specular=(0.4, 0.5, 0.4)),
]
CAMERA = [(0.5, -3.0, 2.5), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)]
# The inside of an open bowl, seen from above, is its back faces: both light them with −N (two-sided lighting).
BOWL_CAMERA = [(0.4, -1.2, 3.5), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
# The largest ΔE2000 allowed on any pixel: the mean bound alone does not tell Phong from Blinn here (Phong's
# highlights are narrower, but small: lightmodel's Phong is at mean 0.59 and 0.30 against OpenGL at ns = 64
# and 128, and at max 7.9 and 6.7). The NumPy backend hands VTK 8-bit vertex colours, which are interpolated
# after rounding: max 2.0 without any specular term. Measured with Blinn (Mesa 22.3 llvmpipe): max 0.82 on the
# shader backend, 2.09 on the NumPy one, no pixel more than 1 display level from OpenGL's on either.
MAX_DE = {"shader": 2.0, "numpy": 3.0}


def sphere():
    return pv.Sphere(radius=1.0, theta_resolution=40, phi_resolution=30)


def bowl():
    """The sphere below 50° from its pole: no cap, open at the top."""
    return pv.Sphere(radius=1.0, theta_resolution=40, phi_resolution=30, start_phi=50.0)


def unsaturated(material: lm.Material, lights) -> bool:
    """ka·ΣLa + kd·ΣLd + ks·ΣLs < 1 per channel: no vertex colour reaches 1, at any normal."""
    total = sum(np.multiply(material.ka, li.La) + np.multiply(material.kd, li.Ld) + np.multiply(material.ks, li.Ls)
                for li in lights)
    return bool(np.all(total < 1))


def gl_lights(lights, view):
    """lightmodel's world-frame lights as OpenGL's, in eye coordinates (directional: towards the light)."""
    out = []
    for li in lights:
        xyzw = (*li.position, 1.0) if li.kind == "point" else (*(-np.asarray(li.direction)), 0.0)
        out.append(GLLight(eye_coordinates(view, xyzw), ambient=li.La, diffuse=li.Ld, specular=li.Ls))
    return out


def delta_e(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """CIEDE2000 between two lists of sRGB display colours (uint8), with colour-science."""
    def lab(x):
        return colour.XYZ_to_Lab(colour.sRGB_to_XYZ(x.astype(float) / 255.0))
    return np.asarray(colour.delta_E(lab(a), lab(b), method="CIE 2000"))


def both_images(mesh, material, backend="shader", camera=CAMERA):
    """lightmodel's Gouraud and the fixed-function image of the same scene, same camera, same window:
    (lightmodel RGB, its coverage, OpenGL's RGB, its coverage, the arguments OpenGL drew with)."""
    require_fixed_function()
    pl = offscreen_plotter(WINDOW)
    try:
        pl.disable_anti_aliasing()
        pl.render_window.SetMultiSamples(0)  # pixel coverage exactly as OpenGL rasterises, no blended edges
        pl.set_background((0.0, 0.0, 0.0))
        actor = pl.add_mesh(mesh, color="white", smooth_shading=True)
        pl.camera_position = camera
        lm.apply(actor, material, LIGHTS, shading="gouraud", backend=backend)  # color_space="srgb"
        pl.render()
        img = np.asarray(pl.screenshot(return_img=True))[..., :3].copy()
        drawn = np.isfinite(pl.get_image_depth())
        view, proj = camera_matrices(pl.camera, WINDOW)  # after the render: VTK has set the clipping range
    finally:
        pl.close()
    glm = GLMaterial(material.ka, material.kd, material.ks, material.ns)
    args = (mesh.points, mesh.point_data["Normals"], mesh.regular_faces, gl_lights(LIGHTS, view), glm, view, proj,
            WINDOW)
    ff, ff_drawn = render_fixed_function(*args, coverage=True)
    return img, drawn, ff, ff_drawn, args


def differences(img, drawn, ff, ff_drawn):
    """ΔE2000 over the pixels both drew (mean, p95, max), after checking the coverage masks agree."""
    assert drawn.sum() > 10_000
    # the same triangles rasterised by the same rules: the masks agree but for a few ties on edges
    assert (drawn ^ ff_drawn).sum() <= 0.002 * drawn.sum()
    both = drawn & ff_drawn
    de = delta_e(img[both], ff[both])
    levels = int(np.abs(img[both].astype(int) - ff[both].astype(int)).max())
    return {"mean": float(de.mean()), "p95": float(np.percentile(de, 95)), "max": float(de.max()), "levels": levels}


#: Measured: the shader backend's mean ΔE2000 3e-5 to 5e-5 and no channel more than 1 display level off;
#: the NumPy backend's (8-bit vertex colours, rounded before VTK interpolates them) mean 0.26 to 0.29, 1 level.
MEAN_DE = {"shader": 1e-3, "numpy": 0.5}
LEVELS = {"shader": 1, "numpy": 2}


@pytest.mark.parametrize("backend", ["shader", "numpy"])
class TestGouraudBlinn:
    """lightmodel's Gouraud with ``specular_model="blinn"`` draws what OpenGL's fixed-function pipeline draws."""

    @pytest.mark.parametrize("ns", [8.0, 64.0, 128.0])
    def test_sphere(self, backend, ns):
        material = lm.Material(**MATERIAL, shininess=ns, specular_model="blinn")
        assert unsaturated(material, LIGHTS)
        de = differences(*both_images(sphere(), material, backend)[:4])
        assert de["mean"] < MEAN_DE[backend] and de["max"] < MAX_DE[backend], de
        assert de["levels"] <= LEVELS[backend], de

    def test_back_faces_of_an_open_bowl(self, backend):
        material = lm.Material(**MATERIAL, shininess=64.0, specular_model="blinn")
        img, drawn, ff, ff_drawn, args = both_images(bowl(), material, backend, BOWL_CAMERA)
        _, fronts = render_fixed_function(*args, coverage=True, cull="back")
        assert (ff_drawn & ~fronts).sum() > 0.5 * ff_drawn.sum()  # most of what is seen is the inside
        de = differences(img, drawn, ff, ff_drawn)
        assert de["mean"] < MEAN_DE[backend] and de["max"] < MAX_DE[backend], de
        assert de["levels"] <= LEVELS[backend], de

    def test_phong_is_told_apart(self, backend):
        """The same comparison with lightmodel's Phong (the default) fails: the bound can tell them apart."""
        material = lm.Material(**MATERIAL, shininess=128.0)
        de = differences(*both_images(sphere(), material, backend)[:4])
        assert de["max"] > 2 * MAX_DE[backend], de

    def test_without_specular_the_colours_agree(self, backend):
        """Ambient and diffuse need no Blinn: lightmodel's Gouraud and OpenGL's are within 1 display level
        (the shader backend) or the 8-bit rounding of the vertex colours (the NumPy backend)."""
        for mesh, camera in ((sphere(), CAMERA), (bowl(), BOWL_CAMERA)):
            img, drawn, ff, ff_drawn, _ = both_images(mesh, lm.Material(**{**MATERIAL, "specular": 0.0}), backend,
                                                      camera)
            both = drawn & ff_drawn
            assert np.abs(img[both].astype(int) - ff[both].astype(int)).max() <= (1 if backend == "shader" else 2)
