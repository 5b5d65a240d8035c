"""Whether VTK can make a working OpenGL context here, found out before anything renders.

Without a usable OpenGL (no EGL vendor, a ``VTK_DEFAULT_OPENGL_WINDOW`` naming
a window class VTK cannot make, no X server for an on-screen window) VTK
falls back to a window it cannot start and dies of SIGSEGV on its first
render, printing nothing useful. The check here makes a tiny offscreen
window in a forked child and renders it once; the parent reads the child's
exit (a signal, a status, a hang) and VTK's warnings, and names the cause.

Defines
-------
require_opengl
    Raise :class:`NoOpenGL` (one line: the cause and what to try) unless
    OpenGL works here; the answer is kept for the process (per value of the
    environment variables that steer VTK's choice of window).
opengl_problem
    The same check: the one-line problem, or None.
NoOpenGL
    The error (a :class:`RuntimeError`).

The check costs one ``fork`` and a first render in the child: about
0.3 s on Mesa's llvmpipe, most of it Mesa starting up, against 1.3 s for a
fresh interpreter doing the same. It is skipped (the answer: OpenGL works)
while this process holds an OpenGL driver, that is, has a context open (it
made one and lived; forking beside a driver's threads is what to avoid).
Where ``os.fork`` is missing (Windows) nothing is checked.

Examples
--------
>>> import lightmodel as lm
>>> lm.require_opengl()  # quiet where OpenGL works; NoOpenGL otherwise
"""

from __future__ import annotations

import faulthandler
import os
import re
import signal
import tempfile
import warnings

__all__ = ["require_opengl", "opengl_problem", "NoOpenGL", "HINT"]

#: What to try, at the end of every message.
HINT = "try LIBGL_ALWAYS_SOFTWARE=1 or VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow (offscreen, no X server)"

#: The environment variables that decide which window VTK makes and which driver it loads.
_STEERING = ("VTK_DEFAULT_OPENGL_WINDOW", "VTK_DEFAULT_EGL_DEVICE_INDEX", "__EGL_VENDOR_LIBRARY_FILENAMES",
             "__EGL_VENDOR_LIBRARY_DIRS", "__GLX_VENDOR_LIBRARY_NAME", "LIBGL_ALWAYS_SOFTWARE", "GALLIUM_DRIVER",
             "MESA_LOADER_DRIVER_OVERRIDE", "LIBGL_DRIVERS_PATH", "EGL_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY")
#: VTK's own window classes (a VTK_DEFAULT_OPENGL_WINDOW naming another is a typo).
_WINDOWS = ("vtkEGLRenderWindow", "vtkXOpenGLRenderWindow", "vtkOSOpenGLRenderWindow", "vtkWin32OpenGLRenderWindow",
            "vtkCocoaRenderWindow", "vtkWebAssemblyOpenGLRenderWindow", "vtkSDL2OpenGLRenderWindow")
#: Shared objects of OpenGL drivers (Mesa's DRI and gallium drivers, NVIDIA's GL and EGL cores).
_DRIVER = re.compile(r"(_dri\.so|libgallium|libnvidia-(?:gl|egl)core)")
#: Seconds the child may take to make its context and render (a loaded machine, a slow X connection).
TIMEOUT = 60.0

_answers: dict[tuple[str | None, ...], str | None] = {}


class NoOpenGL(RuntimeError):
    """No working OpenGL context can be made here; the message is one line naming the cause and what to try."""


def require_opengl(timeout: float = TIMEOUT) -> None:
    """Raise :class:`NoOpenGL` unless a working OpenGL context can be made here.

    Parameters
    ----------
    timeout : float, optional
        Seconds the check may take (default 60).

    Raises
    ------
    NoOpenGL
        One line: what failed, the likely cause and what to try.

    Examples
    --------
    >>> require_opengl()  # OpenGL works here
    """
    problem = opengl_problem(timeout)
    if problem:
        raise NoOpenGL(problem)


def opengl_problem(timeout: float = TIMEOUT) -> str | None:
    """Why no working OpenGL context can be made here (one line), or None when one can.

    The answer is kept: a second call in the same process with the same
    environment costs nothing.

    Examples
    --------
    >>> opengl_problem() is None
    True
    """
    key = tuple(os.environ.get(k) for k in _STEERING)
    if key not in _answers:
        _answers[key] = None if not hasattr(os, "fork") or _driver_loaded() else _probe(timeout)
    return _answers[key]


def _driver_loaded() -> bool:
    """Whether an OpenGL driver is mapped into this process (a context is open here: OpenGL works)."""
    try:
        with open("/proc/self/maps", encoding="utf-8", errors="replace") as f:
            return any(_DRIVER.search(line) for line in f)
    except OSError:
        return False


def _probe(timeout: float) -> str | None:
    """Make an 8×8 offscreen window in a forked child and render it; the problem, or None."""
    import select

    # Loaded here, before the fork, so the child only makes the window (the caller renders next anyway).
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 - registers the OpenGL window classes
    from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow

    with tempfile.TemporaryFile() as printed:
        done_r, done_w = os.pipe()  # closed by the child's exit, however it ends
        with warnings.catch_warnings():  # numpy's threads make Python warn about fork; the child runs only VTK
            warnings.filterwarnings("ignore", r".*multi-threaded.*fork", DeprecationWarning)
            pid = os.fork()
        if pid == 0:  # pragma: no cover - the child, diagnosed by the parent
            code = 1
            try:
                os.close(done_r)
                faulthandler.disable()  # the crash is diagnosed by the parent, not dumped on its terminal
                _die_with_parent()
                os.dup2(printed.fileno(), 1)
                os.dup2(printed.fileno(), 2)
                window = vtkRenderWindow()
                window.SetOffScreenRendering(1)
                window.SetSize(8, 8)
                window.AddRenderer(vtkRenderer())
                window.Render()
                os.write(done_w, b"rendered")
                window.Finalize()
                code = 0
            finally:
                os._exit(code)
        os.close(done_w)
        try:
            ready, _, _ = select.select([done_r], [], [], timeout)
            said = os.read(done_r, 16) if ready else b""
        finally:
            os.close(done_r)
        if not ready:
            os.kill(pid, signal.SIGKILL)
        status = os.waitpid(pid, 0)[1]
        printed.seek(0)
        text = printed.read(1 << 16).decode("utf-8", "replace")
    if said == b"rendered":
        return None
    if not ready:
        how = f"making a test window took more than {timeout:g} s (a display connection that hangs?)"
    elif os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        how = f"a test window crashed ({_signal_name(sig)})"
    else:
        how = f"a test window failed (exit status {os.WEXITSTATUS(status)})"
    return f"no working OpenGL: {how}{_cause(text)}; {HINT}"


def _die_with_parent() -> None:  # pragma: no cover - in the child
    """Have the kernel kill this child when its parent dies (Linux), so a hung probe is never left behind."""
    try:
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _cause(printed: str) -> str:
    """The likely cause, from what VTK printed in the child (``": cause"``, or empty)."""
    env = os.environ
    causes = []
    printed = re.sub(r"\x1b\[[0-9;]*m", "", printed)  # VTK's logger colours its lines
    m = re.search(r"Failed to create a vtkOpenGLRenderWindow subclass with VTK_DEFAULT_OPENGL_WINDOW=(\S*)", printed)
    name = m.group(1) if m else env.get("VTK_DEFAULT_OPENGL_WINDOW")
    if name and name not in _WINDOWS:
        causes.append(f"VTK_DEFAULT_OPENGL_WINDOW={_short(name)} is not a VTK window class")
    elif m:
        causes.append(f"VTK could not start {_short(name or '')}")
    if re.search(r"Could not initialize a device|eglInitialize|EGL_EXT_device_base", printed):
        vendors = env.get("__EGL_VENDOR_LIBRARY_FILENAMES")
        causes.append("EGL found no usable device" + (f" (__EGL_VENDOR_LIBRARY_FILENAMES={_short(vendors)})"
                                                       if vendors else ""))
    if "bad X server connection" in printed:
        causes.append(f"no X server (DISPLAY={_short(env.get('DISPLAY', ''))})")
    return ": " + ", ".join(causes) if causes else ""


def _signal_name(sig: int) -> str:
    try:
        return signal.Signals(sig).name
    except ValueError:
        return f"signal {sig}"


def _short(text: str, limit: int = 60) -> str:
    text = "".join(c if c.isprintable() else "?" for c in text)
    return text if len(text) <= limit else text[: limit - 1] + "…"
