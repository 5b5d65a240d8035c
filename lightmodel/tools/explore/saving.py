"""Where "Save scene" writes: one file chosen on the server, written whole or not at all.

Defines
-------
SaveTarget
    The scene file of one explorer run (``--save PATH`` or
    ``./lightmodel-scene.toml`` in the folder it started from) and whether an
    existing file may be replaced (``--force``, or the user's confirmation in
    the page).
check_target
    The command line's check of that path: a message naming ``--save``, or None.
DEFAULT_NAME
    ``lightmodel-scene.toml``.

The page never sends a path: the server decides it once, at start. A file is
written to a temporary name in the same folder and then linked (a new file) or
renamed (a confirmed replacement) into place, so a killed run leaves either
the old file or the new one, never half of it; a symlink at the target is
refused, never followed or replaced.
"""

from __future__ import annotations

import contextlib
import errno
import os
import tempfile
from pathlib import Path

__all__ = ["SaveTarget", "check_target", "DEFAULT_NAME"]

DEFAULT_NAME = "lightmodel-scene.toml"


def check_target(path: Path) -> str | None:
    """What is wrong with ``path`` as the ``--save`` file, or None.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     print(check_target(Path(folder) / "scene.toml"), check_target(Path(folder)))  # doctest: +ELLIPSIS
    None --save: /... is a folder, not a file
    """
    if path.is_symlink():
        return f"--save: {path} is a symlink (refused: it would write elsewhere)"
    if path.is_dir():
        return f"--save: {path} is a folder, not a file"
    if path.exists() and not path.is_file():
        return f"--save: {path} is not a regular file"
    parent = path.parent
    if not parent.is_dir():
        return f"--save: no folder {parent}"
    if not os.access(parent, os.W_OK | os.X_OK):
        return f"--save: cannot write in {parent}"
    return None


class SaveTarget:
    """The one file an explorer run saves to.

    Parameters
    ----------
    path : path-like
        The file (made absolute now: a later ``chdir`` does not move it).
    force : bool
        Replace an existing file without asking (``--force``).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     target = SaveTarget(Path(folder) / "scene.toml")
    ...     print(target.write("a = 1"), target.write("a = 2"), target.path.read_text())
    ...     print(target.write("a = 2", replace=True), target.path.read_text())
    saved exists a = 1
    saved a = 2
    """

    def __init__(self, path: str | os.PathLike[str], *, force: bool = False):
        self.path = Path(os.path.abspath(path))
        self.force = bool(force)

    def write(self, text: str, *, replace: bool = False) -> str:
        """Write ``text``: ``"saved"``, or ``"exists"`` (nothing written) when the file is there and
        neither ``replace`` nor :attr:`force` allows replacing it.

        Raises
        ------
        OSError
            The folder cannot be written, or the target is a symlink or not a
            regular file; nothing is left behind.
        """
        target = self.path
        if target.is_symlink():
            raise OSError(errno.ELOOP, "a symlink: refused (it would write elsewhere)", str(target))
        if target.exists() and not target.is_file():
            raise OSError(errno.EISDIR if target.is_dir() else errno.EINVAL, "not a regular file", str(target))
        overwrite = replace or self.force
        if target.exists() and not overwrite:
            return "exists"
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
                f.flush()
                os.fchmod(f.fileno(), 0o666 & ~_umask())  # the file itself: a name swapped for a link is not
                os.fsync(f.fileno())
                written = os.fstat(f.fileno())
            now = os.lstat(tmp)
            if (now.st_dev, now.st_ino) != (written.st_dev, written.st_ino):
                raise OSError(errno.EEXIST, "the temporary file was replaced meanwhile: nothing saved", tmp)
            if overwrite:
                os.replace(tmp, target)  # a symlink planted since the check is replaced, not followed
            else:
                try:
                    # fails if anything appeared there meanwhile: never clobbers; a link at tmp is not followed
                    os.link(tmp, target, follow_symlinks=False)
                except FileExistsError:
                    return "exists"
                except OSError as exc:  # a file system without hard links (FAT, some network mounts)
                    if exc.errno not in (errno.EPERM, errno.EOPNOTSUPP, errno.ENOTSUP):
                        raise
                    if os.path.lexists(target):
                        return "exists"
                    os.replace(tmp, target)
        finally:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        return "saved"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
