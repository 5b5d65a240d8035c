"""The VTK error messages (compiler logs) a shader backend reads after its renders.

One observer of the vtkOutputWindow for the process, held while any shader
backend is attached (:meth:`ErrorWatch.acquire` / :meth:`ErrorWatch.release`);
each backend reads the messages that arrived since the start of its render
(:meth:`ErrorWatch.since`), and the backends listed in ``listeners`` are told
of each message as it arrives (they look at the end of that render whether
their program failed to compile).
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from typing import Any

__all__ = ["ErrorWatch", "WATCH"]


class ErrorWatch:
    """Collects VTK error messages (compiler logs) from the vtkOutputWindow.

    One observer for the process, added while any shader backend is attached;
    each backend reads the messages that arrived during its own renders.
    """

    def __init__(self) -> None:
        self.messages: list[str] = []
        self.count = 0  # messages ever seen (index base of self.messages)
        self._tag: int | None = None
        self._users = 0
        self._window: Any = None
        self._callback: Callable[..., None] | None = None
        self.listeners: weakref.WeakSet[Any] = weakref.WeakSet()  # the backends told of each message

    def acquire(self) -> None:
        import vtk

        self._users += 1
        if self._tag is None:
            ow = vtk.vtkOutputWindow.GetInstance()

            @vtk.calldata_type(vtk.VTK_STRING)
            def on_error(_obj: Any, _event: str, text: str) -> None:
                self.messages.append(str(text))
                self.count += 1
                if len(self.messages) > 200:
                    del self.messages[:100]
                for backend in list(self.listeners):
                    backend._arm()  # look at the end of this render whether its program failed

            self._callback = on_error
            self._window = ow
            self._tag = ow.AddObserver("ErrorEvent", on_error)

    def release(self) -> None:
        self._users -= 1
        if self._users <= 0 and self._tag is not None:
            self._window.RemoveObserver(self._tag)
            self._tag = None
            self._users = 0
            self._window = self._callback = None  # keep no VTK object alive once unused

    def since(self, count: int) -> list[str]:
        new = self.count - count
        return self.messages[-new:] if new > 0 else []


WATCH = ErrorWatch()
