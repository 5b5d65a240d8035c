"""Root pytest configuration: render offscreen through EGL for every collected test and doctest."""

import os

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
