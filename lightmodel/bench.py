"""Where ``python -m lightmodel.bench`` went: the micro-benchmarks are ``lightmodel bench NAME`` now.

Defines
-------
MOVED
    The one line ``python -m lightmodel.bench`` prints (on stderr, exit status 2).
main
    Print it; returns 2.

This module only says so: the benchmarks are :mod:`lightmodel.tools.bench.micro`,
run by the one ``lightmodel bench`` command (``python -m lightmodel.tools.bench``
is the same). It imports only their names (:data:`lightmodel.tools.bench.names.MICRO`).

Examples
--------
>>> import contextlib, io
>>> with contextlib.redirect_stderr(io.StringIO()) as err:
...     status = main(["shade"])
>>> status, err.getvalue().count("\\n"), "lightmodel bench shade" in err.getvalue()
(2, 1, True)
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from .tools.bench.names import MICRO

__all__ = ["MOVED", "main"]

#: The one line, naming the command to run instead.
MOVED = (f"lightmodel.bench: moved; run `lightmodel bench NAME` (NAME: {', '.join(MICRO)}), "
         "e.g. `lightmodel bench {name}`, or `lightmodel bench` for the grid")


def main(argv: Sequence[str] | None = None) -> int:
    """Say where the benchmarks went (one line on stderr, naming the benchmark asked for); returns 2."""
    argv = list(sys.argv[1:] if argv is None else argv)
    name = argv[0] if argv and argv[0] in MICRO else MICRO[0]
    print(MOVED.format(name=name), file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
