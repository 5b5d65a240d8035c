"""The one guarded reader of mesh files: refused by name without reading, or read in a child process.

Defines
-------
read_mesh_file, MeshFileError
    Read a mesh file with pyvista in a child process (time and memory
    limited, its crash or VTK's error report one line); the mesh, or a
    :class:`MeshFileError` naming the file and the problem.
mesh_file_problem, file_problem
    What keeps a path from being read as a mesh file, checked without reading
    it; and the words for a path that is no file to open (missing, a folder, a
    FIFO, a device, unreadable) every reader here uses.
declared_vertices
    The vertex count a PLY or legacy VTK header declares.
not_a_file
    What a path of a given ``st_mode`` is when it is no regular file
    ("a folder", "a device"...).
read_and_reduce
    The child's read: a dataset, its surface as a PolyData.

How the child works: the parent forks; the child caps its address space,
asks to be killed with its parent, sends its stdout and stderr to a file,
reads and checks the mesh (:func:`~lightmodel.scenefile.meshes.cells_problem`,
:func:`~lightmodel.scenefile.meshes.mesh_problem`: a bad mesh may crash VTK,
so here), and hands it back as a raw VTK XML file in a temporary folder; the
parent waits on a pipe the child's exit closes, at most the time limit. The
path itself comes from the caller: resolving ``[mesh] path`` against the
scene file's folder is :mod:`~lightmodel.scenefile.load`'s job.
"""

from __future__ import annotations

import faulthandler
import os
import re
import stat
import tempfile
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from ..inputs import show
from .errors import AnyPath, collapsed
from .meshes import cells_problem, mesh_problem
from .values import LIMITS
from .vtklog import VtkMessages, vtk_report

if TYPE_CHECKING:
    import pyvista as pv

__all__ = ["read_mesh_file", "MeshFileError", "mesh_file_problem", "file_problem", "declared_vertices",
           "read_and_reduce", "not_a_file"]


_DECLARED = re.compile(rb"^(?:element vertex|POINTS)\s+(\d+)", re.MULTILINE)
#: What ``stat`` says a path is, for the file kinds that are not mesh files.
_NOT_FILES = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISCHR, "a device"),
              (stat.S_ISBLK, "a device"), (stat.S_ISSOCK, "a socket"))


def not_a_file(mode: int) -> str | None:
    """What a file of this ``st_mode`` is when it is not a regular file ("a folder", "a device"...), else None."""
    for test, kind in _NOT_FILES:
        if test(mode):
            return kind
    return None if stat.S_ISREG(mode) else "a special file"


def declared_vertices(path: AnyPath) -> int:
    """The vertex count a PLY or legacy VTK header declares (0 when none is found in its first 4 kB).

    Only a regular file is read (a FIFO or a device swapped in meanwhile gives 0, never a wait).
    """
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return 0
        head = os.read(fd, 4096)
    finally:
        os.close(fd)
    return max((int(m.group(1)) for m in _DECLARED.finditer(head)), default=0)


def _path_shown(path: Path, limit: int = 140) -> str:
    """A path quoted on one line; a long one keeps its end (the file's name, the folders nearest it)."""
    text = collapsed(str(path))
    return f"'{text if len(text) <= limit else '…' + text[-(limit - 1):]}'"


def file_problem(path: AnyPath, what: str = "mesh file") -> str | None:
    """What keeps ``path`` from being opened as a ``what`` (None when nothing), checked without opening it.

    A missing file, a folder, a FIFO, a device or a socket (named as what it
    is), or a file that cannot be opened. Symlinks are followed: this is about
    what would be read. The one place these words are decided, for mesh files
    (:func:`mesh_file_problem`) and for the gallery's scene sources.

    Examples
    --------
    >>> file_problem("/dev/null", "scene script")
    "'/dev/null' is a device, not a scene script"
    >>> file_problem("/no/such.py", "scene script")
    "no such scene script: '/no/such.py'"
    """
    shown = _path_shown(Path(path))
    try:
        mode = os.stat(path).st_mode  # through symlinks: what would be read
    except FileNotFoundError:
        return f"no such {what}: {shown}"
    except (OSError, ValueError) as exc:
        return f"cannot read {shown}: {getattr(exc, 'strerror', None) or exc}"
    kind = not_a_file(mode)
    if kind:
        return f"{shown} is {kind}, not a {what}"
    if not os.access(path, os.R_OK):
        return f"cannot read {shown}: permission denied"
    return None


def mesh_file_problem(path: AnyPath) -> str | None:
    """What keeps ``path`` from being read as a mesh file (None when nothing), checked without reading it.

    A missing file, a folder, a FIFO, a device or a socket, a file that cannot
    be opened, a name pyvista has no reader for, and a PLY or legacy VTK
    header declaring more vertices than the limit.

    Examples
    --------
    >>> mesh_file_problem("/dev/zero")
    "'/dev/zero' is a device, not a mesh file"
    >>> import tempfile
    >>> mesh_file_problem(tempfile.gettempdir())  # doctest: +ELLIPSIS
    "'...' is a folder, not a mesh file"
    """
    path = Path(path)
    shown = _path_shown(path)
    problem = file_problem(path, "mesh file")
    if problem:
        return problem
    import pyvista as pv

    ext = "".join(path.suffixes[-2:]).lower() if path.suffixes else ""
    known = set(pv.core.utilities.reader.CLASS_READERS)
    if not any(ext.endswith(k) for k in known):
        return (f"pyvista has no reader for {show(path.suffix or path.name, 20)} files "
                f"(known: {show(', '.join(sorted(known)), 100)})")
    if path.suffix.lower() in (".ply", ".vtk"):
        try:
            n = declared_vertices(path)
        except OSError as exc:
            return f"cannot read {shown}: {exc.strerror or exc}"
        if n > LIMITS["mesh vertices"]:
            return (f"{show(path.name, 60)} declares {n} vertices, more than the limit of "
                    f"{LIMITS['mesh vertices']} mesh vertices")
    return None


class MeshFileError(Exception):
    """A mesh file that could not be read (the reason in one line)."""


def read_mesh_file(path: AnyPath, *, timeout: float | None = None) -> pv.PolyData:
    """Read a mesh file with pyvista in a child process; the mesh, or MeshFileError.

    This is the one guarded reader of mesh files (``lightmodel render``'s
    ``[mesh] path``, the gallery's and the explorer's mesh files). First,
    without reading, :func:`mesh_file_problem`: a missing file, a folder, a
    FIFO, a device, a name no reader takes, a header declaring more vertices
    than the limit are refused by name. Then a child reads the file, turns a
    multi-block dataset into its surface, checks it (:func:`cells_problem`,
    :func:`mesh_problem`), and hands the result back through a VTK XML file.
    A reader that crashes (a signal: a truncated PLY, say), loops past
    ``timeout`` seconds, runs out of its memory limit, raises or prints VTK's
    error report becomes one :class:`MeshFileError` line ``cannot read
    'NAME': problem``; nothing the reader prints reaches this process's
    stderr, and the child dies with this process.

    Where ``os.fork`` is missing (Windows) the file is read in-process.

    Parameters
    ----------
    path : str or os.PathLike
        The mesh file.
    timeout : float, optional
        Seconds the reader may take (default: ``LIMITS["mesh file seconds"]``).

    Returns
    -------
    pyvista.PolyData

    Raises
    ------
    MeshFileError
        One line, naming the file and the problem.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "bad.stl"
    >>> _ = p.write_bytes(b"garbage")
    >>> try:
    ...     read_mesh_file(p)
    ... except MeshFileError as e:
    ...     print(e)
    cannot read 'bad.stl': STLReader error reading file. Premature EOF while reading header.
    """
    path = Path(path)
    problem = mesh_file_problem(path)
    if problem:
        raise MeshFileError(problem)
    try:
        return _read_in_child(path, LIMITS["mesh file seconds"] if timeout is None else timeout)
    except MeshFileError as exc:
        raise MeshFileError(f"cannot read {show(path.name, 60)}: {exc}") from None


def _read_in_child(path: Path, timeout: float) -> pv.PolyData:
    import pyvista as pv

    if not hasattr(os, "fork"):  # pragma: no cover - Windows
        return read_and_reduce(path)
    with tempfile.TemporaryDirectory(prefix="lightmodel-mesh-") as tmp:
        result = Path(tmp) / "mesh.vtp"
        err = Path(tmp) / "error.txt"
        done_r, done_w = os.pipe()  # closed by the child's exit, however it ends: wakes the parent at once
        with warnings.catch_warnings():  # numpy's threads make Python warn about fork; the child only reads
            warnings.filterwarnings("ignore", r".*multi-threaded.*fork", DeprecationWarning)
            pid = os.fork()
        if pid == 0:  # pragma: no cover - the child, measured by the parent's tests
            code = 1
            try:
                os.close(done_r)
                faulthandler.disable()  # a crash here is diagnosed by the parent, not dumped on its terminal
                _limit_memory()
                fd = os.open(os.path.join(tmp, "stderr.txt"), os.O_WRONLY | os.O_CREAT, 0o600)
                os.dup2(fd, 2)
                os.dup2(fd, 1)
                try:
                    with VtkMessages() as messages:
                        mesh = read_and_reduce(path)
                    if messages.error:
                        raise MeshFileError(messages.error)
                    problem = cells_problem(mesh) or mesh_problem(mesh)  # here: a bad mesh may crash VTK
                    if problem:
                        raise MeshFileError(problem)
                    _write_raw(mesh, result)
                    code = 0
                except BaseException as exc:  # noqa: BLE001 - the child reports every failure as one line
                    err.write_text(str(exc) if isinstance(exc, MeshFileError) else f"{type(exc).__name__}: {exc}")
            finally:
                os._exit(code)
        os.close(done_w)
        try:
            status = _wait(pid, timeout, done_r)
        finally:
            os.close(done_r)
        printed = (Path(tmp) / "stderr.txt").read_text("utf-8", "replace") if (Path(tmp) / "stderr.txt").exists() \
            else ""
        report = vtk_report(printed)
        if status == "timeout":
            raise MeshFileError(f"the reader ran past the limit of {timeout:g} s for reading a mesh file")
        if os.WIFSIGNALED(status):
            import signal

            sig = os.WTERMSIG(status)
            name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
            raise MeshFileError(f"the reader crashed ({name}){': ' + report if report else ''}")
        if os.WEXITSTATUS(status) != 0 or not result.exists():
            msg = err.read_text("utf-8", "replace") if err.exists() else "the reader failed"
            raise MeshFileError(report or collapsed(msg))
        if report:
            raise MeshFileError(report)
        return pv.read(str(result))


def _limit_memory() -> None:  # pragma: no cover - in the reader's child
    """Cap the child's address space, so a header declaring billions of elements fails fast,
    and have it killed if its parent dies (no orphan left reading)."""
    try:
        import ctypes

        ctypes.CDLL(None).prctl(1, 9)  # PR_SET_PDEATHSIG, SIGKILL (Linux)
    except (OSError, AttributeError):
        pass
    try:
        import resource

        with open("/proc/self/statm") as f:
            size = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
        limit = size + LIMITS["mesh file memory"]
        resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))
    except (ImportError, OSError, ValueError):
        pass


def _write_raw(mesh: Any, path: Path) -> None:  # pragma: no cover - in the reader's child
    """Write a PolyData as VTK XML with raw appended data: no compression, no base64 (the fastest to hand back)."""
    import vtk

    w = vtk.vtkXMLPolyDataWriter()
    w.SetFileName(str(path))
    w.SetInputData(mesh)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.SetCompressorTypeToNone()
    if not w.Write():
        raise MeshFileError("could not hand the mesh back from the reader's process")


def _wait(pid: int, timeout: float, done: int) -> int | Literal["timeout"]:
    """The child's exit status, or "timeout" (the child killed) after ``timeout`` seconds."""
    import select
    import signal

    ready, _, _ = select.select([done], [], [], timeout)
    if not ready:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        return "timeout"
    return os.waitpid(pid, 0)[1]


def read_and_reduce(path: Path) -> pv.PolyData:
    """``pv.read(path)`` as a PolyData (a multi-block combined, a volume's surface); MeshFileError otherwise.

    What the reader's child runs; it guards nothing by itself (see :func:`read_mesh_file`).
    """
    import pyvista as pv

    try:
        mesh = pv.read(str(path))
    except Exception as exc:  # noqa: BLE001 - readers raise anything; it becomes the one line
        raise MeshFileError(collapsed(f"{type(exc).__name__}: {exc}")) from None
    if isinstance(mesh, pv.MultiBlock):
        if mesh.n_blocks == 0:
            raise MeshFileError("the file holds no datasets")
        mesh = mesh.combine()
    if not isinstance(mesh, pv.DataSet):
        raise MeshFileError(f"the file holds a {type(mesh).__name__}, not a mesh")
    if not isinstance(mesh, pv.PolyData):
        mesh = mesh.extract_surface(algorithm="dataset_surface")
    return mesh
