"""The gallery's output folder: chosen with care, and written only below itself, never through a link.

``lightmodel gallery --out DIR`` writes into ``DIR`` only when it is missing,
empty, or a folder a previous run made (it holds :data:`MARKER`; a folder in
the layout of the versions before the marker, :data:`LAYOUT` with the
gallery's ``index.html``, is accepted and marked). Any other folder is
refused, and so is a ``DIR`` that is itself a symbolic link or belongs to
another user (``/tmp/g`` made first by someone else); ``--force``
first empties it, removing only what lies below its resolved path (links
inside are removed, never followed), but never the
working folder or a folder above it, or a folder that holds what is being
rendered. The root of the file system, the home folder and the folders above
it are refused whatever they hold.

Every write goes through :func:`write_bytes`: each folder on the way is
opened without following links (``O_NOFOLLOW``), starting from the resolved
output folder, so a link planted anywhere inside it is refused, not
followed; the file is written under a temporary name and renamed into place,
so a run killed half-way leaves no file that looks complete. Reads of earlier
results (:func:`read_text`) and removals (:func:`remove_files`) walk the same
way.

Defines
-------
OutputFolderError
    Why a folder is refused or a path below it cannot be written (one line).
prepare
    Check (and, with ``force``, empty) the output folder; mark it as the gallery's.
write_bytes, write_text
    Write a file below the output folder, atomically, through no link.
read_text, is_file
    Read a file below it (no link followed), or ask whether it is one.
remove_files
    Remove the named files of one folder below it.
MARKER, LAYOUT
    The marker file's name, and what the gallery writes at the folder's top.

Examples
--------
>>> import pathlib, tempfile
>>> root = prepare(pathlib.Path(tempfile.mkdtemp()) / "gallery", force=False)
>>> _ = write_text(root, "scenes/one/result.json", "{}")
>>> read_text(root, "scenes/one/result.json"), is_file(root, "scenes/two/result.json")
('{}', False)
>>> (root / "elsewhere").symlink_to(tempfile.mkdtemp())
>>> try:
...     write_text(root, "elsewhere/x.txt", "no")
... except OutputFolderError as e:
...     print(str(e).split(":")[0])
elsewhere is a symbolic link
"""

from __future__ import annotations

import errno
import os
import secrets
import shutil
import stat
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path, PurePath

__all__ = ["OutputFolderError", "prepare", "write_bytes", "write_text", "read_text", "is_file", "remove_files",
           "MARKER", "LAYOUT", "TEMP_PREFIX"]

#: The file that says "lightmodel gallery made this folder".
MARKER = ".lightmodel-gallery"
_MARKER_TEXT = "This folder was made by `lightmodel gallery`; it rewrites what it wrote here on every run.\n"
#: What the gallery writes at the top of its folder (the layout of the versions before the marker, too).
LAYOUT = frozenset({"index.html", "static", "scenes", "src", "tradeoffs", "tradeoffs.html"})
#: Temporary files start so; a killed run's leftovers are removed with the files of their folder.
TEMP_PREFIX = ".lightmodel-tmp-"
_LEGACY_SIGNATURE = b"<title>lightmodel gallery</title>"
_DIR = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC


class OutputFolderError(Exception):
    """The output folder is refused, or a path below it cannot be written safely (the reason, one line)."""


# --------------------------------------------------------------------------- walking below the root
def _parts(root: Path, path: str | PurePath) -> tuple[str, ...]:
    """The components of ``path`` below ``root`` (relative, or absolute below it); none of them ``..``."""
    p = PurePath(path)
    if p.is_absolute():
        try:
            p = p.relative_to(root)
        except ValueError:
            raise OutputFolderError(f"{path} is outside the output folder {root}") from None
    parts = p.parts
    if not parts or any(s in ("", ".", "..") or "\x00" in s or "/" in s for s in parts):
        raise OutputFolderError(f"{str(path)!r} is not a file name below the output folder {root}")
    return parts


def _refusal(where: Sequence[str], exc: OSError, fd: int | None = None) -> OutputFolderError:
    """The refusal for ``exc`` met opening ``where`` (``fd``: the folder holding its last part, to tell a link)."""
    name = "/".join(where)
    if fd is not None and exc.errno == errno.ENOTDIR:  # O_DIRECTORY | O_NOFOLLOW on a link: ENOTDIR on Linux
        st = _lstat(where[-1], fd)
        if st is not None and stat.S_ISLNK(st.st_mode):
            exc = OSError(errno.ELOOP, "a symbolic link")
    if exc.errno in (errno.ELOOP, errno.EMLINK):
        return OutputFolderError(f"{name} is a symbolic link: the gallery never writes through one (remove it)")
    if exc.errno == errno.ENOTDIR:
        return OutputFolderError(f"{name} is not a folder")
    return OutputFolderError(f"cannot open {name}: {exc.strerror or exc}")


@contextmanager
def _folder(root: Path, parts: Sequence[str], *, create: bool) -> Iterator[int | None]:
    """A descriptor of the folder ``root/parts``, each step opened without following a link.

    Missing folders are made when ``create``; otherwise the descriptor is None for a missing one.
    """
    try:
        fd = os.open(root, _DIR)
    except OSError as exc:  # swapped for a link (or removed) since it was checked
        what = "is now a symbolic link or not a folder" if exc.errno in (errno.ENOTDIR, errno.ELOOP) \
            else f"cannot be opened: {exc.strerror or exc}"
        raise OutputFolderError(f"the output folder {root} {what}: nothing written through it") from None
    try:
        for i, part in enumerate(parts):
            try:
                nfd = os.open(part, _DIR, dir_fd=fd)
            except FileNotFoundError:
                if not create:
                    yield None
                    return
                try:
                    os.mkdir(part, 0o777, dir_fd=fd)
                except FileExistsError:
                    pass
                except OSError as exc:
                    raise OutputFolderError(f"cannot make {'/'.join(parts[: i + 1])}: {exc.strerror}") from None
                try:
                    nfd = os.open(part, _DIR, dir_fd=fd)
                except OSError as exc:
                    raise _refusal(parts[: i + 1], exc, fd) from None
            except OSError as exc:
                raise _refusal(parts[: i + 1], exc, fd) from None
            os.close(fd)
            fd = nfd
        yield fd
    finally:
        os.close(fd)


def _lstat(name: str, fd: int) -> os.stat_result | None:
    try:
        return os.stat(name, dir_fd=fd, follow_symlinks=False)
    except FileNotFoundError:
        return None


# --------------------------------------------------------------------------- writing, reading, removing
def write_bytes(root: Path, path: str | PurePath, data: bytes) -> Path:
    """Write ``data`` to ``root/path`` (folders made as needed): under a temporary name, then renamed.

    ``path`` is relative to ``root`` or absolute below it. A link or a folder where the file goes, or a
    link on the way to it, is refused with :class:`OutputFolderError`; nothing is written then.
    """
    parts = _parts(root, path)
    with _folder(root, parts[:-1], create=True) as fd:
        assert fd is not None
        name = parts[-1]
        st = _lstat(name, fd)
        if st is not None and stat.S_ISLNK(st.st_mode):
            raise _refusal(parts, OSError(errno.ELOOP, "a symbolic link"))
        if st is not None and stat.S_ISDIR(st.st_mode):
            raise OutputFolderError(f"{'/'.join(parts)} is a folder, where the gallery writes a file")
        tmp = f"{TEMP_PREFIX}{os.getpid()}-{secrets.token_hex(4)}"
        out = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o666, dir_fd=fd)
        try:
            with os.fdopen(out, "wb") as f:
                f.write(data)
            os.replace(tmp, name, src_dir_fd=fd, dst_dir_fd=fd)
        except BaseException:
            try:
                os.unlink(tmp, dir_fd=fd)
            except FileNotFoundError:
                pass
            raise
    return root.joinpath(*parts)


def write_text(root: Path, path: str | PurePath, text: str) -> Path:
    """:func:`write_bytes` of ``text`` in UTF-8."""
    return write_bytes(root, path, text.encode("utf-8"))


def read_text(root: Path, path: str | PurePath) -> str:
    """The text (UTF-8) of the regular file ``root/path``, reached through no link; OutputFolderError else."""
    parts = _parts(root, path)
    with _folder(root, parts[:-1], create=False) as fd:
        if fd is None:
            raise OutputFolderError(f"{'/'.join(parts)} does not exist")
        try:
            f = os.open(parts[-1], os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, dir_fd=fd)
        except OSError as exc:
            raise _refusal(parts, exc, fd) from None
        with os.fdopen(f, "rb") as fh:
            if not stat.S_ISREG(os.fstat(f).st_mode):
                raise OutputFolderError(f"{'/'.join(parts)} is not a regular file")
            return fh.read().decode("utf-8", "replace")


def is_file(root: Path, path: str | PurePath) -> bool:
    """Whether ``root/path`` is a regular file, reached through no link (a link on the way is refused)."""
    parts = _parts(root, path)
    with _folder(root, parts[:-1], create=False) as fd:
        if fd is None:
            return False
        st = _lstat(parts[-1], fd)
        if st is not None and stat.S_ISLNK(st.st_mode):
            raise _refusal(parts, OSError(errno.ELOOP, "a symbolic link"))
        return st is not None and stat.S_ISREG(st.st_mode)


def remove_files(root: Path, folder: str | PurePath, names: Iterable[str]) -> list[str]:
    """Remove the regular files ``names`` of ``root/folder`` (and the temporary files a killed run left there).

    Names that are not single file names, missing files, folders and other kinds are left alone; a link is
    refused (:class:`OutputFolderError`). Returns the names removed.
    """
    parts = _parts(root, folder)
    wanted = {n for n in names if isinstance(n, str) and n and n not in (".", "..") and "/" not in n
              and "\x00" not in n}
    removed = []
    with _folder(root, parts, create=False) as fd:
        if fd is None:
            return []
        wanted |= {n for n in os.listdir(fd) if n.startswith(TEMP_PREFIX)}
        for name in sorted(wanted):
            st = _lstat(name, fd)
            if st is None:
                continue
            if stat.S_ISLNK(st.st_mode):
                raise _refusal((*parts, name), OSError(errno.ELOOP, "a symbolic link"))
            if stat.S_ISREG(st.st_mode):
                os.unlink(name, dir_fd=fd)
                removed.append(name)
    return removed


# --------------------------------------------------------------------------- choosing the folder
def _link_inside(root: Path) -> Path | None:
    """The first symbolic link below ``root`` (not descending into links), or None."""
    for here, dirs, files in os.walk(root, followlinks=False):
        for name in sorted(dirs + files):
            if os.path.islink(os.path.join(here, name)):
                return Path(here, name).relative_to(root)
    return None


def _is_marked(root: Path) -> bool:
    try:
        return read_text(root, MARKER).startswith(_MARKER_TEXT.split(";")[0])
    except OutputFolderError:
        return False


def _is_legacy(root: Path, entries: Sequence[str]) -> bool:
    """A folder the gallery wrote before it left a marker: only its own names at the top, and its index."""
    if not set(entries) <= LAYOUT or "index.html" not in entries:
        return False
    index = root / "index.html"
    if index.is_symlink() or not index.is_file():
        return False
    with open(index, "rb") as f:
        return _LEGACY_SIGNATURE in f.read(4096)


def _never(root: Path) -> str | None:
    """Why ``root`` is never the output folder, marked or not (None when it may be)."""
    if root == Path(root.anchor):
        return "the root of the file system"
    home = Path.home().resolve()
    if root == home:
        return "your home folder"
    if root in home.parents:
        return "a folder above your home folder"
    return None


def _kind(p: Path) -> str:
    mode = p.stat().st_mode
    for test, what in ((stat.S_ISDIR, "a folder"), (stat.S_ISREG, "a file"), (stat.S_ISFIFO, "a named pipe"),
                       (stat.S_ISSOCK, "a socket"), (stat.S_ISCHR, "a device"), (stat.S_ISBLK, "a device")):
        if test(mode):
            return what
    return "not a folder"


def prepare(out: Path, *, force: bool, inputs: Iterable[Path] = ()) -> Path:
    """Check the output folder ``out`` and mark it as the gallery's; returns its resolved path.

    Parameters
    ----------
    out : Path
        The ``--out`` folder: missing (it is made), empty, or one a previous run made.
    force : bool
        Empty the folder first, whoever made it (below its resolved path only; links inside are removed,
        not followed); never the working folder or one above it, or a folder that holds one of ``inputs``.
        The root of the file system, the home folder and the folders above it are refused in any case.
    inputs : iterable of Path
        What the run reads (scene sources, the benchmark folder): ``force`` never removes them.

    Raises
    ------
    OutputFolderError
        With one line naming ``--out`` and why; the folder is then left as it was.
    """
    shown = f"--out {out}"
    if Path(out).is_symlink():  # resolving it would write (and with force, empty) wherever it points
        raise OutputFolderError(f"{shown} is a symbolic link (to {os.readlink(out)}): the gallery never writes "
                                "through one (name the folder itself)")
    root = Path(out).resolve()
    try:
        if root.exists() and not root.is_dir():
            raise OutputFolderError(f"{shown} is {_kind(root)}, not a folder")
        if not root.exists():
            root.mkdir(parents=True)
        owner = root.stat().st_uid
        if hasattr(os, "getuid") and owner != os.getuid():  # e.g. /tmp/g made first by someone else
            raise OutputFolderError(f"{shown} belongs to another user (uid {owner}), who could change what the "
                                    "gallery writes there: name a folder of your own")
        entries = sorted(os.listdir(root))
    except OutputFolderError:
        raise
    except OSError as exc:
        raise OutputFolderError(f"{shown}: cannot use it as the output folder: {exc.strerror or exc}") from None
    never = _never(root)
    if never:
        raise OutputFolderError(f"{shown} is {never} ({root}): name a folder of its own")
    if entries and not _is_marked(root) and not _is_legacy(root, entries) and not force:
        raise OutputFolderError(
            f"{shown} holds files lightmodel gallery did not write ({len(entries)} entries, e.g. {entries[0]!r}): "
            "name a new or empty folder, or add --force to replace what it holds")
    if force and entries:
        cwd = Path.cwd().resolve()
        if root == cwd or root in cwd.parents:
            where = "the working folder" if root == cwd else "a folder above the working folder"
            raise OutputFolderError(f"{shown} is {where} ({root}): --force never empties it")
        held = [p for p in (Path(i).resolve() for i in inputs) if p == root or root in p.parents]
        if held:
            raise OutputFolderError(f"{shown} holds {held[0]}, which this run reads: --force would remove it")
        _empty(root)
    link = _link_inside(root)
    if link is not None:
        raise OutputFolderError(f"{shown}: {link} is a symbolic link: the gallery never writes through one "
                                "(remove it, or add --force to start the folder afresh)")
    try:
        if not _is_marked(root):
            write_text(root, MARKER, _MARKER_TEXT)
    except OSError as exc:
        raise OutputFolderError(f"{shown} is not writable: {exc.strerror or exc}") from None
    return root


def _empty(root: Path) -> None:
    """Remove everything below ``root``: links are unlinked, never followed (shutil's descriptor-based rmtree)."""
    for name in os.listdir(root):
        p = root / name
        if p.is_symlink() or not p.is_dir():
            p.unlink()
        else:
            shutil.rmtree(p)
