"""The scene file's one-line errors: :class:`SceneError` and the text it is made of.

Defines
-------
SceneError
    A problem in a scene file, printed as one line ``FILE: line N: [table]
    key: problem`` of at most :data:`MAX_MESSAGE` characters.
BadValue
    A problem with one value, in words, before the file, the line and the
    key are known (a ``ValueError``; the checks of
    :mod:`~lightmodel.scenefile.values` raise it).
one_line, collapsed, clip_text
    Any text on one line (whitespace collapsed, unprintable characters
    escaped), truncated with an ellipsis.
MAX_MESSAGE
    The most characters one error line has.
AnyPath
    A path as the functions of :mod:`lightmodel.scenefile` take it.

This is the bottom of :mod:`lightmodel.scenefile`: it imports nothing of
lightmodel's. It says how a problem is worded once it is known; finding the
problem (a value, a mesh, a file) and the line it is on is the job of the
modules above it (:mod:`~lightmodel.scenefile.values`,
:mod:`~lightmodel.scenefile.load`).
"""

from __future__ import annotations

import json
import os
import re

__all__ = ["SceneError", "BadValue", "one_line", "collapsed", "clip_text", "MAX_MESSAGE", "AnyPath"]


#: The most characters one error line has (``lightmodel: `` included).
MAX_MESSAGE = 300

#: A scene file's path as the functions here take it.
AnyPath = str | os.PathLike[str]


# --------------------------------------------------------------------------- messages
def one_line(text: object, limit: int = MAX_MESSAGE) -> str:
    """``text`` on one line (whitespace collapsed, unprintable characters escaped), truncated to ``limit``.

    Examples
    --------
    >>> one_line("vtkPLYReader:\\n  cannot\\tread", 20)
    'vtkPLYReader: canno…'
    """
    return clip_text(collapsed(text), limit)


def collapsed(text: object) -> str:
    """``text`` with whitespace collapsed to single spaces and unprintable characters escaped (not truncated).

    Examples
    --------
    >>> collapsed("a\\n  b\\x00")
    'a b\\\\x00'
    """
    text = " ".join(str(text).split())
    if not text.isprintable():
        text = "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)
    return text


def clip_text(text: str, limit: int) -> str:
    """``text`` cut to at most ``limit`` characters, the last one an ellipsis where it was cut."""
    return text if len(text) <= limit else text[: limit - 1] + "…"


class SceneError(Exception):
    """A problem in a scene file: printed as one line, exit status 2.

    ``str(error)`` is ``FILE: line N: [table] key: problem``, at most
    :data:`MAX_MESSAGE` characters with the ``lightmodel: `` prefix: the
    file's name, the key and the problem are shortened as needed.

    Examples
    --------
    >>> str(SceneError("s.toml", "must be finite", table="camera", key="zoom", line=3))
    's.toml: line 3: [camera] zoom: must be finite'
    """

    def __init__(self, path: AnyPath, problem: str, *, table: str | None = None, key: str | None = None,
                 line: int | None = None) -> None:
        self.path, self.problem, self.table, self.key, self.line = path, problem, table, key, line
        super().__init__(str(self))

    def __str__(self) -> str:
        room = MAX_MESSAGE - len("lightmodel: ")
        name = collapsed(str(self.path))
        if len(name) > 160:  # the end of a long path: the file's name, its folders' names nearest it
            name = "…" + name[-159:]
        parts = [name]
        if self.line is not None:
            parts.append(f"line {self.line}")
        where = f"[{clip_text(collapsed(self.table), 40)}]" if self.table else ""
        if self.key is not None:
            key = str(self.key)
            if not re.fullmatch(r"[A-Za-z0-9_ #-]+", key) or key != key.strip():
                key = json.dumps(key, ensure_ascii=False)  # as TOML quotes it
            key = clip_text(collapsed(key), 40)
            where = f"{where} {key}" if where else key
        if where:
            parts.append(where)
        head = ": ".join(parts)
        return f"{head}: {clip_text(collapsed(self.problem), max(20, room - len(head) - 2))}"


class BadValue(ValueError):
    """A problem with one value, before the file/line/key are attached."""
