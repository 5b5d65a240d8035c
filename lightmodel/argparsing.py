"""The command lines' argument parser: argparse, with a usage error on one line.

Defines
-------
OneLineParser
    An :class:`argparse.ArgumentParser` whose errors are one line on stderr, naming the
    command, the problem and where its help is, with exit status 2 (argparse's own error
    prints a usage block of several lines first). Everything else is argparse's.

Examples
--------
>>> import contextlib, io
>>> p = OneLineParser(prog="lightmodel demo")
>>> _ = p.add_argument("--runs", type=int)
>>> err = io.StringIO()
>>> with contextlib.redirect_stderr(err):
...     try:
...         p.parse_args(["--runs", "many"])
...     except SystemExit as exit:
...         print(exit.code)
2
>>> err.getvalue()
"lightmodel demo: error: argument --runs: invalid int value: 'many' (see lightmodel demo --help)\\n"
"""

from __future__ import annotations

import argparse
from typing import NoReturn

__all__ = ["OneLineParser"]


class OneLineParser(argparse.ArgumentParser):
    """argparse, with its usage errors on one line (exit status 2)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)\n")
