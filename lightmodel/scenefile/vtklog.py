"""VTK's messages collected as one-line text, instead of printed on the terminal.

Defines
-------
VtkMessages
    A context collecting VTK's errors and warnings from its three outlets
    (the output window, Python's logging, VTK's logger on file descriptor 2).
LogRecords
    A logging handler keeping the one-line text of errors and warnings.
CapturedStderr
    A context collecting what C/C++ code writes to file descriptor 2.
vtk_report
    The one line that matters in VTK's multi-line error report.

It turns messages into lines; deciding which one becomes a
:class:`~lightmodel.scenefile.errors.SceneError` or a
:class:`~lightmodel.scenefile.meshfiles.MeshFileError` is left to its callers.
"""

from __future__ import annotations

import logging
import os
import re
import sys
import tempfile
from typing import IO, Any, Literal, Self

from .errors import one_line

__all__ = ["VtkMessages", "LogRecords", "CapturedStderr", "vtk_report"]


class CapturedStderr:
    """Collect what C/C++ code (VTK, Mesa) writes to file descriptor 2 meanwhile."""

    text: str
    _saved: int | None
    _file: IO[bytes]

    def __enter__(self) -> Self:
        self.text = ""
        try:
            sys.stderr.flush()
            self._saved = os.dup(2)
        except (OSError, ValueError):
            self._saved = None
            return self
        self._file = tempfile.TemporaryFile()
        os.dup2(self._file.fileno(), 2)
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        if self._saved is None:
            return False
        try:
            sys.stderr.flush()
        except ValueError:
            pass
        os.dup2(self._saved, 2)
        os.close(self._saved)
        self._file.seek(0)
        self.text = self._file.read(1 << 20).decode("utf-8", "replace")
        self._file.close()
        return False


class VtkMessages:
    """Collect VTK's errors and warnings meanwhile, instead of printing or logging them.

    VTK's messages arrive three ways: the output window (pyvista's error
    catchers), Python's logging (where pyvista sends them) and VTK's logger
    printing on file descriptor 2; all three are collected. ``error`` is the
    most specific error as one line ``vtkClass: message`` (empty when there
    was none), ``warnings`` the warnings so.

    Examples
    --------
    >>> import vtk
    >>> with VtkMessages() as messages:
    ...     r = vtk.vtkPLYReader()
    ...     r.SetFileName("/nonexistent.ply")
    ...     _ = r.Update()
    >>> messages.error
    'vtkPLYReader: Could not open PLY file'
    """

    error: str
    warnings: list[str]

    def __enter__(self) -> Self:
        import pyvista as pv

        self.error, self.warnings = "", []
        self._printed = CapturedStderr().__enter__()  # VTK's logger prints beside the output window
        self._logged = LogRecords()
        logging.getLogger().addHandler(self._logged)
        self._catcher = pv.VtkErrorCatcher(raise_errors=False, send_to_logging=False)
        self._catcher.__enter__()
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        self._catcher.__exit__(*exc)
        logging.getLogger().removeHandler(self._logged)
        self._printed.__exit__(*exc)
        errors = [_event_line(e) for e in self._catcher.error_events] + self._logged.errors
        self.warnings = [_event_line(e) for e in self._catcher.warning_events] + self._logged.warnings
        # The pipeline's "Algorithm vtkX returned failure" says less than vtkX's own message.
        specific = [m for m in errors if "returned failure for request" not in m]
        generic = [re.sub(r" for request.*", "", m) for m in errors if m not in specific]
        if errors:
            self.error = (specific or self.warnings or generic)[0]
        else:
            self.error = vtk_report(self._printed.text)
        return False


class LogRecords(logging.Handler):
    """A logging handler keeping the one-line text of errors and warnings (pyvista logs VTK's messages)."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.errors: list[str] = []
        self.warnings: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        text = one_line(re.sub(r" ?\(0x[0-9a-fA-F]+\)", "", record.getMessage()), 240)
        (self.errors if record.levelno >= logging.ERROR else self.warnings).append(text)


def _event_line(event: Any) -> str:
    text = f"{event.name}: {event.alert}" if event.name else vtk_report(event.alert) or event.alert
    return one_line(re.sub(r" ?\(0x[0-9a-fA-F]+\)", "", text), 240)


def vtk_report(text: str) -> str:
    """The one line that matters in VTK's error report(s) (empty when there is no error).

    VTK prints ``ERROR: In FILE, line N`` then ``vtkClass (0x...): message``;
    this keeps the class and the message.

    Examples
    --------
    >>> vtk_report("2024 ERROR: In vtkPLYReader.cxx, line 99\\nvtkPLYReader (0x55d0): Could not open PLY file\\n\\n")
    'vtkPLYReader: Could not open PLY file'
    >>> vtk_report("")
    ''
    """
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    for i, ln in enumerate(lines):
        if "ERROR" in ln:
            rest = lines[i + 1:i + 3] if re.search(r"ERROR: In .*, line \d+", ln) else [ln]
            for cand in rest:
                m = re.match(r"(vtk\w+) \(0x[0-9a-fA-F]+\): (.*)", cand)
                if m:
                    return f"{m.group(1)}: {m.group(2)}"
            return re.sub(r"^.*?ERROR:(?:[\w.]+:)?\s*", "", rest[0] if rest else ln)
    return ""
