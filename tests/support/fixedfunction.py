"""OpenGL's fixed-function pipeline as an oracle: Blinn–Phong Gouraud shading by Mesa, not by lightmodel.

The legacy pipeline (``glLight``, ``glMaterial``, ``GL_LIGHTING``) lights each
vertex with the Blinn–Phong model of the OpenGL specification (2.1, §2.14.1),
clamps the vertex colour to [0, 1] and interpolates it across the triangle.
With the settings fixed here (local viewer, two-sided lighting, no global
ambient, no emission, attenuation (1, 0, 0), spot cut-off 180) the colour of
a vertex is, per channel::

    I = Σ_lights [ a_cm·a_cl + d_cm·d_cl·max(N·L, 0) + f·s_cm·s_cl·max(N·H, 0)^s_rm ]

with N the unit normal (``GL_NORMALIZE``), L the unit vector to the light,
V the unit vector to the eye, H = unit(L + V), and f = 1 where N·L > 0, else 0.
Back faces (clockwise in the window) are lit with −N. Nothing of lightmodel is
imported: this is numpy and ctypes against the system's EGL and OpenGL, in a
compatibility-profile context of its own on a pbuffer, so the image is an
implementation nobody here wrote.

Defines
-------
GLLight
    One light as OpenGL takes it: a homogeneous position in eye coordinates
    (w = 1 positional, w = 0 directional: the direction towards the light) and
    ambient, diffuse and specular colours.
GLMaterial
    ambient, diffuse, specular and shininess (0 to 128, what OpenGL accepts).
render_fixed_function
    The image of a triangle mesh under lights, material and camera matrices:
    H×W×3 uint8, the top row first (as a pyvista screenshot), and optionally
    the mask of pixels drawn.
camera_matrices
    A VTK (or pyvista) camera's view and projection matrices for a window size,
    as numpy arrays, the same ones VTK draws with.
eye_coordinates
    A world-space homogeneous point or direction in eye coordinates.
require_fixed_function
    Fail (under ``CI=true``) or skip (elsewhere) unless such a context can be
    made, as :func:`tests.support.render.require_gl` does for VTK's.
context_info
    Which EGL platform the context is made on, and OpenGL's version, renderer
    and profile.
NoFixedFunction
    No compatibility-profile OpenGL context could be made (a RuntimeError).

Examples
--------
>>> import numpy as np
>>> _ = require_fixed_function()  # fails under CI=true, skips elsewhere, without a context
>>> quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
>>> normals = np.tile([0.0, 0.0, 1.0], (4, 1))
>>> triangles = np.array([[0, 1, 2], [0, 2, 3]])
>>> light = GLLight((0, 0, 1, 0), diffuse=(0.4, 0.2, 1.0))
>>> img = render_fixed_function(quad, normals, triangles, [light], GLMaterial(diffuse=1.0),
...                             np.eye(4), np.eye(4), (8, 8))
>>> img.shape, img[4, 4].tolist()
((8, 8, 3), [102, 51, 255])
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = ["GLLight", "GLMaterial", "render_fixed_function", "camera_matrices", "eye_coordinates",
           "context_info", "require_fixed_function", "NoFixedFunction", "MAX_SHININESS", "MAX_LIGHTS",
           "MAX_SIZE"]

#: The largest specular exponent OpenGL accepts (``glMaterial(GL_SHININESS)``; more is GL_INVALID_VALUE).
MAX_SHININESS = 128.0
#: The lights drawn at most (OpenGL guarantees GL_MAX_LIGHTS >= 8).
MAX_LIGHTS = 8
#: The largest image side rendered here (a pbuffer this size is a few MB).
MAX_SIZE = 4096

# EGL (egl.h, eglext.h)
_EGL_SUCCESS = 0x3000
_EGL_ALPHA_SIZE, _EGL_BLUE_SIZE, _EGL_GREEN_SIZE, _EGL_RED_SIZE = 0x3021, 0x3022, 0x3023, 0x3024
_EGL_DEPTH_SIZE, _EGL_SAMPLES, _EGL_SURFACE_TYPE, _EGL_NONE = 0x3025, 0x3031, 0x3033, 0x3038
_EGL_RENDERABLE_TYPE, _EGL_HEIGHT, _EGL_WIDTH = 0x3040, 0x3056, 0x3057
_EGL_PBUFFER_BIT, _EGL_OPENGL_BIT = 0x0001, 0x0008
_EGL_EXTENSIONS, _EGL_VERSION, _EGL_DRAW, _EGL_READ = 0x3055, 0x3054, 0x3059, 0x305A
_EGL_OPENGL_API = 0x30A2
_EGL_CONTEXT_MAJOR_VERSION, _EGL_CONTEXT_MINOR_VERSION = 0x3098, 0x30FB
_EGL_CONTEXT_OPENGL_PROFILE_MASK, _EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT = 0x30FD, 0x0002
_EGL_PLATFORM_SURFACELESS_MESA = 0x31DD

# OpenGL (gl.h, glext.h)
_GL_DEPTH_BUFFER_BIT, _GL_COLOR_BUFFER_BIT = 0x0100, 0x4000
_GL_TRIANGLES, _GL_LESS, _GL_CCW = 0x0004, 0x0201, 0x0901
_GL_FRONT, _GL_BACK = 0x0404, 0x0405
_GL_FRONT_AND_BACK, _GL_CULL_FACE, _GL_LIGHTING = 0x0408, 0x0B44, 0x0B50
_GL_LIGHT_MODEL_LOCAL_VIEWER, _GL_LIGHT_MODEL_TWO_SIDE, _GL_LIGHT_MODEL_AMBIENT = 0x0B51, 0x0B52, 0x0B53
_GL_COLOR_MATERIAL, _GL_DEPTH_TEST, _GL_NORMALIZE, _GL_DITHER = 0x0B57, 0x0B71, 0x0BA1, 0x0BD0
_GL_BLEND, _GL_MULTISAMPLE, _GL_PACK_ALIGNMENT = 0x0BE2, 0x809D, 0x0D05
_GL_UNSIGNED_INT, _GL_FLOAT, _GL_RGBA, _GL_DEPTH_COMPONENT = 0x1405, 0x1406, 0x1908, 0x1902
_GL_AMBIENT, _GL_DIFFUSE, _GL_SPECULAR, _GL_POSITION = 0x1200, 0x1201, 0x1202, 0x1203
_GL_SPOT_CUTOFF = 0x1206
_GL_CONSTANT_ATTENUATION, _GL_LINEAR_ATTENUATION, _GL_QUADRATIC_ATTENUATION = 0x1207, 0x1208, 0x1209
_GL_EMISSION, _GL_SHININESS = 0x1600, 0x1601
_GL_SMOOTH, _GL_MODELVIEW, _GL_PROJECTION = 0x1D01, 0x1700, 0x1701
_GL_VENDOR, _GL_RENDERER, _GL_VERSION = 0x1F00, 0x1F01, 0x1F02
_GL_LIGHT0, _GL_VERTEX_ARRAY, _GL_NORMAL_ARRAY = 0x4000, 0x8074, 0x8075
_GL_CONTEXT_PROFILE_MASK, _GL_CONTEXT_COMPATIBILITY_PROFILE_BIT = 0x9126, 0x0002


class NoFixedFunction(RuntimeError):
    """No compatibility-profile OpenGL context could be made here; the message names the step that failed."""


def _rgb(value: object, name: str) -> tuple[float, float, float]:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = np.full(1, np.nan)
    arr = np.broadcast_to(arr, (3,)) if arr.ndim == 0 else arr
    if arr.shape != (3,) or not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ValueError(f"{name} must be a grey level or 3 finite numbers >= 0, got {value!r}")
    return (float(arr[0]), float(arr[1]), float(arr[2]))


@dataclass(frozen=True)
class GLLight:
    """One OpenGL light: ``position`` (x, y, z, w) in eye coordinates and its colours.

    w = 1: a positional light at (x, y, z); w = 0: a directional light, (x, y, z)
    pointing towards the light (OpenGL's convention). Colours are per channel,
    finite and >= 0 (OpenGL does not clamp them: only the lit vertex colour is
    clamped). Attenuation is (1, 0, 0) and the spot cut-off 180 (no spot).

    Examples
    --------
    >>> GLLight((0, 0, 1, 0), diffuse=0.5).diffuse
    (0.5, 0.5, 0.5)
    """

    position: tuple[float, float, float, float]
    ambient: tuple[float, float, float] = (0.0, 0.0, 0.0)
    diffuse: tuple[float, float, float] = (1.0, 1.0, 1.0)
    specular: tuple[float, float, float] = (1.0, 1.0, 1.0)

    def __post_init__(self) -> None:
        p = np.asarray(self.position, dtype=float)
        if p.shape != (4,) or not np.all(np.isfinite(p)) or p[3] not in (0.0, 1.0) or not np.any(p[:3]) and p[3] == 0:
            raise ValueError(f"position must be 4 finite numbers (x, y, z, w) with w 1 or 0 (and a non-zero "
                             f"direction when w is 0), got {self.position!r}")
        object.__setattr__(self, "position", tuple(float(c) for c in p))
        for name in ("ambient", "diffuse", "specular"):
            object.__setattr__(self, name, _rgb(getattr(self, name), name))


@dataclass(frozen=True)
class GLMaterial:
    """The material of both faces: ambient, diffuse, specular (per channel) and shininess in [0, 128].

    Examples
    --------
    >>> GLMaterial(specular=0.5, shininess=64).shininess
    64.0
    >>> GLMaterial(shininess=200)
    Traceback (most recent call last):
    ...
    ValueError: shininess must be in [0, 128] (OpenGL refuses more), got 200
    """

    ambient: tuple[float, float, float] = (0.0, 0.0, 0.0)
    diffuse: tuple[float, float, float] = (1.0, 1.0, 1.0)
    specular: tuple[float, float, float] = (0.0, 0.0, 0.0)
    shininess: float = field(default=0.0)

    def __post_init__(self) -> None:
        for name in ("ambient", "diffuse", "specular"):
            object.__setattr__(self, name, _rgb(getattr(self, name), name))
        ns = self.shininess
        if isinstance(ns, bool) or not isinstance(ns, int | float) or not 0.0 <= ns <= MAX_SHININESS:
            raise ValueError(f"shininess must be in [0, {MAX_SHININESS:g}] (OpenGL refuses more), got {ns!r}")
        object.__setattr__(self, "shininess", float(ns))


def _matrix(value: object, name: str) -> np.ndarray:
    m = np.asarray(value, dtype=float)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise ValueError(f"{name} must be a finite 4×4 matrix, got shape {m.shape}")
    return m


def eye_coordinates(view_matrix: object, xyzw: Sequence[float]) -> tuple[float, float, float, float]:
    """``view_matrix @ xyzw``: a world point (w = 1) or direction (w = 0) in eye coordinates.

    This is what OpenGL itself does to a light position given under a modelview
    matrix; the lights here are given under the identity instead.

    Examples
    --------
    >>> view = np.eye(4); view[2, 3] = -5.0  # the eye at z = 5, looking down -z
    >>> eye_coordinates(view, (0, 0, 5, 1)), eye_coordinates(view, (0, 0, 1, 0))
    ((0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1.0, 0.0))
    """
    v = _matrix(view_matrix, "view_matrix") @ np.asarray(xyzw, dtype=float)
    return (float(v[0]), float(v[1]), float(v[2]), float(v[3]))


def camera_matrices(camera: object, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The view and projection matrices a VTK camera draws with in a ``size`` = (width, height) window.

    ``camera`` is a ``vtkCamera`` or a pyvista ``Camera`` (read through its
    methods only: ``GetModelViewTransformMatrix`` and
    ``GetProjectionTransformMatrix(width / height, -1, 1)``, OpenGL's clip
    space). Read them after the scene rendered once: VTK resets the clipping
    range then.

    Returns
    -------
    view, projection : numpy.ndarray
        4×4 float64, acting on column vectors (``clip = projection @ view @ p``).

    Examples
    --------
    >>> from vtkmodules.vtkRenderingCore import vtkCamera
    >>> camera = vtkCamera()
    >>> camera.SetPosition(0, 0, 5)  # looking at the origin, view up +y
    >>> view, proj = camera_matrices(camera, (200, 100))
    >>> float(view[2, 3]), float(proj[1, 1] / proj[0, 0])  # the eye 5 in front; a 2:1 window
    (-5.0, 2.0)
    """
    width, height = _size(size)

    def as_array(m: object) -> np.ndarray:
        element = m.GetElement  # type: ignore[attr-defined]
        return np.array([[element(i, j) for j in range(4)] for i in range(4)], dtype=float)

    view = as_array(camera.GetModelViewTransformMatrix())  # type: ignore[attr-defined]
    proj = as_array(camera.GetProjectionTransformMatrix(width / height, -1.0, 1.0))  # type: ignore[attr-defined]
    return view, proj


def _size(size: object) -> tuple[int, int]:
    try:
        w, h = size  # type: ignore[misc]
        ok = all(isinstance(v, int | np.integer) and not isinstance(v, bool) and 1 <= v <= MAX_SIZE for v in (w, h))
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"size must be (width, height), integers in [1, {MAX_SIZE}], got {size!r}")
    return int(w), int(h)


# ------------------------------------------------------------------------------------------------ EGL and OpenGL
class _Libraries:
    """libEGL and libOpenGL through ctypes, loaded once, with the signatures used here."""

    def __init__(self) -> None:
        c = ctypes
        self.egl = self._load("EGL", ("libEGL.so.1", "libEGL.so"))
        self.gl = self._load("OpenGL", ("libOpenGL.so.0", "libOpenGL.so", "libGL.so.1", "libGL.so"))
        e, vp, i32 = self.egl, c.c_void_p, c.c_int32
        sig = {
            "eglGetError": (i32, []), "eglQueryString": (c.c_char_p, [vp, i32]),
            "eglGetProcAddress": (vp, [c.c_char_p]), "eglGetDisplay": (vp, [vp]),
            "eglInitialize": (c.c_uint, [vp, c.POINTER(i32), c.POINTER(i32)]),
            "eglChooseConfig": (c.c_uint, [vp, c.POINTER(i32), c.POINTER(vp), i32, c.POINTER(i32)]),
            "eglBindAPI": (c.c_uint, [c.c_uint]), "eglQueryAPI": (c.c_uint, []),
            "eglCreateContext": (vp, [vp, vp, vp, c.POINTER(i32)]),
            "eglCreatePbufferSurface": (vp, [vp, vp, c.POINTER(i32)]),
            "eglMakeCurrent": (c.c_uint, [vp, vp, vp, vp]),
            "eglGetCurrentContext": (vp, []), "eglGetCurrentDisplay": (vp, []), "eglGetCurrentSurface": (vp, [i32]),
            "eglDestroySurface": (c.c_uint, [vp, vp]), "eglDestroyContext": (c.c_uint, [vp, vp]),
        }
        for name, (res, args) in sig.items():
            f = getattr(e, name)
            f.restype, f.argtypes = res, args
        g, u, f32, d = self.gl, c.c_uint, c.c_float, c.c_double
        gsig = {
            "glGetError": (u, []), "glGetString": (c.c_char_p, [u]), "glGetIntegerv": (None, [u, c.POINTER(i32)]),
            "glViewport": (None, [i32, i32, i32, i32]), "glClearColor": (None, [f32] * 4),
            "glClear": (None, [u]), "glEnable": (None, [u]), "glDisable": (None, [u]),
            "glDepthFunc": (None, [u]), "glCullFace": (None, [u]), "glFrontFace": (None, [u]),
            "glShadeModel": (None, [u]),
            "glLightModeli": (None, [u, i32]), "glLightModelfv": (None, [u, c.POINTER(f32)]),
            "glLightfv": (None, [u, u, c.POINTER(f32)]), "glLightf": (None, [u, u, f32]),
            "glMaterialfv": (None, [u, u, c.POINTER(f32)]), "glMaterialf": (None, [u, u, f32]),
            "glMatrixMode": (None, [u]), "glLoadIdentity": (None, []), "glLoadMatrixd": (None, [c.POINTER(d)]),
            "glEnableClientState": (None, [u]), "glDisableClientState": (None, [u]),
            "glVertexPointer": (None, [i32, u, i32, vp]), "glNormalPointer": (None, [u, i32, vp]),
            "glDrawElements": (None, [u, i32, u, vp]), "glFinish": (None, []),
            "glPixelStorei": (None, [u, i32]), "glReadPixels": (None, [i32, i32, i32, i32, u, u, vp]),
        }
        for name, (res, args) in gsig.items():
            fn = getattr(g, name)
            fn.restype, fn.argtypes = res, args
        self.display: int | None = None
        self.platform = ""

    @staticmethod
    def _load(what: str, names: tuple[str, ...]) -> ctypes.CDLL:
        tried = []
        for name in names:
            try:
                return ctypes.CDLL(name)
            except OSError as exc:
                tried.append(f"{name}: {exc}")
        raise NoFixedFunction(f"no lib{what} here ({'; '.join(tried)})")

    def fail(self, step: str) -> NoFixedFunction:
        return NoFixedFunction(f"{step} failed (EGL error 0x{self.egl.eglGetError():04X})")

    def get_display(self) -> int:
        """The EGL display, made and initialised once: Mesa's surfaceless platform, else the default display.

        It is never terminated: a display is shared by everything in the process
        that asks for the same one, and terminating it would end their contexts.
        """
        if self.display is None:
            e = self.egl
            client = (e.eglQueryString(None, _EGL_EXTENSIONS) or b"").decode().split()
            display, platform = None, ""
            if "EGL_MESA_platform_surfaceless" in client and "EGL_EXT_platform_base" in client:
                signature = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_uint, ctypes.c_void_p, ctypes.c_void_p)
                get_platform_display = signature(e.eglGetProcAddress(b"eglGetPlatformDisplayEXT"))
                display = get_platform_display(_EGL_PLATFORM_SURFACELESS_MESA, None, None)
                platform = "EGL_MESA_platform_surfaceless"
            if not display:
                display, platform = e.eglGetDisplay(None), "EGL_DEFAULT_DISPLAY"
            if not display:
                raise self.fail("eglGetDisplay")
            major, minor = ctypes.c_int32(), ctypes.c_int32()
            if not e.eglInitialize(display, ctypes.byref(major), ctypes.byref(minor)):
                raise self.fail(f"eglInitialize ({platform})")
            self.display, self.platform = display, f"{platform}, EGL {major.value}.{minor.value}"
        return self.display


_LIBS: list[_Libraries] = []


def _libs() -> _Libraries:
    if not _LIBS:
        _LIBS.append(_Libraries())
    return _LIBS[0]


def _attribs(*pairs: int) -> ctypes.Array[ctypes.c_int32]:
    return (ctypes.c_int32 * (len(pairs) + 1))(*pairs, _EGL_NONE)


class _Context:
    """A compatibility-profile OpenGL context on a ``width``×``height`` pbuffer, current inside ``with``.

    The EGL API, context and surfaces current before are made current again on
    exit (VTK's context on this thread goes on as if nothing happened), and the
    context and surface are destroyed.
    """

    def __init__(self, width: int, height: int) -> None:
        self.width, self.height = width, height

    def __enter__(self) -> _Libraries:
        lib = _libs()
        e = lib.egl
        display = lib.get_display()
        self.saved = (e.eglQueryAPI(), e.eglGetCurrentDisplay(), e.eglGetCurrentSurface(_EGL_DRAW),
                      e.eglGetCurrentSurface(_EGL_READ), e.eglGetCurrentContext())
        self.lib, self.display, self.surface, self.context = lib, display, None, None
        try:
            config, n = ctypes.c_void_p(), ctypes.c_int32()
            wanted = _attribs(_EGL_SURFACE_TYPE, _EGL_PBUFFER_BIT, _EGL_RENDERABLE_TYPE, _EGL_OPENGL_BIT,
                              _EGL_RED_SIZE, 8, _EGL_GREEN_SIZE, 8, _EGL_BLUE_SIZE, 8, _EGL_ALPHA_SIZE, 8,
                              _EGL_DEPTH_SIZE, 24, _EGL_SAMPLES, 0)
            if not e.eglChooseConfig(display, wanted, ctypes.byref(config), 1, ctypes.byref(n)) or n.value < 1:
                raise lib.fail("eglChooseConfig (an RGBA8 pbuffer config with depth, for desktop OpenGL)")
            if not e.eglBindAPI(_EGL_OPENGL_API):
                raise lib.fail("eglBindAPI(EGL_OPENGL_API)")
            self.surface = e.eglCreatePbufferSurface(display, config,
                                                     _attribs(_EGL_WIDTH, self.width, _EGL_HEIGHT, self.height))
            if not self.surface:
                raise lib.fail(f"eglCreatePbufferSurface({self.width}×{self.height})")
            self.context = e.eglCreateContext(display, config, None, _attribs(
                _EGL_CONTEXT_MAJOR_VERSION, 3, _EGL_CONTEXT_MINOR_VERSION, 2,
                _EGL_CONTEXT_OPENGL_PROFILE_MASK, _EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT))
            if not self.context:
                raise lib.fail("eglCreateContext (OpenGL 3.2 or later, compatibility profile)")
            if not e.eglMakeCurrent(display, self.surface, self.surface, self.context):
                raise lib.fail("eglMakeCurrent")
            mask = ctypes.c_int32()
            lib.gl.glGetIntegerv(_GL_CONTEXT_PROFILE_MASK, ctypes.byref(mask))
            if not mask.value & _GL_CONTEXT_COMPATIBILITY_PROFILE_BIT:
                raise NoFixedFunction(f"the context is not a compatibility profile (GL_CONTEXT_PROFILE_MASK "
                                      f"{mask.value:#x}, {lib.gl.glGetString(_GL_VERSION)!r})")
        except BaseException:
            self.__exit__()
            raise
        return lib

    def __exit__(self, *_: object) -> None:
        e, display = self.lib.egl, self.display
        api, cur_display, draw, read, context = self.saved
        if cur_display and context:
            e.eglBindAPI(api)
            e.eglMakeCurrent(cur_display, draw, read, context)
        else:
            e.eglMakeCurrent(display, None, None, None)
            e.eglBindAPI(api)
        if self.context:
            e.eglDestroyContext(display, self.context)
        if self.surface:
            e.eglDestroySurface(display, self.surface)


def _check_gl(gl: ctypes.CDLL, step: str) -> None:
    code = gl.glGetError()
    if code:
        raise RuntimeError(f"OpenGL error 0x{code:04X} after {step}")


def context_info() -> dict[str, str]:
    """The EGL platform the context is made on and OpenGL's vendor, renderer, version and profile.

    Raises
    ------
    NoFixedFunction
        No compatibility-profile context can be made here (the message names the step).

    Examples
    --------
    >>> _ = require_fixed_function()
    >>> info = context_info()
    >>> info["profile"]
    'compatibility'
    """
    with _Context(1, 1) as lib:
        gl = lib.gl
        return {"platform": lib.platform, "vendor": gl.glGetString(_GL_VENDOR).decode(),
                "renderer": gl.glGetString(_GL_RENDERER).decode(), "version": gl.glGetString(_GL_VERSION).decode(),
                "profile": "compatibility"}


_INFO: dict[str, str] = {}  # context_info once it succeeded


def require_fixed_function() -> dict[str, str]:
    """:func:`context_info`, or the test fails (``CI=true``) or skips (elsewhere) naming why there is none."""
    from tests.support.render import fail_or_skip

    try:
        if not _INFO:
            _INFO.update(context_info())
        return dict(_INFO)
    except NoFixedFunction as exc:
        fail_or_skip(f"no compatibility-profile OpenGL context for the fixed-function oracle: {exc}")
        raise  # not reached: fail_or_skip raises


def _floats(*values: float) -> ctypes.Array[ctypes.c_float]:
    return (ctypes.c_float * len(values))(*values)


def render_fixed_function(points: object, normals: object, triangles: object, lights: Sequence[GLLight],
                          material: GLMaterial, view_matrix: object, projection_matrix: object,
                          size: tuple[int, int], background: object = (0.0, 0.0, 0.0), *,
                          coverage: bool = False,
                          cull: str | None = None) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Draw a triangle mesh with OpenGL's fixed-function lighting (Gouraud, Blinn–Phong); its image.

    Parameters
    ----------
    points, normals : array_like, shape (n, 3)
        Vertex positions (world coordinates) and normals (finite, non-zero;
        normalised by OpenGL, ``GL_NORMALIZE``).
    triangles : array_like of int, shape (m, 3)
        Vertex indices, counter-clockwise seen from the front (OpenGL's and VTK's).
    lights : sequence of GLLight
        At most :data:`MAX_LIGHTS`, positions in eye coordinates
        (:func:`eye_coordinates`).
    material : GLMaterial
        The material of both faces.
    view_matrix, projection_matrix : array_like, shape (4, 4)
        World → eye and eye → clip, on column vectors (:func:`camera_matrices`).
    size : (int, int)
        (width, height) in pixels.
    background : grey level or 3 floats in [0, 1], optional
        The clear colour. Default black.
    coverage : bool, optional
        Also return the mask of pixels a triangle was drawn on (depth < 1).
    cull : {None, "front", "back"}, optional
        Leave out the front or the back faces (``GL_CULL_FACE``); None
        (default) draws both.

    Returns
    -------
    numpy.ndarray or (numpy.ndarray, numpy.ndarray)
        The image, (height, width, 3) uint8 with the top row first; with
        ``coverage``, also the (height, width) bool mask.

    Raises
    ------
    ValueError
        Bad input, naming the parameter and the value, before anything is drawn.
    NoFixedFunction
        No compatibility-profile context can be made here.

    Examples
    --------
    >>> _ = require_fixed_function()
    >>> tri = np.array([[-1, -1, 0], [1, -1, 0], [0, 1, 0]], float)
    >>> img, drawn = render_fixed_function(tri, [[0, 0, 1]] * 3, [[0, 1, 2]], [GLLight((0, 0, 1, 1))],
    ...                                    GLMaterial(), np.eye(4), np.eye(4), (4, 4), coverage=True)
    >>> drawn[1].tolist(), drawn[3].tolist()  # the apex is at the top
    ([False, True, True, False], [True, True, True, True])
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
        raise ValueError(f"points must be a finite (n, 3) array, got shape {pts.shape}")
    nrm = np.asarray(normals, dtype=float)
    if nrm.shape != pts.shape or not np.all(np.isfinite(nrm)) or not np.all(np.any(nrm != 0, axis=1)):
        raise ValueError(f"normals must be finite, non-zero and one per point {pts.shape}, got shape {nrm.shape}")
    tri = np.asarray(triangles)
    if (tri.ndim != 2 or tri.shape[1] != 3 or tri.dtype.kind not in "iu"
            or (tri.size and (tri.min() < 0 or tri.max() >= len(pts)))):
        raise ValueError(f"triangles must be an (m, 3) integer array of indices in [0, {len(pts)}), "
                         f"got shape {tri.shape}, dtype {tri.dtype}")
    lights = list(lights)
    if not all(isinstance(light, GLLight) for light in lights) or len(lights) > MAX_LIGHTS:
        raise ValueError(f"lights must be at most {MAX_LIGHTS} GLLight instances, got {lights!r}")
    if cull not in (None, "front", "back"):
        raise ValueError(f"cull must be None, 'front' or 'back', got {cull!r}")
    if not isinstance(material, GLMaterial):
        raise ValueError(f"material must be a GLMaterial, got {material!r}")
    view, proj = _matrix(view_matrix, "view_matrix"), _matrix(projection_matrix, "projection_matrix")
    width, height = _size(size)
    bg = _rgb(background, "background")
    if max(bg) > 1:
        raise ValueError(f"background must be in [0, 1], got {background!r}")

    vertices = np.ascontiguousarray(pts, dtype=np.float32)
    normals32 = np.ascontiguousarray(nrm, dtype=np.float32)
    indices = np.ascontiguousarray(tri, dtype=np.uint32)
    rgba = np.empty((height, width, 4), dtype=np.uint8)
    depth = np.empty((height, width), dtype=np.float32)
    with _Context(width, height) as lib:
        gl = lib.gl
        gl.glViewport(0, 0, width, height)
        gl.glClearColor(*bg, 1.0)
        gl.glClear(_GL_COLOR_BUFFER_BIT | _GL_DEPTH_BUFFER_BIT)
        for cap in (_GL_DITHER, _GL_BLEND, _GL_CULL_FACE, _GL_COLOR_MATERIAL, _GL_MULTISAMPLE):
            gl.glDisable(cap)
        if cull is not None:
            gl.glEnable(_GL_CULL_FACE)
            gl.glCullFace(_GL_FRONT if cull == "front" else _GL_BACK)
        gl.glEnable(_GL_DEPTH_TEST)
        gl.glDepthFunc(_GL_LESS)
        gl.glFrontFace(_GL_CCW)
        gl.glShadeModel(_GL_SMOOTH)
        gl.glEnable(_GL_LIGHTING)
        gl.glEnable(_GL_NORMALIZE)
        gl.glLightModeli(_GL_LIGHT_MODEL_LOCAL_VIEWER, 1)
        gl.glLightModeli(_GL_LIGHT_MODEL_TWO_SIDE, 1)
        gl.glLightModelfv(_GL_LIGHT_MODEL_AMBIENT, _floats(0, 0, 0, 1))
        # Lights in eye coordinates: given under the identity modelview, OpenGL keeps them as they are.
        gl.glMatrixMode(_GL_MODELVIEW)
        gl.glLoadIdentity()
        for i, light in enumerate(lights):
            n = _GL_LIGHT0 + i
            gl.glEnable(n)
            gl.glLightfv(n, _GL_POSITION, _floats(*light.position))
            gl.glLightfv(n, _GL_AMBIENT, _floats(*light.ambient, 1.0))
            gl.glLightfv(n, _GL_DIFFUSE, _floats(*light.diffuse, 1.0))
            gl.glLightfv(n, _GL_SPECULAR, _floats(*light.specular, 1.0))
            gl.glLightf(n, _GL_CONSTANT_ATTENUATION, 1.0)
            gl.glLightf(n, _GL_LINEAR_ATTENUATION, 0.0)
            gl.glLightf(n, _GL_QUADRATIC_ATTENUATION, 0.0)
            gl.glLightf(n, _GL_SPOT_CUTOFF, 180.0)
        gl.glMaterialfv(_GL_FRONT_AND_BACK, _GL_AMBIENT, _floats(*material.ambient, 1.0))
        gl.glMaterialfv(_GL_FRONT_AND_BACK, _GL_DIFFUSE, _floats(*material.diffuse, 1.0))
        gl.glMaterialfv(_GL_FRONT_AND_BACK, _GL_SPECULAR, _floats(*material.specular, 1.0))
        gl.glMaterialfv(_GL_FRONT_AND_BACK, _GL_EMISSION, _floats(0, 0, 0, 1))
        gl.glMaterialf(_GL_FRONT_AND_BACK, _GL_SHININESS, material.shininess)
        _check_gl(gl, "setting the lights and the material")
        gl.glMatrixMode(_GL_PROJECTION)
        gl.glLoadMatrixd(np.ascontiguousarray(proj.T).ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        gl.glMatrixMode(_GL_MODELVIEW)
        gl.glLoadMatrixd(np.ascontiguousarray(view.T).ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        gl.glEnableClientState(_GL_VERTEX_ARRAY)
        gl.glEnableClientState(_GL_NORMAL_ARRAY)
        gl.glVertexPointer(3, _GL_FLOAT, 0, vertices.ctypes.data)
        gl.glNormalPointer(_GL_FLOAT, 0, normals32.ctypes.data)
        gl.glDrawElements(_GL_TRIANGLES, indices.size, _GL_UNSIGNED_INT, indices.ctypes.data)
        gl.glDisableClientState(_GL_NORMAL_ARRAY)
        gl.glDisableClientState(_GL_VERTEX_ARRAY)
        gl.glFinish()
        _check_gl(gl, "drawing")
        gl.glPixelStorei(_GL_PACK_ALIGNMENT, 1)
        gl.glReadPixels(0, 0, width, height, _GL_RGBA, 0x1401, rgba.ctypes.data)  # GL_UNSIGNED_BYTE
        gl.glReadPixels(0, 0, width, height, _GL_DEPTH_COMPONENT, _GL_FLOAT, depth.ctypes.data)
        _check_gl(gl, "reading the pixels")
    image = np.ascontiguousarray(rgba[::-1, :, :3])
    return (image, np.ascontiguousarray(depth[::-1] < 1.0)) if coverage else image
